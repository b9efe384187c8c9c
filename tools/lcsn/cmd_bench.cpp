// `lcsn bench --backend cpu`: speed of the splat renderer on the standard configurations
// (bench_configs.hpp), plus the per-pixel point evaluator on J = 8 jittered for comparison.
// `lcsn bench --backend gl`: the GLSL shader library (one fragment per pixel, lcsn_eval_uv) on the
// standard configurations and on the paper's figure assets (examples/*.lcsn.json), on a headless EGL
// context: one warm-up frame, then the best of --repeat frames, each timed from the draw to glFinish.
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <dirent.h>
#include <fstream>
#include <memory>
#include <cstdio>
#include <iostream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "bench_configs.hpp"
#include "lcsn/evaluate.hpp"
#include "cli.hpp"
#include "lcsn/asset.hpp"
#include "lcsn/compiled.hpp"
#include "lcsn/moments.hpp"
#include "lcsn/render.hpp"
#include "lcsn/specialize.hpp"
#include "lcsn/gl/gl.hpp"
#include "lcsn/gl/shaderlib.hpp"

namespace lcsn::cli {
namespace {

struct BenchArgs {
    std::string backend = "cpu";
    std::string size;                // "WxH"; empty = 1024x1024
    int threads = 0;
    bool json = false;
    int repeat = 3;
    // Asset mode (`--asset`): one asset instead of the standard configurations.
    std::string asset;
    double scale = 0.0;              // set only when scale_given (else RenderParams{} default)
    bool scale_given = false;
    bool footprints_given = false;
    std::string shader = "generic";  // generic | specialized | all (backend gl)
    std::vector<std::string> defines;  // NAME=VALUE library options (backend gl, --asset)
    std::string features = "asset";  // backend gl: asset (options from the data's feature bits) | all
    bool filter = false;             // filtered vs unfiltered point evaluation (CPU or GL)
    std::vector<double> footprints{0.1, 1.0, 4.0, 20.0};  // --filter: footprints in cells per pixel
    std::string outputs = "value+gradient";  // --asset --backend gl: lcsn_eval_uv | value: lcsn_eval_value_uv
};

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
// With LCSN_BENCH_FILTERED 1 (`--filter`): lcsn_eval_uv_filtered, the footprint being the pixel
// (dpdx = (scale, 0), dpdy = (0, scale)), as the CPU --filter bench.
const char* kBenchMain = R"(// lcsn bench main
#ifndef LCSN_BENCH_FILTERED
#define LCSN_BENCH_FILTERED 0
#endif
#ifndef LCSN_BENCH_VALUE_ONLY
#define LCSN_BENCH_VALUE_ONLY 0
#endif
uniform vec2 lcsn_bench_origin;
uniform float lcsn_bench_scale;
out vec4 lcsn_color;
void main() {
    vec2 p = lcsn_bench_origin + gl_FragCoord.xy * lcsn_bench_scale;
#if LCSN_BENCH_FILTERED
    vec3 e = lcsn_eval_uv_filtered(p, vec2(lcsn_bench_scale, 0.0), vec2(0.0, lcsn_bench_scale));
#elif LCSN_BENCH_VALUE_ONLY
    vec3 e = vec3(lcsn_eval_value_uv(p), 0.0, 0.0);   // --outputs value
#else
    vec3 e = lcsn_eval_uv(p);
#endif
    lcsn_color = vec4(e.x, e.y, e.z, 1.0);
}
)";

struct GlBench {
    std::unique_ptr<gl::Context> ctx;
    gl::Program* program = nullptr;
    std::unique_ptr<gl::Target> target, probe;
    static constexpr int kDataSize = 2048;
    static constexpr int kProbe = 32;               // probe frame side, pixels
    // Frames estimated slower than this are skipped: 30 s, or $LCSN_BENCH_MAX_FRAME_SECONDS.
    static double max_frame_seconds() {
        const char* env = std::getenv("LCSN_BENCH_MAX_FRAME_SECONDS");
        const double v = env && *env ? std::atof(env) : 0.0;
        return v > 0.0 ? v : 30.0;
    }

    bool asset_features = true;      // --features asset: a program per texture, without the features it does not use
    std::map<std::string, std::unique_ptr<gl::Program>> programs;  // by feature options

    GlBench(int w, int h, bool asset_features) : asset_features(asset_features) {
        ctx = gl::Context::create(gl::Api::Desktop);
        target = std::make_unique<gl::Target>(gl::Format::RGBA32F, w, h);
        probe = std::make_unique<gl::Target>(gl::Format::RGBA32F, kProbe, kProbe);
    }

