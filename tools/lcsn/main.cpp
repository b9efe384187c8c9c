// `lcsn`: render, inspect and benchmark Locally Controlled Spot Noise assets.
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <sstream>
#include <string>

#include <CLI/CLI.hpp>

#include "cli.hpp"
#include "lcsn/temp_files.hpp"
#include "lcsn/render.hpp"

// The project version (CMakeLists.txt project(lcsn VERSION ...)); the build may pass it in.
#ifndef LCSN_VERSION
#define LCSN_VERSION "0.1.0"
#endif

namespace lcsn::cli {

const std::vector<Command>& commands() {
    static const std::vector<Command> list = {
        {"render", cmd_render},
        {"info", cmd_info},
        {"bench", cmd_bench},
        {"fit", cmd_fit},
        {"compare", cmd_compare},
        {"pack", cmd_pack},
        {"validate", cmd_validate},
        {"serve", cmd_serve},
    };
    return list;
}

}  // namespace lcsn::cli

namespace {

using namespace lcsn::cli;

const Command* find_command(const std::string& name) {
    for (const Command& c : commands())
        if (name == c.name) return &c;
    return nullptr;
}

}  // namespace

// `lcsn COMMAND ...` runs the command (which parses the rest itself). Everything else is the top level:
// --help, --version, `help [COMMAND]`, or an error.
int main(int argc, char** argv) {
    lcsn::remove_temp_files_on_interrupt();  // Ctrl-C leaves no temporary file (lcsn/temp_files.hpp)
    if (argc >= 2)
        if (const Command* c = find_command(argv[1])) return c->run(argc - 1, argv + 1);

    CLI::App app{"lcsn " LCSN_VERSION ": Locally Controlled Spot Noise (Pavie et al., WSCG 2016): render, inspect "
                 "and benchmark .lcsn.json texture assets.",
                 "lcsn"};
    app.footer(kMainFooter);
    bool version = false;
    app.add_flag("--version", version, "Print the version and exit");
    // Listed for the help text: each command parses its own arguments (dispatched above).
    for (const Command& c : commands()) app.add_subcommand(c.name, command_summary(c.name))->allow_extras();
    std::string help_topic;
    CLI::App* help = app.add_subcommand("help", "Show this help, or a command's help: lcsn help COMMAND");
    help->add_option("command", help_topic, "render, info, bench, fit, compare, pack, validate or serve");

    // `lcsn help [COMMAND]`: CLI11 would take COMMAND for the subcommand itself.
    if (argc >= 2 && std::string(argv[1]) == "help") {
        if (argc == 2) {
            std::cout << app.help();
            return kExitOk;
        }
        if (const Command* c = argc == 3 ? find_command(argv[2]) : nullptr) {  // forward `--help`
            char help_flag[] = "--help";
            char* forwarded[] = {argv[2], help_flag, nullptr};
            return c->run(2, forwarded);
        }
        std::cerr << "lcsn: error: 'help' takes one of: render, info, bench, fit, compare, pack, validate, serve\n\n" << app.help();
        return kExitUsage;
    }
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp&) {
        std::cout << app.help();
        return kExitOk;
    } catch (const CLI::CallForAllHelp&) {
        std::cout << app.help("", CLI::AppFormatMode::All);
        return kExitOk;
    } catch (const CLI::ParseError& e) {
        std::cerr << "lcsn: error: " << e.what() << "\n\n" << app.help();
        return kExitUsage;
    }
    if (version) {
        std::cout << "lcsn " << LCSN_VERSION << "\n";
        return kExitOk;
    }
    if (help->parsed()) {  // only reached through options, e.g. `lcsn --version help`
        std::cout << app.help();
        return kExitOk;
    }
    std::cerr << "lcsn: error: a command is required\n\n" << app.help();
    return kExitUsage;
}
