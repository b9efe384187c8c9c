// Renderer and evaluator properties: tileability (bitwise), continuity and C1 smoothness across
// cell borders and support edges, analytic gradients, thread-count determinism, splat renderer
// against the point evaluator, and render size validation.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include <glm/geometric.hpp>

#include "test_support.hpp"

using namespace lcsn_test;

namespace {

uint32_t bits(float x) {
    uint32_t u;
    std::memcpy(&u, &x, sizeof u);
    return u;
}

// Four layers, every feature that touches the lattice: a jittered layer (cell size 2, 2x2
// sub-cells, kernel bank on a 2x2 grid, ellipse density profile, random rotation and scale), a
// Poisson layer (cell size 3) whose density and kernel choice come from a density layer, an LRP
// layer (strata of cell sizes 4 and 2), and the density-role spot layer (cell size 6).
// Every period divides 24 texture units.
Texture feature_texture(glm::ivec2 tile_period = {0, 0}) {
    SpotLayer a = spot({kernel({gaussian(0.3, 0.12, 0.2)}), kernel({gaussian(0.15, 0.15, 0.0, {0.2, 0.1})}),
                        kernel({gaussian(0.2, 0.1, 1.0), gaussian(0.1, 0.25, 0.0, {-0.1, 0.2}, -0.6)}), kernel({gaussian(0.25, 0.25)})},
                       jittered(2, 0.8), WeightMode::AbsoluteUniform);
    a.cell_size = 2;
    a.kernel_select.mode = KernelSelectMode::Cell;
    a.kernel_select.grid = {2, 2};
    a.density = ellipse_profile();
    a.rotation = {-0.5, 0.5};
    a.scale = {0.8, 1.2};
    SpotLayer b = spot({kernel({gaussian(0.2, 0.2)}), kernel({gaussian(0.35, 0.08, 0.7)})}, poisson(5.0), WeightMode::SignedUniform);
    b.cell_size = 3;
    b.weight = 0.7;
    b.kernel_select.mode = KernelSelectMode::Density;
    b.kernel_select.density = DensityLayer{3};
    b.density = DensityLayer{3};
    LrpLayer c = lrp(4, 5, {{{0.31, 0.05}, 1.0}, {{0.07, 0.42}, 0.6}, {{-0.2, 0.2}, 0.8}});
    LrpStratum st;
    st.cell_size = 2;
    st.cosines = 3;
    st.frequencies = {{{0.9, 0.3}, 0.5}, {{-0.4, 0.8}, 0.4}};
    c.strata.push_back(st);
    c.weight = 0.5;
    SpotLayer d = spot({kernel({gaussian(0.4, 0.4)})}, jittered(1, 1.0), WeightMode::SignedUniform);
    d.role = LayerRole::Density;
    d.cell_size = 6;
    Texture t = texture({a, b, c, d}, 7u, 0.5, 0.12);
    t.tile_period = tile_period;
    return t;
}

// Random points of the Point API in [-range, range]^2 texture units.
std::vector<Point> random_points(int n, int range, uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> C(-range, range);
    std::uniform_real_distribution<float> U(0.f, 1.f);
    std::vector<Point> pts;
    for (int i = 0; i < n; ++i) {
        Point p;
        p.cell = glm::ivec2(C(rng), C(rng));
        p.offset = glm::vec2(std::min(U(rng), 0.99999994f), std::min(U(rng), 0.99999994f));
        pts.push_back(p);
    }
    return pts;
}

// Point + a small displacement, renormalised so that the offset stays in [0, 1).
Point shifted(Point p, glm::dvec2 d) {
    const glm::dvec2 o = glm::dvec2(p.offset) + d;
    for (int a = 0; a < 2; ++a) {
        const double f = std::floor(o[a]);
        p.cell[a] += static_cast<int>(f);
        p.offset[a] = static_cast<float>(o[a] - f);
        if (p.offset[a] >= 1.f) {
            p.offset[a] = 0.f;
            p.cell[a] += 1;
        }
    }
    return p;
}

// Exact texture-space displacement between two points (offsets are floats, so this is exact).
glm::dvec2 delta(const Point& a, const Point& b) {
    return glm::dvec2(double(b.cell.x) - a.cell.x + double(b.offset.x) - a.offset.x,
                      double(b.cell.y) - a.cell.y + double(b.offset.y) - a.offset.y);
}

// Central finite difference of evaluate() (or of one raw layer, layer >= 0) at p, step h.
glm::dvec2 finite_difference(const CompiledTexture& tex, const Point& p, double h, int layer = -1) {
    glm::dvec2 g;
    for (int a = 0; a < 2; ++a) {
        glm::dvec2 d(0.0);
        d[a] = h;
        const Point p1 = shifted(p, d), p0 = shifted(p, -d);
        const double v1 = layer < 0 ? evaluate(tex, p1).value : eval_layer_raw(tex, layer, p1).value;
        const double v0 = layer < 0 ? evaluate(tex, p0).value : eval_layer_raw(tex, layer, p0).value;
        g[a] = (v1 - v0) / delta(p0, p1)[a];
    }
    return g;
}

Sample eval_any(const CompiledTexture& tex, const Point& p, int layer) {
    return layer < 0 ? evaluate(tex, p) : eval_layer_raw(tex, layer, p);
}

// Points on the truncation ellipses (m = m_max (1 + rel)) of the Gaussians of the impulses of a
// few cells of spot layer `layer`, at 8 angles each: where the taper makes the kernel C1 only.
std::vector<Point> support_edge_points(const CompiledTexture& tex, int layer, double rel) {
    const CSpot& sp = spot_of(tex, layer);
    std::vector<Point> pts;
    for (int cy = 0; cy < 3; ++cy)
        for (int cx = 0; cx < 3; ++cx) {
            const glm::ivec2 cell(cx + 5, cy - 7);
            uint32_t rng = cell_seed(wrap_cell(cell, sp.period).x, wrap_cell(cell, sp.period).y, sp.seed);
            const int n = impulse_count(sp, rng);
            for (int k = 0; k < n; ++k) {
                const Impulse imp = make_impulse(tex, sp, cell, k, rng);
                if (imp.weight == 0.f) continue;
                const CKernel& kr = sp.kernels[static_cast<size_t>(imp.kernel)];
                for (int gi = kr.first; gi < kr.first + kr.count; ++gi) {
                    const CGaussian& g = sp.gaussians[static_cast<size_t>(gi)];
                    // Sigma = P^-1 and its Cholesky factor: q = c + Lchol u, |u|^2 = m.
                    const double det = double(g.pxx) * g.pyy - double(g.pxy) * g.pxy;
                    const double sxx = g.pyy / det, sxy = -g.pxy / det, syy = g.pxx / det;
                    const double l11 = std::sqrt(sxx), l21 = sxy / l11, l22 = std::sqrt(syy - l21 * l21);
                    const double r = std::sqrt(sp.m_max * (1.0 + rel));
                    for (int a = 0; a < 8; ++a) {
                        const double phi = (a + 0.3) * M_PI / 4.0;
                        const double ux = r * std::cos(phi), uy = r * std::sin(phi);
                        const double qx = g.center.x + l11 * ux, qy = g.center.y + l21 * ux + l22 * uy;
                        // Layer position: impulse + R(theta) s q.
                        const double s = 1.0 / imp.inv_scale;
                        const double x = cell.x + imp.local.x + s * (imp.cos_r * qx - imp.sin_r * qy);
                        const double y = cell.y + imp.local.y + s * (imp.sin_r * qx + imp.cos_r * qy);
                        pts.push_back(split_point(glm::dvec2(x, y) * double(sp.cell_size)));
                    }
                }
            }
        }
    return pts;
}

}  // namespace

