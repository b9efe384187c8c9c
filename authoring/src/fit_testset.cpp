// By-example fitting: the generated test set (see testset.hpp).
#include "lcsn/fit/testset.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace lcsn::fit {

namespace {

constexpr double kPi = 3.14159265358979323846;

// splitmix64: portable, deterministic.
struct Rng {
    uint64_t s;
    explicit Rng(uint64_t seed) : s(seed * 0x9e3779b97f4a7c15ull + 0x632be59bd9b4e019ull) {}
    uint64_t next() {
        uint64_t z = (s += 0x9e3779b97f4a7c15ull);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
        return z ^ (z >> 31);
    }
    double uniform() { return double(next() >> 11) * (1.0 / 9007199254740992.0); }  // [0, 1)
    double normal() {  // Box-Muller
        const double u = std::max(uniform(), 1e-300), v = uniform();
        return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * kPi * v);
    }
};

// Hash of an integer pair to [0, 1).
double hash01(int a, int b, uint32_t seed) {
    Rng r((uint64_t(uint32_t(a)) << 32) ^ uint64_t(uint32_t(b)) ^ (uint64_t(seed) << 17));
    return r.uniform();
}

Plane from_mat(const cv::Mat& m) {
    Plane p(m.cols, m.rows);
    for (int y = 0; y < m.rows; ++y)
        for (int x = 0; x < m.cols; ++x) p(x, y) = static_cast<float>(m.at<double>(y, x));
    return p;
}

cv::Mat white(int w, int h, Rng& rng) {
    cv::Mat m(h, w, CV_64F);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) m.at<double>(y, x) = rng.normal();
    return m;
}

void blur(cv::Mat& m, double sigma) {
    if (sigma > 0.0) cv::GaussianBlur(m, m, cv::Size(0, 0), sigma, sigma, cv::BORDER_REFLECT);
}

void normalise(cv::Mat& m, double mean, double sd) {
    cv::Scalar mu, s;
    cv::meanStdDev(m, mu, s);
    m = (m - mu[0]) * (sd / std::max(s[0], 1e-12)) + mean;
}

Plane clamp01(Plane p) {
    for (float& v : p.v) v = std::clamp(v, 0.f, 1.f);
    return p;
}

}  // namespace

const std::vector<TestTexture>& test_textures() {
    static const std::vector<TestTexture> all = {TestTexture::Bricks, TestTexture::Weave, TestTexture::Blobs,
                                                 TestTexture::GaussianSum, TestTexture::Noise};
    return all;
}

const char* test_texture_name(TestTexture t) {
    switch (t) {
        case TestTexture::Bricks: return "bricks";
        case TestTexture::Weave: return "weave";
        case TestTexture::Blobs: return "blobs";
        case TestTexture::GaussianSum: return "gaussian_sum";
        case TestTexture::Noise: return "noise";
    }
    return "?";
}

Plane generate_test_texture(TestTexture t, int w, int h, uint32_t seed, double scale) {
    Rng rng(seed * 7919u + static_cast<uint32_t>(t) * 104729u + 1u);
    cv::Mat m(h, w, CV_64F);
    switch (t) {
        case TestTexture::Bricks: {  // running bond: bricks 2 scale x scale, mortar ~scale / 8
            const double hb = scale, wb = 2.0 * scale, mw = std::max(2.0, scale / 8.0);
            for (int y = 0; y < h; ++y)
                for (int x = 0; x < w; ++x) {
                    const double py = y + 0.5;
                    const int r = int(std::floor(py / hb));
                    const double px = x + 0.5 + ((r & 1) ? 0.5 * wb : 0.0);
                    const int c = int(std::floor(px / wb));
                    const double u = px - c * wb, v = py - r * hb;
                    const bool mortar = u < mw || v < mw;
                    m.at<double>(y, x) = mortar ? 0.22 : 0.55 + 0.25 * hash01(r, c, seed) + 0.03 * rng.normal();
                }
            blur(m, 0.7);
            break;
        }
        case TestTexture::Weave: {  // plain weave: threads of period `scale`, over / under alternating
            const double p = scale;
            for (int y = 0; y < h; ++y)
                for (int x = 0; x < w; ++x) {
                    const double fx = (x + 0.5) / p, fy = (y + 0.5) / p;
                    const int i = int(std::floor(fx)), j = int(std::floor(fy));
                    const double u = fx - i, v = fy - j;
                    const bool horizontal = ((i + j) & 1) == 0;
                    const double across = horizontal ? v : u, along = horizontal ? u : v;
                    const double tone = 0.85 + 0.15 * hash01(horizontal ? j : i, horizontal ? 1 : 2, seed);
                    const double val = std::sin(kPi * across) * (0.75 + 0.25 * std::sin(kPi * along)) * tone;
                    m.at<double>(y, x) = 0.15 + 0.7 * val + 0.02 * rng.normal();
                }
            blur(m, 0.5);
            break;
        }
        case TestTexture::Blobs: {  // thresholded smooth noise
            m = white(w, h, rng);
            blur(m, scale / 3.0);
            for (int y = 0; y < h; ++y)
                for (int x = 0; x < w; ++x) m.at<double>(y, x) = m.at<double>(y, x) > 0.0 ? 0.8 : 0.2;
            blur(m, 1.0);
            break;
        }
        case TestTexture::GaussianSum: {  // ~10 random anisotropic Gaussians per (4 scale)^2, plus noise
            m = cv::Mat::zeros(h, w, CV_64F);
            const int n = std::max(1, int(std::lround(10.0 * w * h / ((4.0 * scale) * (4.0 * scale)))));
            for (int k = 0; k < n; ++k) {
                const double cx = rng.uniform() * w, cy = rng.uniform() * h;
                const double s1 = scale * (0.15 + 0.3 * rng.uniform()), s2 = scale * (0.15 + 0.3 * rng.uniform());
                const double th = rng.uniform() * kPi;
                const double a = (rng.uniform() < 0.2 ? -1.0 : 1.0) * (0.4 + 0.6 * rng.uniform());
                const double co = std::cos(th), si = std::sin(th);
                const int r = int(std::ceil(4.0 * std::max(s1, s2)));
                for (int y = std::max(0, int(cy) - r); y <= std::min(h - 1, int(cy) + r); ++y)
                    for (int x = std::max(0, int(cx) - r); x <= std::min(w - 1, int(cx) + r); ++x) {
                        const double ex = x + 0.5 - cx, ey = y + 0.5 - cy;
                        const double u = (co * ex + si * ey) / s1, v = (-si * ex + co * ey) / s2;
                        m.at<double>(y, x) += a * std::exp(-0.5 * (u * u + v * v));
                    }
            }
            m = 0.45 + 0.25 * m;
            for (int y = 0; y < h; ++y)
                for (int x = 0; x < w; ++x) m.at<double>(y, x) += 0.01 * rng.normal();
            break;
        }
        case TestTexture::Noise: {  // stochastic: filtered white noise
            m = white(w, h, rng);
            blur(m, scale / 4.0);
            normalise(m, 0.5, 0.15);
            break;
        }
    }
    return clamp01(from_mat(m));
}

}  // namespace lcsn::fit
