// lcsn specialised shaders: one shader source per asset (`lcsn pack ASSET --format glsl|glsl-es|hlsl|
// godot|godot3`), made of the SAME generated library as the generic path plus a prelude that makes the
// asset's structure compile-time and its numbers constants (docs/shaderlib.md section 9):
//
//   prelude   #define LCSN_FETCH_CUSTOM 1, LCSN_ENABLE_* (the features the asset uses), LCSN_MAX_* (its
//             exact loop bounds), LCSN_SPEC_* (its structure: layer count, distribution, subdivisions,
//             weights, kernel choice, density sources, kernel count, Gaussian count; -1 where its spot
//             layers differ), the packed data as a constant array and lcsn_fetch reading it;
//   library   the dialect's generated file as embedded at build time (shaderlib/glsl/lcsn.glsl, ...),
//             from its include guard on. The library reads the LCSN_SPEC_* values at its one seam
//             (lcsn_layer_count, lcsn_impl_load_spot, lcsn_impl_kernel_range), nowhere else.
//
// Godot 3.2 has no global constant arrays: its specialised file reads the data from the data texture
// lcsn_data_tex (NAME.tex.f32) instead, the structure still compile-time.
// Godot 3 has no preprocessor: its library is shaderlib/godot3/lcsn.godot3.template.glsl (the Godot 4
// text with structs expanded and uint literals rewritten by generate.py, directives kept), and
// resolve_directives() evaluates its #if/#define lines with the prelude's values, driven by the
// directives alone (no pattern matching of code). Core only: no OpenImageIO, OpenCV, glslang or Python.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "lcsn/gpu_pack.hpp"

namespace lcsn {

enum class ShaderDialect { Glsl, GlslEs, Hlsl, Godot, Godot3 };
const char* to_string(ShaderDialect d);  // "glsl", "glsl-es", "hlsl", "godot", "godot3"

// Packed data a specialised shader holds at most: D3D11's immediate constant buffer limit (4096 float4),
// which HLSL compilers put a static const array in. A larger asset is refused (lcsn pack: exit 1).
constexpr int kMaxSpecializedVec4 = 4096;

using ShaderDefines = std::vector<std::pair<std::string, std::string>>;

// The option values a specialised shader of `gpu` is compiled with, in a fixed order: LCSN_FETCH_CUSTOM,
// LCSN_ENABLE_LRP, LCSN_ENABLE_DENSITY_LAYERS, every LCSN_MAX_* and every LCSN_SPEC_* of the schema
// (gpu_layout::kSpecFields). Read from the packed data through gpu_layout (the schema's offsets).
ShaderDefines specialization_defines(const GpuData& gpu);

// The specialised library of `gpu` in dialect `d`: a comment naming the asset, the prelude and the
// library; include or paste it before your main exactly as the generic file (no #version line; no data
// file to bind). Throws std::invalid_argument when the data exceeds kMaxSpecializedVec4.
std::string specialized_library(const GpuData& gpu, ShaderDialect d, const std::string& name);

// The generated library text of a dialect as embedded at build time (Godot 3: the template).
const std::string& embedded_library(ShaderDialect d);

// The C preprocessor as far as the library uses it, for Godot 3: object-like #define, #if / #ifdef /
// #ifndef / #elif / #else / #endif (integer expressions: literals, macros (undefined = 0), ( ) ! unary
// -, * / % + - < <= > >= == != && ||); macros substituted in code, comments kept; directive lines
// dropped. `defines` win over the text's own #define of the same name. Throws std::invalid_argument
// naming the line on anything else (a function-like macro, #include, an unbalanced #if).
std::string resolve_directives(const std::string& text, const ShaderDefines& defines);

}  // namespace lcsn
