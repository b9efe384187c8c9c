// lcsn packed files (pack.hpp; docs/asset-format.md, "Packed layouts").
#include "lcsn/pack.hpp"
#include "lcsn/temp_files.hpp"
#include "oiio_write.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>

#include <OpenImageIO/imageio.h>

#include "lcsn/specialize.hpp"
#include <nlohmann/json.hpp>

namespace lcsn {
namespace {

namespace L = gpu_layout;
namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

// Little-endian float32 bytes, whatever the host order.
void put_f32(std::string& out, float v) {
    uint32_t bits = 0;
    std::memcpy(&bits, &v, 4);
    for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((bits >> (8 * i)) & 0xffu));
}

// The shortest-enough decimal that reads back as the same float32 (9 significant digits).
std::string f32_text(float v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.9g", static_cast<double>(v));
    return b;
}

std::string n(long long v) { return std::to_string(v); }
int vec4_count(const GpuData& gpu) { return static_cast<int>(gpu.data.size()); }

// What the data needs from the shader's compile-time options.
Json needs_json(const GpuData& gpu) {
    Json j;
    j["LCSN_ENABLE_LRP"] = (gpu.features & L::kFeatureLrp) ? 1 : 0;
    j["LCSN_ENABLE_DENSITY_LAYERS"] = (gpu.features & L::kFeatureDensityLayers) ? 1 : 0;
    j["LCSN_ENABLE_DENSITY_MAPS"] = (gpu.features & L::kFeatureDensityMaps) ? 1 : 0;
    j["LCSN_ENABLE_FILTER_PER_IMPULSE"] = (gpu.features & L::kFeatureFilterPerImpulse) ? 1 : 0;
    j["LCSN_ENABLE_KERNEL_PER_IMPULSE"] = (gpu.features & L::kFeatureKernelPerImpulse) ? 1 : 0;
    j["LCSN_MAX_LAYERS"] = gpu.data.empty() ? 0 : static_cast<int>(gpu.data[L::kHeaderInfo].y);
    j["LCSN_MAX_IMPULSES"] = gpu.max_impulses;
    j["LCSN_MAX_GAUSSIANS"] = gpu.max_gaussians;
    j["LCSN_MAX_CELL_SPAN"] = gpu.max_cell_span;
    j["LCSN_MAX_SHAPES"] = gpu.max_shapes;
    j["LCSN_MAX_STRATA"] = gpu.max_strata;
    j["LCSN_MAX_COSINES"] = gpu.max_cosines;
    return j;
}

Json common_json(const GpuData& gpu, const char* format) {
    Json j;
    j["format"] = format;
    j["layout_version"] = L::kVersion;
    j["layout_spec"] = "docs/shaderlib.md section 4 (vec4 index by vec4 index); docs/asset-format.md, Packed layouts";
    j["scalar"] = "float32";
    j["byte_order"] = "little-endian";
    j["vec4_count"] = vec4_count(gpu);
    j["feature_bits"] = gpu.features;
    return j;
}

std::string block_decl(int size) {
    return "layout(std140) uniform lcsn_data_block {\n    highp vec4 lcsn_data[" + n(size) + "];\n};";
}

// ---- Godot text resources ----
std::string godot_string(const std::string& s) {
    std::string o = "\"";
    for (char c : s) {
        if (c == '"' || c == '\\') o.push_back('\\');
        o.push_back(c);
    }
    return o + "\"";
}

// ---- Writing ----
void split_extension(const std::string& path, std::string& stem, std::string& ext) {
    const size_t slash = path.find_last_of('/');
    const size_t dot = path.find_last_of('.');
    if (dot == std::string::npos || (slash != std::string::npos && dot < slash) ||
        dot == (slash == std::string::npos ? 0 : slash + 1)) {
        stem = path;
        ext.clear();
        return;
    }
    stem = path.substr(0, dot);
    ext = path.substr(dot);
}

// A new, empty temporary file next to `path`, tracked (lcsn/temp_files.hpp).
std::string create_temp(const std::string& path) {
    std::string stem, ext;
    split_extension(path, stem, ext);
    return create_temp_file(path, stem, ext);
}

void write_bytes(const std::string& tmp, const std::string& path, const std::string& bytes) {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
    f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    f.close();
    if (!f) throw std::runtime_error("cannot write " + path + ": write failed");
}

void write_exr(const std::string& tmp, const std::string& path, const GpuData& gpu) {
    const std::vector<float> texels = gpu_texture_texels(gpu);
    OIIO::ImageSpec spec(gpu.width, gpu.height, 4, OIIO::TypeDesc::FLOAT);
    spec.channelnames = {"R", "G", "B", "A"};
    spec.alpha_channel = -1;  // data, not colour: no alpha semantics
    spec.attribute("compression", "zip");  // lossless
    spec.attribute("Software", "lcsn pack");
    spec.attribute("lcsn:vec4_count", vec4_count(gpu));
    const std::string error = detail::oiio_write_float_image(tmp, spec, texels.data());
    if (!error.empty()) throw std::runtime_error("cannot write " + path + ": " + error);
}

}  // namespace

