#include "lcsn/moments.hpp"

#include <algorithm>
#include <cmath>

#include "lcsn/evaluate.hpp"

namespace lcsn {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Covariance of a compiled Gaussian from its precision matrix.
void covariance(const CGaussian& g, double& sxx, double& sxy, double& syy) {
    const double det = double(g.pxx) * g.pyy - double(g.pxy) * g.pxy;
    sxx = g.pyy / det;
    sxy = -g.pxy / det;
    syy = g.pxx / det;
}

// Integral of exp(-m/2) - alpha + beta m over m in [0, M] (h) and of its square (h2), where the
// area element of the Gaussian in Mahalanobis "m" is pi sqrt(det Sigma) dm.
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

double expected_scale_sq(const CParam& p) {
    const double a = p.min, b = double(p.min) + p.range;
    return (a * a + a * b + b * b) / 3.0;  // uniform t (exact for Random, assumed for Layer)
}

void weight_moments(int mode, double& ew, double& ew2) {
    switch (static_cast<WeightMode>(mode)) {
        case WeightMode::SignedUniform: ew = 0.0; ew2 = 1.0 / 3.0; return;
        case WeightMode::SignedBinary: ew = 0.0; ew2 = 1.0; return;
        case WeightMode::AbsoluteUniform: ew = 0.5; ew2 = 1.0 / 3.0; return;
        case WeightMode::Constant: ew = 1.0; ew2 = 1.0; return;
    }
}

// Mean of d over the impulse positions of one period, by quadrature over each (sub-)cell's jitter box.
double mean_density(const CompiledTexture& tex, const CSpot& spot, const CDensity& d, bool& exact) {
    if (d.type == CDensity::None) return 1.0;
    if (d.type == CDensity::Constant) return d.value;
    if (d.type == CDensity::Layer) {
        // E[clamp(mid + a Z, 0, 1)] for a standard normal Z: assumes the density layer is Gaussian.
        exact = false;
        const CLayer& l = tex.layers[static_cast<size_t>(d.layer)];
        const double mid = l.density_map.mid, a = std::max(l.density_map.amplitude, 1e-12);
        const auto Phi = [](double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); };
        const auto phi = [](double x) { return std::exp(-0.5 * x * x) / std::sqrt(2.0 * kPi); };
        const double z0 = (0.0 - mid) / a, z1 = (1.0 - mid) / a;
        // E[(mid + aZ) 1{z0<Z<z1}] + P(Z >= z1)
        return mid * (Phi(z1) - Phi(z0)) + a * (phi(z0) - phi(z1)) + (1.0 - Phi(z1));
    }
    const bool jittered = spot.distribution == static_cast<int>(DistributionType::Jittered);
    const int s = jittered ? spot.subdivisions : 1;
    const float jit = jittered ? spot.jitter : 1.f;
    const int q = jit == 0.f ? 1 : 16;
    // Sample at most 64 x 64 cells of the period (all of them when it is smaller).
    const int px = std::min(d.period.x, 64), py = std::min(d.period.y, 64);
    const int stepx = std::max(1, d.period.x / px), stepy = std::max(1, d.period.y / py);
    double sum = 0.0;
    long n = 0;
    for (int cy = 0; cy < py; ++cy)
        for (int cx = 0; cx < px; ++cx)
            for (int sy = 0; sy < s; ++sy)
                for (int sx = 0; sx < s; ++sx)
                    for (int j = 0; j < q; ++j)
                        for (int i = 0; i < q; ++i) {
                            const float ux = (static_cast<float>(i) + 0.5f) / static_cast<float>(q);
                            const float uy = (static_cast<float>(j) + 0.5f) / static_cast<float>(q);
                            const glm::vec2 local((static_cast<float>(sx) + 0.5f + jit * (ux - 0.5f)) / float(s),
                                                  (static_cast<float>(sy) + 0.5f + jit * (uy - 0.5f)) / float(s));
                            sum += eval_density(tex, d, spot.cell_size, glm::ivec2(cx * stepx, cy * stepy), local);
                            ++n;
                        }
    return sum / static_cast<double>(n);
}

}  // namespace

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
    double h, h2;
    taper_integrals(spot.m_max, spot.alpha, spot.beta, h, h2);
    double sum = 0.0;
    for (int i = k.first; i < k.first + k.count; ++i) {
        const CGaussian& gi = spot.gaussians[static_cast<size_t>(i)];
        double axx, axy, ayy;
        covariance(gi, axx, axy, ayy);
        sum += double(gi.amp) * gi.amp * kPi * std::sqrt(axx * ayy - axy * axy) * h2;  // exact self term
        for (int j = i + 1; j < k.first + k.count; ++j) {
            // Cross terms of the untruncated Gaussians (the taper changes them by O(cutoff)):
            // int g_i g_j = A_i A_j 2 pi / sqrt(det(P_i + P_j)) exp(-1/2 d^T (S_i + S_j)^-1 d).
            const CGaussian& gj = spot.gaussians[static_cast<size_t>(j)];
            double bxx, bxy, byy;
            covariance(gj, bxx, bxy, byy);
            const double qxx = double(gi.pxx) + gj.pxx, qxy = double(gi.pxy) + gj.pxy, qyy = double(gi.pyy) + gj.pyy;
            const double sxx = axx + bxx, sxy = axy + bxy, syy = ayy + byy;
            const double sdet = sxx * syy - sxy * sxy;
            const double dx = double(gi.center.x) - gj.center.x, dy = double(gi.center.y) - gj.center.y;
            const double md = (syy * dx * dx - 2.0 * sxy * dx * dy + sxx * dy * dy) / sdet;
            const double a0 = 1.0 - spot.alpha;  // amp already holds A / (1 - alpha); undo it for the pure Gaussian
            sum += 2.0 * (double(gi.amp) * a0) * (double(gj.amp) * a0) * 2.0 * kPi /
                   std::sqrt(qxx * qyy - qxy * qxy) * std::exp(-0.5 * md);
        }
    }
    return sum;
}

