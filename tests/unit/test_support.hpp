// Helpers shared by the statistics and render tests: textures built in code, and moment
// measurements with their standard errors.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "lcsn/compiled.hpp"
#include "lcsn/evaluate.hpp"
#include "lcsn/model.hpp"
#include "lcsn/moments.hpp"
#include "lcsn/prng.hpp"
#include "lcsn/render.hpp"

namespace lcsn_test {

using namespace lcsn;

// ---- Model builders ----

inline Gaussian gaussian(double sx, double sy, double rotation = 0.0, glm::dvec2 center = {0.0, 0.0}, double amplitude = 1.0) {
    Gaussian g;
    g.amplitude = amplitude;
    g.center = center;
    g.sigma = {sx, sy};
    g.rotation = rotation;
    return g;
}

inline Kernel kernel(std::vector<Gaussian> gs) {
    Kernel k;
    k.gaussians = std::move(gs);
    return k;
}

inline Distribution jittered(int subdivisions = 1, double jitter = 1.0) {
    Distribution d;
    d.type = DistributionType::Jittered;
    d.subdivisions = subdivisions;
    d.jitter = jitter;
    return d;
}

inline Distribution poisson(double mean) {
    Distribution d;
    d.type = DistributionType::Poisson;
    d.mean = mean;
    return d;
}

inline SpotLayer spot(std::vector<Kernel> kernels, Distribution dist = jittered(), WeightMode weights = WeightMode::SignedUniform) {
    SpotLayer l;
    l.kernels = std::move(kernels);
    l.distribution = dist;
    l.weights = weights;
    return l;
}

inline ProfileShape profile_shape(ShapeKind kind, glm::dvec2 center, glm::dvec2 size, double amplitude = 1.0,
                                  double softness = 0.5, double rotation = 0.0) {
    ProfileShape s;
    s.kind = kind;
    s.center = center;
    s.size = size;
    s.amplitude = amplitude;
    s.softness = softness;
    s.rotation = rotation;
    return s;
}

inline ProfileShape ellipse(glm::dvec2 center, glm::dvec2 radii, double amplitude = 1.0, double softness = 0.5,
                            double rotation = 0.0) {
    return profile_shape(ShapeKind::Ellipse, center, radii, amplitude, softness, rotation);
}

// A 2x2-cell periodic profile with two soft ellipses on a base of 0.15.
inline DensityProfile ellipse_profile() {
    DensityProfile p;
    p.period = {2, 2};
    p.base = 0.15;
    p.shapes.push_back(ellipse({0.6, 0.7}, {0.5, 0.3}, 0.8, 0.5, 0.4));
    p.shapes.push_back(ellipse({1.5, 1.4}, {0.35, 0.35}, 0.6, 0.0));
    return p;
}

// A 3x2-cell periodic image profile: a smooth bump pattern, 12 x 8 texels.
inline DensityImage image_profile() {
    DensityImage im;
    im.period = {3, 2};
    im.size = {12, 8};
    for (int j = 0; j < im.size.y; ++j)
        for (int i = 0; i < im.size.x; ++i) {
            const double v = 0.5 + 0.45 * std::sin(2.0 * M_PI * (i + 0.5) / 12.0 * 2.0) * std::cos(2.0 * M_PI * (j + 0.5) / 8.0);
            im.values.push_back(std::min(1.0, std::max(0.0, v + ((i * 7 + j * 3) % 5 == 0 ? -0.3 : 0.0))));
        }
    return im;
}

inline LrpLayer lrp(int cell_size, int cosines, std::vector<LrpFrequency> freqs) {
    LrpLayer l;
    LrpStratum st;
    st.cell_size = cell_size;
    st.cosines = cosines;
    st.frequencies = std::move(freqs);
    l.strata.push_back(st);
    return l;
}

// A texture whose output is the normalised layers mapped to mid + amplitude * n, not clamped.
inline Texture texture(std::vector<Layer> layers, uint32_t seed = 1, double mid = 0.5, double amplitude = 0.1) {
    Texture t;
    t.seed = seed;
    t.output.mid = mid;
    t.output.amplitude = amplitude;
    t.output.clamp = false;
    t.layers = std::move(layers);
    return t;
}

inline const CSpot& spot_of(const CompiledTexture& tex, int layer) {
    return std::get<CSpot>(tex.layers[static_cast<size_t>(layer)].body);
}

// ---- Measurements ----

// Moments of a sample, with standard errors from independent groups (jackknife over groups).
struct Measured {
    double mean = 0.0, var = 0.0;
    double se_mean = 0.0, se_var = 0.0;
    long n = 0;
    bool finite = true;
};

// Per-group sums -> moments and jackknife standard errors (the groups must be independent).
inline Measured from_groups(const std::vector<double>& s1, const std::vector<double>& s2, const std::vector<long>& cnt) {
    Measured m;
    double t1 = 0.0, t2 = 0.0;
    long tn = 0;
    for (size_t g = 0; g < s1.size(); ++g) {
        t1 += s1[g];
        t2 += s2[g];
        tn += cnt[g];
    }
    m.n = tn;
    m.mean = t1 / tn;
    m.var = t2 / tn - m.mean * m.mean;
    const size_t G = s1.size();
    double jm = 0.0, jv = 0.0;
    std::vector<double> em(G), ev(G);
    for (size_t g = 0; g < G; ++g) {
        const double n = static_cast<double>(tn - cnt[g]);
        em[g] = (t1 - s1[g]) / n;
        ev[g] = (t2 - s2[g]) / n - em[g] * em[g];
        jm += em[g];
        jv += ev[g];
    }
    jm /= G;
    jv /= G;
    double qm = 0.0, qv = 0.0;
    for (size_t g = 0; g < G; ++g) {
        qm += (em[g] - jm) * (em[g] - jm);
        qv += (ev[g] - jv) * (ev[g] - jv);
    }
    m.se_mean = std::sqrt((G - 1.0) / G * qm);
    m.se_var = std::sqrt((G - 1.0) / G * qv);
    return m;
}

// Renders independent tiles (tile_px^2 pixels, `scale` texture units per pixel) at random
// origins spread over +-spread texture units around `center`, and accumulates the output value.
// Tiles far apart relative to the kernel support are independent; the origins are random reals,
// so the pixel lattice samples every phase of the layer's period.
struct TileSampler {
    const CompiledTexture* tex;
    int tile_px;
    double scale;
    glm::dvec2 center;
    double spread;
    std::mt19937_64 rng;
    std::vector<double> s1, s2;
    std::vector<long> cnt;
    bool finite = true;
    TileSampler(const CompiledTexture& t, int px, double sc, uint32_t seed, glm::dvec2 c = {0.0, 0.0}, double sp = 2.0e4)
        : tex(&t), tile_px(px), scale(sc), center(c), spread(sp), rng(seed) {}
    void add(int tiles) {
        std::uniform_real_distribution<double> U(-1.0, 1.0);
        for (int t = 0; t < tiles; ++t) {
            RenderParams rp;
            rp.width = rp.height = tile_px;
            rp.scale = scale;
            rp.threads = 2;
            rp.origin = center + glm::dvec2(U(rng), U(rng)) * spread;
            const Image img = render(*tex, rp);
            double a = 0.0, b = 0.0;
            for (float v : img.pixels) {
                if (!std::isfinite(v)) finite = false;
                a += v;
                b += double(v) * v;
            }
            s1.push_back(a);
            s2.push_back(b);
            cnt.push_back(static_cast<long>(img.pixels.size()));
        }
    }
    Measured result() const {
        Measured m = from_groups(s1, s2, cnt);
        m.finite = finite;
        return m;
    }
};

inline Measured measure_render(const CompiledTexture& tex, int tiles, int tile_px, double scale, uint32_t seed,
                               glm::dvec2 center = {0.0, 0.0}, double spread = 2.0e4) {
    TileSampler ts(tex, tile_px, scale, seed, center, spread);
    ts.add(tiles);
    return ts.result();
}

// Raw values of layer `layer` at n independent points: point i lies in its own block of
// `spacing` texture units (spacing > 2 x support + 2 cells, so no impulse reaches two points), at
// a uniformly random position inside the block (spacing must be a multiple of the layer's period
// in texture units, so that the points are uniform over the period). Split into 64 groups for
// the standard errors.
inline Measured measure_points(const CompiledTexture& tex, int layer, long n, int spacing, uint32_t seed,
                               glm::ivec2 base = {0, 0}) {
    const int groups = 64;
    std::vector<double> s1(groups, 0.0), s2(groups, 0.0);
    std::vector<long> cnt(groups, 0);
    bool finite_part[2] = {true, true};
    const auto work = [&](int part) {
        std::mt19937_64 rng(seed * 1000003ull + static_cast<uint64_t>(part));
        std::uniform_real_distribution<float> U(0.f, 1.f);
        const long side = 4096;  // blocks per row
        for (int g = part; g < groups; g += 2) {
            for (long i = g; i < n; i += groups) {
                Point p;
                const long bx = i % side, by = i / side;
                const int32_t ox = static_cast<int32_t>(std::uniform_int_distribution<int>(0, spacing - 1)(rng));
                const int32_t oy = static_cast<int32_t>(std::uniform_int_distribution<int>(0, spacing - 1)(rng));
                p.cell = glm::ivec2(static_cast<int32_t>(static_cast<uint32_t>(base.x) + static_cast<uint32_t>(bx * spacing + ox)),
                                    static_cast<int32_t>(static_cast<uint32_t>(base.y) + static_cast<uint32_t>(by * spacing + oy)));
                p.offset = glm::vec2(std::min(U(rng), 0.99999994f), std::min(U(rng), 0.99999994f));
                const Sample s = eval_layer_raw(tex, layer, p);
                if (!std::isfinite(s.value) || !std::isfinite(s.gradient.x) || !std::isfinite(s.gradient.y))
                    finite_part[part] = false;
                s1[static_cast<size_t>(g)] += s.value;
                s2[static_cast<size_t>(g)] += double(s.value) * s.value;
                ++cnt[static_cast<size_t>(g)];
            }
        }
    };
    std::thread th(work, 1);
    work(0);
    th.join();
    Measured m = from_groups(s1, s2, cnt);
    m.finite = finite_part[0] && finite_part[1];
    return m;
}

}  // namespace lcsn_test