// ---- Tileable mode ----

// tile_period = 24: evaluate(p) == evaluate(p + period) bitwise (value and gradient), for the
// output and for every layer's raw value, at 800 points and shifts up to 10^5 periods.
TEST(Render, TileablePeriodicityBitwise) {
    const CompiledTexture tex = compile(feature_texture({24, 24}));
    const std::vector<glm::ivec2> shifts = {{24, 0}, {0, 24}, {-24, 48}, {24 * 1000, -24 * 37}, {24 * 100000, 24 * 99999}};
    int checked = 0;
    for (const Point& p : random_points(800, 500, 11u)) {
        const Sample s0 = evaluate(tex, p);
        std::vector<Sample> raw0;
        for (int l = 0; l < 4; ++l) raw0.push_back(eval_layer_raw(tex, l, p));
        for (const glm::ivec2& d : shifts) {
            Point q = p;
            q.cell += d;
            const Sample s1 = evaluate(tex, q);
            ASSERT_EQ(bits(s0.value), bits(s1.value)) << "shift " << d.x << "," << d.y;
            ASSERT_EQ(bits(s0.gradient.x), bits(s1.gradient.x));
            ASSERT_EQ(bits(s0.gradient.y), bits(s1.gradient.y));
            for (int l = 0; l < 4; ++l) {
                const Sample r1 = eval_layer_raw(tex, l, q);
                ASSERT_EQ(bits(raw0[static_cast<size_t>(l)].value), bits(r1.value)) << "layer " << l;
                ASSERT_EQ(bits(raw0[static_cast<size_t>(l)].gradient.x), bits(r1.gradient.x)) << "layer " << l;
                ASSERT_EQ(bits(raw0[static_cast<size_t>(l)].gradient.y), bits(r1.gradient.y)) << "layer " << l;
            }
            ++checked;
        }
    }
    EXPECT_EQ(checked, 800 * 5);
    // Sanity: the texture is not trivially periodic with a smaller shift.
    const Point p = random_points(1, 10, 3u)[0];
    Point q = p;
    q.cell.x += 12;
    EXPECT_NE(evaluate(tex, p).value, evaluate(tex, q).value);
}

