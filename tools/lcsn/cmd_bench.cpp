// `lcsn bench --backend cpu`: speed of the splat renderer on the standard configurations
// (bench_configs.hpp), plus the per-pixel point evaluator on J = 8 jittered for comparison.
// `lcsn bench --backend gl`: the GLSL shader library (one fragment per pixel, lcsn_eval_uv) on the
// standard configurations and on the paper's figure assets (examples/*.lcsn.json), on a headless EGL
// context: one warm-up frame, then the best of --repeat frames, each timed from the draw to glFinish.
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <dirent.h>
#include <memory>
#include <cstdio>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "bench_configs.hpp"
#include "lcsn/evaluate.hpp"
#include "cli.hpp"
#include "lcsn/asset.hpp"
#include "lcsn/compiled.hpp"
#include "lcsn/moments.hpp"
#include "lcsn/render.hpp"
#include "lcsn/gl/gl.hpp"
#include "lcsn/gl/shaderlib.hpp"

namespace lcsn::cli {
namespace {

struct Result {
    double seconds = 0.0;       // best of the runs
    uint64_t evals = 0;
    int threads = 1;
};

Result measure(const CompiledTexture& tex, const RenderParams& rp, int repeat) {
    Result r;
    r.seconds = std::numeric_limits<double>::infinity();
    for (int i = 0; i < repeat; ++i) {
        RenderStats st;
        render(tex, rp, &st);
        if (st.seconds < r.seconds) r.seconds = st.seconds;
        r.evals = st.gaussian_evals;
        r.threads = st.threads;
    }
    return r;
}


// ---- GL backend ---------------------------------------------------------------------------------
// Per pixel: the point origin + gl_FragCoord.xy * scale (pixel centres), evaluated with lcsn_eval_uv;
// the value is written to an RGBA32F target (the image stays on the GPU).
const char* kBenchMain = R"(// lcsn bench main
uniform vec2 lcsn_bench_origin;
uniform float lcsn_bench_scale;
out vec4 lcsn_color;
void main() {
    vec3 e = lcsn_eval_uv(lcsn_bench_origin + gl_FragCoord.xy * lcsn_bench_scale);
    lcsn_color = vec4(e.x, e.y, e.z, 1.0);
}
)";

struct GlBench {
    std::unique_ptr<gl::Context> ctx;
    std::unique_ptr<gl::Program> program;
    std::unique_ptr<gl::Target> target, probe;
    static constexpr int kDataSize = 2048;
    static constexpr int kProbe = 32;               // probe frame side, pixels
    // Frames estimated slower than this are skipped: 30 s, or $LCSN_BENCH_MAX_FRAME_SECONDS.
    static double max_frame_seconds() {
        const char* env = std::getenv("LCSN_BENCH_MAX_FRAME_SECONDS");
        const double v = env && *env ? std::atof(env) : 0.0;
        return v > 0.0 ? v : 30.0;
    }

    GlBench(int w, int h) {
        ctx = gl::Context::create(gl::Api::Desktop);
        const gl::Defines defines = gl::data_defines(gl::DataPath::Texture, kDataSize);
        program = std::make_unique<gl::Program>(
            "GLSL 3.30", std::vector<gl::ShaderPart>{gl::fullscreen_vertex_shader("330 core")},
            gl::library_fragment(gl::Dialect::Glsl, "330 core", defines, gl::ShaderPart{"lcsn bench main", kBenchMain, 1}));
        target = std::make_unique<gl::Target>(gl::Format::RGBA32F, w, h);
        probe = std::make_unique<gl::Target>(gl::Format::RGBA32F, kProbe, kProbe);
    }

    // Seconds of one frame `t` (after the draw, to glFinish).
    static double frame(const gl::Target& t) {
        const auto t0 = std::chrono::steady_clock::now();
        t.draw();
        gl::api().Finish();
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }

