// lcsn by-example fitting: quality measures (docs/by-example.md, "Quality measures").
//
// PSNR is only meaningful between an image and an approximation of that same image: it is used for
// the block fits, never between an example and a synthesis (two realisations of a texture). Those are
// compared by statistics that do not depend on where features are:
//   log_spectrum_radial_db  RMS over radial frequency bands (width 1 / min(W, H) cycles per pixel,
//                           up to Nyquist 0.5) of 10 log10 of the ratio of the band-averaged power
//                           spectra, in dB;
//   log_spectrum_2d_db      the same over every frequency of the full 2-D spectrum, each power spectrum
//                           first smoothed by a 5 x 5 periodic box (a raw periodogram fluctuates by
//                           ~5.6 dB RMS per bin even between two realisations of one process);
//   histogram_wasserstein   1-D Wasserstein distance (earth mover's, W1) between the grey-level
//                           distributions, in the images' value units (mean |sorted a - sorted b|);
//   autocorrelation_ssim    SSIM (11 x 11 Gaussian window, sigma 1.5, dynamic range 2) between the
//                           central windows (half the image per axis) of the two normalised
//                           autocorrelations (DC removed, 1 at lag 0, circular, via the DFT): 1 = same.
// Spectra and autocorrelations are of the periodic components (periodic + smooth decomposition), DC
// excluded. Identical images give 0, 0, 0 and 1.
#pragma once

#include <vector>

#include "lcsn/fit/plane.hpp"

namespace lcsn::fit {

struct Metrics {
    double log_spectrum_radial_db = 0.0;
    double log_spectrum_2d_db = 0.0;
    double histogram_wasserstein = 0.0;
    double autocorrelation_ssim = 1.0;
};

// Throws std::invalid_argument when the sizes differ or a plane is smaller than 8 x 8.
Metrics compare_images(const Plane& a, const Plane& b);

double log_spectrum_distance_radial(const Plane& a, const Plane& b);
double log_spectrum_distance_2d(const Plane& a, const Plane& b);
double histogram_wasserstein(const Plane& a, const Plane& b);
double autocorrelation_ssim(const Plane& a, const Plane& b);

// PSNR (dB) of `approx` against `reference` over the rectangle [x, x + w) x [y, y + h), with the peak
// taken as the reference's own range (max - min) over the rectangle: 10 log10(range^2 / MSE). Capped at
// 100 dB (exact fit); a flat reference (range 0) gives 100 dB when matched exactly, else 0 dB.
double block_psnr(const Plane& reference, const Plane& approx, int x, int y, int w, int h);

}  // namespace lcsn::fit
