// Closed-form statistics of each layer's raw value: mean, variance, and the quantities they are
// built from. docs/model.md ("Statistics") is written from this comment block.
//
// ==== Notation (all lengths in layer cells) ==================================================
// A spot layer is n(x) = sum_j w_j k_{kappa_j}(R(theta_j)^T (x - x_j) / s_j): impulses x_j, weights
// w_j, kernel index kappa_j, rotation theta_j and scale s_j per impulse; an impulse is dropped
// (w_j = 0) unless xi_j < d(x_j) (Eq. 5). The draws of one impulse are independent of each other,
// and impulses are independent of each other (jittered: exactly one per sub-cell; Poisson: a
// count per cell from the table, positions uniform in the cell, i.e. a Poisson process).
//
// Kernel: the tapered Gaussian profile G(m), int k, int k^2 and the Fourier transform k^(f) =
// sum_i amp_i sqrt(det Sigma_i) Ghat(f^T Sigma_i f) e^{-2 pi i f.c_i} are derived in
// kernel_fourier.hpp. Rotation leaves int k and int k^2 unchanged; scale s multiplies both by s^2,
// and E[s^2] = (a^2 + ab + b^2) / 3 for s uniform in [a, b].
//
// Weights: signed_uniform E[w] = 0, E[w^2] = 1/3; signed_binary 0, 1; absolute_uniform 1/2, 1/3;
// constant 1, 1.
//
// Kernel channels and impulse intensity. The impulses are split into channels kappa, each with
// one effective kernel k~_kappa = E_{theta,s}[k(R(theta)^T x / s)] (averaged over the random
// rotation and scale): cell mode: one channel per grid cell class, kernel (cx mod GX) + GX (cy mod
// GY) of the impulse's cell (a 1x1 grid uses kernel 0 only); random mode: one channel whose kernel
// is the mixture sum_k p_k k_k, p_k the exact probability of rand_index (uniform to 2^-16);
// density mode: channel 0 (kernel 0) with probability d_sel(x_j), channel 1 (kernel 1) otherwise.
// rho_kappa(y) = density of kept impulses of channel kappa at y:
//   jittered: rho_kappa(y) = sum_{sub-cells i} b_i(y) d(y) pi_kappa(i, y), b_i the uniform density
//             on the jitter box of sub-cell i (side jitter/s, centred on the sub-cell centre; a
//             Dirac at jitter 0); Poisson: rho_kappa(y) = lambda d(y) pi_kappa(y), lambda = E[N] of
//             the tabulated count (= the Poisson mean to 2^-32).
// rho is periodic with period P = lcm(density period, selection-density period, kernel grid)
// cells (1 x 1 when there is none). rho_bar_kappa = its average over a period;
//   impulses_per_cell = s^2 (jittered) or lambda;  keep_fraction = sum_kappa rho_bar_kappa /
//   impulses_per_cell;  lambda_eff = impulses_per_cell x keep_fraction;
//   kernel_integral (sq) = E[s^2] sum_kappa rho_bar_kappa int k_kappa (k_kappa^2) / sum rho_bar:
//   the average over the kept impulses, which in cell mode weights each kernel by its cells' density.
//
// ==== Moments ===================================================================================
// Mean field m(x) = E[w] sum_kappa (rho_kappa * k~_kappa)(x). One impulse's expected contribution
// (jittered, sub-cell i): phi_i = E[w] sum_kappa (b_i d pi_kappa) * k~_kappa. For independent
// impulses (Campbell; for a Poisson process the pair term is exactly m(x)^2):
//   E[n(x)]   = m(x)
//   E[n(x)^2] = E[w^2] sum_kappa E_{theta,s}[rho_kappa * k_kappa^2](x) + m(x)^2 - sum_i phi_i(x)^2
//   (the last sum for jittered layers only). The layer's mean and variance are the averages over x
//   of one period (what a large render measures):
//   mean     = E[w] E[s^2] sum_kappa rho_bar_kappa int k_kappa = lambda_eff E[w] kernel_integral
//   variance = A + B - C:
//   A = E[w^2] E[s^2] sum_kappa rho_bar_kappa int k_kappa^2 = lambda_eff E[w^2] kernel_integral_sq
//   B = the variance of m(x) over a period = sum_{f in Z^2/P, f != 0} |M_f|^2,
//       M_f = E[w] sum_kappa R_kappa(f) k~_kappa^(f),  R_kappa(f) = Fourier coefficient of rho_kappa
//   C = (1/|P|) sum_{sub-cells i of a period} int phi_i(x)^2 dx
//     = E[w]^2 / |P| sum_i int |sum_kappa Rho_{i,kappa}(f) k~_kappa^(f)|^2 df,
//       Rho_{i,kappa} = FT of b_i d pi_kappa, the f integral being the lattice sum
//       L^-2 sum_{f in Z^2/L}, exact for L >= box extent + 2 x kernel support.
// With E[w] = 0 (signed weights) B = C = 0 and variance = A exactly, for every distribution,
// density and kernel choice. B = 0 when rho is constant (Poisson or jitter 1, no density, one
// channel). C < A always; B can exceed C (then the variance is above the Campbell term).
//
// ==== Quadrature of rho_bar, B and C ============================================================
// rho is sampled on a pixel grid over one period, H = s m pixels per cell (m per sub-cell): 1 per
// sub-cell for a constant density; for a varying one H >= 32 (and >= 4 per density-image texel),
// lowered (to >= 8) to keep the image within 2^20 pixels and channels x pixels within 2^23. m is
// chosen so that the jitter box edges, at m (1 -+ jitter) / 2 in the sub-cell, fall on pixel
// edges; failing that (e.g. jitter 0.37), pixels are weighted by their coverage of the box (exact =
// false; measured 1e-4 relative). Jitter 0: one point sample at each sub-cell centre, no pixel.
// Each pixel holds its average density: eval_density() at its centre, or the mean of 4 x 4
// samples where the centre differs from a 4-neighbour's by > 0.01 (shape edges); density mode
// also holds the average of d x d_sel. Pixel mass = lambda_box x coverage x density. The model
// rho~ = sum_p mass_p u_h(y - y_p) (u_h: uniform density on a pixel of side h = 1/H) is exact
// for a constant density; its Fourier coefficients are R(f) = S_h(f) X(f) / |P| with X the DFT of
// the pixel masses (cv::dft; periodic in f) and S_h(f) = sinc(h f_x) sinc(h f_y) (S = 1 for point
// samples). Hence
//   rho_bar_kappa = sum of the channel's pixel masses / |P|
//   B = E[w]^2 / |P|^2 sum_{f in Z^2/P, f != 0} S_h(f)^2 |sum_kappa X_kappa(f) k~_kappa^(f)|^2
//   int phi_i^2 = E[w]^2 L^-2 sum_{u in [0,N)^2} sum_{kappa,kappa'} X_{i,kappa}(u) conj(X_{i,kappa'}(u)) W_{kappa kappa'}(u),
//   W_{kappa kappa'}(u) = sum_{f in Z^2/L, f = u mod N} S_h(f)^2 k~_kappa^(f) conj(k~_kappa'^(f)),
// with L = N h, N >= box pixels + 2 support / h (an FFT-friendly size), X_{i,kappa} the N x N DFT
// of sub-cell i's pixel masses. A box of uniform density uses the precomputed DFT of the
// coverage pattern; a small box the equivalent spatial sum sum_{p,q} w_p w_q Re(DFT(W))(p - q).
// Each k~^ is summed over every lattice point inside each of its Gaussians' ellipses f^T Sigma f
// < t_cut. Random rotation / scale: k~ averages 12 midpoint rotation nodes and 3 Gauss-Legendre
// scale nodes (exact = false). Measured quadrature error at H = 32 against H = 128, hard-edged
// ellipse profile: keep fraction and variance within 5e-4 relative.
//
// ==== Approximations (exact = false) ============================================================
// - density or selection density from a layer: replaced by the constant E[clamp(mid + a Z, 0, 1)],
//   Z standard normal (a Gaussian density layer is assumed), in every term;
// - rotation or scale read from a layer (t assumed uniform), or random with E[w] != 0 (quadrature);
// - box edges by pixel coverage (above);
// - a period whose pixel grid does not fit (lcm > 2^24, or > 2^20 pixels at the lowest resolution):
//   rho_bar and C from a subsample of up to 64 x 64 cells, B omitted;
// - a lattice over budget (4e7 Gaussian-frequency terms or 4e6 points, e.g. sigma ~ 1e-3): that
//   term omitted (and int k^2 by the untapered cross terms);
// - a Gaussian whose float precision matrix is ill-conditioned (det P < 1e-5 pxx pyy: anisotropy
//   beyond ~1e3 at an oblique angle): P is regularised (diagonal raised until det P >= 1e-7 pxx pyy).
// Cost (2 cores): a 16-kernel, J = 20 bank on a 4x4 grid with an 8x8-cell density profile and
// absolute weights takes ~40 ms (~10 ms without the profile); the 1x1 case well under 1 ms.
//
// ==== LRP layers ================================================================================
// n = sum_strata sum_cells W_c(x) sum_{j<J} A_j cos(2 pi f_j.(x - x_c) + phase), windows with
// sum_c W_c^2 = 1 and independent uniform phases: mean 0, variance sum_strata J E[A^2] / 2, E[A^2]
// over the exact rand_index probabilities of the candidates (exact and constant in x: the strata are
// independent, their cell seeds mix in the stratum index; Stats.LrpTwoStrataSameCellSize checks it).
#include "lcsn/moments.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numeric>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "kernel_fourier.hpp"
#include "lcsn/evaluate.hpp"

