// By-example fitting (`lcsn fit`, `lcsn compare`): spectrum, structure split, Gaussian fits, metrics,
// the assembled asset, and the command line's bad-input handling. Every example is generated here.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <OpenImageIO/imageio.h>

#include "../common/lattice_images.hpp"
#include "lcsn/asset.hpp"
#include "lcsn/compiled.hpp"
#include "lcsn/fit/fit.hpp"
#include "lcsn/image_guard.hpp"
#include "lcsn/fit/gaussians.hpp"
#include "lcsn/fit/metrics.hpp"
#include "lcsn/fit/spectrum.hpp"
#include "lcsn/fit/testset.hpp"
#include "lcsn/image_io.hpp"
#include "lcsn/render.hpp"

namespace fs = std::filesystem;
using namespace lcsn::fit;

namespace {

constexpr double kPi = 3.14159265358979323846;

using lcsn::test_images::Lcg;  // deterministic noise in [-1, 1)

double correlation(const std::vector<float>& a, const std::vector<float>& b) {
    double ma = 0, mb = 0;
    for (size_t i = 0; i < a.size(); ++i) {
        ma += a[i];
        mb += b[i];
    }
    ma /= a.size();
    mb /= b.size();
    double sab = 0, saa = 0, sbb = 0;
    for (size_t i = 0; i < a.size(); ++i) {
        sab += (a[i] - ma) * (b[i] - mb);
        saa += (a[i] - ma) * (a[i] - ma);
        sbb += (b[i] - mb) * (b[i] - mb);
    }
    return sab / std::sqrt(saa * sbb);
}

// Mean power on the axes (kx = 0 or ky = 0) over the mean power off the axes, for frequencies at least
// kmin bins from DC along the other axis (the lowest frequencies hold the ramp's own smooth energy).
double axis_ratio(const Plane& power, int kmin) {
    double on = 0, off = 0;
    int non = 0, noff = 0;
    for (int y = 0; y < power.height; ++y)
        for (int x = 0; x < power.width; ++x) {
            const int kx = std::min(x, power.width - x), ky = std::min(y, power.height - y);
            if (std::max(kx, ky) < kmin) continue;
            if (x == 0 || y == 0) {
                on += power(x, y);
                ++non;
            } else if (kx >= kmin && ky >= kmin) {
                off += power(x, y);
                ++noff;
            }
        }
    return (on / non) / (off / noff);
}

}  // namespace

// ---- Spectrum ----

// A smooth, non-periodic ramp plus white noise: the raw DFT shows the border as a bright cross on the
// axes; the periodic component's spectrum has none (axes and off-axes carry the same mean power, the
// noise's).
TEST(FitSpectrum, PeriodicSmoothRemovesTheBorderCross) {
    const int W = 128, H = 96;
    Plane u(W, H);
    Lcg rng(7);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) u(x, y) = static_cast<float>(0.2 + 0.5 * x / W + 0.3 * y / H + 0.02 * rng.next());
    const PeriodicSmooth ps = periodic_smooth(u);
    for (size_t i = 0; i < u.size(); ++i) ASSERT_NEAR(ps.periodic.v[i] + ps.smooth.v[i], u.v[i], 1e-6);
    EXPECT_NEAR(mean(ps.smooth), 0.0, 1e-6);
    // Measured: raw 1075, periodic component 1.23 (8 bins from DC and more).
    const double raw = axis_ratio(power_spectrum(u, false), 8);
    const double per = axis_ratio(power_spectrum(u, true), 8);
    std::cout << "[ measured ] axis / off-axis power: raw " << raw << ", periodic component " << per << "\n";
    EXPECT_GT(raw, 100.0);
    EXPECT_LT(per, 1.5);
    EXPECT_GT(per, 0.7);
}

// The structure region holds the requested fraction of the energy (at least r, overshooting by at most one
// conjugate pair), and the structure image carries exactly that energy (Parseval).
TEST(FitSpectrum, StructureFractionIsHonoured) {
    const Plane p = periodic_smooth(generate_test_texture(TestTexture::Noise, 128, 128, 3)).periodic;
    for (double r : {0.05, 0.2, 0.5, 0.9, 1.0}) {
        const StructureSplit s = split_structure(p, r);
        EXPECT_GE(s.fraction, r * (1.0 - 1e-9)) << r;
        // R is the smallest such set: without its weakest pair it holds less than r.
        const Plane pw = power_spectrum(p, false);
        double weakest = 1e300;
        for (size_t i = 1; i < pw.size(); ++i)
            if (s.region[i]) weakest = std::min(weakest, double(pw.v[i]));
        EXPECT_LT(s.fraction - 2.0 * weakest / s.total_energy, r) << r;
        EXPECT_LE(s.fraction, r + 0.02) << r;
        EXPECT_NEAR(variance(s.structure), s.structure_energy, 1e-5 * s.total_energy) << r;
        EXPECT_NEAR(mean(s.structure), 0.0, 1e-6);
        double rem = 0.0;
        for (float v : s.remainder_power.v) rem += v;
        EXPECT_NEAR(rem + s.structure_energy, s.total_energy, 1e-5 * s.total_energy) << r;
        EXPECT_NEAR(s.total_energy, variance(p), 1e-5 * s.total_energy);
        // R is symmetric (conjugate pairs), so the structure image is real: checked by Parseval above.
        for (int y = 0; y < p.height; ++y)
            for (int x = 0; x < p.width; ++x)
                ASSERT_EQ(s.region[size_t(y) * p.width + x],
                          s.region[size_t((p.height - y) % p.height) * p.width + (p.width - x) % p.width]);
    }
    // A periodic image whose energy sits in one frequency pair: R is that pair.
    Plane c(64, 64);
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) c(x, y) = static_cast<float>(std::cos(2 * kPi * 4 * x / 64.0) + 0.01 * std::cos(2 * kPi * 9 * y / 64.0));
    const StructureSplit s = split_structure(c, 0.2);
    int count = 0;
    for (uint8_t v : s.region) count += v;
    EXPECT_EQ(count, 2);
    EXPECT_TRUE(s.region[4] && s.region[60]);
}

// ---- Gaussian fitting ----

