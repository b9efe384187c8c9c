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

}  // namespace lcsn::cli

namespace {

using namespace lcsn::cli;

std::string fmt_double(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
}

}  // namespace

namespace lcsn::cli { int cmd_fit(int argc, char** argv); int cmd_compare(int argc, char** argv); }  // cmd_fit.cpp, cmd_compare.cpp
namespace lcsn::cli { int cmd_pack(int argc, char** argv); }  // cmd_pack.cpp
namespace lcsn::cli { int cmd_render(const RenderArgs& args, const std::string& backend); }  // cmd_render.cpp
int main(int argc, char** argv) {
    lcsn::remove_temp_files_on_interrupt();  // Ctrl-C leaves no temporary file (lcsn/temp_files.hpp)
    if (argc >= 2 && std::string(argv[1]) == "fit") return lcsn::cli::cmd_fit(argc - 1, argv + 1);
    if (argc >= 2 && std::string(argv[1]) == "compare") return lcsn::cli::cmd_compare(argc - 1, argv + 1);
    if (argc >= 2 && std::string(argv[1]) == "pack") return lcsn::cli::cmd_pack(argc - 1, argv + 1);
    if (argc >= 2 && std::string(argv[1]) == "serve") return lcsn::cli::cmd_serve(argc - 1, argv + 1);
    const lcsn::RenderParams defaults;
    CLI::App app{"lcsn " LCSN_VERSION ": Locally Controlled Spot Noise (Pavie et al., WSCG 2016): render, inspect "
                 "and benchmark .lcsn.json texture assets.",
                 "lcsn"};
    app.footer("Exit status: 0 success, 1 bad input (asset, files, values out of range), 2 bad usage.\n"
               "Run 'lcsn help COMMAND' or 'lcsn COMMAND --help' for a command's options.\n");
    bool version = false;
    app.add_flag("--version", version, "Print the version and exit");

    // ---- render ----
    RenderArgs ra;
    std::string render_backend = "cpu";
    CLI::App* render = app.add_subcommand("render", "Render an asset to an image file (PNG, EXR, TIFF)");
    render->add_option("asset", ra.asset, "The .lcsn.json asset")->required();
    render->add_option("-o,--output", ra.output, "Output image: .png, .exr, .tif or .tiff")->required();
    render->add_option("--size", ra.size,
                       "Image size WxH in pixels (default " + std::to_string(defaults.width) + "x" +
                           std::to_string(defaults.height) + ")");
    render->add_option("--origin", ra.origin,
                       "Texture point X,Y at the image's top-left corner (default " + fmt_double(defaults.origin.x) +
                           "," + fmt_double(defaults.origin.y) + "); negative values: --origin=-4,2");
    render->add_option("--scale", ra.scale,
                       "Texture units per pixel (default " + fmt_double(defaults.scale) + ")");
    render->add_option("--channel", ra.channel, "value (1 channel), gradient (2) or normal (3); default value")
        ->check(CLI::IsMember({"value", "gradient", "normal"}));
    render->add_option("--bump", ra.bump, "Normal channel: bump strength (default " + fmt_double(defaults.bump) + ")");
    render->add_option("--bits", ra.bits,
                       "Bits per channel: PNG 8 (default) | 16; TIFF 8 (default) | 16 | 32 (float); "
                       "EXR 16 (half) | 32 (float, default)")
        ->check(CLI::IsMember({8, 16, 32}));
    render->add_option("--gradient-scale", ra.gradient_scale,
                       "Gradient channel in PNG/TIFF integer formats: stored as 0.5 + S * g; "
                       "default 0 = 0.5 / max |g| of the image (reported)");
    render->add_option("--threads", ra.threads, "Worker threads (default 0 = all hardware threads)")
        ->check(CLI::Range(0, 4096));
    render->add_flag("--json", ra.json, "Print one JSON line of results on stdout");
    render->add_option("--backend", render_backend,
                       "cpu (default: the splat renderer) or gl (the GLSL shader library on a headless EGL context)")
        ->check(CLI::IsMember({"cpu", "gl"}));
    render->add_flag("--reference", ra.reference,
                     "Evaluate every pixel with the point evaluator (slow reference) instead of splatting");

    // ---- info ----
    InfoArgs ia;
    CLI::App* info = app.add_subcommand("info", "Summarise an asset: layers, kernels, statistics and cost");
    info->add_option("asset", ia.asset, "The .lcsn.json asset")->required();
    info->add_flag("--json", ia.json, "Print one JSON object on one line on stdout");

    // ---- bench ----
    BenchArgs ba;
    CLI::App* bench = app.add_subcommand("bench", "Measure rendering speed on the standard configurations");
    bench->add_option("--backend", ba.backend, "Backend to measure: cpu or gl")->required();
    bench->add_option("--size", ba.size, "Image size WxH in pixels (default 1024x1024)");
    bench->add_option("--threads", ba.threads, "Worker threads (default 0 = all hardware threads)")
        ->check(CLI::Range(0, 4096));
    bench->add_option("--repeat", ba.repeat, "Runs per configuration; the best is reported (default 3)")
        ->check(CLI::Range(1, 1000));
    bench->add_flag("--json", ba.json, "Print one JSON object per configuration, one per line, on stdout");

    // ---- fit, compare, pack, serve: listed for the help text; dispatched to their own parsers above ----
    app.add_subcommand("fit", "Fit an asset to an example image (by-example authoring)")->allow_extras();
    app.add_subcommand("compare", "Compare two texture images: spectrum, histogram and autocorrelation metrics")
        ->allow_extras();
    app.add_subcommand("pack", "Pack an asset's GPU data into a uniform buffer, a data texture and Godot resources")->allow_extras();
    app.add_subcommand("serve", "Serve the web editor on 127.0.0.1 (validation and packing by this build)")->allow_extras();

    // ---- help ----
    // Listed for the help text; main() handles `lcsn help [COMMAND]` before parsing.
    std::string help_topic;
    CLI::App* help = app.add_subcommand("help", "Show this help, or a command's help: lcsn help COMMAND");
    help->add_option("command", help_topic, "render, info, bench, fit, compare, pack or serve");

    // Subcommand help names the command in full ("Usage: lcsn render ...").
    const auto sub_help = [](CLI::App* sub) {
        std::string h = sub->help();
        const std::string from = "Usage: " + sub->get_name(), to = "Usage: lcsn " + sub->get_name();
        if (const size_t at = h.find(from); at != std::string::npos) h.replace(at, from.size(), to);
        return h;
    };
    const auto usage_of = [&](CLI::App* sub) { return sub ? sub_help(sub) : app.help(); };

    // `lcsn help [COMMAND]` is handled here: CLI11 would take COMMAND for the subcommand itself.
    if (argc >= 2 && std::string(argv[1]) == "help") {
        if (argc == 2) {
            std::cout << app.help();
            return kExitOk;
        }
        for (CLI::App* s : {render, info, bench})
            if (argc == 3 && s->get_name() == argv[2]) {
                std::cout << sub_help(s);
                return kExitOk;
            }
        if (argc == 3) {  // commands with their own parsers: forward `--help`
            const std::string topic = argv[2];
            char help_flag[] = "--help";
            char* forwarded[] = {argv[2], help_flag, nullptr};
            if (topic == "fit") return lcsn::cli::cmd_fit(2, forwarded);
            if (topic == "compare") return lcsn::cli::cmd_compare(2, forwarded);
            if (topic == "pack") return lcsn::cli::cmd_pack(2, forwarded);
            if (topic == "serve") return lcsn::cli::cmd_serve(2, forwarded);
        }
        std::cerr << "lcsn: error: 'help' takes one of: render, info, bench, fit, compare, pack, serve\n\n" << app.help();
        return kExitUsage;
    }
    CLI::App* parsed = nullptr;
    try {
        app.parse(argc, argv);
        for (CLI::App* s : {render, info, bench, help})
            if (s->parsed()) parsed = s;
    } catch (const CLI::CallForHelp&) {
        CLI::App* sel = nullptr;
        for (CLI::App* s : {render, info, bench})
            if (s->parsed()) sel = s;
        std::cout << usage_of(sel);
        return kExitOk;
    } catch (const CLI::CallForAllHelp&) {
        std::cout << app.help("", CLI::AppFormatMode::All);
        return kExitOk;
    } catch (const CLI::ParseError& e) {
        for (CLI::App* s : {render, info, bench, help})
            if (s->parsed()) parsed = s;
        std::cerr << (parsed ? "lcsn " + parsed->get_name() : std::string("lcsn")) << ": error: " << e.what()
                  << "\n\n" << usage_of(parsed);
        return kExitUsage;
    }

    if (version) {
        std::cout << "lcsn " << LCSN_VERSION << "\n";
        return kExitOk;
    }
    if (!parsed) {
        std::cerr << "lcsn: error: a command is required\n\n" << app.help();
        return kExitUsage;
    }
    if (parsed == help) {  // only reached through options, e.g. `lcsn --version help`
        std::cout << app.help();
        return kExitOk;
    }

    try {
        if (parsed == render) {
            ra.bump_given = render->count("--bump") > 0;
            ra.scale_given = render->count("--scale") > 0;
            return cmd_render(ra, render_backend);
        }
        if (parsed == info) return cmd_info(ia);
        return cmd_bench(ba);
    } catch (const UsageError& e) {
        std::cerr << "lcsn " << parsed->get_name() << ": error: " << e.what() << "\n\n" << usage_of(parsed);
        return kExitUsage;
    } catch (const std::exception& e) {
        std::cerr << "lcsn " << parsed->get_name() << ": error: " << e.what() << "\n";
        return kExitInput;
    }
}