    void use_program_for(const GpuData& data, bool filtered = false) {
        gl::Defines defines = gl::data_defines(gl::DataPath::Texture, kDataSize);
        if (asset_features)
            for (const auto& d : gl::feature_defines(data)) defines.push_back(d);
        if (filtered) defines.emplace_back("LCSN_BENCH_FILTERED", "1");
        std::string key;
        for (const auto& d : defines) key += d.first + "=" + d.second + ";";
        auto& p = programs[key];
        if (!p)
            p = std::make_unique<gl::Program>(
                "GLSL 3.30", std::vector<gl::ShaderPart>{gl::fullscreen_vertex_shader("330 core")},
                gl::library_fragment(gl::Dialect::Glsl, "330 core", defines, gl::ShaderPart{"lcsn bench main", kBenchMain, 1}));
        program = p.get();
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
    double measure(const CompiledTexture& tex, glm::dvec2 origin, double scale, int repeat, bool filtered = false) {
        const GpuData data = pack_gpu_data(tex);
        gl::DataBinding binding(data, gl::DataPath::Texture, kDataSize);
        const gl::Functions& f = gl::api();
        use_program_for(data, filtered);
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
        const double drawn = l["distribution"]["impulses_drawn_per_cell"].get<double>();  // < ipc with an impulse window
        c.tests_per_pixel += l["cells_visited_per_point"].get<int>() * drawn * (l["gaussians"].get<int>() / kernels);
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
    GlBench gb(w, h, a.features == "asset");
    const std::string rs = gb.ctx->info().renderer;
    const double pixels = static_cast<double>(w) * h;
    if (!a.json)
        std::printf("lcsn bench: backend gl (%s), %dx%d pixels, best of %d after a warm-up frame, glFinish timing\n"
                    "standard configurations: %d pixels per cell; figure assets: their default scale; features: %s\n",
                    rs.c_str(), w, h, a.repeat, bench::kBenchPixelsPerCell, a.features.c_str());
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
            j["features"] = a.features;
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
// configurations, each pixel's footprint (scale, 0), (0, scale) with scale = each of --footprints (default
// 0.1, 1, 4 and 20) cells per pixel, both per pixel on the same image; the ratio is the filtered cost
// over the unfiltered.
int bench_filter(const BenchArgs& a, RenderParams base) {
    if (!a.json)
        std::printf("lcsn bench --filter: backend cpu, %dx%d pixels, per-pixel point evaluator, best of %d; "
                    "footprint = pixel = N cells, sigma_f %.2f pixels\n",
                    base.width, base.height, a.repeat, filtering::kSigma);
    bool header = false;
    for (const bench::BenchConfig& c : bench::standard_configs()) {
        const CompiledTexture tex = compile(c.texture);
        for (double f : a.footprints) {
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

// `--filter --backend gl`: lcsn_eval_uv_filtered against lcsn_eval_uv on the standard configurations,
// footprint = pixel = each of --footprints cells, same target, frames timed to glFinish (best of --repeat
// after a warm-up); the ratio is the filtered frame time over the unfiltered one.
int bench_filter_gl(const BenchArgs& a, int w, int h) {
    GlBench gb(w, h, a.features == "asset");
    const std::string rs = gb.ctx->info().renderer;
    const double pixels = static_cast<double>(w) * h;
    if (!a.json)
        std::printf("lcsn bench --filter: backend gl (%s), %dx%d pixels, best of %d after a warm-up frame; "
                    "footprint = pixel = N cells, sigma_f %.2f pixels\n",
                    rs.c_str(), w, h, a.repeat, filtering::kSigma);
    bool header = false;
    for (const bench::BenchConfig& c : bench::standard_configs()) {
        const CompiledTexture tex = compile(c.texture);
        for (double f : a.footprints) {
            const double u = gb.measure(tex, {0.0, 0.0}, f, a.repeat, false);
            const double fl = gb.measure(tex, {0.0, 0.0}, f, a.repeat, true);
            const double rho = filter_std_ratio(tex, 0, make_footprint(glm::vec2(float(f), 0.f), glm::vec2(0.f, float(f)),
                                                                      static_cast<float>(filtering::kSigma)));
            const bool skipped = u < 0.0 || fl < 0.0;
            if (a.json) {
                nlohmann::ordered_json j;
                j["command"] = "bench";
                j["backend"] = "gl";
                j["mode"] = "filter";
                j["renderer_string"] = rs;
                j["config"] = c.name;
                j["footprint_cells"] = f;
                j["width"] = w;
                j["height"] = h;
                j["unfiltered_seconds"] = u;
                j["filtered_seconds"] = fl;
                j["ratio"] = skipped ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(fl / u);
                if (skipped) j["skipped"] = "estimated frame time over the limit (negative seconds: the estimate)";
                j["std_ratio_bound"] = rho;
                std::cout << j.dump() << std::endl;
                continue;
            }
            if (!header) {
                std::printf("%-9s %9s %9s %9s %12s %12s %8s %8s\n", "distrib", "imp/cell", "gaussians", "footprint",
                            "unfilt Mpx/s", "filt Mpx/s", "ratio", "rho");
                header = true;
            }
            if (skipped) {
                std::printf("%-9s %9g %9d %9g skipped: a frame would take about %.0f s (limit %.0f s)\n",
                            bench::distribution_name(c.distribution), c.impulses_per_cell, c.gaussians, f,
                            std::max(-u, -fl), GlBench::max_frame_seconds());
            } else {
                std::printf("%-9s %9g %9d %9g %12.3f %12.3f %8.2f %8.3f\n", bench::distribution_name(c.distribution),
                            c.impulses_per_cell, c.gaussians, f, pixels / 1e6 / u, pixels / 1e6 / fl, fl / u, rho);
            }
            std::fflush(stdout);
        }
    }
    return kExitOk;
}

// ---- Asset mode: one asset, measured the way ../shared/peers/glbench.c measures a peer shader ----------
// GL: the program is built (compile + link timed as compile_ms), two warm-up frames are drawn (the
// first one timed as first_frame_ms: llvmpipe and most drivers finish compiling at the first draw),
// then --repeat frames, each timed from the draw to glFinish; ms_per_frame is their mean, Mpix/s
// follows from it. CPU: the splat renderer, --repeat runs, the mean reported the same way.

nlohmann::ordered_json asset_line(const BenchArgs& a, const std::string& backend, const std::string& shader, int w,
                                  int h, double scale, const CompiledTexture& tex) {
    nlohmann::ordered_json j;
    j["command"] = "bench";
    j["asset"] = a.asset;
    j["backend"] = backend;
    j["shader"] = shader;
    j["width"] = w;
    j["height"] = h;
    j["scale"] = scale;
    j["evals_per_pixel"] = texture_info(tex)["totals"]["gaussian_evals_per_pixel"];
    return j;
}

void print_asset_line(const BenchArgs& a, const nlohmann::ordered_json& j) {
    if (a.json) {
        std::cout << j.dump() << std::endl;
        return;
    }
    std::printf("%-9s %-8s %-11s %5dx%-5d scale %-10.6g %9.3f Mpix/s %11.2f ms/frame", j["asset"].get<std::string>().c_str(),
                j["backend"].get<std::string>().c_str(), j["shader"].get<std::string>().c_str(), j["width"].get<int>(),
                j["height"].get<int>(), j["scale"].get<double>(), j["mpix_per_s"].get<double>(),
                j["ms_per_frame"].get<double>());
    if (j.contains("compile_ms"))
        std::printf("  compile %.1f ms, first frame %.1f ms", j["compile_ms"].get<double>(),
                    j["first_frame_ms"].get<double>());
    std::printf("  evals/px %.3f  %s\n", j["evals_per_pixel"].get<double>(), j["renderer_string"].get<std::string>().c_str());
    std::fflush(stdout);
}

int bench_asset(const BenchArgs& a, int w, int h) {
    const CompiledTexture tex = compile(load_asset(a.asset));
    const RenderParams defaults;
    const double scale = a.scale_given ? a.scale : defaults.scale;
    const double pixels = static_cast<double>(w) * h;
    if (a.backend == "cpu") {
        RenderParams rp;
        rp.width = w;
        rp.height = h;
        rp.scale = scale;
        rp.origin = defaults.origin;
        rp.channel = Channel::Value;
        rp.threads = a.threads;
        double total = 0.0, best = std::numeric_limits<double>::infinity();
        int threads = 1;
        for (int i = 0; i < a.repeat; ++i) {
            RenderStats st;
            render(tex, rp, &st);
            total += st.seconds;
            best = std::min(best, st.seconds);
            threads = st.threads;
        }
        const double mean = total / a.repeat;
        nlohmann::ordered_json j = asset_line(a, "cpu", "none", w, h, scale, tex);
        j["renderer"] = "splat";
        j["threads"] = threads;
        j["frames"] = a.repeat;
        j["mpix_per_s"] = pixels / 1e6 / mean;
        j["ms_per_frame"] = mean * 1e3;
        j["best_ms_per_frame"] = best * 1e3;
        j["renderer_string"] = "lcsn CPU splat renderer";
        print_asset_line(a, j);
        return kExitOk;
    }
    std::vector<std::string> shaders;
    if (a.shader == "all") shaders = {"generic", "specialized"};
    else shaders = {a.shader};
    const GpuData packed = pack_gpu_data(tex);
    std::string specialized;  // the asset's own library (lcsn pack --format glsl), before any output
    if (std::find(shaders.begin(), shaders.end(), "specialized") != shaders.end()) {
        try {
            specialized = specialized_library(packed, ShaderDialect::Glsl, a.asset);
            // Measuring where the time goes: LCSN_BENCH_SPECIALIZED_FILE replaces the asset's specialised
            // source by a file (an edited copy of `lcsn pack --format glsl`'s output, parts removed).
            if (const char* file = std::getenv("LCSN_BENCH_SPECIALIZED_FILE")) {
                std::ifstream in(file, std::ios::binary);
                if (!in) throw InputError(std::string("LCSN_BENCH_SPECIALIZED_FILE: cannot read ") + file);
                std::ostringstream ss;
                ss << in.rdbuf();
                specialized = ss.str();
            }
        } catch (const std::invalid_argument& e) {
            throw InputError(a.asset + ": --shader specialized: " + e.what());
        }
    }

    auto ctx = gl::Context::create(gl::Api::Desktop);
    const std::string rs = ctx->info().renderer;
    const gl::Functions& f = gl::api();
    gl::Target target(gl::Format::RGBA32F, w, h);
    const GpuData& data = packed;
    const auto ms_since = [](std::chrono::steady_clock::time_point t0) {
        return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    };
    for (const std::string& shader : shaders) {
        gl::Defines defines = gl::data_defines(gl::DataPath::Texture, GlBench::kDataSize);
        if (a.features == "asset")
            for (const auto& d : gl::feature_defines(data)) defines.push_back(d);
        const bool value_only = a.outputs == "value";
        if (value_only) defines.emplace_back("LCSN_BENCH_VALUE_ONLY", "1");
        for (const std::string& d : a.defines) {
            const size_t eq = d.find('=');
            if (eq == std::string::npos || eq == 0 || d.compare(0, 5, "LCSN_") != 0)
                throw UsageError("--define " + d + ": expected LCSN_NAME=VALUE");
            defines.emplace_back(d.substr(0, eq), d.substr(eq + 1));
        }
        std::vector<gl::ShaderPart> fragment;
        if (shader == "specialized") {
            // The specialised library holds its data and options; only --define applies on top.
            std::string prelude = "#version 330 core\n";
            if (value_only) prelude += "#define LCSN_BENCH_VALUE_ONLY 1\n";
            for (const std::string& d : a.defines) {
                const size_t eq = d.find('=');
                prelude += "#define " + d.substr(0, eq) + " " + d.substr(eq + 1) + "\n";
            }
            fragment = {{"prelude", prelude, 1}, {"specialised " + a.asset, specialized, 1},
                        {"lcsn bench main", kBenchMain, 1}};
        } else {
            fragment = gl::library_fragment(gl::Dialect::Glsl, "330 core", defines,
                                            gl::ShaderPart{"lcsn bench main", kBenchMain, 1});
        }
        auto t0 = std::chrono::steady_clock::now();
        gl::Program program("GLSL 3.30 " + shader, std::vector<gl::ShaderPart>{gl::fullscreen_vertex_shader("330 core")},
                            fragment);
        const double compile_ms = ms_since(t0);
        gl::DataBinding binding(data, gl::DataPath::Texture, GlBench::kDataSize);
        program.use();
        if (shader != "specialized") binding.apply(program, 0);
        f.Uniform2f(program.uniform("lcsn_bench_origin"), static_cast<float>(defaults.origin.x),
                    static_cast<float>(defaults.origin.y));
        f.Uniform1f(program.uniform("lcsn_bench_scale"), static_cast<float>(scale));
        const double first_ms = GlBench::frame(target) * 1e3;
        GlBench::frame(target);
        double total = 0.0, best = std::numeric_limits<double>::infinity();
        for (int i = 0; i < a.repeat; ++i) {
            const double sec = GlBench::frame(target);
            total += sec;
            best = std::min(best, sec);
        }
        gl::check_error("bench frame");
        const double mean = total / a.repeat;
        nlohmann::ordered_json j = asset_line(a, "gl", shader, w, h, scale, tex);
        j["features"] = shader == "specialized" ? "asset" : a.features;
        j["outputs"] = a.outputs;
        j["frames"] = a.repeat;
        j["mpix_per_s"] = pixels / 1e6 / mean;
        j["ms_per_frame"] = mean * 1e3;
        j["best_ms_per_frame"] = best * 1e3;
        j["compile_ms"] = compile_ms;
        j["first_frame_ms"] = first_ms;
        j["renderer_string"] = rs;
        if (!a.defines.empty()) j["defines"] = a.defines;
        print_asset_line(a, j);
    }
    return kExitOk;
}

int run_bench(const BenchArgs& a) {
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
    if (a.outputs != "value+gradient" && (a.filter || a.asset.empty() || a.backend != "gl"))
        throw UsageError("--outputs applies to --asset --backend gl only (without --filter)");
    if (!a.filter && a.footprints_given) throw UsageError("--footprints applies to --filter only");
    if (a.filter) {
        if (a.size.empty()) base.width = base.height = 256;
        if (a.backend == "gl") return bench_filter_gl(a, base.width, base.height);
        return bench_filter(a, base);
    }
    if (!a.asset.empty()) return bench_asset(a, base.width, base.height);
    if (a.scale_given || a.shader != "generic")
        throw UsageError("--scale and --shader apply to --asset only (the standard configurations have fixed scales)");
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
    const double tests = static_cast<double>(cells_visited_per_point(sp)) * point_cfg.impulses_per_cell *
                         point_cfg.gaussians;
    report(point_cfg, "point", r, j8_evals_px, layer_moments(tex, 0).gaussian_evals, tests);
    return kExitOk;
}

}  // namespace

int cmd_bench(int argc, char** argv) {
    CLI::App app{command_summary("bench"), "lcsn bench"};
    app.footer(kMainFooter);
    BenchArgs ba;
    app.add_option("--backend", ba.backend, "Backend to measure: cpu or gl")->required();
    app.add_option("--size", ba.size, "Image size WxH in pixels (default 1024x1024)");
    app.add_option("--threads", ba.threads, "Worker threads (default 0 = all hardware threads)")
        ->check(CLI::Range(0, 4096));
    app.add_option("--repeat", ba.repeat, "Runs per configuration; the best is reported (default 3)")
        ->check(CLI::Range(1, 1000));
    app.add_flag("--json", ba.json, "Print one JSON object per configuration, one per line, on stdout");
    app.add_option("--asset", ba.asset,
                   "Measure this .lcsn.json asset instead of the standard configurations (timed frames: --repeat)");
    app.add_option("--scale", ba.scale, "With --asset: texture units per pixel (default: the render default, 1/64)")
        ->check(CLI::PositiveNumber);
    app.add_option("--shader", ba.shader,
                   "With --asset --backend gl: generic (the library), specialized (the asset's own shader) or all")
        ->check(CLI::IsMember({"generic", "specialized", "all"}));
    app.add_option("--features", ba.features,
                   "Backend gl, generic shader: asset (compile out the features the data does not use, "
                   "gl::feature_defines; default) or all (every feature compiled in)")
        ->check(CLI::IsMember({"asset", "all"}));
    app.add_flag("--filter", ba.filter,
                 "Cost of the filtered evaluation against the unfiltered one for each footprint of --footprints "
                 "cells (cpu: evaluate_filtered; gl: lcsn_eval_uv_filtered; default size 256x256)");
    app.add_option("--footprints", ba.footprints,
                   "With --filter: the footprints measured, in cells per pixel, comma-separated "
                   "(each 0.0001 to 10000; default 0.1,1,4,20)")
        ->delimiter(',')
        ->check(CLI::Range(1e-4, 1e4));
    app.add_option("--outputs", ba.outputs,
                   "With --asset --backend gl: value+gradient (lcsn_eval_uv, what a material with a normal map "
                   "calls; default) or value (lcsn_eval_value_uv: the value alone, the peer gn-perf's work); "
                   "the JSON line's \"outputs\" says which")
        ->check(CLI::IsMember({"value+gradient", "value"}));
    app.add_option("--define", ba.defines,
                   "With --asset --backend gl: a library option NAME=VALUE (e.g. LCSN_ENABLE_LRP=0), repeatable");
    if (const int exit_code = parse_command_line(app, argc, argv, "bench"); exit_code >= 0) return exit_code;
    ba.scale_given = app.count("--scale") > 0;
    ba.footprints_given = app.count("--footprints") > 0;
    return run_command(app, "bench", [&] { return run_bench(ba); });
}

}  // namespace lcsn::cli
