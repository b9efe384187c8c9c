// Generated lattice images with known basis vectors, for the lattice analysis and lattice-path tests
// (test_lattice.cpp, test_fit_lattice.cpp), and their deterministic noise source (also test_fit.cpp).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

#include "lcsn/fit/plane.hpp"

namespace lcsn::test_images {

// Deterministic noise in [-1, 1).
struct Lcg {
    uint64_t s;
    explicit Lcg(uint64_t seed) : s(seed) {}
    double next() {
        s = s * 6364136223846793005ull + 1442695040888963407ull;
        return double(s >> 11) / 4503599627370496.0 - 1.0;
    }
};

// Elliptic Gaussian blobs on the lattice {i a + j b}, white noise of amplitude `noise` added. warp > 0:
// a slight perspective (keystone), the horizontal scale growing linearly down the image from 1 - warp to
// 1 + warp.
inline lcsn::fit::Plane lattice_image(glm::dvec2 a, glm::dvec2 b, int W, int H, double noise = 0.0, double warp = 0.0, uint64_t seed = 1) {
    const double det = a.x * b.y - a.y * b.x;
    const double sigma = 0.18 * std::min(glm::length(a), glm::length(b));
    lcsn::fit::Plane p(W, H);
    Lcg rng(seed);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            glm::dvec2 q(x + 0.5, y + 0.5);
            if (warp > 0.0) {  // keystone: rows shrink towards the top (horizontal period 16 s(y), mean 16)
                const double s = 1.0 - warp + 2.0 * warp * (y + 0.5) / H;
                q.x = W / 2.0 + (q.x - W / 2.0) / s;
            }
            const double ci = (q.x * b.y - q.y * b.x) / det, cj = (a.x * q.y - a.y * q.x) / det;
            double v = 0.0;
            for (int dj = -2; dj <= 2; ++dj)
                for (int di = -2; di <= 2; ++di) {
                    const glm::dvec2 c = (std::floor(ci) + di) * a + (std::floor(cj) + dj) * b;
                    const glm::dvec2 d = q - c;
                    v += std::exp(-0.5 * glm::dot(d, d) / (sigma * sigma));
                }
            p(x, y) = static_cast<float>(v + noise * rng.next());
        }
    return p;
}

}  // namespace lcsn::test_images