// A rendered tile of exactly one period (192 px at 1/8 unit) plus one pixel: column 0 equals
// column 192 and row 0 equals row 192, bitwise, for value and gradient.
TEST(Render, TileableRenderSeamless) {
    const CompiledTexture tex = compile(feature_texture({24, 24}));
    for (Channel ch : {Channel::Value, Channel::Gradient}) {
        RenderParams rp;
        rp.width = rp.height = 193;
        rp.scale = 1.0 / 8.0;
        rp.origin = {-37.0, 11.0};
        rp.channel = ch;
        rp.threads = 2;
        const Image img = render(tex, rp);
        const int c = img.channels;
        int diffs = 0;
        for (int j = 0; j < 193; ++j)
            for (int k = 0; k < c; ++k) {
                const size_t left = (static_cast<size_t>(j) * 193 + 0) * c + k, right = (static_cast<size_t>(j) * 193 + 192) * c + k;
                const size_t top = (static_cast<size_t>(0) * 193 + j) * c + k, bottom = (static_cast<size_t>(192) * 193 + j) * c + k;
                diffs += bits(img.pixels[left]) != bits(img.pixels[right]);
                diffs += bits(img.pixels[top]) != bits(img.pixels[bottom]);
            }
        EXPECT_EQ(diffs, 0) << "channel " << static_cast<int>(ch);
        // And the tile is not constant along a column.
        EXPECT_NE(img.pixels[0], img.pixels[static_cast<size_t>(100) * 193 * c]);
    }
}

// ---- Continuity and smoothness ----

// Points straddling vertical and horizontal borders of every layer's cells (x or y a multiple
// of 12 texture units, the lcm of the cell sizes), 1e-4 apart. A C1 function moves by at most
// |dp| x max|grad| on the segment; the bound used is 1e-4 x 1.2 x max(|grad v(p0)|, |grad v(p1)|)
// + 2e-6 (float rounding of the value). A dropped or added impulse would jump by ~0.01.
TEST(Render, ContinuityAcrossCellBorders) {
    const CompiledTexture tex = compile(feature_texture());
    std::mt19937 rng(5);
    std::uniform_int_distribution<int> C(-40, 40);
    std::uniform_real_distribution<double> U(0.0, 12.0);
    double worst = 0.0;
    for (int i = 0; i < 2000; ++i) {
        const int axis = i % 2;
        glm::dvec2 p(C(rng) * 12.0 + U(rng), C(rng) * 12.0 + U(rng));
        p[axis] = std::round(p[axis] / 12.0) * 12.0 - 5e-5;  // just before a border of every lattice
        const Point p0 = split_point(p);
        glm::dvec2 d(0.0);
        d[axis] = 1e-4;
        const Point p1 = shifted(p0, d);
        ASSERT_NE(p0.cell[axis], p1.cell[axis]) << "the pair must straddle the border";
        for (int layer = -1; layer < 4; ++layer) {
            const Sample s0 = eval_any(tex, p0, layer), s1 = eval_any(tex, p1, layer);
            const double g = std::max(glm::length(glm::dvec2(s0.gradient)), glm::length(glm::dvec2(s1.gradient)));
            const double bound = 1e-4 * 1.2 * g + 2e-6 * (layer < 0 ? 1.0 : 10.0);
            const double dv = std::fabs(double(s1.value) - s0.value);
            worst = std::max(worst, dv / bound);
            ASSERT_LE(dv, bound) << "layer " << layer << " at " << p.x << ", " << p.y;
        }
    }
    std::printf("  worst |dv| / bound across cell borders: %.3f\n", worst);
}

