// The fit's lattice path (issue 11 item 3, docs/by-example.md section 11): a lattice texture takes it and
// comes closer to the example's spectrum than the lattice-free path; a lattice-free texture keeps the lattice-free path;
// too few periods or a degenerate lattice fall back with a message.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <string>

#include "../../authoring/src/fit_lattice_path.hpp"
#include "lcsn/asset.hpp"
#include "lcsn/fit/fit.hpp"
#include "lcsn/fit/lattice.hpp"
#include "lcsn/fit/metrics.hpp"
#include "lcsn/fit/testset.hpp"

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

    // The fit compared both paths (on the whole 128 x 128 example): the lattice-free path was fitted too.
    ASSERT_TRUE(std::isfinite(lat.choice_psd_lattice) && std::isfinite(lat.choice_psd_lattice_free));
    const StructureMetrics ml = judge(lat);
    EXPECT_NEAR(ml.psd_distance, lat.choice_psd_lattice, 1e-12);
    const double psd_free = lat.choice_psd_lattice_free;
    std::cout << "[ measured ] bricks: lattice S " << ml.structure_score << " psd " << ml.psd_distance
              << ", lattice-free psd " << psd_free << " (rp " << ml.psd_distance_random_phase << "); jitter "
              << lat.lattice_jitter << ", cell PSNR " << lat.mean_block_psnr << " dB, " << lat.path_reason << "\n";
    ASSERT_TRUE(std::isfinite(ml.structure_score));
    // What the lattice path gains today (docs/by-example.md section 11): the cell kernel reproduces the
    // mean tile (measured 38.3 dB), and the radial spectrum is clearly closer (measured 0.21 decades
    // against 0.32). The structure score is not above the lattice-free path's (measured 0.50 against
    // 0.51, with 3 tile variants).
    EXPECT_GT(lat.mean_block_psnr, 30.0);
    EXPECT_LT(ml.psd_distance, psd_free - 0.05);
    EXPECT_GT(ml.structure_score, 0.3);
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
    EXPECT_NE(f2.path_reason.find("off"), std::string::npos) << f2.path_reason;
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
