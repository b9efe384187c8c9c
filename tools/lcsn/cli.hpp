// The `lcsn` command line: shared declarations of the subcommands (main.cpp parses the arguments).
// Exit codes: 0 success, 1 bad input (asset errors, unreadable files, unwritable output, values out of
// range), 2 bad usage (unknown subcommand or option, missing argument, malformed value).
#pragma once

#include <stdexcept>
#include <string>

#include <glm/vec2.hpp>
#include <nlohmann/json.hpp>

#include "lcsn/compiled.hpp"

namespace CLI { class App; }

namespace lcsn::cli {

constexpr int kExitOk = 0;
constexpr int kExitInput = 1;
constexpr int kExitUsage = 2;

// Bad usage: main prints the message and the subcommand's usage on stderr, exit 2.
struct UsageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// Bad input: main prints the message on stderr, exit 1.
struct InputError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

struct RenderArgs {
    std::string asset;
    std::string output;
    std::string size;                // "WxH"; empty = RenderParams{} default
    std::string origin;              // "X,Y"; empty = RenderParams{} default
    double scale = 0.0;              // set only when scale_given (else RenderParams{} default)
    bool scale_given = false;
    std::string channel = "value";   // value | gradient | normal
    double bump = 0.0;               // set only when bump_given
    bool bump_given = false;
    int bits = 0;                    // 0 = the format's default (see image_io.hpp)
    double gradient_scale = 0.0;     // integer formats, gradient channel: 0 = 0.5 / max |g|
    int threads = 0;                 // 0 = all hardware threads
    bool json = false;
    bool reference = false;          // per-pixel point evaluator instead of the splat renderer
    bool filter = false;             // footprint-filtered evaluation (per pixel)
    double filter_sigma = 0.0;       // set only when filter_sigma_given (else filtering::kSigma)
    bool filter_sigma_given = false;
    double tilt_degrees = 0.0;       // --perspective: set only when perspective_given
    bool perspective_given = false;
    int supersample = 1;             // N x N samples per pixel
    bool supersample_gaussian = false;  // weight them by the footprint Gaussian
};

struct InfoArgs {
    std::string asset;
    bool json = false;
};

struct BenchArgs {
    std::string backend = "cpu";
    std::string size;                // "WxH"; empty = 1024x1024
    int threads = 0;
    bool json = false;
    int repeat = 3;
    bool filter = false;             // filtered vs unfiltered point evaluation (CPU)
};

int cmd_render(const RenderArgs& args);
int cmd_info(const InfoArgs& args);
int cmd_bench(const BenchArgs& args);
// `lcsn serve` (cmd_serve.cpp) parses its own arguments; it returns when SIGINT or SIGTERM arrives.
int cmd_serve(int argc, char** argv);

// "WxH" (decimal, 'x' or 'X'). Malformed text: UsageError; a side over 2^31 - 1: InputError.
glm::ivec2 parse_size(const std::string& text, const std::string& option);
// "X,Y" (two finite numbers). Malformed: UsageError.
glm::dvec2 parse_pair(const std::string& text, const std::string& option);
// Cells the point evaluator visits per point for a spot layer of this support radius (layer cells):
// (ceil(2r) + 1)^2 with r = support + its 1e-4 margin.
int cells_visited_per_point(float support);
// The `info --json` description of a compiled texture (without "command" and "asset").
nlohmann::ordered_json texture_info(const CompiledTexture& tex);

// Parses the arguments of a command that has its own CLI::App (fit, compare, pack, serve). Returns -1
// to go on, else the exit code to return: 0 after printing --help, kExitUsage after printing
// "lcsn NAME: error: ..." and the usage on stderr.
int parse_command_line(CLI::App& app, int argc, char** argv, const std::string& name);

// Checks a size with lcsn::check_render_size; InputError naming the option.
void check_size(glm::ivec2 size, const std::string& option);

}  // namespace lcsn::cli