// Central differences (h = 1e-3 texture units) against the analytic gradient, over random points,
// points next to cell borders, and points on the truncation ellipses of actual impulses (where
// the second derivative jumps: the taper keeps the first continuous). Tolerance:
// |fd - g| <= 2e-3 x (1 + |g|), from the float rounding of the values (~1e-6 / h) and the
// O(h |jump of v''|) error at a support edge; the worst ratio seen is printed.
TEST(Render, GradientContinuityFiniteDifferences) {
    const CompiledTexture tex = compile(feature_texture());
    std::vector<Point> pts = random_points(600, 300, 21u);
    for (const Point& p : random_points(200, 300, 22u)) {  // next to cell borders
        Point q = p;
        q.offset.x = 0.9995f;
        pts.push_back(q);
        q.offset = glm::vec2(0.0002f, 0.9999f);
        pts.push_back(q);
    }
    const size_t n_random = pts.size();
    for (double rel : {-1e-3, 0.0, 1e-3})
        for (int layer : {0, 1, 3})
            for (const Point& p : support_edge_points(tex, layer, rel)) pts.push_back(p);
    ASSERT_GT(pts.size(), n_random + 100);
    double worst = 0.0;
    for (size_t i = 0; i < pts.size(); ++i) {
        for (int layer = -1; layer < 4; ++layer) {
            const glm::dvec2 fd = finite_difference(tex, pts[i], 1e-3, layer);
            const glm::dvec2 g(eval_any(tex, pts[i], layer).gradient);
            const double err = glm::length(fd - g), tol = 2e-3 * (1.0 + glm::length(g));
            worst = std::max(worst, err / tol);
            ASSERT_LE(err, tol) << "layer " << layer << " point " << i << (i >= n_random ? " (support edge)" : "") << " fd "
                                << fd.x << "," << fd.y << " analytic " << g.x << "," << g.y;
        }
    }
    std::printf("  %zu points (%zu on support edges): worst |fd - g| / tol = %.3f\n", pts.size(), pts.size() - n_random, worst);
}

