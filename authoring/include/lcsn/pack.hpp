// lcsn packed files: the GPU data of gpu_pack.hpp (one array of vec4, docs/shaderlib.md §4) written as
// files an engine loads as they are (`lcsn pack`). docs/asset-format.md, "Packed layouts", specifies
// every file; the layout of the data itself is pack_gpu_data()'s, unchanged.
//
//   ubo      NAME.ubo.bin       the vec4 array, std140 (array stride 16), little-endian float32, no header
//            NAME.ubo.json      its layout: block and member, offsets, strides, vec4 count, GLSL, macros
//   texture  NAME.tex.f32       RGBA32F texels, 256 x rows, row 0 first, little-endian float32, no header
//            NAME.tex.json      width, height, texel layout, macros
//            NAME.tex.exr       the same texels as a float32 (not half) RGBA OpenEXR, lossless zip; NOT written
//                               when DIR is inside a Godot project (project.godot in DIR or above it):
//                               Godot would import it as a compressed image (godot_project_of)
//   godot    NAME.image.tres    Godot 4 ImageTexture with an embedded FORMAT_RGBAF Image
//            NAME.material.tres Godot 4 ShaderMaterial (embedded Shader) with shader_parameter/lcsn_data
//                               = the vec4 array as a flat PackedFloat32Array (4 floats per vec4: the
//                               value type Godot 4.0 and later all turn into a vec4[] uniform)
//            NAME.gdshaderinc   the SPECIALISED Godot 4 library of this asset (specialize.hpp): #include it
//   godot-project                everything a Godot 4 project loads, and no EXR: NAME.image.tres,
//                               NAME.material.tres, NAME.tex.f32 + NAME.tex.json (LcsnLoader's texture path)
//            NAME.gdshader      a ready SPECIALISED spatial shader (the addon's lcsn_spatial.gdshader with
//                               this asset's data and structure as constants): no data file to bind
//   godot3   NAME.tex.f32       the texture format's raw texels (Godot 3 loads them with Image.create_from_data)
//            NAME.godot3.shader Godot 3 spatial shader: the flattened library (shaderlib/godot3/lcsn.godot3.glsl,
//                               embedded at build time) and an example fragment(); no # directive
//            NAME.godot3.glsl   the SPECIALISED Godot 3 library of this asset, no # directive: paste it
//   glsl     NAME.glsl          the SPECIALISED desktop GLSL (3.30+) library of this asset: after #version
//   glsl-es  NAME.es.glsl       the same in GLSL ES 3.00 (WebGL 2)
//   hlsl     NAME.hlsl          the same in HLSL (SM 5+, Unity, Unreal): #include it
// A specialised library holds the data as a constant array (no data file) and the asset's structure as
// compile-time constants (docs/shaderlib.md section 9); an asset of more than kMaxSpecializedVec4 vec4
// cannot be specialised: write_pack throws (exit 1 in lcsn pack) and writes nothing.
//
// Writing is all or nothing: every file goes to a temporary file in DIR first (the real extension
// kept last), then all are renamed; on any failure the temporary files are removed and no file of
// the call is left behind.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "lcsn/gpu_pack.hpp"

namespace lcsn {

enum class PackFormat { Ubo, Texture, Godot, Godot3, GodotProject, Glsl, GlslEs, Hlsl };

// "ubo", "texture", "godot", "godot3", "godot-project", "glsl", "glsl-es", "hlsl" or "all" (every
// format but godot-project; a file two formats share is written once).
// Throws std::invalid_argument naming the value.
std::vector<PackFormat> parse_pack_formats(const std::string& text);
const char* to_string(PackFormat f);

// One written file.
struct PackedFile {
    std::string path;      // DIR/NAME.<suffix>
    std::string kind;      // "ubo.bin", "ubo.json", "tex.f32", "tex.json", "tex.exr", "image.tres", "material.tres",
                           // "godot3.shader", "gdshaderinc", "godot3.glsl", "glsl", "es.glsl", "hlsl"
    uint64_t bytes = 0;
};

// File contents, in memory (the writer and the tests use them). `name` is NAME (used inside the JSON
// and .tres files to name the sibling files).
std::string ubo_binary(const GpuData& gpu);                          // data.size() * 16 bytes
std::string ubo_json(const GpuData& gpu, const std::string& name);
std::string texture_raw(const GpuData& gpu);                         // width * height * 16 bytes
// with_exr: whether NAME.tex.exr is written beside it (its "exr" field names it, else is null).
std::string texture_json(const GpuData& gpu, const std::string& name, bool with_exr = true);
std::string godot_image_tres(const GpuData& gpu);
std::string godot_material_tres(const GpuData& gpu, const std::string& name);
// The Godot 3 library, flattened (no preprocessor, options at their defaults, texture data path):
// shaderlib/godot3/lcsn.godot3.glsl as it was at build time.
const std::string& godot3_library();
std::string godot3_shader(const GpuData& gpu, const std::string& name);
// The addon's generic spatial shader (integrations/godot/addons/lcsn/lcsn_spatial.gdshader, embedded
// at build time) and NAME.gdshader of godot-project: that shader with its data-path line replaced by
// specialized_prelude() (the data as constants). Throws std::invalid_argument as specialized_library.
const std::string& godot_generic_spatial();
std::string godot_specialized_spatial(const GpuData& gpu, const std::string& name);

// Writes the formats' files for `gpu` as DIR/NAME.* (see above). Creates DIR (and its parents) when
// missing. Throws std::runtime_error naming the path and the cause; nothing of this call is left
// behind then (a DIR it created is removed again when empty).
std::vector<PackedFile> write_pack(const GpuData& gpu, const std::string& dir, const std::string& name,
                                   const std::vector<PackFormat>& formats);

// The project.godot of the Godot project that holds `dir` (dir itself or an ancestor; dir need not
// exist yet), or "" when there is none.
std::string godot_project_of(const std::string& dir);

// Reading packed files back (pack_read.cpp), as an engine's loader does: the JSON description and
// the binary it names must agree (format, layout_version, byte_order, vec4_count, size_bytes, and
// for the texture width 256 and height = ceil(vec4_count / 256)); the data's own header must name
// layout version 1 and vec4_count vectors, and every float must be finite. Returns the vec4 array
// (texels from vec4_count on dropped) with width, height and features set. Throws
// std::runtime_error "<what>: <field>: <value> ... expected ..." on the first disagreement; never
// reads past the bytes given. Inputs over 1 GiB are refused.
GpuData read_ubo(const std::string& json_text, const std::string& binary, const std::string& what = "ubo");
GpuData read_texture(const std::string& json_text, const std::string& raw, const std::string& what = "texture");

// NAME for an asset path: its file name without ".lcsn.json" (or ".json", or the last extension).
std::string pack_name_for(const std::string& asset_path);

}  // namespace lcsn
