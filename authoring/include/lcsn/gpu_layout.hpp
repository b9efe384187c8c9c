// GENERATED FILE -- do not edit. Source: shaderlib/src/layout.json; regenerate with
// `python3 shaderlib/generate.py` (the ctest shaderlib.generated_files_up_to_date fails when this file
// differs). The layout of the packed GPU data (docs/shaderlib.md section 4): the same table gives the
// shader library its LCSN_* constants, so packer and shader cannot disagree. Included by gpu_pack.hpp.
#pragma once

#include "lcsn/compiled.hpp"

namespace lcsn {
namespace gpu_layout {
constexpr int kVersion = 3;          // header INFO.x; the shader checks it (lcsn_supported)
constexpr int kTexelsPerRow = 256;   // texture data path: vec4 i is texel (i % 256, i / 256)

// Feature bits of header INFO.w: what a texture needs from the shader's compile-time options.
constexpr int kFeatureLrp = 1;           // has an LRP layer (needs LCSN_ENABLE_LRP)
constexpr int kFeatureDensityLayers = 2; // references a density-role layer (needs LCSN_ENABLE_DENSITY_LAYERS)
constexpr int kFeatureDensityMaps = 4;   // a profile or image density in a keep test or kernel choice (needs LCSN_ENABLE_DENSITY_MAPS)
constexpr int kFeatureFilterPerImpulse = 8; // an output spot layer with a rotation or scale range or more than one kernel: lcsn_eval_filtered convolves its kernels with the footprint per impulse (needs LCSN_ENABLE_FILTER_PER_IMPULSE)
constexpr int kFeatureKernelPerImpulse = 16; // an output spot layer with more than one kernel: its kernel is read per impulse (needs LCSN_ENABLE_KERNEL_PER_IMPULSE)
constexpr int kFeatureMask = 31;         // every bit above: what a reader accepts

// ---- Header (absolute vec4 index) ----
constexpr int kHeaderInfo = 0;           // (layout version, layer count, total vec4 count, feature bits)
constexpr int kHeaderOutput = 1;         // (output.mid, float(output_norm * output.amplitude), clamp (0/1), summed layer count)
constexpr int kHeaderTile = 2;           // (tile_period.x (texture units; informative), tile_period.y, 0, 0)
constexpr int kHeaderNeeds = 3;          // (max impulses per cell, max Gaussians per kernel, max lattice cells per axis, max profile shapes)
constexpr int kHeaderNeeds2 = 4;         // (max cosines per LRP cell, max LRP strata, max frequencies per stratum, max Poisson table size)
constexpr int kHeaderLayers = 5;         // vec4 5 + k holds layers 4 k .. 4 k + 3
constexpr int kHeaderSize = 9;           // vec4 per header

// ---- Every layer record (relative to the record's offset) ----
constexpr int kLayerKind = 0;            // (type (LCSN_LAYER_*), role (LCSN_ROLE_*), summed (output with weight > 0), spot: cell_size; LRP: strata count)
constexpr int kLayerSeed = 1;            // (seed hi16, seed lo16, float(mean), float(stddev))
constexpr int kLayerNorm = 2;            // (float(weight / stddev) (Eq. 4; 0 if not summed), float(density_map.mid), float(density_map.amplitude), spot: support (cells))

// ---- Spot record (relative to the record's offset, after +0..+2) ----
constexpr int kSpotPeriodCut = 3;        // (period.x (layer cells, 0 = not tiled), period.y, m_max, alpha)
constexpr int kSpotTaperDist = 4;        // (beta, weights mode (LCSN_WEIGHTS_*), distribution (LCSN_DIST_*), subdivisions)
constexpr int kSpotPoisson = 5;          // (jitter, poisson_lo, Poisson table size, Poisson table offset)
constexpr int kSpotSelect = 6;           // (kernel choice (LCSN_SELECT_*), grid.x, grid.y, kernel count)
constexpr int kSpotRotation = 7;         // (kernel table offset, rotation.min, rotation.range, rotation.layer (-1: random))
constexpr int kSpotScale = 8;            // (scale.min, scale.range, scale.layer (-1: random), 0)
constexpr int kSpotDensity = 9;          // density source of the keep test
constexpr int kSpotSelectDensity = 12;   // density source of kernel choice by density
constexpr int kSpotLattice = 15;         // (lattice M[0][0] (g = M p / cell_size), M[0][1], M[1][0], M[1][1])
constexpr int kSpotFilter = 16;          // (filter_campbell (mean switch bound), filter_field, filter_field_freq2, filter_floor)
constexpr int kSpotFilterSupport = 17;   // (support_center (cells), support_sigma (cells), 0, 0)
constexpr int kSpotWindow = 18;          // (impulse window lo.x (cell-local; 0 = the whole cell), lo.y, span.x (1 = the whole cell), span.y)
constexpr int kSpotSize = 19;            // vec4 per spot record

// ---- Density source (3 vec4 inside a spot record) ----
constexpr int kDensityType = 0;          // (type (LCSN_DENSITY_*), constant value, period.x (profile, image; else 1), period.y)
constexpr int kDensityShape = 1;         // (profile base, shape count, image size.x, image size.y)
constexpr int kDensityData = 2;          // (payload offset (shapes or texels), layer index (LCSN_DENSITY_LAYER) or -1, 0, 0)
constexpr int kDensitySize = 3;          // vec4 per density source

// ---- Profile shape (3 vec4 per shape in a profile payload) ----
constexpr int kShapeCenter = 0;          // (kind (LCSN_SHAPE_*), center.x, center.y, amplitude)
constexpr int kShapeFrame = 1;           // (1 / size.x, 1 / size.y, cos rotation, sin rotation)
constexpr int kShapeEdge = 2;            // (edge0 = 1 - softness, 0, 0, 0)
constexpr int kShapeSize = 3;            // vec4 per profile shape

// ---- Gaussian pair (3 vec4 per pair (2 i, 2 i + 1) of a kernel's Gaussian block) ----
constexpr int kGaussianFirst = 0;        // (amp of 2 i (A / (1 - alpha)), center.x, center.y, pxx)
constexpr int kGaussianSecond = 1;       // (amp of 2 i + 1, center.x, center.y, pxx)
constexpr int kGaussianCross = 2;        // (pxy of 2 i, pyy of 2 i, pxy of 2 i + 1, pyy of 2 i + 1)
constexpr int kGaussianPairSize = 3;     // vec4 per gaussian pair

// ---- LRP record (relative to the record's offset, after +0..+2; stratum s at +3 + 2 s) ----
constexpr int kLrpStrata = 3;            // (stratum 0: cell_size, period.x, period.y, cosines)
constexpr int kLrpStratumFreqs = 4;      // (stratum 0: frequency offset, frequency count, min_freq2 (filter fade bound), 0)
constexpr int kLrpStratumSize = 2;       // vec4 per lrp record

// ---- Enum values as packed (static_asserts below tie them to the model's enums) ----
constexpr int kLayerSpot = 0;            // layer type (record +0.x): spot noise
constexpr int kLayerLrp = 1;             // layer type (record +0.x): cosine LRP
constexpr int kRoleOutput = 0;           // layer role (record +0.y): summed into the output
constexpr int kRoleDensity = 1;          // layer role (record +0.y): a global density field
constexpr int kDistJittered = 0;         // impulse distribution (spot +4.z): s x s jittered impulses
constexpr int kDistPoisson = 1;          // impulse distribution (spot +4.z): Poisson count from the table
constexpr int kWeightsSignedUniform = 0; // impulse weights (spot +4.y): uniform in [-1, 1)
constexpr int kWeightsSignedBinary = 1;  // impulse weights (spot +4.y): -1 or +1
constexpr int kWeightsAbsoluteUniform = 2; // impulse weights (spot +4.y): uniform in [0, 1)
constexpr int kWeightsConstant = 3;      // impulse weights (spot +4.y): 1
constexpr int kSelectCell = 0;           // kernel choice (spot +6.x): by the cell's place in the grid
constexpr int kSelectRandom = 1;         // kernel choice (spot +6.x): at random
constexpr int kSelectDensity = 2;        // kernel choice (spot +6.x): kernel 0 where a draw is below the density, else 1
constexpr int kDensityNone = 0;          // density source type (source +0.x): none (reads 1)
constexpr int kDensityConstant = 1;      // density source type (source +0.x): a constant
constexpr int kDensityProfile = 2;       // density source type (source +0.x): a periodic profile of shapes
constexpr int kDensityImage = 3;         // density source type (source +0.x): a periodic image, bilinear
constexpr int kDensityLayer = 4;         // density source type (source +0.x): a density-role layer
constexpr int kShapeEllipse = 0;         // profile shape kind (shape +0.x): ellipse
constexpr int kShapeBox = 1;             // profile shape kind (shape +0.x): box
constexpr int kShapeStripe = 2;          // profile shape kind (shape +0.x): stripe

// ---- The shader library's default loop bounds (LCSN_MAX_*; GpuData's max_* must not exceed them) ----
constexpr int kShaderMaxLayers = 16;     // LCSN_MAX_LAYERS: layers of a texture
constexpr int kShaderMaxGaussians = 64;  // LCSN_MAX_GAUSSIANS: Gaussians per kernel
constexpr int kShaderMaxImpulses = 512;  // LCSN_MAX_IMPULSES: impulses per lattice cell (jittered: s*s <= 64; Poisson: lo + table <= 512)
constexpr int kShaderMaxCellSpan = 19;   // LCSN_MAX_CELL_SPAN: lattice cells visited per axis: ceil(2 * support) + 1, support <= 8
constexpr int kShaderMaxFilterCellSpan = 34; // LCSN_MAX_FILTER_CELL_SPAN: lattice cells visited per axis by the filtered evaluation: ceil(2 (support + reach)) + 1, reach <= 8
constexpr int kShaderMaxShapes = 32;     // LCSN_MAX_SHAPES: shapes of a density profile
constexpr int kShaderMaxStrata = 16;     // LCSN_MAX_STRATA: strata of an LRP layer
constexpr int kShaderMaxCosines = 64;    // LCSN_MAX_COSINES: cosines per LRP cell

// ---- The specialisation seam: LCSN_SPEC_<name> of a specialised shader (specialize.hpp; -1 = from the data) ----
struct SpecField {
    const char* name;       // LCSN_SPEC_<name>
    const char* doc;
};
inline constexpr SpecField kSpecFields[] = {
    {"LAYERS", "layer count (header INFO.y)"},
    {"DISTRIBUTION", "distribution of every spot layer (LCSN_DIST_*)"},
    {"SUBDIVISIONS", "jittered subdivisions s of every spot layer"},
    {"WEIGHTS", "weights mode of every spot layer (LCSN_WEIGHTS_*)"},
    {"SELECT_MODE", "kernel choice of every spot layer (LCSN_SELECT_*)"},
    {"KEEP", "keep-test density type of every spot layer (LCSN_DENSITY_*)"},
    {"SELECT_TYPE", "kernel-choice density type of every spot layer (LCSN_DENSITY_*)"},
    {"KERNELS", "kernel bank size of every spot layer"},
    {"GAUSSIANS", "Gaussian count of every kernel of every spot layer"},
    {"CELL_SPAN", "cells visited per axis by every spot layer (ceil(2 r + window span - 1) + 1, ceil(2 r) + 1 for the whole cell; the same for all), a compile-time trip count"},
    {"POISSON_SCAN", "Poisson tables of at most this many entries (1..16) counted by a linear scan, not a binary search"},
    {"OUTPUT_ONLY", "1: DISTRIBUTION, SUBDIVISIONS, WEIGHTS, SELECT_MODE, KEEP, SELECT_TYPE and KERNELS describe the output-role spot layers only, and density-role spot layers keep their data's values (set when no density layer is evaluated at run time, every one baked: then only lcsn_layer_raw and lcsn_impulse read them); -1: those describe every spot layer"},
};

// ---- Every field, for describe_gpu_data() and tests: record prefix, shader constant, vec4 offset, span, x/y/z/w ----
struct Field {
    const char* record;     // HDR, REC, REC_SPOT, DSRC, SHAPE_REC, GAUSS, REC_LRP
    const char* name;       // the shader constant
    int at;                 // vec4 offset (absolute for HDR, else relative to the record)
    int span;               // vec4 it covers
    const char* sub;        // a sub-record at that offset ("DSRC") or ""
    const char* xyzw[4];    // what each component holds
};
inline constexpr Field kFields[] = {
    {"HDR", "LCSN_HDR_INFO", 0, 1, "", {"layout version", "layer count", "total vec4 count", "feature bits"}},
    {"HDR", "LCSN_HDR_OUTPUT", 1, 1, "", {"output.mid", "float(output_norm * output.amplitude)", "clamp (0/1)", "summed layer count"}},
    {"HDR", "LCSN_HDR_TILE", 2, 1, "", {"tile_period.x (texture units; informative)", "tile_period.y", "0", "0"}},
    {"HDR", "LCSN_HDR_NEEDS", 3, 1, "", {"max impulses per cell", "max Gaussians per kernel", "max lattice cells per axis", "max profile shapes"}},
    {"HDR", "LCSN_HDR_NEEDS2", 4, 1, "", {"max cosines per LRP cell", "max LRP strata", "max frequencies per stratum", "max Poisson table size"}},
    {"HDR", "LCSN_HDR_LAYERS", 5, 4, "", {"record offset of layer 4 k", "of layer 4 k + 1", "of layer 4 k + 2", "of layer 4 k + 3"}},
    {"REC", "LCSN_REC_KIND", 0, 1, "", {"type (LCSN_LAYER_*)", "role (LCSN_ROLE_*)", "summed (output with weight > 0)", "spot: cell_size; LRP: strata count"}},
    {"REC", "LCSN_REC_SEED", 1, 1, "", {"seed hi16", "seed lo16", "float(mean)", "float(stddev)"}},
    {"REC", "LCSN_REC_NORM", 2, 1, "", {"float(weight / stddev) (Eq. 4; 0 if not summed)", "float(density_map.mid)", "float(density_map.amplitude)", "spot: support (cells)"}},
    {"REC_SPOT", "LCSN_REC_SPOT_PERIOD_CUT", 3, 1, "", {"period.x (layer cells, 0 = not tiled)", "period.y", "m_max", "alpha"}},
    {"REC_SPOT", "LCSN_REC_SPOT_TAPER_DIST", 4, 1, "", {"beta", "weights mode (LCSN_WEIGHTS_*)", "distribution (LCSN_DIST_*)", "subdivisions"}},
    {"REC_SPOT", "LCSN_REC_SPOT_POISSON", 5, 1, "", {"jitter", "poisson_lo", "Poisson table size", "Poisson table offset"}},
    {"REC_SPOT", "LCSN_REC_SPOT_SELECT", 6, 1, "", {"kernel choice (LCSN_SELECT_*)", "grid.x", "grid.y", "kernel count"}},
    {"REC_SPOT", "LCSN_REC_SPOT_ROTATION", 7, 1, "", {"kernel table offset", "rotation.min", "rotation.range", "rotation.layer (-1: random)"}},
    {"REC_SPOT", "LCSN_REC_SPOT_SCALE", 8, 1, "", {"scale.min", "scale.range", "scale.layer (-1: random)", "0"}},
    {"REC_SPOT", "LCSN_REC_SPOT_DENSITY", 9, 3, "DSRC", {"", "", "", ""}},
    {"REC_SPOT", "LCSN_REC_SPOT_SELECT_DENSITY", 12, 3, "DSRC", {"", "", "", ""}},
    {"REC_SPOT", "LCSN_REC_SPOT_LATTICE", 15, 1, "", {"lattice M[0][0] (g = M p / cell_size)", "M[0][1]", "M[1][0]", "M[1][1]"}},
    {"REC_SPOT", "LCSN_REC_SPOT_FILTER", 16, 1, "", {"filter_campbell (mean switch bound)", "filter_field", "filter_field_freq2", "filter_floor"}},
    {"REC_SPOT", "LCSN_REC_SPOT_FILTER_SUPPORT", 17, 1, "", {"support_center (cells)", "support_sigma (cells)", "0", "0"}},
    {"REC_SPOT", "LCSN_REC_SPOT_WINDOW", 18, 1, "", {"impulse window lo.x (cell-local; 0 = the whole cell)", "lo.y", "span.x (1 = the whole cell)", "span.y"}},
    {"DSRC", "LCSN_DSRC_TYPE", 0, 1, "", {"type (LCSN_DENSITY_*)", "constant value", "period.x (profile, image; else 1)", "period.y"}},
    {"DSRC", "LCSN_DSRC_SHAPES", 1, 1, "", {"profile base", "shape count", "image size.x", "image size.y"}},
    {"DSRC", "LCSN_DSRC_DATA", 2, 1, "", {"payload offset (shapes or texels)", "layer index (LCSN_DENSITY_LAYER) or -1", "0", "0"}},
    {"SHAPE_REC", "LCSN_SHAPE_REC_CENTER", 0, 1, "", {"kind (LCSN_SHAPE_*)", "center.x", "center.y", "amplitude"}},
    {"SHAPE_REC", "LCSN_SHAPE_REC_FRAME", 1, 1, "", {"1 / size.x", "1 / size.y", "cos rotation", "sin rotation"}},
    {"SHAPE_REC", "LCSN_SHAPE_REC_EDGE", 2, 1, "", {"edge0 = 1 - softness", "0", "0", "0"}},
    {"GAUSS", "LCSN_GAUSS_FIRST", 0, 1, "", {"amp of 2 i (A / (1 - alpha))", "center.x", "center.y", "pxx"}},
    {"GAUSS", "LCSN_GAUSS_SECOND", 1, 1, "", {"amp of 2 i + 1", "center.x", "center.y", "pxx"}},
    {"GAUSS", "LCSN_GAUSS_CROSS", 2, 1, "", {"pxy of 2 i", "pyy of 2 i", "pxy of 2 i + 1", "pyy of 2 i + 1"}},
    {"REC_LRP", "LCSN_REC_LRP_STRATA", 3, 1, "", {"stratum 0: cell_size", "period.x", "period.y", "cosines"}},
    {"REC_LRP", "LCSN_REC_LRP_STRATUM_FREQS", 4, 1, "", {"stratum 0: frequency offset", "frequency count", "min_freq2 (filter fade bound)", "0"}},
};
}  // namespace gpu_layout

// The packed enum values are the model's (compile error on drift).
static_assert(gpu_layout::kRoleOutput == static_cast<int>(LayerRole::Output), "layout.json ROLE_OUTPUT");
static_assert(gpu_layout::kRoleDensity == static_cast<int>(LayerRole::Density), "layout.json ROLE_DENSITY");
static_assert(gpu_layout::kDistJittered == static_cast<int>(DistributionType::Jittered), "layout.json DIST_JITTERED");
static_assert(gpu_layout::kDistPoisson == static_cast<int>(DistributionType::Poisson), "layout.json DIST_POISSON");
static_assert(gpu_layout::kWeightsSignedUniform == static_cast<int>(WeightMode::SignedUniform), "layout.json WEIGHTS_SIGNED_UNIFORM");
static_assert(gpu_layout::kWeightsSignedBinary == static_cast<int>(WeightMode::SignedBinary), "layout.json WEIGHTS_SIGNED_BINARY");
static_assert(gpu_layout::kWeightsAbsoluteUniform == static_cast<int>(WeightMode::AbsoluteUniform), "layout.json WEIGHTS_ABSOLUTE_UNIFORM");
static_assert(gpu_layout::kWeightsConstant == static_cast<int>(WeightMode::Constant), "layout.json WEIGHTS_CONSTANT");
static_assert(gpu_layout::kSelectCell == static_cast<int>(KernelSelectMode::Cell), "layout.json SELECT_CELL");
static_assert(gpu_layout::kSelectRandom == static_cast<int>(KernelSelectMode::Random), "layout.json SELECT_RANDOM");
static_assert(gpu_layout::kSelectDensity == static_cast<int>(KernelSelectMode::Density), "layout.json SELECT_DENSITY");
static_assert(gpu_layout::kDensityNone == static_cast<int>(CDensity::None), "layout.json DENSITY_NONE");
static_assert(gpu_layout::kDensityConstant == static_cast<int>(CDensity::Constant), "layout.json DENSITY_CONSTANT");
static_assert(gpu_layout::kDensityProfile == static_cast<int>(CDensity::Profile), "layout.json DENSITY_PROFILE");
static_assert(gpu_layout::kDensityImage == static_cast<int>(CDensity::Image), "layout.json DENSITY_IMAGE");
static_assert(gpu_layout::kDensityLayer == static_cast<int>(CDensity::Layer), "layout.json DENSITY_LAYER");
static_assert(gpu_layout::kShapeEllipse == static_cast<int>(ShapeKind::Ellipse), "layout.json SHAPE_ELLIPSE");
static_assert(gpu_layout::kShapeBox == static_cast<int>(ShapeKind::Box), "layout.json SHAPE_BOX");
static_assert(gpu_layout::kShapeStripe == static_cast<int>(ShapeKind::Stripe), "layout.json SHAPE_STRIPE");
static_assert(gpu_layout::kShaderMaxLayers >= limits::kMaxLayers, "LCSN_MAX_LAYERS below the model's limit");
static_assert(gpu_layout::kShaderMaxGaussians >= limits::kMaxGaussians, "LCSN_MAX_GAUSSIANS below the model's limit");
static_assert(gpu_layout::kShaderMaxCellSpan >= 2 * static_cast<int>(limits::kMaxSupport) + 2, "LCSN_MAX_CELL_SPAN below the model's limit");
static_assert(gpu_layout::kShaderMaxFilterCellSpan >= 2 * static_cast<int>(limits::kMaxSupport + filtering::kMaxReach) + 2, "LCSN_MAX_FILTER_CELL_SPAN below the model's limit");
static_assert(gpu_layout::kShaderMaxShapes >= limits::kMaxProfileShapes, "LCSN_MAX_SHAPES below the model's limit");
static_assert(gpu_layout::kShaderMaxStrata >= limits::kMaxStrata, "LCSN_MAX_STRATA below the model's limit");
static_assert(gpu_layout::kShaderMaxCosines >= limits::kMaxCosines, "LCSN_MAX_COSINES below the model's limit");
}  // namespace lcsn
