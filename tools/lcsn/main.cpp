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
#include "lcsn/render.hpp"

// The project version (CMakeLists.txt project(lcsn VERSION ...)); the build may pass it in.
#ifndef LCSN_VERSION
#define LCSN_VERSION "0.1.0"
#endif

namespace lcsn::cli {

glm::ivec2 parse_size(const std::string& text, const std::string& option) {
    const size_t x = text.find_first_of("xX");
    const auto digits = [](const std::string& s) {
        if (s.empty()) return false;
        for (char c : s)
            if (c < '0' || c > '9') return false;
        return true;
    };
    if (x == std::string::npos || !digits(text.substr(0, x)) || !digits(text.substr(x + 1)))
        throw UsageError(option + " " + text + ": expected WIDTHxHEIGHT, e.g. 512x512");
    const auto side = [&](const std::string& s) {
        errno = 0;
        const unsigned long long v = std::strtoull(s.c_str(), nullptr, 10);
        if (errno == ERANGE || v > 2147483647ull)
            throw InputError(option + " " + text + ": each side must be in 1..65536");
        return static_cast<int>(v);
    };
    return glm::ivec2(side(text.substr(0, x)), side(text.substr(x + 1)));
}

glm::dvec2 parse_pair(const std::string& text, const std::string& option) {
    const size_t comma = text.find(',');
    const auto number = [&](const std::string& s) {
        if (s.empty()) throw UsageError(option + " " + text + ": expected X,Y, e.g. 0,0");
        char* end = nullptr;
        const double v = std::strtod(s.c_str(), &end);
        if (end != s.c_str() + s.size() || !std::isfinite(v))
            throw UsageError(option + " " + text + ": expected two finite numbers X,Y, e.g. 0,0");
        return v;
    };
    if (comma == std::string::npos) throw UsageError(option + " " + text + ": expected X,Y, e.g. 0,0");
    return glm::dvec2(number(text.substr(0, comma)), number(text.substr(comma + 1)));
}

void check_size(glm::ivec2 size, const std::string& option) {
    try {
        check_render_size(size.x, size.y);
    } catch (const std::invalid_argument& e) {
        throw InputError(option + ": " + e.what());
    }
}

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

const char* const kMainFooter =
    "Exit status: 0 success, 1 bad input (asset, files, values out of range), 2 bad usage.\n"
    "Run 'lcsn help COMMAND' or 'lcsn COMMAND --help' for a command's options.\n";

const std::vector<Command>& commands() {
    static const std::vector<Command> list = {
        {"render", "Render an asset to an image file (PNG, EXR, TIFF)", cmd_render},
        {"info", "Summarise an asset: layers, kernels, statistics and cost", cmd_info},
        {"bench", "Measure rendering speed on the standard configurations", cmd_bench},
        {"fit", "Fit an asset to an example image (by-example authoring)", cmd_fit},
        {"compare", "Compare two texture images: spectrum, histogram and autocorrelation metrics", cmd_compare},
        {"pack", "Pack an asset's GPU data into a uniform buffer, a data texture and Godot resources", cmd_pack},
        {"serve", "Serve the web editor on 127.0.0.1 (validation and packing by this build)", cmd_serve},
    };
    return list;
}

std::string command_summary(const std::string& name) {
    for (const Command& c : commands())
        if (name == c.name) return c.summary;
    return "";
}

int run_command(CLI::App& app, const std::string& name, const std::function<int()>& body) {
    try {
        return body();
    } catch (const UsageError& e) {
        std::cerr << "lcsn " << name << ": error: " << e.what() << "\n\n" << app.help();
        return kExitUsage;
    } catch (const std::exception& e) {
        std::cerr << "lcsn " << name << ": error: " << e.what() << "\n";
        return kExitInput;
    }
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
    if (argc >= 2)
        if (const Command* c = find_command(argv[1])) return c->run(argc - 1, argv + 1);

    CLI::App app{"lcsn " LCSN_VERSION ": Locally Controlled Spot Noise (Pavie et al., WSCG 2016): render, inspect "
                 "and benchmark .lcsn.json texture assets.",
                 "lcsn"};
    app.footer(kMainFooter);
    bool version = false;
    app.add_flag("--version", version, "Print the version and exit");
    // Listed for the help text: each command parses its own arguments (dispatched above).
    for (const Command& c : commands()) app.add_subcommand(c.name, c.summary)->allow_extras();
    std::string help_topic;
    CLI::App* help = app.add_subcommand("help", "Show this help, or a command's help: lcsn help COMMAND");
    help->add_option("command", help_topic, "render, info, bench, fit, compare, pack or serve");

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
        std::cerr << "lcsn: error: 'help' takes one of: render, info, bench, fit, compare, pack, serve\n\n" << app.help();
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
