// lcsn by-example fitting: spectra (OpenCV's DFT) and the structure / stochastic split of an example.
//
// Every spectrum is taken of the *periodic component* of the periodic + smooth decomposition
// (L. Moisan, "Periodic plus smooth image decomposition", JMIV 2011): u = p + s, where s is smooth
// and p is periodic, so that the jump between opposite borders of u (which the DFT sees as an edge
// and turns into a bright cross along the axes of the spectrum) goes into s. s is the solution of
// the discrete Poisson equation Laplacian(s) = v, v the border jumps; in Fourier
// s^(q, r) = v^(q, r) / (2 cos(2 pi q / W) + 2 cos(2 pi r / H) - 4), s^(0, 0) = 0, so mean(p) = mean(u).
//
// Power is in *variance units*: P(f) = |DFT(f)|^2 / (W H)^2, so that the sum of P over f != 0 is the
// variance of the plane (Parseval). Spectra are W x H, unshifted (DC at (0, 0)); frequency index
// (kx, ky) is the signed frequency (kx' / W, ky' / H) cycles per pixel with kx' = kx for kx <= W / 2,
// kx - W beyond (likewise ky).
#pragma once

#include <cstdint>
#include <vector>

#include "lcsn/fit/plane.hpp"

namespace lcsn::fit {

struct PeriodicSmooth {
    Plane periodic;                  // p
    Plane smooth;                    // s = u - p (zero mean)
};

PeriodicSmooth periodic_smooth(const Plane& u);

// Power spectrum in variance units (see above) of `u`, or of its periodic component when `periodic`.
// The DC term P(0, 0) = mean^2 is kept.
Plane power_spectrum(const Plane& u, bool periodic = true);

// Signed frequency of index k along an axis of n samples, in cycles per sample: k / n or (k - n) / n.
double signed_frequency(int k, int n);

// The structure / stochastic split of an example's periodic component (the paper's section 4, after
// the LRP noise): R is the set of highest-energy frequencies holding a fraction `ratio` of the energy
// (the DC term, i.e. the mean, is excluded from the energy and from R). Frequencies are taken in
// conjugate pairs, so R is symmetric and the structure image real; the pairs are added by decreasing
// energy until their sum reaches ratio x total, so the fraction reached is at least `ratio` and exceeds
// it by at most the last pair's share.
struct StructureSplit {
    Plane structure;                 // inverse DFT of the spectrum restricted to R: zero mean
    Plane remainder_power;           // power outside R (variance units), 0 on R and at DC
    std::vector<uint8_t> region;     // W x H, 1 on R
    double mean = 0.0;               // mean of the example
    double total_energy = 0.0;       // sum of P over f != 0: the periodic component's variance
    double structure_energy = 0.0;   // sum of P over R
    double fraction = 0.0;           // structure_energy / total_energy (0 when the total is 0)
};

// `periodic` is the periodic component (see periodic_smooth). ratio in (0, 1].
StructureSplit split_structure(const Plane& periodic, double ratio);

// Inverse DFT of a plane's spectrum restricted to `region` (W x H mask, e.g. StructureSplit::region),
// DC excluded: the structure image of another plane (a colour channel) for the same region R.
Plane restrict_to_region(const Plane& periodic, const std::vector<uint8_t>& region);

// A spectrum for display: log10(P + floor) centred (DC in the middle), for P in variance units. The
// floor is `floor_rel` x the largest non-DC value; values are returned unnormalised (log10 units).
Plane log_spectrum_image(const Plane& power, double floor_rel = 1e-6);

}  // namespace lcsn::fit
