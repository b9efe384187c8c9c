// Lattice analysis of an example (lcsn/fit/lattice.hpp): generated lattices with known basis vectors
// (square, rotated, sheared, non-square, noisy, slight perspective) are recovered within a stated
// tolerance; lattice-free textures are reported as such.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <string>

#include <glm/geometric.hpp>

#include "lcsn/fit/lattice.hpp"
#include "lcsn/fit/testset.hpp"
#include "../common/lattice_images.hpp"

using lcsn::test_images::lattice_image;
using lcsn::test_images::Lcg;

using namespace lcsn::fit;

namespace {

constexpr double kPi = 3.14159265358979323846;

glm::dvec2 polar(double len, double deg) { return len * glm::dvec2(std::cos(deg * kPi / 180.0), std::sin(deg * kPi / 180.0)); }

// The largest error of the true basis vectors expressed on the detected lattice: each true vector must
// be an integer combination of (a, b), the combination unimodular (the same lattice, not a sub- or
// super-lattice). Returns +inf when it is not the same lattice.
double lattice_error(const Lattice& d, glm::dvec2 ta, glm::dvec2 tb) {
    const double det = d.a.x * d.b.y - d.a.y * d.b.x;
    if (std::fabs(det) < 1e-9) return INFINITY;
    const auto coeffs = [&](glm::dvec2 v) {
        return glm::dvec2((v.x * d.b.y - v.y * d.b.x) / det, (d.a.x * v.y - d.a.y * v.x) / det);
    };
    const glm::dvec2 ca = glm::round(coeffs(ta)), cb = glm::round(coeffs(tb));
    if (std::fabs(ca.x * cb.y - ca.y * cb.x) != 1.0) return INFINITY;
    const double ea = glm::length(ca.x * d.a + ca.y * d.b - ta), eb = glm::length(cb.x * d.a + cb.y * d.b - tb);
    return std::max(ea, eb);
}

}  // namespace

// Tolerance: each period vector within 0.35 px (noise-free) or 0.6 px (noisy) on 192 x 192 images with
// periods of 14..26 px; under a +-4 % perspective, within 4 % of its length (the mean basis).
TEST(Lattice, RecoversKnownBasisVectors) {
    struct Case {
        std::string name;
        glm::dvec2 a, b;
        double noise, warp, tol_px;
    };
    const std::vector<Case> cases = {
        {"square 16", {16, 0}, {0, 16}, 0.0, 0.0, 0.35},
        {"rotated 20 deg", polar(18, 20), polar(18, 110), 0.0, 0.0, 0.35},
        {"sheared", {20, 0}, {7, 15}, 0.0, 0.0, 0.35},
        {"non-square rotated", polar(14, 35), polar(24, 120), 0.0, 0.0, 0.35},
        {"running bond", {26, 0}, {13, 11}, 0.0, 0.0, 0.35},
        {"sheared, noisy", {20, 0}, {7, 15}, 0.6, 0.0, 0.6},
        {"rotated, noisy", polar(18, -25), polar(15, 70), 0.6, 0.0, 0.6},
        {"square, perspective +-4%", {16, 0}, {0, 16}, 0.1, 0.04, 0.04 * 16},
    };
    int ran = 0;
    for (const Case& c : cases) {
        const Lattice d = detect_lattice(lattice_image(c.a, c.b, 192, 192, c.noise, c.warp, 7));
        const double err = d.found ? lattice_error(d, c.a, c.b) : INFINITY;
        std::cout << "[ measured ] " << c.name << ": found " << d.found << " a (" << d.a.x << ", " << d.a.y << ") b ("
                  << d.b.x << ", " << d.b.y << "), " << d.points << " points, strength " << d.strength << ", error "
                  << err << " px\n";
        EXPECT_TRUE(d.found) << c.name << ": " << d.reason;
        EXPECT_LE(err, c.tol_px) << c.name;
        ++ran;
    }
    EXPECT_EQ(ran, 8);
}

TEST(Lattice, LatticeFreeTexturesAreReportedAsSuch) {
    int ran = 0;
    for (TestTexture t : {TestTexture::Noise, TestTexture::Blobs, TestTexture::GaussianSum}) {
        const Lattice d = detect_lattice(generate_test_texture(t, 192, 192, 3));
        std::cout << "[ measured ] " << test_texture_name(t) << ": found " << d.found << " (" << d.reason << ")\n";
        EXPECT_FALSE(d.found) << test_texture_name(t);
        EXPECT_FALSE(d.reason.empty());
        ++ran;
    }
    // Pure white noise.
    Plane w(128, 128);
    Lcg rng(5);
    for (float& v : w.v) v = static_cast<float>(rng.next());
    EXPECT_FALSE(detect_lattice(w).found);
    // Stripes: one period, no lattice.
    Plane s(128, 128);
    for (int y = 0; y < 128; ++y)
        for (int x = 0; x < 128; ++x) s(x, y) = static_cast<float>(std::cos(2.0 * kPi * (x * 0.8 + y * 0.6) / 12.0));
    const Lattice ds = detect_lattice(s);
    EXPECT_FALSE(ds.found);
    EXPECT_NE(ds.reason.find("one period"), std::string::npos) << ds.reason;
    EXPECT_EQ(ran, 3);
    // Too small to analyse.
    EXPECT_THROW(detect_lattice(Plane(12, 40)), std::invalid_argument);
}

TEST(Lattice, ReducedBasisConventions) {
    // The lattice of (20, 0) and (7, 15): (7, 15) is its shortest vector, then (-13, 15) = (7, 15) - (20, 0).
    glm::dvec2 a{20, 0}, b{47, 15};  // b = 2 (20, 0) + (7, 15)
    reduce_basis(a, b);
    EXPECT_NEAR(a.x, 7, 1e-12);
    EXPECT_NEAR(a.y, 15, 1e-12);
    EXPECT_NEAR(b.x, -13, 1e-12);
    EXPECT_NEAR(b.y, 15, 1e-12);
    glm::dvec2 c{-3, -9}, e{-10, 1};
    reduce_basis(c, e);
    EXPECT_GT(c.x, 0.0);
    EXPECT_GT(c.x * e.y - c.y * e.x, 0.0);
    EXPECT_LE(std::fabs(glm::dot(c, e)), 0.5 * glm::dot(c, c) + 1e-12);
}
