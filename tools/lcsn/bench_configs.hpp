// The standard benchmark configurations of `lcsn bench`, built in code so that every backend (and any
// other benchmark or test) measures exactly the same textures.
//
// Each configuration is a texture with one output spot layer, cell size 1 texture unit, rendered at
// kBenchPixelsPerCell pixels per cell (scale 1 / 32 texture units per pixel), channel value:
//   J = 1, 4, 8, 20 Gaussians per kernel (one kernel in the bank), with
//   - a jittered distribution, 1 impulse per cell (subdivisions 1, jitter 1), and
//   - a Poisson distribution, 8 impulses per cell on average;
// signed uniform weights, the default cutoff (1e-3), no density control, no rotation or scale.
//
// The kernel of J Gaussians (bench_kernel) is deterministic: Gaussian i = 0..J-1 has
//   centre    r_i (cos a_i, sin a_i), r_i = 0.3 sqrt((i + 0.5) / J), a_i = 2.39996323 i (golden angle):
//             a sunflower spiral filling the disc of radius 0.3 cells (r_0 = 0 when J = 1)
//   sigma     (0.06 + 0.09 frac(0.5 + 0.618034 i), 0.06 + 0.09 frac(0.25 + 0.381966 i)) cells, in [0.06, 0.15]
//   rotation  0.9 i radians
//   amplitude -0.5 when i mod 3 = 2, else 1 (a few dark spots inside the bright ones)
// so the support radius stays below 0.3 + 3.72 x 0.15 = 0.86 cells (cutoff 1e-3) for every J, and the
// point evaluator visits 3 x 3 cells per pixel.
#pragma once

#include <string>
#include <vector>

#include "lcsn/model.hpp"

namespace lcsn::bench {

constexpr int kBenchSize = 1024;          // default image side, pixels
constexpr int kBenchPixelsPerCell = 32;   // scale = 1 / 32 texture units per pixel, cell size 1
constexpr double kBenchPoissonMean = 8.0; // impulses per cell of the Poisson configurations
constexpr int kBenchGaussians[] = {1, 4, 8, 20};

struct BenchConfig {
    std::string name;                     // e.g. "J8-jittered"
    int gaussians = 1;                    // per kernel
    DistributionType distribution = DistributionType::Jittered;
    double impulses_per_cell = 1.0;
    Texture texture;
};

// The kernel of `gaussians` Gaussians described above.
Kernel bench_kernel(int gaussians);

// One benchmark texture: a single spot layer with bench_kernel(gaussians) and the given distribution
// (jittered: impulses_per_cell must be a square s^2 of subdivisions s; Poisson: the mean).
Texture bench_texture(int gaussians, DistributionType distribution, double impulses_per_cell);

// The 8 standard configurations, in order: J = 1, 4, 8, 20 jittered (1 per cell), then the same J
// with Poisson (8 per cell).
std::vector<BenchConfig> standard_configs();

const char* distribution_name(DistributionType d);  // "jittered" / "poisson"

}  // namespace lcsn::bench
