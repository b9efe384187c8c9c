// By-example fitting: quality measures (see metrics.hpp).
#include "lcsn/fit/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "fit_cv.hpp"
#include "lcsn/fit/spectrum.hpp"

namespace lcsn::fit {

namespace {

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