std::vector<PackFormat> parse_pack_formats(const std::string& text) {
    if (text == "ubo") return {PackFormat::Ubo};
    if (text == "texture") return {PackFormat::Texture};
    if (text == "godot") return {PackFormat::Godot};
    if (text == "godot3") return {PackFormat::Godot3};
    if (text == "godot-project") return {PackFormat::GodotProject};
    if (text == "glsl") return {PackFormat::Glsl};
    if (text == "glsl-es") return {PackFormat::GlslEs};
    if (text == "hlsl") return {PackFormat::Hlsl};
    if (text == "all")
        return {PackFormat::Ubo, PackFormat::Texture, PackFormat::Godot, PackFormat::Godot3, PackFormat::Glsl, PackFormat::GlslEs,
                PackFormat::Hlsl};
    throw std::invalid_argument("--format " + text +
                                ": expected ubo, texture, godot, godot3, godot-project, glsl, glsl-es, hlsl or all");
}

const char* to_string(PackFormat f) {
    switch (f) {
        case PackFormat::Ubo: return "ubo";
        case PackFormat::Texture: return "texture";
        case PackFormat::Godot: return "godot";
        case PackFormat::Godot3: return "godot3";
        case PackFormat::GodotProject: return "godot-project";
        case PackFormat::Glsl: return "glsl";
        case PackFormat::GlslEs: return "glsl-es";
        case PackFormat::Hlsl: return "hlsl";
    }
    return "?";
}

std::string ubo_binary(const GpuData& gpu) {
    std::string out;
    out.reserve(gpu.data.size() * 16);
    for (const glm::vec4& v : gpu.data)
        for (int c = 0; c < 4; ++c) put_f32(out, v[c]);
    return out;
}

std::string ubo_json(const GpuData& gpu, const std::string& name) {
    const int count = vec4_count(gpu);
    Json j = common_json(gpu, "lcsn-ubo");
    j["binary"] = name + ".ubo.bin";
    j["size_bytes"] = count * 16;
    Json block;
    block["name"] = "lcsn_data_block";
    block["layout"] = "std140";
    block["size_bytes"] = count * 16;
    block["binding_hint"] = 0;
    block["members"] = Json::array({Json{{"name", "lcsn_data"},
                                         {"type", "vec4"},
                                         {"offset", 0},
                                         {"array_length", count},
                                         {"array_stride", 16},
                                         {"matrix_stride", nullptr}}});
    block["glsl"] = block_decl(count);
    block["macros"] = Json{{"LCSN_DATA_TEXTURE", 0}, {"LCSN_DATA_BLOCK", 1}, {"LCSN_DATA_SIZE", count}};
    block["notes"] = "Bind the whole binary (size_bytes) as the uniform buffer of block lcsn_data_block, offset 0. "
                     "With a larger LCSN_DATA_SIZE, allocate 16 * LCSN_DATA_SIZE bytes and zero the rest.";
    j["uniform_block"] = block;
    Json arr;
    arr["name"] = "lcsn_data";
    arr["type"] = "vec4";
    arr["array_length"] = count;
    arr["array_stride"] = 16;
    arr["glsl"] = "uniform highp vec4 lcsn_data[" + n(count) + "];";
    arr["macros"] = Json{{"LCSN_DATA_TEXTURE", 0}, {"LCSN_DATA_BLOCK", 0}, {"LCSN_DATA_SIZE", count}};
    arr["notes"] = "glUniform4fv(location of lcsn_data, vec4_count, the binary as floats). Plain uniform arrays "
                   "above 224 (ES) / 256 (GL 3.3) vec4 are implementation-dependent: use the block or the texture.";
    j["uniform_array"] = arr;
    j["hlsl"] = Json{{"cbuffer", "lcsn_data_cb"}, {"register", "b0"}, {"macros", Json{{"LCSN_DATA_TEXTURE", 0}, {"LCSN_DATA_SIZE", count}}}};
    j["needs"] = needs_json(gpu);
    return j.dump(2) + "\n";
}

