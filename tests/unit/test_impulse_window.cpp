// The impulse window (docs/model.md section 3): a Poisson layer whose keep density is 0 outside a
// box of every cell draws its impulses in that box only, with the count's mean scaled by the box's
// area. These tests check that the box holds every point where the density can be above 0, that
// every other layer keeps the plain stream, and that the kept impulses have the same law as when
// the whole cell is drawn.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "lcsn/asset.hpp"
#include "test_support.hpp"

using namespace lcsn_test;

namespace {

// A shape with fig3c's softness by default (profile_shape's argument order: amplitude, softness, rotation).
ProfileShape shape(ShapeKind kind, glm::dvec2 center, glm::dvec2 size, double rotation, double amplitude = 1.0,
                   double softness = 0.3) {
    return profile_shape(kind, center, size, amplitude, softness, rotation);
}

// fig3c's profile: small discs and short bars on a 2x2-cell period, base 0.
DensityProfile small_shapes() {
    DensityProfile p;
    p.period = {2, 2};
    p.base = 0.0;
    p.shapes = {shape(ShapeKind::Ellipse, {0.5, 0.5}, {0.1, 0.1}, 0.0), shape(ShapeKind::Ellipse, {1.5, 1.5}, {0.1, 0.1}, 0.0),
                shape(ShapeKind::Box, {1.5, 0.5}, {0.25, 0.05}, 0.0), shape(ShapeKind::Box, {0.5, 1.5}, {0.05, 0.25}, 0.0)};
    return p;
}

SpotLayer windowed_layer(const DensityProfile& p, double mean) {
    SpotLayer l = spot({kernel({gaussian(0.07, 0.07)})}, poisson(mean), WeightMode::AbsoluteUniform);
    l.density = p;
    return l;
}

bool inside(const CSpot& sp, glm::vec2 local) {
    for (int a = 0; a < 2; ++a)
        if (local[a] < sp.window_lo[a] || local[a] > sp.window_lo[a] + sp.window_span[a]) return false;
    return true;
}

}  // namespace

// Profiles of every shape kind, rotated, on periods of 1 to 5 cells, with bases <= 0 and negative
// shapes among them: every sampled point whose density is above 0 lies in the window.
TEST(ImpulseWindow, HoldsEveryPointWhereTheDensityIsAboveZero) {
    std::mt19937 rng(12345);
    std::uniform_real_distribution<double> U(0.0, 1.0);
    int windowed = 0, positive_points = 0;
    for (int trial = 0; trial < 300; ++trial) {
        DensityProfile p;
        p.period = {1 + static_cast<int>(U(rng) * 5), 1 + static_cast<int>(U(rng) * 5)};
        p.base = trial % 3 == 0 ? 0.0 : -0.3 * U(rng);
        const int n = 1 + static_cast<int>(U(rng) * 4);
        for (int k = 0; k < n; ++k) {
            const ShapeKind kind = static_cast<ShapeKind>(static_cast<int>(U(rng) * 3));
            const double rot = trial % 4 == 0 ? 0.0 : (U(rng) - 0.5) * 6.3;
            p.shapes.push_back(shape(kind, {U(rng) * p.period.x, U(rng) * p.period.y}, {0.02 + 0.3 * U(rng), 0.02 + 0.3 * U(rng)},
                                     rot, k == 1 ? -0.5 : 0.5 + U(rng), U(rng)));
        }
        const CompiledTexture tex = compile(texture({windowed_layer(p, 8.0)}));
        const CSpot& sp = std::get<CSpot>(tex.layers[0].body);
        ASSERT_GT(sp.window_span.x, 0.f);
        ASSERT_GT(sp.window_span.y, 0.f);
        ASSERT_LE(sp.window_lo.x + sp.window_span.x, 1.f);
        ASSERT_LE(sp.window_lo.y + sp.window_span.y, 1.f);
        if (sp.window_span.x < 1.f || sp.window_span.y < 1.f) ++windowed;
        for (int cy = 0; cy < p.period.y; ++cy)
            for (int cx = 0; cx < p.period.x; ++cx)
                for (int s = 0; s < 4000; ++s) {
                    const glm::vec2 local(static_cast<float>(U(rng)), static_cast<float>(U(rng)));
                    const float d = eval_density(tex, sp.density, 1, glm::ivec2(cx - 7 * p.period.x, cy + 3 * p.period.y), local);
                    if (d > 0.f) {
                        ++positive_points;
                        ASSERT_TRUE(inside(sp, local)) << "trial " << trial << ": d = " << d << " at (" << local.x << ", " << local.y
                                                       << ") of cell (" << cx << ", " << cy << "), window lo (" << sp.window_lo.x << ", "
                                                       << sp.window_lo.y << ") span (" << sp.window_span.x << ", " << sp.window_span.y << ")";
                    }
                }
    }
    std::printf("  %d of 300 profiles windowed; %d points of positive density, all inside\n", windowed, positive_points);
    EXPECT_GT(windowed, 30);  // the test must exercise real windows, not only whole cells
    EXPECT_GT(positive_points, 10000);
}