// Three separated anisotropic Gaussians drawn with the fitter's own profile are recovered by lm.
TEST(FitGaussians, LmRecoversAKnownGaussianSum) {
    const int N = 96;
    const std::vector<PixelGaussian> truth = {from_sigma(1.0, 30.0, 35.0, 7.0, 3.0, 0.4),
                                              from_sigma(-0.6, 66.0, 30.0, 5.0, 4.0, -1.1),
                                              from_sigma(0.8, 50.0, 70.0, 9.0, 2.5, 1.3)};
    Plane t(N, N);
    draw_gaussians(truth, t, false);
    FitWindow w;
    w.width = w.height = N;
    w.target = t.v.data();
    w.sigma_min = 0.5;
    w.sigma_max = 32.0;
    FitStats st;
    const std::vector<PixelGaussian> fit = fit_gaussians(w, 3, Method::Lm, &st);
    ASSERT_EQ(fit.size(), 3u);
    EXPECT_LT(st.final_sse, 1e-8 * st.initial_sse + 1e-10);
    for (const PixelGaussian& g : truth) {
        const PixelGaussian* best = nullptr;
        double dmin = 1e30;
        for (const PixelGaussian& f : fit) {
            const double d = std::hypot(f.cx - g.cx, f.cy - g.cy);
            if (d < dmin) {
                dmin = d;
                best = &f;
            }
        }
        ASSERT_NE(best, nullptr);
        double s1, s2, r, t1, t2, tr;
        sigma_rotation(*best, s1, s2, r);
        sigma_rotation(g, t1, t2, tr);
        EXPECT_LT(dmin, 0.02);
        EXPECT_NEAR(best->amplitude, g.amplitude, 0.005);
        EXPECT_NEAR(s1, t1, 0.01 * t1);
        EXPECT_NEAR(s2, t2, 0.01 * t2);
        const double dr = std::remainder(r - tr, kPi);
        EXPECT_LT(std::fabs(dr), 0.01);
    }
}

// Ellipse fitting finds a single clean Gaussian too (its half-peak contour is an exact ellipse).
TEST(FitGaussians, EllipseFindsASingleGaussian) {
    const int N = 64;
    const std::vector<PixelGaussian> truth = {from_sigma(1.0, 32.0, 30.0, 8.0, 4.0, 0.5)};
    Plane t(N, N);
    draw_gaussians(truth, t, false);
    FitWindow w;
    w.width = w.height = N;
    w.target = t.v.data();
    const std::vector<PixelGaussian> fit = fit_gaussians(w, 4, Method::Ellipse);
    ASSERT_EQ(fit.size(), 1u);
    double s1, s2, r;
    sigma_rotation(fit[0], s1, s2, r);
    EXPECT_NEAR(fit[0].cx, 32.0, 0.5);
    EXPECT_NEAR(fit[0].cy, 30.0, 0.5);
    EXPECT_NEAR(s1, 8.0, 1.0);
    EXPECT_NEAR(s2, 4.0, 0.7);
    EXPECT_LT(std::fabs(std::remainder(r - 0.5, kPi)), 0.05);
    EXPECT_NEAR(fit[0].amplitude, 1.0, 0.1);
}

// The benchmark claim, on the generated set (bricks, weave, blobs, Gaussian sums, noise; 256 x 256,
// 4 x 4 blocks of 64 px, J = 8, default r = 0.2): lm is well above ellipse in mean block PSNR. Measured
// when this test was written: lm - ellipse = +17.3 / +4.0 / +15.9 / +13.7 / +16.0 dB (mean +13.4).
TEST(FitGaussians, LmBeatsEllipseOnTheGeneratedSet) {
    double sum = 0.0;
    int n = 0;
    for (TestTexture t : test_textures()) {
        const lcsn::Image im = plane_image(generate_test_texture(t, 256, 256, 1));
        FitOptions o;
        o.blocks_x = o.blocks_y = 4;
        o.gaussians = 8;
        o.method = Method::Ellipse;
        const double el = fit_example(im, o).mean_block_psnr;
        o.method = Method::Lm;
        const double lm = fit_example(im, o).mean_block_psnr;
        std::cout << "[ measured ] " << test_texture_name(t) << ": ellipse " << el << " dB, lm " << lm << " dB\n";
        EXPECT_GT(lm, el + 2.0) << test_texture_name(t);
        sum += lm - el;
        ++n;
    }
    EXPECT_GT(sum / n, 8.0);
}

// ---- Metrics ----

TEST(FitMetrics, IdenticalImagesAndDifferentTextures) {
    const Plane a = generate_test_texture(TestTexture::Noise, 128, 128, 1);
    const Plane a2 = generate_test_texture(TestTexture::Noise, 128, 128, 2);  // another realisation
    const Plane b = generate_test_texture(TestTexture::Bricks, 128, 128, 1);
    const Metrics same = compare_images(a, a);
    EXPECT_NEAR(same.log_spectrum_radial_db, 0.0, 1e-9);
    EXPECT_NEAR(same.log_spectrum_2d_db, 0.0, 1e-9);
    EXPECT_NEAR(same.histogram_wasserstein, 0.0, 1e-12);
    EXPECT_NEAR(same.autocorrelation_ssim, 1.0, 1e-9);
    const Metrics real = compare_images(a, a2), other = compare_images(a, b);
    std::cout << "[ measured ] two noise realisations: " << real.log_spectrum_radial_db << " / "
              << real.log_spectrum_2d_db << " dB, W1 " << real.histogram_wasserstein << ", SSIM "
              << real.autocorrelation_ssim << "; noise vs bricks: " << other.log_spectrum_radial_db << " / "
              << other.log_spectrum_2d_db << " dB, W1 " << other.histogram_wasserstein << ", SSIM "
              << other.autocorrelation_ssim << "\n";
    EXPECT_LT(real.log_spectrum_radial_db, other.log_spectrum_radial_db);
    EXPECT_LT(real.log_spectrum_2d_db, other.log_spectrum_2d_db);
    EXPECT_LT(real.histogram_wasserstein, other.histogram_wasserstein);
    EXPECT_GT(real.autocorrelation_ssim, other.autocorrelation_ssim);
    // A shift is the same texture: circular shift leaves spectrum, histogram and autocorrelation unchanged.
    Plane s(a.width, a.height);
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x) s(x, y) = a.wrapped(x + 37, y + 11);
    EXPECT_NEAR(histogram_wasserstein(a, s), 0.0, 1e-12);
    EXPECT_THROW(compare_images(a, Plane(64, 64)), std::invalid_argument);
    // Block PSNR: exact 100 dB cap, and 20 log10(range / rms error) otherwise.
    Plane r(8, 8), e(8, 8);
    for (int i = 0; i < 64; ++i) {
        r.v[i] = float(i % 8) / 7.f;
        e.v[i] = r.v[i] + (i % 2 ? 0.01f : -0.01f);
    }
    EXPECT_EQ(block_psnr(r, r, 0, 0, 8, 8), 100.0);
    EXPECT_NEAR(block_psnr(r, e, 0, 0, 8, 8), 40.0, 1e-3);
}

