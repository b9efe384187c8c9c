// lcsn: Locally Controlled Spot Noise (Pavie et al., WSCG 2016).
// The model: plain data, as authored. Every default lives here, once, as a default member
// initializer with its meaning. The asset loader starts from a default-constructed struct, so a
// field missing from a .lcsn.json file takes exactly the value written here.
// Units: "texture units" are the units of the evaluation point p (the integer part of p is the
// integer cell of the precision API). Each layer has its own lattice whose cell is `cell_size`
// texture units; kernel and profile geometry are given in that layer's cells. See docs/model.md.
//
// ==== Field checklist: every place a new model field must reach ==============================
// Adding a field (say SpotLayer::foo) is done when each step below handles it or says why not.
// Steps 1-4 are the asset format; 5-9 the CPU reference; 10-12 the GPU path; 13-15 the rest.
// Grep for a field of the same kind (e.g. `subdivisions`, `jitter`, `select_density`) to find the lines.
//   1. model        authoring/include/lcsn/model.hpp   the struct: default, unit, range; limits:: if bounded
//   2. reader       authoring/src/asset.cpp            Reader::layer / Reader::density / Reader::param
//                                                      (key lists in keys()/object() reject unknown keys)
//   3. validator    authoring/src/asset.cpp            Validator::spot / Validator::lrp / Validator::tiling:
//                                                      one error naming the field, the value, what is expected
//   4. writer       authoring/src/asset.cpp            layer_json / density_json / param_json (key order)
//   5. compiled     authoring/include/lcsn/compiled.hpp CSpot / CLrp / CDensity: the float32 form
//   6. compile      authoring/src/compile.cpp          compile_spot / compile_lrp / compile_density
//   7. evaluate     authoring/src/evaluate.cpp         eval_spot, make_impulse, impulse_count, eval_kernel,
//                                                      eval_lrp, eval_density (the executable specification)
//   8. splat render authoring/src/render.cpp           splat_spot (must match evaluate: tests/unit/test_render.cpp)
//   9. moments      authoring/src/moments.cpp          spot_moments' sections (impulse_model, kernel_channels,
//                                                      density_and_period, pixel_model, campbell_term,
//                                                      mean_field_term, jitter_term); kernel_fourier.hpp for
//                                                      the kernel; set `exact = false` where approximated
//  10. pack         authoring/include/lcsn/gpu_pack.hpp offsets (kSpot..., kHeader...) and authoring/src/
//                   + schema                           gpu_pack.cpp Packer::pack_spot, describe_gpu_data; the
//                                                      layout table of docs/shaderlib.md section 4
//  11. shader       shaderlib/src/lcsn.lcsl            lcsn_impl_load_spot (the one record read), then
//                                                      lcsn_impl_impulse_$L / lcsn_impl_spot_$L / lcsn_impl_lrp;
//                                                      regenerate: python3 shaderlib/generate.py
//  12. tests        tests/gpu/textures.cpp             a targeted texture using the field (parity, shader-on-CPU,
//                                                      pack tests all loop over it); tests/unit/test_asset.cpp
//                                                      rich_texture (round trip) and EachRuleHasItsError
//  13. docs         docs/asset-format.md (the key), docs/model.md (the meaning), docs/shaderlib.md (layout)
//  14. copies       the generated dialects and the integration copies (integrations/godot, godot3, unity,
//                   unreal, web): regenerate and commit; the drift tests print the command
//  15. web editor   integrations/web/src/panel.js (the control), asset-edit.js (the edit); the core
//                   validates and packs (lcsn serve), so nothing else is re-implemented there
// An LRP field takes the same steps with the lrp / CLrp / eval_lrp / lcsn_impl_lrp names; a density
// source field: Reader::density, Validator::density, density_json, CDensity, compile_density,
// eval_density, the moments' DensityView, lcsn_impl_density_*.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <glm/vec2.hpp>

