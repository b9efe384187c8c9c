// lcsn GPU data: the compiled texture packed into one array of vec4 (float32) that the shader library
// reads through its access hook `vec4 lcsn_fetch(int index)` (a uniform array / uniform block, or an
// RGBA32F texture read with texelFetch, LCSN_DATA_WIDTH texels per row). docs/shaderlib.md documents the
// layout field by field; gpu_layout.hpp holds the constants (generated from the schema the shader's
// constants come from).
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
#include "lcsn/gpu_layout.hpp"

namespace lcsn {

// The layout itself (offsets, enum values, the shader's default loop bounds, a field table) is
// lcsn/gpu_layout.hpp, generated from shaderlib/src/layout.json together with the shader's LCSN_*
// constants and docs/shaderlib.md section 4.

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
