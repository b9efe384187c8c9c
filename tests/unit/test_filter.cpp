// Footprint filtering (docs/model.md section 12): evaluate_filtered against a brute force (the point
// evaluator sampled on a grid and convolved numerically with the same footprint Gaussian), its
// gradient against finite differences, aliasing on a receding plane against a 16x16 supersampled
// ground truth, and the CLI's bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "../common/test_files.hpp"
#include "lcsn/asset.hpp"
#include "lcsn/evaluate.hpp"
#include "lcsn/render.hpp"
#include "test_support.hpp"

namespace {

using namespace lcsn;
using namespace lcsn_test;

struct Case {
    std::string name;
    Texture texture;
};

// Every example, plus textures built here for what the examples do not cover: signed weights with
// random rotation and scale and a cell size of 3, jittered non-zero-mean weights under a density
// profile (a periodic mean field), and a two-stratum LRP layer.
std::vector<Case> catalogue() {
    std::vector<Case> cs;
    for (const auto& e : std::filesystem::directory_iterator(std::string(LCSN_SOURCE_DIR) + "/examples")) {
        const std::string f = e.path().filename().string();
        if (f.size() > 10 && f.substr(f.size() - 10) == ".lcsn.json") cs.push_back({f.substr(0, f.size() - 10), load_asset(e.path().string())});
    }
    std::sort(cs.begin(), cs.end(), [](const Case& a, const Case& b) { return a.name < b.name; });
    SpotLayer r = spot({kernel({gaussian(0.25, 0.08, 0.0, {0.15, 0.0}), gaussian(0.1, 0.1, 0.0, {-0.1, 0.1}, -0.6)})},
                       poisson(6.0), WeightMode::SignedUniform);
    r.rotation = {0.0, 2.0 * M_PI};
    r.scale = {0.6, 1.5};
    r.cell_size = 3;
    cs.push_back({"built-in rotated/scaled poisson", texture({r})});
    SpotLayer d = spot({kernel({gaussian(0.15, 0.15)})}, jittered(2, 0.8), WeightMode::AbsoluteUniform);
    d.density = ellipse_profile();
    cs.push_back({"built-in jittered + density profile", texture({d})});
    SpotLayer a = spot({kernel({gaussian(0.2, 0.07, 0.4, {0.1, 0.0}), gaussian(0.08, 0.12, 0.0, {-0.12, 0.05})})},
                       jittered(2, 0.9), WeightMode::SignedUniform);
    a.cell_size = 6;
    a.lattice = {5, -3, 2, 4};  // rotated, sheared and non-square (det 26)
    cs.push_back({"built-in affine lattice", texture({a})});
    LrpLayer l = lrp(4, 4, {{{0.31, 0.05}, 1.0}, {{0.07, 0.42}, 0.6}, {{-0.2, 0.2}, 0.8}});
    LrpStratum s2;
    s2.cell_size = 16;
    s2.cosines = 3;
    s2.frequencies = {{{0.06, 0.02}, 1.0}, {{-0.03, 0.07}, 0.7}};
    l.strata.push_back(s2);
    cs.push_back({"built-in LRP, two strata", texture({l})});
    for (Case& c : cs) c.texture.output.clamp = false;  // filtering is defined before the clamp
    return cs;
}

// The smallest lattice cell (texture units) of the output layers: footprints are sized in it.
int unit_cell(const CompiledTexture& tex) {
    int u = 1 << 30;
    for (int i : tex.output_layers) {
        const CLayer& l = tex.layers[static_cast<size_t>(i)];
        if (const auto* sp = std::get_if<CSpot>(&l.body)) u = std::min(u, sp->cell_size);
        else for (const CLrpStratum& st : std::get<CLrp>(l.body).strata) u = std::min(u, st.cell_size);
    }
    return u;
}

// The finest feature of the output (texture units): the smallest Gaussian axis times the smallest
// scale, or a quarter of the shortest LRP wavelength.
double finest_feature(const CompiledTexture& tex) {
    double f = 1e30;
    for (int i : tex.output_layers) {
        const CLayer& l = tex.layers[static_cast<size_t>(i)];
        if (const auto* sp = std::get_if<CSpot>(&l.body)) {
            // Texture units per layer cell along the lattice's shortest direction: cell_size / ||M||_2.
            const double m0 = sp->lattice[0], m1 = sp->lattice[1], m2 = sp->lattice[2], m3 = sp->lattice[3];
            const double t = m0 * m0 + m1 * m1 + m2 * m2 + m3 * m3, d = m0 * m3 - m1 * m2;
            const double norm = std::sqrt(0.5 * (t + std::sqrt(std::max(t * t - 4.0 * d * d, 0.0))));
            for (const CGaussian& g : sp->gaussians) {
                const double a = 1.0 / std::hypot(double(g.w00), double(g.w01)), b = 1.0 / std::hypot(double(g.w10), double(g.w11));
                f = std::min(f, std::min(a, b) * sp->scale.min * sp->cell_size / norm);
            }
        } else {
            for (const CLrpStratum& st : std::get<CLrp>(l.body).strata)
                for (const glm::vec3& fr : st.freqs) f = std::min(f, 0.25 / std::max(1e-9, std::hypot(double(fr.x), double(fr.y))));
        }
    }
    return f;
}

// Eigen-decomposition of the footprint covariance: axes e0, e1 (unit) and standard deviations.
void footprint_axes(const Footprint& fp, glm::dvec2& e0, glm::dvec2& e1, double& s0, double& s1) {
    const double a = fp.xx, b = fp.xy, c = fp.yy;
    const double h = 0.5 * (a - c), r = std::sqrt(h * h + b * b);
    const double l0 = 0.5 * (a + c) + r, l1 = std::max(0.5 * (a + c) - r, 0.0);
    const double th = 0.5 * std::atan2(2.0 * b, a - c);
    e0 = {std::cos(th), std::sin(th)};
    e1 = {-std::sin(th), std::cos(th)};
    s0 = std::sqrt(l0);
    s1 = std::sqrt(l1);
}

// Brute force for one layer: its raw point value (eval_layer_raw) on an n x n grid over +-4 standard
// deviations of the footprint's axes, Gaussian weights renormalised to 1 (the mass beyond 4 sd, 6e-5, is
// dropped). `half` gets the same quadrature on every other point: |full - half| estimates the
// quadrature error.
double brute_force(const CompiledTexture& tex, int layer, glm::dvec2 p, const Footprint& fp, int n, double& half) {
    glm::dvec2 e0, e1;
    double s0, s1;
    footprint_axes(fp, e0, e1, s0, s1);
    double sum = 0.0, wsum = 0.0, hsum = 0.0, hw = 0.0;
    for (int b = 0; b < n; ++b) {
        const double zb = -4.0 + 8.0 * b / (n - 1);
        for (int a = 0; a < n; ++a) {
            const double za = -4.0 + 8.0 * a / (n - 1);
            const double w = std::exp(-0.5 * (za * za + zb * zb));
            const glm::dvec2 q = p + e0 * (za * s0) + e1 * (zb * s1);
            const double v = eval_layer_raw(tex, layer, split_point(q)).value;
            sum += w * v;
            wsum += w;
            if (a % 2 == 0 && b % 2 == 0) {
                hsum += w * v;
                hw += w;
            }
        }
    }
    half = hsum / hw;
    return sum / wsum;
}

Footprint scaled(Footprint f, float k) {
    f.xx *= k;
    f.xy *= k;
    f.yy *= k;
    f.lmax *= k;
    f.lmin *= k;
    f.det *= k * k;
    return f;
}

// The taper bound of section 12, per spot layer, in raw layer units: sum over every (impulse,
// Gaussian) pair of |w amp| min(alpha, c exp(-m'/2)), computed here independently in double precision
// from each pair's covariance S = s^2 R Sigma R^T + Sigma_f (layer cells).
double taper_bound(const CompiledTexture& tex, const CSpot& sp, glm::dvec2 p, const Footprint& fp, double* rms = nullptr) {
    const double k = sp.cell_size;
    // Layer cells: g = M p / k (the identity for square lattices), the footprint M Sigma_f M^T / k^2.
    const glm::dvec2 g = sp.affine ? glm::dvec2(sp.lattice[0] * p.x + sp.lattice[1] * p.y, sp.lattice[2] * p.x + sp.lattice[3] * p.y) / k
                                   : p / k;
    const Footprint lf = lattice_footprint(sp, fp);
    const double fxx = lf.xx / (k * k), fxy = lf.xy / (k * k), fyy = lf.yy / (k * k), flmax = lf.lmax / (k * k);
    const double reach = sp.support + 7.0 * std::sqrt(flmax) + 1.0;
    const glm::ivec2 c0(static_cast<int>(std::floor(g.x - reach)), static_cast<int>(std::floor(g.y - reach)));
    const glm::ivec2 c1(static_cast<int>(std::floor(g.x + reach)), static_cast<int>(std::floor(g.y + reach)));
    double bound = 0.0, sq = 0.0;
    for (int cy = c0.y; cy <= c1.y; ++cy)
        for (int cx = c0.x; cx <= c1.x; ++cx)
            for_each_impulse(tex, sp, glm::ivec2(cx, cy), [&](const Impulse& imp) {
                const double s = 1.0 / imp.inv_scale, cr = imp.cos_r, sr = imp.sin_r;
                const glm::dvec2 ip(cx + double(imp.local.x), cy + double(imp.local.y));
                const CKernel& kr = sp.kernels[static_cast<size_t>(imp.kernel)];
                for (int i = kr.first; i < kr.first + kr.count; ++i) {
                    const CGaussian& gs = sp.gaussians[static_cast<size_t>(i)];
                    const double det_p = double(gs.pxx) * gs.pyy - double(gs.pxy) * gs.pxy;
                    // Sigma = P^-1 (kernel frame), then rotated and scaled into layer cells.
                    const double a = gs.pyy / det_p, b = -gs.pxy / det_p, c = gs.pxx / det_p;
                    const double ra = cr * a - sr * b, rb = cr * b - sr * c, rc = sr * a + cr * b, rd = sr * b + cr * c;
                    const double Sxx = s * s * (ra * cr - rb * sr), Sxy = s * s * (ra * sr + rb * cr), Syy = s * s * (rc * sr + rd * cr);
                    const glm::dvec2 ctr = ip + s * glm::dvec2(cr * gs.center.x - sr * gs.center.y, sr * gs.center.x + cr * gs.center.y);
                    const double Txx = Sxx + fxx, Txy = Sxy + fxy, Tyy = Syy + fyy;
                    const double det_s = Sxx * Syy - Sxy * Sxy, det_t = Txx * Tyy - Txy * Txy;
                    const double amp_f = std::sqrt(std::max(det_s, 0.0) / det_t);
                    const glm::dvec2 e = g - ctr;
                    const double m = (Tyy * e.x * e.x - 2.0 * Txy * e.x * e.y + Txx * e.y * e.y) / det_t;
                    const double bp = std::fabs(double(imp.weight) * gs.amp) * std::min(double(sp.alpha), amp_f * std::exp(-0.5 * m));
                    bound += bp;
                    sq += bp * bp;
                }
            });
    if (rms) *rms = std::sqrt(sq);
    return bound;
}

struct FootprintCase {
    const char* name;
    double size;         // footprint major axis, unit cells per pixel
    double ratio;        // minor / major
};

// Filtered values against the brute force, every catalogue texture, isotropic and 10:1 footprints of
// 0.1 to 20 cells, layer by layer (a spot layer's footprint is the one its reach cap leaves). Tolerance
// per layer, in output units (x out_scale W_l / sigma_l):
//  - spot: 5 x the RMS of the per-pair taper bounds, sqrt(sum_pairs (|w amp| min(alpha, c e^{-m'/2}))^2):
//    each pair's error is at most that, has zero mean over the impulse positions (the filtered term keeps
//    its mass) and is independent of the other pairs' (Hoeffding: exceeded with probability < 1e-5);
//  - LRP: not checked point by point. Its first-order window term has no small derived bound for
//    footprints near the LRP cell, and one realisation says little: the 8% of the layer's std this
//    test held until 2026-12-22 was one realisation's error (a new cell stream gave 24% at aniso 1).
//    Filter.LrpErrorOverRealisations measures it over 64 realisations instead;
//  - both: 5 x the mean switch's RMS bound, 3 |full - half| (quadrature) and 2e-5 (float32).
TEST(Filter, MatchesBruteForce) {
    const std::vector<Case> cases = catalogue();
    ASSERT_GE(cases.size(), 14u) << "the catalogue lost textures";
    const FootprintCase fcs[] = {{"iso 0.1", 0.1, 1.0}, {"iso 1", 1.0, 1.0}, {"iso 4", 4.0, 1.0}, {"iso 20", 20.0, 1.0},
                                 {"aniso 0.1", 0.1, 0.1}, {"aniso 1", 1.0, 0.1}, {"aniso 4", 4.0, 0.1}, {"aniso 20", 20.0, 0.1}};
    int compared = 0, switched = 0, capped = 0, spot_layers = 0, lrp_layers = 0;
    double worst_ratio = 0.0;
    for (const Case& c : cases) {
        const CompiledTexture tex = compile(c.texture);
        const double unit = unit_cell(tex), feature = finest_feature(tex);
        const double out_scale = tex.output_norm * tex.output.amplitude;
        double worst_err = 0.0, worst_tol = 0.0;
        for (size_t fi = 0; fi < sizeof(fcs) / sizeof(fcs[0]); ++fi) {
            const FootprintCase& fc = fcs[fi];
            const double phi = 0.6;  // major axis direction
            const glm::vec2 dpdx(static_cast<float>(fc.size * unit * std::cos(phi)), static_cast<float>(fc.size * unit * std::sin(phi)));
            const glm::vec2 dpdy(static_cast<float>(-fc.ratio * fc.size * unit * std::sin(phi)),
                                 static_cast<float>(fc.ratio * fc.size * unit * std::cos(phi)));
            const Footprint fp = make_footprint(dpdx, dpdy, static_cast<float>(filtering::kSigma));
            const glm::dvec2 p(37.3 * unit + 11.7 * fi, -21.6 * unit + 5.3 * fi);
            for (int li : tex.output_layers) {
                const CLayer& l = tex.layers[static_cast<size_t>(li)];
                const auto* sp = std::get_if<CSpot>(&l.body);
                const float kappa = sp ? filter_reach_scale(*sp, lattice_footprint(*sp, fp)) : 1.f;
                const Footprint fl = scaled(fp, kappa);
                capped += kappa < 1.f && filter_switch_rms(tex, li, fp) == 0.0 ? 1 : 0;
                glm::dvec2 e0, e1;
                double s0, s1;
                footprint_axes(fl, e0, e1, s0, s1);
                const auto count = [&](double sd) { return std::min(std::max(static_cast<int>(std::ceil(24.0 * sd / feature)) + 1, 9), 101) | 1; };
                const int n = std::max(count(s0), count(s1));
                double half = 0.0;
                const double brute = brute_force(tex, li, p, fl, n, half);
                const double model = eval_layer_filtered(tex, li, split_point(p), fp).value;
                const double wl = out_scale * l.weight / layer_stddev(l);
                const double sw = 5.0 * filter_switch_rms(tex, li, fp);
                switched += sw > 0.0 ? 1 : 0;
                double approx = 0.0;
                if (sp) {
                    double rms = 0.0;
                    taper_bound(tex, *sp, p, fl, &rms);
                    approx = 5.0 * rms;
                    ++spot_layers;
                } else {
                    ++lrp_layers;
                    std::printf("  %-38s layer %d, %-9s |filtered - brute| %.2e output units (LRP: printed, see LrpErrorOverRealisations)\n",
                                c.name.c_str(), li, fc.name, wl * std::fabs(model - brute));
                    continue;
                }
                const double tol = wl * (approx + sw) + 3.0 * wl * std::fabs(brute - half) + 2e-5;
                const double err = wl * std::fabs(model - brute);
                worst_ratio = std::max(worst_ratio, err / tol);
                if (err > worst_err) {
                    worst_err = err;
                    worst_tol = tol;
                }
                ++compared;
                EXPECT_LE(err, tol) << c.name << ", layer " << li << ", " << fc.name << ": filtered " << model << " brute " << brute
                                    << " (half grid " << half << ", n " << n << "), output units: approximation "
                                    << wl * approx << ", switch " << wl * sw;
            }
        }
        std::printf("  %-38s worst |filtered - brute| %.2e output units (tolerance there %.2e)\n", c.name.c_str(), worst_err,
                    worst_tol);
    }
    std::printf("  %d spot layer points checked (%d LRP ones printed), %d faded by the mean switch, %d reach-capped; worst error / tolerance %.3f\n",
                compared, lrp_layers, switched, capped, worst_ratio);
    EXPECT_GT(switched, 0) << "no footprint reached the mean switch";
    EXPECT_GT(lrp_layers, 0);
}

// A zero footprint is the unfiltered evaluation (to float rounding: the whitened form of the
// Gaussians rounds differently from the precision-matrix form); non-finite derivatives give exactly
// the unfiltered value.
TEST(Filter, ZeroFootprintAndNonFiniteDerivatives) {
    const float nan = std::nanf(""), inf = INFINITY;
    int n = 0;
    for (const Case& c : catalogue()) {
        const CompiledTexture tex = compile(c.texture);
        const double unit = unit_cell(tex);
        for (int i = 0; i < 40; ++i) {
            const glm::dvec2 p(unit * (3.1 + 1.37 * i), unit * (-7.3 + 0.71 * i));
            const Sample u = evaluate(tex, p);
            const Sample z = evaluate_filtered(tex, p, glm::vec2(0.f), glm::vec2(0.f));
            EXPECT_NEAR(z.value, u.value, 2e-5) << c.name;
            EXPECT_NEAR(z.gradient.x, u.gradient.x, 2e-4 * (1.0 + std::fabs(u.gradient.x)) / unit) << c.name;
            const Sample a = evaluate_filtered(tex, p, glm::vec2(nan, 0.f), glm::vec2(0.f, 1.f));
            const Sample b = evaluate_filtered(tex, p, glm::vec2(1.f, 0.f), glm::vec2(0.f, inf));
            EXPECT_EQ(a.value, u.value);
            EXPECT_EQ(b.value, u.value);
            EXPECT_EQ(a.gradient.x, u.gradient.x);
            EXPECT_EQ(b.gradient.y, u.gradient.y);
            ++n;
        }
    }
    EXPECT_GE(n, 13 * 40);
}

// The analytic gradient of the filtered noise (footprint held fixed) against central differences of
// the filtered value, tolerance 2e-3 (1 + |g|) as for the unfiltered gradient.
TEST(Filter, GradientVsFiniteDifferences) {
    int n = 0;
    for (const Case& c : catalogue()) {
        if (c.name.rfind("built-in", 0) != 0 && c.name != "fig2a-two-gaussian-spot" && c.name != "fig3c-regular" &&
            c.name != "fig6-fabric-weave")
            continue;
        const CompiledTexture tex = compile(c.texture);
        const double unit = unit_cell(tex);
        const glm::vec2 foot[][2] = {{{0.3f, 0.f}, {0.f, 0.3f}}, {{1.2f, 1.6f}, {-0.16f, 0.12f}}, {{3.f, 0.f}, {0.f, 2.f}}};
        double gmax = 0.0, worst = 0.0;
        for (const auto& f : foot) {
            const glm::vec2 dx = f[0] * static_cast<float>(unit), dy = f[1] * static_cast<float>(unit);
            for (int i = 0; i < 60; ++i) {
                const glm::dvec2 p(unit * (5.3 + 0.913 * i), unit * (2.9 - 0.377 * i));
                const double h = 1e-3 * unit;
                const glm::dvec2 fd((evaluate_filtered(tex, p + glm::dvec2(h, 0), dx, dy).value -
                                     evaluate_filtered(tex, p - glm::dvec2(h, 0), dx, dy).value) / (2 * h),
                                    (evaluate_filtered(tex, p + glm::dvec2(0, h), dx, dy).value -
                                     evaluate_filtered(tex, p - glm::dvec2(0, h), dx, dy).value) / (2 * h));
                const glm::dvec2 g(evaluate_filtered(tex, p, dx, dy).gradient);
                const double err = glm::length(fd - g), tol = 2e-3 * (1.0 + glm::length(g) * unit) / unit;
                worst = std::max(worst, err / tol);
                gmax = std::max(gmax, glm::length(g));
                EXPECT_LE(err, tol) << c.name << " footprint " << f[0].x << "," << f[0].y << " fd " << fd.x << "," << fd.y
                                    << " analytic " << g.x << "," << g.y;
                ++n;
            }
        }
        std::printf("  %-38s max |grad| %.3f, worst |fd - g| / tol %.3f\n", c.name.c_str(), gmax, worst);
        EXPECT_GT(gmax * unit, 0.01) << c.name;
    }
    EXPECT_GE(n, 6 * 180);
}

// 2-D power spectrum fraction above the pixel Nyquist frequency of an image sampled `over` times per
// pixel along each axis: Hann window, mean removed, DFT (separable, direct).
double energy_above_nyquist(const Image& img, int over) {
    const int w = img.width, h = img.height;
    double mean = 0.0;
    for (float v : img.pixels) mean += v;
    mean /= static_cast<double>(img.pixels.size());
    std::vector<std::complex<double>> a(static_cast<size_t>(w) * h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const double win = (0.5 - 0.5 * std::cos(2 * M_PI * (x + 0.5) / w)) * (0.5 - 0.5 * std::cos(2 * M_PI * (y + 0.5) / h));
            a[static_cast<size_t>(y) * w + x] = win * (img.pixels[static_cast<size_t>(y) * w + x] - mean);
        }
    const auto dft = [](std::vector<std::complex<double>>& v) {
        const size_t n = v.size();
        std::vector<std::complex<double>> o(n);
        for (size_t k = 0; k < n; ++k) {
            std::complex<double> s = 0.0;
            for (size_t t = 0; t < n; ++t) s += v[t] * std::polar(1.0, -2 * M_PI * double(k * t % n) / double(n));
            o[k] = s;
        }
        v = o;
    };
    std::vector<std::complex<double>> row(static_cast<size_t>(w)), col(static_cast<size_t>(h));
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) row[static_cast<size_t>(x)] = a[static_cast<size_t>(y) * w + x];
        dft(row);
        for (int x = 0; x < w; ++x) a[static_cast<size_t>(y) * w + x] = row[static_cast<size_t>(x)];
    }
    for (int x = 0; x < w; ++x) {
        for (int y = 0; y < h; ++y) col[static_cast<size_t>(y)] = a[static_cast<size_t>(y) * w + x];
        dft(col);
        for (int y = 0; y < h; ++y) a[static_cast<size_t>(y) * w + x] = col[static_cast<size_t>(y)];
    }
    double total = 0.0, above = 0.0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const double fx = std::fabs((x <= w / 2 ? x : x - w) / double(w)) * over;  // cycles per pixel
            const double fy = std::fabs((y <= h / 2 ? y : y - h) / double(h)) * over;
            const double e = std::norm(a[static_cast<size_t>(y) * w + x]);
            total += e;
            if (fx > 0.5 || fy > 0.5) above += e;
        }
    return above / total;
}