// The structure measures (issue 11): an image against itself, against its random-phase version, against
// another piece of the same texture and against a different texture.
TEST(FitMetrics, StructureScoreSeparatesStructureFromRandomPhase) {
    const Plane bricks = generate_test_texture(TestTexture::Bricks, 128, 128, 1);
    const Plane bricks2 = generate_test_texture(TestTexture::Bricks, 128, 128, 2);  // another piece
    const Plane noise = generate_test_texture(TestTexture::Noise, 128, 128, 1);
    // Itself: distance 0.
    EXPECT_NEAR(patch_swd(bricks, bricks), 0.0, 1e-9);
    EXPECT_GT(patch_swd(bricks, noise), 0.01);
    EXPECT_NEAR(psd_distance(bricks, bricks), 0.0, 1e-12);
    // Random phase: the same mean and the same spectrum (the periodic component's periodogram), a
    // different patch distribution.
    const Plane rp = random_phase(bricks);
    EXPECT_NEAR(mean(rp), mean(bricks), 1e-5);
    EXPECT_LT(psd_distance(bricks, rp), 0.02);
    const Plane rp_again = random_phase(bricks);
    EXPECT_EQ(rp.v, rp_again.v);  // fixed seed: deterministic
    EXPECT_NE(random_phase(bricks, 99).v, rp.v);

    const StructureMetrics self = structure_metrics(bricks, bricks);
    const StructureMetrics as_rp = structure_metrics(bricks, random_phase(bricks, 99));
    const StructureMetrics piece = structure_metrics(bricks, bricks2);
    const StructureMetrics other = structure_metrics(bricks, noise);
    std::cout << "[ measured ] bricks: swd rp " << self.swd_random_phase << ", halves " << self.swd_halves
              << "; S self " << self.structure_score << ", S another random phase " << as_rp.structure_score
              << ", S another piece " << piece.structure_score << ", S noise " << other.structure_score
              << "; psd another piece " << piece.psd_distance << ", noise " << other.psd_distance << "\n";
    ASSERT_GT(self.swd_random_phase, 2.0 * self.swd_halves);  // bricks: far more structure than random phase
    EXPECT_EQ(self.swd, self.swd_halves);                      // the example itself is "another piece": S = 1
    EXPECT_DOUBLE_EQ(self.structure_score, 1.0);
    EXPECT_NEAR(as_rp.structure_score, 0.0, 0.25);  // another random-phase realisation scores ~0
    EXPECT_GT(piece.structure_score, 0.5);          // another piece of the texture scores high
    EXPECT_LT(other.structure_score, 0.0);          // a different texture is worse than random phase
    EXPECT_LT(piece.psd_distance, other.psd_distance);
    // Deterministic.
    const StructureMetrics again = structure_metrics(bricks, bricks2);
    EXPECT_EQ(again.swd, piece.swd);
    EXPECT_EQ(again.structure_score, piece.structure_score);

    // Sizes compare: two noise realisations of different sizes are close in radial spectrum; bricks are far.
    const Plane noise_big = generate_test_texture(TestTexture::Noise, 256, 192, 3);
    const double d_noise = psd_distance(noise, noise_big), d_bricks = psd_distance(noise_big, bricks);
    std::cout << "[ measured ] psd distance noise 128x128 vs noise 256x192 " << d_noise << ", vs bricks " << d_bricks
              << "\n";
    // In two steps (mean_psd_distance keeps the example's bands for all its syntheses): the same bits;
    // band lists of the wrong length are refused with both lengths named.
    EXPECT_EQ(psd_distance_of_bands(psd_bands(noise), psd_bands(noise_big)), d_noise);
    EXPECT_EQ(psd_distance_of_bands(psd_bands(noise_big), psd_bands(bricks)), d_bricks);
    EXPECT_EQ(psd_bands(noise).size(), size_t(kPsdBins));
    try {
        psd_distance_of_bands(psd_bands(noise), std::vector<double>(3, 1.0));
        ADD_FAILURE() << "no error";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("got 16 and 3"), std::string::npos) << e.what();
    }
    EXPECT_LT(d_noise, 0.15);
    EXPECT_GT(d_bricks, 3.0 * d_noise);
    EXPECT_GT(patch_swd(noise, noise_big), 0.0);
    // A noise example has (almost) no structure headroom: its halves are about as far apart as its random phase.
    const StructureMetrics n = structure_metrics(noise, noise);
    EXPECT_LT(n.swd_random_phase - n.swd_halves, 0.5 * n.swd_random_phase);
    // Too small for the halves baseline.
    EXPECT_THROW(structure_metrics(Plane(12, 12, 0.5f), Plane(12, 12, 0.5f)), std::invalid_argument);
    EXPECT_THROW(patch_swd(Plane(7, 30), Plane(30, 30)), std::invalid_argument);
}

