// `lcsn validate ASSET...`: each asset read, validated, compiled and packed for the shaders (nothing
// written). One line per asset; the first problem of an invalid one names the file, the field and
// what was expected. Parses its own arguments. Exit status: 0 all valid, 1 any invalid, 2 bad usage.
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "lcsn/asset.hpp"
#include "lcsn/compiled.hpp"
#include "lcsn/gpu_pack.hpp"

namespace lcsn::cli {

int cmd_validate(int argc, char** argv);

int cmd_validate(int argc, char** argv) {
    CLI::App app{"Validate assets: read, check every field, compile and pack for the shaders; write nothing.",
                 "lcsn validate"};
    std::vector<std::string> assets;
    bool json = false;
    app.add_option("asset", assets, "The .lcsn.json assets")->required();
    app.add_flag("--json", json, "Print one JSON line per asset on stdout");
    app.footer("Exit status: 0 every asset valid, 1 an asset is invalid, 2 bad usage.");
    if (const int exit_code = parse_command_line(app, argc, argv, "validate"); exit_code >= 0) return exit_code;
    int rc = kExitOk;
    for (const std::string& asset : assets) {
        nlohmann::ordered_json j;
        j["command"] = "validate";
        j["asset"] = asset;
        try {
            const CompiledTexture tex = compile(load_asset(asset));
            GpuData gpu;
            try {
                gpu = pack_gpu_data(tex);
            } catch (const std::invalid_argument& e) {
                throw InputError(asset + ": " + e.what());
            }
            j["valid"] = true;
            j["layers"] = tex.layers.size();
            j["vec4_count"] = gpu.data.size();
            if (json) std::cout << j.dump() << "\n";
            else std::cout << "ok " << asset << ": " << tex.layers.size() << " layers, " << gpu.data.size() << " vec4 packed\n";
        } catch (const std::exception& e) {
            rc = kExitInput;
            j["valid"] = false;
            j["error"] = e.what();
            if (json) std::cout << j.dump() << "\n";
            std::cerr << "lcsn validate: error: " << e.what() << "\n";
        }
    }
    return rc;
}

}  // namespace lcsn::cli
