// The kernel in closed form and in the frequency domain: the integrals of a compiled kernel and of
// its square, and its Fourier transform summed over a lattice of frequencies. Shared by the kernel
// integrals of moments.hpp and the spot-layer moments (moments.cpp, whose header comment holds the
// notation and the rest of the derivation; docs/model.md "Statistics" is written from both).
//
// Kernel. A compiled Gaussian is g(x) = amp G(m), m = (x - c)^T P (x - c), with the tapered profile
//   G(m) = exp(-m/2) - alpha + beta m  for m < m_max,  0 beyond,
//   m_max = 2 ln(1/eps), alpha = eps (1 + m_max/2), beta = eps/2  (eps = cutoff),
// so that G(m_max) = G'(m_max) = 0 (the kernel is C1; G''(m_max) = eps/4), and amp = A / (1 - alpha)
// (the peak is exactly A). With Sigma = P^-1 (from the float P the evaluator uses) and M = m_max:
//   int g   = amp pi sqrt(det Sigma) h1,    h1 = 2 (1 - e^{-M/2}) - alpha M + beta M^2 / 2
//   int g^2 = amp^2 pi sqrt(det Sigma) h2,  h2 = int_0^M G(m)^2 dm   (closed form, taper_integrals())
//   g^(f)   = amp sqrt(det Sigma) Ghat(f^T Sigma f) e^{-2 pi i f.c}          (f in cycles per cell)
//   Ghat(t) = 2 pi int_0^sqrt(M) G(r^2) J0(2 pi sqrt(t) r) r dr,   Ghat(0) = pi h1
// (the radial Hankel transform of the tapered profile; without the taper it would be the Gaussian
// 2 pi exp(-2 pi^2 t)). Ghat is tabulated once per (m_max, alpha, beta): 1025 values from a 64-node
// Gauss-Legendre rule in r, refined 16x by 4-point Lagrange interpolation, read by linear
// interpolation (relative error ~1e-7), and cut at t_cut beyond which |Ghat| <= 1e-3 Ghat(0) up to
// t = 2 (t_cut = 0.35 for eps <= 1e-3; larger for large eps, whose taper has a slower tail).
// A kernel k = sum_i g_i (the sum of its Gaussians):
//   int k   = sum_i int g_i                                                   (exact)
//   int k^2 = L^-2 sum_{f in Z^2/L} |k^(f)|^2,  L = 2 (support radius + 1e-3)
// (Poisson summation: exact for L >= the extent of k, so the taper and every cross term are
// included; a single Gaussian uses amp^2 pi sqrt(det Sigma) h2). Measured against a brute-force
// quadrature: within 3e-5 relative. Past the work budget (sigma ~ 1e-3 and below) the cross terms
// fall back to those of the untapered Gaussians, A_i A_j 2 pi / sqrt(det(P_i + P_j))
// exp(-d^T (Sigma_i + Sigma_j)^-1 d / 2), an O(cutoff) error per overlapping pair.
// Rotation leaves int k and int k^2 unchanged; scale s multiplies both by s^2, and
// E[s^2] = (a^2 + ab + b^2) / 3 for s uniform in [a, b].
#pragma once

#include <complex>
#include <cstddef>
#include <vector>

#include "lcsn/compiled.hpp"

namespace lcsn::fourier {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2.0 * kPi;
using cplx = std::complex<double>;

constexpr double kMaxLatticeWork = 4e7;    // (Gaussian, frequency) terms per lattice sum
constexpr double kMaxLatticePoints = 4e6;  // frequencies held by one lattice
// Lattice period margin: L = 2 (support + kLatticeMargin) >= the extent of a kernel.
constexpr double kLatticeMargin = 1e-3;

// Gauss-Legendre nodes and weights on [0, 1].
void gauss_legendre01(int n, std::vector<double>& x, std::vector<double>& w);

// Integral of G(m) = exp(-m/2) - alpha + beta m over m in [0, M] (h) and of its square (h2); the
// area element of a Gaussian in m is pi sqrt(det Sigma) dm.
void taper_integrals(double M, double alpha, double beta, double& h, double& h2);

// ---- Radial Fourier transform of the tapered profile: Ghat(t), t = f^T Sigma f ----
struct RadialFT {
    float m_max = -1.f, alpha = 0.f, beta = 0.f;
    double t_cut = 0.0, inv_dt = 0.0;
    std::vector<double> tab;  // Ghat(i / inv_dt), i = 0..kRadialTable
    // Linear interpolation in a table refined 16x from the computed one by 4-point Lagrange
    // interpolation (relative error ~1e-7).
    double at(double t) const {
        const double x = t * inv_dt;
        const size_t i = static_cast<size_t>(x);
        if (i + 1 >= tab.size()) return 0.0;
        const double f = x - static_cast<double>(i);
        return tab[i] + f * (tab[i + 1] - tab[i]);
    }
};

// Ghat of the spot layer's taper (m_max, alpha, beta), tabulated on first use (one cache per thread).
const RadialFT& radial_ft(const CSpot& sp);

// One (possibly rotated / scaled / mixture-weighted) Gaussian: FT = w Ghat(f^T S f) e^{-2 pi i f.c}.
struct FGauss {
    double w = 0.0;                    // mixture weight x amp x sqrt(det Sigma)
    double sxx = 0.0, sxy = 0.0, syy = 0.0;
    double cx = 0.0, cy = 0.0;
    double ext_x = 0.0, ext_y = 0.0;   // half extents of the ellipse f^T S f < t_cut
};

// The precision matrix of g as the moments use it (regularised if ill-conditioned, see the .cpp).
void precision(const CGaussian& g, double& a, double& b, double& c);
// False for a float precision matrix too ill-conditioned to be used as it is (det P < 1e-5 pxx pyy).
bool well_conditioned(const CGaussian& g);
// Sigma = P^-1 of the regularised precision matrix.
void covariance(const CGaussian& g, double& sxx, double& sxy, double& syy);

// Adds kernel `kernel` (weight p) rotated by theta and scaled by s to `out`.
void add_fgauss(const CSpot& sp, int kernel, double p, double theta, double s, double t_cut, std::vector<FGauss>& out);

// A rectangular piece of the lattice Z^2 / (1/dfx, 1/dfy): u in [-ux, ux], v in [-uy, uy].
struct Lattice {
    double dfx = 1.0, dfy = 1.0;
    int ux = 0, uy = 0;
    size_t size() const { return static_cast<size_t>(2 * ux + 1) * static_cast<size_t>(2 * uy + 1); }
    size_t index(int u, int v) const {
        return static_cast<size_t>(v + uy) * static_cast<size_t>(2 * ux + 1) + static_cast<size_t>(u + ux);
    }
};

// The lattice piece holding every Gaussian's ellipse f^T S f < t_cut, for the sets given.
Lattice make_lattice(const std::vector<const std::vector<FGauss>*>& sets, double dfx, double dfy);

// Number of lattice points inside the Gaussians' ellipses (area pi t_cut / sqrt(det S) each).
double lattice_work(const std::vector<FGauss>& gs, double dfx, double dfy, double t_cut);

// out[lattice index] += sum_g g^(f) over the lattice points inside each Gaussian's ellipse.
void add_ft(const std::vector<FGauss>& gs, const RadialFT& G, const Lattice& lat, cplx* out);

}  // namespace lcsn::fourier