// The Gaussian-field baseline: a random realisation of the stationary Gaussian noise whose expected
// periodogram is the example's. Its band powers average to the example's; one realisation is off by the
// periodogram's own noise (which the random phase, keeping the exact magnitudes, does not have), and that
// noise falls as the example grows (more frequencies per band).
TEST(FitMetrics, GaussianFieldHasTheExamplesExpectedSpectrum) {
    const Plane noise = generate_test_texture(TestTexture::Noise, 128, 128, 1);
    const Plane bricks = generate_test_texture(TestTexture::Bricks, 128, 128, 1);
    const Plane gf = gaussian_field(noise, 1);
    ASSERT_EQ(gf.width, noise.width);
    ASSERT_EQ(gf.height, noise.height);
    EXPECT_NEAR(mean(gf), mean(noise), 1e-5);  // DC kept
    EXPECT_EQ(gaussian_field(noise, 1).v, gf.v);  // deterministic
    EXPECT_NE(gaussian_field(noise, 2).v, gf.v);
    const auto bands = [](const Plane& p) {
        std::vector<double> b = radial_log_psd(p);
        for (double& v : b) v = std::pow(10.0, v);
        return b;
    };
    // A dense spectrum (the generated noise): 32 realisations average to the example's bands. Band 0
    // (about 50 frequencies) has a relative standard error near 0.035 over 32 (0.015 decades).
    const std::vector<double> want = bands(noise);
    std::vector<double> avg(kPsdBins, 0.0);
    const int n = 32;
    for (int i = 0; i < n; ++i) {
        const std::vector<double> b = bands(gaussian_field(noise, 100 + i));
        for (int k = 0; k < kPsdBins; ++k) avg[k] += b[k] / n;
    }
    // With psd_distance's floor (kPsdFloor x the strongest band): the smooth noise's deepest bands are
    // the periodic + smooth decomposition's residue.
    const double fl = kPsdFloor * *std::max_element(want.begin(), want.end());
    double worst = 0.0;
    for (int k = 0; k < kPsdBins; ++k) worst = std::max(worst, std::fabs(std::log10((avg[k] + fl) / (want[k] + fl))));
    const Plane small = generate_test_texture(TestTexture::Noise, 64, 64, 1),
                large = generate_test_texture(TestTexture::Noise, 256, 256, 1);
    const double floor128 = psd_distance_gaussian_field(noise), rp = psd_distance(noise, random_phase(noise));
    const double floor64 = psd_distance_gaussian_field(small), floor256 = psd_distance_gaussian_field(large);
    const double bricks_floor = psd_distance_gaussian_field(bricks), bricks_rp = psd_distance(bricks, random_phase(bricks));
    std::cout << "[ measured ] noise 128: mean of " << n << " Gaussian fields' bands within " << worst
              << " decades of the example's; psd floor 64x64 " << floor64 << ", 128x128 " << floor128 << " (random phase "
              << rp << "), 256x256 " << floor256 << "; bricks 128x128 (a line spectrum) " << bricks_floor
              << " (random phase " << bricks_rp << ")\n";
    EXPECT_LT(worst, 0.06);
    // One realisation carries its periodogram noise, which the random phase does not have; it falls as the
    // example grows; a spectrum of a few strong lines (the bricks' lattice harmonics) has far more of it.
    EXPECT_GT(floor128, rp + 0.01);
    EXPECT_GT(floor64, 1.5 * floor256);
    EXPECT_GT(bricks_floor, 2.0 * floor128);
    EXPECT_GT(bricks_floor, bricks_rp + 0.01);
    EXPECT_EQ(structure_metrics(bricks, bricks).psd_distance_gaussian_field, bricks_floor);
}

// ---- The assembled asset ----

// The fitted asset validates, round-trips through JSON, and its synthesis has the example's mean and
// variance. The reconstruction (kernels on their blocks) is what the spot layer renders without jitter:
// the kernel coordinates (cells, centre, rotation) follow the model's conventions.
TEST(FitPipeline, AssetValidatesMatchesStatisticsAndPlacesKernels) {
    const lcsn::Image im = plane_image(generate_test_texture(TestTexture::GaussianSum, 192, 192, 2));
    FitOptions o;
    o.blocks_x = o.blocks_y = 3;
    o.gaussians = 6;
    const FitResult fit = fit_example(im, o);
    EXPECT_NO_THROW(lcsn::validate(fit.main.texture));
    const lcsn::Texture back = lcsn::parse_asset(lcsn::to_json(fit.main.texture), "fit.lcsn.json");
    EXPECT_EQ(lcsn::to_json(back), lcsn::to_json(fit.main.texture));
    ASSERT_EQ(fit.main.texture.layers.size(), 2u);
    const auto& spot = std::get<lcsn::SpotLayer>(fit.main.texture.layers[0]);
    EXPECT_EQ(spot.cell_size, kUnitsPerBlock);
    EXPECT_EQ(spot.kernels.size(), 9u);
    EXPECT_EQ(spot.kernel_select.grid, glm::ivec2(3, 3));
    EXPECT_DOUBLE_EQ(fit.render_scale, double(kUnitsPerBlock) / 64.0);
    ASSERT_TRUE(fit.main.texture.render_scale.has_value());  // the asset carries it (lcsn render's default)
    EXPECT_EQ(*fit.main.texture.render_scale, fit.render_scale);

    // Each layer's variance is measured on this very render and its mean removed, so what is left is the
    // chance covariance of the two layers over 192 x 192 pixels (measured: -6%).
    const Plane syn = image_luminance(synthesize(fit, fit.width, fit.height));
    EXPECT_NEAR(mean(syn), mean(fit.example), 0.01 * std::sqrt(variance(fit.example)));
    EXPECT_NEAR(variance(syn), variance(fit.example), 0.12 * variance(fit.example));

    // The spot layer alone, no jitter, unnormalised output: a linear image of the reconstruction.
    lcsn::Texture t = fit.main.texture;
    t.layers.resize(1);
    auto& s0 = std::get<lcsn::SpotLayer>(t.layers[0]);
    s0.distribution.jitter = 0.0;
    t.output = lcsn::OutputMap{0.0, 1.0, false};
    const Plane spot_only = image_luminance(render_fitted(t, fit.render_scale, fit.width, fit.height));
    EXPECT_GT(correlation(spot_only.v, fit.reconstruction.v), 0.9999);
    EXPECT_GT(fit.mean_block_psnr, 20.0);
}

