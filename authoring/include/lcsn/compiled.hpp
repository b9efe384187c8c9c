// lcsn compiled form: the model with every derived quantity precomputed, in the float32 form the
// evaluators (and the shader library's data buffers) use. compile() is deterministic; the CPU
// reference evaluator and the renderer read only this.
#pragma once

#include <cmath>
#include <cstdint>
#include <variant>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "lcsn/model.hpp"

namespace lcsn {

// A Gaussian ready to evaluate: m = e^T P e with e = q - center, value = amp * (exp(-m/2) - alpha + beta m)
// for m < m_max (the taper makes value and gradient reach 0 together at the cut, see docs/model.md).
struct CGaussian {
    float amp = 0.f;                 // A / h0, h0 = 1 - alpha (so the peak is exactly A)
    glm::vec2 center{0.f};
    float pxx = 0.f, pxy = 0.f, pyy = 0.f;  // precision matrix P = Sigma^-1
    // Whitening matrix W = diag(1/s1, 1/s2) R(t)^T (P = W^T W): the filtered evaluation's form, which stays
    // well conditioned for thin Gaussians (docs/model.md section 12).
    float w00 = 0.f, w01 = 0.f, w10 = 0.f, w11 = 0.f;
};

struct CKernel {
    int first = 0, count = 0;        // range in CSpot::gaussians
    float support = 0.f;             // radius of the disc around the impulse that holds every Gaussian's support
};

struct CShape {
    int kind = 0;                    // ShapeKind
    glm::vec2 center{0.f};
    glm::vec2 inv_size{1.f};
    float cos_r = 1.f, sin_r = 0.f;
    float amplitude = 1.f;
    float edge0 = 0.f;               // 1 - softness: falloff starts at this normalised distance
};

struct CDensity {
    enum Type { None = 0, Constant = 1, Profile = 2, Image = 3, Layer = 4 };
    int type = None;
    float value = 1.f;               // Constant
    glm::ivec2 period{1, 1};         // Profile, Image: layer cells
    float base = 0.f;                // Profile
    std::vector<CShape> shapes;      // Profile
    glm::ivec2 size{0, 0};           // Image texels
    std::vector<float> texels;       // Image, row-major
    int layer = -1;                  // Layer; for a baked one (type Image), the layer it was baked from
    // A baked density layer (docs/model.md section 5, the approximate mode): type Image holding the grid
    // bake_density_layers() evaluated from `layer`. The moments still see the Layer source it replaces.
    bool baked = false;
};

struct CParam {
    float min = 0.f, range = 0.f;    // value = min + range * t
    int layer = -1;                  // -1: t is random; else t = density of that layer
};

struct CSpot {
    uint32_t seed = 0;
    int cell_size = 1;
    bool affine = false;             // lattice != identity (SpotLayer::lattice)
    int lattice[4] = {1, 0, 0, 1};   // M, row-major: g = M p / cell_size
    glm::ivec2 period{0, 0};         // tile period in layer cells; 0 = not tiled
    glm::ivec2 bake_period{0, 0};    // Density role, baked mode: the baked period (layer cells); 0 = exact
    int bake_texels = 0;             // texels per cell and axis of the baked grid
    float m_max = 0.f;               // squared Mahalanobis radius of the cut, 2 ln(1/cutoff)
    float alpha = 0.f, beta = 0.f;   // taper: alpha = eps (1 + m_max/2), beta = eps/2
    int distribution = 0;            // DistributionType
    int subdivisions = 1;
    float jitter = 1.f;
    int poisson_lo = 0;              // Poisson count = poisson_lo + #{k : word >= poisson_table[k]}
    std::vector<uint32_t> poisson_table;  // for mean x window area (the window's count)
    // The impulse window (docs/model.md section 3): a Poisson layer whose keep density is 0 outside a
    // box of every cell draws its impulses in that box only, at window_lo + window_span * (u_x, u_y),
    // with the count's mean scaled by the box's area: the same point process of kept impulses, far
    // fewer draws. The whole cell (lo 0, span 1: every other layer) is the plain stream.
    glm::vec2 window_lo{0.f, 0.f};
    glm::vec2 window_span{1.f, 1.f};
    int weights = 0;                 // WeightMode
    CDensity density;
    int select_mode = 0;             // KernelSelectMode
    glm::ivec2 grid{1, 1};
    CDensity select_density;
    CParam rotation, scale;
    std::vector<CKernel> kernels;
    std::vector<CGaussian> gaussians;
    float support = 0.f;             // max kernel support x max scale, layer cells
    // The support split for the filtered evaluation: a filtered Gaussian reaches at most
    // support_center + sqrt(m_max (support_sigma^2 + footprint variance)) along an axis.
    float support_center = 0.f;      // max |c_i| x max scale, layer cells
    float support_sigma = 0.f;       // max sigma_i x max scale, layer cells
    // Closed-form statistics of the raw layer value (see moments.hpp).
    double mean = 0.0, stddev = 1.0;
    // Footprint filtering: the bound rho^2 <= campbell / sqrt(det Sigma_f) + field (att + floor)^2 on the
    // filtered / unfiltered variance ratio (docs/model.md section 12). field_freq2 = 1 / P^2 of the mean
    // field's period P (layer cells); 0 where the mean field is not periodic (never attenuated).
    float filter_campbell = 0.f;
    float filter_field = 0.f;
    float filter_field_freq2 = 0.f;
    float filter_floor = 0.f;        // (2 - h1) / h1: the taper's share of the filtered kernel spectrum
};

struct CLrpStratum {
    int cell_size = 1;
    glm::ivec2 period{0, 0};
    int cosines = 1;
    std::vector<glm::vec3> freqs;    // (fx, fy, amplitude), fx/fy in cycles per texture unit
    float min_freq2 = 0.f;           // smallest |f|^2 among candidates of amplitude > 0 (filter fade bound)
};

struct CLrp {
    uint32_t seed = 0;
    std::vector<CLrpStratum> strata;
    double mean = 0.0, stddev = 1.0;
};

struct CLayer {
    LayerRole role = LayerRole::Output;
    double weight = 1.0;
    DensityMap density_map;
    std::variant<CSpot, CLrp> body;
};

struct CompiledTexture {
    Texture source;                  // the model it was compiled from
    std::vector<CLayer> layers;
    std::vector<int> output_layers;  // indices of Output-role layers with weight > 0
    double output_norm = 1.0;        // 1 / sqrt(sum of squared output weights)
    OutputMap output;
    glm::ivec2 tile_period{0, 0};
};

// Closed-form mean and standard deviation of a layer's raw value (moments.hpp).
inline double layer_mean(const CLayer& l) {
    if (const auto* sp = std::get_if<CSpot>(&l.body)) return sp->mean;
    return std::get<CLrp>(l.body).mean;
}
inline double layer_stddev(const CLayer& l) {
    if (const auto* sp = std::get_if<CSpot>(&l.body)) return sp->stddev;
    return std::get<CLrp>(l.body).stddev;
}

// ---- Support (the radius formula is in model.hpp: cut_radius, kernel_support) ----
// Cell ranges around a point are widened by this much (layer cells) so that float rounding never drops
// a cell whose impulses reach the point (an extra cell only adds exact zeros). The shader library's
// LCSN_SUPPORT_MARGIN and the packer's cell-span need use the same value.
constexpr float kSupportMargin = 1e-4f;

// Lattice cells per axis that the point evaluator visits at most for support r (already widened by
// the margin) and impulse window span w on that axis: x0 = floor(g - r + 1 - (lo + w)) to
// x1 = floor(g + r - lo), i.e. ceil(2 r + w - 1) + 1 (1 at least). The whole cell (w = 1) gives
// ceil(2 r) + 1.
inline int cells_per_axis(float r, float window_span) {
    const float d = 2.f * r + window_span - 1.f;
    return d > 0.f ? static_cast<int>(std::ceil(d)) + 1 : 1;
}

// ---- Output map: the normalised Eq. 4 sum n to the output value ----
// value = mid + scale n and gradient = scale x (the sum's gradient), scale = output_norm x amplitude;
// with output.clamp the value is clamped to [0, 1] and the gradient is 0 where it is clamped.
// evaluate() and the splat renderer both end with map_output (evaluate.hpp); the packer stores
// output_scale.
inline float output_scale(const CompiledTexture& tex) {
    return static_cast<float>(tex.output_norm * tex.output.amplitude);
}
// Builds the compiled form. Assumes a validated model (see asset.hpp); throws std::invalid_argument
// on anything it cannot compile.
CompiledTexture compile(const Texture& texture);

// Realisation `offset` of a compiled texture: every layer's seed becomes reseed(seed, offset)
// (prng.hpp), what the shader library does with LCSN_SEED_OFFSET = offset on the data packed from
// the original. Offset 0 changes nothing; the statistics (mean, stddev) do not depend on seeds.
void apply_seed_offset(CompiledTexture& tex, int32_t offset);

// The impulse window of a Poisson layer with keep density `d` (lo, span in cell-local coordinates):
// the smallest box, widened by a rounding margin, holding every point of every cell where d can be
// above 0. The whole cell where no such box is known (d not a profile with base <= 0, or a shape
// whose support covers a cell's width or wraps around a cell edge).
void impulse_window(const CDensity& d, glm::vec2& lo, glm::vec2& span);

// Poisson inverse-CDF table for `mean`: count = lo + #{k : word >= table[k]} (word uniform uint32).
void poisson_table(double mean, int& lo, std::vector<uint32_t>& table);

}  // namespace lcsn