// The kernel itself is C1 at the cut m = m_max: with G(m) = e^{-m/2} - alpha + beta m, G(M) = 0,
// G'(M) = 0 and G''(M) = eps/4, so at m = M (1 + rel) the value is amp eps/8 (M rel)^2 and the
// gradient amp eps/2 |M rel| |P e| to first order (checked with a factor 1.5 + float slack);
// central differences (h = 1e-4 cells) match the analytic gradient across the cut within
// h |k''| <= h amp (eps/4) |grad m|^2 <= h amp eps lambda_max(P) M (x 1.5); beyond it the kernel
// is exactly 0.
TEST(Render, KernelC1AtTruncation) {
    for (double cutoff : {1e-3, 0.1}) {
        SpotLayer l = spot({kernel({gaussian(0.3, 0.1, 0.4, {0.1, -0.05}, 1.5)})});
        l.cutoff = cutoff;
        const CompiledTexture tex = compile(texture({l}));
        const CSpot& sp = spot_of(tex, 0);
        const CGaussian& g = sp.gaussians[0];
        const double det = double(g.pxx) * g.pyy - double(g.pxy) * g.pxy;
        const double sxx = g.pyy / det, sxy = -g.pxy / det, syy = g.pxx / det;
        const double l11 = std::sqrt(sxx), l21 = sxy / l11, l22 = std::sqrt(syy - l21 * l21);
        const double tr = double(g.pxx) + g.pyy, lmax = 0.5 * (tr + std::sqrt(tr * tr - 4.0 * det));  // largest eigenvalue of P
        const double M = sp.m_max, amp = g.amp;
        for (int a = 0; a < 64; ++a) {
            const double phi = a * M_PI / 32.0, ux = std::cos(phi), uy = std::sin(phi);
            for (double rel : {-1e-2, -1e-3, -1e-4, 1e-4, 1e-3}) {
                const double r = std::sqrt(M * (1.0 + rel));
                const glm::dvec2 q(g.center.x + l11 * ux * r, g.center.y + (l21 * ux + l22 * uy) * r);
                const Sample s = eval_kernel(sp, 0, glm::vec2(q));
                const double dm = M * std::fabs(rel);
                EXPECT_LE(std::fabs(s.value), 1.5 * amp * cutoff / 8.0 * dm * dm + 1e-6) << "rel " << rel;
                EXPECT_LE(glm::length(s.gradient), 1.5 * amp * cutoff / 2.0 * dm * 2.0 * std::sqrt(lmax * M) + 1e-5) << "rel " << rel;
                const double h = 1e-4;
                for (int ax = 0; ax < 2; ++ax) {
                    glm::dvec2 d(0.0);
                    d[ax] = h;
                    const double fd = (double(eval_kernel(sp, 0, glm::vec2(q + d)).value) - eval_kernel(sp, 0, glm::vec2(q - d)).value) / (2 * h);
                    EXPECT_NEAR(fd, s.gradient[ax], 1.5 * h * amp * cutoff * lmax * M + 1e-5) << "rel " << rel << " axis " << ax;
                }
            }
        }
        const double r = std::sqrt(M * 1.01);
        const Sample out = eval_kernel(sp, 0, glm::vec2(static_cast<float>(g.center.x + l11 * r), static_cast<float>(g.center.y + l21 * r)));
        EXPECT_EQ(out.value, 0.f);
        EXPECT_EQ(out.gradient.x, 0.f);
        EXPECT_EQ(out.gradient.y, 0.f);
    }
}

// Analytic gradient against central differences for single-feature textures: a plain jittered
// spot layer, Poisson with random rotation and scale (cell size 3), and LRP; tolerance as above.
TEST(Render, GradientVsFiniteDifferences) {
    std::vector<Texture> ts;
    ts.push_back(texture({spot({kernel({gaussian(0.2, 0.1, 0.3), gaussian(0.1, 0.3, 0.0, {0.2, 0.1}, -0.5)})}, jittered(1, 1.0))}));
    SpotLayer r = spot({kernel({gaussian(0.25, 0.08, 0.0, {0.15, 0.0})})}, poisson(6.0), WeightMode::AbsoluteUniform);
    r.rotation = {0.0, 2.0 * M_PI};
    r.scale = {0.6, 1.5};
    r.cell_size = 3;
    ts.push_back(texture({r}));
    ts.push_back(texture({lrp(3, 6, {{{0.31, 0.05}, 1.0}, {{0.07, 0.42}, 0.6}, {{-0.2, 0.2}, 0.8}})}));
    const char* names[3] = {"spot", "rotated/scaled poisson", "LRP"};
    for (size_t t = 0; t < ts.size(); ++t) {
        const CompiledTexture tex = compile(ts[t]);
        double worst = 0.0, gmax = 0.0;
        for (const Point& p : random_points(3000, 1000, 31u + static_cast<uint32_t>(t))) {
            const glm::dvec2 fd = finite_difference(tex, p, 1e-3);
            const glm::dvec2 g(evaluate(tex, p).gradient);
            const double err = glm::length(fd - g), tol = 2e-3 * (1.0 + glm::length(g));
            worst = std::max(worst, err / tol);
            gmax = std::max(gmax, glm::length(g));
            ASSERT_LE(err, tol) << names[t] << " fd " << fd.x << "," << fd.y << " analytic " << g.x << "," << g.y;
        }
        std::printf("  %-24s max |grad| %.3f, worst |fd - g| / tol = %.3f\n", names[t], gmax, worst);
        EXPECT_GT(gmax, 0.1);
    }
}

// ---- Renderer ----