namespace lcsn {
namespace {

using namespace fourier;

constexpr long kMaxPixels = 1L << 20;      // period image
constexpr double kMaxFftWork = 1 << 23;    // channels x pixels of the period image (mean-field term)
constexpr int kDensityPixelsPerCell = 32;  // resolution of a varying density
constexpr int kRotationNodes = 12;
constexpr int kScaleNodes = 3;

struct Node {
    double value = 0.0, weight = 1.0;
};

double sinc(double x) {
    if (x == 0.0) return 1.0;
    const double a = kPi * x;
    return std::sin(a) / a;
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
    ew = 0.0;
    ew2 = 0.0;
}

// Probability that rand_index(word, n) == k for a uniform word.
double rand_index_probability(uint32_t k, uint32_t n) {
    const auto lo = [n](uint64_t j) { return (j * 65536u + n - 1u) / n; };  // ceil(j 2^16 / n)
    return static_cast<double>(lo(k + 1u) - lo(k)) / 65536.0;
}

// A density source as the moments see it: varying (profile, image: evaluated exactly) or constant.
struct DensityView {
    const CompiledTexture* tex = nullptr;
    const CDensity* d = nullptr;
    int cell_size = 1;
    bool varying = false;
    double constant = 1.0;
    DensityView() = default;
    DensityView(const CompiledTexture& t, const CDensity& dens, int cs, bool& exact) : tex(&t), d(&dens), cell_size(cs) {
        switch (dens.baked ? static_cast<int>(CDensity::Layer) : dens.type) {  // a baked layer: as its layer
            case CDensity::None: constant = 1.0; break;
            case CDensity::Constant: constant = dens.value; break;
            case CDensity::Profile:
            case CDensity::Image: varying = true; break;
            case CDensity::Layer: {
                // E[clamp(mid + a Z, 0, 1)] for a standard normal Z: assumes the density layer is Gaussian.
                exact = false;
                const CLayer& l = t.layers[static_cast<size_t>(dens.layer)];
                const double mid = l.density_map.mid, a = std::max(l.density_map.amplitude, 1e-12);
                const auto Phi = [](double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); };
                const auto phi = [](double x) { return std::exp(-0.5 * x * x) / std::sqrt(2.0 * kPi); };
                const double z0 = (0.0 - mid) / a, z1 = (1.0 - mid) / a;
                constant = mid * (Phi(z1) - Phi(z0)) + a * (phi(z0) - phi(z1)) + (1.0 - Phi(z1));
                break;
            }
            default: break;
        }
    }
    glm::ivec2 period() const { return varying ? d->period : glm::ivec2(1, 1); }
    double operator()(glm::ivec2 cell, glm::vec2 local) const {
        return varying ? double(eval_density(*tex, *d, cell_size, cell, local)) : constant;
    }
};

int lcm_int(long a, long b, bool& overflow) {
    const long l = a / std::gcd(a, b) * b;
    if (l > (1L << 24)) {
        overflow = true;
        return 1 << 24;
    }
    return static_cast<int>(l);
}

// Per-pixel model of the impulse intensity over one period (or a subsample of cells).
struct PixelModel {
    bool point = false;               // jitter 0: one point sample per sub-cell, no pixel filter
    bool full = true;                 // the image covers a whole period (else a subsample of cells)
    int s = 1;                        // boxes per cell per axis
    int m = 1;                        // pixels per box slot (sub-cell) per axis
    int H = 1;                        // pixels per cell per axis
    double h = 1.0;                   // pixel size, cells
    double lambda_box = 1.0;          // impulses per box before the density test
    std::vector<int> cells_x, cells_y;// cell coordinates covered (whole period: 0..P-1)
    int Nx = 1, Ny = 1;               // image size
    std::vector<double> cov;          // per pixel of a slot: coverage weight (sums to 1 over the slot)
    std::vector<double> lo, hi;       // per pixel of a slot: covered extent, slot units [0, 1]
    int first = 0, nb = 1;            // pixels of a slot with cov > 0: [first, first + nb)
    std::vector<double> d, dsel;      // per image pixel: density, selection density
};

// Channels: the kernel mixes the intensity is split into.
struct Channel {
    std::vector<std::pair<int, double>> mix;  // (kernel, probability)
};

// Fills the density images of `pm` (coverage and pixel extents already set): d = the pixel's
// average density, dsel such that d x dsel = the pixel's average of d x d_sel. Pixels are sampled
// at their centre; a pixel whose centre value differs from a 4-neighbour's by more than
// kEdgeContrast (a shape edge or a steep ramp) is averaged over kEdgeSamples^2 points instead.
constexpr double kEdgeContrast = 0.01;
constexpr int kEdgeSamples = 4;
void sample_densities(PixelModel& pm, const DensityView& dens, const DensityView* sel) {
    pm.Nx = static_cast<int>(pm.cells_x.size()) * pm.H;
    pm.Ny = static_cast<int>(pm.cells_y.size()) * pm.H;
    const size_t n = static_cast<size_t>(pm.Nx) * static_cast<size_t>(pm.Ny);
    pm.d.assign(n, 0.0);
    pm.dsel.assign(sel ? n : 0, 0.0);
    const auto covered = [&](int X, int Y) {
        return pm.cov[static_cast<size_t>((X % pm.H) % pm.m)] > 0.0 && pm.cov[static_cast<size_t>((Y % pm.H) % pm.m)] > 0.0;
    };
    // Density (and d x d_sel) at fractions (fx, fy) of pixel (X, Y)'s covered extent.
    const auto at = [&](int X, int Y, double fx, double fy, double& dv, double& dsv) {
        const int cx = pm.cells_x[static_cast<size_t>(X / pm.H)], cy = pm.cells_y[static_cast<size_t>(Y / pm.H)];
        const int jx = X % pm.H, jy = Y % pm.H;
        const size_t px = static_cast<size_t>(jx % pm.m), py = static_cast<size_t>(jy % pm.m);
        const double sx = pm.lo[px] + fx * (pm.hi[px] - pm.lo[px]), sy = pm.lo[py] + fy * (pm.hi[py] - pm.lo[py]);
        const glm::vec2 local(static_cast<float>((jx / pm.m + sx) / pm.s), static_cast<float>((jy / pm.m + sy) / pm.s));
        dv = dens(glm::ivec2(cx, cy), local);
        dsv = sel ? dv * (*sel)(glm::ivec2(cx, cy), local) : 0.0;
    };
    std::vector<double> cd(n, 0.0), cs(sel ? n : 0, 0.0);
    for (int Y = 0; Y < pm.Ny; ++Y)
        for (int X = 0; X < pm.Nx; ++X) {
            if (!covered(X, Y)) continue;
            const size_t o = static_cast<size_t>(Y) * static_cast<size_t>(pm.Nx) + static_cast<size_t>(X);
            double dv, dsv;
            at(X, Y, 0.5, 0.5, dv, dsv);
            cd[o] = dv;
            if (sel) cs[o] = dv > 0.0 ? dsv / dv : (*sel)(glm::ivec2(pm.cells_x[static_cast<size_t>(X / pm.H)], pm.cells_y[static_cast<size_t>(Y / pm.H)]), glm::vec2(0.f));
        }
    for (int Y = 0; Y < pm.Ny; ++Y)
        for (int X = 0; X < pm.Nx; ++X) {
            if (!covered(X, Y)) continue;
            const size_t o = static_cast<size_t>(Y) * static_cast<size_t>(pm.Nx) + static_cast<size_t>(X);
            bool edge = false;
            const int nb[4][2] = {{X - 1, Y}, {X + 1, Y}, {X, Y - 1}, {X, Y + 1}};
            for (const auto& q : nb) {
                const int qx = pm.full ? (q[0] + pm.Nx) % pm.Nx : q[0], qy = pm.full ? (q[1] + pm.Ny) % pm.Ny : q[1];
                if (qx < 0 || qy < 0 || qx >= pm.Nx || qy >= pm.Ny || !covered(qx, qy)) continue;
                const size_t oq = static_cast<size_t>(qy) * static_cast<size_t>(pm.Nx) + static_cast<size_t>(qx);
                if (std::fabs(cd[oq] - cd[o]) > kEdgeContrast || (sel && std::fabs(cs[oq] - cs[o]) > kEdgeContrast)) edge = true;
            }
            if (!edge || pm.point) {
                pm.d[o] = cd[o];
                if (sel) pm.dsel[o] = cs[o];
                continue;
            }
            double sd = 0.0, ss = 0.0;
            for (int b = 0; b < kEdgeSamples; ++b)
                for (int a = 0; a < kEdgeSamples; ++a) {
                    double dv, dsv;
                    at(X, Y, (a + 0.5) / kEdgeSamples, (b + 0.5) / kEdgeSamples, dv, dsv);
                    sd += dv;
                    ss += dsv;
                }
            pm.d[o] = sd / (kEdgeSamples * kEdgeSamples);
            if (sel) pm.dsel[o] = sd > 0.0 ? ss / sd : cs[o];
        }
}

// DFT (complex, full) of a real Ny x Nx image.
void dft_real(const std::vector<double>& img, int nx, int ny, std::vector<cplx>& out) {
    cv::Mat src(ny, nx, CV_64F, const_cast<double*>(img.data()));
    cv::Mat dst;
    cv::dft(src, dst, cv::DFT_COMPLEX_OUTPUT);
    out.resize(static_cast<size_t>(nx) * static_cast<size_t>(ny));
    for (int y = 0; y < ny; ++y) {
        const cv::Vec2d* row = dst.ptr<cv::Vec2d>(y);
        for (int x = 0; x < nx; ++x) out[static_cast<size_t>(y) * static_cast<size_t>(nx) + static_cast<size_t>(x)] = cplx(row[x][0], row[x][1]);
    }
}

int pmod(int a, int n) {
    const int r = a % n;
    return r < 0 ? r + n : r;
}

// ---- The shared context of one spot layer's moments ----

// What the terms of one spot layer share: the impulse model, the kernel channels, the density
// sources and their period, and the pixel model of the intensity. Built in that order by
// spot_moments(); each term reads it and adds to `res`.
struct SpotContext {
    const CompiledTexture& tex;
    const CSpot& sp;
    LayerMoments res;
    // Impulses and weights.
    bool jittered = false;
    int s = 1;                        // sub-cells per cell per axis (1 for Poisson)
    double jit = 1.0;                 // jitter (1 for Poisson)
    double lambda_box = 1.0;          // impulses per box before the density test
    double ew = 0.0, ew2 = 0.0;       // E[w], E[w^2]
    double es2 = 1.0;                 // E[s^2]
    // Kernel channels.
    KernelSelectMode mode = KernelSelectMode::Cell;
    int nk = 0;                       // kernels in the bank
    std::vector<Channel> ch;
    int nch = 0;
    // Density sources and period.
    bool sel_mode = false;            // kernel selection by density: two channels split by d_sel
    DensityView dens, sel;
    bool varying = false;             // rho varies within a cell (profile or image density)
    bool overflow = false;            // the period does not fit in 2^24 cells
    glm::ivec2 P{1, 1};               // period, cells
    // Pixel model.
    PixelModel pm;
    bool aligned = true;              // box edges on pixel edges (else pixel coverage: inexact)
    int ncx = 0, ncy = 0;             // cells of the image per axis
    double ncells = 0.0;
    // Campbell term.
    double rho_tot = 0.0;             // sum_kappa rho_bar_kappa
    double A = 0.0;

