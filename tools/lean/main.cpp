// The lean `lcsn` (cmake -DLCSN_LEAN=ON, docs/building.md): validate, info and pack, the same code
// as the full tool's commands (tools/lcsn/cmd_*.cpp), built from C++17 and header-only libraries.
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "../lcsn/cli.hpp"

#ifndef LCSN_VERSION
#define LCSN_VERSION "0.1.0"
#endif

namespace lcsn::cli {
int cmd_pack(int argc, char** argv);      // cmd_pack.cpp
int cmd_validate(int argc, char** argv);  // cmd_validate.cpp
}  // namespace lcsn::cli

namespace {

using namespace lcsn::cli;

const char* kUsage =
    "lcsn " LCSN_VERSION " (lean build: validate, info, pack)\n"
    "Usage: lcsn COMMAND ...\n"
    "  validate ASSET... [--json]        read, check, compile and pack assets; write nothing\n"
    "  info ASSET [--json]               layers, kernels, statistics and cost per pixel\n"
    "  pack ASSET -o DIR [--format F]    GPU data and specialised shaders for the engines (lcsn pack --help)\n"
    "  --version\n"
    "The full build adds render, bench, fit, compare and serve (docs/building.md).\n"
    "Exit status: 0 success, 1 bad input, 2 bad usage.\n";

int info(int argc, char** argv) {
    CLI::App app{"Summarise an asset: layers, kernels, statistics and cost", "lcsn info"};
    InfoArgs ia;
    app.add_option("asset", ia.asset, "The .lcsn.json asset")->required();
    app.add_flag("--json", ia.json, "Print one JSON object on one line on stdout");
    if (const int exit_code = parse_command_line(app, argc, argv, "info"); exit_code >= 0) return exit_code;
    try {
        return cmd_info(ia);
    } catch (const UsageError& e) {
        std::cerr << "lcsn info: error: " << e.what() << "\n\n" << app.help();
        return kExitUsage;
    } catch (const std::exception& e) {
        std::cerr << "lcsn info: error: " << e.what() << "\n";
        return kExitInput;
    }
}

}  // namespace

int main(int argc, char** argv) {
    const std::string cmd = argc >= 2 ? argv[1] : "";
    if (cmd == "validate") return cmd_validate(argc - 1, argv + 1);
    if (cmd == "info") return info(argc - 1, argv + 1);
    if (cmd == "pack") return cmd_pack(argc - 1, argv + 1);
    if (cmd == "--version") {
        std::cout << "lcsn " << LCSN_VERSION << " (lean)\n";
        return kExitOk;
    }
    if (cmd == "help" || cmd == "--help" || cmd == "-h") {
        std::cout << kUsage;
        return kExitOk;
    }
    std::cerr << "lcsn: error: " << (cmd.empty() ? std::string("a command is required") : "unknown command '" + cmd + "'")
              << " (this lean build has validate, info and pack)\n\n" << kUsage;
    return kExitUsage;
}
