// The fit's lattice path (issue 11 item 3, docs/by-example.md section 11): a lattice texture takes it and
// comes closer to the example's spectrum than the lattice-free path; a lattice-free texture keeps the lattice-free path;
// too few periods or a degenerate lattice fall back with a message.
#include <gtest/gtest.h>

#include <cmath>

#include <glm/matrix.hpp>
#include <iostream>
#include <string>

#include "../../authoring/src/fit_lattice_path.hpp"
#include "lcsn/asset.hpp"
#include "lcsn/fit/fit.hpp"
#include "lcsn/fit/lattice.hpp"
#include "lcsn/fit/metrics.hpp"
#include "lcsn/fit/testset.hpp"
#include "../common/lattice_images.hpp"
#include "../common/far_origins.hpp"

using namespace lcsn::fit;

namespace {

StructureMetrics judge(const FitResult& fit) {
    const Plane syn = image_luminance(synthesize(fit, fit.width, fit.height));
    return structure_metrics(fit.example, syn);
}

}  // namespace

// The generated bricks (128 x 128, seed 1, the development set's): the lattice path is taken, its asset
// is valid and round-trips, carries the detected lattice, and its synthesis is clearly closer to the
// example's radial spectrum than the lattice-free path's (its structure score is not higher: see below).
TEST(FitLattice, BricksTakeTheLatticePathWithACloserSpectrum) {
    const lcsn::Image im = plane_image(generate_test_texture(TestTexture::Bricks, 128, 128, 1));
    FitOptions o;
    o.name = "bricks";
    const FitResult lat = fit_example(im, o);
    ASSERT_EQ(lat.path, "lattice") << lat.path_reason;
    ASSERT_TRUE(lat.lattice.found);
    EXPECT_NO_THROW(lcsn::validate(lat.main.texture));
    const lcsn::Texture back = lcsn::parse_asset(lcsn::to_json(lat.main.texture), "fit.lcsn.json");
    EXPECT_EQ(lcsn::to_json(back), lcsn::to_json(lat.main.texture));
    const auto& spot = std::get<lcsn::SpotLayer>(lat.main.texture.layers[0]);
    // One kernel per tile variant (the cells ranked by brightness), drawn at random when there are several.
    EXPECT_GE(spot.kernels.size(), 1u);
    EXPECT_LE(spot.kernels.size(), size_t(detail::kLatticeVariants));
    EXPECT_EQ(spot.kernel_select.mode, spot.kernels.size() > 1 ? lcsn::KernelSelectMode::Random : lcsn::KernelSelectMode::Cell);
    EXPECT_EQ(spot.lattice, lat.lattice_matrix);
    EXPECT_EQ(spot.cell_size, lat.lattice_cell_size);
    EXPECT_NE(spot.lattice, (std::array<int, 4>{1, 0, 0, 1}));
    // The integer lattice's period vectors (pixels) are the detected ones within 2 %.
    {
        const auto& M = spot.lattice;
        const double det = double(M[0]) * M[3] - double(M[1]) * M[2];
        const double px = double(spot.cell_size) / lat.render_scale;  // pixels per N texture units
        const glm::dvec2 ea(px * M[3] / det, -px * M[2] / det), eb(-px * M[1] / det, px * M[0] / det);
        EXPECT_LT(glm::length(ea - lat.lattice.a), 0.02 * glm::length(lat.lattice.a));
        EXPECT_LT(glm::length(eb - lat.lattice.b), 0.02 * glm::length(lat.lattice.b));
    }
    EXPECT_GE(lat.lattice_jitter, 0.0);
    EXPECT_LE(lat.lattice_jitter, 1.0);
    // The measured rotation spread is the layer's random impulse rotation, +-spread.
    EXPECT_GE(lat.lattice_rotation_spread, 0.0);
    EXPECT_DOUBLE_EQ(spot.rotation.max, lat.lattice_rotation_spread);
    EXPECT_DOUBLE_EQ(spot.rotation.min, -lat.lattice_rotation_spread);

    // The fit compared both paths (on the whole 128 x 128 example): the lattice-free path was fitted too.
    ASSERT_TRUE(std::isfinite(lat.choice_psd_lattice) && std::isfinite(lat.choice_psd_lattice_free));
    const StructureMetrics ml = judge(lat);
    // The choice's distances are the mean over its realisations (the whole example: 128 <= kChoiceSize).
    {
        ASSERT_EQ(path_choice_origins().size(), size_t(kPathChoiceRealisations));
        double dl = 0.0;
        for (const glm::dvec2& origin : path_choice_origins())
            dl += psd_distance(lat.example, image_luminance(synthesize(lat, lat.width, lat.height, origin)));
        EXPECT_NEAR(dl / kPathChoiceRealisations, lat.choice_psd_lattice, 1e-12);
        EXPECT_NE(lat.path_reason.find("mean of " + std::to_string(kPathChoiceRealisations) + " syntheses"), std::string::npos) << lat.path_reason;
    }
    const double psd_free = lat.choice_psd_lattice_free;
    std::cout << "[ measured ] bricks: lattice S " << ml.structure_score << " psd " << ml.psd_distance
              << ", lattice-free psd " << psd_free << " (rp " << ml.psd_distance_random_phase << "); jitter "
              << lat.lattice_jitter << ", cell PSNR " << lat.mean_block_psnr << " dB, " << lat.path_reason << "\n";
    ASSERT_TRUE(std::isfinite(ml.structure_score));
    // What the lattice path gains today (docs/by-example.md section 11): the cell kernel reproduces the
    // mean tile (measured 38.7 dB), and the radial spectrum is clearly closer. One synthesis is one
    // realisation, and its psd_distance moves by 0.1 from one to the next (the lattice-free one: 0.32
    // with the cell stream before 2026-12-22, 0.20 with today's), so the spectrum is compared as the
    // mean over 8 realisations (origins far apart) of each path's synthesis.
    EXPECT_GT(lat.mean_block_psnr, 30.0);
    FitOptions free_options = o;
    free_options.lattice = false;
    const FitResult free = fit_example(im, free_options);
    ASSERT_EQ(free.path, "lattice-free");
    const std::vector<glm::dvec2> origins = lcsn::test::far_origins(8);
    const double mean_lattice = mean_psd_distance(lat.example, lat, origins);
    const double mean_free = mean_psd_distance(free.example, free, origins);
    std::cout << "[ measured ] bricks, psd_distance over 8 realisations: lattice " << mean_lattice << ", lattice-free "
              << mean_free << "\n";
    EXPECT_LT(mean_lattice, mean_free - 0.05);
    EXPECT_GT(ml.structure_score, 0.3);
}

