// The kernel in closed form and in the frequency domain (see kernel_fourier.hpp for the formulas).
#include "kernel_fourier.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "lcsn/moments.hpp"

namespace lcsn::fourier {
namespace {

constexpr double kTailAmplitude = 1e-3;    // |Ghat| beyond t_cut, relative to Ghat(0)
constexpr int kRadialTable = 1024;         // Ghat entries on [0, t_cut]
constexpr int kRadialNodes = 64;           // Gauss-Legendre nodes in r
constexpr int kRefine = 16;

// Bessel J0 (rational approximations of Hart, as in Numerical Recipes; absolute error < 1e-8).
double bessel_j0(double x) {
    const double ax = std::fabs(x);
    if (ax < 8.0) {
        const double y = x * x;
        const double p = 57568490574.0 +
                         y * (-13362590354.0 + y * (651619640.7 + y * (-11214424.18 + y * (77392.33017 + y * (-184.9052456)))));
        const double q = 57568490411.0 +
                         y * (1029532985.0 + y * (9494680.718 + y * (59272.64853 + y * (267.8532712 + y * 1.0))));
        return p / q;
    }
    const double z = 8.0 / ax, y = z * z, xx = ax - 0.785398164;
    const double p = 1.0 + y * (-0.1098628627e-2 + y * (0.2734510407e-4 + y * (-0.2073370639e-5 + y * 0.2093887211e-6)));
    const double q = -0.1562499995e-1 +
                     y * (0.1430488765e-3 + y * (-0.6911147651e-5 + y * (0.7621095161e-6 - y * 0.934935152e-7)));
    return std::sqrt(0.636619772 / ax) * (std::cos(xx) * p - z * std::sin(xx) * q);
}

// Closed-form int k^2 with the cross terms of the untapered Gaussians (error O(cutoff) per
// overlapping pair): the fallback when the lattice sum would be too expensive.
double kernel_integral_sq_closed(const CSpot& spot, int kernel);

}  // namespace

void gauss_legendre01(int n, std::vector<double>& x, std::vector<double>& w) {
    x.assign(static_cast<size_t>(n), 0.0);
    w.assign(static_cast<size_t>(n), 0.0);
    for (int i = 0; i < n; ++i) {
        double z = std::cos(kPi * (i + 0.75) / (n + 0.5)), dp = 1.0;
        for (int it = 0; it < 100; ++it) {
            double p1 = 1.0, p2 = 0.0;
            for (int j = 0; j < n; ++j) {
                const double p3 = p2;
                p2 = p1;
                p1 = ((2.0 * j + 1.0) * z * p2 - j * p3) / (j + 1.0);
            }
            dp = n * (z * p1 - p2) / (z * z - 1.0);
            const double z1 = z;
            z = z1 - p1 / dp;
            if (std::fabs(z - z1) < 1e-15) break;
        }
        x[static_cast<size_t>(i)] = 0.5 * (1.0 - z);
        w[static_cast<size_t>(i)] = 1.0 / ((1.0 - z * z) * dp * dp);  // 2 / (...) on [-1, 1], halved
    }
}

void taper_integrals(double M, double alpha, double beta, double& h, double& h2) {
    const double eM2 = std::exp(-0.5 * M);
    h = 2.0 * (1.0 - eM2) - alpha * M + 0.5 * beta * M * M;
    const double i_e = 1.0 - std::exp(-M);
    const double i_a = 2.0 * (1.0 - eM2);
    const double i_b = 4.0 - eM2 * (2.0 * M + 4.0);
    const double i_lin = alpha * i_a - beta * i_b;  // integral of (alpha - beta m) e^{-m/2}
    const double i_sq = alpha * alpha * M - alpha * beta * M * M + beta * beta * M * M * M / 3.0;
    h2 = i_e - 2.0 * i_lin + i_sq;
}

const RadialFT& radial_ft(const CSpot& sp) {
    thread_local RadialFT cache;
    if (cache.m_max == sp.m_max && cache.alpha == sp.alpha && cache.beta == sp.beta) return cache;
    const double M = sp.m_max, alpha = sp.alpha, beta = sp.beta, R = std::sqrt(M);
    std::vector<double> xs, ws;
    gauss_legendre01(kRadialNodes, xs, ws);
    std::vector<double> rr(xs.size()), wg(xs.size());
    for (size_t q = 0; q < xs.size(); ++q) {
        const double r = R * xs[q];
        rr[q] = r;
        wg[q] = kTwoPi * R * ws[q] * (std::exp(-0.5 * r * r) - alpha + beta * r * r) * r;
    }
    const auto ghat = [&](double t) {
        const double k = kTwoPi * std::sqrt(t);
        double s = 0.0;
        for (size_t q = 0; q < rr.size(); ++q) s += wg[q] * bessel_j0(k * rr[q]);
        return s;
    };
    // Pass 1: t_cut = where |Ghat| stays below kTailAmplitude x Ghat(0) up to t = 2 (coarse grid).
    // (An amplitude bound, not an energy bound: the cross terms of two Gaussians are linear in
    // each one's tail.)
    constexpr int kCoarse = 256;
    constexpr double kTMax = 2.0;
    const double g0 = std::fabs(ghat(0.0));
    int ic = kCoarse;
    while (ic > 1 && std::fabs(ghat(kTMax * (ic - 1) / kCoarse)) <= kTailAmplitude * g0) --ic;
    RadialFT r;
    r.m_max = sp.m_max;
    r.alpha = sp.alpha;
    r.beta = sp.beta;
    r.t_cut = kTMax * ic / kCoarse;
    std::vector<double> y(kRadialTable + 1);
    for (int i = 0; i <= kRadialTable; ++i) y[static_cast<size_t>(i)] = ghat(r.t_cut * i / kRadialTable);
    r.inv_dt = double(kRadialTable) * kRefine / r.t_cut;
    r.tab.resize(static_cast<size_t>(kRadialTable) * kRefine + 1);
    for (size_t k = 0; k < r.tab.size(); ++k) {
        const size_t i = k / kRefine;
        const size_t j = std::min(i > 0 ? i - 1 : 0, y.size() - 4);
        const double u = (static_cast<double>(k) / kRefine) - static_cast<double>(j);  // in [0, 3]
        const double* q = y.data() + j;
        const double a = u, b = u - 1.0, c = u - 2.0, d = u - 3.0;
        r.tab[k] = -q[0] * b * c * d / 6.0 + q[1] * a * c * d / 2.0 - q[2] * a * b * d / 2.0 + q[3] * a * b * c / 6.0;
    }
    cache = std::move(r);
    return cache;
}

// The float precision matrix of a very elongated, rotated Gaussian (condition number near 1 / float
// epsilon) rounds to a nearly singular or indefinite one. The moments use it regularised (the
// diagonal raised until det P >= 1e-7 pxx pyy) so that they stay finite, and flag such layers
// inexact (well_conditioned()); the evaluator is inaccurate for them anyway.
void precision(const CGaussian& g, double& a, double& b, double& c) {
    a = g.pxx;
    b = g.pxy;
    c = g.pyy;
    const double det = a * c - b * b, floor = 1e-7 * a * c;
    if (det < floor) {
        const double delta = 0.5 * (-(a + c) + std::sqrt((a + c) * (a + c) - 4.0 * (det - floor)));
        a += delta;
        c += delta;
    }
}
bool well_conditioned(const CGaussian& g) {
    return double(g.pxx) * g.pyy - double(g.pxy) * g.pxy >= 1e-5 * double(g.pxx) * g.pyy;
}

void covariance(const CGaussian& g, double& sxx, double& sxy, double& syy) {
    double a, b, c;
    precision(g, a, b, c);
    const double det = a * c - b * b;
    sxx = c / det;
    sxy = -b / det;
    syy = a / det;
}

void add_fgauss(const CSpot& sp, int kernel, double p, double theta, double s, double t_cut, std::vector<FGauss>& out) {
    const CKernel& k = sp.kernels[static_cast<size_t>(kernel)];
    const double cr = std::cos(theta), sr = std::sin(theta);
    for (int i = k.first; i < k.first + k.count; ++i) {
        const CGaussian& g = sp.gaussians[static_cast<size_t>(i)];
        double axx, axy, ayy;
        covariance(g, axx, axy, ayy);
        // Sigma' = s^2 R Sigma R^T, c' = s R c.
        const double bxx = cr * axx - sr * axy, bxy = cr * axy - sr * ayy;  // (R Sigma) row 0
        const double byx = sr * axx + cr * axy, byy = sr * axy + cr * ayy;  // (R Sigma) row 1
        FGauss f;
        f.sxx = s * s * (bxx * cr - bxy * sr);
        f.sxy = s * s * (bxx * sr + bxy * cr);
        f.syy = s * s * (byx * sr + byy * cr);
        f.cx = s * (cr * g.center.x - sr * g.center.y);
        f.cy = s * (sr * g.center.x + cr * g.center.y);
        const double det = f.sxx * f.syy - f.sxy * f.sxy;
        f.w = p * double(g.amp) * std::sqrt(det);
        // max f_x on f^T S f = t: sqrt(t (S^-1)_xx) = sqrt(t S_yy / det S).
        f.ext_x = std::sqrt(t_cut * f.syy / det);
        f.ext_y = std::sqrt(t_cut * f.sxx / det);
        out.push_back(f);
    }
}

Lattice make_lattice(const std::vector<const std::vector<FGauss>*>& sets, double dfx, double dfy) {
    Lattice lat;
    lat.dfx = dfx;
    lat.dfy = dfy;
    double ex = 0.0, ey = 0.0;
    for (const auto* set : sets)
        for (const FGauss& g : *set) {
            ex = std::max(ex, g.ext_x);
            ey = std::max(ey, g.ext_y);
        }
    lat.ux = static_cast<int>(std::min(std::ceil(ex / dfx), 1e6));
    lat.uy = static_cast<int>(std::min(std::ceil(ey / dfy), 1e6));
    return lat;
}

double lattice_work(const std::vector<FGauss>& gs, double dfx, double dfy, double t_cut) {
    double n = 0.0;
    for (const FGauss& g : gs)
        n += kPi * t_cut / (dfx * dfy * std::sqrt(g.sxx * g.syy - g.sxy * g.sxy)) + 2.0 * g.ext_y / dfy + 1.0;
    return n;
}

void add_ft(const std::vector<FGauss>& gs, const RadialFT& G, const Lattice& lat, cplx* out) {
    const double tc = G.t_cut;
    for (const FGauss& g : gs) {
        const int v0 = std::max(-lat.uy, static_cast<int>(std::ceil(-g.ext_y / lat.dfy)));
        const int v1 = std::min(lat.uy, static_cast<int>(std::floor(g.ext_y / lat.dfy)));
        const cplx step = std::polar(1.0, -kTwoPi * lat.dfx * g.cx);
        for (int v = v0; v <= v1; ++v) {
            const double fy = v * lat.dfy;
            // sxx fx^2 + 2 sxy fy fx + (syy fy^2 - tc) < 0
            const double b = g.sxy * fy, c = g.syy * fy * fy - tc;
            const double disc = b * b - g.sxx * c;
            if (disc <= 0.0) continue;
            const double sq = std::sqrt(disc);
            const int u0 = std::max(-lat.ux, static_cast<int>(std::ceil((-b - sq) / g.sxx / lat.dfx)));
            const int u1 = std::min(lat.ux, static_cast<int>(std::floor((-b + sq) / g.sxx / lat.dfx)));
            if (u0 > u1) continue;
            cplx z = std::polar(g.w, -kTwoPi * (u0 * lat.dfx * g.cx + fy * g.cy));
            cplx* row = out + lat.index(0, v);
            const double fx0 = u0 * lat.dfx;
            // t(u) = sxx fx^2 + 2 sxy fx fy + syy fy^2, stepped exactly in u (second difference constant).
            double t = g.sxx * fx0 * fx0 + 2.0 * g.sxy * fx0 * fy + g.syy * fy * fy;
            double dt = g.sxx * (2.0 * fx0 * lat.dfx + lat.dfx * lat.dfx) + 2.0 * g.sxy * lat.dfx * fy;
            const double ddt = 2.0 * g.sxx * lat.dfx * lat.dfx;
            for (int u = u0; u <= u1; ++u) {
                row[u] += G.at(std::max(t, 0.0)) * z;
                z *= step;
                t += dt;
                dt += ddt;
            }
        }
    }
}

namespace {

double kernel_integral_sq_closed(const CSpot& spot, int kernel) {
    const CKernel& k = spot.kernels[static_cast<size_t>(kernel)];
    double h, h2;
    taper_integrals(spot.m_max, spot.alpha, spot.beta, h, h2);
    double sum = 0.0;
    for (int i = k.first; i < k.first + k.count; ++i) {
        const CGaussian& gi = spot.gaussians[static_cast<size_t>(i)];
        double axx, axy, ayy;
        covariance(gi, axx, axy, ayy);
        sum += double(gi.amp) * gi.amp * kPi * std::sqrt(axx * ayy - axy * axy) * h2;
        for (int j = i + 1; j < k.first + k.count; ++j) {
            const CGaussian& gj = spot.gaussians[static_cast<size_t>(j)];
            double bxx, bxy, byy;
            covariance(gj, bxx, bxy, byy);
            double ia, ib, ic, ja, jb, jc;
            precision(gi, ia, ib, ic);
            precision(gj, ja, jb, jc);
            const double qxx = ia + ja, qxy = ib + jb, qyy = ic + jc;
            const double sxx = axx + bxx, sxy = axy + bxy, syy = ayy + byy;
            const double sdet = sxx * syy - sxy * sxy;
            const double dx = double(gi.center.x) - gj.center.x, dy = double(gi.center.y) - gj.center.y;
            const double md = (syy * dx * dx - 2.0 * sxy * dx * dy + sxx * dy * dy) / sdet;
            const double a0 = 1.0 - spot.alpha;
            sum += 2.0 * (double(gi.amp) * a0) * (double(gj.amp) * a0) * 2.0 * kPi /
                   std::sqrt(qxx * qyy - qxy * qxy) * std::exp(-0.5 * md);
        }
    }
    return sum;
}

}  // namespace
}  // namespace lcsn::fourier