// fig3c: every shape sits in [0.25, 0.75]^2 of its cell, so a quarter of the cell is drawn and the
// count's mean is 48 / 4 = 12 (up to the rounding margin).
TEST(ImpulseWindow, Fig3cDrawsAQuarterOfEachCell) {
    const CompiledTexture tex = compile(load_asset(std::string(LCSN_SOURCE_DIR) + "/examples/fig3c-regular.lcsn.json"));
    const CSpot& sp = std::get<CSpot>(tex.layers[0].body);
    for (int a = 0; a < 2; ++a) {
        EXPECT_NEAR(sp.window_lo[a], 0.25f, 2e-4f);
        EXPECT_NEAR(sp.window_span[a], 0.5f, 4e-4f);
    }
    int lo = 0;
    std::vector<uint32_t> table;
    poisson_table(48.0 * static_cast<double>(sp.window_span.x) * static_cast<double>(sp.window_span.y), lo, table);
    EXPECT_EQ(sp.poisson_lo, lo);
    EXPECT_EQ(sp.poisson_table, table);
    EXPECT_NEAR(layer_moments(tex, 0).impulses_per_cell, 48.0, 1e-6);  // the intensity over the cell is unchanged
}

// Where no box is known the layer keeps the whole cell, its count table and so its stream exactly:
// a positive base, a tilted stripe, a density other than a profile, and jittered impulses. An axis
// that a shape covers (as wide as a cell, or across a cell edge) is whole while the other stays
// windowed.
TEST(ImpulseWindow, WholeCellWhereNoBoxIsKnown) {
    struct Case {
        const char* what;
        SpotLayer layer;
        bool y_windowed;  // only x is covered
    };
    std::vector<Case> cases;
    {
        DensityProfile p = small_shapes();
        p.base = 0.01;
        cases.push_back({"base 0.01", windowed_layer(p, 16.0), false});
    }
    {
        DensityProfile p = small_shapes();
        p.shapes.push_back(shape(ShapeKind::Stripe, {0.5, 0.5}, {0.05, 0.05}, 0.8));
        cases.push_back({"a stripe tilted by 0.8 rad (it crosses the period)", windowed_layer(p, 16.0), false});
    }
    {
        SpotLayer l = windowed_layer(small_shapes(), 16.0);
        DensityConstant c;
        c.value = 0.5;
        l.density = c;
        cases.push_back({"a constant density", l, false});
    }
    {
        SpotLayer l = windowed_layer(small_shapes(), 16.0);
        l.distribution = jittered(2, 1.0);
        cases.push_back({"jittered", l, false});
    }
    {
        DensityProfile p = small_shapes();
        p.shapes.push_back(shape(ShapeKind::Ellipse, {0.5, 0.5}, {0.55, 0.1}, 0.0));
        cases.push_back({"an ellipse 1.1 cells wide", windowed_layer(p, 16.0), true});
    }
    {
        DensityProfile p = small_shapes();
        p.shapes.push_back(shape(ShapeKind::Box, {1.0, 0.5}, {0.05, 0.05}, 0.0));
        cases.push_back({"a box across a cell edge", windowed_layer(p, 16.0), true});
    }
    for (const Case& c : cases) {
        SCOPED_TRACE(c.what);
        const CompiledTexture tex = compile(texture({c.layer}));
        const CSpot& sp = std::get<CSpot>(tex.layers[0].body);
        EXPECT_EQ(sp.window_lo.x, 0.f);
        EXPECT_EQ(sp.window_span.x, 1.f);
        if (c.y_windowed) {
            EXPECT_NEAR(sp.window_lo.y, 0.25f, 2e-4f);
            EXPECT_NEAR(sp.window_span.y, 0.5f, 4e-4f);
            continue;
        }
        EXPECT_EQ(sp.window_lo.y, 0.f);
        EXPECT_EQ(sp.window_span.y, 1.f);
        if (c.layer.distribution.type == DistributionType::Poisson) {
            int lo = 0;
            std::vector<uint32_t> table;
            poisson_table(c.layer.distribution.mean, lo, table);
            EXPECT_EQ(sp.poisson_lo, lo);
            EXPECT_EQ(sp.poisson_table, table);
        }
    }
    // A horizontal stripe bounds y only.
    DensityProfile p;
    p.period = {3, 2};
    p.base = 0.0;
    p.shapes = {shape(ShapeKind::Stripe, {0.0, 0.5}, {0.1, 0.1}, 0.0)};
    const CompiledTexture tex = compile(texture({windowed_layer(p, 16.0)}));
    const CSpot& sp = std::get<CSpot>(tex.layers[0].body);
    EXPECT_EQ(sp.window_lo.x, 0.f);
    EXPECT_EQ(sp.window_span.x, 1.f);
    EXPECT_NEAR(sp.window_lo.y, 0.4f, 2e-4f);
    EXPECT_NEAR(sp.window_span.y, 0.2f, 4e-4f);
}