    SpotContext(const CompiledTexture& t, const CSpot& spot) : tex(t), sp(spot) {}

    size_t pixel(int X, int Y) const {
        return static_cast<size_t>(Y) * static_cast<size_t>(pm.Nx) + static_cast<size_t>(X);
    }
    // Cell mode: the channel (kernel grid class) of image cell (ix, iy).
    int channel_of_cell(int ix, int iy) const {
        return pmod(pm.cells_x[static_cast<size_t>(ix)], sp.grid.x) + sp.grid.x * pmod(pm.cells_y[static_cast<size_t>(iy)], sp.grid.y);
    }
    // Pixel mass of channel c (impulses), from the density images.
    double mass(int X, int Y, int c) const {
        const size_t o = pixel(X, Y);
        const double w = pm.lambda_box * pm.cov[static_cast<size_t>((X % pm.H) % pm.m)] *
                         pm.cov[static_cast<size_t>((Y % pm.H) % pm.m)] * pm.d[o];
        if (w == 0.0) return 0.0;
        switch (mode) {
            case KernelSelectMode::Cell: return channel_of_cell(X / pm.H, Y / pm.H) == c ? w : 0.0;
            case KernelSelectMode::Random: return w;
            case KernelSelectMode::Density: return c == 0 ? w * pm.dsel[o] : w * (1.0 - pm.dsel[o]);
        }
        return w;
    }
    // Image of channel c's pixel masses; returns its sum.
    double channel_image(int c, std::vector<double>& img) const {
        img.assign(static_cast<size_t>(pm.Nx) * static_cast<size_t>(pm.Ny), 0.0);
        double sum = 0.0;
        for (int iy = 0; iy < ncy; ++iy)
            for (int ix = 0; ix < ncx; ++ix) {
                if (mode == KernelSelectMode::Cell && channel_of_cell(ix, iy) != c) continue;
                for (int Y = iy * pm.H; Y < (iy + 1) * pm.H; ++Y) {
                    const double cy = pm.lambda_box * pm.cov[static_cast<size_t>((Y % pm.H) % pm.m)];
                    if (cy == 0.0) continue;
                    for (int X = ix * pm.H; X < (ix + 1) * pm.H; ++X) {
                        const size_t o = pixel(X, Y);
                        double v = cy * pm.cov[static_cast<size_t>((X % pm.H) % pm.m)] * pm.d[o];
                        if (mode == KernelSelectMode::Density) v *= c == 0 ? pm.dsel[o] : 1.0 - pm.dsel[o];
                        img[o] = v;
                        sum += v;
                    }
                }
            }
        return sum;
    }
};

// ---- Impulses: count per box, weight and scale moments ----
void impulse_model(SpotContext& x) {
    const CSpot& sp = x.sp;
    x.jittered = sp.distribution == static_cast<int>(DistributionType::Jittered);
    x.s = x.jittered ? sp.subdivisions : 1;
    x.jit = x.jittered ? double(sp.jitter) : 1.0;
    x.lambda_box = 1.0;
    if (!x.jittered) {
        // Mean of the tabulated distribution (equals the Poisson mean to 2^-32).
        const double two32 = 4294967296.0;
        x.lambda_box = sp.poisson_lo;
        for (uint32_t t : sp.poisson_table) x.lambda_box += 1.0 - t / two32;  // E[N] = lo + sum P(N > lo + k)
        // Drawn in the impulse window only: the density is 0 outside it, so the kept impulses are those
        // of a Poisson process of this intensity over the whole cell (docs/model.md section 3).
        x.lambda_box /= static_cast<double>(sp.window_span.x) * static_cast<double>(sp.window_span.y);
    }
    x.res.impulses_per_cell = x.jittered ? double(x.s) * x.s : x.lambda_box;
    weight_moments(sp.weights, x.ew, x.ew2);
    x.es2 = expected_scale_sq(sp.scale);
    if (sp.scale.layer >= 0 || sp.rotation.layer >= 0) x.res.exact = false;
    for (const CGaussian& g : sp.gaussians)
        if (!well_conditioned(g)) x.res.exact = false;
}

// ---- Kernel channels ----
void kernel_channels(SpotContext& x) {
    const CSpot& sp = x.sp;
    x.nk = static_cast<int>(sp.kernels.size());
    x.mode = static_cast<KernelSelectMode>(sp.select_mode);
    const int nk = x.nk;
    std::vector<Channel>& ch = x.ch;
    if (x.mode == KernelSelectMode::Cell) {
        const int nc = sp.grid.x * sp.grid.y;
        for (int c = 0; c < nc; ++c) ch.push_back(Channel{{{std::min(c, nk - 1), 1.0}}});
    } else if (x.mode == KernelSelectMode::Random) {
        Channel c;
        for (int k = 0; k < nk; ++k)
            c.mix.emplace_back(k, rand_index_probability(static_cast<uint32_t>(k), static_cast<uint32_t>(nk)));
        ch.push_back(c);
    } else {
        ch.push_back(Channel{{{0, 1.0}}});
        ch.push_back(Channel{{{std::min(1, nk - 1), 1.0}}});
    }
    x.nch = static_cast<int>(ch.size());
}

// ---- Density sources and period ----
void density_and_period(SpotContext& x) {
    const CSpot& sp = x.sp;
    x.sel_mode = x.mode == KernelSelectMode::Density;
    bool unused_exact = true;
    x.dens = DensityView(x.tex, sp.density, sp.cell_size, x.res.exact);
    x.sel = DensityView(x.tex, sp.select_density, sp.cell_size, x.sel_mode ? x.res.exact : unused_exact);
    x.varying = x.dens.varying || (x.sel_mode && x.sel.varying);
    x.overflow = false;
    x.P = glm::ivec2(1, 1);
    for (int a = 0; a < 2; ++a) {
        x.P[a] = lcm_int(x.P[a], x.dens.period()[a], x.overflow);
        if (x.sel_mode) x.P[a] = lcm_int(x.P[a], x.sel.period()[a], x.overflow);
        if (x.mode == KernelSelectMode::Cell) x.P[a] = lcm_int(x.P[a], sp.grid[a], x.overflow);
    }
}

// ---- Pixel model: resolution, cells covered, jitter-box coverage, densities ----

// Pixels per cell and per slot, and the cells the image covers (a whole period, or a subsample).
void pixel_resolution(SpotContext& x) {
    const CSpot& sp = x.sp;
    PixelModel& pm = x.pm;
    const glm::ivec2 P = x.P;
    const double jit = x.jit;
    pm.s = x.s;
    pm.lambda_box = x.lambda_box;
    int h_target = 1;
    if (x.varying) {
        h_target = kDensityPixelsPerCell;
        for (const CDensity* d : {&sp.density, x.sel_mode ? &sp.select_density : &sp.density})
            if (d->type == CDensity::Image)
                for (int a = 0; a < 2; ++a)
                    h_target = std::max(h_target, 4 * ((d->size[a] + d->period[a] - 1) / d->period[a]));
    }
    x.aligned = true;
    if (x.jittered && jit == 0.0) {
        pm.point = true;
        pm.m = 1;
    } else {
        // Box edges on pixel edges: the smallest m >= m_min (up to 2 m_min for a varying density,
        // whose pixel count dominates the cost, else up to 72) with m (1 - jitter) / 2 an integer;
        // failing that, pixel coverage at m_min (at least 32 pixels per slot for a constant density).
        const int m_min = std::max(1, (h_target + x.s - 1) / x.s);
        int m = 0;
        for (int c = m_min; c <= (x.varying ? 2 * m_min : 72) && m == 0; ++c) {
            const double e0 = c * (1.0 - jit) * 0.5;
            if (std::fabs(e0 - std::round(e0)) < 1e-4) m = c;
        }
        if (m == 0) {
            x.aligned = false;
            m = x.varying ? m_min : std::max(m_min, 32);
        }
        pm.m = m;
    }
    pm.H = pm.s * pm.m;
    // Fit the image in the pixel budget: lower the resolution (keeping the box edges on pixel edges),
    // else subsample the cells.
    // (With non-zero-mean weights the mean-field term takes one DFT of the image per channel.)
    const double pixel_budget = x.ew != 0.0 ? std::min<double>(kMaxPixels, kMaxFftWork / x.nch) : double(kMaxPixels);
    while (double(P.x) * P.y * pm.H * pm.H > pixel_budget && pm.m > 1) {
        int m = 0;
        for (int c = pm.m - 1; c >= 1 && m == 0; --c) {
            const double e0 = c * (1.0 - jit) * 0.5;
            if (!x.aligned || std::fabs(e0 - std::round(e0)) < 1e-4) m = c;
        }
        if (m == 0 || pm.s * m < std::min(8, h_target)) break;
        pm.m = m;
        pm.H = pm.s * m;
    }
    if (x.overflow || double(P.x) * P.y * pm.H * pm.H > pixel_budget) {
        pm.full = false;
        x.res.exact = false;
        const int nx = std::min(P.x, 64), ny = std::min(P.y, 64);
        while (double(nx) * ny * pm.H * pm.H > pixel_budget && pm.m > 1) {
            pm.m = std::max(1, pm.m / 2);
            pm.H = pm.s * pm.m;
            x.aligned = false;
        }
        for (int i = 0; i < nx; ++i) pm.cells_x.push_back(static_cast<int>(static_cast<long>(i) * P.x / nx));
        for (int i = 0; i < ny; ++i) pm.cells_y.push_back(static_cast<int>(static_cast<long>(i) * P.y / ny));
    } else {
        for (int i = 0; i < P.x; ++i) pm.cells_x.push_back(i);
        for (int i = 0; i < P.y; ++i) pm.cells_y.push_back(i);
    }
    pm.h = 1.0 / pm.H;
}

// Coverage of the jitter box [m (1 - jit) / 2, m (1 + jit) / 2] by the pixels of a slot.
void box_coverage(PixelModel& pm, double jit) {
    pm.cov.assign(static_cast<size_t>(pm.m), 0.0);
    pm.lo.assign(static_cast<size_t>(pm.m), 0.0);
    pm.hi.assign(static_cast<size_t>(pm.m), 0.0);
    if (pm.point) {
        pm.cov[0] = 1.0;
        pm.lo[0] = pm.hi[0] = 0.5;
        pm.first = 0;
        pm.nb = 1;
        return;
    }
    const double e0 = pm.m * (1.0 - jit) * 0.5, e1 = pm.m * (1.0 + jit) * 0.5;
    double tot = 0.0;
    pm.first = -1;
    for (int j = 0; j < pm.m; ++j) {
        const double lo = std::max<double>(j, e0), hi = std::min<double>(j + 1, e1);
        const double c = std::max(0.0, hi - lo);
        pm.cov[static_cast<size_t>(j)] = c < 1e-9 ? 0.0 : c;
        pm.lo[static_cast<size_t>(j)] = lo / pm.m;
        pm.hi[static_cast<size_t>(j)] = std::max(lo, hi) / pm.m;
        if (pm.cov[static_cast<size_t>(j)] > 0.0) {
            if (pm.first < 0) pm.first = j;
            pm.nb = j - pm.first + 1;
        }
        tot += pm.cov[static_cast<size_t>(j)];
    }
    for (double& c : pm.cov) c /= tot;
}

void pixel_model(SpotContext& x) {
    pixel_resolution(x);
    box_coverage(x.pm, x.jit);
    sample_densities(x.pm, x.dens, x.sel_mode ? &x.sel : nullptr);
    x.ncx = static_cast<int>(x.pm.cells_x.size());
    x.ncy = static_cast<int>(x.pm.cells_y.size());
    x.ncells = double(x.ncx) * x.ncy;
}

// ---- rho_bar per channel, kernel integrals: the mean and the Campbell term A ----
void campbell_term(SpotContext& x) {
    const CSpot& sp = x.sp;
    const PixelModel& pm = x.pm;
    const int nch = x.nch, nk = x.nk;
    std::vector<double> rho_bar(static_cast<size_t>(nch), 0.0);
    for (int Y = 0; Y < pm.Ny; ++Y)
        for (int X = 0; X < pm.Nx; ++X) {
            if (x.mode == KernelSelectMode::Cell) {
                const int c = x.channel_of_cell(X / pm.H, Y / pm.H);
                rho_bar[static_cast<size_t>(c)] += x.mass(X, Y, c);
            } else {
                for (int c = 0; c < nch; ++c) rho_bar[static_cast<size_t>(c)] += x.mass(X, Y, c);
            }
        }
    for (double& r : rho_bar) r /= x.ncells;
    std::vector<double> ik(static_cast<size_t>(nk), -1.0), ik2(static_cast<size_t>(nk), -1.0), evals(static_cast<size_t>(nk), 0.0);
    double rho_tot = 0.0, mean_k = 0.0, mean_k2 = 0.0, mean_evals = 0.0;
    for (int c = 0; c < nch; ++c) {
        for (const auto& [k, p] : x.ch[static_cast<size_t>(c)].mix) {
            if (ik[static_cast<size_t>(k)] < 0.0) {
                ik[static_cast<size_t>(k)] = kernel_integral(sp, k);
                ik2[static_cast<size_t>(k)] = kernel_integral_sq(sp, k);
                const CKernel& kr = sp.kernels[static_cast<size_t>(k)];
                for (int i = kr.first; i < kr.first + kr.count; ++i) {
                    double sxx, sxy, syy;
                    covariance(sp.gaussians[static_cast<size_t>(i)], sxx, sxy, syy);
                    evals[static_cast<size_t>(k)] += kPi * std::sqrt(sxx * syy - sxy * sxy) * sp.m_max;
                }
            }
            const double r = rho_bar[static_cast<size_t>(c)] * p;
            rho_tot += r;
            mean_k += r * ik[static_cast<size_t>(k)];
            mean_k2 += r * ik2[static_cast<size_t>(k)];
            mean_evals += r * evals[static_cast<size_t>(k)];
        }
    }
    LayerMoments& res = x.res;
    res.keep_fraction = res.impulses_per_cell > 0.0 ? rho_tot / res.impulses_per_cell : 0.0;
    if (rho_tot > 0.0) {
        res.kernel_integral = x.es2 * mean_k / rho_tot;
        res.kernel_integral_sq = x.es2 * mean_k2 / rho_tot;
    }
    res.gaussian_evals = x.es2 * mean_evals;
    res.mean = x.ew * x.es2 * mean_k;
    x.A = x.ew2 * x.es2 * mean_k2;
    x.rho_tot = rho_tot;
}

// ---- Terms of non-zero-mean weights: B (mean field) and C (jittered) ----

// The channels' kernels in the frequency domain, over the rotation / scale quadrature nodes.
struct FrequencyModel {
    const SpotContext& x;
    const RadialFT& G;
    std::vector<Node> rot, scl;
    // Extents and work sums over every channel (work on a lattice = area / (dfx dfy) + rows + count).
    double ext_x = 0.0, ext_y = 0.0, area_sum = 0.0, rows_sum = 0.0, count = 0.0;