// A colour example: the luminance asset plus one asset per channel; the channels share the lattice, the
// seeds, the Gaussian shapes and the LRP frequencies, and each has its own mean and variance.
TEST(FitPipeline, ColourSharesShapesAndMatchesEachChannel) {
    const Plane g = generate_test_texture(TestTexture::Blobs, 128, 128, 4);
    const Plane n = generate_test_texture(TestTexture::Noise, 128, 128, 5);
    lcsn::Image im;
    im.width = im.height = 128;
    im.channels = 4;  // RGBA: alpha ignored
    im.pixels.resize(128 * 128 * 4);
    for (int i = 0; i < 128 * 128; ++i) {
        im.pixels[i * 4 + 0] = 0.8f * g.v[i] + 0.1f;
        im.pixels[i * 4 + 1] = 0.5f * g.v[i] + 0.3f * n.v[i];
        im.pixels[i * 4 + 2] = 0.2f + 0.4f * n.v[i];
        im.pixels[i * 4 + 3] = 1.0f;
    }
    FitOptions o;
    o.blocks_x = o.blocks_y = 2;
    o.gaussians = 5;
    const FitResult fit = fit_example(im, o);
    ASSERT_TRUE(fit.colour);
    ASSERT_EQ(fit.channels.size(), 3u);
    const lcsn::Image syn = synthesize(fit, 128, 128);
    ASSERT_EQ(syn.channels, 3);
    const auto& lum_spot = std::get<lcsn::SpotLayer>(fit.main.texture.layers[0]);
    for (int c = 0; c < 3; ++c) {
        const lcsn::Texture& t = fit.channels[c].texture;
        EXPECT_NO_THROW(lcsn::validate(t));
        EXPECT_EQ(t.seed, fit.main.texture.seed);
        const auto& spot = std::get<lcsn::SpotLayer>(t.layers[0]);
        ASSERT_EQ(spot.kernels.size(), lum_spot.kernels.size());
        for (size_t k = 0; k < spot.kernels.size(); ++k) {
            ASSERT_EQ(spot.kernels[k].gaussians.size(), lum_spot.kernels[k].gaussians.size());
            for (size_t i = 0; i < spot.kernels[k].gaussians.size(); ++i) {
                EXPECT_EQ(spot.kernels[k].gaussians[i].center, lum_spot.kernels[k].gaussians[i].center);
                EXPECT_EQ(spot.kernels[k].gaussians[i].sigma, lum_spot.kernels[k].gaussians[i].sigma);
            }
        }
        Plane ch(128, 128), ex(128, 128);
        for (int i = 0; i < 128 * 128; ++i) {
            ch.v[i] = syn.pixels[i * 3 + c];
            ex.v[i] = im.pixels[i * 4 + c];
        }
        EXPECT_NEAR(mean(ch), mean(ex), 0.02 * std::sqrt(variance(ex))) << c;
        EXPECT_NEAR(variance(ch), variance(ex), 0.05 * variance(ex)) << c;
    }
}

// ---- Command line ----

namespace {

struct CliRun {
    int rc = -1;
    std::string out, err;
};

std::string slurp(const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    std::ostringstream s;
    s << f.rdbuf();
    return s.str();
}

class FitCli : public ::testing::Test {
protected:
    void SetUp() override {
        std::string tmpl = (fs::temp_directory_path() / "lcsn-fit-XXXXXX").string();
        ASSERT_NE(::mkdtemp(tmpl.data()), nullptr);
        root_ = tmpl;
        work_ = root_ / "work";
        fs::create_directory(work_);
    }
    void TearDown() override {
        std::error_code ec;
        fs::remove_all(root_, ec);
    }
    // Runs every command at once, in work/.
    std::vector<CliRun> run_all(const std::vector<std::string>& args) const {
        std::string script = "cd '" + work_.string() + "' || exit 99\n";
        for (size_t i = 0; i < args.size(); ++i) {
            const std::string n = std::to_string(i), r = root_.string();
            script += "{ '" LCSN_CLI "' " + args[i] + " >'" + r + "/out." + n + "' 2>'" + r + "/err." + n +
                      "'; echo $? >'" + r + "/rc." + n + "'; } &\n";
        }
        script += "wait\n";
        std::ofstream(root_ / "run.sh") << script;
        const int status = std::system(("sh '" + (root_ / "run.sh").string() + "'").c_str());
        EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
        std::vector<CliRun> out(args.size());
        for (size_t i = 0; i < args.size(); ++i) {
            const std::string n = std::to_string(i);
            const std::string rc = slurp(root_ / ("rc." + n));
            out[i].rc = rc.empty() ? -1 : std::stoi(rc);
            out[i].out = slurp(root_ / ("out." + n));
            out[i].err = slurp(root_ / ("err." + n));
        }
        return out;
    }
    std::set<std::string> files() const {
        std::set<std::string> s;
        for (const auto& e : fs::recursive_directory_iterator(work_))
            s.insert(fs::relative(e.path(), work_).string());
        return s;
    }
    void write(const Plane& p, const std::string& name) const { lcsn::write_image(plane_image(p), (work_ / name).string()); }

    fs::path root_, work_;
};

}  // namespace

