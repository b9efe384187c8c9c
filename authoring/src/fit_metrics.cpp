// By-example fitting: quality measures (see metrics.hpp).
#include "lcsn/fit/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "fit_cv.hpp"
#include "lcsn/fit/spectrum.hpp"

namespace lcsn::fit {

namespace {

constexpr double kTwoPi = 2.0 * 3.14159265358979323846;

// A uniform double in (0, 1) from the top 53 bits of one mt19937_64 word: never 0, so log() is finite.
double open_uniform(std::mt19937_64& rng) { return (double(rng() >> 11) + 0.5) * (1.0 / 9007199254740992.0); }

void check_pair(const Plane& a, const Plane& b) {
    if (a.width != b.width || a.height != b.height)
        throw std::invalid_argument("the images are " + std::to_string(a.width) + "x" + std::to_string(a.height) +
                                    " and " + std::to_string(b.width) + "x" + std::to_string(b.height) +
                                    "; expected two images of the same size");
    if (a.width < 8 || a.height < 8)
        throw std::invalid_argument("the images are " + std::to_string(a.width) + "x" + std::to_string(a.height) +
                                    "; expected at least 8x8 pixels");
}

// Power spectrum of the periodic component without DC.
Plane spectrum_no_dc(const Plane& p) {
    Plane s = power_spectrum(p, true);
    s.v[0] = 0.f;
    return s;
}

// The floor added to both spectra before the log: kLogFloor x the mean non-DC power of the two (-50 dB,
// about the quantisation noise of an 8-bit image of typical contrast), so that differences far below what
// an image can show do not dominate the distance.
constexpr double kLogFloor = 1e-5;
double log_floor(const Plane& a, const Plane& b) {
    double s = 0.0;
    for (size_t i = 1; i < a.size(); ++i) s += double(a.v[i]) + b.v[i];
    return std::max(kLogFloor * s / (2.0 * (a.size() - 1)), 1e-30);
}

// 5 x 5 periodic box average.
Plane box5(const Plane& p) {
    const int W = p.width, H = p.height;
    Plane tmp(W, H), out(W, H);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            double s = 0.0;
            for (int d = -2; d <= 2; ++d) s += p.wrapped(x + d, y);
            tmp(x, y) = static_cast<float>(s / 5.0);
        }
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            double s = 0.0;
            for (int d = -2; d <= 2; ++d) s += tmp.wrapped(x, y + d);
            out(x, y) = static_cast<float>(s / 5.0);
        }
    return out;
}

// Normalised circular autocorrelation of the periodic component (1 at lag 0), centred.
Plane autocorrelation(const Plane& p) {
    Plane per = periodic_smooth(p).periodic;
    const double m = mean(per);
    for (float& v : per.v) v = static_cast<float>(v - m);
    cv::Mat f = detail::dft_of(per);
    for (int y = 0; y < f.rows; ++y) {
        cv::Vec2d* row = f.ptr<cv::Vec2d>(y);
        for (int x = 0; x < f.cols; ++x) row[x] = cv::Vec2d(row[x][0] * row[x][0] + row[x][1] * row[x][1], 0.0);
    }
    const Plane ac = detail::idft_real(f);
    const double a0 = ac.v[0];
    const int W = p.width, H = p.height;
    Plane out(W, H);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const float v = ac.wrapped(x - W / 2, y - H / 2);
            out(x, y) = a0 > 0.0 ? static_cast<float>(v / a0) : 0.f;
        }
    return out;
}

}  // namespace

double log_spectrum_distance_2d(const Plane& a, const Plane& b) {
    check_pair(a, b);
    const Plane pa = box5(spectrum_no_dc(a)), pb = box5(spectrum_no_dc(b));
    const double fl = log_floor(pa, pb);
    double s = 0.0;
    for (size_t i = 1; i < pa.size(); ++i) {
        const double d = 10.0 * std::log10((pa.v[i] + fl) / (pb.v[i] + fl));
        s += d * d;
    }
    return std::sqrt(s / double(pa.size() - 1));
}