    // The kernel of channel c in the frequency domain: its Gaussians over the rotation / scale nodes.
    void expand(int c, std::vector<FGauss>& out) const {
        out.clear();
        for (const auto& [k, p] : x.ch[static_cast<size_t>(c)].mix)
            for (const Node& r : rot)
                for (const Node& sc : scl) add_fgauss(x.sp, k, p * r.weight * sc.weight, r.value, sc.value, G.t_cut, out);
    }
    // The lattice of spacing (dfx, dfy) holding every channel's ellipses; false past the work budget.
    bool lattice_for(double dfx, double dfy, Lattice& lat) const {
        lat.dfx = dfx;
        lat.dfy = dfy;
        const double work = area_sum / (dfx * dfy) + rows_sum / dfy + count;
        const double ux = std::ceil(ext_x / dfx), uy = std::ceil(ext_y / dfy);
        if (work > kMaxLatticeWork || (2.0 * ux + 1.0) * (2.0 * uy + 1.0) > kMaxLatticePoints) return false;
        lat.ux = static_cast<int>(ux);
        lat.uy = static_cast<int>(uy);
        return true;
    }
    // S_h(f)^2: the pixel filter (1 for point samples).
    double S2(double fx, double fy) const {
        if (x.pm.point) return 1.0;
        const double v = sinc(x.pm.h * fx) * sinc(x.pm.h * fy);
        return v * v;
    }
};

FrequencyModel frequency_model(SpotContext& x) {
    const CSpot& sp = x.sp;
    FrequencyModel fm{x, radial_ft(sp), {{double(sp.rotation.min), 1.0}}, {{double(sp.scale.min), 1.0}}};
    if (sp.rotation.range != 0.f) {
        x.res.exact = false;
        fm.rot.clear();
        for (int j = 0; j < kRotationNodes; ++j)
            fm.rot.push_back({sp.rotation.min + sp.rotation.range * (j + 0.5) / kRotationNodes, 1.0 / kRotationNodes});
    }
    if (sp.scale.range != 0.f) {
        x.res.exact = false;
        std::vector<double> xs, ws;
        gauss_legendre01(kScaleNodes, xs, ws);
        fm.scl.clear();
        for (size_t j = 0; j < xs.size(); ++j) fm.scl.push_back({sp.scale.min + sp.scale.range * xs[j], ws[j]});
    }
    std::vector<FGauss> gs;
    for (int c = 0; c < x.nch; ++c) {
        fm.expand(c, gs);
        for (const FGauss& g : gs) {
            fm.ext_x = std::max(fm.ext_x, g.ext_x);
            fm.ext_y = std::max(fm.ext_y, g.ext_y);
            fm.area_sum += kPi * fm.G.t_cut / std::sqrt(g.sxx * g.syy - g.sxy * g.sxy);
            fm.rows_sum += 2.0 * g.ext_y;
            fm.count += 1.0;
        }
    }
    return fm;
}

// B: spatial variance of the mean field over a period.
double mean_field_term(SpotContext& x, const FrequencyModel& fm) {
    const PixelModel& pm = x.pm;
    const glm::ivec2 P = x.P;
    const int nch = x.nch;
    const bool rho_constant = !x.varying && nch == 1 && (!x.jittered || (x.jit == 1.0 && x.aligned));
    double B = 0.0;
    Lattice lat;
    if (rho_constant) return 0.0;  // exactly
    if (!pm.full || !fm.lattice_for(1.0 / P.x, 1.0 / P.y, lat) || double(nch) * pm.Nx * pm.Ny > kMaxFftWork) {
        x.res.exact = false;
        return 0.0;
    }
    std::vector<cplx> msum(lat.size(), 0.0), kbuf(lat.size());
    std::vector<double> img;
    std::vector<cplx> X;
    std::vector<FGauss> gs;
    for (int c = 0; c < nch; ++c) {
        if (x.channel_image(c, img) == 0.0) continue;
        dft_real(img, pm.Nx, pm.Ny, X);
        fm.expand(c, gs);
        std::fill(kbuf.begin(), kbuf.end(), cplx(0.0));
        add_ft(gs, fm.G, lat, kbuf.data());
        for (int v = -lat.uy; v <= lat.uy; ++v) {
            const cplx* xrow = X.data() + static_cast<size_t>(pmod(v, pm.Ny)) * static_cast<size_t>(pm.Nx);
            for (int u = -lat.ux; u <= lat.ux; ++u) {
                const size_t o = lat.index(u, v);
                if (kbuf[o] != 0.0) msum[o] += xrow[pmod(u, pm.Nx)] * kbuf[o];
            }
        }
    }
    for (int v = -lat.uy; v <= lat.uy; ++v)
        for (int u = -lat.ux; u <= lat.ux; ++u) {
            if (u == 0 && v == 0) continue;
            B += fm.S2(u * lat.dfx, v * lat.dfy) * std::norm(msum[lat.index(u, v)]);
        }
    B *= x.ew * x.ew / (double(P.x) * P.y * double(P.x) * P.y);
    return B;
}

// The jitter boxes of the C term on an N x N pixel lattice (period L = N h): the folded kernel
// spectra W, the canonical box's DFT, and the per-box sums.
struct BoxSums {
    const SpotContext& x;
    const FrequencyModel& fm;
    int N = 0;
    size_t nn = 0;
    double L = 0.0;
    Lattice lat;
    std::vector<cplx> Xc;    // DFT of the canonical box (the coverage pattern, unit mass)
    bool direct = false;     // small boxes: sums in space rather than by a DFT per box

