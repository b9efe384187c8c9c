// `lcsn render ASSET -o OUT`: validate everything, render, write atomically, report.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>
#include <string>

#include <sys/stat.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "lcsn/asset.hpp"
#include "lcsn/compiled.hpp"
#include "lcsn/image_io.hpp"
#include "lcsn/render.hpp"
#include "lcsn/gl/gl.hpp"
#include "lcsn/gl/shaderlib.hpp"

namespace lcsn::cli {
namespace {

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
    int seed_offset = 0;             // realisation: apply_seed_offset (0 = the asset as it is)
    bool filter = false;             // footprint-filtered evaluation (per pixel)
    double filter_sigma = 0.0;       // set only when filter_sigma_given (else filtering::kSigma)
    bool filter_sigma_given = false;
    double tilt_degrees = 0.0;       // --perspective: set only when perspective_given
    bool perspective_given = false;
    int supersample = 1;             // N x N samples per pixel
    bool supersample_gaussian = false;  // weight them by the footprint Gaussian
};

std::string fmt_double(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
}

const char* channel_name(Channel c) {
    switch (c) {
        case Channel::Value: return "value";
        case Channel::Gradient: return "gradient";
        case Channel::Normal: return "normal";
    }
    return "?";
}

// Fails early (before any rendering) when the output cannot possibly be written.
void check_output_path(const std::string& path) {
    struct stat st {};
    if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
        throw InputError("cannot write " + path + ": it is a directory");
    const size_t slash = path.find_last_of('/');
    const std::string dir = slash == std::string::npos ? "." : slash == 0 ? "/" : path.substr(0, slash);
    if (::stat(dir.c_str(), &st) != 0)
        throw InputError("cannot write " + path + ": folder " + dir + ": " + std::strerror(errno));
    if (!S_ISDIR(st.st_mode)) throw InputError("cannot write " + path + ": " + dir + " is not a folder");
    if (::access(dir.c_str(), W_OK | X_OK) != 0)
        throw InputError("cannot write " + path + ": folder " + dir + ": " + std::strerror(errno));
}

// A progress bar on stderr, drawn only after the render has run for a while.
class ProgressBar {
public:
    void operator()(double fraction) {
        const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
        if (!shown_ && (fraction >= 1.0 || elapsed < 0.5)) return;
        shown_ = true;
        constexpr int kWidth = 40;
        const int filled = static_cast<int>(std::lround(std::min(std::max(fraction, 0.0), 1.0) * kWidth));
        std::string bar(static_cast<size_t>(filled), '#');
        bar.append(static_cast<size_t>(kWidth - filled), '-');
        std::fprintf(stderr, "\rrendering [%s] %3d%%  %.1f s", bar.c_str(), static_cast<int>(fraction * 100.0 + 1e-9),
                     elapsed);
        if (fraction >= 1.0) std::fputs("\n", stderr);
        std::fflush(stderr);
    }

private:
    std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
    bool shown_ = false;
};


// `--backend cpu` (the splat renderer, or --reference: the point evaluator) or `--backend gl`
// (GpuRenderer: the GLSL shader library on a headless EGL context). Every argument and the asset are
// validated before a GL context is created, so a broken asset never reaches the GPU.
int render(const RenderArgs& a, const std::string& backend) {
    if (backend != "cpu" && backend != "gl") throw UsageError("--backend " + backend + ": must be cpu or gl");
    const bool gl = backend == "gl";
    if (gl && a.reference) throw UsageError("--reference is a CPU renderer: use it with --backend cpu");
    // 1. Arguments (no file is touched until every check has passed).
    RenderParams rp;
    if (!a.size.empty()) {
        const glm::ivec2 s = parse_size(a.size, "--size");
        rp.width = s.x;
        rp.height = s.y;
    }
    check_size(glm::ivec2(rp.width, rp.height), "--size");
    if (!a.origin.empty()) rp.origin = parse_pair(a.origin, "--origin");
    if (a.scale_given) rp.scale = a.scale;
    if (!(rp.scale > 0.0) || !std::isfinite(rp.scale))
    {
        std::ostringstream v;
        v << a.scale;
        throw InputError("--scale " + v.str() + ": must be finite and > 0 (texture units per pixel)");
    }
    rp.channel = a.channel == "gradient" ? Channel::Gradient : a.channel == "normal" ? Channel::Normal : Channel::Value;
    if (a.bump_given) {
        if (!std::isfinite(a.bump)) throw InputError("--bump: must be finite");
        rp.bump = static_cast<float>(a.bump);
    }
    if (!(a.gradient_scale >= 0.0) || !std::isfinite(a.gradient_scale))
        throw InputError("--gradient-scale: must be finite and >= 0 (0 = 0.5 / max |g| of the image)");
    rp.threads = a.threads;
    rp.splat = !a.reference;
    if (a.filter_sigma_given && !a.filter && !a.supersample_gaussian)
        throw UsageError("--filter-sigma needs --filter or --supersample-gaussian");
    if (a.supersample_gaussian && a.supersample < 2) throw UsageError("--supersample-gaussian needs --supersample N, N >= 2");
    rp.supersample_gaussian = a.supersample_gaussian;
    if (a.filter_sigma_given) {
        if (!(a.filter_sigma >= 0.0) || !std::isfinite(a.filter_sigma)) {
            std::ostringstream v;
            v << a.filter_sigma;
            throw InputError("--filter-sigma " + v.str() + ": must be finite and >= 0 (footprint standard deviation, pixels)");
        }
        rp.filter_sigma = static_cast<float>(a.filter_sigma);
    }
    rp.filter = a.filter;
    if (a.perspective_given) {
        if (!(a.tilt_degrees >= 0.0 && a.tilt_degrees <= kMaxTiltDegrees)) {
            std::ostringstream v;
            v << a.tilt_degrees;
            throw InputError("--perspective " + v.str() +
                             ": must be in [0, 63] degrees (the horizon must stay above the image: tan(tilt) < 2)");
        }
        rp.tilt_degrees = a.tilt_degrees;
    }
    rp.supersample = a.supersample;
    if (rp.supersample > 1 && rp.filter) throw UsageError("--supersample and --filter are exclusive");
    if (gl && rp.supersample > 1)
        throw UsageError("--supersample is CPU-only in this build: use --backend cpu (--filter and --perspective run on both)");
    if (a.reference && (rp.filter || a.perspective_given || rp.supersample > 1))
        throw UsageError("--filter, --perspective and --supersample already evaluate every pixel: drop --reference");

    WriteOptions wo;
    wo.bits = a.bits;
    wo.gradient_scale = a.gradient_scale;
    ImageFormat format;
    try {
        format = image_format_for(a.output);
    } catch (const std::invalid_argument& e) {
        throw InputError(std::string("-o ") + e.what());
    }
    try {
        resolve_bits(format, wo);
    } catch (const std::invalid_argument& e) {
        throw InputError("--bits " + std::to_string(a.bits) + ": " + e.what());
    }
    check_output_path(a.output);

    // 2. The asset.
    Texture texture = load_asset(a.asset);  // AssetError: "<file>: <field>: <problem>"
    // No --scale: the asset's natural render scale when it has one (a fitted asset: the example's pixels).
    const char* scale_source = a.scale_given ? "option" : "default";
    if (!a.scale_given && texture.render_scale) {
        rp.scale = *texture.render_scale;
        scale_source = "asset";
    }
    CompiledTexture tex;
    try {
        tex = compile(texture);
    } catch (const std::exception& e) {
        throw InputError(a.asset + ": " + e.what());
    }
    apply_seed_offset(tex, a.seed_offset);

    // 3. Render.
    ProgressBar bar;
    if (::isatty(STDERR_FILENO)) rp.progress = [&bar](double f) { bar(f); };
    RenderStats stats;
    Image img;
    std::string gl_renderer;
    if (gl) {
        // Context and shader errors are lcsn::gl::Error / ShaderError (dialect, file:line, driver log): exit 1.
        std::unique_ptr<lcsn::gl::Context> ctx = lcsn::gl::Context::create(lcsn::gl::Api::Desktop);
        gl_renderer = ctx->info().renderer;
        lcsn::gl::GpuRenderer gpu(*ctx);
        try {
            gpu.set_texture(tex);
        } catch (const std::invalid_argument& e) {
            throw InputError(a.asset + ": does not fit the GPU data layout: " + e.what());
        }
        const auto t0 = std::chrono::steady_clock::now();
        img = gpu.render(rp);
        stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        stats.threads = 1;
        if (rp.progress) rp.progress(1.0);
    } else {
        img = render(tex, rp, &stats);
    }

    double lo = std::numeric_limits<double>::infinity(), hi = -lo, sum = 0.0;
    for (float v : img.pixels) {
        lo = std::min(lo, double(v));
        hi = std::max(hi, double(v));
        sum += v;
    }
    const double mean = img.pixels.empty() ? 0.0 : sum / static_cast<double>(img.pixels.size());

    // 4. Write (atomic: nothing is left behind on failure).
    WriteReport wr;
    write_image(img, a.output, wo, &wr);

    // 5. Report.
    const bool per_pixel = rp.filter || rp.tilt_degrees != 0.0 || rp.supersample > 1;  // no splatting
    const double pixels = static_cast<double>(rp.width) * rp.height;
    const double mpix_s = stats.seconds > 0.0 ? pixels / 1e6 / stats.seconds : 0.0;
    const double evals_px = static_cast<double>(stats.gaussian_evals) / pixels;
    if (a.json) {
        nlohmann::ordered_json j;
        j["command"] = "render";
        j["asset"] = a.asset;
        j["output"] = a.output;
        j["width"] = rp.width;
        j["height"] = rp.height;
        j["scale"] = rp.scale;
        j["scale_source"] = scale_source;
        j["channel"] = channel_name(rp.channel);
        j["seed_offset"] = a.seed_offset;
        j["threads"] = stats.threads;
        j["seconds"] = stats.seconds;
        j["mpix_per_s"] = mpix_s;
        // The point evaluator does not count its evaluations.
        j["gaussian_evals_per_pixel"] = rp.splat && !gl && !per_pixel ? nlohmann::ordered_json(evals_px) : nlohmann::ordered_json(nullptr);
        j["min"] = lo;
        j["max"] = hi;
        j["mean"] = mean;
        j["renderer"] = gl ? "gl" : rp.splat && !per_pixel ? "splat" : "point";
        j["filter"] = rp.filter;
        if (rp.filter || rp.supersample_gaussian) j["filter_sigma"] = rp.filter_sigma;
        j["perspective"] = rp.tilt_degrees;
        j["supersample"] = rp.supersample;
        j["supersample_gaussian"] = rp.supersample_gaussian;
        j["backend"] = backend;
        if (gl) j["renderer_string"] = gl_renderer;
        j["bits"] = wr.bits;
        j["float"] = wr.float_data;
        if (wr.gradient_encoded) j["gradient_scale"] = wr.gradient_scale;
        std::cout << j.dump() << std::endl;
    } else {
        std::ostringstream s;
        s.precision(4);
        s << "wrote " << a.output << ": " << rp.width << "x" << rp.height << " " << channel_name(rp.channel) << ", "
          << (wr.float_data ? (wr.bits == 16 ? "half" : "float") : std::to_string(wr.bits) + "-bit") << ", "
          << (gl ? "gl (" + gl_renderer + ")" : rp.splat && !per_pixel ? "splat" : "point") << " renderer"
          << (rp.filter ? ", filtered" : "") << (rp.tilt_degrees != 0.0 ? ", perspective" : "")
          << (rp.supersample > 1 ? ", " + std::to_string(rp.supersample) + "x" + std::to_string(rp.supersample) + " supersampled" : "")
          << ", " << stats.seconds
          << " s (" << mpix_s << " Mpix/s";
        if (!gl) s << ", " << stats.threads << " threads";
        s << ")";
        if (rp.splat && !gl && !per_pixel) s << ", " << evals_px << " Gaussian evals/pixel";
        s << ", min " << lo << " max " << hi << " mean " << mean;
        if (wr.gradient_encoded) s << ", stored as 0.5 + " << wr.gradient_scale << " g";
        std::cout << s.str() << std::endl;
    }
    return kExitOk;
}

}  // namespace

