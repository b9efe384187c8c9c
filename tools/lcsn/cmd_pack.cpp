// `lcsn pack ASSET -o DIR --format ubo|texture|godot|godot3|godot-project|glsl|glsl-es|hlsl|all`: the asset's GPU data (docs/shaderlib.md §4)
// written as files an engine loads as they are (docs/asset-format.md, "Packed layouts";
// authoring/include/lcsn/pack.hpp). Parses its own arguments. Exit status: 0 success, 1 bad input
// (invalid asset, data the shader cannot evaluate, unwritable DIR), 2 bad usage.
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "lcsn/asset.hpp"
#include "lcsn/compiled.hpp"
#include "lcsn/gpu_pack.hpp"
#include "lcsn/pack.hpp"

namespace lcsn::cli {

int cmd_pack(int argc, char** argv) {
    CLI::App app{"Pack an asset's GPU data (the vec4 array the shader library reads through lcsn_fetch) into "
                 "files an engine loads as they are: a std140 uniform buffer, an RGBA32F data texture, Godot 4 "
                 "resources, a flattened Godot 3 shader, or a shader specialised to the asset (GLSL, GLSL ES, HLSL, Godot 4, "
                 "Godot 3). Layouts: docs/asset-format.md, \"Packed layouts\".",
                 "lcsn pack"};
    std::string asset, dir, format = "all", name;
    bool json = false, describe = false;
    app.add_option("asset", asset, "The .lcsn.json asset")->required();
    app.add_option("-o,--output", dir, "Output directory (created when missing)")->required();
    app.add_option("--format", format,
                   "ubo (NAME.ubo.bin + NAME.ubo.json), texture (NAME.tex.f32 + NAME.tex.json + NAME.tex.exr; "
                   "no EXR inside a Godot project), godot (NAME.image.tres + NAME.material.tres + the specialised "
                   "NAME.gdshaderinc), godot3 (NAME.tex.f32 + NAME.godot3.shader + the specialised NAME.godot3.glsl), "
                   "godot-project (NAME.image.tres + NAME.material.tres + NAME.tex.f32 + NAME.tex.json + a ready "
                   "specialised NAME.gdshader; no EXR), the specialised shader alone: glsl (NAME.glsl), glsl-es "
                   "(NAME.es.glsl), hlsl (NAME.hlsl); or all (default: every format but godot-project, "
                   "NAME.tex.f32 once). A specialised shader holds the asset's data and structure as constants "
                   "(docs/shaderlib.md section 9)")
        ->check(CLI::IsMember({"ubo", "texture", "godot", "godot3", "godot-project", "glsl", "glsl-es", "hlsl", "all"}));
    app.add_option("--name", name, "Base name NAME of the files (default: the asset's file name without .lcsn.json)");
    app.add_flag("--json", json, "Print one JSON line on stdout: the files written and their sizes");
    app.add_flag("--describe", describe, "Also print the packed array field by field on stdout (not with --json)");
    app.footer("Writes every file to a temporary file first, then renames; on any error nothing is left behind.\n"
               "Exit status: 0 success, 1 bad input (invalid asset, unwritable directory), 2 bad usage.");
    if (const int exit_code = parse_command_line(app, argc, argv, "pack"); exit_code >= 0) return exit_code;
    try {
        if (name.empty()) name = pack_name_for(asset);
        if (name.find('/') != std::string::npos)
            throw UsageError("--name " + name + ": expected a file name without '/'");
        const std::vector<PackFormat> formats = parse_pack_formats(format);
        const Texture model = load_asset(asset);  // AssetError: the validator's message
        const CompiledTexture tex = compile(model);
        GpuData gpu;
        try {
            gpu = pack_gpu_data(tex);
        } catch (const std::invalid_argument& e) {
            throw InputError(asset + ": " + e.what());
        }
        const std::vector<PackedFile> files = write_pack(gpu, dir, name, formats);
        std::string exr_note;   // --format texture without its EXR: why
        bool has_exr = false;
        for (const PackedFile& f : files) has_exr = has_exr || f.kind == "tex.exr";
        for (PackFormat f : formats)
            if (f == PackFormat::Texture && !has_exr)
                exr_note = name + ".tex.exr not written: " +
                           (godot_project_of(dir).empty()
                                ? std::string("this lean build writes no images")
                                : dir + " is inside the Godot project " + godot_project_of(dir) +
                                      " (Godot would import it as a compressed image)");
        uint64_t total = 0;
        for (const PackedFile& f : files) total += f.bytes;
        if (json) {
            nlohmann::ordered_json j;
            j["command"] = "pack";
            j["asset"] = asset;
            j["dir"] = dir;
            j["name"] = name;
            j["format"] = format;
            j["vec4_count"] = gpu.data.size();
            j["texture_size"] = {gpu.width, gpu.height};
            nlohmann::ordered_json list = nlohmann::ordered_json::array();
            for (const PackedFile& f : files) list.push_back({{"path", f.path}, {"kind", f.kind}, {"bytes", f.bytes}});
            j["files"] = list;
            j["total_bytes"] = total;
            if (!exr_note.empty()) j["note"] = exr_note;
            std::cout << j.dump() << "\n";
        } else {
            std::cout << "pack " << asset << ": " << gpu.data.size() << " vec4 (" << gpu.data.size() * 16
                      << " bytes), texture " << gpu.width << "x" << gpu.height << "\n";
            for (const PackedFile& f : files) std::cout << "  " << f.path << "  " << f.bytes << " bytes\n";
            if (!exr_note.empty()) std::cout << "  (" << exr_note << ")\n";
            if (describe) std::cout << describe_gpu_data(gpu);
        }
        return kExitOk;
    } catch (const UsageError& e) {
        std::cerr << "lcsn pack: error: " << e.what() << "\n\n" << app.help();
        return kExitUsage;
    } catch (const std::exception& e) {
        std::cerr << "lcsn pack: error: " << e.what() << "\n";
        return kExitInput;
    }
}

}  // namespace lcsn::cli