namespace lcsn {

using namespace fourier;

double kernel_integral(const CSpot& spot, int kernel) {
    const CKernel& k = spot.kernels[static_cast<size_t>(kernel)];
    double h, h2;
    taper_integrals(spot.m_max, spot.alpha, spot.beta, h, h2);
    double sum = 0.0;
    for (int i = k.first; i < k.first + k.count; ++i) {
        const CGaussian& g = spot.gaussians[static_cast<size_t>(i)];
        double sxx, sxy, syy;
        covariance(g, sxx, sxy, syy);
        sum += g.amp * kPi * std::sqrt(sxx * syy - sxy * sxy) * h;
    }
    return sum;
}

double kernel_integral_sq(const CSpot& spot, int kernel) {
    const CKernel& k = spot.kernels[static_cast<size_t>(kernel)];
    if (k.count <= 1) return kernel_integral_sq_closed(spot, kernel);
    // int k^2 = L^-2 sum_{f in Z^2/L} |k^(f)|^2, exact for L >= 2 x support (taper included).
    const RadialFT& G = radial_ft(spot);
    std::vector<FGauss> gs;
    add_fgauss(spot, kernel, 1.0, 0.0, 1.0, G.t_cut, gs);
    const double L = 2.0 * (double(k.support) + kLatticeMargin);
    if (lattice_work(gs, 1.0 / L, 1.0 / L, G.t_cut) > kMaxLatticeWork) return kernel_integral_sq_closed(spot, kernel);
    const Lattice lat = make_lattice({&gs}, 1.0 / L, 1.0 / L);
    if (double(lat.size()) > kMaxLatticePoints) return kernel_integral_sq_closed(spot, kernel);
    std::vector<cplx> K(lat.size(), cplx(0.0));
    add_ft(gs, G, lat, K.data());
    double sum = 0.0;
    for (const cplx& z : K) sum += std::norm(z);
    return sum / (L * L);
}

}  // namespace lcsn
