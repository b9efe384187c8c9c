// `lcsn compare A B`: texture statistics between two images of the same size (docs/by-example.md,
// "Metrics"): log power-spectrum distances (radial, 2-D), the Wasserstein distance of the grey-level
// histograms and the SSIM of the autocorrelations, on the luminance of colour images; and the structure
// measures against the example's own baselines (random phase, halves): the 8 x 8 patch sliced Wasserstein
// distance, the radial log-spectrum distance relative to Nyquist and the structure score. Parses its own
// arguments. Exit status: 0 success, 1 bad input, 2 bad usage.
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "lcsn/fit/fit.hpp"
#include "lcsn/fit/metrics.hpp"

namespace lcsn::cli {

int cmd_compare(int argc, char** argv) {
    CLI::App app{"Compare two images of the same size by texture statistics (no PSNR: two realisations of a "
                 "texture differ pixel by pixel). Colour images are compared on their luminance.",
                 "lcsn compare"};
    std::string a, b;
    bool json = false;
    app.add_option("a", a, "First image: the example (the baselines are computed from it)")->required();
    app.add_option("b", b, "Second image: a synthesis")->required();
    app.add_flag("--json", json, "Print one JSON line on stdout");
    app.footer("Exit status: 0 success, 1 bad input (unreadable image, NaN/Inf pixels, sizes differ), 2 bad usage.");
    if (const int exit_code = parse_command_line(app, argc, argv, "compare"); exit_code >= 0) return exit_code;
    try {
        const fit::Plane pa = fit::luminance_plane(fit::read_example(a), a);
        const fit::Plane pb = fit::luminance_plane(fit::read_example(b), b);
        if (pa.width != pb.width || pa.height != pb.height)
            throw InputError(a + " is " + std::to_string(pa.width) + "x" + std::to_string(pa.height) + " and " + b +
                             " is " + std::to_string(pb.width) + "x" + std::to_string(pb.height) +
                             "; expected two images of the same size");
        if (pa.width < 8 || pa.height < 8)
            throw InputError(a + ": " + std::to_string(pa.width) + "x" + std::to_string(pa.height) +
                             " is too small; expected at least 8x8 pixels");
        if (std::max(pa.width, pa.height) < 16)
            throw InputError(a + ": " + std::to_string(pa.width) + "x" + std::to_string(pa.height) +
                             " is too small for its halves baseline; expected at least 16 pixels on the longer side");
        const fit::Metrics m = fit::compare_images(pa, pb);
        const fit::StructureMetrics s = fit::structure_metrics(pa, pb);
        const auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
        if (json) {
            nlohmann::ordered_json j;
            j["command"] = "compare";
            j["a"] = a;
            j["b"] = b;
            j["size"] = {pa.width, pa.height};
            j["log_spectrum_radial_db"] = m.log_spectrum_radial_db;
            j["log_spectrum_2d_db"] = m.log_spectrum_2d_db;
            j["histogram_wasserstein"] = m.histogram_wasserstein;
            j["autocorrelation_ssim"] = m.autocorrelation_ssim;
            j["structure_score"] = num(s.structure_score);
            j["swd"] = s.swd;
            j["swd_random_phase"] = s.swd_random_phase;
            j["swd_halves"] = s.swd_halves;
            j["psd_distance"] = s.psd_distance;
            j["psd_distance_random_phase"] = s.psd_distance_random_phase;
            j["psd_distance_gaussian_field"] = s.psd_distance_gaussian_field;
            std::cout << j.dump() << "\n";
        } else {
            std::cout << "compare " << a << " " << b << " (" << pa.width << "x" << pa.height << ")\n"
                      << std::fixed << std::setprecision(3) << "  log power spectrum distance, radial  "
                      << m.log_spectrum_radial_db << " dB\n"
                      << "  log power spectrum distance, 2-D    " << m.log_spectrum_2d_db << " dB\n"
                      << std::setprecision(5) << "  histogram Wasserstein distance (W1) " << m.histogram_wasserstein
                      << "\n"
                      << std::setprecision(4) << "  autocorrelation SSIM                " << m.autocorrelation_ssim
                      << "\n"
                      << std::defaultfloat << "  8x8 patch sliced Wasserstein       " << s.swd << " (random phase " << s.swd_random_phase
                      << ", halves " << s.swd_halves << ")\n"
                      << "  radial log-spectrum distance        " << s.psd_distance << " decades (random phase "
                      << s.psd_distance_random_phase << ", Gaussian field " << s.psd_distance_gaussian_field << ")\n"
                      << "  structure score                     ";
            if (std::isfinite(s.structure_score))
                std::cout << std::setprecision(3) << s.structure_score
                          << " (0 = random-phase quality, 1 = another piece of the example)\n";
            else
                std::cout << "undefined (the example's halves are no closer than its random phase)\n";
        }
        return kExitOk;
    } catch (const std::exception& e) {
        std::cerr << "lcsn compare: error: " << e.what() << "\n";
        return kExitInput;
    }
}

}  // namespace lcsn::cli