TEST_F(FitCli, FitsCompareAndWritesAReport) {
    write(generate_test_texture(TestTexture::Blobs, 96, 96, 1), "blobs.png");
    write(generate_test_texture(TestTexture::Noise, 96, 96, 1), "noise.png");
    const std::vector<CliRun> r = run_all({"fit blobs.png -o blobs.lcsn.json --blocks 2x2 --gaussians 4 --json --report rep",
                                        "compare blobs.png blobs.png --json", "compare blobs.png noise.png"});
    ASSERT_EQ(r[0].rc, 0) << r[0].err;
    const nlohmann::json j = nlohmann::json::parse(r[0].out);
    for (const char* k : {"method", "gaussians", "blocks", "mean_block_psnr_db", "seconds", "log_spectrum_radial_db",
                          "log_spectrum_2d_db", "histogram_wasserstein", "autocorrelation_ssim", "structure_score",
                          "swd", "swd_random_phase", "swd_halves", "psd_distance", "psd_distance_random_phase",
                          "psd_distance_gaussian_field", "lattice"})
        EXPECT_TRUE(j.contains(k)) << k;
    EXPECT_EQ(j["method"], "lm");
    EXPECT_EQ(j["gaussians"], 4);
    EXPECT_EQ(j["blocks"], nlohmann::json::array({2, 2}));
    EXPECT_NO_THROW(lcsn::load_asset((work_ / "blobs.lcsn.json").string()));
    for (const char* f : {"index.html", "example.png", "structure.png", "kernels.png", "synthesis.png",
                          "spectrum_example.png", "spectrum_synthesis.png", "psnr.png", "random_phase.png",
                          "spectrum_random_phase.png"})
        EXPECT_TRUE(fs::exists(work_ / "rep" / f)) << f;
    // The fitted asset carries its render scale: `lcsn render` at the default scale reproduces the
    // example's pixel scale; an asset without the field renders at the renderer's default, as before.
    {
        const lcsn::Texture fitted = lcsn::load_asset((work_ / "blobs.lcsn.json").string());
        ASSERT_TRUE(fitted.render_scale.has_value());
        EXPECT_DOUBLE_EQ(*fitted.render_scale, j["render_scale"].get<double>());
        lcsn::Texture plain = fitted;
        plain.render_scale.reset();
        lcsn::save_asset(plain, (work_ / "plain.lcsn.json").string());
        const std::vector<CliRun> rr = run_all({"render blobs.lcsn.json -o r.png --size 96x96 --json",
                                                "render plain.lcsn.json -o p.png --size 96x96 --json",
                                                "render blobs.lcsn.json -o s.png --size 96x96 --scale 0.5 --json"});
        for (const CliRun& x : rr) ASSERT_EQ(x.rc, 0) << x.err;
        const nlohmann::json r0 = nlohmann::json::parse(rr[0].out), r1 = nlohmann::json::parse(rr[1].out),
                             r2 = nlohmann::json::parse(rr[2].out);
        EXPECT_DOUBLE_EQ(r0["scale"].get<double>(), j["render_scale"].get<double>());
        EXPECT_EQ(r0["scale_source"], "asset");
        EXPECT_DOUBLE_EQ(r1["scale"].get<double>(), lcsn::RenderParams{}.scale);
        EXPECT_EQ(r1["scale_source"], "default");
        EXPECT_DOUBLE_EQ(r2["scale"].get<double>(), 0.5);
        EXPECT_EQ(r2["scale_source"], "option");
        // At the default scale the render is the fit's synthesis of the example's size, pixel for pixel
        // (8-bit PNG: within half a quantisation step).
        const lcsn::Image im = lcsn::read_image((work_ / "r.png").string());
        const lcsn::Image want = render_fitted(fitted, *fitted.render_scale, 96, 96);
        ASSERT_EQ(im.pixels.size(), want.pixels.size());
        double worst = 0.0;
        for (size_t i = 0; i < im.pixels.size(); ++i)
            worst = std::max(worst, std::fabs(double(im.pixels[i]) - std::clamp(double(want.pixels[i]), 0.0, 1.0)));
        EXPECT_LE(worst, 0.5 / 255.0 + 1e-6);
    }
    ASSERT_EQ(r[1].rc, 0) << r[1].err;
    const nlohmann::json c = nlohmann::json::parse(r[1].out);
    EXPECT_DOUBLE_EQ(c["log_spectrum_radial_db"].get<double>(), 0.0);
    EXPECT_DOUBLE_EQ(c["autocorrelation_ssim"].get<double>(), 1.0);
    EXPECT_DOUBLE_EQ(c["swd"].get<double>(), c["swd_halves"].get<double>());  // itself: another piece
    EXPECT_DOUBLE_EQ(c["psd_distance"].get<double>(), 0.0);
    EXPECT_GT(c["swd_random_phase"].get<double>(), 0.0);
    if (!c["structure_score"].is_null()) EXPECT_DOUBLE_EQ(c["structure_score"].get<double>(), 1.0);
    EXPECT_EQ(r[2].rc, 0) << r[2].err;
    EXPECT_NE(r[2].out.find("autocorrelation SSIM"), std::string::npos);
    EXPECT_NE(r[2].out.find("structure score"), std::string::npos);
    // A colour example: the luminance asset and one per channel; random kernel choice; ellipse.
    {
        const Plane g = generate_test_texture(TestTexture::Blobs, 64, 64, 2);
        lcsn::Image c;
        c.width = c.height = 64;
        c.channels = 3;
        for (float v : g.v) c.pixels.insert(c.pixels.end(), {v, 0.5f * v + 0.2f, 1.f - v});
        lcsn::WriteOptions w16;
        w16.bits = 16;
        lcsn::write_image(c, (work_ / "rgb.png").string(), w16);
        const CliRun rc = run_all({"fit rgb.png -o c.lcsn.json --blocks 2x2 --gaussians 3 --kernel-select random "
                                   "--method ellipse"})[0];
        ASSERT_EQ(rc.rc, 0) << rc.err;
        for (const char* f : {"c.lcsn.json", "c.r.lcsn.json", "c.g.lcsn.json", "c.b.lcsn.json"}) {
            const lcsn::Texture t = lcsn::load_asset((work_ / f).string());
            EXPECT_EQ(std::get<lcsn::SpotLayer>(t.layers[0]).kernel_select.mode, lcsn::KernelSelectMode::Random) << f;
        }
    }
    // An example too small for the baselines and the lattice analysis (a 1 x 1 grid allows 8 x 8): the fit
    // still succeeds, those fields are null / "not analysed".
    {
        write(generate_test_texture(TestTexture::Noise, 12, 10, 3), "tiny.png");
        const CliRun t = run_all({"fit tiny.png -o tiny.lcsn.json --blocks 1x1 --gaussians 2 --json"})[0];
        ASSERT_EQ(t.rc, 0) << t.err;
        const nlohmann::json tj = nlohmann::json::parse(t.out);
        EXPECT_TRUE(tj["structure_score"].is_null());
        EXPECT_TRUE(tj["swd"].is_null());
        EXPECT_TRUE(tj["psd_distance"].is_number());
        EXPECT_FALSE(tj["lattice"]["found"].get<bool>());
        EXPECT_NE(tj["lattice"]["reason"].get<std::string>().find("not analysed"), std::string::npos);
    }
    // No temporary file or folder left; rerunning replaces the earlier report.
    const CliRun again = run_all({"fit blobs.png -o blobs.lcsn.json --blocks 2x2 --gaussians 4 --report rep"})[0];
    EXPECT_EQ(again.rc, 0) << again.err;
    for (const std::string& f : files()) EXPECT_EQ(f.find(".tmp"), std::string::npos) << f;
}

