// Every option-macro combination compiles in every dialect: GLSL 3.30 / 4.50 core and
// GLSL ES 3.00 on the EGL contexts, HLSL through glslang's HLSL front end (to SPIR-V), the Godot
// include as GLSL ES 3.00. Booleans: all combinations; loop bounds and sizes: the defaults and a
// small set.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>

#include "harness.hpp"

using namespace lcsn;
using namespace lcsn::gputest;

namespace {

const gl::Defines kSmallBounds = {{"LCSN_MAX_LAYERS", "4"},  {"LCSN_MAX_GAUSSIANS", "8"}, {"LCSN_MAX_IMPULSES", "64"},
                                  {"LCSN_MAX_CELL_SPAN", "5"}, {"LCSN_MAX_SHAPES", "4"},  {"LCSN_MAX_STRATA", "2"},
                                  {"LCSN_MAX_COSINES", "8"},   {"LCSN_DATA_SIZE", "256"}, {"LCSN_DATA_WIDTH", "128"}};

// Boolean options of a dialect (LCSN_DATA_BLOCK exists in the GLSL files only; LCSN_SET_PRECISION in ES only).
std::vector<std::string> boolean_options(const DialectSpec& d) {
    std::vector<std::string> o = {"LCSN_DATA_TEXTURE", "LCSN_FETCH_CUSTOM", "LCSN_ENABLE_LRP", "LCSN_ENABLE_DENSITY_LAYERS"};
    if (d.dialect == gl::Dialect::Glsl || d.dialect == gl::Dialect::Es) o.push_back("LCSN_DATA_BLOCK");
    if (d.dialect == gl::Dialect::Es) o.push_back("LCSN_SET_PRECISION");
    return o;
}

const char* kCustomFetchGlsl = "vec4 lcsn_fetch(int index) { return vec4(float(index), 0.0, 0.0, 0.0); }\n";
const char* kCustomFetchHlsl = "float4 lcsn_fetch(int index) { return float4(float(index), 0.0, 0.0, 0.0); }\n";

class OptionMatrix : public ::testing::TestWithParam<std::string> {};

TEST_P(OptionMatrix, EveryCombinationCompiles) {
    const DialectSpec& d = dialect(GetParam());
    const std::vector<std::string> names = boolean_options(d);
    const auto t0 = std::chrono::steady_clock::now();
    int built = 0;
    for (int bounds = 0; bounds < 2; ++bounds) {
        for (unsigned mask = 0; mask < (1u << names.size()); ++mask) {
            gl::Defines defs;
            bool custom = false, precision_off = false;
            std::string label;
            for (size_t i = 0; i < names.size(); ++i) {
                const bool on = (mask >> i) & 1u;
                defs.emplace_back(names[i], on ? "1" : "0");
                label += names[i] + "=" + (on ? "1 " : "0 ");
                if (names[i] == "LCSN_FETCH_CUSTOM") custom = on;
                if (names[i] == "LCSN_SET_PRECISION") precision_off = !on;
            }
            if (bounds) {
                defs.insert(defs.end(), kSmallBounds.begin(), kSmallBounds.end());
                label += "+ small bounds";
            }
            SCOPED_TRACE(d.name + ": " + label);
            try {
                if (d.dialect == gl::Dialect::Hlsl) {
                    // The HLSL front end (glslang -D -V -S frag -e main) for every combination.
                    EXPECT_GT(gl::hlsl_compile_check(hlsl_test_main(false), defs, custom ? kCustomFetchHlsl : ""), 0u);
                } else {
                    // The driver's GLSL compiler for every combination (the parity tests link and run the defaults).
                    context(d.api);
                    gl::ShaderPart main_part{"tests/gpu test main", glsl_test_main(false), 0};
                    std::vector<gl::ShaderPart> parts = gl::library_fragment(d.dialect, d.version, defs, main_part);
                    // Your code before the library needs its own precision in ES (the library sets it after).
                    if (precision_off || (custom && d.api == gl::Api::ES))
                        parts[0].text += "precision highp float;\nprecision highp int;\n";
                    if (custom) parts[0].text += kCustomFetchGlsl;  // the hook, defined before the library
                    gl::compile_fragment_check(d.name, parts);
                }
                ++built;
            } catch (const std::exception& e) {
                ADD_FAILURE() << e.what();
            }
        }
    }
    // The per-point switches (kernel read, filtered convolution), each combination, the other options
    // at their defaults.
    for (unsigned mask = 0; mask < 16u; ++mask) {
        const gl::Defines defs = {{"LCSN_FILTER_HOIST", (mask & 1u) ? "1" : "0"},
                                  {"LCSN_ENABLE_FILTER_PER_IMPULSE", (mask & 2u) ? "1" : "0"},
                                  {"LCSN_KERNEL_HOIST", (mask & 4u) ? "1" : "0"},
                                  {"LCSN_ENABLE_KERNEL_PER_IMPULSE", (mask & 8u) ? "1" : "0"}};
        SCOPED_TRACE(d.name + ": LCSN_FILTER_HOIST=" + defs[0].second + " LCSN_ENABLE_FILTER_PER_IMPULSE=" + defs[1].second +
                     " LCSN_KERNEL_HOIST=" + defs[2].second + " LCSN_ENABLE_KERNEL_PER_IMPULSE=" + defs[3].second);
        try {
            if (d.dialect == gl::Dialect::Hlsl) {
                EXPECT_GT(gl::hlsl_compile_check(hlsl_test_main(false), defs, ""), 0u);
            } else {
                context(d.api);
                gl::ShaderPart main_part{"tests/gpu test main", glsl_test_main(false), 0};
                gl::compile_fragment_check(d.name, gl::library_fragment(d.dialect, d.version, defs, main_part));
            }
            ++built;
        } catch (const std::exception& e) {
            ADD_FAILURE() << e.what();
        }
    }
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("%s: %d option combinations compiled%s in %.1f s\n", d.name.c_str(), built,
                d.dialect == gl::Dialect::Hlsl ? " (glslang HLSL -> SPIR-V)" : " (driver GLSL compiler)", secs);
}

std::string name_of(const ::testing::TestParamInfo<std::string>& i) { return i.param; }
INSTANTIATE_TEST_SUITE_P(Dialects, OptionMatrix, ::testing::Values("glsl330", "glsl450", "es300", "hlsl", "godot"), name_of);

}  // namespace
