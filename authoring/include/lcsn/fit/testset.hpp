// lcsn by-example fitting: the project's generated test set (bricks, weaves, blobs, Gaussian sums,
// stochastic noise). Deterministic for a given seed on every platform (own PRNG, no std distributions).
// Used by the unit tests and by `lcsn fit --bench`; values lie in [0, 1].
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "lcsn/fit/plane.hpp"

namespace lcsn::fit {

enum class TestTexture { Bricks, Weave, Blobs, GaussianSum, Noise };

const std::vector<TestTexture>& test_textures();
const char* test_texture_name(TestTexture t);

// A width x height example of the class. `scale` is the feature size in pixels (brick height, thread
// period, blob size, Gaussian spacing, noise correlation length x 4): 16 suits 64-pixel blocks.
Plane generate_test_texture(TestTexture t, int width, int height, uint32_t seed, double scale = 16.0);

}  // namespace lcsn::fit
