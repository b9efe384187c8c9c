// By-example fitting: lattice analysis (see lattice.hpp).
#include "lcsn/fit/lattice.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <opencv2/core.hpp>

#include "fit_cv.hpp"
#include "lcsn/fit/spectrum.hpp"

namespace lcsn::fit {

namespace {

double cross(glm::dvec2 a, glm::dvec2 b) { return a.x * b.y - a.y * b.x; }

// Normalised circular autocorrelation of the periodic component, mean removed, 1 at lag 0; indexed by
// lag with wrap-around (ac.wrapped(dx, dy)).
Plane autocorrelation_lags(const Plane& p) {
    Plane per = periodic_smooth(p).periodic;
    const double m = mean(per);
    for (float& v : per.v) v = static_cast<float>(v - m);
    cv::Mat f = detail::dft_of(per);
    for (int y = 0; y < f.rows; ++y) {
        cv::Vec2d* row = f.ptr<cv::Vec2d>(y);
        for (int x = 0; x < f.cols; ++x) row[x] = cv::Vec2d(row[x][0] * row[x][0] + row[x][1] * row[x][1], 0.0);
    }
    Plane ac = detail::idft_real(f);
    const double a0 = ac.v[0];
    for (float& v : ac.v) v = a0 > 0.0 ? static_cast<float>(v / a0) : 0.f;
    return ac;
}

struct Window {
    int hx, hy;  // lags |dx| <= hx, |dy| <= hy
    bool inside(double x, double y) const { return std::fabs(x) <= hx && std::fabs(y) <= hy; }
};

double bilinear(const Plane& ac, double x, double y) {
    const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
    const double fx = x - x0, fy = y - y0;
    return (1 - fx) * (1 - fy) * ac.wrapped(x0, y0) + fx * (1 - fy) * ac.wrapped(x0 + 1, y0) +
           (1 - fx) * fy * ac.wrapped(x0, y0 + 1) + fx * fy * ac.wrapped(x0 + 1, y0 + 1);
}

bool local_max(const Plane& ac, int x, int y) {
    const float v = ac.wrapped(x, y);
    for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
            if (!dx && !dy) continue;
            const float u = ac.wrapped(x + dx, y + dy);
            // Strictly above the earlier neighbours, at least the later ones: one maximum per plateau.
            if (dy < 0 || (dy == 0 && dx < 0) ? !(v > u) : !(v >= u)) return false;
        }
    return true;
}

// Sub-pixel peak: a parabola through the three samples along each axis.
glm::dvec2 subpixel(const Plane& ac, int x, int y) {
    const auto offset = [](double l, double c, double r) {
        const double d = l - 2.0 * c + r;
        return d < 0.0 ? std::clamp(0.5 * (l - r) / d, -0.5, 0.5) : 0.0;
    };
    return {x + offset(ac.wrapped(x - 1, y), ac.wrapped(x, y), ac.wrapped(x + 1, y)),
            y + offset(ac.wrapped(x, y - 1), ac.wrapped(x, y), ac.wrapped(x, y + 1))};
}

// The lowest autocorrelation on the segment from lag 0 to `lag` (excluding the two ends' neighbourhoods).
double dip(const Plane& ac, glm::dvec2 lag) {
    const double len = glm::length(lag);
    const int n = std::max(4, static_cast<int>(std::ceil(2.0 * len)));
    double lo = 1e30;
    for (int i = 1; i < n; ++i) {
        const double t = double(i) / n;
        lo = std::min(lo, bilinear(ac, t * lag.x, t * lag.y));
    }
    return lo;
}

struct Peak {
    glm::dvec2 lag;
    double value;
};

}  // namespace

void reduce_basis(glm::dvec2& a, glm::dvec2& b) {
    if (glm::dot(a, a) > glm::dot(b, b)) std::swap(a, b);
    for (int it = 0; it < 64; ++it) {
        const double mu = std::round(glm::dot(a, b) / glm::dot(a, a));
        if (mu == 0.0) break;
        b -= mu * a;
        if (glm::dot(b, b) < glm::dot(a, a)) std::swap(a, b);
    }
    if (a.x < 0.0 || (a.x == 0.0 && a.y < 0.0)) a = -a;
    if (cross(a, b) < 0.0) b = -b;
}

