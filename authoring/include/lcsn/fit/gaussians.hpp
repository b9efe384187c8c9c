// lcsn by-example fitting: J anisotropic Gaussians fitted to one block of a structure image.
//
// Two methods (docs/by-example.md):
//   Ellipse  the paper's own (section 4.1): threshold each polarity of the block at half its peak,
//            trace the outer contours (cv::findContours), fit an ellipse to each (cv::fitEllipse,
//            Fitzgibbon's direct least squares), turn each ellipse into a Gaussian whose half-peak
//            contour it is, keep the J largest, then solve their amplitudes by linear least squares.
//   Lm       (default) greedy initialisation: J times, take the peak of the (lightly smoothed)
//            residual, estimate a covariance from the second moments of the connected region above a
//            quarter of the peak, refine that single Gaussian by a few Levenberg-Marquardt steps and
//            subtract it; then Levenberg-Marquardt over all 6 J parameters together. The Jacobian is
//            accumulated only over the pixels inside each Gaussian's box (the bounding box of its
//            cut-off ellipse, m <= 2 ln(1/cutoff), ~3.7 sigma), the normal equations (6 J x 6 J, dense)
//            are solved by Cholesky; about 30 iterations.
// Parameters of the LM: amplitude A, centre (cx, cy) and the Cholesky factor L of the precision matrix
// P = L L^T, with log-diagonal entries (so P stays positive definite); after each step the centre is
// clamped to the window and the standard deviations to [sigma_min, sigma_max].
#pragma once

#include <cstdint>
#include <vector>

#include "lcsn/fit/plane.hpp"
#include "lcsn/model.hpp"

namespace lcsn::fit {

enum class Method { Lm, Ellipse };

const char* method_name(Method m);

// A Gaussian A exp(-m / 2), m = (x - c)^T P (x - c), in pixel coordinates of some frame.
struct PixelGaussian {
    double amplitude = 0.0;
    double cx = 0.0, cy = 0.0;
    double pxx = 1.0, pxy = 0.0, pyy = 1.0;   // precision matrix P = Sigma^-1, pixels^-2
};

// Truncation used while fitting and when drawing: the asset's cutoff (Gaussians end where they fall
// to this fraction of the peak), and the Mahalanobis radius sqrt(2 ln(1 / cutoff)) of that cut.
constexpr double kFitCutoff = 1e-3;
// Levenberg-Marquardt iterations of the joint stage.
constexpr int kLmIterations = 30;
double cut_radius();

// The problem: a window of `width` x `height` target samples whose sample (i, j) is the pixel centred at
// (x0 + pitch i + 0.5, y0 + pitch j + 0.5) in the frame the Gaussians are expressed in (pitch > 1: a
// subsampled grid, for smooth targets); the window covers [x0, x0 + pitch width) x [y0, y0 + pitch height).
struct FitWindow {
    int width = 0, height = 0;
    const float* target = nullptr;   // width * height, row-major
    double x0 = 0.0, y0 = 0.0;
    int pitch = 1;                   // pixels between samples
    double sigma_min = 0.5, sigma_max = 32.0;  // pixels, bounds of each standard deviation
};

struct FitStats {
    int iterations = 0;              // LM iterations run (joint stage)
    double initial_sse = 0.0;        // sum of squared residuals after initialisation
    double final_sse = 0.0;
};

// Fits (at most) J Gaussians to the window. Ellipse may return fewer when the block has fewer
// contours (possibly none). Deterministic.
std::vector<PixelGaussian> fit_gaussians(const FitWindow& w, int J, Method method, FitStats* stats = nullptr);

// Levenberg-Marquardt refinement of given Gaussians (all parameters jointly), `iterations` at most.
void refine_lm(const FitWindow& w, std::vector<PixelGaussian>& g, int iterations, FitStats* stats = nullptr);

// Linear least-squares amplitudes of fixed Gaussian shapes against a window (a small ridge keeps the
// system well posed).
void solve_amplitudes(const FitWindow& w, std::vector<PixelGaussian>& g);

// Adds the Gaussians (truncated at the cut) onto a plane whose pixel (x, y) has its centre at
// (x + 0.5, y + 0.5) in the Gaussians' frame. periodic: the plane wraps around (every periodic image
// of each Gaussian lands on it); else pixels outside are skipped.
void draw_gaussians(const std::vector<PixelGaussian>& g, Plane& plane, bool periodic);

// Standard deviations (s1 >= s2) and rotation of the first axis (from +x towards +y) of a precision matrix.
void sigma_rotation(const PixelGaussian& g, double& s1, double& s2, double& rotation);
// Precision matrix from standard deviations and rotation.
PixelGaussian from_sigma(double amplitude, double cx, double cy, double s1, double s2, double rotation);

// The model's Gaussian (layer cells) of a pixel Gaussian: centre relative to (ox, oy) pixels, lengths
// divided by `cell_px` pixels per cell.
Gaussian to_model(const PixelGaussian& g, double ox, double oy, double cell_px);

}  // namespace lcsn::fit