std::string texture_raw(const GpuData& gpu) {
    const std::vector<float> t = gpu_texture_texels(gpu);
    std::string out;
    out.reserve(t.size() * 4);
    for (float v : t) put_f32(out, v);
    return out;
}

std::string texture_json(const GpuData& gpu, const std::string& name, bool with_exr) {
    Json j = common_json(gpu, "lcsn-texture");
    j["raw"] = name + ".tex.f32";
    j["exr"] = with_exr ? Json(name + ".tex.exr") : Json(nullptr);
    j["width"] = gpu.width;
    j["height"] = gpu.height;
    j["channels"] = 4;
    j["texel_format"] = "RGBA32F";
    j["size_bytes"] = static_cast<long long>(gpu.width) * gpu.height * 16;
    j["texel_layout"] = "vec4 index i is texel (i % " + n(gpu.width) + ", i / " + n(gpu.width) +
                        "), x = R, y = G, z = B, w = A; texels from vec4_count on are 0";
    j["row_order"] = "row 0 (texel y = 0) first, in the raw file and in the EXR; upload without flipping";
    j["sampling"] = "texelFetch / Load only: nearest, no mipmaps, no filtering, no sRGB, no compression";
    j["gl"] = Json{{"internal_format", "GL_RGBA32F"}, {"format", "GL_RGBA"}, {"type", "GL_FLOAT"}};
    j["glsl"] = "uniform highp sampler2D lcsn_data_tex;";
    j["macros"] = Json{{"LCSN_DATA_TEXTURE", 1}, {"LCSN_DATA_WIDTH", gpu.width}};
    j["needs"] = needs_json(gpu);
    return j.dump(2) + "\n";
}

std::string godot_image_tres(const GpuData& gpu) {
    const std::string bytes = texture_raw(gpu);
    std::string o;
    o.reserve(bytes.size() * 4 + 512);
    o += "[gd_resource type=\"ImageTexture\" load_steps=2 format=3]\n\n";
    o += "[sub_resource type=\"Image\" id=\"Image_lcsn\"]\n";
    o += "data = {\n\"data\": PackedByteArray(";
    for (size_t i = 0; i < bytes.size(); ++i) {
        if (i) o += ", ";
        o += std::to_string(static_cast<unsigned>(static_cast<unsigned char>(bytes[i])));
    }
    o += "),\n\"format\": \"RGBAFloat\",\n\"height\": " + n(gpu.height) + ",\n\"mipmaps\": false,\n\"width\": " +
         n(gpu.width) + "\n}\n\n";
    o += "[resource]\nimage = SubResource(\"Image_lcsn\")\n";
    return o;
}