    BoxSums(const SpotContext& ctx, const FrequencyModel& f, int n, const Lattice& l)
        : x(ctx), fm(f), N(n), nn(static_cast<size_t>(n) * static_cast<size_t>(n)), L(n * ctx.pm.h), lat(l) {
        // A box of varying density: sum_u |X|^2 W by its DFT, or, for small boxes, the same sum in
        // space, sum_{p,q} w_p w_q Re(DFT(W))(p - q) (nb^4 terms).
        direct = std::pow(double(x.pm.nb), 4.0) <= 2.0 * double(nn);
    }
    size_t at(int u, int v) const { return static_cast<size_t>(v) * static_cast<size_t>(N) + static_cast<size_t>(u); }

    // W_c(u) = sum over the lattice points f = u mod N of S_h(f)^2 |k~_c^(f)|^2; K = k~_c^ on the lattice.
    void fold(int c, std::vector<cplx>& K, std::vector<double>& W) const {
        std::vector<FGauss> gs;
        fm.expand(c, gs);
        std::fill(K.begin(), K.end(), cplx(0.0));
        add_ft(gs, fm.G, lat, K.data());
        std::fill(W.begin(), W.end(), 0.0);
        for (int v = -lat.uy; v <= lat.uy; ++v)
            for (int u = -lat.ux; u <= lat.ux; ++u) {
                const size_t o = lat.index(u, v);
                if (K[o] == 0.0) continue;
                W[at(pmod(u, N), pmod(v, N))] += fm.S2(u * lat.dfx, v * lat.dfy) * std::norm(K[o]);
            }
    }
    double dot(const std::vector<cplx>& X, const std::vector<double>& W) const {
        double q = 0.0;
        for (size_t o = 0; o < nn; ++o) q += std::norm(X[o]) * W[o];
        return q;
    }
    // Box (ix, iy, kx, ky): first pixel, and whether its densities are uniform.
    bool box_origin(int ix, int iy, int kx, int ky, size_t& o0) const {
        const PixelModel& pm = x.pm;
        const int X0p = ix * pm.H + kx * pm.m + pm.first, Y0p = iy * pm.H + ky * pm.m + pm.first;
        o0 = static_cast<size_t>(Y0p) * static_cast<size_t>(pm.Nx) + static_cast<size_t>(X0p);
        for (int y = 0; y < pm.nb; ++y)
            for (int xx = 0; xx < pm.nb; ++xx) {
                const size_t o = o0 + static_cast<size_t>(y) * static_cast<size_t>(pm.Nx) + static_cast<size_t>(xx);
                if (pm.d[o] != pm.d[o0] || (x.sel_mode && pm.dsel[o] != pm.dsel[o0])) return false;
            }
        return true;
    }
    // The box's pixel masses (times d_sel, or 1 - d_sel, for the density mode's channels).
    void box_masses(size_t o0, int which, std::vector<double>& b) const {
        const PixelModel& pm = x.pm;
        std::fill(b.begin(), b.end(), 0.0);
        for (int y = 0; y < pm.nb; ++y)
            for (int xx = 0; xx < pm.nb; ++xx) {
                const size_t o = o0 + static_cast<size_t>(y) * static_cast<size_t>(pm.Nx) + static_cast<size_t>(xx);
                double w = pm.lambda_box * pm.cov[static_cast<size_t>(pm.first + xx)] * pm.cov[static_cast<size_t>(pm.first + y)] * pm.d[o];
                if (which == 0) w *= pm.dsel[o];
                if (which == 1) w *= 1.0 - pm.dsel[o];
                b[at(xx, y)] = w;
            }
    }
    // A = Re(DFT(Wc)): the spatial autocorrelation table of the direct sums.
    void autocorr_table(const std::vector<cplx>& Wc, std::vector<double>& A) const {
        cv::Mat src(N, N, CV_64FC2, const_cast<cplx*>(Wc.data()));
        cv::Mat dst;
        cv::dft(src, dst);
        A.resize(nn);
        for (int y = 0; y < N; ++y) {
            const cv::Vec2d* row = dst.ptr<cv::Vec2d>(y);
            for (int xx = 0; xx < N; ++xx) A[at(xx, y)] = row[xx][0];
        }
    }
    void real_table(const std::vector<double>& W, std::vector<double>& A) const {
        std::vector<cplx> Wc(W.begin(), W.end());
        autocorr_table(Wc, A);
    }
    // sum_{p,q} a_p b_q A(p - q) over the nb x nb box arrays a, b (row stride N).
    double quad(const std::vector<double>& a, const std::vector<double>& b, const std::vector<double>& A) const {
        const int nb = x.pm.nb;
        double q = 0.0;
        for (int py = 0; py < nb; ++py)
            for (int px = 0; px < nb; ++px) {
                const double ap = a[at(px, py)];
                if (ap == 0.0) continue;
                double t = 0.0;
                for (int qy = 0; qy < nb; ++qy) {
                    const double* arow = A.data() + static_cast<size_t>(pmod(py - qy, N)) * static_cast<size_t>(N);
                    const double* brow = b.data() + static_cast<size_t>(qy) * static_cast<size_t>(N);
                    for (int qx = 0; qx < nb; ++qx) t += brow[qx] * arow[px >= qx ? px - qx : px - qx + N];
                }
                q += ap * t;
            }
        return q;
    }
};

// C, cell and random modes: channel by channel (sum over the boxes of int phi_i^2, before scaling).
double box_sum_by_channel(const BoxSums& bs) {
    const SpotContext& x = bs.x;
    const PixelModel& pm = x.pm;
    std::vector<cplx> K0(bs.lat.size()), X0;
    std::vector<double> W0(bs.nn), A0, b0(bs.nn, 0.0);
    double csum = 0.0;
    for (int c = 0; c < x.nch; ++c) {
        bool any = false;
        for (int iy = 0; iy < x.ncy && !any; ++iy)
            for (int ix = 0; ix < x.ncx && !any; ++ix) any = x.mode != KernelSelectMode::Cell || x.channel_of_cell(ix, iy) == c;
        if (!any) continue;
        bs.fold(c, K0, W0);
        const double qc = bs.dot(bs.Xc, W0);
        bool have_table = false;
        for (int iy = 0; iy < x.ncy; ++iy)
            for (int ix = 0; ix < x.ncx; ++ix) {
                if (x.mode == KernelSelectMode::Cell && x.channel_of_cell(ix, iy) != c) continue;
                for (int ky = 0; ky < x.s; ++ky)
                    for (int kx = 0; kx < x.s; ++kx) {
                        size_t o0;
                        if (bs.box_origin(ix, iy, kx, ky, o0)) {
                            const double w = pm.lambda_box * pm.d[o0];
                            csum += w * w * qc;
                            continue;
                        }
                        bs.box_masses(o0, -1, b0);
                        if (bs.direct) {
                            if (!have_table) bs.real_table(W0, A0);
                            have_table = true;
                            csum += bs.quad(b0, b0, A0);
                        } else {
                            dft_real(b0, bs.N, bs.N, X0);
                            csum += bs.dot(X0, W0);
                        }
                    }
            }
    }
    return csum;
}

// C, density mode: its two channels together, with their cross term.
double box_sum_density_pair(const BoxSums& bs) {
    const SpotContext& x = bs.x;
    const PixelModel& pm = x.pm;
    const Lattice& lat = bs.lat;
    const size_t nn = bs.nn;
    const int N = bs.N;
    std::vector<cplx> K0(lat.size()), K1(lat.size(), cplx(0.0)), W01(nn, cplx(0.0)), X0, X1;
    std::vector<double> W0(nn), W1(nn, 0.0), A0, A1, A01, b0(nn, 0.0), b1(nn, 0.0);
    bs.fold(0, K0, W0);
    bs.fold(1, K1, W1);
    for (int v = -lat.uy; v <= lat.uy; ++v)
        for (int u = -lat.ux; u <= lat.ux; ++u) {
            const size_t o = lat.index(u, v);
            W01[bs.at(pmod(u, N), pmod(v, N))] += bs.fm.S2(u * lat.dfx, v * lat.dfy) * K0[o] * std::conj(K1[o]);
        }
    const double q0 = bs.dot(bs.Xc, W0), q1 = bs.dot(bs.Xc, W1);
    double q01 = 0.0;
    for (size_t o = 0; o < nn; ++o) q01 += std::norm(bs.Xc[o]) * W01[o].real();
    if (bs.direct) {
        bs.real_table(W0, A0);
        bs.real_table(W1, A1);
        bs.autocorr_table(W01, A01);
    }
    double csum = 0.0;
    for (int iy = 0; iy < x.ncy; ++iy)
        for (int ix = 0; ix < x.ncx; ++ix)
            for (int ky = 0; ky < x.s; ++ky)
                for (int kx = 0; kx < x.s; ++kx) {
                    size_t o0;
                    if (bs.box_origin(ix, iy, kx, ky, o0)) {
                        const double w = pm.lambda_box * pm.d[o0], w0 = w * pm.dsel[o0], w1 = w * (1.0 - pm.dsel[o0]);
                        csum += w0 * w0 * q0 + w1 * w1 * q1 + 2.0 * w0 * w1 * q01;
                        continue;
                    }
                    bs.box_masses(o0, 0, b0);
                    bs.box_masses(o0, 1, b1);
                    if (bs.direct) {
                        csum += bs.quad(b0, b0, A0) + bs.quad(b1, b1, A1) + 2.0 * bs.quad(b0, b1, A01);
                    } else {
                        dft_real(b0, N, N, X0);
                        dft_real(b1, N, N, X1);
                        double q = bs.dot(X0, W0) + bs.dot(X1, W1);
                        for (size_t o = 0; o < nn; ++o) q += 2.0 * (X0[o] * std::conj(X1[o]) * W01[o]).real();
                        csum += q;
                    }
                }
    return csum;
}

// C: sum over the boxes of a period of the squared expected contribution of one impulse,
// channel by channel (the density mode's two channels together, with their cross term).
double jitter_term(SpotContext& x, const FrequencyModel& fm) {
    if (!x.jittered) return 0.0;  // Poisson: no C term
    const PixelModel& pm = x.pm;
    const int need = pm.nb + static_cast<int>(std::ceil(2.0 * (double(x.sp.support) + kLatticeMargin) / pm.h)) + 1;
    const int N = cv::getOptimalDFTSize(need);
    const double L = N * pm.h;
    Lattice lat;
    if (!fm.lattice_for(1.0 / L, 1.0 / L, lat) || double(N) * N > kMaxPixels) {
        x.res.exact = false;
        return 0.0;
    }
    BoxSums bs(x, fm, N, lat);
    // Canonical box: the coverage pattern with unit mass; Q = L^-2 sum |X|^2 W for it.
    std::vector<double> b0(bs.nn, 0.0);
    for (int y = 0; y < pm.nb; ++y)
        for (int xx = 0; xx < pm.nb; ++xx)
            b0[bs.at(xx, y)] = pm.cov[static_cast<size_t>(pm.first + xx)] * pm.cov[static_cast<size_t>(pm.first + y)];
    dft_real(b0, N, N, bs.Xc);
    const double csum = x.sel_mode ? box_sum_density_pair(bs) : box_sum_by_channel(bs);
    return x.ew * x.ew * csum / (L * L) / x.ncells;
}

// The moments of one spot layer, section by section (see the header comment).
LayerMoments spot_moments(const CompiledTexture& tex, const CSpot& sp) {
    SpotContext x(tex, sp);
    impulse_model(x);
    kernel_channels(x);
    density_and_period(x);
    pixel_model(x);
    campbell_term(x);
    x.res.variance = x.A;
    if (x.ew == 0.0 || x.rho_tot == 0.0) return x.res;
    if (!x.aligned) x.res.exact = false;  // box edges by pixel coverage
    const FrequencyModel fm = frequency_model(x);
    const double B = mean_field_term(x, fm);
    const double C = jitter_term(x, fm);
    x.res.variance = x.A + B - C;
    return x.res;
}

}  // namespace

