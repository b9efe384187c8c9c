// Closed-form statistics of each layer: mean, variance and the quantities they are built from.
// Used for the Eq. 4 energy normalisation, `lcsn info`, and the statistical tests. See docs/model.md.
#pragma once

#include "lcsn/compiled.hpp"

namespace lcsn {

struct LayerMoments {
    double mean = 0.0;
    double variance = 0.0;
    double impulses_per_cell = 0.0;  // before the density test
    double keep_fraction = 1.0;      // expected fraction of impulses the density test keeps
    double kernel_integral = 0.0;    // E over the bank (and scale) of the integral of k, layer cells^2
    double kernel_integral_sq = 0.0; // E over the bank (and scale) of the integral of k^2
    double gaussian_evals = 0.0;     // expected (impulse, Gaussian) pairs whose support covers a point
    bool exact = true;               // false where a term is approximated (see docs/model.md)
};

// Statistics of layer `index` (its raw value, before normalisation).
LayerMoments layer_moments(const CompiledTexture& tex, int index);

// Exact integrals of one compiled kernel of a spot layer: of k and of k^2 (layer cells^2).
double kernel_integral(const CSpot& spot, int kernel);
double kernel_integral_sq(const CSpot& spot, int kernel);

// Fills mean and stddev of every layer of `tex` (density layers first: others may depend on them).
void compute_moments(CompiledTexture& tex);

}  // namespace lcsn
