// lcsn by-example fitting: an example image in, an lcsn asset out (`lcsn fit`, docs/by-example.md).
//
// Pipeline (the paper's section 4, after the LRP noise of Gilet et al. 2014):
//  1. the example (grey, or the luminance of a colour image) is cropped, if needed, to a whole number
//     of square blocks of B pixels (B = floor(min(W / GX, H / GY)), centred crop);
//  2. periodic + smooth decomposition, DFT; the structure region R holds a fraction r of the energy and
//     the structure image is the inverse DFT of R (spectrum.hpp);
//  3. the structure image is cut into GX x GY overlapping windows, one per block: block b's target is the
//     structure image times a separable partition-of-unity window w_b (1 inside the block, a cos^2 ramp
//     over a quarter block on each side of its border; sum_b w_b = 1 everywhere), padded with zeros to a
//     window of 2B x 2B pixels; J Gaussians are fitted to each (gaussians.hpp). The kernels placed back
//     on their blocks then sum to an approximation of the structure image with no seams (the
//     "reconstruction"); per-block PSNR is that reconstruction against the structure image, per block;
//  4. the energy outside R becomes a cosine LRP layer: the remaining frequencies sorted by energy are
//     cut into kStrata strata of equal energy; each stratum keeps at most 256 candidate frequencies
//     (all of them, with amplitudes ~ sqrt(power), or 256 drawn by systematic sampling in proportion to
//     power, with equal amplitudes), kCosines cosines per cell, and a cell side such that the cosines of
//     one cell, each spread over ~1 / cell^2 of the frequency plane by the window, cover the stratum's
//     bins (sqrt(W H cosines / bins)), and at least kLrpPeriods periods of its RMS frequency; amplitudes
//     are set so that the stratum's variance is its energy;
//  5. the asset: texture unit = 1/8 block (kUnitsPerBlock), so the spot layer's lattice cell (cell_size
//     8) is one block and LRP cells can be any multiple of B / 8 pixels; a jittered spot layer (one
//     impulse per cell, jitter kJitter, constant weights, kernel of the matching block or random), kernels
//     in cell units centred on the block centre; the LRP layer. The layer weights and the output map are
//     set from renders of each layer alone so that the synthesis has the example's mean and variance,
//     split between structure and grain as in the example (fraction of R vs the rest).
//
// Colour (3 or more channels; a 4th, alpha, is ignored): the structure region R, the block windows, the
// Gaussians' shapes (centres, sigmas, rotations), the LRP strata, cell sizes and candidate frequencies,
// the lattice and every seed are those of the luminance (Rec. 709: 0.2126 R + 0.7152 G + 0.0722 B). Per
// channel: the Gaussian amplitudes (linear least squares of the shared shapes against that channel's
// structure image restricted to R), one gain per LRP stratum (the channel's energy over the stratum's
// frequencies), the layer weights and the output map. The asset format has one scalar output, so a
// colour fit yields four assets: the luminance one and one per channel (R, G, B); rendered with the same
// parameters, the channel assets draw the same impulses and cosine phases, so the three renders are one
// colour image.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "lcsn/fit/gaussians.hpp"
#include "lcsn/fit/lattice.hpp"
#include "lcsn/fit/metrics.hpp"
#include "lcsn/fit/plane.hpp"
#include "lcsn/model.hpp"
#include "lcsn/render.hpp"

namespace lcsn::fit {

// Valid ranges of the options.
constexpr int kMaxGrid = 16;                 // blocks per axis (GX * GY <= limits::kMaxKernels = 256)
constexpr int kMinBlockPixels = 8;           // smallest block side
constexpr int kUnitsPerBlock = 8;            // texture units per block (the spot layer's cell_size)
constexpr int kStrata = 4;                   // LRP strata (fewer when there are fewer frequencies)
constexpr int kCosines = 8;                  // cosines per LRP cell (fewer when a stratum has fewer candidates)
constexpr double kLrpPeriods = 2.0;          // LRP cell side ~ this many periods of the stratum's RMS frequency
constexpr double kJitter = 0.1;              // spot impulse jitter (fraction of the cell)
// The lattice path (docs/by-example.md section 11): taken when detect_lattice finds a lattice and the
// analysed crop holds at least kLatticeMinPeriods x kLatticeMinPeriods of its cells.
constexpr int kLatticeMinPeriods = 2;
constexpr int kLatticeGaussiansPerJ = 4;     // Gaussians of the one lattice-cell kernel: min(64, 4 J)
constexpr double kLatticeMaxBasisError = 0.02;  // relative error of the integer lattice M allowed
// Largest pixel magnitude fitted (linear light; HDR highlights are far below it). Squares and their sums
// over the largest readable image (2^28 values) stay within float range: an HDR file whose exponents
// claim 4.6e30 overflowed the power spectrum to +Inf (fuzz_image).
constexpr double kMaxPixelMagnitude = 1e12;

// A bad input (unreadable image, NaN, too small, constant, ...): the message names it and says what was
// expected. `lcsn fit` exits with status 1.
struct FitError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

struct FitOptions {
    int blocks_x = 8, blocks_y = 8;          // GX x GY, each 1..16, GX * GY <= 256
    int gaussians = 8;                       // J, 1..64
    double ratio = 0.2;                      // r, (0, 1]
    Method method = Method::Lm;
    KernelSelectMode kernel_select = KernelSelectMode::Cell;  // Cell or Random
    int threads = 0;                         // 0 = all hardware threads
    bool lattice = true;                     // allow the lattice path (false: always lattice-free)
    bool lattice_forced = false;             // with lattice: keep the lattice path whenever it can be planned,
                                             // without comparing its spectrum with the lattice-free path's
    std::string name = "example";            // names the input in errors and the asset
    // Called from the calling thread with a stage name and the fraction of the whole fit done.
    std::function<void(const char* stage, double fraction)> progress;
};

// Checks the option ranges; throws FitError naming the option and the valid range.
void check_options(const FitOptions& options);

// One fitted channel (the luminance, or R, G, B).
struct ChannelFit {
    std::string label;                       // "luminance", "grey", "R", "G", "B"
    Texture texture;                         // a valid asset
    double mean = 0.0, variance = 0.0;       // of the example channel (cropped)
    double structure_energy = 0.0;           // variance held by R
    double remainder_energy = 0.0;           // the rest
};

struct FitResult {
    FitOptions options;
    int source_width = 0, source_height = 0; // the image as read
    int crop_x = 0, crop_y = 0;              // the analysed rectangle: [crop_x, crop_x + width) ...
    int width = 0, height = 0;
    int block_px = 0;                        // B
    double render_scale = 0.0;               // texture units per example pixel: kUnitsPerBlock / B
    bool colour = false;