LayerMoments layer_moments(const CompiledTexture& tex, int index) {
    const CLayer& layer = tex.layers[static_cast<size_t>(index)];
    if (const auto* lr = std::get_if<CLrp>(&layer.body)) {
        LayerMoments m;
        // Each stratum: windows with sum W^2 = 1, J cosines of random phase: variance J E[A^2] / 2.
        for (const CLrpStratum& st : lr->strata) {
            const uint32_t nf = static_cast<uint32_t>(st.freqs.size());
            double a2 = 0.0;
            for (uint32_t i = 0; i < nf; ++i) {
                const double a = st.freqs[i].z;
                a2 += rand_index_probability(i, nf) * a * a;
            }
            m.variance += st.cosines * a2 / 2.0;
        }
        m.mean = 0.0;
        return m;
    }
    return spot_moments(tex, std::get<CSpot>(layer.body));
}

namespace {

// Footprint-filter bounds of a spot layer (docs/model.md section 12), from its closed-form moments.
// Campbell part: Var_random <= E[w^2] lambda_eff s_max^4 pi max_kappa (sum_i |amp_i| sqrt(det Sigma_i))^2
// / sqrt(det Sigma_f). Mean-field part: the periodic mean field's variance (taken as sigma^2, see the
// docs) attenuated by exp(-2 pi^2 lambda_min(Sigma_f) / P^2) plus the taper floor.
void set_filter_bounds(const CompiledTexture& tex, CSpot& sp, const LayerMoments& m) {
    static_cast<void>(tex);
    double ew = 0.0, ew2 = 1.0 / 3.0;
    switch (static_cast<WeightMode>(sp.weights)) {
        case WeightMode::SignedUniform: ew = 0.0; ew2 = 1.0 / 3.0; break;
        case WeightMode::SignedBinary: ew = 0.0; ew2 = 1.0; break;
        case WeightMode::AbsoluteUniform: ew = 0.5; ew2 = 1.0 / 3.0; break;
        case WeightMode::Constant: ew = 1.0; ew2 = 1.0; break;
    }
    double worst = 0.0;
    for (const CKernel& k : sp.kernels) {
        double sum = 0.0;
        for (int i = k.first; i < k.first + k.count; ++i) {
            const CGaussian& g = sp.gaussians[static_cast<size_t>(i)];
            const double detw = std::fabs(double(g.w00) * g.w11 - double(g.w01) * g.w10);
            sum += std::fabs(double(g.amp)) / detw;
        }
        worst = std::max(worst, sum * sum);
    }
    const double smax = double(sp.scale.min) + std::max(0.0, double(sp.scale.range));
    const double var = sp.stddev * sp.stddev;
    const double lambda_eff = m.impulses_per_cell * m.keep_fraction;
    sp.filter_campbell = static_cast<float>(ew2 * lambda_eff * smax * smax * smax * smax * kPi * worst / var);
    double h, h2;
    taper_integrals(sp.m_max, sp.alpha, sp.beta, h, h2);
    sp.filter_floor = static_cast<float>((2.0 - h) / h);
    // The mean field E[n](x) is constant for zero-mean weights, and for Poisson impulses without density
    // or per-cell kernels; else it is periodic with the lcm of the lattice, profile and grid periods,
    // or not periodic at all where a density layer drives it.
    const bool poisson = sp.distribution == static_cast<int>(DistributionType::Poisson);
    const bool grid_varies = sp.select_mode == static_cast<int>(KernelSelectMode::Cell) && sp.kernels.size() > 1;
    const auto density_varies = [](const CDensity& d) { return d.type != CDensity::None && d.type != CDensity::Constant; };
    const bool sel_density = sp.select_mode == static_cast<int>(KernelSelectMode::Density);
    const bool field_const = ew == 0.0 || (poisson && !density_varies(sp.density) && !grid_varies &&
                                           !(sel_density && density_varies(sp.select_density)));
    sp.filter_field = field_const ? 0.f : 1.f;
    sp.filter_field_freq2 = 0.f;
    if (!field_const) {
        long px = 1, py = 1;
        bool periodic = sp.rotation.layer < 0 && sp.scale.layer < 0;
        const auto add = [&](const CDensity& d) {
            if (d.type == CDensity::Layer || d.baked) periodic = false;  // a baked layer: as its layer
            if (!d.baked && (d.type == CDensity::Profile || d.type == CDensity::Image)) {
                px = std::lcm(px, long(d.period.x));
                py = std::lcm(py, long(d.period.y));
            }
        };
        add(sp.density);
        if (sel_density) add(sp.select_density);
        if (grid_varies) {
            px = std::lcm(px, long(sp.grid.x));
            py = std::lcm(py, long(sp.grid.y));
        }
        const double P = double(std::max(px, py));
        if (periodic) sp.filter_field_freq2 = static_cast<float>(1.0 / (P * P));
    }
}

}  // namespace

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
                set_filter_bounds(tex, *sp, m);
            } else {
                auto& lr = std::get<CLrp>(l.body);
                lr.mean = m.mean;
                lr.stddev = sd;
            }
        }
    }
}

}  // namespace lcsn