double log_spectrum_distance_radial(const Plane& a, const Plane& b) {
    check_pair(a, b);
    const Plane pa = spectrum_no_dc(a), pb = spectrum_no_dc(b);
    const int W = a.width, H = a.height;
    const int nbins = std::min(W, H) / 2;  // bands of width 1 / min(W, H) up to 0.5 cycles per pixel
    std::vector<double> sa(nbins, 0.0), sb(nbins, 0.0);
    std::vector<int> cnt(nbins, 0);
    const double m = std::min(W, H);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            if (x == 0 && y == 0) continue;
            const double fx = signed_frequency(x, W), fy = signed_frequency(y, H);
            const int bin = static_cast<int>(std::floor(std::sqrt(fx * fx + fy * fy) * m - 0.5));
            if (bin < 0 || bin >= nbins) continue;
            sa[bin] += pa(x, y);
            sb[bin] += pb(x, y);
            ++cnt[bin];
        }
    const double fl = log_floor(pa, pb);
    int used = 0;
    double s = 0.0;
    for (int i = 0; i < nbins; ++i) {
        if (cnt[i] == 0) continue;
        const double d = 10.0 * std::log10((sa[i] / cnt[i] + fl) / (sb[i] / cnt[i] + fl));
        s += d * d;
        ++used;
    }
    return used ? std::sqrt(s / used) : 0.0;
}

double histogram_wasserstein(const Plane& a, const Plane& b) {
    check_pair(a, b);
    std::vector<float> x = a.v, y = b.v;
    std::sort(x.begin(), x.end());
    std::sort(y.begin(), y.end());
    double s = 0.0;
    for (size_t i = 0; i < x.size(); ++i) s += std::fabs(double(x[i]) - y[i]);
    return s / double(x.size());
}

double autocorrelation_ssim(const Plane& a, const Plane& b) {
    check_pair(a, b);
    const Plane aa = autocorrelation(a), ab = autocorrelation(b);
    const int W = a.width, H = a.height;
    // Central window: lags within +-W/4, +-H/4.
    const int ww = std::max(W / 2, 11), wh = std::max(H / 2, 11);
    const int x0 = std::max(0, W / 2 - ww / 2), y0 = std::max(0, H / 2 - wh / 2);
    const int cw = std::min(ww, W - x0), ch = std::min(wh, H - y0);
    cv::Mat A(ch, cw, CV_64F), Bm(ch, cw, CV_64F);
    for (int y = 0; y < ch; ++y)
        for (int x = 0; x < cw; ++x) {
            A.at<double>(y, x) = aa(x0 + x, y0 + y);
            Bm.at<double>(y, x) = ab(x0 + x, y0 + y);
        }
    const double L = 2.0, C1 = (0.01 * L) * (0.01 * L), C2 = (0.03 * L) * (0.03 * L);
    const cv::Size win(11, 11);
    const double sig = 1.5;
    cv::Mat mu1, mu2, s11, s22, s12;
    cv::GaussianBlur(A, mu1, win, sig, sig, cv::BORDER_REFLECT);
    cv::GaussianBlur(Bm, mu2, win, sig, sig, cv::BORDER_REFLECT);
    cv::GaussianBlur(A.mul(A), s11, win, sig, sig, cv::BORDER_REFLECT);
    cv::GaussianBlur(Bm.mul(Bm), s22, win, sig, sig, cv::BORDER_REFLECT);
    cv::GaussianBlur(A.mul(Bm), s12, win, sig, sig, cv::BORDER_REFLECT);
    double total = 0.0;
    int n = 0;
    // Mean over the pixels whose whole window lies inside (the "valid" region).
    for (int y = 5; y < ch - 5; ++y)
        for (int x = 5; x < cw - 5; ++x) {
            const double m1 = mu1.at<double>(y, x), m2 = mu2.at<double>(y, x);
            const double v1 = s11.at<double>(y, x) - m1 * m1, v2 = s22.at<double>(y, x) - m2 * m2;
            const double c12 = s12.at<double>(y, x) - m1 * m2;
            total += ((2 * m1 * m2 + C1) * (2 * c12 + C2)) / ((m1 * m1 + m2 * m2 + C1) * (v1 + v2 + C2));
            ++n;
        }
    return n ? total / n : 1.0;
}

Metrics compare_images(const Plane& a, const Plane& b) {
    check_pair(a, b);
    Metrics m;
    m.log_spectrum_radial_db = log_spectrum_distance_radial(a, b);
    m.log_spectrum_2d_db = log_spectrum_distance_2d(a, b);
    m.histogram_wasserstein = histogram_wasserstein(a, b);
    m.autocorrelation_ssim = autocorrelation_ssim(a, b);
    return m;
}

// ---- Structure: random phase, halves, patch SWD, radial PSD distance ----

