// The `lcsn` command line: shared declarations of the subcommands (each parses its own arguments;
// main.cpp dispatches by name).
// Exit codes: 0 success, 1 bad input (asset errors, unreadable files, unwritable output, values out of
// range), 2 bad usage (unknown subcommand or option, missing argument, malformed value).
#pragma once

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <nlohmann/json.hpp>

#include "lcsn/compiled.hpp"

namespace CLI { class App; }

namespace lcsn::cli {

constexpr int kExitOk = 0;
constexpr int kExitInput = 1;
constexpr int kExitUsage = 2;

// Bad usage: the subcommand prints the message and its usage on stderr, exit 2 (see run_command).
struct UsageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// Bad input: the subcommand prints the message on stderr, exit 1.
struct InputError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// ---- The subcommands: one way in ----
// Every subcommand is `int cmd_NAME(int argc, char** argv)` (argv[0] is the command's name): it builds
// its own CLI::App, parses with parse_command_line, runs and returns the exit code. main() looks the
// name up in commands() and calls it; `lcsn --help` lists commands() in this order.
// Adding a subcommand: write cmd_NAME.cpp, declare it here, add it to commands() in main.cpp and its
// summary to command_summary() in cli.cpp (and to tools/lean/main.cpp if the lean build has it).
int cmd_render(int argc, char** argv);   // cmd_render.cpp
int cmd_info(int argc, char** argv);     // cmd_info.cpp
int cmd_bench(int argc, char** argv);    // cmd_bench.cpp
int cmd_fit(int argc, char** argv);      // cmd_fit.cpp
int cmd_compare(int argc, char** argv);  // cmd_compare.cpp
int cmd_pack(int argc, char** argv);     // cmd_pack.cpp
int cmd_serve(int argc, char** argv);    // cmd_serve.cpp: returns when SIGINT or SIGTERM arrives
int cmd_validate(int argc, char** argv); // cmd_validate.cpp

struct Command {
    const char* name;
    int (*run)(int argc, char** argv);
};
const std::vector<Command>& commands();  // main.cpp (the full tool; the lean one has its own list)
// The one-line summary of a command (`lcsn --help` and the command's own --help): cli.cpp.
std::string command_summary(const std::string& name);
// The footer of `lcsn --help` (exit status, how to get a command's help): cli.cpp.
extern const char* const kMainFooter;

// Runs a command's body after parsing: UsageError -> "lcsn NAME: error: ..." and the usage on stderr,
// kExitUsage; any other exception -> "lcsn NAME: error: ...", kExitInput.
int run_command(CLI::App& app, const std::string& name, const std::function<int()>& body);

// "WxH" (decimal, 'x' or 'X'). Malformed text: UsageError; a side over 2^31 - 1: InputError.
glm::ivec2 parse_size(const std::string& text, const std::string& option);
// "X,Y" (two finite numbers). Malformed: UsageError.
glm::dvec2 parse_pair(const std::string& text, const std::string& option);
// Cells the point evaluator visits per point for a spot layer: (ceil(2r) + 1)^2 with
// r = support + kSupportMargin for the whole cell, fewer with an impulse window (cells_per_axis,
// compiled.hpp).
int cells_visited_per_point(const CSpot& sp);
// The `info --json` description of a compiled texture (without "command" and "asset").
nlohmann::ordered_json texture_info(const CompiledTexture& tex);

// Parses the arguments of a subcommand with its CLI::App (every subcommand calls it). Returns -1
// to go on, else the exit code to return: 0 after printing --help, kExitUsage after printing
// "lcsn NAME: error: ..." and the usage on stderr.
int parse_command_line(CLI::App& app, int argc, char** argv, const std::string& name);

// Checks a size with lcsn::check_render_size; InputError naming the option.
void check_size(glm::ivec2 size, const std::string& option);

}  // namespace lcsn::cli