// Renders with 1, 2 and 7 threads are bitwise equal, value and gradient channels.
TEST(Render, DeterministicAcrossThreadCounts) {
    const CompiledTexture tex = compile(feature_texture());
    for (Channel ch : {Channel::Value, Channel::Gradient}) {
        std::vector<Image> imgs;
        for (int threads : {1, 2, 7}) {
            RenderParams rp;
            rp.width = 300;
            rp.height = 170;
            rp.scale = 1.0 / 16.0;
            rp.origin = {-3.3, 7.1};
            rp.channel = ch;
            rp.threads = threads;
            imgs.push_back(render(tex, rp));
        }
        for (size_t i = 1; i < imgs.size(); ++i) {
            ASSERT_EQ(imgs[i].pixels.size(), imgs[0].pixels.size());
            EXPECT_EQ(0, std::memcmp(imgs[i].pixels.data(), imgs[0].pixels.data(), imgs[0].pixels.size() * sizeof(float)))
                << "channel " << static_cast<int>(ch) << " threads " << (i == 1 ? 2 : 7);
        }
    }
}

// Splat renderer against the point evaluator (RenderParams::splat = false): max |difference| <=
// 1e-5 of the value range; gradient <= 1e-4 of the largest gradient (the splat path evaluates
// each Gaussian in double and rounds per contribution; the point path is float throughout).
TEST(Render, SplatMatchesPointEvaluator) {
    const CompiledTexture tex = compile(feature_texture());
    for (Channel ch : {Channel::Value, Channel::Gradient}) {
        RenderParams rp;
        rp.width = 100;
        rp.height = 70;
        rp.scale = 1.0 / 9.0;
        rp.origin = {101.7, -55.2};
        rp.channel = ch;
        rp.threads = 2;
        const Image a = render(tex, rp);
        rp.splat = false;
        const Image b = render(tex, rp);
        ASSERT_EQ(a.pixels.size(), b.pixels.size());
        double lo = 1e30, hi = -1e30, amax = 0.0, diff = 0.0;
        for (size_t i = 0; i < a.pixels.size(); ++i) {
            lo = std::min(lo, double(b.pixels[i]));
            hi = std::max(hi, double(b.pixels[i]));
            amax = std::max(amax, std::fabs(double(b.pixels[i])));
            diff = std::max(diff, std::fabs(double(a.pixels[i]) - b.pixels[i]));
        }
        if (ch == Channel::Value) {
            std::printf("  value: range %.4f, max |splat - point| %.3g (%.2g of the range)\n", hi - lo, diff, diff / (hi - lo));
            EXPECT_LE(diff, 1e-5 * (hi - lo));
        } else {
            std::printf("  gradient: max |g| %.4f, max |splat - point| %.3g (%.2g of max |g|)\n", amax, diff, diff / amax);
            EXPECT_LE(diff, 1e-4 * amax);
        }
        EXPECT_GT(hi - lo, 0.1);
    }
}

TEST(Render, SizeValidation) {
    EXPECT_THROW(check_render_size(0, 10), std::invalid_argument);
    EXPECT_THROW(check_render_size(10, 0), std::invalid_argument);
    EXPECT_THROW(check_render_size(-1, 5), std::invalid_argument);
    EXPECT_THROW(check_render_size(65537, 1), std::invalid_argument);
    EXPECT_THROW(check_render_size(1, 65537), std::invalid_argument);
    EXPECT_THROW(check_render_size(65536, 4097), std::invalid_argument);  // 2^28 + 65536 pixels
    EXPECT_THROW(check_render_size(std::numeric_limits<int>::max(), std::numeric_limits<int>::max()), std::invalid_argument);
    EXPECT_NO_THROW(check_render_size(1, 1));
    EXPECT_NO_THROW(check_render_size(65536, 1));
    EXPECT_NO_THROW(check_render_size(16384, 16384));  // exactly 2^28
    EXPECT_NO_THROW(check_render_size(65536, 4096));
    const CompiledTexture tex = compile(texture({spot({kernel({gaussian(0.2, 0.2)})})}));
    RenderParams rp;
    rp.width = 0;
    EXPECT_THROW(render(tex, rp), std::invalid_argument);
    rp.width = 8;
    rp.height = 8;
    rp.scale = 0.0;
    EXPECT_THROW(render(tex, rp), std::invalid_argument);
    rp.scale = std::numeric_limits<double>::quiet_NaN();
    EXPECT_THROW(render(tex, rp), std::invalid_argument);
    rp.scale = 0.1;
    rp.origin = {std::numeric_limits<double>::infinity(), 0.0};
    EXPECT_THROW(render(tex, rp), std::invalid_argument);
    rp.origin = {0.0, 0.0};
    EXPECT_NO_THROW(render(tex, rp));
}
