// `lcsn render --backend gl` (GpuRenderer on a headless EGL context) against `--backend cpu` (the
// splat renderer): the built binary is run on example assets, EXR float outputs are compared within
// 1e-4 of the CPU image's range. A broken asset must fail validation (exit 1, the core's message)
// before any GL context is created; a broken shader library must report dialect, file and line.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "lcsn/image_io.hpp"
#include "lcsn/render.hpp"

namespace fs = std::filesystem;

namespace {

struct CliRun {
    int rc = -1;
    std::string out, err;
};

std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

// Runs `env LCSN_CLI args` in `dir`; stdout and stderr captured to files.
CliRun run_cli(const fs::path& dir, const std::string& args, const std::string& env = "") {
    const fs::path o = dir / "stdout.txt", e = dir / "stderr.txt";
    const std::string cmd = "cd '" + dir.string() + "' && " + env + (env.empty() ? "" : " ") + "'" LCSN_CLI "' " + args +
                            " > '" + o.string() + "' 2> '" + e.string() + "'";
    const int st = std::system(cmd.c_str());
    CliRun r;
    r.rc = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    r.out = slurp(o);
    r.err = slurp(e);
    return r;
}

class RenderBackend : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = fs::temp_directory_path() / ("lcsn_render_backend_" + std::to_string(::getpid()) + "_" +
                                            ::testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override {
        if (!HasFailure()) fs::remove_all(dir_);
    }
    fs::path dir_;
};

void expect_backends_match(const fs::path& dir, const std::string& asset, const std::string& extra) {
    SCOPED_TRACE(asset + " " + extra);
    const std::string a = std::string(LCSN_SOURCE_DIR) + "/examples/" + asset;
    const CliRun cpu = run_cli(dir, "render '" + a + "' -o cpu.exr --backend cpu " + extra);
    ASSERT_EQ(cpu.rc, 0) << cpu.err;
    const CliRun gl = run_cli(dir, "render '" + a + "' -o gl.exr --backend gl --json " + extra);
    ASSERT_EQ(gl.rc, 0) << gl.err;
    EXPECT_NE(gl.out.find("\"backend\":\"gl\""), std::string::npos) << gl.out;
    EXPECT_NE(gl.out.find("\"renderer_string\""), std::string::npos) << gl.out;
    const lcsn::Image c = lcsn::read_image((dir / "cpu.exr").string());
    const lcsn::Image g = lcsn::read_image((dir / "gl.exr").string());
    ASSERT_EQ(c.width, g.width);
    ASSERT_EQ(c.height, g.height);
    ASSERT_EQ(c.channels, g.channels);
    ASSERT_EQ(c.pixels.size(), g.pixels.size());
    float lo = c.pixels[0], hi = c.pixels[0];
    for (float v : c.pixels) lo = std::min(lo, v), hi = std::max(hi, v);
    const double range = double(hi) - double(lo);
    ASSERT_GT(range, 0.0);
    double worst = 0.0;
    size_t worst_i = 0;
    for (size_t i = 0; i < c.pixels.size(); ++i) {
        const double d = std::abs(double(c.pixels[i]) - double(g.pixels[i]));
        if (d > worst) worst = d, worst_i = i;
    }
    std::printf("[ backend ] %s %s: range %.6g, max |gl - cpu| %.3g (%.3g of the range)\n", asset.c_str(),
                extra.c_str(), range, worst, worst / range);
    EXPECT_LE(worst, 1e-4 * range) << "pixel value index " << worst_i << ": cpu " << c.pixels[worst_i] << " gl "
                                   << g.pixels[worst_i];
}

TEST_F(RenderBackend, GlMatchesCpuOnTwoGaussianSpot) {
    expect_backends_match(dir_, "fig2a-two-gaussian-spot.lcsn.json", "--size 160x120");
    expect_backends_match(dir_, "fig2a-two-gaussian-spot.lcsn.json", "--size 96x64 --channel gradient --origin=-3,2");
}

TEST_F(RenderBackend, GlMatchesCpuOnIrregularSpots) {
    expect_backends_match(dir_, "fig3a-irregular.lcsn.json", "--size 160x120 --channel normal");
}

TEST_F(RenderBackend, BrokenAssetFailsValidationBeforeTheGpu) {
    std::ofstream(dir_ / "bad.lcsn.json")
        << R"({"format": "lcsn", "version": 1, "name": "bad", "layers": [{"type": "spot", "kernels": [{"gaussians": [{"sigma": [-2, 0.2]}]}]}]})";
    // An EGL platform that cannot exist: any attempt at a context would report it instead.
    const CliRun r = run_cli(dir_, "render bad.lcsn.json -o out.exr --backend gl", "LCSN_EGL_PLATFORM=no-such-platform");
    EXPECT_EQ(r.rc, 1) << r.err;
    EXPECT_NE(r.err.find("bad.lcsn.json: layers[0].kernels[0].gaussians[0].sigma[0]: -2 must be > 0"), std::string::npos)
        << r.err;
    EXPECT_EQ(r.err.find("EGL"), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_FALSE(fs::exists(dir_ / "out.exr"));
    // The same command with a good asset does reach EGL (so the check above means something).
    const CliRun g = run_cli(dir_, "render '" LCSN_SOURCE_DIR "/examples/fig2a-two-gaussian-spot.lcsn.json' -o out.exr --backend gl",
                          "LCSN_EGL_PLATFORM=no-such-platform");
    EXPECT_EQ(g.rc, 1) << g.err;
    EXPECT_NE(g.err.find("EGL"), std::string::npos) << g.err;
    EXPECT_FALSE(fs::exists(dir_ / "out.exr"));
}

TEST_F(RenderBackend, ShaderErrorsNameDialectFileAndLine) {
    // A copy of the shader library with a syntax error on a known line.
    const fs::path lib = dir_ / "shaderlib";
    fs::create_directories(lib / "glsl");
    std::istringstream src(slurp(fs::path(LCSN_SOURCE_DIR) / "shaderlib/glsl/lcsn.glsl"));
    std::ofstream out(lib / "glsl/lcsn.glsl");
    std::string line;
    int n = 0, broken = 0;
    while (std::getline(src, line)) {
        ++n;
        if (!broken && n > 200 && line.rfind("//", 0) == 0) {
            out << "float lcsn_broken_line = ;\n";  // replaces a comment line: line numbers unchanged
            broken = n;
            continue;
        }
        out << line << "\n";
    }
    out.close();
    ASSERT_GT(broken, 0);
    const CliRun r = run_cli(dir_, "render '" LCSN_SOURCE_DIR "/examples/fig2a-two-gaussian-spot.lcsn.json' -o out.exr --backend gl",
                          "LCSN_SHADERLIB_DIR='" + lib.string() + "'");
    EXPECT_EQ(r.rc, 1) << r.err;
    EXPECT_NE(r.err.find("GLSL 3.30"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("lcsn.glsl:" + std::to_string(broken)), std::string::npos) << "line " << broken << "\n" << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "out.exr"));
}

}  // namespace