// Every bad input: exit 1, a message naming the input and what was expected, and nothing written.
// read_image reads scanline files in native values, a chunk of rows at a time, and converts them itself
// (OpenImageIO's own float read stages every scanline image in ~64 MiB): the values are exactly those
// of OpenImageIO's float read, for integer, half, float and mixed per-channel formats, tiled files and
// an image of several chunks.
// OpenImageIO 2.4's JPEG reader trusts the metadata segments' inner sizes (image_guard.hpp): a file
// whose APP13 IPTC block claims more bytes than its segment holds made it read past the segment
// (AddressSanitizer, image fuzz target: tests/fuzz/regressions/image/jpeg-iptc-size-overruns-segment).
// Such files are refused with the reason before OpenImageIO sees them; well-formed ones still read.
TEST(FitImage, MalformedJpegMetadataIsRefusedBeforeOpenImageIO) {
    std::string tmpl = (fs::temp_directory_path() / "lcsn-jpeg-XXXXXX").string();
    ASSERT_NE(::mkdtemp(tmpl.data()), nullptr);
    const fs::path dir = tmpl;
    const std::string good = (dir / "good.jpg").string();
    {
        OIIO::ImageSpec spec(16, 16, 1, OIIO::TypeDesc::UINT8);
        spec.attribute("IPTC:Caption", "a caption long enough to matter");
        std::vector<float> px(256);
        for (size_t i = 0; i < px.size(); ++i) px[i] = float((i * 37) % 256) / 255.f;
        auto out = OIIO::ImageOutput::create(good);
        ASSERT_TRUE(out && out->open(good, spec) && out->write_image(OIIO::TypeDesc::FLOAT, px.data()) && out->close());
    }
    std::string bytes;
    {
        std::ifstream f(good, std::ios::binary);
        bytes.assign(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
    }
    const size_t ps = bytes.find(std::string("Photoshop 3.0\0", 14));
    ASSERT_NE(ps, std::string::npos) << "OpenImageIO wrote no APP13 IPTC segment";
    ASSERT_EQ(bytes.compare(ps + 14, 6, "8BIM\x04\x04"), 0);
    EXPECT_EQ(lcsn::image_file_unsafe_reason(good), "");
    EXPECT_EQ(lcsn::read_image(good).width, 16);

    const auto write = [&](const std::string& name, const std::string& content) {
        const std::string path = (dir / name).string();
        std::ofstream(path, std::ios::binary) << content;
        return path;
    };
    // The IPTC size (bytes 24-25 of the segment's data) raised past the segment's end.
    std::string big = bytes;
    big[ps + 24] = '\x7f';
    const std::string overrun = write("overrun.jpg", big);
    EXPECT_NE(lcsn::image_file_unsafe_reason(overrun).find("the APP13 IPTC block claims 32"), std::string::npos)
        << lcsn::image_file_unsafe_reason(overrun);
    try {
        lcsn::read_image(overrun);
        ADD_FAILURE() << "read_image accepted " << overrun;
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("cannot read " + overrun + ": malformed JPEG metadata: the APP13 IPTC block"),
                  std::string::npos)
            << e.what();
    }
    // Segments that end inside a signature strcmp/strncmp would read past, and a segment cut short.
    const auto segment = [](int marker, const std::string& data) {
        const size_t n = data.size() + 2;
        return std::string{'\xff', char(marker), char(n >> 8), char(n & 0xff)} + data;
    };
    const std::string soi = "\xff\xd8", eoi = "\xff\xd9";
    const struct {
        const char* name;
        std::string content;
        const char* reason;
    } bad[] = {
        {"photoshop-prefix.jpg", soi + segment(0xed, "Photosh") + eoi, "ends inside its Photoshop signature"},
        {"8bim-prefix.jpg", soi + segment(0xed, std::string("Photoshop 3.0\0" "8B", 16)) + eoi, "ends inside its 8BIM signature"},
        {"iptc-header.jpg", soi + segment(0xed, std::string("Photoshop 3.0\0" "8BIM\x04\x04\0\0", 22)) + eoi,
         "ends inside its header"},
        {"exif-prefix.jpg", soi + segment(0xe1, "Exi") + eoi, "ends inside its Exif/XMP signature"},
        {"empty-app1.jpg", soi + "junk" + segment(0xe1, "") + eoi, "an APP1 segment of 0 bytes"},
        {"exif-short.jpg", soi + segment(0xe1, std::string("Exif\0", 5)) + eoi, "shorter than its 6-byte header"},
        {"cut-short.jpg", soi + segment(0xed, std::string(40, 'x')).substr(0, 20), "the file ends inside an APP13 segment"},
        // A bogus length 0 on another marker (APP12) does not end libjpeg's walk: the overrunning
        // IPTC block after it is still read (fuzz finding 7).
        {"after-bogus-length.jpg",
         soi + std::string("\xff\xec\0\0", 4) + segment(0xed, std::string("Photoshop 3.0\0" "8BIM\x04\x04\0\0\0\0\0\x87", 26) + "x") + eoi,
         "the APP13 IPTC block claims 135 bytes, the segment holds 1"},
        {"bogus-length-app13.jpg", soi + std::string("\xff\xed\0\x01", 4) + eoi, "an APP13 segment of 0 bytes"},
    };
    for (const auto& b : bad) {
        const std::string path = write(b.name, b.content);
        EXPECT_NE(lcsn::image_file_unsafe_reason(path).find(b.reason), std::string::npos)
            << b.name << ": " << lcsn::image_file_unsafe_reason(path);
    }
    // Other segments, other formats and missing files are left to the readers.
    EXPECT_EQ(lcsn::image_file_unsafe_reason(write("other-app13.jpg", soi + segment(0xed, "Other data") + eoi)), "");
    EXPECT_EQ(lcsn::image_file_unsafe_reason(write("not-a-jpeg.png", "\x89PNG\r\n")), "");
    EXPECT_EQ(lcsn::image_file_unsafe_reason((dir / "missing.jpg").string()), "");
    fs::remove_all(dir);
}

TEST(FitImage, ReadImageMatchesOpenImageIOsFloatRead) {
    std::string tmpl = (fs::temp_directory_path() / "lcsn-read-XXXXXX").string();
    ASSERT_NE(::mkdtemp(tmpl.data()), nullptr);
    const fs::path dir = tmpl;
    struct Case {
        std::string name;
        int w, h, nch;
        std::vector<OIIO::TypeDesc> formats;  // one: the file's format; several: one per channel
        int tile;                             // 0: scanlines
    };
    const std::vector<Case> cases = {
        {"rgba8.png", 512, 1100, 4, {OIIO::TypeDesc::UINT8}, 0},  // 2 KiB rows: 3 chunks of 1 MiB
        {"grey16.png", 37, 5, 1, {OIIO::TypeDesc::UINT16}, 0},
        {"rgb8.bmp", 13, 7, 3, {OIIO::TypeDesc::UINT8}, 0},
        {"float.tif", 20, 30, 3, {OIIO::TypeDesc::FLOAT}, 0},
        {"tiled16.tif", 40, 33, 2, {OIIO::TypeDesc::UINT16}, 16},
        {"half.exr", 19, 11, 4, {OIIO::TypeDesc::HALF}, 0},
        {"mixed.exr", 17, 9, 3, {OIIO::TypeDesc::HALF, OIIO::TypeDesc::FLOAT, OIIO::TypeDesc::HALF}, 0},
    };
    Lcg rng(7);
    for (const Case& c : cases) {
        SCOPED_TRACE(c.name);
        const std::string path = (dir / c.name).string();
        OIIO::ImageSpec spec(c.w, c.h, c.nch, c.formats[0]);
        if (c.formats.size() > 1) spec.channelformats = c.formats;
        if (c.tile) spec.tile_width = spec.tile_height = c.tile;
        std::vector<float> values(size_t(c.w) * c.h * c.nch);
        for (float& v : values) v = float(0.5 + 0.5 * rng.next());
        {
            auto out = OIIO::ImageOutput::create(path);
            ASSERT_TRUE(out && out->open(path, spec));
            ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, values.data()));
            ASSERT_TRUE(out->close());
        }
        std::vector<float> expected(values.size());
        {
            auto in = OIIO::ImageInput::open(path);
            ASSERT_TRUE(in);
            EXPECT_EQ(in->spec().tile_width, c.tile);
            EXPECT_EQ(in->spec().channelformats.size(), c.formats.size() > 1 ? c.formats.size() : 0u);
            ASSERT_TRUE(in->read_image(0, 0, 0, c.nch, OIIO::TypeDesc::FLOAT, expected.data()));
        }
        const lcsn::Image im = lcsn::read_image(path);
        ASSERT_EQ(im.width, c.w);
        ASSERT_EQ(im.height, c.h);
        ASSERT_EQ(im.channels, c.nch);
        size_t differ = 0;
        for (size_t i = 0; i < expected.size(); ++i) differ += im.pixels[i] != expected[i];
        EXPECT_EQ(differ, 0u);
    }
    fs::remove_all(dir);
}