    // Best seconds of `repeat` frames after one warm-up frame; a negative value -e when a probe frame
    // (kProbe^2 pixels, after its own warm-up) predicts e > max_frame_seconds() per full frame (software
    // rasterisers on assets with density fields): the configuration is then skipped.
    double measure(const CompiledTexture& tex, glm::dvec2 origin, double scale, int repeat) {
        const GpuData data = pack_gpu_data(tex);
        gl::DataBinding binding(data, gl::DataPath::Texture, kDataSize);
        const gl::Functions& f = gl::api();
        program->use();
        binding.apply(*program, 0);
        f.Uniform2f(program->uniform("lcsn_bench_origin"), static_cast<float>(origin.x), static_cast<float>(origin.y));
        f.Uniform1f(program->uniform("lcsn_bench_scale"), static_cast<float>(scale));
        frame(*probe);
        const double estimate = frame(*probe) * (double(target->width()) * target->height()) / (kProbe * kProbe);
        if (estimate > max_frame_seconds()) return -estimate;
        double best = std::numeric_limits<double>::infinity();
        for (int i = 0; i <= repeat; ++i) {
            const double s = frame(*target);
            if (i > 0) best = std::min(best, s);  // frame 0 is the warm-up
        }
        gl::check_error("bench frame");
        return best;
    }
};

// Gaussians the shader tests per pixel: over the spot layers, cells visited x impulses per cell x
// Gaussians per kernel (mean over the bank); and the splat lower bound (in-support evaluations).
struct ShaderCost {
    double tests_per_pixel = 0.0, splat_evals_per_pixel = 0.0;
    int gaussians = 0;
    double impulses_per_cell = 0.0;
    std::string distribution;
};
ShaderCost shader_cost(const CompiledTexture& tex) {
    const nlohmann::ordered_json info = texture_info(tex);
    ShaderCost c;
    for (const auto& l : info["layers"]) {
        if (l["type"] != "spot") continue;
        const double kernels = std::max(1, l["kernels"].get<int>());
        const double ipc = l["distribution"]["impulses_per_cell"].get<double>();
        c.tests_per_pixel += l["cells_visited_per_point"].get<int>() * ipc * (l["gaussians"].get<int>() / kernels);
        c.splat_evals_per_pixel += l["gaussian_evals_per_pixel"].get<double>();
        c.gaussians += l["gaussians"].get<int>();
        if (c.distribution.empty()) {
            c.distribution = l["distribution"]["type"].get<std::string>();
            c.impulses_per_cell = ipc;
        }
    }
    return c;
}

std::string examples_dir() {
    const char* env = std::getenv("LCSN_EXAMPLES_DIR");
    return env && *env ? env : LCSN_EXAMPLES_DIR;
}

std::vector<std::string> example_assets() {
    std::vector<std::string> out;
    const std::string dir = examples_dir();
    if (DIR* d = ::opendir(dir.c_str())) {
        while (dirent* e = ::readdir(d)) {
            const std::string n = e->d_name;
            if (n.size() > 10 && n.compare(n.size() - 10, 10, ".lcsn.json") == 0) out.push_back(dir + "/" + n);
        }
        ::closedir(d);
    }
    std::sort(out.begin(), out.end());
    return out;
}

int bench_gl(const BenchArgs& a, int w, int h) {
    GlBench gb(w, h);
    const std::string rs = gb.ctx->info().renderer;
    const double pixels = static_cast<double>(w) * h;
    if (!a.json)
        std::printf("lcsn bench: backend gl (%s), %dx%d pixels, best of %d after a warm-up frame, glFinish timing\n"
                    "standard configurations: %d pixels per cell; figure assets: their default scale\n",
                    rs.c_str(), w, h, a.repeat, bench::kBenchPixelsPerCell);
    bool header = false;
    const auto report = [&](const std::string& key, const std::string& name, const ShaderCost& c, double seconds) {
        if (seconds < 0.0) {
            if (a.json) {
                nlohmann::ordered_json j;
                j["command"] = "bench";
                j["backend"] = "gl";
                j["renderer_string"] = rs;
                j[key] = name;
                j["skipped"] = "estimated frame time over the limit";
                j["estimated_seconds"] = -seconds;
                j["width"] = w;
                j["height"] = h;
                std::cout << j.dump() << std::endl;
            } else {
                std::printf("%-40s skipped: a frame would take about %.0f s (limit %.0f s)\n", name.c_str(), -seconds,
                            GlBench::max_frame_seconds());
                std::fflush(stdout);
            }
            return;
        }
        const double fps = seconds > 0.0 ? 1.0 / seconds : 0.0;
        const double mpix = fps * pixels / 1e6;
        if (a.json) {
            nlohmann::ordered_json j;
            j["command"] = "bench";
            j["backend"] = "gl";
            j["renderer_string"] = rs;
            j[key] = name;
            j["gaussians"] = c.gaussians;
            j["distribution"] = c.distribution;
            j["impulses_per_cell"] = c.impulses_per_cell;
            j["width"] = w;
            j["height"] = h;
            j["repeat"] = a.repeat;
            j["seconds"] = seconds;
            j["fps"] = fps;
            j["mpix_per_s"] = mpix;
            j["gaussian_evals_per_pixel"] = c.tests_per_pixel;
            j["splat_gaussian_evals_per_pixel"] = c.splat_evals_per_pixel;
            std::cout << j.dump() << std::endl;
            return;
        }
        if (!header) {
            std::printf("%-40s %-9s %8s %9s %9s %9s %10s %10s\n", "config / asset", "distrib", "imp/cell", "gaussians",
                        "fps", "Mpix/s", "evals/px", "splat/px");
            header = true;
        }
        std::printf("%-40s %-9s %8.3g %9d %9.3f %9.2f %10.1f %10.3f\n", name.c_str(), c.distribution.c_str(),
                    c.impulses_per_cell, c.gaussians, fps, mpix, c.tests_per_pixel, c.splat_evals_per_pixel);
        std::fflush(stdout);
    };
    for (const bench::BenchConfig& c : bench::standard_configs()) {
        validate(c.texture, c.name);
        const CompiledTexture tex = compile(c.texture);
        report("config", c.name, shader_cost(tex), gb.measure(tex, {0.0, 0.0}, 1.0 / bench::kBenchPixelsPerCell, a.repeat));
    }
    const RenderParams defaults;
    for (const std::string& path : example_assets()) {
        const CompiledTexture tex = compile(load_asset(path));
        const std::string name = path.substr(path.find_last_of('/') + 1);
        report("asset", name, shader_cost(tex), gb.measure(tex, defaults.origin, defaults.scale, a.repeat));
    }
    return kExitOk;
}

// `--filter`: the point evaluator against evaluate_filtered (docs/model.md section 12) on the standard
// configurations, each pixel's footprint (scale, 0), (0, scale) with scale = 0.1, 1, 4 and 20 cells per
// pixel, both per pixel on the same image; the ratio is the filtered cost over the unfiltered.
int bench_filter(const BenchArgs& a, RenderParams base) {
    constexpr double kFootprints[] = {0.1, 1.0, 4.0, 20.0};
    if (!a.json)
        std::printf("lcsn bench --filter: backend cpu, %dx%d pixels, per-pixel point evaluator, best of %d; "
                    "footprint = pixel = N cells, sigma_f %.2f pixels\n",
                    base.width, base.height, a.repeat, filtering::kSigma);
    bool header = false;
    for (const bench::BenchConfig& c : bench::standard_configs()) {
        const CompiledTexture tex = compile(c.texture);
        for (double f : kFootprints) {
            RenderParams rp = base;
            rp.scale = f;
            rp.splat = false;
            const Result u = measure(tex, rp, a.repeat);
            rp.filter = true;
            const Result fl = measure(tex, rp, a.repeat);
            const double pixels = static_cast<double>(rp.width) * rp.height;
            const double rho = filter_std_ratio(tex, 0, make_footprint(glm::vec2(float(f), 0.f), glm::vec2(0.f, float(f)),
                                                                      static_cast<float>(filtering::kSigma)));
            if (a.json) {
                nlohmann::ordered_json j;
                j["command"] = "bench";
                j["backend"] = "cpu";
                j["mode"] = "filter";
                j["config"] = c.name;
                j["footprint_cells"] = f;
                j["width"] = rp.width;
                j["height"] = rp.height;
                j["threads"] = u.threads;
                j["unfiltered_seconds"] = u.seconds;
                j["filtered_seconds"] = fl.seconds;
                j["ratio"] = fl.seconds / u.seconds;
                j["std_ratio_bound"] = rho;
                std::cout << j.dump() << std::endl;
                continue;
            }
            if (!header) {
                std::printf("%-9s %9s %9s %9s %12s %12s %8s %8s\n", "distrib", "imp/cell", "gaussians", "footprint",
                            "unfilt Mpx/s", "filt Mpx/s", "ratio", "rho");
                header = true;
            }
            std::printf("%-9s %9g %9d %9g %12.3f %12.3f %8.2f %8.3f\n", bench::distribution_name(c.distribution),
                        c.impulses_per_cell, c.gaussians, f, pixels / 1e6 / u.seconds, pixels / 1e6 / fl.seconds,
                        fl.seconds / u.seconds, rho);
            std::fflush(stdout);
        }
    }
    return kExitOk;
}

}  // namespace

