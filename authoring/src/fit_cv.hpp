// Internal to the by-example fitting sources (fit_*.cpp): conversions between Plane and cv::Mat.
#pragma once

#include <opencv2/core.hpp>

#include "lcsn/fit/plane.hpp"

namespace lcsn::fit::detail {

inline cv::Mat to_mat64(const Plane& p) {
    cv::Mat m(p.height, p.width, CV_64F);
    for (int y = 0; y < p.height; ++y) {
        double* row = m.ptr<double>(y);
        for (int x = 0; x < p.width; ++x) row[x] = p(x, y);
    }
    return m;
}

inline Plane from_mat64(const cv::Mat& m) {
    Plane p(m.cols, m.rows);
    for (int y = 0; y < m.rows; ++y) {
        const double* row = m.ptr<double>(y);
        for (int x = 0; x < m.cols; ++x) p(x, y) = static_cast<float>(row[x]);
    }
    return p;
}

// Complex DFT (CV_64FC2, full W x H) of a real plane.
inline cv::Mat dft_of(const Plane& p) {
    cv::Mat f;
    cv::dft(to_mat64(p), f, cv::DFT_COMPLEX_OUTPUT);
    return f;
}

// Real inverse DFT (with 1 / (W H) scaling) of a full complex spectrum.
inline Plane idft_real(const cv::Mat& spectrum) {
    cv::Mat r;
    cv::dft(spectrum, r, cv::DFT_INVERSE | cv::DFT_SCALE | cv::DFT_REAL_OUTPUT);
    return from_mat64(r);
}

}  // namespace lcsn::fit::detail
