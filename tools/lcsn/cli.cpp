// Shared by the full and the lean `lcsn` (tools/lean/main.cpp).
#include <iostream>

#include <CLI/CLI.hpp>

#include "cli.hpp"

namespace lcsn::cli {

int parse_command_line(CLI::App& app, int argc, char** argv, const std::string& name) {
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp&) {
        std::cout << app.help();
        return kExitOk;
    } catch (const CLI::ParseError& e) {
        std::cerr << "lcsn " << name << ": error: " << e.what() << "\n\n" << app.help();
        return kExitUsage;
    }
    return -1;
}

}  // namespace lcsn::cli