// --path lattice (FitOptions::lattice_forced) keeps the lattice path without the spectrum comparison:
// on the generated bricks, where the automatic choice keeps it too after comparing, the forced fit makes
// no comparison and gives the same layers.
TEST(FitLattice, PathLatticeKeepsTheLatticePathWithoutTheComparison) {
    const lcsn::Image im = plane_image(generate_test_texture(TestTexture::Bricks, 128, 128, 1));
    FitOptions o;
    o.name = "bricks";
    const FitResult autofit = fit_example(im, o);
    ASSERT_EQ(autofit.path, "lattice") << autofit.path_reason;
    EXPECT_TRUE(std::isfinite(autofit.choice_psd_lattice));  // compared
    o.lattice_forced = true;
    const FitResult forced = fit_example(im, o);
    EXPECT_EQ(forced.path, "lattice") << forced.path_reason;
    EXPECT_NE(forced.path_reason.find("--path lattice"), std::string::npos) << forced.path_reason;
    EXPECT_FALSE(std::isfinite(forced.choice_psd_lattice));  // not compared
    EXPECT_NO_THROW(lcsn::validate(forced.main.texture));
    ASSERT_EQ(forced.main.texture.layers.size(), autofit.main.texture.layers.size());
    for (size_t i = 0; i < forced.main.texture.layers.size(); ++i) {
        lcsn::Texture a = autofit.main.texture, b = forced.main.texture;
        a.layers = {a.layers[i]};
        b.layers = {b.layers[i]};
        a.description = b.description = "";
        EXPECT_EQ(lcsn::to_json(a), lcsn::to_json(b)) << "layer " << i;
    }
}

