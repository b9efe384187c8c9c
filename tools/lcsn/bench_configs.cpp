#include "bench_configs.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace lcsn::bench {
namespace {

double frac(double x) { return x - std::floor(x); }

}  // namespace

Kernel bench_kernel(int gaussians) {
    if (gaussians < 1 || gaussians > limits::kMaxGaussians)
        throw std::invalid_argument("bench kernel: " + std::to_string(gaussians) + " Gaussians, 1.." +
                                    std::to_string(limits::kMaxGaussians) + " expected");
    constexpr double kGoldenAngle = 2.39996322972865332;  // pi (3 - sqrt 5)
    Kernel k;
    for (int i = 0; i < gaussians; ++i) {
        Gaussian g;
        const double r = gaussians == 1 ? 0.0 : 0.3 * std::sqrt((i + 0.5) / gaussians);
        const double a = kGoldenAngle * i;
        g.center = glm::dvec2(r * std::cos(a), r * std::sin(a));
        g.sigma = glm::dvec2(0.06 + 0.09 * frac(0.5 + 0.6180339887498949 * i),
                             0.06 + 0.09 * frac(0.25 + 0.3819660112501051 * i));
        g.rotation = 0.9 * i;
        g.amplitude = i % 3 == 2 ? -0.5 : 1.0;
        k.gaussians.push_back(g);
    }
    return k;
}

const char* distribution_name(DistributionType d) {
    return d == DistributionType::Jittered ? "jittered" : "poisson";
}

Texture bench_texture(int gaussians, DistributionType distribution, double impulses_per_cell) {
    Texture t;
    t.name = "bench-J" + std::to_string(gaussians) + "-" + distribution_name(distribution);
    t.description = "lcsn bench standard configuration (tools/lcsn/bench_configs.hpp)";
    t.seed = 1;
    SpotLayer l;
    l.name = "spots";
    l.cell_size = 1;
    l.weights = WeightMode::SignedUniform;
    l.distribution.type = distribution;
    if (distribution == DistributionType::Jittered) {
        const int s = static_cast<int>(std::lround(std::sqrt(impulses_per_cell)));
        if (s < 1 || s * s != impulses_per_cell)
            throw std::invalid_argument("bench texture: a jittered distribution needs a square number of impulses per cell");
        l.distribution.subdivisions = s;
        l.distribution.jitter = 1.0;
    } else {
        l.distribution.mean = impulses_per_cell;
    }
    l.kernels.push_back(bench_kernel(gaussians));
    t.layers.emplace_back(std::move(l));
    return t;
}

std::vector<BenchConfig> standard_configs() {
    std::vector<BenchConfig> out;
    for (DistributionType d : {DistributionType::Jittered, DistributionType::Poisson}) {
        const double ipc = d == DistributionType::Jittered ? 1.0 : kBenchPoissonMean;
        for (int j : kBenchGaussians) {
            BenchConfig c;
            c.name = "J" + std::to_string(j) + "-" + distribution_name(d);
            c.gaussians = j;
            c.distribution = d;
            c.impulses_per_cell = ipc;
            c.texture = bench_texture(j, d, ipc);
            out.push_back(std::move(c));
        }
    }
    return out;
}

}  // namespace lcsn::bench
