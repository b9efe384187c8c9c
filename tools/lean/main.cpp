// The lean `lcsn` (cmake -DLCSN_LEAN=ON, docs/building.md): validate, info and pack, the same code
// as the full tool's commands (tools/lcsn/cmd_*.cpp), built from C++17 and header-only libraries.
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "../lcsn/cli.hpp"
#include "lcsn/temp_files.hpp"

#ifndef LCSN_VERSION
#define LCSN_VERSION "0.1.0"
#endif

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

}  // namespace

int main(int argc, char** argv) {
    lcsn::remove_temp_files_on_interrupt();  // Ctrl-C leaves no temporary file (lcsn/temp_files.hpp)
    const std::string cmd = argc >= 2 ? argv[1] : "";
    if (cmd == "validate") return cmd_validate(argc - 1, argv + 1);
    if (cmd == "info") return cmd_info(argc - 1, argv + 1);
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
