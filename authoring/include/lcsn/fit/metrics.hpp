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

// ---- Judging a synthesis against its example (docs/by-example.md section 4, "Structure") ----
//
// Two baselines computed from the example itself:
//   random phase  the example's own power spectrum with random phases (the periodic component's DFT
//                 magnitudes times the phases of the DFT of a white noise drawn from kRandomPhaseSeed;
//                 the mean kept): the best any Gaussian noise can do; the structure is gone;
//   halves        one half of the example against the other (split across the longer side): the best
//                 a synthesis can do at that size.
// And, for the spectrum only:
//   Gaussian field  a realisation of the stationary Gaussian noise whose *expected* periodogram is the
//                 example's (the periodic component's DFT times the DFT of a unit white Gaussian noise
//                 over sqrt(W H), seeds kGaussianFieldSeed + i; the mean kept). The random phase keeps
//                 the example's exact magnitudes, so its psd_distance is ~0; any random synthesis, even
//                 one whose expected spectrum is exactly the example's, also carries its realisation's
//                 periodogram noise, and psd_distance_gaussian_field (the mean over
//                 kGaussianFieldRealisations) is that floor at the example's size.
// patch_swd         sliced Wasserstein distance (W1, image value units) of the distributions of 8 x 8
//                   patches: kSwdProjections fixed random unit directions in R^64 (drawn once from
//                   kSwdSeed), patches at a stride that keeps at most kSwdMaxPatches per image, the
//                   1-D distances of the projections averaged. Deterministic; any two sizes >= 8 x 8.
//                   In structure_metrics the reference is the example's first half and every comparand
//                   a piece of the second half's size (the same sampling noise for all three): swd_halves
//                   against the example's second half, swd_random_phase against the random phase's
//                   second half, swd against the synthesis' second half (its top-left piece when its
//                   size is not the example's).
// psd_distance      RMS over kPsdBins radial bands of equal width relative to Nyquist (band k holds
//                   the frequencies of radius [k, k + 1) x 0.5 / kPsdBins cycles per pixel, DC left
//                   out) of log10 of the ratio of the band-averaged power spectral densities (power x W H)
//                   of the periodic components, in decades; kPsdFloor x the strongest band of the two is
//                   added to both (40 dB below it: the residue of the periodic + smooth decomposition in
//                   the deepest bands of a smooth texture does not count). Images of different sizes
//                   compare.
// structure_score   S = (swd_random_phase - swd) / (swd_random_phase - swd_halves): 0 = random-phase
//                   quality, 1 = another piece of the same texture (the example itself scores 1). NaN
//                   (JSON null) when the example has no structure headroom (swd_halves >= swd_random_phase).
constexpr int kSwdProjections = 64;
constexpr int kSwdPatch = 8;
constexpr int kSwdMaxPatches = 16384;
constexpr unsigned long long kSwdSeed = 0x5eed5eedULL;
constexpr unsigned long long kRandomPhaseSeed = 0x7a5eULL;
constexpr unsigned long long kGaussianFieldSeed = 0x6a55ULL;
constexpr int kGaussianFieldRealisations = 8;
constexpr int kPsdBins = 16;
constexpr double kPsdFloor = 1e-4;

struct StructureMetrics {
    double swd = 0.0;                        // example vs synthesis
    double swd_random_phase = 0.0;           // example vs its random-phase version
    double swd_halves = 0.0;                 // one half of the example vs the other
    double structure_score = 0.0;            // NaN when undefined (see above)
    double psd_distance = 0.0;               // example vs synthesis
    double psd_distance_random_phase = 0.0;  // example vs its random-phase version
    double psd_distance_gaussian_field = 0.0;  // example vs Gaussian fields of its spectrum (mean)
};

// The random-phase version of a plane (same size, same mean, same periodogram of the periodic component).
Plane random_phase(const Plane& example, unsigned long long seed = kRandomPhaseSeed);
// A Gaussian field of a plane's spectrum (same size and mean; expected periodogram of the periodic
// component = the plane's).
Plane gaussian_field(const Plane& example, unsigned long long seed);
// psd_distance of the example against kGaussianFieldRealisations Gaussian fields of its spectrum, averaged.
double psd_distance_gaussian_field(const Plane& example);
// The two halves of a plane across its longer side (left / right when W >= H, else top / bottom).
void split_halves(const Plane& p, Plane& first, Plane& second);
// Throws std::invalid_argument when a plane is smaller than 8 x 8.
double patch_swd(const Plane& a, const Plane& b);
double psd_distance(const Plane& a, const Plane& b);
// psd_distance in two steps, for one image compared with many: the band-averaged power spectral
// densities of a plane (kPsdBins values; an empty band is negative), and the distance of two such
// band lists (std::invalid_argument unless both hold kPsdBins). psd_distance(a, b) ==
// psd_distance_of_bands(psd_bands(a), psd_bands(b)), bit for bit.
std::vector<double> psd_bands(const Plane& p);
double psd_distance_of_bands(const std::vector<double>& a, const std::vector<double>& b);
// The band-averaged power spectral density of psd_distance, log10, kPsdBins values (empty bands: NaN).
std::vector<double> radial_log_psd(const Plane& p);
// Every measure above. The example must be at least 16 pixels on its longer side and 8 on the other
// (its halves hold 8 x 8 patches); std::invalid_argument otherwise.
StructureMetrics structure_metrics(const Plane& example, const Plane& synthesis);
// The same with the random-phase plane given (e.g. one already computed for display).
StructureMetrics structure_metrics(const Plane& example, const Plane& synthesis, const Plane& random_phase_plane);

// PSNR (dB) of `approx` against `reference` over the rectangle [x, x + w) x [y, y + h), with the peak
// taken as the reference's own range (max - min) over the rectangle: 10 log10(range^2 / MSE). Capped at
// 100 dB (exact fit); a flat reference (range 0) gives 100 dB when matched exactly, else 0 dB.
double block_psnr(const Plane& reference, const Plane& approx, int x, int y, int w, int h);

}  // namespace lcsn::fit