    Plane example;                           // luminance (or grey), cropped
    std::vector<Plane> example_channels;     // colour: R, G, B cropped
    Plane structure;                         // structure image of the luminance
    Plane reconstruction;                    // the fitted kernels on their blocks (no jitter)
    Plane remainder_power;                   // power spectrum outside R (variance units)
    double structure_fraction = 0.0;         // energy of R / total, as reached
    int fit_pitch = 1;                       // LM: pixels between fitted samples (smooth structures)

    std::vector<std::vector<PixelGaussian>> kernels;  // per block (row-major), frame: pixels of the crop
    std::vector<double> block_psnr;          // per block (row-major), dB
    double mean_block_psnr = 0.0;
    double min_block_psnr = 0.0;

    // Which path the fit took: "lattice" (the structure is the mean tile over the detected lattice's
    // cells, one kernel per lattice cell) or "lattice-free" (the block pipeline); path_reason says why.
    std::string path = "lattice-free";
    std::string path_reason;
    Lattice lattice;                         // detect_lattice on the analysed crop (reason when not run)
    // Lattice path only: the spot layer's integer lattice M and cell_size N, the cells the tile was
    // averaged over, the cells whose offsets were measured, and the jitter estimated from them.
    std::array<int, 4> lattice_matrix{1, 0, 0, 1};
    int lattice_cell_size = kUnitsPerBlock;
    int lattice_cells = 0;
    int lattice_offset_cells = 0;
    double lattice_jitter = 0.0;
    double lattice_rotation_spread = 0.0;    // radians: the layer's impulse rotation is uniform in +-this
    // Where a lattice path was fitted: psd_distance (metrics.hpp) of each path's synthesis against the
    // example on the square the choice compares, the mean over the kPathChoiceRealisations syntheses
    // at path_choice_origins() (NaN when no lattice path was fitted).
    double choice_psd_lattice = std::numeric_limits<double>::quiet_NaN();
    double choice_psd_lattice_free = std::numeric_limits<double>::quiet_NaN();

    ChannelFit main;                         // the luminance (or grey) asset
    std::vector<ChannelFit> channels;        // colour: R, G, B
    double seconds = 0.0;                    // wall time of fit_example
};

// Converts an image (1, 2 = grey + alpha, 3, 4 = RGB + alpha channels) to the planes fitted. Throws
// FitError on NaN / Inf pixels or pixels of magnitude over kMaxPixelMagnitude (naming the first one) or
// an empty image.
Plane luminance_plane(const Image& image, const std::string& name);
std::vector<Plane> colour_planes(const Image& image);  // R, G, B (grey: one plane)
// A plane as a one-channel image, values as they are (what write_image and fit_example take).
Image plane_image(const Plane& p);

// Reads an example with OpenImageIO (any format and bit depth, as float). FitError when unreadable.
Image read_example(const std::string& path);

// The whole pipeline. Throws FitError for bad input (see check_options and docs/by-example.md).
FitResult fit_example(const Image& image, const FitOptions& options);

// Renders a fitted texture (value channel) at the example's pixel size: width x height pixels of
// 1 / render_scale texture units, starting at `origin` (texture units).
Image render_fitted(const Texture& texture, double render_scale, int width, int height,
                    glm::dvec2 origin = {0.0, 0.0}, int threads = 0);

// The synthesis of a fit: grey (1 channel) or, for a colour fit, RGB (3 channels).
Image synthesize(const FitResult& fit, int width, int height, glm::dvec2 origin = {0.0, 0.0});

// The luminance (or grey) plane of a synthesis.
Plane image_luminance(const Image& image);

// The lattice path is kept when its syntheses are closer to the example's radial spectrum than the
// lattice-free path's, as the mean psd_distance over this many syntheses of each (one synthesis'
// distance moves by about 0.1 between realisations, as much as the two paths differ; docs/by-example.md
// section 11). Realisation i is the synthesis starting at path_choice_origins()[i] (texture units, far
// apart, so the cells and their impulses are unrelated; the first is the origin).
constexpr int kPathChoiceRealisations = 4;
std::vector<glm::dvec2> path_choice_origins();

// The mean psd_distance (metrics.hpp) of `example` against the syntheses of `fit` of its size, one
// starting at each origin (texture units): a spectrum distance with less of one realisation's noise.
double mean_psd_distance(const Plane& example, const FitResult& fit, const std::vector<glm::dvec2>& origins);

// The fitted kernels drawn for display: each block's kernel alone, centred in a tile of `tile` pixels
// that spans 2 blocks; tiles in the block grid with 1-pixel gaps. Values in the structure's units.
Plane kernel_atlas(const FitResult& fit, int tile);

}  // namespace lcsn::fit