// The example material of the Godot formats: the value as albedo, the analytic normal as the normal
// map (normal_map: Godot 4's NORMAL_MAP or Godot 3's NORMALMAP). lcsn's y runs down like UV.y and
// Godot's normal maps are green-up (measured in Godot 4.6), so y flips.
std::string godot_example_fragment(const std::string& normal_map) {
    std::string o;
    o += "uniform float lcsn_uv_scale = 8.0;   // texture units per UV unit\n";
    o += "uniform float lcsn_bump = 0.02;      // height per value unit, texture units\n";
    o += "void fragment() {\n";
    o += "    vec3 e = lcsn_eval_uv(UV * lcsn_uv_scale);\n";
    o += "    ALBEDO = vec3(e.x);\n";
    o += "    vec3 nrm = lcsn_normal(e, lcsn_bump);\n";
    o += "    " + normal_map + " = vec3(nrm.x, -nrm.y, nrm.z) * 0.5 + 0.5;   // y down (lcsn) -> green up (Godot)\n";
    o += "}\n";
    return o;
}

std::string godot_material_tres(const GpuData& gpu, const std::string& name) {
    const int count = vec4_count(gpu);
    std::string code;
    code += "// lcsn pack: " + name + " (" + n(count) + " vec4 in the uniform array lcsn_data)\n";
    code += "shader_type spatial;\n";
    code += "#define LCSN_DATA_TEXTURE 0\n";
    code += "#define LCSN_DATA_SIZE " + n(count) + "\n";
    code += "#include \"res://addons/lcsn/lcsn.gdshaderinc\"\n";
    code += godot_example_fragment("NORMAL_MAP");
    std::string o;
    o += "[gd_resource type=\"ShaderMaterial\" load_steps=2 format=3]\n\n";
    o += "[sub_resource type=\"Shader\" id=\"Shader_lcsn\"]\n";
    o += "code = " + godot_string(code) + "\n\n";
    o += "[resource]\n";
    o += "shader = SubResource(\"Shader_lcsn\")\n";
    // A flat PackedFloat32Array, 4 floats per vec4: the one value type every Godot 4 (4.0 on) turns
    // into a vec4[] uniform. 4.0 to 4.2 give an untyped Array of Vector4 as zeros, and a
    // PackedVector4Array literal does not parse before 4.3.
    o += "shader_parameter/lcsn_data = PackedFloat32Array(";
    for (size_t i = 0; i < gpu.data.size(); ++i) {
        const glm::vec4& v = gpu.data[i];
        if (i) o += ", ";
        o += f32_text(v.x) + ", " + f32_text(v.y) + ", " + f32_text(v.z) + ", " + f32_text(v.w);
    }
    o += ")\n";
    return o;
}

const std::string& godot_generic_spatial() {
    static const std::string text =
#include "lcsn/godot_generic_spatial.inc"
        ;
    return text;
}

std::string godot_specialized_spatial(const GpuData& gpu, const std::string& name) {
    const std::string& generic = godot_generic_spatial();
    const std::string data_line = "#define LCSN_DATA_TEXTURE 1\n";
    const size_t body = generic.find("shader_type spatial;");
    const size_t at = generic.find(data_line);
    if (body == std::string::npos || at == std::string::npos || at < body)
        throw std::logic_error("the embedded lcsn_spatial.gdshader has no 'shader_type spatial;' followed by '" +
                               data_line.substr(0, data_line.size() - 1) + "' line");
    std::string o;
    o += "// lcsn pack: " + name + ", a ready SPECIALISED Godot 4 spatial shader: the addon's lcsn_spatial.gdshader\n";
    o += "// with this asset's structure as compile-time constants and its " + n(vec4_count(gpu)) +
         " vec4 of packed data as a constant\n";
    o += "// array, so there is no data file to bind: put it on a ShaderMaterial. Needs the addon at\n";
    o += "// res://addons/lcsn/ (it includes the library from there). The sliders, seed_offset included, are\n";
    o += "// lcsn_spatial.gdshader's (docs/integrations/godot.md section 3). Generated by `lcsn pack --format\n";
    o += "// godot-project` (specialize.hpp, docs/shaderlib.md section 9).\n";
    o += generic.substr(body, at - body);
    o += specialized_prelude(gpu, ShaderDialect::Godot);
    o += generic.substr(at + data_line.size());
    return o;
}