int cmd_render(int argc, char** argv) {
    const RenderParams defaults;
    CLI::App app{command_summary("render"), "lcsn render"};
    app.footer(kMainFooter);
    RenderArgs ra;
    std::string backend = "cpu";
    app.add_option("asset", ra.asset, "The .lcsn.json asset")->required();
    app.add_option("-o,--output", ra.output, "Output image: .png, .exr, .tif or .tiff")->required();
    app.add_option("--size", ra.size,
                   "Image size WxH in pixels (default " + std::to_string(defaults.width) + "x" +
                       std::to_string(defaults.height) + ")");
    app.add_option("--origin", ra.origin,
                   "Texture point X,Y at the image's top-left corner (default " + fmt_double(defaults.origin.x) +
                       "," + fmt_double(defaults.origin.y) + "); negative values: --origin=-4,2");
    app.add_option("--scale", ra.scale,
                   "Texture units per pixel (default: the asset's render_scale, else " + fmt_double(defaults.scale) + ")");
    app.add_option("--channel", ra.channel, "value (1 channel), gradient (2) or normal (3); default value")
        ->check(CLI::IsMember({"value", "gradient", "normal"}));
    app.add_option("--bump", ra.bump, "Normal channel: bump strength (default " + fmt_double(defaults.bump) + ")");
    app.add_option("--bits", ra.bits,
                   "Bits per channel: PNG 8 (default) | 16; TIFF 8 (default) | 16 | 32 (float); "
                   "EXR 16 (half) | 32 (float, default)")
        ->check(CLI::IsMember({8, 16, 32}));
    app.add_option("--gradient-scale", ra.gradient_scale,
                   "Gradient channel in PNG/TIFF integer formats: stored as 0.5 + S * g; "
                   "default 0 = 0.5 / max |g| of the image (reported)");
    app.add_option("--threads", ra.threads, "Worker threads (default 0 = all hardware threads)")
        ->check(CLI::Range(0, 4096));
    app.add_flag("--json", ra.json, "Print one JSON line of results on stdout");
    app.add_option("--backend", backend,
                   "cpu (default: the splat renderer) or gl (the GLSL shader library on a headless EGL context)")
        ->check(CLI::IsMember({"cpu", "gl"}));
    app.add_flag("--reference", ra.reference,
                 "Evaluate every pixel with the point evaluator (slow reference) instead of splatting");
    app.add_option("--seed-offset", ra.seed_offset,
                   "Realisation: every layer seed becomes seed ^ hash(offset), as the shaders' "
                   "LCSN_SEED_OFFSET (docs/model.md section 7); default 0 = the asset as it is");
    app.add_flag("--filter", ra.filter,
                 "Anti-aliased: each pixel filtered by its footprint Gaussian (docs/model.md section 12)");
    app.add_option("--filter-sigma", ra.filter_sigma,
                   "With --filter: the footprint's standard deviation in pixels (default " +
                       fmt_double(lcsn::filtering::kSigma) + ")");
    app.add_option("--perspective", ra.tilt_degrees,
                   "View the texture as a plane tilted by this many degrees, the top receding "
                   "(0 to 63; camera in docs/model.md section 12)");
    app.add_option("--supersample", ra.supersample,
                   "N x N point samples per pixel, averaged (a ground truth; not with --filter)")
        ->check(CLI::Range(1, 64));
    app.add_flag("--supersample-gaussian", ra.supersample_gaussian,
                 "With --supersample: spread the samples over +-2 footprint sigmas and weight them by the "
                 "footprint Gaussian (--filter-sigma), the numerical form of --filter");
    if (const int exit_code = parse_command_line(app, argc, argv, "render"); exit_code >= 0) return exit_code;
    ra.bump_given = app.count("--bump") > 0;
    ra.scale_given = app.count("--scale") > 0;
    ra.filter_sigma_given = app.count("--filter-sigma") > 0;
    ra.perspective_given = app.count("--perspective") > 0;
    return run_command(app, "render", [&] { return render(ra, backend); });
}

}  // namespace lcsn::cli