double rms_diff(const Image& a, const Image& b) {
    double s = 0.0;
    for (size_t i = 0; i < a.pixels.size(); ++i) s += (double(a.pixels[i]) - b.pixels[i]) * (double(a.pixels[i]) - b.pixels[i]);
    return std::sqrt(s / static_cast<double>(a.pixels.size()));
}

// A receding plane (--perspective 60: footprints from 1/8 cell in the foreground to ~14 cells at the
// top, 15:1 anisotropic): the filtered render's RMS error against a 16x16 supersampled ground truth
// (samples weighted by the same pixel filter, the footprint Gaussian: --supersample-gaussian) is at
// most 1/4 of the unfiltered one's (against a 16x16 box average the ratio is printed, not asserted:
// it also measures the difference between the box and the Gaussian pixel filters); the energy above the pixel Nyquist frequency (of the signal
// sampled 4x finer, each sample with the pixel's footprint) is printed for both and must drop.
TEST(Filter, AliasingOnRecedingPlane) {
    int textures = 0;
    for (const Case& c : catalogue()) {
        if (c.name != "fig1a-gaussian-noise" && c.name != "fig3c-regular" && c.name != "built-in LRP, two strata") continue;
        const CompiledTexture tex = compile(c.texture);
        const double unit = unit_cell(tex);
        RenderParams rp;
        rp.width = 40;
        rp.height = 30;
        rp.scale = unit / 8.0;
        rp.origin = glm::dvec2(3.3 * unit, -1.7 * unit);
        rp.tilt_degrees = 60.0;
        rp.threads = 2;
        const Image unf = render(tex, rp);
        RenderParams rf = rp;
        rf.filter = true;
        const Image fil = render(tex, rf);
        RenderParams rg = rp;
        rg.supersample = 16;
        rg.supersample_gaussian = true;
        const Image gt = render(tex, rg);
        const double eu = rms_diff(unf, gt), ef = rms_diff(fil, gt);
        RenderParams rb = rp;
        rb.supersample = 16;
        const Image box = render(tex, rb);
        const double bu = rms_diff(unf, box), bf = rms_diff(fil, box);
        // The same views sampled 4x finer; the filtered one keeps the pixel's footprint (sigma x 4).
        RenderParams ru4 = rp, rf4 = rf;
        ru4.width = rf4.width = 4 * rp.width;
        ru4.height = rf4.height = 4 * rp.height;
        ru4.scale = rf4.scale = rp.scale / 4.0;
        rf4.filter_sigma = 4.f * rp.filter_sigma;
        const double nu = energy_above_nyquist(render(tex, ru4), 4), nf = energy_above_nyquist(render(tex, rf4), 4);
        std::printf("  %-28s RMS error vs 16x16 Gaussian-weighted ground truth: unfiltered %.4f, filtered %.4f (ratio %.3f); "
                    "vs 16x16 box: %.4f, %.4f (ratio %.3f); energy above Nyquist: unfiltered %.2f%%, filtered %.2f%%\n",
                    c.name.c_str(), eu, ef, ef / eu, bu, bf, bf / bu, 100.0 * nu, 100.0 * nf);
        EXPECT_LE(ef, 0.25 * eu) << c.name;
        EXPECT_LT(nf, 0.5 * nu) << c.name;
        ++textures;
    }
    EXPECT_EQ(textures, 3);
}

}  // namespace