// An elongated, sheared lattice like the spurious one found along wood2's grain ((7.3, 1.0) and (-7.5,
// 40.5) px, docs/by-example.md section 9): every kernel the lattice path fits stays within the model's
// support limit, so the fit gives a valid asset. The Gaussians' width was bounded by half the longer
// period vector, which let a variant kernel reach a support of 11.5 cells across the narrow cell and
// the fit of wood2 throw; it is now half the lattice's smallest singular value.
TEST(FitLattice, ElongatedLatticeKernelsStayWithinTheSupportLimit) {
    const glm::dvec2 a(7.3, 1.0), b(-7.5, 40.5);
    Plane p = lcsn::test_images::lattice_image(a, b, 192, 192, 0.0, 0.0, 3);
    const lcsn::Image im = plane_image(p);
    FitOptions o;
    o.name = "elongated";
    o.lattice_forced = true;
    FitResult fit;
    ASSERT_NO_THROW(fit = fit_example(im, o));
    EXPECT_NO_THROW(lcsn::validate(fit.main.texture));
    std::cout << "[ measured ] elongated lattice: path " << fit.path << " (" << fit.path_reason << ")\n";
    ASSERT_EQ(fit.path, "lattice") << fit.path_reason;
    const auto& spot = std::get<lcsn::SpotLayer>(fit.main.texture.layers[0]);
    EXPECT_GE(spot.kernels.size(), 2u) << "expected tile variants (the test is about their kernels)";
    // The bound itself, on wood2's lattice: a Gaussian of the largest pixel sigma the cell fit allows is
    // at most half a cell wide in the lattice frame, in every direction, so its support (|centre| + 3.7
    // sigma at the fit's cut-off 0.001, centre within the 1.5-cell window) stays under 8 cells.
    detail::LatticeModel lm;
    lm.L = glm::dmat2(a, b);
    lm.Linv = glm::inverse(lm.L);
    lm.tu = 8;
    lm.tv = 41;
    const Plane tile(lm.tu, lm.tv, 0.5f);
    const detail::CellTarget ct = detail::cell_target(tile, lm, 1);
    PixelGaussian widest;
    widest.amplitude = 1.0;
    widest.pxx = widest.pyy = 1.0 / (ct.window.sigma_max * ct.window.sigma_max);
    widest.pxy = 0.0;
    const PixelGaussian cg = detail::to_cell_frame(widest, lm);
    const double lmin = 0.5 * (cg.pxx + cg.pyy) - std::sqrt(0.25 * (cg.pxx - cg.pyy) * (cg.pxx - cg.pyy) + cg.pxy * cg.pxy);
    EXPECT_LE(1.0 / std::sqrt(lmin), 0.5 + 1e-9) << "largest sigma in the cell frame, cells";
}

// The rotation spread (docs/by-example.md section 11, step 3): bars on a square lattice of 20 px, each
// rotated by its own angle drawn uniform in [-w, w]. Each measured cell's rotation is its bar's angle
// within 0.5 degrees (after removing the mean), and the spread is sqrt(3) x the standard deviation of the
// measured cells' true angles within 10%; unrotated bars give under 0.1 degree.
TEST(FitLattice, RotationSpreadOfTheCellsIsMeasured) {
    constexpr double kDeg = 3.14159265358979323846 / 180.0;
    const double P = 20.0;
    const auto bars = [&](const std::vector<double>& angle) {
        Plane p(192, 192);
        for (int y = 0; y < p.height; ++y)
            for (int x = 0; x < p.width; ++x) {
                double v = 0.0;
                const int ci = int(std::floor((x + 0.5) / P)), cj = int(std::floor((y + 0.5) / P));
                for (int dj = -1; dj <= 1; ++dj)
                    for (int di = -1; di <= 1; ++di) {
                        const int i = ci + di, j = cj + dj;
                        if (i < 0 || j < 0 || i >= 16 || j >= 16) continue;
                        const double th = angle[size_t(j) * 16 + size_t(i)];
                        const double dx = x + 0.5 - (i + 0.5) * P, dy = y + 0.5 - (j + 0.5) * P;
                        const double u = std::cos(th) * dx + std::sin(th) * dy, t = -std::sin(th) * dx + std::cos(th) * dy;
                        v += std::exp(-0.5 * (u * u / (3.5 * 3.5) + t * t / (1.2 * 1.2)));
                    }
                p(x, y) = static_cast<float>(v);
            }
        return p;
    };
    Lattice lat;
    lat.found = true;
    lat.reason = "lattice";
    lat.a = {P, 0.0};
    lat.b = {0.0, P};
    for (const double w : {6.0 * kDeg, 0.0}) {
        std::vector<double> angle(16 * 16);
        lcsn::test_images::Lcg rng(11);
        for (double& a : angle) a = w * rng.next();
        detail::LatticeModel lm;
        std::string why;
        ASSERT_TRUE(detail::plan_lattice(bars(angle), lat, 1.0, lm, why)) << why;
        ASSERT_GE(lm.cell_rotation.size(), 32u);
        // The true angles of the measured cells (the lattice origin is the image's corner: cell (n, m) holds
        // bar (n, m)), mean removed.
        std::vector<double> truth;
        double mt = 0.0;
        for (const glm::ivec2& c : lm.cell_index) {
            truth.push_back(angle[size_t(c.y) * 16 + size_t(c.x)]);
            mt += truth.back();
        }
        mt /= double(truth.size());
        double vt = 0.0, worst = 0.0;
        for (size_t k = 0; k < truth.size(); ++k) {
            vt += (truth[k] - mt) * (truth[k] - mt);
            worst = std::max(worst, std::fabs(lm.cell_rotation[k] - (truth[k] - mt)));
        }
        const double spread = std::sqrt(3.0 * vt / double(truth.size()));
        std::cout << "[ measured ] bars within +-" << w / kDeg << " deg: spread " << lm.rotation_spread / kDeg
                  << " deg against " << spread / kDeg << " deg for the " << truth.size()
                  << " cells measured; worst cell " << worst / kDeg << " deg\n";
        EXPECT_LE(worst, 0.5 * kDeg);
        if (w > 0.0) {
            EXPECT_NEAR(lm.rotation_spread, spread, 0.1 * spread);
        } else {
            EXPECT_LT(lm.rotation_spread, 0.1 * kDeg);
        }
    }
}