Lattice detect_lattice(const Plane& example) {
    const int W = example.width, H = example.height;
    if (W < 16 || H < 16)
        throw std::invalid_argument("detect_lattice: the image is " + std::to_string(W) + "x" + std::to_string(H) +
                                    "; expected at least 16x16 pixels");
    Lattice out;
    const Plane ac = autocorrelation_lags(example);
    const Window win{W / 2 - 2, H / 2 - 2};

    // 1. Candidates over one half-plane.
    std::vector<Peak> cand;
    for (int y = 0; y <= win.hy; ++y)
        for (int x = -win.hx; x <= win.hx; ++x) {
            if (y == 0 && x <= 0) continue;
            const double v = ac.wrapped(x, y);
            if (v < kLatticeMinPeak || std::hypot(x, y) < kLatticeMinPeriod || !local_max(ac, x, y)) continue;
            const glm::dvec2 lag = subpixel(ac, x, y);
            if (v - dip(ac, lag) < kLatticeMinProminence) continue;
            cand.push_back({lag, v});
        }
    if (cand.empty()) {
        out.reason = "no prominent autocorrelation peak (no lattice)";
        return out;
    }
    // 2. The basis: the shortest strong peak, then the shortest strong one in another direction.
    double vmax = 0.0;
    for (const Peak& p : cand) vmax = std::max(vmax, p.value);
    std::vector<Peak> strong;
    for (const Peak& p : cand)
        if (p.value >= 0.5 * vmax) strong.push_back(p);
    std::sort(strong.begin(), strong.end(), [](const Peak& p, const Peak& q) {
        const double lp = glm::dot(p.lag, p.lag), lq = glm::dot(q.lag, q.lag);
        return lp != lq ? lp < lq : (p.lag.y != q.lag.y ? p.lag.y < q.lag.y : p.lag.x < q.lag.x);
    });
    // Among the pairs of strong candidates in different directions, the one spanning the smallest cell
    // (ties: the shorter pair) whose reduced vectors are both peaks along their own direction (see
    // dips_halfway below). A spurious candidate on a ridge (a running bond's row shift: the horizontal
    // mortar lines align at any horizontal offset) spans a smaller cell that fails that test.
    const auto dips_halfway = [&](glm::dvec2 v) {
        return bilinear(ac, v.x, v.y) - bilinear(ac, 0.5 * v.x, 0.5 * v.y) >= kLatticeMinProminence;
    };
    glm::dvec2 a = strong[0].lag, b{0.0, 0.0};
    bool have_b = false, have_pair = false;
    const double sin_min = std::sin(12.0 * 3.14159265358979323846 / 180.0);
    const size_t ns = std::min<size_t>(strong.size(), 24);
    double best_area = 1e30, best_len = 1e30;
    for (size_t i = 0; i < ns; ++i)
        for (size_t k = i + 1; k < ns; ++k) {
            const glm::dvec2 p = strong[i].lag, q = strong[k].lag;
            const double area = std::fabs(cross(p, q));
            if (area < sin_min * glm::length(p) * glm::length(q)) continue;
            have_b = true;
            glm::dvec2 ra = p, rb = q;
            reduce_basis(ra, rb);
            if (!win.inside(ra.x, ra.y) || !win.inside(rb.x, rb.y)) continue;
            if (!dips_halfway(ra) || !dips_halfway(rb)) continue;
            const double len = glm::length(ra) + glm::length(rb);
            if (area < best_area * (1.0 - 1e-6) || (area <= best_area * (1.0 + 1e-6) && len < best_len)) {
                best_area = area;
                best_len = len;
                a = ra;
                b = rb;
                have_pair = true;
            }
        }
    if (!have_b) {
        out.reason = "one period only (stripes), no second period vector";
        out.a = a;
        return out;
    }
    if (!have_pair) {  // as before: the shortest strong candidate and the shortest one in another direction
        for (size_t i = 1; i < strong.size(); ++i)
            if (std::fabs(cross(a, strong[i].lag)) >= sin_min * glm::length(a) * glm::length(strong[i].lag)) {
                b = strong[i].lag;
                break;
            }
        reduce_basis(a, b);
    }

    // 3. Refinement by least squares over the lattice points found.
    const double reach = 0.25 * std::min(glm::length(a), glm::length(b));
    // The lags up to a quarter of the image (at least two periods): the longer ones mix more of the
    // circular wrap-around.
    const double lmax = std::max(glm::length(a), glm::length(b));
    const Window inner{std::min(win.hx, std::max(W / 4, static_cast<int>(std::ceil(2.0 * lmax)))),
                       std::min(win.hy, std::max(H / 4, static_cast<int>(std::ceil(2.0 * lmax))))};
    double sii = 0, sij = 0, sjj = 0, strength = 0;
    glm::dvec2 sip{0, 0}, sjp{0, 0};
    int n = 0;
    for (int j = -4; j <= 4; ++j)
        for (int i = -4; i <= 4; ++i) {
            if (!i && !j) continue;
            const glm::dvec2 k = double(i) * a + double(j) * b;
            if (!inner.inside(k.x, k.y)) continue;
            int bx = 0, by = 0;
            double bv = -1e30;
            const int r = std::max(1, static_cast<int>(std::floor(reach)));
            for (int dy = -r; dy <= r; ++dy)
                for (int dx = -r; dx <= r; ++dx) {
                    const int x = static_cast<int>(std::lround(k.x)) + dx, y = static_cast<int>(std::lround(k.y)) + dy;
                    if (!win.inside(x, y) || std::hypot(x - k.x, y - k.y) > reach + 0.5) continue;
                    const double v = ac.wrapped(x, y);
                    if (v > bv) {
                        bv = v;
                        bx = x;
                        by = y;
                    }
                }
            if (bv < 0.5 * kLatticeMinPeak) continue;
            // Weighted by the peak's value squared: the far lags, which the circular autocorrelation mixes
            // with the wrap-around of a lattice incommensurate with the image, count less.
            const glm::dvec2 p = subpixel(ac, bx, by);
            const double wt = bv * bv;
            sii += wt * i * i;
            sij += wt * i * j;
            sjj += wt * j * j;
            sip += wt * double(i) * p;
            sjp += wt * double(j) * p;
            strength += bv;
            ++n;
        }
    const double det = sii * sjj - sij * sij;
    if (n >= 4 && det > 0.0) {
        a = (sjj * sip - sij * sjp) / det;
        b = (sii * sjp - sij * sip) / det;
        reduce_basis(a, b);
    }
    // A lattice peak is a peak along its own direction too: the autocorrelation at half a period vector
    // lies clearly below the one at the vector (stripes: the second vector runs along a ridge, no dip).
    const bool ok_a = dips_halfway(a), ok_b = dips_halfway(b);
    if (!ok_a || !ok_b) {
        out.reason = ok_a || ok_b ? "one period only (stripes), no second period vector"
                                  : "no prominent autocorrelation peak (no lattice)";
        out.a = ok_a ? a : b;
        return out;
    }
    out.found = true;
    out.a = a;
    out.b = b;
    out.points = n;
    out.strength = n ? strength / n : 0.0;
    out.reason = "lattice";
    return out;
}

}  // namespace lcsn::fit
