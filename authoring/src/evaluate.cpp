// CPU reference evaluator. Mirrors shaderlib/ line by line: keep the float operations in this order.
#include "lcsn/evaluate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "lcsn/prng.hpp"

namespace lcsn {
namespace {

constexpr float kTwoPi = 6.28318530717958647692f;
constexpr float kHalfPi = 1.57079632679489661923f;

int32_t floor_div(int32_t a, int32_t k) {
    int32_t q = a / k;
    if ((a % k) != 0 && a < 0) --q;
    return q;
}
int32_t floor_mod(int32_t a, int32_t k) {
    int32_t r = a % k;
    return r < 0 ? r + k : r;
}
int32_t wrap_add(int32_t a, int32_t b) {
    return static_cast<int32_t>(static_cast<uint32_t>(a) + static_cast<uint32_t>(b));
}

// Texture point -> lattice point of a layer with `cell_size` texture units per cell.
void to_layer(Point p, int cell_size, glm::ivec2& cell, glm::vec2& local) {
    if (cell_size == 1) {
        cell = p.cell;
        local = p.offset;
        return;
    }
    const float k = static_cast<float>(cell_size);
    for (int a = 0; a < 2; ++a) {
        cell[a] = floor_div(p.cell[a], cell_size);
        local[a] = (static_cast<float>(floor_mod(p.cell[a], cell_size)) + p.offset[a]) / k;
    }
}

// Lattice point of a layer -> texture point.
Point from_layer(glm::ivec2 cell, glm::vec2 local, int cell_size) {
    Point p;
    const float k = static_cast<float>(cell_size);
    for (int a = 0; a < 2; ++a) {
        const float lk = local[a] * k;
        const float whole = std::floor(lk);
        p.cell[a] = static_cast<int32_t>(static_cast<uint32_t>(cell[a]) * static_cast<uint32_t>(cell_size) +
                                         static_cast<uint32_t>(static_cast<int32_t>(whole)));
        p.offset[a] = lk - whole;
    }
    return p;
}

float smoothstep01(float x) {
    x = std::min(std::max(x, 0.f), 1.f);
    return x * x * (3.f - 2.f * x);
}

// Normalised-distance falloff of a profile shape: 1 inside, 0 outside, smooth over [edge0, 1].
float shape_falloff(float t, float edge0) {
    if (edge0 >= 1.f) return t < 1.f ? 1.f : 0.f;
    return 1.f - smoothstep01((t - edge0) / (1.f - edge0));
}

// LRP window along one axis: W(t)^2 + W(t - 1)^2 = 1 on [0, 1], W C1 and zero for |t| >= 1.
float lrp_window(float t, float& dw) {
    const float a = std::min(std::fabs(t), 1.f);
    const float phi = a * a * (3.f - 2.f * a);
    const float dphi = 6.f * a * (1.f - a);
    const float w = std::cos(kHalfPi * phi);
    dw = -std::sin(kHalfPi * phi) * kHalfPi * dphi * (t < 0.f ? -1.f : 1.f);
    return w;
}

// Texture point -> lattice point of a spot layer with an affine lattice: g = M p / N (docs/model.md
// section 1). p = c + o (c integer): t = M c is exact in integers (wrapping), the cell is
// floor_div(t, N) and the local part (floor_mod(t, N) + M o) / N, renormalised into [0, 1).
void to_affine_layer(Point p, const int m[4], int cell_size, glm::ivec2& cell, glm::vec2& local) {
    const int32_t t[2] = {wrap_add(static_cast<int32_t>(static_cast<uint32_t>(m[0]) * static_cast<uint32_t>(p.cell.x)),
                                   static_cast<int32_t>(static_cast<uint32_t>(m[1]) * static_cast<uint32_t>(p.cell.y))),
                          wrap_add(static_cast<int32_t>(static_cast<uint32_t>(m[2]) * static_cast<uint32_t>(p.cell.x)),
                                   static_cast<int32_t>(static_cast<uint32_t>(m[3]) * static_cast<uint32_t>(p.cell.y)))};
    const float mo[2] = {static_cast<float>(m[0]) * p.offset.x + static_cast<float>(m[1]) * p.offset.y,
                         static_cast<float>(m[2]) * p.offset.x + static_cast<float>(m[3]) * p.offset.y};
    const float k = static_cast<float>(cell_size);
    for (int a = 0; a < 2; ++a) {
        cell[a] = floor_div(t[a], cell_size);
        float l = (static_cast<float>(floor_mod(t[a], cell_size)) + mo[a]) / k;
        const float whole = std::floor(l);
        cell[a] = wrap_add(cell[a], static_cast<int32_t>(whole));
        l -= whole;
        local[a] = l < 1.f ? l : 0.f;  // l - floor(l) can round up to 1: the next cell's 0
        if (!(l < 1.f)) cell[a] = wrap_add(cell[a], 1);
    }
}

// Cells x0..x1, y0..y1 of a spot layer whose impulse window [lo, lo + span] comes within (rx, ry)
// of g (docs/model.md section 3, "Cells visited"; for the whole cell floor(g - r) .. floor(g + r)).
void window_cells(const CSpot& spot, glm::vec2 g, float rx, float ry, int& x0, int& x1, int& y0, int& y1) {
    const glm::vec2 lo = spot.window_lo, hi_gap = 1.f - (spot.window_lo + spot.window_span);
    x0 = static_cast<int>(std::floor((g.x - rx) + hi_gap.x));
    x1 = static_cast<int>(std::floor((g.x + rx) - lo.x));
    y0 = static_cast<int>(std::floor((g.y - ry) + hi_gap.y));
    y1 = static_cast<int>(std::floor((g.y + ry) - lo.y));
}

Sample eval_spot(const CompiledTexture& tex, const CSpot& spot, Point p) {
    glm::ivec2 cell;
    glm::vec2 g;
    if (spot.affine)
        to_affine_layer(p, spot.lattice, spot.cell_size, cell, g);
    else
        to_layer(p, spot.cell_size, cell, g);
    const float r = spot.support + kSupportMargin;
    int x0, x1, y0, y1;
    window_cells(spot, g, r, r, x0, x1, y0, y1);
    Sample s;
    for (int dy = y0; dy <= y1; ++dy) {
        for (int dx = x0; dx <= x1; ++dx) {
            const glm::ivec2 c(wrap_add(cell.x, dx), wrap_add(cell.y, dy));
            for_each_impulse(tex, spot, c, [&](const Impulse& imp) {
                const float ddx = g.x - (static_cast<float>(dx) + imp.local.x);
                const float ddy = g.y - (static_cast<float>(dy) + imp.local.y);
                const glm::vec2 q((imp.cos_r * ddx + imp.sin_r * ddy) * imp.inv_scale,
                                  (imp.cos_r * ddy - imp.sin_r * ddx) * imp.inv_scale);
                const Sample ks = eval_kernel(spot, imp.kernel, q);
                s.value += imp.weight * ks.value;
                s.gradient.x += imp.weight * (imp.cos_r * ks.gradient.x - imp.sin_r * ks.gradient.y) * imp.inv_scale;
                s.gradient.y += imp.weight * (imp.sin_r * ks.gradient.x + imp.cos_r * ks.gradient.y) * imp.inv_scale;
            });
        }
    }
    if (spot.affine) {  // d/dp = M^T d/dg / N
        const glm::vec2 gg = s.gradient;
        s.gradient.x = static_cast<float>(spot.lattice[0]) * gg.x + static_cast<float>(spot.lattice[2]) * gg.y;
        s.gradient.y = static_cast<float>(spot.lattice[1]) * gg.x + static_cast<float>(spot.lattice[3]) * gg.y;
    }
    s.gradient /= static_cast<float>(spot.cell_size);
    return s;
}

Sample eval_lrp(const CLrp& lrp, Point p) {
    Sample s;
    for (size_t si = 0; si < lrp.strata.size(); ++si) {
        const CLrpStratum& st = lrp.strata[si];
        // Each stratum has its own stream: strata sharing a cell size must not get locked phases.
        const uint32_t stratum_seed = lrp.seed ^ (static_cast<uint32_t>(si) * 0x9e3779b9u);
        glm::ivec2 cell;
        glm::vec2 g;
        to_layer(p, st.cell_size, cell, g);
        const float k = static_cast<float>(st.cell_size);
        const int bx = g.x < 0.5f ? -1 : 0, by = g.y < 0.5f ? -1 : 0;
        const uint32_t nf = static_cast<uint32_t>(st.freqs.size());
        for (int dy = by; dy <= by + 1; ++dy) {
            for (int dx = bx; dx <= bx + 1; ++dx) {
                const float tx = g.x - (static_cast<float>(dx) + 0.5f);
                const float ty = g.y - (static_cast<float>(dy) + 0.5f);
                float dwx, dwy;
                const float wx = lrp_window(tx, dwx), wy = lrp_window(ty, dwy);
                const float w = wx * wy;
                if (w == 0.f) continue;
                const glm::ivec2 wc = wrap_cell(glm::ivec2(wrap_add(cell.x, dx), wrap_add(cell.y, dy)), st.period);
                uint32_t rng = cell_seed(wc.x, wc.y, stratum_seed);
                const float ox = tx * k, oy = ty * k;  // offset from the cell centre, texture units
                float sum = 0.f, dsx = 0.f, dsy = 0.f;
                for (int j = 0; j < st.cosines; ++j) {
                    const glm::vec3 fr = st.freqs[rand_index(rng_next(rng), nf)];
                    const float phase = kTwoPi * u01(rng_next(rng));
                    const float arg = kTwoPi * (fr.x * ox + fr.y * oy) + phase;
                    const float c = std::cos(arg), sn = std::sin(arg);
                    sum += fr.z * c;
                    dsx -= fr.z * sn * kTwoPi * fr.x;
                    dsy -= fr.z * sn * kTwoPi * fr.y;
                }
                s.value += w * sum;
                s.gradient.x += w * dsx + sum * (dwx * wy) / k;
                s.gradient.y += w * dsy + sum * (wx * dwy) / k;
            }
        }
    }
    return s;
}

// ---- Footprint filtering (docs/model.md section 12) ----

constexpr float kTwoPi2 = 19.7392088021787172f;  // 2 pi^2

// Fade of the mean switch from the bound rho on filtered / unfiltered std: 1 above kFadeStart, 0 at or
// below kFadeEnd, smoothstep between.
float filter_fade(float rho) {
    const float hi = static_cast<float>(filtering::kFadeStart), lo = static_cast<float>(filtering::kFadeEnd);
    if (rho >= hi) return 1.f;
    if (rho <= lo) return 0.f;
    return smoothstep01((rho - lo) / (hi - lo));
}

// Bound rho of a spot layer for a footprint given in the layer's cells (det, lmin in cells^4, cells^2).
float spot_std_ratio(const CSpot& spot, float det_c, float lmin_c) {
    float r2 = 1.f;
    if (det_c > 0.f) r2 = std::min(1.f, spot.filter_campbell / std::sqrt(det_c));
    if (spot.filter_field > 0.f) {
        const float att = spot.filter_field_freq2 > 0.f ? std::exp(-kTwoPi2 * lmin_c * spot.filter_field_freq2) : 1.f;
        const float a = att + spot.filter_floor;
        r2 += spot.filter_field * a * a;
    }
    return std::sqrt(std::min(r2, 1.f));
}

// The footprint of a spot layer with an affine lattice, mapped by M: the layer sees g = M p / N, so
// its footprint in layer cells is M Sigma_f M^T / N^2. Returned scaled by N^2 (as a texture-unit
// footprint of a square lattice), so that every use below divides by N^2 as for square lattices.
}  // namespace

Footprint lattice_footprint(const CSpot& spot, const Footprint& fp) {
    if (!spot.affine || !(fp.lmax > 0.f)) return fp;
    const float a = static_cast<float>(spot.lattice[0]), b = static_cast<float>(spot.lattice[1]);
    const float c = static_cast<float>(spot.lattice[2]), d = static_cast<float>(spot.lattice[3]);
    Footprint f;
    f.xx = a * a * fp.xx + 2.f * a * b * fp.xy + b * b * fp.yy;
    f.xy = a * c * fp.xx + (a * d + b * c) * fp.xy + b * d * fp.yy;
    f.yy = c * c * fp.xx + 2.f * c * d * fp.xy + d * d * fp.yy;
    const float dm = a * d - b * c;
    const float half_diff = 0.5f * (f.xx - f.yy);
    f.lmax = 0.5f * (f.xx + f.yy) + std::sqrt(half_diff * half_diff + f.xy * f.xy);
    f.det = dm * dm * fp.det;
    f.lmin = f.lmax > 0.f ? f.det / f.lmax : 0.f;
    return f;
}

namespace {


// A windowed cosine's spectrum is the window's spread around f, about 1 / cell_size wide: the stratum's
// estimate uses the lowest candidate frequency less that width.
float lrp_stratum_ratio(const CLrpStratum& st, const Footprint& fp) {
    const float f = std::max(std::sqrt(st.min_freq2) - 1.f / static_cast<float>(st.cell_size), 0.f);
    return std::exp(-kTwoPi2 * fp.lmin * f * f);
}

}  // namespace

float filter_reach_scale(const CSpot& spot, const Footprint& fp) {
    const float k2 = static_cast<float>(spot.cell_size) * static_cast<float>(spot.cell_size);
    const float reach_max = static_cast<float>(filtering::kMaxReach);
    const float r2 = spot.m_max * fp.lmax / k2;
    return r2 > reach_max * reach_max ? reach_max * reach_max / r2 : 1.f;
}

namespace {

// One Gaussian convolved with the footprint, whose factor's columns in kernel coordinates are a0, a1:
// N = (I + K)^-1 in the Gaussian's whitened frame (K = H H^T, H = W (a0 a1)), and the amplitude
// scaled by sqrt(det Sigma / det(Sigma + Sigma_f)) = sqrt(1 / det(I + K)).
struct FilteredGaussian {
    float n00, n01, n11, amp;
};

FilteredGaussian filtered_gaussian(const CGaussian& gs, glm::vec2 a0, glm::vec2 a1) {
    const float h0x = gs.w00 * a0.x + gs.w01 * a0.y, h0y = gs.w10 * a0.x + gs.w11 * a0.y;
    const float h1x = gs.w00 * a1.x + gs.w01 * a1.y, h1y = gs.w10 * a1.x + gs.w11 * a1.y;
    const float K00 = h0x * h0x + h1x * h1x, K11 = h0y * h0y + h1y * h1y;
    const float K01 = h0x * h0y + h1x * h1y, cr = h0x * h1y - h0y * h1x;
    const float inv = 1.f / (1.f + K00 + K11 + cr * cr);
    return {(1.f + K11) * inv, -K01 * inv, (1.f + K00) * inv, gs.amp * std::sqrt(inv)};
}

// Per-point cache of filtered_gaussian for layers whose impulses share one rotation and scale
// (range 0: every impulse then sees the footprint as the same a0, a1), filled per kernel on first
// use. The same operations on the same values as per impulse, so the result is bit for bit the same
// (the shaders compute it per impulse); it saves about two thirds of the filtered work per Gaussian.
struct FilteredBankCache {
    std::vector<FilteredGaussian> gaussians;
    std::vector<uint64_t> kernel_stamp;  // == stamp: that kernel's entries hold this point's terms
    uint64_t stamp = 0;
};

// A filtered spot layer's raw value n_f (no fade): every Gaussian of every impulse convolved with the
// footprint (in the Gaussian's whitened frame), the same taper applied to the result.
Sample eval_spot_filtered(const CompiledTexture& tex, const CSpot& spot, Point p, const Footprint& fp) {
    glm::ivec2 cell;
    glm::vec2 g;
    if (spot.affine)  // fp is lattice_footprint's: already mapped by M
        to_affine_layer(p, spot.lattice, spot.cell_size, cell, g);
    else
        to_layer(p, spot.cell_size, cell, g);
    const float k2 = static_cast<float>(spot.cell_size) * static_cast<float>(spot.cell_size);
    // Reach cap: sqrt(m_max lmax) <= kMaxReach cells (the footprint shrinks; documented under-filtering).
    const float kappa = filter_reach_scale(spot, fp);
    const float xx = kappa * fp.xx / k2, xy = kappa * fp.xy / k2, yy = kappa * fp.yy / k2, lmax = kappa * fp.lmax / k2;
    // Footprint factor F (F F^T = Sigma_f, lower triangular): columns c0 = (f00, f10), c1 = (0, f11).
    float f00 = 0.f, f10 = 0.f, f11 = 0.f;
    if (xx > 0.f) {
        f00 = std::sqrt(xx);
        f10 = xy / f00;
        f11 = std::sqrt(std::max(yy - f10 * f10, 0.f));
    }
    // A filtered Gaussian (centre c, covariance s^2 R Sigma R^T + Sigma_f) reaches at most
    // |c| s + sqrt(m_max (sigma_max^2 s^2 + Sigma_f,xx)) along x; no more than the unfiltered support plus
    // sqrt(m_max Sigma_f,xx) either.
    const float ss2 = spot.support_sigma * spot.support_sigma;
    const float rx = std::min(spot.support + std::sqrt(spot.m_max * xx),
                              spot.support_center + std::sqrt(spot.m_max * (ss2 + xx))) + kSupportMargin;
    const float ry = std::min(spot.support + std::sqrt(spot.m_max * yy),
                              spot.support_center + std::sqrt(spot.m_max * (ss2 + yy))) + kSupportMargin;
    const float rf = std::sqrt(spot.m_max * lmax);
    // The same bound taken isotropically caps each kernel's reach below: every filtered Gaussian of an
    // impulse farther than this is past its cut (the shader's rf). Tighter than support + rf where the
    // footprint is small against the kernel.
    const float reach_cap = spot.support_center + std::sqrt(spot.m_max * (ss2 + lmax)) + kSupportMargin;
    const bool shared_frame = spot.rotation.range == 0.f && spot.scale.range == 0.f;
    thread_local FilteredBankCache cache;
    if (shared_frame) {
        cache.gaussians.resize(spot.gaussians.size());
        if (cache.kernel_stamp.size() < spot.kernels.size()) cache.kernel_stamp.resize(spot.kernels.size(), 0);
        ++cache.stamp;
    }
    int x0, x1, y0, y1;
    window_cells(spot, g, rx, ry, x0, x1, y0, y1);
    Sample s;
    for (int dy = y0; dy <= y1; ++dy) {
        for (int dx = x0; dx <= x1; ++dx) {
            const glm::ivec2 c(wrap_add(cell.x, dx), wrap_add(cell.y, dy));
            for_each_impulse(tex, spot, c, [&](const Impulse& imp) {
                const float ddx = g.x - (static_cast<float>(dx) + imp.local.x);
                const float ddy = g.y - (static_cast<float>(dy) + imp.local.y);
                const CKernel& kr = spot.kernels[static_cast<size_t>(imp.kernel)];
                const float reach = std::min(kr.support / imp.inv_scale + rf + kSupportMargin, reach_cap);
                if (ddx * ddx + ddy * ddy >= reach * reach) return;
                const float is = imp.inv_scale;
                const glm::vec2 q((imp.cos_r * ddx + imp.sin_r * ddy) * is, (imp.cos_r * ddy - imp.sin_r * ddx) * is);
                // The footprint's columns in kernel coordinates.
                const glm::vec2 a0((imp.cos_r * f00 + imp.sin_r * f10) * is, (imp.cos_r * f10 - imp.sin_r * f00) * is);
                const glm::vec2 a1((imp.sin_r * f11) * is, (imp.cos_r * f11) * is);
                if (shared_frame && cache.kernel_stamp[static_cast<size_t>(imp.kernel)] != cache.stamp) {
                    for (int i = kr.first; i < kr.first + kr.count; ++i)
                        cache.gaussians[static_cast<size_t>(i)] = filtered_gaussian(spot.gaussians[static_cast<size_t>(i)], a0, a1);
                    cache.kernel_stamp[static_cast<size_t>(imp.kernel)] = cache.stamp;
                }
                glm::vec2 kg(0.f);
                float kv = 0.f;
                for (int i = kr.first; i < kr.first + kr.count; ++i) {
                    const CGaussian& gs = spot.gaussians[static_cast<size_t>(i)];
                    const float ex = q.x - gs.center.x, ey = q.y - gs.center.y;
                    const float u0 = gs.w00 * ex + gs.w01 * ey, u1 = gs.w10 * ex + gs.w11 * ey;
                    const FilteredGaussian t = shared_frame ? cache.gaussians[static_cast<size_t>(i)] : filtered_gaussian(gs, a0, a1);
                    const float v0 = t.n00 * u0 + t.n01 * u1, v1 = t.n01 * u0 + t.n11 * u1;
                    const float m = u0 * v0 + u1 * v1;
                    if (m < spot.m_max) {
                        const float e = std::exp(-0.5f * m);
                        const float amp = t.amp;
                        kv += amp * (e - spot.alpha + spot.beta * m);
                        const float gf = amp * (2.f * spot.beta - e);
                        kg.x += gf * (gs.w00 * v0 + gs.w10 * v1);
                        kg.y += gf * (gs.w01 * v0 + gs.w11 * v1);
                    }
                }
                s.value += imp.weight * kv;
                s.gradient.x += imp.weight * (imp.cos_r * kg.x - imp.sin_r * kg.y) * is;
                s.gradient.y += imp.weight * (imp.sin_r * kg.x + imp.cos_r * kg.y) * is;
            });
        }
    }
    if (spot.affine) {  // d/dp = M^T d/dg / N
        const glm::vec2 gg = s.gradient;
        s.gradient.x = static_cast<float>(spot.lattice[0]) * gg.x + static_cast<float>(spot.lattice[2]) * gg.y;
        s.gradient.y = static_cast<float>(spot.lattice[1]) * gg.x + static_cast<float>(spot.lattice[3]) * gg.y;
    }
    s.gradient /= static_cast<float>(spot.cell_size);
    return s;
}

// LRP window along one axis with its first and second derivatives (for the filtered layer).
float lrp_window2(float t, float& dw, float& d2w) {
    const float a = std::min(std::fabs(t), 1.f);
    const float phi = a * a * (3.f - 2.f * a);
    const float dphi = 6.f * a * (1.f - a);
    const float d2phi = a < 1.f ? 6.f - 12.f * a : 0.f;
    const float c = std::cos(kHalfPi * phi), sn = std::sin(kHalfPi * phi);
    dw = -sn * kHalfPi * dphi * (t < 0.f ? -1.f : 1.f);
    d2w = -c * (kHalfPi * dphi) * (kHalfPi * dphi) - sn * kHalfPi * d2phi;
    return c;
}

// A filtered LRP layer (faded per stratum): each windowed cosine W(x) A cos(theta(x)) becomes, to first
// order in the window's variation over the footprint,
//   a A [W cos(theta) - (grad W . v) sin(theta)],   a = exp(-2 pi^2 f^T Sigma_f f),  v = 2 pi Sigma_f f.
Sample eval_lrp_filtered(const CLrp& lrp, Point p, const Footprint& fp) {
    Sample s;
    for (size_t si = 0; si < lrp.strata.size(); ++si) {
        const CLrpStratum& st = lrp.strata[si];
        const float t = filter_fade(lrp_stratum_ratio(st, fp));
        if (t == 0.f) continue;
        const uint32_t stratum_seed = lrp.seed ^ (static_cast<uint32_t>(si) * 0x9e3779b9u);
        glm::ivec2 cell;
        glm::vec2 g;
        to_layer(p, st.cell_size, cell, g);
        const float k = static_cast<float>(st.cell_size);
        const int bx = g.x < 0.5f ? -1 : 0, by = g.y < 0.5f ? -1 : 0;
        const uint32_t nf = static_cast<uint32_t>(st.freqs.size());
        for (int dy = by; dy <= by + 1; ++dy) {
            for (int dx = bx; dx <= bx + 1; ++dx) {
                const float tx = g.x - (static_cast<float>(dx) + 0.5f);
                const float ty = g.y - (static_cast<float>(dy) + 0.5f);
                float dwx, dwy, d2wx, d2wy;
                const float wx = lrp_window2(tx, dwx, d2wx), wy = lrp_window2(ty, dwy, d2wy);
                const float w = wx * wy;
                if (w == 0.f) continue;
                // grad W and its Hessian, per texture unit.
                const float gwx = dwx * wy / k, gwy = wx * dwy / k;
                const float hxx = d2wx * wy / (k * k), hxy = dwx * dwy / (k * k), hyy = wx * d2wy / (k * k);
                const glm::ivec2 wc = wrap_cell(glm::ivec2(wrap_add(cell.x, dx), wrap_add(cell.y, dy)), st.period);
                uint32_t rng = cell_seed(wc.x, wc.y, stratum_seed);
                const float ox = tx * k, oy = ty * k;
                for (int j = 0; j < st.cosines; ++j) {
                    const glm::vec3 fr = st.freqs[rand_index(rng_next(rng), nf)];
                    const float phase = kTwoPi * u01(rng_next(rng));
                    const float vx = kTwoPi * (fp.xx * fr.x + fp.xy * fr.y), vy = kTwoPi * (fp.xy * fr.x + fp.yy * fr.y);
                    const float q = (fr.x * vx + fr.y * vy) / kTwoPi;  // f^T Sigma_f f
                    const float b = fr.z * t * std::exp(-kTwoPi2 * q);
                    const float arg = kTwoPi * (fr.x * ox + fr.y * oy) + phase;
                    const float c = std::cos(arg), sn = std::sin(arg);
                    const float gv = gwx * vx + gwy * vy;  // grad W . v
                    s.value += b * (w * c - gv * sn);
                    // d/dx of b [W cos - (grad W . v) sin]
                    const float kx = kTwoPi * fr.x, ky = kTwoPi * fr.y;
                    s.gradient.x += b * (gwx * c - w * sn * kx - (hxx * vx + hxy * vy) * sn - gv * c * kx);
                    s.gradient.y += b * (gwy * c - w * sn * ky - (hxy * vx + hyy * vy) * sn - gv * c * ky);
                }
            }
        }
    }
    return s;
}

}  // namespace

Footprint make_footprint(glm::vec2 dpdx, glm::vec2 dpdy, float sigma, bool* finite) {
    Footprint f;
    const bool ok = std::isfinite(dpdx.x) && std::isfinite(dpdx.y) && std::isfinite(dpdy.x) && std::isfinite(dpdy.y) &&
                    std::isfinite(sigma);
    if (finite) *finite = ok;
    if (!ok) return f;
    const float s2 = sigma * sigma;
    f.xx = s2 * (dpdx.x * dpdx.x + dpdy.x * dpdy.x);
    f.xy = s2 * (dpdx.x * dpdx.y + dpdy.x * dpdy.y);
    f.yy = s2 * (dpdx.y * dpdx.y + dpdy.y * dpdy.y);
    const float cross = s2 * (dpdx.x * dpdy.y - dpdx.y * dpdy.x);  // det = cross^2, without cancellation
    const float half_diff = 0.5f * (f.xx - f.yy);
    f.lmax = 0.5f * (f.xx + f.yy) + std::sqrt(half_diff * half_diff + f.xy * f.xy);
    if (!(f.lmax > 0.f)) return Footprint{};
    f.lmin = cross * cross / f.lmax;
    const float a2 = static_cast<float>(filtering::kMaxAnisotropy * filtering::kMaxAnisotropy);
    const float floor = f.lmax / a2;
    if (f.lmin < floor) {  // widen the minor axis: add (floor - lmin) I
        const float d = floor - f.lmin;
        f.xx += d;
        f.yy += d;
        f.lmax += d;
        f.lmin = floor;
    }
    f.det = f.lmax * f.lmin;
    return f;
}

double filter_std_ratio(const CompiledTexture& tex, int index, const Footprint& fp) {
    const CLayer& layer = tex.layers[static_cast<size_t>(index)];
    if (const auto* sp = std::get_if<CSpot>(&layer.body)) {
        const float k2 = static_cast<float>(sp->cell_size) * static_cast<float>(sp->cell_size);
        const Footprint lf = lattice_footprint(*sp, fp);
        return spot_std_ratio(*sp, lf.det / (k2 * k2), lf.lmin / k2);
    }
    float r = 0.f;
    for (const CLrpStratum& st : std::get<CLrp>(layer.body).strata) r = std::max(r, lrp_stratum_ratio(st, fp));
    return r;
}

double filter_switch_rms(const CompiledTexture& tex, int index, const Footprint& fp) {
    const CLayer& layer = tex.layers[static_cast<size_t>(index)];
    if (const auto* sp = std::get_if<CSpot>(&layer.body)) {
        const double rho = filter_std_ratio(tex, index, fp);
        return (1.0 - filter_fade(static_cast<float>(rho))) * rho * sp->stddev;
    }
    double v = 0.0;
    for (const CLrpStratum& st : std::get<CLrp>(layer.body).strata) {
        double a2 = 0.0;
        for (const glm::vec3& f : st.freqs) a2 = std::max(a2, double(f.z) * f.z);
        const double rho = lrp_stratum_ratio(st, fp);
        const double e = (1.0 - filter_fade(static_cast<float>(rho))) * rho;
        v += e * e * st.cosines * a2 / 2.0;
    }
    return std::sqrt(v);
}

Sample eval_layer_filtered(const CompiledTexture& tex, int index, Point p, const Footprint& fp) {
    const CLayer& layer = tex.layers[static_cast<size_t>(index)];
    if (const auto* sp = std::get_if<CSpot>(&layer.body)) {
        const float k2 = static_cast<float>(sp->cell_size) * static_cast<float>(sp->cell_size);
        const Footprint lf = lattice_footprint(*sp, fp);
        const float t = filter_fade(spot_std_ratio(*sp, lf.det / (k2 * k2), lf.lmin / k2));
        const float mean = static_cast<float>(sp->mean);
        Sample s;
        s.value = mean;
        if (t == 0.f) return s;  // the mean switch: nothing to evaluate
        const Sample f = eval_spot_filtered(tex, *sp, p, lf);
        s.value = mean + t * (f.value - mean);
        s.gradient = t * f.gradient;
        return s;
    }
    return eval_lrp_filtered(std::get<CLrp>(layer.body), p, fp);  // LRP: mean 0, faded per stratum
}

Sample evaluate_filtered(const CompiledTexture& tex, Point p, glm::vec2 dpdx, glm::vec2 dpdy, float sigma) {
    bool finite = true;
    const Footprint fp = make_footprint(dpdx, dpdy, sigma, &finite);
    if (!finite) return evaluate(tex, p);  // documented fallback: the unfiltered value
    float n = 0.f;
    glm::vec2 grad(0.f);
    for (int index : tex.output_layers) {
        const CLayer& layer = tex.layers[static_cast<size_t>(index)];
        const Sample raw = eval_layer_filtered(tex, index, p, fp);
        const double mean = layer_mean(layer), stddev = layer_stddev(layer);
        const float w = static_cast<float>(layer.weight / stddev);
        n += w * (raw.value - static_cast<float>(mean));
        grad += w * raw.gradient;
    }
    return map_output(tex, n, grad);
}

Point split_point(glm::dvec2 p) {
    Point r;
    for (int a = 0; a < 2; ++a) {
        const double f = std::floor(p[a]);
        r.cell[a] = static_cast<int32_t>(f);
        r.offset[a] = static_cast<float>(p[a] - f);
        if (r.offset[a] >= 1.f) {  // p just below an integer rounds up in float
            r.offset[a] = 0.f;
            r.cell[a] = wrap_add(r.cell[a], 1);
        }
    }
    return r;
}

uint32_t cell_seed_of(const CSpot& spot, glm::ivec2 cell) {
    const glm::ivec2 wc = wrap_cell(cell, spot.period);
    return cell_seed(wc.x, wc.y, spot.seed);
}

glm::ivec2 wrap_cell(glm::ivec2 cell, glm::ivec2 period) {
    if (period.x > 0) cell.x = floor_mod(cell.x, period.x);
    if (period.y > 0) cell.y = floor_mod(cell.y, period.y);
    return cell;
}

int impulse_count(const CSpot& spot, uint32_t& rng) {
    if (spot.distribution == static_cast<int>(DistributionType::Jittered)) return spot.subdivisions * spot.subdivisions;
    const uint32_t word = rng_next(rng);
    // Binary search: number of table entries <= word (the table is non-decreasing).
    const auto it = std::upper_bound(spot.poisson_table.begin(), spot.poisson_table.end(), word);
    return spot.poisson_lo + static_cast<int>(it - spot.poisson_table.begin());
}

Impulse make_impulse(const CompiledTexture& tex, const CSpot& spot, glm::ivec2 cell, int k,
                     uint32_t& rng) {
    // Always exactly 7 draws, in this order, whatever the configuration.
    const uint32_t w_x = rng_next(rng), w_y = rng_next(rng), w_weight = rng_next(rng), w_keep = rng_next(rng),
                   w_kernel = rng_next(rng), w_rot = rng_next(rng), w_scale = rng_next(rng);
    Impulse imp;
    if (spot.distribution == static_cast<int>(DistributionType::Jittered)) {
        const int s = spot.subdivisions;
        const float fs = static_cast<float>(s);
        imp.local.x = (static_cast<float>(k % s) + 0.5f + spot.jitter * (u01(w_x) - 0.5f)) / fs;
        imp.local.y = (static_cast<float>(k / s) + 0.5f + spot.jitter * (u01(w_y) - 0.5f)) / fs;
    } else {  // uniform in the impulse window (the whole cell: lo 0, span 1, exactly u)
        imp.local = glm::vec2(spot.window_lo.x + spot.window_span.x * u01(w_x),
                              spot.window_lo.y + spot.window_span.y * u01(w_y));
    }
    switch (static_cast<WeightMode>(spot.weights)) {
        case WeightMode::SignedUniform: imp.weight = 2.f * u01(w_weight) - 1.f; break;
        case WeightMode::SignedBinary: imp.weight = (w_weight >> 31u) != 0u ? 1.f : -1.f; break;
        case WeightMode::AbsoluteUniform: imp.weight = u01(w_weight); break;
        case WeightMode::Constant: imp.weight = 1.f; break;
    }
    if (spot.density.type != CDensity::None) {
        const float d = eval_density(tex, spot.density, spot.cell_size, cell, imp.local);
        if (!(u01(w_keep) < d)) imp.weight = 0.f;
    }
    const int nk = static_cast<int>(spot.kernels.size());
    switch (static_cast<KernelSelectMode>(spot.select_mode)) {
        case KernelSelectMode::Cell:
            imp.kernel = floor_mod(cell.x, spot.grid.x) + spot.grid.x * floor_mod(cell.y, spot.grid.y);
            break;
        case KernelSelectMode::Random: imp.kernel = static_cast<int>(rand_index(w_kernel, static_cast<uint32_t>(nk))); break;
        case KernelSelectMode::Density: {
            const float d = eval_density(tex, spot.select_density, spot.cell_size, cell, imp.local);
            imp.kernel = u01(w_kernel) < d ? 0 : 1;
            break;
        }
    }
    const auto param = [&](const CParam& prm, uint32_t word) {
        if (prm.range == 0.f) return prm.min;
        const float t = prm.layer < 0 ? u01(word)
                                      : eval_density_layer(tex, prm.layer, from_layer(cell, imp.local, spot.cell_size));
        return prm.min + prm.range * t;
    };
    const float theta = param(spot.rotation, w_rot);
    imp.cos_r = std::cos(theta);
    imp.sin_r = std::sin(theta);
    imp.inv_scale = 1.f / param(spot.scale, w_scale);
    return imp;
}

Sample eval_kernel(const CSpot& spot, int kernel, glm::vec2 q) {
    Sample s;
    const CKernel& kr = spot.kernels[static_cast<size_t>(kernel)];
    for (int i = kr.first; i < kr.first + kr.count; ++i) {
        const CGaussian& gs = spot.gaussians[static_cast<size_t>(i)];
        const float ex = q.x - gs.center.x, ey = q.y - gs.center.y;
        const float px = gs.pxx * ex + gs.pxy * ey, py = gs.pxy * ex + gs.pyy * ey;
        const float m = ex * px + ey * py;
        if (m < spot.m_max) {
            const float e = std::exp(-0.5f * m);
            s.value += gs.amp * (e - spot.alpha + spot.beta * m);
            const float gf = gs.amp * (2.f * spot.beta - e);
            s.gradient.x += gf * px;
            s.gradient.y += gf * py;
        }
    }
    return s;
}

float eval_density(const CompiledTexture& tex, const CDensity& density, int cell_size, glm::ivec2 cell,
                   glm::vec2 local) {
    switch (density.type) {
        case CDensity::None: return 1.f;
        case CDensity::Constant: return density.value;
        case CDensity::Layer: return eval_density_layer(tex, density.layer, from_layer(cell, local, cell_size));
        default: break;
    }
    const glm::vec2 per(static_cast<float>(density.period.x), static_cast<float>(density.period.y));
    const glm::vec2 pp(static_cast<float>(floor_mod(cell.x, density.period.x)) + local.x,
                       static_cast<float>(floor_mod(cell.y, density.period.y)) + local.y);
    if (density.type == CDensity::Profile) {
        float d = density.base;
        for (const CShape& sh : density.shapes) {
            float dx = pp.x - sh.center.x, dy = pp.y - sh.center.y;
            dx -= per.x * std::floor(dx / per.x + 0.5f);  // nearest periodic image
            dy -= per.y * std::floor(dy / per.y + 0.5f);
            const float rx = sh.cos_r * dx + sh.sin_r * dy, ry = sh.cos_r * dy - sh.sin_r * dx;
            float t;
            if (sh.kind == static_cast<int>(ShapeKind::Ellipse)) {
                t = std::sqrt(rx * sh.inv_size.x * rx * sh.inv_size.x + ry * sh.inv_size.y * ry * sh.inv_size.y);
            } else if (sh.kind == static_cast<int>(ShapeKind::Box)) {
                t = std::max(std::fabs(rx) * sh.inv_size.x, std::fabs(ry) * sh.inv_size.y);
            } else {
                t = std::fabs(ry) * sh.inv_size.x;
            }
            d += sh.amplitude * shape_falloff(t, sh.edge0);
        }
        return std::min(std::max(d, 0.f), 1.f);
    }
    // Image: bilinear, periodic, texel centres at (i + 0.5) / size of the period.
    const float u = pp.x / per.x * static_cast<float>(density.size.x) - 0.5f;
    const float v = pp.y / per.y * static_cast<float>(density.size.y) - 0.5f;
    const float fu = std::floor(u), fv = std::floor(v);
    const float au = u - fu, av = v - fv;
    const int w = density.size.x, h = density.size.y;
    const int i0 = floor_mod(static_cast<int>(fu), w), j0 = floor_mod(static_cast<int>(fv), h);
    const int i1 = (i0 + 1) % w, j1 = (j0 + 1) % h;
    const auto t = [&](int i, int j) { return density.texels[static_cast<size_t>(j * w + i)]; };
    const float top = t(i0, j0) + au * (t(i1, j0) - t(i0, j0));
    const float bot = t(i0, j1) + au * (t(i1, j1) - t(i0, j1));
    return top + av * (bot - top);
}

float eval_density_layer(const CompiledTexture& tex, int index, Point p) {
    const CLayer& layer = tex.layers[static_cast<size_t>(index)];
    const Sample raw = eval_layer_raw(tex, index, p);
    const double mean = layer_mean(layer), stddev = layer_stddev(layer);
    const float n = (raw.value - static_cast<float>(mean)) / static_cast<float>(stddev);
    const float d = static_cast<float>(layer.density_map.mid) + static_cast<float>(layer.density_map.amplitude) * n;
    return std::min(std::max(d, 0.f), 1.f);
}

Sample eval_layer_raw(const CompiledTexture& tex, int index, Point p) {
    const CLayer& layer = tex.layers[static_cast<size_t>(index)];
    if (const auto* sp = std::get_if<CSpot>(&layer.body)) return eval_spot(tex, *sp, p);
    return eval_lrp(std::get<CLrp>(layer.body), p);
}

Sample evaluate(const CompiledTexture& tex, Point p) {
    float n = 0.f;
    glm::vec2 grad(0.f);
    for (int index : tex.output_layers) {
        const CLayer& layer = tex.layers[static_cast<size_t>(index)];
        const Sample raw = eval_layer_raw(tex, index, p);
        const double mean = layer_mean(layer), stddev = layer_stddev(layer);
        const float w = static_cast<float>(layer.weight / stddev);  // Eq. 4 energy normalisation
        n += w * (raw.value - static_cast<float>(mean));
        grad += w * raw.gradient;
    }
    return map_output(tex, n, grad);
}

}  // namespace lcsn