const std::string& godot3_library() {
    static const std::string text =
#include "lcsn/godot3_library.inc"
        ;
    return text;
}

std::string godot3_shader(const GpuData& gpu, const std::string& name) {
    // A complete spatial shader; users who write their own fragment() paste the library (or let
    // the addon's LcsnLoader.flatten() do it) instead. Godot 3 has no #include to point at.
    std::string o;
    o += "// lcsn pack: " + name + " (" + n(vec4_count(gpu)) + " vec4; the data texture lcsn_data_tex is " +
         name + ".tex.f32, 256 x " + n(gpu.height) + " RGBA32F,\n";
    o += "// loaded with res://addons/lcsn/lcsn_loader.gd: LcsnLoader.load_texture). Godot 3.2+, GLES3.\n";
    o += "shader_type spatial;\n\n";
    o += godot3_library();
    o += "\n// ---- Example: value as albedo, analytic normal (docs/integrations/godot3.md) ----\n";
    o += godot_example_fragment("NORMALMAP");
    return o;
}

std::string pack_name_for(const std::string& asset_path) {
    std::string base = fs::path(asset_path).filename().string();
    for (const char* suffix : {".lcsn.json", ".json"}) {
        const std::string s = suffix;
        if (base.size() > s.size() && base.compare(base.size() - s.size(), s.size(), s) == 0)
            return base.substr(0, base.size() - s.size());
    }
    const size_t dot = base.find_last_of('.');
    if (dot != std::string::npos && dot > 0) base = base.substr(0, dot);
    return base.empty() ? std::string("lcsn") : base;
}

std::string godot_project_of(const std::string& dir) {
    std::error_code ec;
    fs::path d = fs::absolute(fs::path(dir.empty() ? std::string(".") : dir), ec);
    if (ec) return std::string();
    // The nearest existing ancestor (DIR itself may not exist yet), then up to the root.
    while (!d.empty() && !fs::exists(d, ec)) {
        if (d == d.parent_path()) break;
        d = d.parent_path();
    }
    for (; !d.empty(); d = d.parent_path()) {
        if (fs::is_regular_file(d / "project.godot", ec)) return (d / "project.godot").string();
        if (d == d.parent_path()) break;
    }
    return std::string();
}

