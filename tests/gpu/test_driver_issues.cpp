// Known driver issues, kept visible instead of hidden.
//
// Mesa llvmpipe 22.3 (Debian 12; this project's CI driver) mis-executes the shader library when ONE
// invocation evaluates two output spot layers that both read density layers (lcsn_eval's layer loop
// runs the density-layer path twice): some impulses of the second layer are dropped. The same source
// rendered as C++ (test_shader_on_cpu.cpp) is bit-exact against the CPU reference on this texture,
// every layer of it is exact on llvmpipe when evaluated alone (lcsn_layer_raw, test_parity.cpp), and
// adding 70 levels of dead `if` nesting around the call changes nothing (it is not llvmpipe's
// 80-level condition-stack limit). On llvmpipe this test therefore asserts that the known error
// still reproduces (so a fixed driver is noticed); on any other driver (a real GPU) it asserts the
// parity tolerance like every other case. docs/shaderlib.md,
// "Known driver issues", has the details and the workaround (one output layer per pass).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "harness.hpp"
#include "textures.hpp"

using namespace lcsn;
using namespace lcsn::gputest;

namespace {

class DriverIssues : public ::testing::TestWithParam<std::string> {};

TEST_P(DriverIssues, TwoOutputLayersReadingDensityLayers) {
    const DialectSpec& d = dialect(GetParam());
    const bool llvmpipe = context(d.api).info().renderer.find("llvmpipe") != std::string::npos;
    ASSERT_EQ(driver_issue_textures().size(), 1u) << "the driver-issue texture is missing";
    for (const TestTexture& t : driver_issue_textures()) {
        const GpuData data = pack_gpu_data(t.compiled);
        const std::vector<Point> pts = grid_points({0.0, 0.0}, t.step, kWidth * 16);
        const std::vector<float> out = run_points(d, gl::DataPath::Texture, data, kEval, 0, pts);
        double err = 0.0;
        for (size_t i = 0; i < pts.size(); ++i) err = std::max(err, static_cast<double>(std::fabs(out[i * 4] - evaluate(t.compiled, pts[i]).value)));
        const double tol = 1e-4 * 6.0 * t.compiled.output.amplitude;
        // Each output layer alone is exact on every driver.
        for (int li : t.compiled.output_layers) {
            const std::vector<float> raw = run_points(d, gl::DataPath::Texture, data, kLayerRaw, li, pts);
            double e = 0.0, range = 0.0;
            for (size_t i = 0; i < pts.size(); ++i) {
                const float r = eval_layer_raw(t.compiled, li, pts[i]).value;
                e = std::max(e, static_cast<double>(std::fabs(raw[i * 4] - r)));
                range = std::max(range, static_cast<double>(std::fabs(r)));
            }
            EXPECT_LE(e, 1e-4 * std::max(range, 1e-6)) << d.name << " " << t.name << " layer " << li << " alone";
        }
        // The flat cell/impulse loop of 6ba567c made llvmpipe 22.3 drop impulses here (this test then
        // asserted that the error reproduced); the nested loops of the spot evaluator no longer
        // trigger it, so every driver is held to the parity tolerance again.
        EXPECT_LE(err, tol) << d.name << " " << t.name << " on " << context(d.api).info().renderer
                            << (llvmpipe ? " (the llvmpipe miscompile of the flat loop is back)" : "");
    }
}

// Mesa llvmpipe (gallivm, lp_bld_ir_common.c) gives each shader ONE loop limiter,
// LP_MAX_TGSI_LOOP_ITERATIONS = 65535, decremented at the end of every iteration of every loop of the
// invocation (per SIMD group of fragments): once it reaches 0, every loop still to run ends after its
// first iteration, silently. The library's filtered spot loop reading density layers runs more than
// that (ShaderOnCpu.FilteredLoopIterationsExplainTheLlvmpipeErrors counts them), hence its llvmpipe
// errors (docs/shaderlib.md, "Known driver issues"). This probe runs one loop of 100000 iterations and
// two nested loops of 300 x 300 with bounds from a uniform (no unrolling): on llvmpipe it asserts the
// limiter's exact counts, so that a driver that lifts the limit fails here and is noticed; on any
// other driver it asserts the full counts.
TEST(LlvmpipeLimits, LoopIterationLimitOf65535PerInvocation) {
    const DialectSpec& d = dialect("glsl450");
    const bool llvmpipe = context(d.api).info().renderer.find("llvmpipe") != std::string::npos;
    const std::string fs =
        "#version 450 core\n"
        "uniform ivec4 bounds;   // (single, outer, inner, 0)\n"
        "layout(location = 0) out vec4 color;\n"
        "void main() {\n"
        "    int single = 0;\n"
        "    for (int i = 0; i < bounds.x; ++i) { single = single + 1; }\n"
        "    color = vec4(float(single), 0.0, 0.0, 1.0);\n"
        "    if (bounds.y > 0) {\n"
        "        int nested = 0;\n"
        "        for (int i = 0; i < bounds.y; ++i) {\n"
        "            for (int j = 0; j < bounds.z; ++j) { nested = nested + 1; }\n"
        "        }\n"
        "        color = vec4(float(nested), 0.0, 0.0, 1.0);\n"
        "    }\n"
        "}\n";
    gl::Program prog(d.name, {gl::fullscreen_vertex_shader("330 core")}, {{"loop-limit probe", fs, 1}});
    auto run = [&](int single, int outer, int inner) {
        gl::Target target(gl::Format::RGBA32F, 4, 4);
        prog.use();
        gl::api().Uniform4i(prog.uniform("bounds"), single, outer, inner, 0);
        gl::check_error("glUniform4i(bounds)");
        target.draw();
        return static_cast<double>(target.read_float()[0]);
    };
    const double single = run(100000, 0, 0), nested = run(0, 300, 300);
    std::printf("[ loop limit ] %s: 100000 iterations ran %.0f; 300 x 300 ran %.0f\n", context(d.api).info().renderer.c_str(),
                single, nested);
    if (llvmpipe) {
        // One loop: the limiter ends it at 65535. Nested: each outer iteration costs one too, so 217
        // full rows (217 * 301 = 65317 of the 65535); the row the limiter stops inside adds nothing
        // to the result (measured on llvmpipe 22.3, LLVM 15: 65100 = 217 * 300).
        EXPECT_EQ(single, 65535.0) << "llvmpipe's loop limit changed (LP_MAX_TGSI_LOOP_ITERATIONS)";
        EXPECT_EQ(nested, 217.0 * 300.0) << "llvmpipe's loop limit changed (LP_MAX_TGSI_LOOP_ITERATIONS)";
    } else {
        EXPECT_EQ(single, 100000.0);
        EXPECT_EQ(nested, 90000.0);
    }
}

std::string name_of(const ::testing::TestParamInfo<std::string>& i) { return i.param; }
INSTANTIATE_TEST_SUITE_P(Dialects, DriverIssues, ::testing::Values("glsl450", "hlsl"), name_of);

}  // namespace