// Every LRP layer's filtered error over realisations (seed offsets 0..63, one point each; docs/model.md
// section 12.3). The first-order window expansion has no derived bound that is small for footprints
// near the LRP cell, so it is judged as the issue judges the receding plane: over the realisations,
// the RMS of |filtered - brute force| is at most 1/4 of the RMS of |unfiltered - brute force| (the
// error of not filtering), for every footprint. The median, 95th percentile and largest error, in
// units of the layer's standard deviation, are printed.
TEST(Filter, LrpErrorOverRealisations) {
    const FootprintCase fcs[] = {{"iso 0.1", 0.1, 1.0}, {"iso 1", 1.0, 1.0}, {"iso 4", 4.0, 1.0}, {"iso 20", 20.0, 1.0},
                                 {"aniso 0.1", 0.1, 0.1}, {"aniso 1", 1.0, 0.1}, {"aniso 4", 4.0, 0.1}, {"aniso 20", 20.0, 0.1}};
    int lrp_layers = 0;
    for (const Case& c : catalogue()) {   // every LRP output layer of the catalogue (the ones MatchesBruteForce prints)
        const CompiledTexture base = compile(c.texture);
        const double unit = unit_cell(base);
        for (int li : base.output_layers) {
            const CLayer& l = base.layers[static_cast<size_t>(li)];
            if (std::get_if<CSpot>(&l.body)) continue;
            ++lrp_layers;
            const double sd = layer_stddev(l);
            for (const FootprintCase& fc : fcs) {
                const double phi = 0.6;
                const glm::vec2 dpdx(static_cast<float>(fc.size * unit * std::cos(phi)), static_cast<float>(fc.size * unit * std::sin(phi)));
                const glm::vec2 dpdy(static_cast<float>(-fc.ratio * fc.size * unit * std::sin(phi)),
                                     static_cast<float>(fc.ratio * fc.size * unit * std::cos(phi)));
                const Footprint fp = make_footprint(dpdx, dpdy, static_cast<float>(filtering::kSigma));
                std::vector<double> errs;
                double sq_f = 0.0, sq_u = 0.0;
                for (int k = 0; k < 64; ++k) {
                    CompiledTexture tex = base;
                    apply_seed_offset(tex, k);
                    const glm::dvec2 p(37.3 * unit + 3.1 * k, -21.6 * unit + 1.9 * k);
                    glm::dvec2 e0, e1;
                    double s0, s1;
                    footprint_axes(fp, e0, e1, s0, s1);
                    const int n = std::min(std::max(static_cast<int>(std::ceil(24.0 * s0 / finest_feature(tex))) + 1, 9), 101) | 1;
                    double half = 0.0;
                    const double brute = brute_force(tex, li, p, fp, n, half);
                    const double model = eval_layer_filtered(tex, li, split_point(p), fp).value;
                    const double point = eval_layer_raw(tex, li, split_point(p)).value;
                    errs.push_back(std::fabs(model - brute) / sd);
                    sq_f += (model - brute) * (model - brute);
                    sq_u += (point - brute) * (point - brute);
                    ASSERT_TRUE(std::isfinite(errs.back()));
                }
                std::sort(errs.begin(), errs.end());
                std::printf("  %-26s layer %d, %-9s |filtered - brute| / std over 64 realisations: median %.3f, 95th percentile %.3f, "
                            "max %.3f; RMS filtered / unfiltered %.3f\n",
                            c.name.c_str(), li, fc.name, errs[32], errs[60], errs.back(), std::sqrt(sq_f / sq_u));
                EXPECT_LE(std::sqrt(sq_f), 0.25 * std::sqrt(sq_u)) << c.name << ", layer " << li << ", " << fc.name;
            }
        }
    }
    EXPECT_GE(lrp_layers, 2) << "the catalogue lost its LRP layers";
}