TEST_F(FitCli, BadInputExitsOneAndLeavesNothing) {
    write(generate_test_texture(TestTexture::Noise, 96, 96, 1), "good.png");
    write(generate_test_texture(TestTexture::Noise, 32, 32, 1), "small.png");
    write(Plane(64, 64, 0.5f), "flat.png");
    {
        std::ofstream(work_ / "corrupt.png") << "this is not an image";
        const std::string png = slurp(work_ / "good.png");  // a truncated PNG
        std::ofstream(work_ / "truncated.png", std::ios::binary) << png.substr(0, png.size() / 2);
        Plane nan = generate_test_texture(TestTexture::Noise, 64, 64, 2), inf = nan, huge = nan;
        nan(10, 20) = std::numeric_limits<float>::quiet_NaN();
        inf(5, 6) = std::numeric_limits<float>::infinity();
        huge(7, 9) = -4.6e30f;  // finite, but its square overflows float (a fuzz_image finding)
        write(nan, "nan.exr");
        write(inf, "inf.exr");
        write(huge, "huge.exr");
        fs::create_directory(work_ / "folder");
        fs::create_directory(work_ / "notreport");
        std::ofstream(work_ / "notreport" / "keep.txt") << "user data";
    }
    const std::set<std::string> before = files();
    struct Case {
        std::string args, names, expects;
    };
    const std::vector<Case> cases = {
        {"fit missing.png -o a.lcsn.json", "missing.png", "expected"},
        {"fit corrupt.png -o a.lcsn.json", "corrupt.png", "expected"},
        {"fit truncated.png -o a.lcsn.json", "truncated.png", "expected"},
        {"fit small.png -o a.lcsn.json", "small.png", "too small"},
        {"fit flat.png -o a.lcsn.json", "flat.png", "constant"},
        {"fit nan.exr -o a.lcsn.json", "nan.exr", "NaN"},
        {"fit inf.exr -o a.lcsn.json", "inf.exr", "Inf"},
        {"fit huge.exr -o a.lcsn.json", "huge.exr", "pixel (7, 9) channel grey is -4.6e+30; expected values of magnitude at most 1e+12"},
        {"fit good.png -o a.lcsn.json --gaussians 0", "--gaussians", "1..64"},
        {"fit good.png -o a.lcsn.json --gaussians 65", "--gaussians", "1..64"},
        {"fit good.png -o a.lcsn.json --blocks 0x4", "--blocks", "1..16"},
        {"fit good.png -o a.lcsn.json --blocks 17x2", "--blocks", "1..16"},
        {"fit good.png -o a.lcsn.json --ratio 0", "--ratio", "0 < r <= 1"},
        {"fit good.png -o a.lcsn.json --ratio 1.5", "--ratio", "0 < r <= 1"},
        {"fit good.png -o nodir/a.lcsn.json --blocks 2x2", "nodir/a.lcsn.json", "expected"},
        {"fit good.png -o folder --blocks 2x2", "folder", "expected"},
        {"fit good.png -o a.lcsn.json --blocks 2x2 --report notreport", "notreport", "expected"},
        {"fit good.png -o a.lcsn.json --blocks 2x2 --report nodir/rep", "nodir", "expected"},
        {"compare good.png small.png", "small.png", "same size"},
        {"compare good.png missing.png", "missing.png", "expected"},
        {"compare nan.exr nan.exr", "nan.exr", "NaN"},
        {"compare huge.exr huge.exr", "huge.exr", "magnitude at most"},
    };
    std::vector<std::string> args;
    for (const Case& c : cases) args.push_back(c.args);
    const std::vector<CliRun> r = run_all(args);
    for (size_t i = 0; i < cases.size(); ++i) {
        EXPECT_EQ(r[i].rc, 1) << cases[i].args << "\n" << r[i].err;
        EXPECT_NE(r[i].err.find(cases[i].names), std::string::npos) << cases[i].args << "\n" << r[i].err;
        EXPECT_NE(r[i].err.find(cases[i].expects), std::string::npos) << cases[i].args << "\n" << r[i].err;
        EXPECT_TRUE(r[i].out.empty()) << cases[i].args;
    }
    EXPECT_EQ(files(), before);
}

TEST_F(FitCli, BadUsageExitsTwo) {
    write(generate_test_texture(TestTexture::Noise, 64, 64, 1), "good.png");
    const std::set<std::string> before = files();
    const std::vector<CliRun> r =
        run_all({"fit good.png -o a.lcsn.json --blocks eight", "fit good.png -o a.lcsn.json --gaussians many",
                 "fit good.png -o a.lcsn.json --method magic", "fit good.png -o a.lcsn.json --frobnicate",
                 "fit good.png", "fit -o a.lcsn.json", "compare good.png", "fit good.png -o a.lcsn.json --kernel-select x",
                 "fit good.png -o a.lcsn.json --path grid", "fit good.png -o a.lcsn.json --path lattice --no-lattice"});
    for (const CliRun& x : r) {
        EXPECT_EQ(x.rc, 2) << x.err;
        EXPECT_NE(x.err.find("Usage"), std::string::npos) << x.err;
    }
    EXPECT_EQ(files(), before);
    EXPECT_NE(r.back().err.find("contradict"), std::string::npos) << r.back().err;
}