Plane random_phase(const Plane& example, unsigned long long seed) {
    if (example.width < 1 || example.height < 1) throw std::invalid_argument("random_phase: empty plane");
    const Plane per = periodic_smooth(example).periodic;
    cv::Mat f = detail::dft_of(per);
    Plane noise(example.width, example.height);
    std::mt19937_64 rng(seed);  // the standard fixes mt19937_64's sequence: the same on every platform
    for (float& v : noise.v) v = static_cast<float>(double(rng() >> 11) * (1.0 / 9007199254740992.0) - 0.5);
    const cv::Mat g = detail::dft_of(noise);
    for (int y = 0; y < f.rows; ++y) {
        cv::Vec2d* fr = f.ptr<cv::Vec2d>(y);
        const cv::Vec2d* gr = g.ptr<cv::Vec2d>(y);
        for (int x = 0; x < f.cols; ++x) {
            if (x == 0 && y == 0) continue;  // DC: the mean, kept
            const double a = std::hypot(fr[x][0], fr[x][1]), n = std::hypot(gr[x][0], gr[x][1]);
            fr[x] = n > 0.0 ? cv::Vec2d(a * gr[x][0] / n, a * gr[x][1] / n) : cv::Vec2d(a, 0.0);
        }
    }
    return detail::idft_real(f);
}

namespace {

// |DFT| of the example's periodic component over sqrt(W H) (DC: the DFT itself, so the mean is kept).
cv::Mat gaussian_field_amplitudes(const Plane& example) {
    if (example.width < 1 || example.height < 1) throw std::invalid_argument("gaussian_field: empty plane");
    cv::Mat f = detail::dft_of(periodic_smooth(example).periodic);
    const double norm = 1.0 / std::sqrt(double(example.width) * example.height);  // E|G|^2 = W H
    for (int y = 0; y < f.rows; ++y) {
        cv::Vec2d* fr = f.ptr<cv::Vec2d>(y);
        for (int x = 0; x < f.cols; ++x)
            if (x != 0 || y != 0) fr[x] = cv::Vec2d(std::hypot(fr[x][0], fr[x][1]) * norm, 0.0);
    }
    return f;
}

Plane gaussian_field_from(const cv::Mat& amplitudes, int width, int height, unsigned long long seed) {
    // A unit white Gaussian noise by Box-Muller from mt19937_64 (std::normal_distribution's algorithm is
    // the library's choice, so it would not give the same field everywhere).
    Plane noise(width, height);
    std::mt19937_64 rng(seed);
    for (size_t i = 0; i < noise.v.size(); i += 2) {
        const double r = std::sqrt(-2.0 * std::log(open_uniform(rng))), a = kTwoPi * open_uniform(rng);
        noise.v[i] = static_cast<float>(r * std::cos(a));
        if (i + 1 < noise.v.size()) noise.v[i + 1] = static_cast<float>(r * std::sin(a));
    }
    cv::Mat g = detail::dft_of(noise);
    for (int y = 0; y < g.rows; ++y) {
        cv::Vec2d* gr = g.ptr<cv::Vec2d>(y);
        const cv::Vec2d* ar = amplitudes.ptr<cv::Vec2d>(y);
        for (int x = 0; x < g.cols; ++x)
            gr[x] = (x == 0 && y == 0) ? ar[x] : cv::Vec2d(ar[x][0] * gr[x][0], ar[x][0] * gr[x][1]);
    }
    return detail::idft_real(g);
}

}  // namespace

Plane gaussian_field(const Plane& example, unsigned long long seed) {
    return gaussian_field_from(gaussian_field_amplitudes(example), example.width, example.height, seed);
}

double psd_distance_gaussian_field(const Plane& example) {
    const cv::Mat amplitudes = gaussian_field_amplitudes(example);
    double s = 0.0;
    for (int i = 0; i < kGaussianFieldRealisations; ++i)
        s += psd_distance(example, gaussian_field_from(amplitudes, example.width, example.height,
                                                       kGaussianFieldSeed + static_cast<unsigned long long>(i)));
    return s / kGaussianFieldRealisations;
}

void split_halves(const Plane& p, Plane& first, Plane& second) {
    if (p.width >= p.height) {
        const int h = p.width / 2;
        first = crop(p, 0, 0, h, p.height);
        second = crop(p, h, 0, h, p.height);
    } else {
        const int h = p.height / 2;
        first = crop(p, 0, 0, p.width, h);
        second = crop(p, 0, h, p.width, h);
    }
}

