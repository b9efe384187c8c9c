// By-example fitting: periodic + smooth decomposition, power spectra, the structure region R.
#include "lcsn/fit/spectrum.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include <opencv2/core.hpp>

#include "fit_cv.hpp"

namespace lcsn::fit {

using detail::dft_of;
using detail::idft_real;

namespace {
constexpr double kPi = 3.14159265358979323846;
}

PeriodicSmooth periodic_smooth(const Plane& u) {
    const int W = u.width, H = u.height;
    if (W <= 0 || H <= 0) throw std::invalid_argument("periodic_smooth: empty plane");
    // v: the jumps across opposite borders (Moisan 2011, eq. 7).
    cv::Mat v = cv::Mat::zeros(H, W, CV_64F);
    for (int x = 0; x < W; ++x) {
        const double d = double(u(x, H - 1)) - u(x, 0);
        v.at<double>(0, x) += d;
        v.at<double>(H - 1, x) -= d;
    }
    for (int y = 0; y < H; ++y) {
        const double d = double(u(W - 1, y)) - u(0, y);
        v.at<double>(y, 0) += d;
        v.at<double>(y, W - 1) -= d;
    }
    cv::Mat vh;
    cv::dft(v, vh, cv::DFT_COMPLEX_OUTPUT);
    for (int r = 0; r < H; ++r) {
        cv::Vec2d* row = vh.ptr<cv::Vec2d>(r);
        const double cy = 2.0 * std::cos(2.0 * kPi * r / H);
        for (int q = 0; q < W; ++q) {
            const double den = 2.0 * std::cos(2.0 * kPi * q / W) + cy - 4.0;
            if ((q == 0 && r == 0) || den == 0.0) {
                row[q] = cv::Vec2d(0.0, 0.0);
            } else {
                row[q] /= den;
            }
        }
    }
    PeriodicSmooth out;
    out.smooth = idft_real(vh);
    out.periodic = Plane(W, H);
    for (size_t i = 0; i < u.size(); ++i) out.periodic.v[i] = u.v[i] - out.smooth.v[i];
    return out;
}

double signed_frequency(int k, int n) { return (k <= n / 2 ? double(k) : double(k - n)) / n; }

Plane power_spectrum(const Plane& u, bool periodic) {
    const cv::Mat f = dft_of(periodic ? periodic_smooth(u).periodic : u);
    const double norm = 1.0 / (double(u.width) * u.height);
    Plane p(u.width, u.height);
    for (int y = 0; y < u.height; ++y) {
        const cv::Vec2d* row = f.ptr<cv::Vec2d>(y);
        for (int x = 0; x < u.width; ++x) {
            const double re = row[x][0] * norm, im = row[x][1] * norm;
            p(x, y) = static_cast<float>(re * re + im * im);
        }
    }
    return p;
}

StructureSplit split_structure(const Plane& periodic, double ratio) {
    const int W = periodic.width, H = periodic.height;
    const size_t n = periodic.size();
    cv::Mat f = dft_of(periodic);
    const double norm = 1.0 / (double(W) * H);
    std::vector<double> e(n);
    for (int y = 0; y < H; ++y) {
        const cv::Vec2d* row = f.ptr<cv::Vec2d>(y);
        for (int x = 0; x < W; ++x) {
            const double re = row[x][0] * norm, im = row[x][1] * norm;
            e[size_t(y) * W + x] = re * re + im * im;
        }
    }
    StructureSplit s;
    s.mean = f.at<cv::Vec2d>(0, 0)[0] * norm;
    // Conjugate pairs {f, -f}: the representative is the lower index.
    const auto conj = [&](size_t i) {
        const int x = int(i % W), y = int(i / W);
        return size_t((H - y) % H) * W + size_t((W - x) % W);
    };
    std::vector<size_t> reps;
    std::vector<double> ge;
    reps.reserve(n / 2 + 2);
    for (size_t i = 1; i < n; ++i) {
        const size_t c = conj(i);
        if (i <= c) reps.push_back(i);
    }
    ge.resize(reps.size());
    double total = 0.0;
    for (size_t k = 0; k < reps.size(); ++k) {
        const size_t c = conj(reps[k]);
        ge[k] = e[reps[k]] + (c != reps[k] ? e[c] : 0.0);
        total += ge[k];
    }
    std::vector<size_t> order(reps.size());
    std::iota(order.begin(), order.end(), size_t(0));
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return ge[a] > ge[b]; });

    s.region.assign(n, 0);
    s.total_energy = total;
    double cum = 0.0;
    if (total > 0.0) {
        const double target = ratio * total * (1.0 - 1e-12);
        for (size_t k = 0; k < order.size() && cum < target; ++k) {
            const size_t i = reps[order[k]];
            s.region[i] = 1;
            s.region[conj(i)] = 1;
            cum += ge[order[k]];
        }
    }
    s.structure_energy = cum;
    s.fraction = total > 0.0 ? cum / total : 0.0;

    s.remainder_power = Plane(W, H);
    for (size_t i = 1; i < n; ++i)
        if (!s.region[i]) s.remainder_power.v[i] = static_cast<float>(e[i]);
    for (int y = 0; y < H; ++y) {
        cv::Vec2d* row = f.ptr<cv::Vec2d>(y);
        for (int x = 0; x < W; ++x)
            if (!s.region[size_t(y) * W + x]) row[x] = cv::Vec2d(0.0, 0.0);
    }
    s.structure = idft_real(f);
    return s;
}

Plane restrict_to_region(const Plane& periodic, const std::vector<uint8_t>& region) {
    const int W = periodic.width, H = periodic.height;
    if (region.size() != periodic.size()) throw std::invalid_argument("restrict_to_region: size mismatch");
    cv::Mat f = dft_of(periodic);
    for (int y = 0; y < H; ++y) {
        cv::Vec2d* row = f.ptr<cv::Vec2d>(y);
        for (int x = 0; x < W; ++x)
            if (!region[size_t(y) * W + x] || (x == 0 && y == 0)) row[x] = cv::Vec2d(0.0, 0.0);
    }
    return idft_real(f);
}

Plane log_spectrum_image(const Plane& power, double floor_rel) {
    const int W = power.width, H = power.height;
    double peak = 0.0;
    for (size_t i = 1; i < power.size(); ++i) peak = std::max(peak, double(power.v[i]));
    const double floor = std::max(peak * floor_rel, 1e-30);
    Plane out(W, H);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const int sx = (x - W / 2 + W) % W, sy = (y - H / 2 + H) % H;
            const double v = (sx == 0 && sy == 0) ? 0.0 : power(sx, sy);
            out(x, y) = static_cast<float>(std::log10(v + floor));
        }
    return out;
}

}  // namespace lcsn::fit