int cmd_bench(const BenchArgs& a) {
    if (a.backend != "cpu" && a.backend != "gl") {
        if (a.backend == "opengl" || a.backend == "vulkan" || a.backend == "gpu")
            throw UsageError("backend " + a.backend + " is not built yet (this build has: cpu, gl)");
        throw UsageError("unknown backend " + a.backend + " (this build has: cpu, gl)");
    }
    RenderParams base;
    base.width = base.height = bench::kBenchSize;
    if (!a.size.empty()) {
        const glm::ivec2 s = parse_size(a.size, "--size");
        base.width = s.x;
        base.height = s.y;
    }
    check_size(glm::ivec2(base.width, base.height), "--size");
    base.scale = 1.0 / bench::kBenchPixelsPerCell;
    base.channel = Channel::Value;
    base.threads = a.threads;
    const double pixels = static_cast<double>(base.width) * base.height;
    if (a.filter) {
        if (a.backend != "cpu") throw UsageError("--filter: only --backend cpu in this build (the shaders are not filtered yet)");
        if (a.size.empty()) base.width = base.height = 256;
        return bench_filter(a, base);
    }
    if (a.backend == "gl") return bench_gl(a, base.width, base.height);

    if (!a.json)
        std::printf("lcsn bench: backend cpu, %dx%d pixels, %d pixels per cell, channel value, best of %d\n",
                    base.width, base.height, bench::kBenchPixelsPerCell, a.repeat);
    bool header = false;
    const auto report = [&](const bench::BenchConfig& c, const char* renderer, const Result& r, double evals_px,
                            double expected_px, double tests_px) {
        const double mpix = r.seconds > 0.0 ? pixels / 1e6 / r.seconds : 0.0;
        if (a.json) {
            nlohmann::ordered_json j;
            j["command"] = "bench";
            j["backend"] = "cpu";
            j["renderer"] = renderer;
            j["config"] = c.name;
            j["gaussians"] = c.gaussians;
            j["distribution"] = bench::distribution_name(c.distribution);
            j["impulses_per_cell"] = c.impulses_per_cell;
            j["width"] = base.width;
            j["height"] = base.height;
            j["pixels_per_cell"] = bench::kBenchPixelsPerCell;
            j["threads"] = r.threads;
            j["repeat"] = a.repeat;
            j["seconds"] = r.seconds;
            j["mpix_per_s"] = mpix;
            j["gaussian_evals_per_pixel"] = evals_px;
            j["expected_gaussian_evals_per_pixel"] = expected_px;
            if (tests_px > 0.0) j["gaussian_tests_per_pixel"] = tests_px;
            std::cout << j.dump() << std::endl;
            return;
        }
        if (!header) {
            std::printf("%-8s %-9s %9s %9s %9s %10s %10s %9s %7s\n", "renderer", "distrib", "imp/cell", "gaussians",
                        "Mpix/s", "evals/px", "expected", "seconds", "threads");
            header = true;
        }
        std::printf("%-8s %-9s %9g %9d %9.2f %10.3f %10.3f %9.4f %7d\n", renderer,
                    bench::distribution_name(c.distribution), c.impulses_per_cell, c.gaussians, mpix, evals_px,
                    expected_px, r.seconds, r.threads);
        std::fflush(stdout);
    };

    double j8_evals_px = 0.0;
    for (const bench::BenchConfig& c : bench::standard_configs()) {
        validate(c.texture, c.name);
        const CompiledTexture tex = compile(c.texture);
        const double expected = layer_moments(tex, 0).gaussian_evals;
        const Result r = measure(tex, base, a.repeat);
        const double evals_px = static_cast<double>(r.evals) / pixels;
        if (c.gaussians == 8 && c.distribution == DistributionType::Jittered) j8_evals_px = evals_px;
        report(c, "splat", r, evals_px, expected, 0.0);
    }

    // The point evaluator on J = 8 jittered: it evaluates the same in-support (pixel, Gaussian) pairs as
    // the splat renderer (so its evals/px is the splat count), but tests every Gaussian of every impulse
    // in (ceil(2R)+1)^2 cells per pixel.
    const bench::BenchConfig point_cfg{"J8-jittered", 8, DistributionType::Jittered, 1.0,
                                       bench::bench_texture(8, DistributionType::Jittered, 1.0)};
    const CompiledTexture tex = compile(point_cfg.texture);
    const CSpot& sp = std::get<CSpot>(tex.layers[0].body);
    RenderParams prp = base;
    prp.splat = false;
    const Result r = measure(tex, prp, a.repeat);
    const double tests = static_cast<double>(cells_visited_per_point(sp.support)) * point_cfg.impulses_per_cell *
                         point_cfg.gaussians;
    report(point_cfg, "point", r, j8_evals_px, layer_moments(tex, 0).gaussian_evals, tests);
    return kExitOk;
}

}  // namespace lcsn::cli