// A lattice-free texture (the generated noise) keeps the lattice-free path and says why.
TEST(FitLattice, LatticeFreeTextureTakesTheLatticeFreePath) {
    const lcsn::Image im = plane_image(generate_test_texture(TestTexture::Noise, 128, 128, 1));
    FitOptions o;
    const FitResult fit = fit_example(im, o);
    EXPECT_EQ(fit.path, "lattice-free");
    EXPECT_FALSE(fit.lattice.found);
    EXPECT_NE(fit.path_reason.find("no lattice"), std::string::npos) << fit.path_reason;
    EXPECT_NO_THROW(lcsn::validate(fit.main.texture));
    EXPECT_FALSE(std::isfinite(fit.choice_psd_lattice));
    // --no-lattice (FitOptions::lattice false) says so.
    FitOptions off;
    off.lattice = false;
    off.blocks_x = off.blocks_y = 2;
    const FitResult f2 = fit_example(plane_image(generate_test_texture(TestTexture::Bricks, 64, 64, 1)), off);
    EXPECT_EQ(f2.path, "lattice-free");
    EXPECT_NE(f2.path_reason.find("off (--path lattice-free)"), std::string::npos) << f2.path_reason;
}

// Bad lattices fall back with a message naming what was expected: too few periods in the crop, and a
// degenerate (nearly collinear) basis. Never a throw.
TEST(FitLattice, TooFewPeriodsOrDegenerateLatticeFallsBack) {
    const Plane ex = generate_test_texture(TestTexture::Blobs, 64, 64, 1);
    Lattice lat;
    lat.found = true;
    lat.reason = "lattice";
    detail::LatticeModel lm;
    std::string why;
    lat.a = {40.0, 0.0};
    lat.b = {0.0, 40.0};
    EXPECT_FALSE(detail::plan_lattice(ex, lat, 1.0, lm, why));
    EXPECT_NE(why.find("too few periods"), std::string::npos) << why;
    lat.a = {10.0, 0.0};
    lat.b = {20.0, 0.5};
    EXPECT_FALSE(detail::plan_lattice(ex, lat, 1.0, lm, why));
    EXPECT_NE(why.find("degenerate"), std::string::npos) << why;
    lat.a = {1.0, 0.0};
    lat.b = {0.0, 1.0};
    EXPECT_FALSE(detail::plan_lattice(ex, lat, 1.0, lm, why));
    EXPECT_NE(why.find("degenerate"), std::string::npos) << why;
    lat.found = false;
    lat.reason = "none";
    EXPECT_FALSE(detail::plan_lattice(ex, lat, 1.0, lm, why));
    EXPECT_NE(why.find("no lattice"), std::string::npos) << why;
    // A good one on the same plane is accepted: 4 x 4 cells of 16 px.
    lat.found = true;
    lat.a = {16.0, 0.0};
    lat.b = {0.0, 16.0};
    EXPECT_TRUE(detail::plan_lattice(ex, lat, 1.0, lm, why)) << why;
    EXPECT_EQ(lm.M[1], 0);
    EXPECT_EQ(lm.M[2], 0);
    EXPECT_NEAR(double(lm.N) / lm.M[0], 16.0, 1e-9);
    EXPECT_NEAR(double(lm.N) / lm.M[3], 16.0, 1e-9);
}