namespace {

void check_min(const Plane& p, int w, int h, const char* what) {
    if (p.width < w || p.height < h)
        throw std::invalid_argument(std::string(what) + " is " + std::to_string(p.width) + "x" + std::to_string(p.height) +
                                    "; expected at least " + std::to_string(w) + "x" + std::to_string(h) + " pixels");
}

// Every 8 x 8 patch at a stride keeping at most kSwdMaxPatches, one row each (CV_32F).
cv::Mat patches(const Plane& p) {
    const int nx0 = p.width - kSwdPatch + 1, ny0 = p.height - kSwdPatch + 1;
    int s = 1;
    while (size_t((nx0 + s - 1) / s) * size_t((ny0 + s - 1) / s) > size_t(kSwdMaxPatches)) ++s;
    const int nx = (nx0 + s - 1) / s, ny = (ny0 + s - 1) / s;
    cv::Mat m(nx * ny, kSwdPatch * kSwdPatch, CV_32F);
    int r = 0;
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i, ++r) {
            float* row = m.ptr<float>(r);
            for (int dy = 0; dy < kSwdPatch; ++dy)
                for (int dx = 0; dx < kSwdPatch; ++dx) row[dy * kSwdPatch + dx] = p(i * s + dx, j * s + dy);
        }
    return m;
}

// kSwdProjections unit directions in R^64, one per column (CV_32F), drawn once from kSwdSeed.
const cv::Mat& projections() {
    static const cv::Mat dirs = [] {
        const int d = kSwdPatch * kSwdPatch;
        cv::Mat m(d, kSwdProjections, CV_32F);
        std::mt19937_64 rng(kSwdSeed);
        for (int c = 0; c < kSwdProjections; ++c) {
            std::vector<double> v(d);
            double n2 = 0.0;
            for (int k = 0; k < d; ++k) {  // Box-Muller: a Gaussian vector, normalised
                v[k] = std::sqrt(-2.0 * std::log(open_uniform(rng))) * std::cos(kTwoPi * open_uniform(rng));
                n2 += v[k] * v[k];
            }
            for (int k = 0; k < d; ++k) m.at<float>(k, c) = static_cast<float>(v[k] / std::sqrt(n2));
        }
        return m;
    }();
    return dirs;
}

// Power spectral density of the periodic component (power x W H, so that sizes compare), DC at 0.
Plane density_no_dc(const Plane& p) {
    Plane s = power_spectrum(p, true);
    const double wh = double(p.width) * p.height;
    for (float& v : s.v) v = static_cast<float>(v * wh);
    s.v[0] = 0.f;
    return s;
}

std::vector<double> radial_bands(const Plane& density) {
    const int W = density.width, H = density.height;
    std::vector<double> sum(kPsdBins, 0.0);
    std::vector<int> cnt(kPsdBins, 0);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            if (x == 0 && y == 0) continue;
            const double fx = signed_frequency(x, W), fy = signed_frequency(y, H);
            const int bin = static_cast<int>(std::floor(std::sqrt(fx * fx + fy * fy) / 0.5 * kPsdBins));
            if (bin < 0 || bin >= kPsdBins) continue;
            sum[bin] += density(x, y);
            ++cnt[bin];
        }
    for (int k = 0; k < kPsdBins; ++k) sum[k] = cnt[k] ? sum[k] / cnt[k] : -1.0;  // -1: empty band
    return sum;
}

}  // namespace

double patch_swd(const Plane& a, const Plane& b) {
    check_min(a, kSwdPatch, kSwdPatch, "the first image");
    check_min(b, kSwdPatch, kSwdPatch, "the second image");
    cv::Mat pa, pb;
    cv::gemm(patches(a), projections(), 1.0, cv::Mat(), 0.0, pa);
    cv::gemm(patches(b), projections(), 1.0, cv::Mat(), 0.0, pb);
    const int na = pa.rows, nb = pb.rows, q = std::min(na, nb);
    std::vector<float> va(na), vb(nb);
    double total = 0.0;
    for (int c = 0; c < kSwdProjections; ++c) {
        for (int i = 0; i < na; ++i) va[i] = pa.at<float>(i, c);
        for (int i = 0; i < nb; ++i) vb[i] = pb.at<float>(i, c);
        std::sort(va.begin(), va.end());
        std::sort(vb.begin(), vb.end());
        // W1 of the two empirical distributions through their quantile functions at q mid-levels
        // (exact when the counts are equal).
        double s = 0.0;
        for (int k = 0; k < q; ++k) {
            const double t = (k + 0.5) / q;
            s += std::fabs(double(va[std::min(na - 1, int(t * na))]) - vb[std::min(nb - 1, int(t * nb))]);
        }
        total += s / q;
    }
    return total / kSwdProjections;
}