namespace lcsn {

// ---- Limits: the valid ranges the loader enforces and the shader library sizes its arrays by. ----
namespace limits {
constexpr int kFormatVersion = 1;           // the only asset version this build reads and writes
constexpr int kMaxLayers = 16;              // spot + LRP layers in one texture
constexpr int kMaxKernels = 256;            // kernels in one spot layer's bank (16 x 16 grid)
constexpr int kMaxGaussians = 64;           // Gaussians in one kernel
constexpr double kMinSigma = 1e-4;          // layer cells
constexpr double kMaxSigma = 4.0;           // layer cells
constexpr double kMaxAnisotropy = 1000.0;   // sigma.max / sigma.min of one Gaussian (keeps float P definite)
constexpr double kMaxCenter = 8.0;          // |centre component|, layer cells
constexpr double kMaxSupport = 8.0;         // kernel support radius x max scale, layer cells
constexpr int kMaxCellSize = 1 << 16;       // texture units per layer cell
constexpr int kMaxSubdivisions = 8;         // jittered: s x s impulses per cell
constexpr double kMaxPoissonMean = 256.0;   // impulses per cell
constexpr int kMaxPoissonTable = 256;       // entries of the Poisson inverse-CDF table
constexpr double kMinCutoff = 1e-6;         // truncation level epsilon, fraction of the peak
constexpr double kMaxCutoff = 0.1;
constexpr int kMaxProfileShapes = 32;
constexpr double kMinShapeSize = 1e-4;      // profile shape radii / half extents, layer cells
constexpr int kMaxProfileImage = 256;       // texels per axis of an image profile
constexpr int kMaxProfilePeriod = 4096;     // layer cells per axis
constexpr int kMaxBakeTexelsPerCell = 64;   // a baked density layer's texels per cell and axis (bake.texels_per_cell);
                                            // bake.period x texels_per_cell <= kMaxProfileImage per axis
constexpr int kMaxStrata = 16;              // LRP strata
constexpr int kMaxCosines = 64;             // cosines per LRP cell
constexpr int kMaxFrequencies = 256;        // candidate frequencies per stratum
constexpr int kMaxTilePeriod = 1 << 20;     // texture units
constexpr int kMaxLatticeEntry = 64;        // |entry| of a spot layer's lattice matrix
constexpr double kMaxRenderScale = 65536.0; // texture units per pixel, the asset's natural render scale
constexpr double kMaxMagnitude = 1e6;       // |x| of the unbounded reals (amplitudes, weights, output mid and
                                            // amplitude, angles, LRP frequencies): evaluated in float32, so a
                                            // larger one overflows to inf (a fuzz finding, docs/reliability.md)
}  // namespace limits

// ---- Footprint filtering (docs/model.md section 12): the constants every backend uses. ----
namespace filtering {
constexpr double kSigma = 0.5;              // footprint standard deviation, pixels (LCSN_FILTER_SIGMA in shaders)
constexpr double kMaxAnisotropy = 16.0;     // footprint axes ratio cap: the minor axis is widened to major / 16
constexpr double kFadeStart = 1.0 / 8.0;    // bound on filtered / unfiltered std at which a layer starts fading to its mean
constexpr double kFadeEnd = 1.0 / 16.0;     // at or below this bound the layer returns its mean (nothing is evaluated)
constexpr double kMaxReach = 8.0;           // layer cells: sqrt(m_max x footprint major variance) is capped at this
}  // namespace filtering

// ---- Kernel (Eq. 3): a sum of anisotropic Gaussians. ----
struct Gaussian {
    double amplitude = 1.0;          // peak value A; any finite value, negative gives a dark spot
    glm::dvec2 center{0.0, 0.0};     // offset from the impulse, layer cells, |c_i| <= 8
    glm::dvec2 sigma{0.1, 0.1};      // standard deviations along its own axes, layer cells, [1e-4, 4]
    double rotation = 0.0;           // angle of the first axis from +x towards +y, radians
};

struct Kernel {
    std::vector<Gaussian> gaussians; // 1..64 Gaussians
};

// ---- Density sources (Eq. 5): d(p) in [0, 1], the probability of keeping an impulse at p. ----
enum class ShapeKind { Ellipse, Box, Stripe };

// One analytic shape of a periodic profile. Evaluated at the periodic image of p nearest to `center`.
struct ProfileShape {
    ShapeKind kind = ShapeKind::Ellipse;
    glm::dvec2 center{0.5, 0.5};     // layer cells, inside the period
    glm::dvec2 size{0.25, 0.25};     // ellipse: radii; box: half extents; stripe: size.x = half width
    double rotation = 0.0;           // radians; stripe: direction of the band
    double amplitude = 1.0;          // added to the profile inside the shape, [-1, 1]
    double softness = 0.5;           // 0 = hard edge, 1 = smooth from the centre; falloff width, [0, 1]
};

struct DensityConstant {
    double value = 1.0;              // [0, 1]
};

struct DensityProfile {
    glm::ivec2 period{1, 1};         // layer cells per period, 1..4096
    double base = 0.0;               // profile value outside every shape, [0, 1]
    std::vector<ProfileShape> shapes;// summed onto base, result clamped to [0, 1]
};

struct DensityImage {
    glm::ivec2 period{1, 1};         // layer cells covered by the whole image, 1..4096
    glm::ivec2 size{0, 0};           // texels, 1..256 per axis
    std::vector<double> values;      // size.x * size.y values in [0, 1], row-major, row 0 at y = 0
    std::string file;                // optional: path (relative to the asset) the values were read from
};

struct DensityLayer {
    int layer = -1;                  // index of a layer whose role is Density
};

// monostate = no density control (every impulse is kept).
using DensitySource = std::variant<std::monostate, DensityConstant, DensityProfile, DensityImage, DensityLayer>;

// ---- Impulse distribution. ----
enum class DistributionType { Jittered, Poisson };

struct Distribution {
    DistributionType type = DistributionType::Jittered;
    int subdivisions = 1;            // jittered: s x s impulses per cell, one per sub-cell, 1..8
    double jitter = 1.0;             // jittered: 0 = sub-cell centres, 1 = anywhere in the sub-cell
    double mean = 8.0;               // poisson: mean impulses per cell, (0, 256]
};

// Impulse weights w_j. Density-controlled noise (Eq. 5) uses |w_j|: AbsoluteUniform.
enum class WeightMode { SignedUniform, SignedBinary, AbsoluteUniform, Constant };

// ---- Kernel choice per impulse. ----
enum class KernelSelectMode { Cell, Random, Density };

struct KernelSelect {
    KernelSelectMode mode = KernelSelectMode::Cell;
    glm::ivec2 grid{1, 1};           // cell: GX x GY kernels, kernel (x mod GX) + GX * (y mod GY)
    DensitySource density;           // density: kernel 0 where xi < d(p_j), else kernel 1
};

// Per-impulse rotation or scale: min + (max - min) * t, t uniform random or read from a density layer.
enum class ParamSource { Random, Layer };

struct ImpulseParam {
    double min = 0.0;
    double max = 0.0;
    ParamSource source = ParamSource::Random;
    int layer = -1;                  // source = Layer: index of a Density-role layer
};

// What a layer contributes to: the output sum (Eq. 4), or a global density field for other layers.
enum class LayerRole { Output, Density };

// How a Density-role layer's normalised value (zero mean, unit variance) becomes d in [0, 1].
struct DensityMap {
    double mid = 0.5;                // d at the layer's mean
    double amplitude = 0.25;         // d change per standard deviation; d is clamped to [0, 1]
};

// The approximate density mode of a Density-role spot layer (docs/model.md section 5): the layer is
// evaluated once, tiled with `period` (its own cells), on texels_per_cell x texels_per_cell texels per
// cell, and every density or kernel-choice source that reads it reads that grid by periodic bilinear
// interpolation instead (an image density). period [0, 0] (the default): exact, no bake.
struct DensityBake {
    glm::ivec2 period{0, 0};
    int texels_per_cell = 4;
    bool enabled() const { return period.x > 0 || period.y > 0; }
};

// ---- Spot layer (Eq. 2 / Eq. 5). ----
struct SpotLayer {
    std::string name;
    LayerRole role = LayerRole::Output;
    double weight = 1.0;             // Eq. 4 weight of the normalised layer, >= 0
    uint32_t seed = 0;               // mixed with the texture seed and the layer index
    int cell_size = 1;               // texture units per lattice cell, 1..65536
    // Affine lattice: layer coordinates g = M p / cell_size for the integer matrix M = [[m00, m01],
    // [m10, m11]] (row-major), so the lattice's period vectors are the columns of cell_size M^-1
    // (texture units). Identity (the default): today's square lattice, bit for bit.
    std::array<int, 4> lattice{1, 0, 0, 1};
    double cutoff = 1e-3;            // truncation: a Gaussian ends where it falls to cutoff x its peak
    Distribution distribution;
    WeightMode weights = WeightMode::SignedUniform;
    DensitySource density;           // keep test xi_j < d(p_j); none keeps all impulses
    KernelSelect kernel_select;
    ImpulseParam rotation{0.0, 0.0}; // radians
    ImpulseParam scale{1.0, 1.0};    // multiplies the kernel, (0, 8]
    DensityMap density_map;          // used when role = Density
    DensityBake bake;                // role = Density only: the baked (approximate) density mode
    std::vector<Kernel> kernels;     // the bank, 1..256 kernels
};

// ---- Cosine LRP layer (Eq. 1). ----
struct LrpFrequency {
    glm::dvec2 f{0.0, 0.0};          // cycles per texture unit
    double amplitude = 1.0;          // >= 0
};

struct LrpStratum {
    int cell_size = 1;               // texture units per lattice cell
    int cosines = 4;                 // cosines per cell, drawn among the candidates, 1..64
    std::vector<LrpFrequency> frequencies; // candidates, 1..256
};

struct LrpLayer {
    std::string name;
    LayerRole role = LayerRole::Output;
    double weight = 1.0;
    uint32_t seed = 0;
    DensityMap density_map;
    std::vector<LrpStratum> strata;  // 1..16
};

using Layer = std::variant<SpotLayer, LrpLayer>;

// Final mapping of the normalised composite n (zero mean, unit variance) to the output value.
struct OutputMap {
    double mid = 0.5;                // value at the mean
    double amplitude = 1.0 / 6.0;    // value change per standard deviation: +-3 sigma spans [0, 1]
    bool clamp = false;              // clamp to [0, 1] (integer image formats always clamp)
};

struct Texture {
    int version = limits::kFormatVersion;
    std::string name;
    std::string description;
    uint32_t seed = 1;
    glm::ivec2 tile_period{0, 0};    // texture units; 0 = not tileable; else a multiple of every period
    // The asset's natural render scale (texture units per pixel), e.g. the example's pixel scale of a
    // fitted asset; used by renderers when no scale is asked for. Absent: the renderer's default.
    std::optional<double> render_scale;
    OutputMap output;
    std::vector<Layer> layers;       // 1..16, at least one Output layer
};

// ---- Support radius: one formula for the validator (asset.cpp) and the compiler (compile.cpp) ----
// Mahalanobis radius of the cut, sqrt(m_max) = sqrt(2 ln(1/cutoff)): a Gaussian ends where it falls to
// cutoff x its peak.
inline double cut_radius(double cutoff) { return std::sqrt(2.0 * std::log(1.0 / cutoff)); }
// Support radius of a kernel, layer cells, before the impulse scale: the radius of the disc around the
// impulse that holds every Gaussian's support, max over the Gaussians of |center| + cut_radius x max sigma.
inline double kernel_support(const Kernel& k, double cut) {
    double support = 0.0;
    for (const Gaussian& g : k.gaussians)
        support = std::max(support, std::hypot(g.center.x, g.center.y) + cut * std::max(g.sigma.x, g.sigma.y));
    return support;
}

}  // namespace lcsn
