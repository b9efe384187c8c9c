// `lcsn pack ASSET -o DIR --format ubo|texture|godot|godot3|all`: the asset's GPU data (docs/shaderlib.md §4)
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
                 "resources, a flattened Godot 3 shader. Layouts: docs/asset-format.md, \"Packed layouts\".",
                 "lcsn pack"};
    std::string asset, dir, format = "all", name;
    bool json = false, describe = false;
    app.add_option("asset", asset, "The .lcsn.json asset")->required();
    app.add_option("-o,--output", dir, "Output directory (created when missing)")->required();
    app.add_option("--format", format,
                   "ubo (NAME.ubo.bin + NAME.ubo.json), texture (NAME.tex.f32 + NAME.tex.json + NAME.tex.exr), "
                   "godot (NAME.image.tres + NAME.material.tres), godot3 (NAME.tex.f32 + NAME.godot3.shader) "
                   "or all (default: every file, NAME.tex.f32 once)")
        ->check(CLI::IsMember({"ubo", "texture", "godot", "godot3", "all"}));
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
            std::cout << j.dump() << "\n";
        } else {
            std::cout << "pack " << asset << ": " << gpu.data.size() << " vec4 (" << gpu.data.size() * 16
                      << " bytes), texture " << gpu.width << "x" << gpu.height << "\n";
            for (const PackedFile& f : files) std::cout << "  " << f.path << "  " << f.bytes << " bytes\n";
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
