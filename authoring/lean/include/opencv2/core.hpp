// Lean build only (authoring/lean/README.md): the part of OpenCV's core the model sources use,
// cv::dft (forward, no scaling; a real input with DFT_COMPLEX_OUTPUT or a complex input, full
// complex output), cv::getOptimalDFTSize and a cv::Mat that wraps or owns a dense double matrix.
#pragma once

#include <complex>
#include <cstddef>
#include <map>
#include <stdexcept>
#include <vector>

namespace cv {

constexpr int CV_64F_TYPE = 6;
constexpr int CV_64FC2_TYPE = 6 + 8;
enum { DFT_COMPLEX_OUTPUT = 16 };

struct Vec2d {
    double v[2];
    double& operator[](int i) { return v[i]; }
    const double& operator[](int i) const { return v[i]; }
};

// A rows x cols matrix of double (1 channel) or complex double (2 channels): a view of caller
// memory, or owned storage (dft output).
class Mat {
public:
    Mat() = default;
    Mat(int r, int c, int type, void* data) : rows(r), cols(c), type_(type), data_(static_cast<double*>(data)) {}
    int channels() const { return type_ == CV_64FC2_TYPE ? 2 : 1; }
    int type() const { return type_; }
    template <class T> T* ptr(int y) { return reinterpret_cast<T*>(data_ + static_cast<size_t>(y) * cols * channels()); }
    template <class T> const T* ptr(int y) const {
        return reinterpret_cast<const T*>(data_ + static_cast<size_t>(y) * cols * channels());
    }
    void create_complex(int r, int c) {
        rows = r;
        cols = c;
        type_ = CV_64FC2_TYPE;
        owned_.assign(static_cast<size_t>(r) * c * 2, 0.0);
        data_ = owned_.data();
    }
    int rows = 0, cols = 0;

private:
    int type_ = CV_64F_TYPE;
    double* data_ = nullptr;
    std::vector<double> owned_;
};

// The smallest n' >= n of the form 2^a 3^b 5^c (OpenCV's choice).
inline int getOptimalDFTSize(int n) {
    if (n <= 1) return 1;
    for (int m = n;; ++m) {
        int r = m;
        for (int p : {2, 3, 5})
            while (r % p == 0) r /= p;
        if (r == 1) return m;
    }
}

namespace lean_detail {
using cplx = std::complex<double>;

// W_n^e = exp(-2 pi i e / n), e = 0 .. n-1, cached per thread.
inline const std::vector<cplx>& twiddles(size_t n) {
    thread_local std::map<size_t, std::vector<cplx>> cache;
    std::vector<cplx>& w = cache[n];
    if (w.empty()) {
        const double two_pi = 6.283185307179586476925286766559;
        w.resize(n);
        for (size_t e = 0; e < n; ++e) w[e] = std::polar(1.0, -two_pi * static_cast<double>(e) / static_cast<double>(n));
    }
    return w;
}

// Forward DFT of x (any length; mixed radix, each prime factor by a direct butterfly).
inline void fft(std::vector<cplx>& x) {
    const size_t n = x.size();
    if (n <= 1) return;
    size_t p = 2;
    while (p * p <= n && n % p) ++p;
    if (n % p) p = n;  // n is prime: one direct DFT
    const size_t m = n / p;
    std::vector<std::vector<cplx>> sub(p, std::vector<cplx>(m));
    for (size_t r = 0; r < p; ++r)
        for (size_t k = 0; k < m; ++k) sub[r][k] = x[k * p + r];
    if (m > 1)
        for (auto& s : sub) fft(s);
    const std::vector<cplx>& w = twiddles(n);
    for (size_t k = 0; k < n; ++k) {
        cplx sum = 0.0;
        for (size_t r = 0; r < p; ++r) sum += sub[r][k % m] * w[(r * k) % n];  // W_n^(r k), exact exponent
        x[k] = sum;
    }
}
}  // namespace lean_detail

inline void dft(const Mat& src, Mat& dst, int flags = 0) {
    if (flags != 0 && flags != DFT_COMPLEX_OUTPUT) throw std::invalid_argument("lean cv::dft: forward transforms only");
    if (src.channels() == 1 && flags != DFT_COMPLEX_OUTPUT)
        throw std::invalid_argument("lean cv::dft: a real input needs DFT_COMPLEX_OUTPUT");
    using lean_detail::cplx;
    const int R = src.rows, C = src.cols;
    std::vector<cplx> a(static_cast<size_t>(R) * C);
    for (int y = 0; y < R; ++y)
        for (int x = 0; x < C; ++x) {
            if (src.channels() == 1) a[static_cast<size_t>(y) * C + x] = src.ptr<double>(y)[x];
            else a[static_cast<size_t>(y) * C + x] = cplx(src.ptr<Vec2d>(y)[x][0], src.ptr<Vec2d>(y)[x][1]);
        }
    std::vector<cplx> line(static_cast<size_t>(C));
    for (int y = 0; y < R; ++y) {
        for (int x = 0; x < C; ++x) line[x] = a[static_cast<size_t>(y) * C + x];
        lean_detail::fft(line);
        for (int x = 0; x < C; ++x) a[static_cast<size_t>(y) * C + x] = line[x];
    }
    line.resize(static_cast<size_t>(R));
    for (int x = 0; x < C; ++x) {
        for (int y = 0; y < R; ++y) line[y] = a[static_cast<size_t>(y) * C + x];
        lean_detail::fft(line);
        for (int y = 0; y < R; ++y) a[static_cast<size_t>(y) * C + x] = line[y];
    }
    dst.create_complex(R, C);
    for (int y = 0; y < R; ++y)
        for (int x = 0; x < C; ++x) {
            dst.ptr<Vec2d>(y)[x][0] = a[static_cast<size_t>(y) * C + x].real();
            dst.ptr<Vec2d>(y)[x][1] = a[static_cast<size_t>(y) * C + x].imag();
        }
}

}  // namespace cv

#define CV_64F cv::CV_64F_TYPE
#define CV_64FC2 cv::CV_64FC2_TYPE