// The kept impulses of the windowed draw against those of the whole-cell draw (the same compiled
// layer with its window reset to the cell and the count table to the full mean): the same mean
// count per cell and the same distribution of positions over the period (a 2-cell period, 8 x 8
// bins per cell), each within 4.5 standard errors of the difference of two independent samples.
TEST(ImpulseWindow, KeptImpulsesHaveTheLawOfTheWholeCellDraw) {
    const CompiledTexture windowed = compile(texture({windowed_layer(small_shapes(), 48.0)}));
    CompiledTexture whole = windowed;
    CSpot& ws = std::get<CSpot>(whole.layers[0].body);
    ws.window_lo = glm::vec2(0.f);
    ws.window_span = glm::vec2(1.f);
    poisson_table(48.0, ws.poisson_lo, ws.poisson_table);
    ws.seed ^= 0x9e3779b9u;  // independent samples
    constexpr int kBins = 16;  // per period axis (8 per cell)
    struct Tally {
        double kept = 0.0, kept2 = 0.0, drawn = 0.0;
        std::vector<double> bins = std::vector<double>(kBins * kBins, 0.0);
    };
    const int side = 400;  // cells per axis: 160 000 cells
    const auto tally = [&](const CompiledTexture& tex) {
        const CSpot& sp = std::get<CSpot>(tex.layers[0].body);
        Tally t;
        for (int cy = 0; cy < side; ++cy)
            for (int cx = 0; cx < side; ++cx) {
                const glm::ivec2 cell(cx - side / 2, cy - side / 2);
                uint32_t rng = cell_seed_of(sp, cell);
                const int n = impulse_count(sp, rng);
                int kept = 0;
                for (int k = 0; k < n; ++k) {
                    const Impulse imp = make_impulse(tex, sp, cell, k, rng);
                    // Kept: the weight is u01 > 0 almost surely, and exactly 0 when the test drops it.
                    if (imp.weight == 0.f) continue;
                    ++kept;
                    const int bx = (cx & 1) * (kBins / 2) + std::min(static_cast<int>(imp.local.x * (kBins / 2)), kBins / 2 - 1);
                    const int by = (cy & 1) * (kBins / 2) + std::min(static_cast<int>(imp.local.y * (kBins / 2)), kBins / 2 - 1);
                    t.bins[static_cast<size_t>(by * kBins + bx)] += 1.0;
                }
                t.kept += kept;
                t.kept2 += static_cast<double>(kept) * kept;
                t.drawn += n;
            }
        return t;
    };
    const Tally a = tally(windowed), b = tally(whole);
    const double cells = static_cast<double>(side) * side;
    const double ma = a.kept / cells, mb = b.kept / cells;
    const double va = a.kept2 / cells - ma * ma, vb = b.kept2 / cells - mb * mb;
    const double se = std::sqrt((va + vb) / cells);
    std::printf("  kept per cell: windowed %.4f, whole cell %.4f (se of the difference %.4f); drawn per cell %.2f against %.2f\n", ma,
                mb, se, a.drawn / cells, b.drawn / cells);
    EXPECT_LT(std::fabs(ma - mb), 4.5 * se);
    EXPECT_LT(a.drawn / cells, 0.27 * b.drawn / cells);  // the point of the window: a quarter of the draws
    int nonempty = 0;
    double worst = 0.0;
    for (size_t i = 0; i < a.bins.size(); ++i) {
        const double x = a.bins[i], y = b.bins[i];
        if (x + y == 0.0) continue;  // density 0 in both: no impulse kept there
        ++nonempty;
        const double z = std::fabs(x - y) / std::sqrt(x + y);  // Poisson counts: var(x - y) = E[x] + E[y]
        worst = std::max(worst, z);
    }
    std::printf("  %d non-empty bins of %d, worst |difference| %.2f standard errors\n", nonempty, kBins * kBins, worst);
    EXPECT_GT(nonempty, 8);
    EXPECT_LT(worst, 4.5);
}
