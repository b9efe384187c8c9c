// By-example fitting: the HTML report of `lcsn fit --report DIR` (see report.hpp).
#include "lcsn/fit/report.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "lcsn/fit/spectrum.hpp"
#include "lcsn/image_io.hpp"
#include "lcsn/temp_files.hpp"

namespace fs = std::filesystem;

namespace lcsn::fit {

namespace {

constexpr const char* kMarker = "<meta name=\"generator\" content=\"lcsn fit\">";

fs::path clean(const std::string& dir) {
    fs::path p = fs::path(dir).lexically_normal();
    if (p.filename().empty()) p = p.parent_path();  // "out/" -> "out"
    return p;
}

fs::path parent_of(const fs::path& p) {
    const fs::path par = p.parent_path();
    return par.empty() ? fs::path(".") : par;
}

bool is_report(const fs::path& dir) {
    std::ifstream f(dir / "index.html");
    if (!f) return false;
    std::string head(4096, '\0');
    f.read(head.data(), static_cast<std::streamsize>(head.size()));
    head.resize(static_cast<size_t>(f.gcount()));
    return head.find(kMarker) != std::string::npos;
}

Image grey_image(const Plane& p, double lo, double hi) {
    Image im;
    im.width = p.width;
    im.height = p.height;
    im.channels = 1;
    im.pixels.resize(p.size());
    const double s = hi > lo ? 1.0 / (hi - lo) : 0.0;
    for (size_t i = 0; i < p.size(); ++i) im.pixels[i] = static_cast<float>(std::clamp((p.v[i] - lo) * s, 0.0, 1.0));
    return im;
}

// A plane scaled for display: values in [0, 1] as they are, otherwise its own range.
Image value_image(const Plane& p) {
    float lo = *std::min_element(p.v.begin(), p.v.end()), hi = *std::max_element(p.v.begin(), p.v.end());
    if (lo >= 0.f && hi <= 1.f) return grey_image(p, 0.0, 1.0);
    return grey_image(p, lo, hi);
}

Image colour_image(const std::vector<Plane>& ch) {
    Image im;
    im.width = ch[0].width;
    im.height = ch[0].height;
    im.channels = 3;
    im.pixels.resize(ch[0].size() * 3);
    for (size_t i = 0; i < ch[0].size(); ++i)
        for (int c = 0; c < 3; ++c) im.pixels[i * 3 + c] = std::clamp(ch[c].v[i], 0.f, 1.f);
    return im;
}

// Nearest-neighbour upscale of a small image so that its shorter side is at least `min_side` pixels.
Image upscale(const Image& im, int min_side) {
    const int f = std::max(1, min_side / std::max(1, std::min(im.width, im.height)));
    if (f == 1) return im;
    Image out;
    out.width = im.width * f;
    out.height = im.height * f;
    out.channels = im.channels;
    out.pixels.resize(size_t(out.width) * out.height * im.channels);
    for (int y = 0; y < out.height; ++y)
        for (int x = 0; x < out.width; ++x)
            for (int c = 0; c < im.channels; ++c)
                out.pixels[(size_t(y) * out.width + x) * im.channels + c] =
                    im.pixels[(size_t(y / f) * im.width + x / f) * im.channels + c];
    return out;
}

// A perceptual colour map (viridis, 5 stops, linear in between), t in [0, 1].
void viridis(double t, float rgb[3]) {
    static const double stops[5][3] = {
        {0.267, 0.005, 0.329}, {0.229, 0.322, 0.546}, {0.128, 0.567, 0.551}, {0.369, 0.789, 0.383}, {0.993, 0.906, 0.144}};
    t = std::clamp(t, 0.0, 1.0) * 4.0;
    const int i = std::min(3, static_cast<int>(t));
    const double f = t - i;
    for (int c = 0; c < 3; ++c) rgb[c] = static_cast<float>(stops[i][c] * (1.0 - f) + stops[i + 1][c] * f);
}

std::string fmt(double v, int prec = 3) {
    std::ostringstream s;
    s << std::fixed << std::setprecision(prec) << v;
    return s.str();
}

std::string html_escape(const std::string& s) {
    std::string o;
    for (char c : s) {
        switch (c) {
            case '&': o += "&amp;"; break;
            case '<': o += "&lt;"; break;
            case '>': o += "&gt;"; break;
            case '"': o += "&quot;"; break;
            default: o += c;
        }
    }
    return o;
}

std::atomic<int> g_counter{0};

}  // namespace

void check_report_target(const std::string& dir) {
    if (dir.empty()) throw FitError("--report: expected a folder name");
    const fs::path p = clean(dir);
    std::error_code ec;
    if (fs::exists(p, ec)) {
        if (!fs::is_directory(p, ec))
            throw FitError("--report " + dir + ": exists and is not a folder; expected a new folder, an empty one or "
                           "an earlier lcsn report");
        const bool empty = fs::is_empty(p, ec);
        if (!empty && !is_report(p))
            throw FitError("--report " + dir + ": the folder is not empty and is not an earlier lcsn report; expected "
                           "a new folder, an empty one or an earlier lcsn report (it is replaced)");
    }
    const fs::path par = parent_of(p);
    if (!fs::is_directory(par, ec))
        throw FitError("--report " + dir + ": the folder " + par.string() + " does not exist; expected an existing "
                       "parent folder");
    if (::access(par.c_str(), W_OK | X_OK) != 0)
        throw FitError("--report " + dir + ": cannot write in " + par.string() + "; expected a writable folder");
}

void discard_staged(const std::string& staged) {
    std::error_code ec;
    if (staged.empty()) return;
    fs::remove_all(staged, ec);
    untrack_temp_dir(staged);
}

// The report's images (staged/*.png); returns what the page needs of them.
struct ReportImages {
    Plane rp_lum;                    // the random-phase baseline (luminance)
    Plane syn_lum;                   // the synthesis (luminance)
    double psnr_lo = 0.0, psnr_hi = 0.0;  // the per-block PSNR colour scale, dB
};

ReportImages write_report_images(const fs::path& staged, const ReportInput& in) {
    const FitResult& fit = *in.fit;
    ReportImages out;
    const auto put = [&](const Image& im, const char* name) { write_image(im, (staged / name).string()); };
    // Example and synthesis.
    if (fit.colour)
        put(colour_image(fit.example_channels), "example.png");
    else
        put(value_image(fit.example), "example.png");
    Image syn = *in.synthesis;
    for (float& v : syn.pixels) v = std::clamp(v, 0.f, 1.f);
    put(syn, "synthesis.png");
    // The random-phase baseline: every channel with the same phases (a colour random-phase noise).
    out.rp_lum = in.random_phase ? *in.random_phase : random_phase(fit.example);
    const Plane& rp_lum = out.rp_lum;
    if (fit.colour) {
        std::vector<Plane> rpc;
        for (const Plane& c : fit.example_channels) rpc.push_back(random_phase(c));
        put(colour_image(rpc), "random_phase.png");
    } else {
        const float lo = *std::min_element(fit.example.v.begin(), fit.example.v.end());
        const float hi = *std::max_element(fit.example.v.begin(), fit.example.v.end());
        put(lo >= 0.f && hi <= 1.f ? grey_image(rp_lum, 0.0, 1.0) : grey_image(rp_lum, lo, hi), "random_phase.png");
    }
    // Structure, reconstruction and kernels share one symmetric scale.
    double smax = 1e-30;
    for (float v : fit.structure.v) smax = std::max(smax, double(std::fabs(v)));
    put(grey_image(fit.structure, -smax, smax), "structure.png");
    put(grey_image(fit.reconstruction, -smax, smax), "reconstruction.png");
    const int tile = std::clamp(2 * fit.block_px, 32, 96);
    put(grey_image(kernel_atlas(fit, tile), -smax, smax), "kernels.png");
    // Spectra (luminance), shared range: 6 decades below the larger peak.
    out.syn_lum = image_luminance(*in.synthesis);
    const Plane& syn_lum = out.syn_lum;
    const Plane se = log_spectrum_image(power_spectrum(fit.example, true), 1e-9);
    const Plane ss = log_spectrum_image(power_spectrum(syn_lum, true), 1e-9);
    const double top = std::max(*std::max_element(se.v.begin(), se.v.end()), *std::max_element(ss.v.begin(), ss.v.end()));
    put(grey_image(se, top - 6.0, top), "spectrum_example.png");
    put(grey_image(ss, top - 6.0, top), "spectrum_synthesis.png");
    put(grey_image(log_spectrum_image(power_spectrum(rp_lum, true), 1e-9), top - 6.0, top),
        "spectrum_random_phase.png");
    // Per-block PSNR heat map.
    const int GX = fit.options.blocks_x, GY = fit.options.blocks_y;
    double& plo = out.psnr_lo;
    double& phi = out.psnr_hi;
    plo = *std::min_element(fit.block_psnr.begin(), fit.block_psnr.end());
    phi = *std::max_element(fit.block_psnr.begin(), fit.block_psnr.end());
    plo = std::floor(plo);
    phi = std::max(std::ceil(phi), plo + 1.0);
    Image heat;
    heat.width = GX;
    heat.height = GY;
    heat.channels = 3;
    heat.pixels.resize(size_t(GX) * GY * 3);
    for (int b = 0; b < GX * GY; ++b) viridis((fit.block_psnr[b] - plo) / (phi - plo), &heat.pixels[size_t(b) * 3]);
    put(upscale(heat, 256), "psnr.png");
    Image bar;
    bar.width = 256;
    bar.height = 1;
    bar.channels = 3;
    bar.pixels.resize(256 * 3);
    for (int i = 0; i < 256; ++i) viridis(i / 255.0, &bar.pixels[size_t(i) * 3]);
    Image bar2 = bar;
    bar2.height = 12;
    bar2.pixels.clear();
    for (int r = 0; r < 12; ++r) bar2.pixels.insert(bar2.pixels.end(), bar.pixels.begin(), bar.pixels.end());
    put(bar2, "psnr_scale.png");
    // A larger synthesis (2 x 2 example sizes): no repetition, structure kept.
    const int lw = std::min(2 * fit.width, 2048), lh = std::min(2 * fit.height, 2048);
    Image large = synthesize(fit, lw, lh, {0.0, 0.0});
    for (float& v : large.pixels) v = std::clamp(v, 0.f, 1.f);
    put(large, "synthesis_large.png");
    return out;
}

// index.html: title, settings and results, the example-vs-synthesis metrics.
void html_settings(std::ostringstream& h, const ReportInput& in) {
    const FitResult& fit = *in.fit;
    const int GX = fit.options.blocks_x, GY = fit.options.blocks_y;
    const FitOptions& o = fit.options;
    h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n" << kMarker << "\n"
      << "<title>lcsn fit: " << html_escape(in.image_path) << "</title>\n"
      << "<style>body{font-family:sans-serif;margin:1.5em;max-width:1400px}"
         "figure{display:inline-block;margin:0 1em 1em 0;vertical-align:top}"
         "figure img{image-rendering:pixelated;border:1px solid #888;max-width:420px}"
         "figcaption{font-size:.85em;max-width:420px;white-space:normal}"
         "table{border-collapse:collapse;margin-bottom:1em}td,th{border:1px solid #bbb;padding:2px 8px;"
         "text-align:right}th{background:#eee}td.l,th.l{text-align:left}</style></head><body>\n";
    h << "<h1>lcsn fit: " << html_escape(in.image_path) << "</h1>\n<p>Asset";
    h << (in.asset_paths.size() > 1 ? "s" : "") << ": ";
    for (size_t i = 0; i < in.asset_paths.size(); ++i)
        h << (i ? ", " : "") << "<code>" << html_escape(in.asset_paths[i]) << "</code>";
    h << ". Render at <code>--scale " << fit.render_scale << "</code> for the example's pixel size "
      << "(one block = " << kUnitsPerBlock << " texture units = " << fit.block_px << " pixels).</p>\n";

    h << "<h2>Settings and results</h2>\n<table>\n";
    const auto row = [&](const std::string& k, const std::string& v) {
        h << "<tr><th class=\"l\">" << k << "</th><td class=\"l\">" << v << "</td></tr>\n";
    };
    row("image", std::to_string(fit.source_width) + " x " + std::to_string(fit.source_height) +
                     (fit.colour ? " colour" : " grey"));
    row("analysed", std::to_string(fit.width) + " x " + std::to_string(fit.height) + " at (" +
                        std::to_string(fit.crop_x) + ", " + std::to_string(fit.crop_y) + ")" +
                        (fit.width != fit.source_width || fit.height != fit.source_height
                             ? " (centred crop to whole square blocks)"
                             : ""));
    row("path", html_escape(fit.path + " (" + fit.path_reason + ")"));
    row("blocks", std::to_string(GX) + " x " + std::to_string(GY) + " of " + std::to_string(fit.block_px) +
                      " px");
    row("Gaussians per block (J)", std::to_string(o.gaussians));
    row("method", method_name(o.method) + std::string(o.method == Method::Lm
                                                           ? " (samples every " + std::to_string(fit.fit_pitch) + " px)"
                                                           : ""));
    row("kernel choice", o.kernel_select == KernelSelectMode::Cell ? "cell (the matching block)" : "random");
    row("structure ratio r", fmt(o.ratio, 3) + " requested, " + fmt(fit.structure_fraction, 4) + " reached");
    row("mean block PSNR", fmt(fit.mean_block_psnr, 2) + " dB (min " + fmt(fit.min_block_psnr, 2) + " dB)");
    row("fit time", fmt(fit.seconds, 2) + " s");
    h << "</table>\n";

    h << "<h2>Example vs synthesis (same size)</h2>\n<table>\n"
      << "<tr><th class=\"l\">metric</th><th>value</th><th class=\"l\">identical images</th></tr>\n"
      << "<tr><td class=\"l\">log power spectrum distance, radial</td><td>" << fmt(in.metrics.log_spectrum_radial_db, 3)
      << " dB</td><td class=\"l\">0</td></tr>\n"
      << "<tr><td class=\"l\">log power spectrum distance, 2-D</td><td>" << fmt(in.metrics.log_spectrum_2d_db, 3)
      << " dB</td><td class=\"l\">0</td></tr>\n"
      << "<tr><td class=\"l\">histogram Wasserstein distance (W1)</td><td>"
      << fmt(in.metrics.histogram_wasserstein, 5) << "</td><td class=\"l\">0</td></tr>\n"
      << "<tr><td class=\"l\">autocorrelation SSIM</td><td>" << fmt(in.metrics.autocorrelation_ssim, 4)
      << "</td><td class=\"l\">1</td></tr>\n</table>\n";
}

// index.html: the structure measures against the example's baselines, and the radial spectra plot.
void html_structure(std::ostringstream& h, const ReportInput& in, const ReportImages& im) {
    const FitResult& fit = *in.fit;
    const Plane& syn_lum = im.syn_lum;
    const Plane& rp_lum = im.rp_lum;

    const StructureMetrics& sm = in.structure;
    h << "<h2>Structure: synthesis against the example's own baselines</h2>\n<table>\n"
      << "<tr><th class=\"l\">measure</th><th>synthesis</th><th>random phase</th><th>halves</th></tr>\n"
      << "<tr><td class=\"l\">8x8 patch sliced Wasserstein distance</td><td>" << fmt(sm.swd, 5) << "</td><td>"
      << fmt(sm.swd_random_phase, 5) << "</td><td>" << fmt(sm.swd_halves, 5) << "</td></tr>\n"
      << "<tr><td class=\"l\">radial log-spectrum distance (decades)</td><td>" << fmt(sm.psd_distance, 4)
      << "</td><td>" << fmt(sm.psd_distance_random_phase, 4)
      << "</td><td class=\"l\">Gaussian field of the example's spectrum: " << fmt(sm.psd_distance_gaussian_field, 4)
      << "</td></tr>\n"
      << "<tr><td class=\"l\">structure score (0 = random phase, 1 = halves)</td><td>"
      << (std::isfinite(sm.structure_score) ? fmt(sm.structure_score, 3) : std::string("undefined"))
      << "</td><td>0</td><td>1</td></tr>\n</table>\n";
    // The radial log power spectral density of the three images (the curves psd_distance compares).
    const std::vector<double> ce = radial_log_psd(fit.example), cs = radial_log_psd(syn_lum),
                              cr = radial_log_psd(rp_lum);
    double lo = 1e300, hi = -1e300;
    for (const auto* c : {&ce, &cs, &cr})
        for (double v : *c)
            if (std::isfinite(v)) {
                lo = std::min(lo, v);
                hi = std::max(hi, v);
            }
    if (!(hi > lo)) hi = lo + 1.0;
    const int PW = 420, PH = 220, M = 40;
    h << "<figure><svg width=\"" << PW << "\" height=\"" << PH << "\" xmlns=\"http://www.w3.org/2000/svg\" "
      << "style=\"border:1px solid #888;background:#fff\">";
    const auto line = [&](const std::vector<double>& c, const char* colour, const char* dash) {
        h << "<polyline fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"2\" stroke-dasharray=\"" << dash
          << "\" points=\"";
        for (size_t k = 0; k < c.size(); ++k) {
            if (!std::isfinite(c[k])) continue;
            const double x = M + (PW - M - 10) * (k + 0.5) / c.size();
            const double y = 10 + (PH - M - 10) * (hi - c[k]) / (hi - lo);
            h << fmt(x, 1) << "," << fmt(y, 1) << " ";
        }
        h << "\"/>";
    };
    line(ce, "#000", "none");
    line(cs, "#d62728", "none");
    line(cr, "#1f77b4", "6,3");
    h << "<text x=\"" << M << "\" y=\"" << PH - 8 << "\" font-size=\"11\">0</text><text x=\"" << PW - 60 << "\" y=\""
      << PH - 8 << "\" font-size=\"11\">Nyquist</text><text x=\"2\" y=\"18\" font-size=\"11\">" << fmt(hi, 1)
      << "</text><text x=\"2\" y=\"" << PH - M << "\" font-size=\"11\">" << fmt(lo, 1) << "</text></svg>"
      << "<figcaption>Radial log10 power spectral density (" << kPsdBins << " bands up to Nyquist): "
      << "example (black), synthesis (red), random phase (blue, dashed).</figcaption></figure>\n";
}

// index.html: the channels table, the figures and the per-block PSNR table.
void html_channels_and_figures(std::ostringstream& h, const ReportInput& in, const ReportImages& im) {
    const FitResult& fit = *in.fit;
    const int GX = fit.options.blocks_x, GY = fit.options.blocks_y;
    const double plo = im.psnr_lo, phi = im.psnr_hi;
    h << "<h2>Channels</h2>\n<table>\n<tr><th class=\"l\">channel</th><th>mean</th><th>variance</th>"
         "<th>structure energy</th><th>grain energy</th><th>layers (weight)</th></tr>\n";
    const auto chan_row = [&](const ChannelFit& c) {
        h << "<tr><td class=\"l\">" << c.label << "</td><td>" << fmt(c.mean, 4) << "</td><td>" << fmt(c.variance, 6)
          << "</td><td>" << fmt(c.structure_energy, 6) << "</td><td>" << fmt(c.remainder_energy, 6)
          << "</td><td class=\"l\">";
        for (size_t i = 0; i < c.texture.layers.size(); ++i) {
            std::visit([&](const auto& l) { h << (i ? ", " : "") << l.name << " (" << fmt(l.weight, 3) << ")"; },
                       c.texture.layers[i]);
        }
        h << "</td></tr>\n";
    };
    chan_row(fit.main);
    for (const ChannelFit& c : fit.channels) chan_row(c);
    h << "</table>\n";

    const auto fig = [&](const char* file, const std::string& caption) {
        h << "<figure><img src=\"" << file << "\" alt=\"" << file << "\"><figcaption>" << caption
          << "</figcaption></figure>\n";
    };
    h << "<h2>Example | synthesis | random phase</h2>\n<div style=\"white-space:nowrap\">\n";
    fig("example.png", "Example (analysed part).");
    fig("synthesis.png", "Synthesis of the same size (the asset rendered at the example's pixel size).");
    fig("random_phase.png", "Random phase: the example's own power spectrum with random phases (structure score 0).");
    h << "</div>\n<div style=\"white-space:nowrap\">\n";
    fig("spectrum_example.png", "Example: log power spectrum (periodic component, DC centred, 6 decades).");
    fig("spectrum_synthesis.png", "Synthesis: log power spectrum (same scale).");
    fig("spectrum_random_phase.png", "Random phase: log power spectrum (same scale; the example's periodogram).");
    h << "</div>\n<h2>Images</h2>\n";
    fig("structure.png",
        "Structure image: inverse DFT of the frequencies holding r of the energy (grey = 0, same scale as the "
        "two next).");
    fig("reconstruction.png", "The fitted kernels placed on their blocks (no jitter): what per-block PSNR measures.");
    fig("kernels.png", "The fitted kernels, one per block, each alone in a tile spanning 2 x 2 blocks.");
    fig("synthesis_large.png", "A larger synthesis (twice the size per axis).");
    h << "<h2>Per-block PSNR</h2>\n";
    fig("psnr.png", "PSNR of the reconstruction against the structure image, per block (colour scale below).");
    h << "<p><img src=\"psnr_scale.png\" alt=\"scale\" style=\"width:256px;height:12px\"> " << fmt(plo, 0)
      << " dB to " << fmt(phi, 0) << " dB</p>\n<table>\n<tr><th></th>";
    for (int bx = 0; bx < GX; ++bx) h << "<th>" << bx << "</th>";
    h << "</tr>\n";
    for (int by = 0; by < GY; ++by) {
        h << "<tr><th>" << by << "</th>";
        for (int bx = 0; bx < GX; ++bx) h << "<td>" << fmt(fit.block_psnr[size_t(by) * GX + bx], 1) << "</td>";
        h << "</tr>\n";
    }
    h << "</table>\n<p>How to read this page: docs/by-example.md, section \"Reading the report\".</p>\n"
      << "</body></html>\n";
}

std::string write_report_staged(const std::string& dir, const ReportInput& in) {
    const fs::path target = clean(dir);
    const fs::path staged = parent_of(target) / ("." + target.filename().string() + ".tmp-" +
                                                 std::to_string(::getpid()) + "-" + std::to_string(g_counter++));
    std::error_code ec;
    // Tracked before it exists (an interruption removes it, lcsn/temp_files.hpp): a signal right after
    // create_directory must find it.
    track_temp_dir(staged.string());
    if (!fs::create_directory(staged, ec) || ec) {
        untrack_temp_dir(staged.string());
        throw FitError("--report " + dir + ": cannot create " + staged.string() + ": " + ec.message());
    }
    try {
        const ReportImages im = write_report_images(staged, in);

        // ---- index.html ----
        std::ostringstream h;
        html_settings(h, in);
        html_structure(h, in, im);
        html_channels_and_figures(h, in, im);
        std::ofstream f(staged / "index.html", std::ios::binary);
        f << h.str();
        f.close();
        if (!f) throw FitError("--report " + dir + ": cannot write index.html");
    } catch (const FitError&) {
        discard_staged(staged.string());
        throw;
    } catch (const std::exception& e) {
        discard_staged(staged.string());
        throw FitError("--report " + dir + ": " + e.what());
    }
    return staged.string();
}

void commit_report(const std::string& staged, const std::string& dir) {
    const fs::path target = clean(dir);
    std::error_code ec;
    fs::path old;
    // An earlier report: swapped with the new one in one step where the file system can (Linux
    // renameat2 RENAME_EXCHANGE), so that an interruption leaves one of the two in place; the staging
    // name then holds the earlier report, still tracked, and is removed.
#ifdef RENAME_EXCHANGE
    if (fs::is_directory(target, ec) &&
        ::renameat2(AT_FDCWD, staged.c_str(), AT_FDCWD, target.c_str(), RENAME_EXCHANGE) == 0) {
        discard_staged(staged);
        return;
    }
#endif
    if (fs::exists(target, ec)) {
        old = parent_of(target) / ("." + target.filename().string() + ".old-" + std::to_string(::getpid()) + "-" +
                                   std::to_string(g_counter++));
        fs::rename(target, old, ec);
        if (ec) {
            discard_staged(staged);
            throw FitError("--report " + dir + ": cannot replace the earlier report: " + ec.message());
        }
    }
    fs::rename(staged, target, ec);
    if (ec) {
        const std::string msg = ec.message();
        if (!old.empty()) fs::rename(old, target, ec);
        discard_staged(staged);
        throw FitError("--report " + dir + ": cannot move the report into place: " + msg);
    }
    untrack_temp_dir(staged);
    if (!old.empty()) fs::remove_all(old, ec);
}

}  // namespace lcsn::fit
