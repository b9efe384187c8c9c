// `lcsn bench --backend cpu`: speed of the splat renderer on the standard configurations
// (bench_configs.hpp), plus the per-pixel point evaluator on J = 8 jittered for comparison.
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "bench_configs.hpp"
#include "cli.hpp"
#include "lcsn/asset.hpp"
#include "lcsn/compiled.hpp"
#include "lcsn/moments.hpp"
#include "lcsn/render.hpp"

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

}  // namespace

int cmd_bench(const BenchArgs& a) {
    if (a.backend != "cpu") {
        if (a.backend == "gl" || a.backend == "opengl" || a.backend == "vulkan" || a.backend == "gpu")
            throw UsageError("backend " + a.backend + " is not built yet (this build has: cpu)");
        throw UsageError("unknown backend " + a.backend + " (this build has: cpu)");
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