// `lcsn bench --asset`: one JSON line per shader path with the fields of issue 10 (no timing is
// asserted: speed belongs to docs/benchmarks.md), the CPU backend on the same asset, and usage errors.
TEST_F(RenderBackend, BenchAssetPrintsOneLinePerShaderPath) {
    const std::string a = LCSN_SOURCE_DIR "/examples/fig3a-irregular.lcsn.json";
    const CliRun r = run_cli(dir_, "bench --backend gl --asset '" + a + "' --size 24x16 --scale 0.05 --repeat 1 --shader all --json");
    ASSERT_EQ(r.rc, 0) << r.err;
    std::istringstream lines(r.out);
    std::string line;
    std::vector<std::string> shaders;
    while (std::getline(lines, line)) {
        SCOPED_TRACE(line);
        for (const char* k : {"\"asset\":", "\"backend\":\"gl\"", "\"width\":24", "\"height\":16", "\"scale\":0.05",
                              "\"mpix_per_s\":", "\"ms_per_frame\":", "\"compile_ms\":", "\"evals_per_pixel\":",
                              "\"renderer_string\":"})
            EXPECT_NE(line.find(k), std::string::npos) << k;
        for (const char* s : {"generic", "specialized"})
            if (line.find(std::string("\"shader\":\"") + s + "\"") != std::string::npos) shaders.push_back(s);
    }
    EXPECT_EQ(shaders, (std::vector<std::string>{"generic", "specialized"}));
    EXPECT_EQ(r.out.find("\"outputs\":\"value\""), std::string::npos) << "the default is value+gradient";
    EXPECT_NE(r.out.find("\"outputs\":\"value+gradient\""), std::string::npos) << r.out;
    // --outputs value: lcsn_eval_value_uv, said in the line; GL asset mode only.
    const CliRun v = run_cli(dir_, "bench --backend gl --asset '" + a + "' --size 24x16 --scale 0.05 --repeat 1 --shader all --outputs value --json");
    ASSERT_EQ(v.rc, 0) << v.err;
    for (const char* s : {"generic", "specialized"}) {
        const size_t at = v.out.find(std::string("\"shader\":\"") + s + "\"");
        ASSERT_NE(at, std::string::npos) << s;
        const size_t eol = v.out.find('\n', at);
        EXPECT_NE(v.out.substr(at, eol - at).find("\"outputs\":\"value\""), std::string::npos) << s << ": " << v.out;
    }
    EXPECT_EQ(run_cli(dir_, "bench --backend cpu --asset '" + a + "' --size 8x8 --outputs value").rc, 2);
    const CliRun c = run_cli(dir_, "bench --backend cpu --asset '" + a + "' --size 24x16 --repeat 1 --json");
    ASSERT_EQ(c.rc, 0) << c.err;
    EXPECT_NE(c.out.find("\"backend\":\"cpu\""), std::string::npos) << c.out;
    EXPECT_NE(c.out.find("\"mpix_per_s\":"), std::string::npos) << c.out;
    // --scale and --shader need --asset; --define needs LCSN_NAME=VALUE.
    EXPECT_EQ(run_cli(dir_, "bench --backend gl --scale 0.1").rc, 2);
    const CliRun d = run_cli(dir_, "bench --backend gl --asset '" + a + "' --size 8x8 --define FOO");
    EXPECT_EQ(d.rc, 2) << d.err;
    EXPECT_NE(d.err.find("LCSN_NAME=VALUE"), std::string::npos) << d.err;
}
