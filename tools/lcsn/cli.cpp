// The command-line helpers shared by the full and the lean `lcsn` (tools/lean/main.cpp): argument
// parsing, the error-to-exit-code mapping and the commands' one-line summaries.
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <map>
#include <string>

#include <CLI/CLI.hpp>

#include "cli.hpp"
#include "lcsn/render.hpp"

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


std::string command_summary(const std::string& name) {
    static const std::map<std::string, std::string> summaries = {
        {"render", "Render an asset to an image file (PNG, EXR, TIFF)"},
        {"info", "Summarise an asset: layers, kernels, statistics and cost"},
        {"bench", "Measure rendering speed on the standard configurations"},
        {"fit", "Fit an asset to an example image (by-example authoring)"},
        {"compare", "Compare two texture images: spectrum, histogram and autocorrelation metrics"},
        {"pack", "Pack an asset's GPU data into a uniform buffer, a data texture and Godot resources"},
        {"validate", "Validate assets (read, check, compile, pack; write nothing)"},
        {"serve", "Serve the web editor on 127.0.0.1 (validation and packing by this build)"},
    };
    const auto it = summaries.find(name);
    return it == summaries.end() ? std::string() : it->second;
}

}  // namespace lcsn::cli