LayerMoments layer_moments(const CompiledTexture& tex, int index) {
    LayerMoments m;
    const CLayer& layer = tex.layers[static_cast<size_t>(index)];
    if (const auto* lr = std::get_if<CLrp>(&layer.body)) {
        // Each stratum: windows with sum W^2 = 1, J cosines of random phase: variance J E[A^2] / 2.
        for (const CLrpStratum& st : lr->strata) {
            double a2 = 0.0;
            for (const glm::vec3& f : st.freqs) a2 += double(f.z) * f.z;
            a2 /= static_cast<double>(st.freqs.size());
            m.variance += st.cosines * a2 / 2.0;
        }
        m.mean = 0.0;
        return m;
    }
    const CSpot& sp = std::get<CSpot>(layer.body);
    m.impulses_per_cell = sp.distribution == static_cast<int>(DistributionType::Jittered)
                              ? double(sp.subdivisions) * sp.subdivisions
                              : 0.0;
    if (sp.distribution == static_cast<int>(DistributionType::Poisson)) {
        // Mean of the tabulated distribution (equals the Poisson mean to 2^-32).
        const double two32 = 4294967296.0;
        double mean = sp.poisson_lo;
        for (uint32_t t : sp.poisson_table) mean += 1.0 - t / two32;  // E[N] = lo + sum P(N > lo + k)
        m.impulses_per_cell = mean;
    }
    m.keep_fraction = mean_density(tex, sp, sp.density, m.exact);
    // Kernel choice: uniform over the bank for Cell and Random; density-weighted for Density.
    const int nk = static_cast<int>(sp.kernels.size());
    std::vector<double> pk(static_cast<size_t>(nk), 1.0 / nk);
    if (sp.select_mode == static_cast<int>(KernelSelectMode::Density)) {
        const double p0 = mean_density(tex, sp, sp.select_density, m.exact);
        pk = {p0, 1.0 - p0};
    }
    double ik = 0.0, ik2 = 0.0, evals = 0.0;
    for (int k = 0; k < nk; ++k) {
        ik += pk[static_cast<size_t>(k)] * kernel_integral(sp, k);
        ik2 += pk[static_cast<size_t>(k)] * kernel_integral_sq(sp, k);
        const CKernel& kr = sp.kernels[static_cast<size_t>(k)];
        for (int i = kr.first; i < kr.first + kr.count; ++i) {
            double sxx, sxy, syy;
            covariance(sp.gaussians[static_cast<size_t>(i)], sxx, sxy, syy);
            evals += pk[static_cast<size_t>(k)] * kPi * std::sqrt(sxx * syy - sxy * sxy) * sp.m_max;
        }
    }
    const double es2 = expected_scale_sq(sp.scale);
    if (sp.scale.layer >= 0 || sp.rotation.layer >= 0) m.exact = false;
    m.kernel_integral = ik * es2;
    m.kernel_integral_sq = ik2 * es2;
    double ew = 0.0, ew2 = 0.0;
    weight_moments(sp.weights, ew, ew2);
    const double lambda = m.impulses_per_cell * m.keep_fraction;
    m.gaussian_evals = lambda * evals * es2;
    m.mean = lambda * ew * m.kernel_integral;
    m.variance = lambda * ew2 * m.kernel_integral_sq;
    // With non-zero-mean weights, jitter and density profiles add a periodic mean field and reduce
    // the Poisson variance; those terms are not included here.
    if (ew != 0.0 && (sp.distribution == static_cast<int>(DistributionType::Jittered) || sp.density.type != CDensity::None))
        m.exact = false;
    return m;
}

void compute_moments(CompiledTexture& tex) {
    for (int pass = 0; pass < 2; ++pass) {  // density layers first: other layers' keep fractions use them
        for (size_t i = 0; i < tex.layers.size(); ++i) {
            CLayer& l = tex.layers[i];
            if ((pass == 0) != (l.role == LayerRole::Density)) continue;
            const LayerMoments m = layer_moments(tex, static_cast<int>(i));
            const double sd = std::sqrt(std::max(m.variance, 1e-30));
            if (auto* sp = std::get_if<CSpot>(&l.body)) {
                sp->mean = m.mean;
                sp->stddev = sd;
            } else {
                auto& lr = std::get<CLrp>(l.body);
                lr.mean = m.mean;
                lr.stddev = sd;
            }
        }
    }
}

}  // namespace lcsn