std::vector<double> psd_bands(const Plane& p) {
    check_min(p, 8, 8, "the image");
    return radial_bands(density_no_dc(p));
}

double psd_distance_of_bands(const std::vector<double>& ba, const std::vector<double>& bb) {
    if (ba.size() != size_t(kPsdBins) || bb.size() != size_t(kPsdBins))
        throw std::invalid_argument("psd_distance_of_bands: expected " + std::to_string(kPsdBins) + " bands each, got " +
                                    std::to_string(ba.size()) + " and " + std::to_string(bb.size()));
    double top = 0.0;
    for (int k = 0; k < kPsdBins; ++k) top = std::max({top, ba[k], bb[k]});
    const double fl = std::max(kPsdFloor * top, 1e-30);
    double s = 0.0;
    int used = 0;
    for (int k = 0; k < kPsdBins; ++k) {
        if (ba[k] < 0.0 || bb[k] < 0.0) continue;
        const double d = std::log10((ba[k] + fl) / (bb[k] + fl));
        s += d * d;
        ++used;
    }
    return used ? std::sqrt(s / used) : 0.0;
}

double psd_distance(const Plane& a, const Plane& b) {
    check_min(a, 8, 8, "the first image");
    check_min(b, 8, 8, "the second image");
    return psd_distance_of_bands(psd_bands(a), psd_bands(b));
}

std::vector<double> radial_log_psd(const Plane& p) {
    std::vector<double> b = psd_bands(p);
    for (double& v : b) v = v > 0.0 ? std::log10(v) : std::numeric_limits<double>::quiet_NaN();
    return b;
}

StructureMetrics structure_metrics(const Plane& example, const Plane& synthesis, const Plane& rp) {
    const bool wide = example.width >= example.height;
    check_min(example, wide ? 2 * kSwdPatch : kSwdPatch, wide ? kSwdPatch : 2 * kSwdPatch, "the example");
    if (rp.width != example.width || rp.height != example.height)
        throw std::invalid_argument("structure_metrics: the random-phase plane must have the example's size");
    StructureMetrics m;
    // One protocol for the three: the example's first half is the reference, each comparand a piece of
    // the second half's size (the same sampling noise for all): the example's second half, the random
    // phase's second half, the synthesis' second half (its top-left piece when its size differs).
    Plane ref, second, rp_first, rp_second;
    split_halves(example, ref, second);
    split_halves(rp, rp_first, rp_second);
    const int ox = wide ? example.width / 2 : 0, oy = wide ? 0 : example.height / 2;
    check_min(synthesis, second.width, second.height, "the synthesis");
    const bool same = synthesis.width == example.width && synthesis.height == example.height;
    const Plane syn_piece = crop(synthesis, same ? ox : 0, same ? oy : 0, second.width, second.height);
    m.swd = patch_swd(ref, syn_piece);
    m.swd_random_phase = patch_swd(ref, rp_second);
    m.swd_halves = patch_swd(ref, second);
    const double headroom = m.swd_random_phase - m.swd_halves;
    m.structure_score = headroom > 0.0 ? (m.swd_random_phase - m.swd) / headroom
                                       : std::numeric_limits<double>::quiet_NaN();
    m.psd_distance = psd_distance(example, synthesis);
    m.psd_distance_random_phase = psd_distance(example, rp);
    m.psd_distance_gaussian_field = psd_distance_gaussian_field(example);
    return m;
}

StructureMetrics structure_metrics(const Plane& example, const Plane& synthesis) {
    return structure_metrics(example, synthesis, random_phase(example));
}

double block_psnr(const Plane& ref, const Plane& approx, int x, int y, int w, int h) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo, se = 0.0;
    for (int j = y; j < y + h; ++j)
        for (int i = x; i < x + w; ++i) {
            const double r = ref(i, j), a = approx(i, j);
            lo = std::min(lo, r);
            hi = std::max(hi, r);
            se += (r - a) * (r - a);
        }
    const double mse = se / (double(w) * h);
    const double range = hi - lo;
    if (mse <= 0.0) return 100.0;
    if (!(range > 0.0)) return 0.0;
    return std::min(100.0, 10.0 * std::log10(range * range / mse));
}

}  // namespace lcsn::fit
