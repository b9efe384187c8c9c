// Specialised shaders (authoring/include/lcsn/specialize.hpp; `lcsn pack --format glsl|glsl-es|hlsl|godot|
// godot3`): the asset's structure compile-time, its data a constant array. For every texture of the
// catalogue (the 10 examples and the targeted textures) and every dialect the harness runs, the
// specialised program compiles and matches the CPU reference within the parity tolerances of
// test_parity.cpp. Godot 3's specialised file runs as GLSL ES 3.00 (Godot 3's own parser is exercised by
// the Godot 3 integration, not here). Also: lcsn_supported() against the build's loop bounds.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "harness.hpp"
#include "lcsn/specialize.hpp"
#include "textures.hpp"

using namespace lcsn;
using namespace lcsn::gputest;

namespace {

struct Location {
    const char* name;
    glm::dvec2 base;
};
const Location kNear = {"origin", {0.0, 0.0}};
const Location kFar = {"1e6", {-1000000.0, 1000000.0}};
constexpr int kPoints = kWidth * 4;

std::string fmt(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.2e", v);
    return b;
}

// Compares a program's lcsn_eval with the reference at a location; returns (value err / tol, grad err / tol).
std::pair<double, double> compare(gl::Program& prog, const GpuData* data, const TestTexture& t, const Location& loc,
                                  const std::string& what) {
    const std::vector<Point> pts = grid_points(loc.base, t.step, kPoints);
    const std::vector<float> out = run_program(prog, data, gl::DataPath::Texture, kEval, 0, pts);
    std::vector<Sample> ref;
    double glo = 1e300, ghi = -1e300;
    for (const Point& p : pts) {
        ref.push_back(evaluate(t.compiled, p));
        glo = std::min({glo, static_cast<double>(ref.back().gradient.x), static_cast<double>(ref.back().gradient.y)});
        ghi = std::max({ghi, static_cast<double>(ref.back().gradient.x), static_cast<double>(ref.back().gradient.y)});
    }
    const double vtol = 1e-4 * 6.0 * t.compiled.output.amplitude, gtol = 1e-4 * std::max(ghi - glo, 1e-6);
    ErrorStat ev, eg;
    for (size_t i = 0; i < pts.size(); ++i) {
        ev.add(std::fabs(out[i * 4] - ref[i].value), i, 0);
        eg.add(std::fabs(out[i * 4 + 1] - ref[i].gradient.x), i, 1);
        eg.add(std::fabs(out[i * 4 + 2] - ref[i].gradient.y), i, 2);
    }
    report(what + " " + t.name + " @" + loc.name + ": value err " + fmt(ev.max_abs) + " (tol " + fmt(vtol) + "), gradient err " +
           fmt(eg.max_abs) + " (tol " + fmt(gtol) + ")");
    EXPECT_LE(ev.max_abs, vtol) << what << " / " << t.name << " @ " << loc.name << ": value at point " << ev.index << ": gpu "
                                << out[ev.index * 4] << ", cpu " << ref[ev.index].value;
    EXPECT_LE(eg.max_abs, gtol) << what << " / " << t.name << " @ " << loc.name << ": gradient at point " << eg.index;
    return {ev.max_abs / vtol, eg.max_abs / gtol};
}

class SpecializedParity : public ::testing::TestWithParam<std::string> {};

// Every texture, the dialect's specialised shader: compiles, lcsn_supported(), values and gradients.
TEST_P(SpecializedParity, EveryTextureMatchesTheReference) {
    const std::string key = GetParam();
    // "godot3": the Godot 3 specialised file (no preprocessor) as GLSL ES 3.00 on the ES context (Godot
    // declares the precisions itself; here the prelude does, highp samplers included).
    const bool godot3 = key == "godot3";
    const DialectSpec& d = dialect(godot3 ? "es300" : key);
    int cases = 0, textures = 0;
    const bool both_locations = key == "glsl450" || key == "es300";  // the others: the far location
    double worst_v = 0, worst_g = 0;
    // (Godot 3's file reads its data from lcsn_data_tex: Godot 3.2 has no global constant arrays.)
    const std::vector<TestTexture> catalogue = all_textures();
    for (const TestTexture& t : catalogue) {
        const GpuData data = pack_gpu_data(t.compiled);
        SCOPED_TRACE(key + " " + t.name);
        std::unique_ptr<gl::Program> prog;
        if (godot3) {
            std::string lib = specialized_library(data, ShaderDialect::Godot3, t.name);
            ASSERT_EQ(lib.find('#'), std::string::npos) << "a directive in the Godot 3 file";
            // Godot 3's sampler hint (an unset texture reads black) is not GLSL: drop it for the ES run.
            const std::string hinted = "uniform sampler2D lcsn_data_tex : hint_black;";
            const size_t at = lib.find(hinted);
            ASSERT_NE(at, std::string::npos) << "the Godot 3 data texture declaration";
            lib.replace(at, hinted.size(), "uniform sampler2D lcsn_data_tex;");
            context(gl::Api::ES);
            prog = std::make_unique<gl::Program>(
                "Godot 3 specialised (as GLSL ES)", std::vector<gl::ShaderPart>{gl::fullscreen_vertex_shader("300 es")},
                std::vector<gl::ShaderPart>{{"prelude", "#version 300 es\nprecision highp float;\nprecision highp int;\nprecision highp sampler2D;\n", 1},
                                            {"specialised godot3", lib, 1},
                                            {"tests/gpu test main", glsl_test_main(false), 0}});
        } else {
            prog = build_specialized_program(d, data);
        }
        ++textures;
        const GpuData* bound = godot3 ? &data : nullptr;
        const std::vector<float> info = run_program(*prog, bound, gl::DataPath::Texture, kInfo, 0, grid_points({0.0, 0.0}, 1.0, 1));
        EXPECT_EQ(info[0], 1.f) << "lcsn_supported()";
        EXPECT_EQ(static_cast<size_t>(info[1]), t.compiled.layers.size()) << "lcsn_layer_count()";
        for (const Location& loc : {kFar, kNear}) {
            if (std::string(loc.name) != kFar.name && !both_locations) continue;
            const auto [v, g] = compare(*prog, bound, t, loc, key + " specialised");
            worst_v = std::max(worst_v, v);
            worst_g = std::max(worst_g, g);
            ++cases;
        }
    }
    EXPECT_EQ(textures, static_cast<int>(catalogue.size()));
    EXPECT_EQ(cases, textures * (both_locations ? 2 : 1)) << "every texture compared";
    EXPECT_GE(textures, 20) << "the catalogue was walked";
    report(key + " specialised: " + std::to_string(textures) + " textures, " + std::to_string(cases) +
           " cases, worst value error " + fmt(worst_v) + " of the tolerance, gradient " + fmt(worst_g));
    print_report("specialised shaders, " + key);
}

INSTANTIATE_TEST_SUITE_P(Dialects, SpecializedParity,
                         ::testing::Values(std::string("glsl330"), std::string("glsl450"), std::string("es300"), std::string("hlsl"),
                                           std::string("godot"), std::string("godot3")),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

// lcsn_supported() is false when the data needs larger loop bounds than the build's LCSN_MAX_* (header
// NEEDS / NEEDS2), true otherwise; a build with small bounds sees both outcomes across the catalogue.
TEST(SupportedChecks, LoopBoundsAgainstTheHeaderNeeds) {
    const DialectSpec& d = dialect("es300");
    const gl::Defines small = {{"LCSN_MAX_LAYERS", "2"}, {"LCSN_MAX_IMPULSES", "4"}, {"LCSN_MAX_GAUSSIANS", "3"},
                               {"LCSN_MAX_CELL_SPAN", "4"}, {"LCSN_MAX_SHAPES", "2"}, {"LCSN_MAX_COSINES", "8"},
                               {"LCSN_MAX_STRATA", "2"}};
    gl::Defines defs = gl::data_defines(gl::DataPath::Texture, kDataSize);
    defs.insert(defs.end(), small.begin(), small.end());
    defs.emplace_back("LCSN_TEST_DEBUG", "0");
    std::unique_ptr<gl::Program> prog = build_test_program(d, defs, false);
    int fits = 0, too_big = 0;
    for (const TestTexture& t : all_textures()) {
        const GpuData g = pack_gpu_data(t.compiled);
        const bool expected = static_cast<int>(t.compiled.layers.size()) <= 2 && g.max_impulses <= 4 && g.max_gaussians <= 3 &&
                              g.max_cell_span <= 4 && g.max_shapes <= 2 && g.max_cosines <= 8 && g.max_strata <= 2;
        const std::vector<float> info = run_program(*prog, &g, gl::DataPath::Texture, kInfo, 0, grid_points({0.0, 0.0}, 1.0, 1));
        EXPECT_EQ(info[0] != 0.f, expected) << t.name << ": impulses " << g.max_impulses << ", Gaussians " << g.max_gaussians
                                            << ", cells " << g.max_cell_span << ", shapes " << g.max_shapes << ", cosines "
                                            << g.max_cosines << ", strata " << g.max_strata;
        (expected ? fits : too_big)++;
    }
    EXPECT_GT(fits, 0);
    EXPECT_GT(too_big, 0);
    // Each bound alone, at the need - 1 of a texture that needs more than 1 (the default build says true).
    const std::vector<TestTexture> all = all_textures();
    const std::vector<std::pair<const char*, int GpuData::*>> bounds = {
        {"LCSN_MAX_IMPULSES", &GpuData::max_impulses}, {"LCSN_MAX_GAUSSIANS", &GpuData::max_gaussians},
        {"LCSN_MAX_CELL_SPAN", &GpuData::max_cell_span}};
    for (const auto& [name, field] : bounds) {
        const TestTexture* t = nullptr;
        GpuData g;
        for (const TestTexture& c : all) {
            g = pack_gpu_data(c.compiled);
            if (g.*field > 1) {
                t = &c;
                break;
            }
        }
        ASSERT_NE(t, nullptr) << "no texture needs more than 1 for " << name;
        gl::Defines one = gl::data_defines(gl::DataPath::Texture, kDataSize);
        one.emplace_back(name, std::to_string(g.*field - 1));
        one.emplace_back("LCSN_TEST_DEBUG", "0");
        std::unique_ptr<gl::Program> p = build_test_program(d, one, false);
        EXPECT_EQ(run_program(*p, &g, gl::DataPath::Texture, kInfo, 0, grid_points({0.0, 0.0}, 1.0, 1))[0], 0.f)
            << name << " = need - 1 for " << t->name;
    }
}

}  // namespace
