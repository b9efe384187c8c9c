// `lcsn fit IMAGE -o ASSET`: an lcsn asset from an example image (docs/by-example.md). Parses its own
// arguments (main.cpp hands it argv from the subcommand on). Exit status: 0 success, 1 bad input, 2 bad usage.
//
// Hidden: `lcsn fit --bench [--ratio r] [--json]` measures lm against ellipse on the generated test set
// (mean block PSNR at J = 8) and the time of fitting a 512 x 512 example with 8 x 8 blocks and J = 8.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "lcsn/asset.hpp"
#include "lcsn/fit/fit.hpp"
#include "lcsn/fit/lattice.hpp"
#include "lcsn/fit/report.hpp"
#include "lcsn/fit/testset.hpp"
#include "lcsn/temp_files.hpp"

namespace fs = std::filesystem;

namespace lcsn::cli {

namespace {

using namespace lcsn::fit;

// "GXxGY": malformed text is bad usage (exit 2); the range is checked later (exit 1).
void parse_blocks(const std::string& text, int& gx, int& gy) {
    const size_t x = text.find_first_of("xX");
    const auto digits = [](const std::string& s) {
        return !s.empty() && s.size() <= 6 && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
    };
    if (x == std::string::npos || !digits(text.substr(0, x)) || !digits(text.substr(x + 1)))
        throw UsageError("--blocks " + text + ": expected GXxGY, e.g. 8x8");
    gx = std::stoi(text.substr(0, x));
    gy = std::stoi(text.substr(x + 1));
}

// Where the output can go: its folder exists and is writable, and the path is not a folder.
void check_output(const std::string& path) {
    if (path.empty()) throw InputError("-o: expected an output file name");
    const fs::path p(path);
    std::error_code ec;
    if (fs::is_directory(p, ec))
        throw InputError("-o " + path + ": is a folder; expected an asset file name, e.g. out.lcsn.json");
    const fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
    if (!fs::is_directory(dir, ec))
        throw InputError("-o " + path + ": the folder " + dir.string() + " does not exist; expected an existing folder");
    if (::access(dir.c_str(), W_OK | X_OK) != 0)
        throw InputError("-o " + path + ": cannot write in " + dir.string() + "; expected a writable folder");
    if (fs::exists(p, ec) && ::access(p.c_str(), W_OK) != 0)
        throw InputError("-o " + path + ": exists and is not writable; expected a writable file");
}

// out.lcsn.json -> out.r.lcsn.json (else before the last extension, else appended).
std::string channel_path(const std::string& out, const std::string& tag) {
    const std::string suffix = ".lcsn.json";
    if (out.size() > suffix.size() && out.compare(out.size() - suffix.size(), suffix.size(), suffix) == 0)
        return out.substr(0, out.size() - suffix.size()) + "." + tag + suffix;
    const fs::path p(out);
    if (p.has_extension()) return (p.parent_path() / (p.stem().string() + "." + tag + p.extension().string())).string();
    return out + "." + tag;
}

// A progress bar on stderr, only when it is a terminal.
class Progress {
public:
    Progress() : on_(::isatty(STDERR_FILENO) == 1) {}
    ~Progress() { done(); }
    void update(const char* stage, double f) {
        if (!on_) return;
        const int pct = static_cast<int>(std::lround(100.0 * f));
        if (pct == last_ && stage == stage_) return;
        last_ = pct;
        stage_ = stage;
        const int width = 30, fill = static_cast<int>(std::lround(width * f));
        std::string bar(fill, '#');
        bar += std::string(width - fill, '-');
        std::fprintf(stderr, "\r\033[Klcsn fit [%s] %3d%% %s", bar.c_str(), pct, stage);
        std::fflush(stderr);
        shown_ = true;
    }
    void done() {
        if (on_ && shown_) {
            std::fprintf(stderr, "\r\033[K");
            std::fflush(stderr);
        }
        shown_ = false;
    }

private:
    bool on_;
    bool shown_ = false;
    int last_ = -1;
    std::string stage_;
};

double round_to(double v, int digits) {
    const double s = std::pow(10.0, digits);
    return std::round(v * s) / s;
}

int run_bench(const FitOptions& base, bool json) {
    // 1. lm vs ellipse on the generated set: 256 x 256 examples, 4 x 4 blocks of 64 px, J = 8, 3 seeds.
    const int kSeeds = 3;
    double sum_lm = 0.0, sum_el = 0.0;
    int n = 0;
    if (!json)
        std::cout << "lm vs ellipse, mean block PSNR (dB), 256x256 examples, 4x4 blocks of 64 px, J = 8, r = "
                  << base.ratio << ", " << kSeeds << " seeds\n"
                  << std::left << std::setw(14) << "class" << std::right << std::setw(10) << "ellipse" << std::setw(10)
                  << "lm" << std::setw(10) << "lm-ell" << "\n";
    for (TestTexture t : test_textures()) {
        double el = 0.0, lm = 0.0;
        for (int s = 1; s <= kSeeds; ++s) {
            const Image im = plane_image(generate_test_texture(t, 256, 256, static_cast<uint32_t>(s)));
            FitOptions o = base;
            o.blocks_x = o.blocks_y = 4;
            o.gaussians = 8;
            o.name = test_texture_name(t);
            o.lattice = false;  // the block fitter's PSNR (the lattice path's is of its cell kernel)
            o.method = Method::Ellipse;
            el += fit_example(im, o).mean_block_psnr;
            o.method = Method::Lm;
            lm += fit_example(im, o).mean_block_psnr;
        }
        el /= kSeeds;
        lm /= kSeeds;
        sum_el += el;
        sum_lm += lm;
        ++n;
        if (json) {
            nlohmann::ordered_json j;
            j["command"] = "fit --bench";
            j["class"] = test_texture_name(t);
            j["ratio"] = base.ratio;
            j["gaussians"] = 8;
            j["ellipse_psnr_db"] = round_to(el, 3);
            j["lm_psnr_db"] = round_to(lm, 3);
            std::cout << j.dump() << "\n";
        } else {
            std::cout << std::left << std::setw(14) << test_texture_name(t) << std::right << std::fixed
                      << std::setprecision(2) << std::setw(10) << el << std::setw(10) << lm << std::setw(10) << lm - el
                      << "\n";
        }
    }
    // 2. Time: 512 x 512 examples of every class, 8 x 8 blocks, J = 8, lm (best of 2 runs each); the slowest.
    FitOptions o = base;
    o.blocks_x = o.blocks_y = 8;
    o.gaussians = 8;
    o.method = Method::Lm;
    double best = 0.0;
    std::string slowest;
    for (TestTexture t : test_textures()) {
        const Image big = plane_image(generate_test_texture(t, 512, 512, 1));
        o.name = std::string(test_texture_name(t)) + "-512";
        double b = 1e30;
        for (int r = 0; r < 2; ++r) b = std::min(b, fit_example(big, o).seconds);
        if (b > best) {
            best = b;
            slowest = test_texture_name(t);
        }
    }
    if (json) {
        nlohmann::ordered_json j;
        j["command"] = "fit --bench";
        j["class"] = "mean";
        j["ratio"] = base.ratio;
        j["ellipse_psnr_db"] = round_to(sum_el / n, 3);
        j["lm_psnr_db"] = round_to(sum_lm / n, 3);
        j["lm_minus_ellipse_db"] = round_to((sum_lm - sum_el) / n, 3);
        j["fit_512_8x8_j8_seconds"] = round_to(best, 3);
        j["slowest_class"] = slowest;
        j["threads"] = o.threads;
        std::cout << j.dump() << "\n";
    } else {
        std::cout << std::left << std::setw(14) << "mean" << std::right << std::setw(10) << sum_el / n << std::setw(10)
                  << sum_lm / n << std::setw(10) << (sum_lm - sum_el) / n << "\n"
                  << "fit of a 512x512 example, 8x8 blocks, J = 8, lm: " << std::setprecision(3) << best
                  << " s (slowest class: " << slowest << ", best of 2 runs)\n";
    }
    return kExitOk;
}

}  // namespace

int cmd_fit(int argc, char** argv) {
    CLI::App app{"Fit an lcsn asset to an example image: structure (J Gaussians per block) + grain (LRP layer). "
                 "See docs/by-example.md.",
                 "lcsn fit"};
    std::string image, output, blocks = "8x8", method = "lm", select = "cell", report;
    FitOptions o;
    bool json = false, bench = false;
    app.add_option("image", image, "Example image (any format OpenImageIO reads: PNG, JPEG, TIFF, EXR, ...)");
    app.add_option("-o,--output", output,
                   "Output asset (.lcsn.json); a colour example also writes NAME.r/.g/.b.lcsn.json");
    app.add_option("--blocks", blocks, "Block grid GXxGY, each 1.." + std::to_string(kMaxGrid) + " (default 8x8)");
    app.add_option("--gaussians", o.gaussians,
                   "Gaussians per block J, 1.." + std::to_string(limits::kMaxGaussians) + " (default 8)");
    app.add_option("--ratio", o.ratio, "Fraction r of the energy taken as structure, (0, 1] (default 0.2)");
    app.add_option("--method", method, "lm (default: greedy + Levenberg-Marquardt) or ellipse (the paper's)")
        ->check(CLI::IsMember({"lm", "ellipse"}));
    app.add_option("--kernel-select", select, "cell (default: the kernel of the matching block) or random")
        ->check(CLI::IsMember({"cell", "random"}));
    bool no_lattice = false;
    std::string path = "auto";
    app.add_option("--path", path,
                   "auto (default: the lattice path when a lattice is detected and its syntheses are closer to the "
                   "example's spectrum, the mean of " + std::to_string(kPathChoiceRealisations) + " each), lattice (the lattice path whenever a lattice is detected) or lattice-free")
        ->check(CLI::IsMember({"auto", "lattice", "lattice-free"}));
    app.add_flag("--no-lattice", no_lattice, "The same as --path lattice-free");
    app.add_option("--report", report, "Write an HTML report (index.html + PNGs) into this folder");
    app.add_option("--threads", o.threads, "Worker threads (default 0 = all hardware threads)")
        ->check(CLI::Range(0, 4096));
    app.add_flag("--json", json, "Print one JSON line of results on stdout");
    app.add_flag("--bench", bench, "")->group("");  // hidden: benchmark on the generated test set
    app.footer("Exit status: 0 success, 1 bad input (image, values out of range, unwritable output), 2 bad usage.");

    if (const int exit_code = parse_command_line(app, argc, argv, "fit"); exit_code >= 0) return exit_code;

    o.lattice = !no_lattice && path != "lattice-free";
    o.lattice_forced = path == "lattice";
    Progress bar;
    try {
        if (no_lattice && path == "lattice") throw UsageError("--no-lattice and --path lattice contradict each other");
        parse_blocks(blocks, o.blocks_x, o.blocks_y);
        o.method = method == "ellipse" ? Method::Ellipse : Method::Lm;
        o.kernel_select = select == "random" ? KernelSelectMode::Random : KernelSelectMode::Cell;
        if (bench) {
            check_options(o);
            return run_bench(o, json);
        }
        if (image.empty()) throw UsageError("an IMAGE is required");
        if (output.empty()) throw UsageError("-o ASSET is required");
        o.name = image;
        const auto t0 = std::chrono::steady_clock::now();
        check_options(o);
        check_output(output);
        if (!report.empty()) check_report_target(report);

        const Image img = read_example(image);
        std::vector<std::string> paths{output};
        if (img.channels >= 3)
            for (const char* tag : {"r", "g", "b"}) {
                paths.push_back(channel_path(output, tag));
                check_output(paths.back());
            }
        o.progress = [&](const char* stage, double f) { bar.update(stage, 0.85 * f); };
        const FitResult fit = fit_example(img, o);

        bar.update("synthesis", 0.86);
        const Image syn = synthesize(fit, fit.width, fit.height);
        bar.update("metrics", 0.9);
        const Plane syn_lum = image_luminance(syn);
        const Metrics m = compare_images(fit.example, syn_lum);
        bar.update("structure metrics", 0.91);
        const Plane rp = random_phase(fit.example);
        // Small examples (a 1 x 1 grid allows 8 x 8): no halves baseline below 16 pixels on the longer
        // side, no lattice analysis below 16 x 16; those fields are then null / "not analysed".
        StructureMetrics sm;
        const double nan = std::numeric_limits<double>::quiet_NaN();
        if (std::max(fit.width, fit.height) >= 16) {
            sm = structure_metrics(fit.example, syn_lum, rp);
        } else {
            sm.swd = sm.swd_random_phase = sm.swd_halves = sm.structure_score = nan;
            sm.psd_distance = psd_distance(fit.example, syn_lum);
            sm.psd_distance_random_phase = psd_distance(fit.example, rp);
            sm.psd_distance_gaussian_field = psd_distance_gaussian_field(fit.example);
        }
        const Lattice& lattice = fit.lattice;  // detect_lattice on the analysed crop, run by fit_example

        std::string staged;
        if (!report.empty()) {
            bar.update("report", 0.93);
            ReportInput ri;
            ri.fit = &fit;
            ri.synthesis = &syn;
            ri.metrics = m;
            ri.structure = sm;
            ri.random_phase = &rp;
            ri.image_path = image;
            ri.asset_paths = paths;
            staged = write_report_staged(report, ri);
        }
        bar.update("saving", 0.99);
        // All or nothing: an asset written is removed again if a later one or the report fails, or on an
        // interruption (tracked like a temporary file, lcsn/temp_files.hpp) until the report is in place.
        std::vector<std::string> written;
        const auto untrack_written = [&] {
            for (const std::string& p : written) untrack_temp_file(p);
        };
        try {
            // Each asset carries its natural render scale (set by fit_example): `lcsn render` at its
            // default scale reproduces the example's pixel scale.
            save_asset(fit.main.texture, paths[0]);
            written.push_back(paths[0]);
            track_temp_file(paths[0]);
            for (size_t c = 0; c < fit.channels.size(); ++c) {
                save_asset(fit.channels[c].texture, paths[c + 1]);
                written.push_back(paths[c + 1]);
                track_temp_file(paths[c + 1]);
            }
            if (!staged.empty()) commit_report(staged, report);
            untrack_written();
        } catch (...) {
            std::error_code ec;
            for (const std::string& p : written) fs::remove(p, ec);
            untrack_written();
            discard_staged(staged);
            throw;
        }
        bar.done();
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

        if (json) {
            nlohmann::ordered_json j;
            j["command"] = "fit";
            j["image"] = image;
            j["asset"] = output;
            j["assets"] = paths;
            j["method"] = method_name(o.method);
            j["gaussians"] = o.gaussians;
            j["blocks"] = {o.blocks_x, o.blocks_y};
            j["block_px"] = fit.block_px;
            j["size"] = {fit.source_width, fit.source_height};
            j["analysed"] = {fit.crop_x, fit.crop_y, fit.width, fit.height};
            j["colour"] = fit.colour;
            j["ratio"] = o.ratio;
            j["structure_fraction"] = fit.structure_fraction;
            j["kernel_select"] = o.kernel_select == KernelSelectMode::Cell ? "cell" : "random";
            j["render_scale"] = fit.render_scale;
            j["mean_block_psnr_db"] = fit.mean_block_psnr;
            j["min_block_psnr_db"] = fit.min_block_psnr;
            j["log_spectrum_radial_db"] = m.log_spectrum_radial_db;
            j["log_spectrum_2d_db"] = m.log_spectrum_2d_db;
            j["histogram_wasserstein"] = m.histogram_wasserstein;
            j["autocorrelation_ssim"] = m.autocorrelation_ssim;
            j["structure_score"] = std::isfinite(sm.structure_score) ? nlohmann::json(sm.structure_score)
                                                                     : nlohmann::json(nullptr);
            const auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
            j["swd"] = num(sm.swd);
            j["swd_random_phase"] = num(sm.swd_random_phase);
            j["swd_halves"] = num(sm.swd_halves);
            j["psd_distance"] = sm.psd_distance;
            j["psd_distance_random_phase"] = sm.psd_distance_random_phase;
            j["psd_distance_gaussian_field"] = sm.psd_distance_gaussian_field;
            nlohmann::ordered_json lj;
            lj["found"] = lattice.found;
            if (lattice.found) {
                lj["a"] = {lattice.a.x, lattice.a.y};
                lj["b"] = {lattice.b.x, lattice.b.y};
                lj["strength"] = lattice.strength;
            }
            lj["reason"] = lattice.reason;
            j["lattice"] = lj;
            j["path"] = fit.path;
            j["path_reason"] = fit.path_reason;
            if (fit.path == "lattice") {
                const auto& M = fit.lattice_matrix;
                j["lattice_matrix"] = {{M[0], M[1]}, {M[2], M[3]}};
                j["lattice_cell_size"] = fit.lattice_cell_size;
                j["lattice_jitter"] = fit.lattice_jitter;
                j["lattice_rotation_spread"] = fit.lattice_rotation_spread;  // radians
            }
            if (std::isfinite(fit.choice_psd_lattice)) {
                j["choice_psd_lattice"] = fit.choice_psd_lattice;
                j["choice_psd_lattice_free"] = fit.choice_psd_lattice_free;
            }
            j["fit_seconds"] = fit.seconds;
            j["seconds"] = seconds;
            if (!report.empty()) j["report"] = report;
            std::cout << j.dump() << "\n";
        } else {
            std::cout << std::fixed << std::setprecision(2) << "fit " << image << " (" << fit.source_width << "x"
                      << fit.source_height << (fit.colour ? " colour" : " grey") << ") -> ";
            for (size_t i = 0; i < paths.size(); ++i) std::cout << (i ? ", " : "") << paths[i];
            std::cout << "\n  " << o.blocks_x << "x" << o.blocks_y << " blocks of " << fit.block_px << " px, J = "
                      << o.gaussians << ", " << method_name(o.method) << ", r = " << o.ratio << " (reached "
                      << std::setprecision(4) << fit.structure_fraction << ")\n"
                      << std::setprecision(2) << "  mean block PSNR " << fit.mean_block_psnr << " dB (min "
                      << fit.min_block_psnr << " dB)\n"
                      << "  example vs synthesis: log spectrum distance " << m.log_spectrum_radial_db
                      << " dB radial, " << m.log_spectrum_2d_db << " dB 2-D; histogram W1 " << std::setprecision(4)
                      << m.histogram_wasserstein << "; autocorrelation SSIM " << m.autocorrelation_ssim << "\n"
                      << "  structure score " << std::setprecision(3) << sm.structure_score << " (patch SWD "
                      << std::setprecision(4) << sm.swd << ", random phase " << sm.swd_random_phase << ", halves "
                      << sm.swd_halves << "); radial log-spectrum distance " << sm.psd_distance
                      << " (random phase " << sm.psd_distance_random_phase << ", Gaussian field "
                      << sm.psd_distance_gaussian_field << ")\n" << std::setprecision(2)
                      << "  lattice: ";
            if (lattice.found)
                std::cout << "period vectors (" << lattice.a.x << ", " << lattice.a.y << ") and (" << lattice.b.x << ", "
                          << lattice.b.y << ") px, strength " << lattice.strength << "\n";
            else
                std::cout << lattice.reason << "\n";
            std::cout << "  path: " << fit.path << " (" << fit.path_reason << ")\n";
            std::cout << "  render_scale " << std::defaultfloat << std::setprecision(6) << fit.render_scale
                      << std::fixed << std::setprecision(2)
                      << " (the example's pixel size, written in the asset: lcsn render's default); " << seconds
                      << " s\n";
            if (fit.width != fit.source_width || fit.height != fit.source_height)
                std::cout << "  note: analysed the centred " << fit.width << "x" << fit.height
                          << " crop (whole square blocks)\n";
            if (!report.empty()) std::cout << "  report: " << report << "/index.html\n";
        }
        return kExitOk;
    } catch (const UsageError& e) {
        bar.done();
        std::cerr << "lcsn fit: error: " << e.what() << "\n\n" << app.help();
        return kExitUsage;
    } catch (const std::exception& e) {
        bar.done();
        std::cerr << "lcsn fit: error: " << e.what() << "\n";
        return kExitInput;
    }
}

}  // namespace lcsn::cli
