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

std::string name_of(const ::testing::TestParamInfo<std::string>& i) { return i.param; }
INSTANTIATE_TEST_SUITE_P(Dialects, DriverIssues, ::testing::Values("glsl450", "hlsl"), name_of);

}  // namespace