std::vector<PackedFile> write_pack(const GpuData& gpu, const std::string& dir, const std::string& name,
                                   const std::vector<PackFormat>& formats) {
    if (name.empty() || name.find('/') != std::string::npos)
        throw std::runtime_error("pack name \"" + name + "\": expected a file name without '/'");
    if (gpu.data.empty()) throw std::runtime_error("pack: no GPU data");
    // The directory: created when missing (parents too); removed again on failure if it was created.
    bool created = false;
    {
        std::error_code ec;
        const fs::path d(dir.empty() ? std::string(".") : dir);
        if (fs::exists(d, ec)) {
            if (!fs::is_directory(d, ec)) throw std::runtime_error("cannot write to " + dir + ": not a directory");
        } else {
            created = fs::create_directories(d, ec);
            if (ec || !fs::is_directory(d))
                throw std::runtime_error("cannot write to " + dir + ": cannot create the directory: " + ec.message());
        }
    }
    const std::string prefix = (dir.empty() ? std::string(".") : dir) + "/" + name;
    // Inside a Godot project Godot would import NAME.tex.exr as a (compressed, half) image: the
    // file a user would drag onto lcsn_data_tex, and the wrong one. It is left out there.
    const bool in_godot_project = !godot_project_of(dir).empty();
#ifdef LCSN_LEAN_NO_IMAGES
    const bool with_exr = false;   // the lean build writes no images (authoring/lean/README.md)
#else
    const bool with_exr = !in_godot_project;
#endif

    struct Pending {
        PackedFile file;
        std::string tmp;
        std::string bytes;   // empty for the EXR (written through OpenImageIO)
        bool exr = false;
    };
    std::vector<Pending> files;
    const auto add = [&](const std::string& kind, std::string bytes, bool exr = false) {
        for (const Pending& q : files)
            if (q.file.kind == kind) return;  // shared by two formats (tex.f32): written once
        Pending p;
        p.file.kind = kind;
        p.file.path = prefix + "." + kind;
        p.bytes = std::move(bytes);
        p.exr = exr;
        files.push_back(std::move(p));
    };
    // The specialised shader of a format, when it has one (file kind, dialect; or its text).
    const auto specialized_text = [&](const std::string& kind, const auto& make) {
        try {
            add(kind, make());
        } catch (const std::invalid_argument& e) {
            if (created) {
                std::error_code ec;
                fs::remove(fs::path(dir), ec);  // only removes an empty directory
            }
            throw std::runtime_error("cannot write " + prefix + "." + kind + ": " + e.what());
        }
    };
    const auto specialized = [&](const std::string& kind, ShaderDialect d) {
        specialized_text(kind, [&]() { return specialized_library(gpu, d, name); });
    };
    for (PackFormat f : formats) {
        if (f == PackFormat::Glsl) {
            specialized("glsl", ShaderDialect::Glsl);
        } else if (f == PackFormat::GlslEs) {
            specialized("es.glsl", ShaderDialect::GlslEs);
        } else if (f == PackFormat::Hlsl) {
            specialized("hlsl", ShaderDialect::Hlsl);
        } else if (f == PackFormat::Ubo) {
            add("ubo.bin", ubo_binary(gpu));
            add("ubo.json", ubo_json(gpu, name));
        } else if (f == PackFormat::Texture) {
            add("tex.f32", texture_raw(gpu));
            add("tex.json", texture_json(gpu, name, with_exr));
            if (with_exr) add("tex.exr", std::string(), true);
        } else if (f == PackFormat::Godot) {
            add("image.tres", godot_image_tres(gpu));
            add("material.tres", godot_material_tres(gpu, name));
            specialized("gdshaderinc", ShaderDialect::Godot);
        } else if (f == PackFormat::GodotProject) {
            add("image.tres", godot_image_tres(gpu));
            add("material.tres", godot_material_tres(gpu, name));
            add("tex.f32", texture_raw(gpu));
            add("tex.json", texture_json(gpu, name, false));
            specialized_text("gdshader", [&]() { return godot_specialized_spatial(gpu, name); });
        } else {
            add("tex.f32", texture_raw(gpu));
            add("godot3.shader", godot3_shader(gpu, name));
            specialized("godot3.glsl", ShaderDialect::Godot3);
        }
    }

    size_t renamed = 0;
    const auto cleanup = [&]() {
        for (size_t i = 0; i < files.size(); ++i) {
            if (i < renamed) std::remove(files[i].file.path.c_str());
            else if (!files[i].tmp.empty()) std::remove(files[i].tmp.c_str());
            untrack_temp_file(files[i].tmp);
            untrack_temp_file(files[i].file.path);
        }
        if (created) {
            std::error_code ec;
            fs::remove(fs::path(dir), ec);  // only removes an empty directory
        }
    };
    try {
        for (Pending& p : files) {
            p.tmp = create_temp(p.file.path);
            if (p.exr) write_exr(p.tmp, p.file.path, gpu);
            else write_bytes(p.tmp, p.file.path, p.bytes);
        }
        for (Pending& p : files) {
            // Until every file is in place, an interruption removes the ones already renamed too.
            track_temp_file(p.file.path);
            if (std::rename(p.tmp.c_str(), p.file.path.c_str()) != 0) {
                untrack_temp_file(p.file.path);
                throw std::runtime_error("cannot write " + p.file.path + ": " + std::strerror(errno));
            }
            untrack_temp_file(p.tmp);
            ++renamed;
        }
    } catch (...) {
        cleanup();
        throw;
    }
    for (Pending& p : files) untrack_temp_file(p.file.path);
    std::vector<PackedFile> out;
    for (Pending& p : files) {
        std::error_code ec;
        const auto size = fs::file_size(p.file.path, ec);
        p.file.bytes = ec ? 0 : static_cast<uint64_t>(size);
        out.push_back(p.file);
    }
    return out;
}

}  // namespace lcsn
