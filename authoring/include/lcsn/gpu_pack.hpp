// lcsn GPU data: the compiled texture packed into one array of vec4 (float32) that the shader library
// reads through its access hook `vec4 lcsn_fetch(int index)` (a uniform array / uniform block, or an
// RGBA32F texture read with texelFetch, LCSN_DATA_WIDTH texels per row). docs/shaderlib.md documents the
// layout field by field; the constants below are the same numbers the shader uses.
//
// Encoding rules (so that data survives every upload path, texture uploads included):
// - floats are stored as the float32 the CPU reference evaluator uses (same value, bit for bit);
// - integers below 2^24 (counts, indices, offsets, cell sizes, periods, enum values) are stored as
//   float values (exact), read back with int();
// - 32-bit words (layer seeds, Poisson table entries) are stored as two 16-bit halves, hi then lo, each
//   as a float value; never as raw float bit patterns (a NaN pattern may not survive an upload).
// - every offset is an absolute vec4 index into the array.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec4.hpp>

#include "lcsn/compiled.hpp"

namespace lcsn {

namespace gpu_layout {
constexpr int kVersion = 1;          // header[0].x; the shader checks it (lcsn_supported)
constexpr int kTexelsPerRow = 256;   // texture data path: index i is texel (i % 256, i / 256)

// Feature bits of header[0].w: what a texture needs from the shader's compile-time options.
constexpr int kFeatureLrp = 1;            // has an LRP layer (needs LCSN_ENABLE_LRP)
constexpr int kFeatureDensityLayers = 2;  // references a density-role layer (needs LCSN_ENABLE_DENSITY_LAYERS)
constexpr int kFeatureDensityMaps = 4;    // a profile or image density (keep test or kernel choice; needs LCSN_ENABLE_DENSITY_MAPS)

// ---- Header (absolute indices) ----
constexpr int kHeaderInfo = 0;       // (version, layer count, total vec4 count, feature bits)
constexpr int kHeaderOutput = 1;     // (output.mid, scale = output_norm * output.amplitude, clamp 0/1, output layer count)
constexpr int kHeaderTile = 2;       // (tile_period.x, tile_period.y, 0, 0), texture units; informative
constexpr int kHeaderNeeds = 3;      // (max impulses per cell, max Gaussians per kernel, max cells per axis, max shapes)
constexpr int kHeaderNeeds2 = 4;     // (max cosines per cell, max strata, max frequencies, max Poisson table size)
constexpr int kHeaderLayers = 5;     // 4 vec4: record offset of layer i in component i % 4 of vec4 5 + i / 4
constexpr int kHeaderSize = 9;

// ---- Common to every layer record (relative to the record's offset) ----
constexpr int kLayerKind = 0;        // (type 0 spot / 1 LRP, role 0 output / 1 density, is summed 0/1, spot: cell_size; LRP: strata count)
constexpr int kLayerSeed = 1;        // (seed hi16, seed lo16, float(mean), float(stddev))
constexpr int kLayerNorm = 2;        // (float(weight / stddev), float(density_map.mid), float(density_map.amplitude), spot: support)

// ---- Spot record ----
constexpr int kSpotPeriodCut = 3;    // (period.x, period.y, m_max, alpha)  period in layer cells, 0 = not tiled
constexpr int kSpotTaperDist = 4;    // (beta, weights mode, distribution, subdivisions)
constexpr int kSpotPoisson = 5;      // (jitter, poisson_lo, Poisson table size, table offset)
constexpr int kSpotSelect = 6;       // (select mode, grid.x, grid.y, kernel count)
constexpr int kSpotRotation = 7;     // (kernel table offset, rotation.min, rotation.range, rotation.layer or -1)
constexpr int kSpotScale = 8;        // (scale.min, scale.range, scale.layer or -1, 0)
constexpr int kSpotDensity = 9;      // density source record (3 vec4) of the keep test
constexpr int kSpotSelectDensity = 12;  // density source record (3 vec4) of kernel_select.mode = density
constexpr int kSpotSize = 15;

// ---- Density source record (3 vec4, inside a spot record) ----
constexpr int kDensityType = 0;      // (type 0 none / 1 constant / 2 profile / 3 image / 4 layer, constant value, period.x, period.y)
constexpr int kDensityShape = 1;     // (profile base, shape count, image size.x, image size.y)
constexpr int kDensityData = 2;      // (payload offset: shapes or texels, layer index or -1, 0, 0)
constexpr int kDensitySize = 3;
constexpr int kShapeSize = 3;        // per shape: (kind, center.x, center.y, amplitude), (inv_size.x, inv_size.y, cos_r, sin_r), (edge0, 0, 0, 0)
// Image texels: 4 per vec4, row-major (texel t in component t % 4 of vec4 payload + t / 4).

// ---- Spot payloads ----
// Poisson table: 2 entries per vec4: (hi16, lo16, hi16, lo16); entry k in vec4 offset + k / 2.
// Kernel table: 2 kernels per vec4: (gaussian block offset, gaussian count, offset, count).
// Gaussian block of a kernel: ceil(count / 2) groups of 3 vec4, one group per pair (2i, 2i + 1):
//   (amp, center.x, center.y, pxx) of 2i, (same) of 2i + 1, (pxy, pyy of 2i, pxy, pyy of 2i + 1).
constexpr int kGaussianPairSize = 3;

// ---- LRP record ----
constexpr int kLrpStrata = 3;        // per stratum s, 2 vec4 at 3 + 2 s: (cell_size, period.x, period.y, cosines),
constexpr int kLrpStratumSize = 2;   //   (frequency offset, frequency count, 0, 0)
// Frequencies: one vec4 each: (fx, fy, amplitude, 0), cycles per texture unit.
}  // namespace gpu_layout

// The packed data and a summary of it.
struct GpuData {
    std::vector<glm::vec4> data;     // the array the shader reads; data.size() <= 2^24
    int width = gpu_layout::kTexelsPerRow;  // texture data path: texels per row
    int height = 0;                  // texture rows: ceil(data.size() / width)
    int features = 0;                // gpu_layout::kFeature* bits
    // What the texture needs from the shader's loop bounds (compare with the LCSN_MAX_* options).
    int max_impulses = 0;            // impulses per cell (LCSN_MAX_IMPULSES)
    int max_gaussians = 0;           // Gaussians per kernel (LCSN_MAX_GAUSSIANS)
    int max_cell_span = 0;           // lattice cells visited per axis (LCSN_MAX_CELL_SPAN)
    int max_shapes = 0;              // profile shapes (LCSN_MAX_SHAPES)
    int max_cosines = 0;             // LRP cosines per cell (LCSN_MAX_COSINES)
    int max_strata = 0;              // LRP strata (LCSN_MAX_STRATA)
};

// Packs a compiled texture. Throws std::invalid_argument when the texture is outside what the shader
// library evaluates (limits of model.hpp, a density-role layer that references a layer, a layer
// reference to a non-density layer, a kernel index outside the bank, more than 2^24 vec4 in all).
GpuData pack_gpu_data(const CompiledTexture& tex);

// The packed array alone (pack_gpu_data(tex).data).
std::vector<glm::vec4> pack_gpu(const CompiledTexture& tex);

// The array padded with zeros to width * height texels, ready for an RGBA32F texture upload.
std::vector<float> gpu_texture_texels(const GpuData& gpu);

// Human-readable dump of the packed array, field by field (for debugging and `lcsn pack --describe`).
std::string describe_gpu_data(const GpuData& gpu);

}  // namespace lcsn
