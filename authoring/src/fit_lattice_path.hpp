// By-example fitting, internal: the lattice path of the fit (docs/by-example.md section 11).
//
// When detect_lattice finds two period vectors a, b (pixels of the analysed crop) and the crop holds at
// least kLatticeMinPeriods x kLatticeMinPeriods cells, the structure is the *mean tile*: the example
// resampled in lattice coordinates (u, v), x = origin + u a + v b, and averaged over every lattice cell
// inside the crop (a tile of tu x tv samples over the unit cell). The cells' offsets against the tile
// (the minimum of the mean squared difference over offsets within +-0.3 cell, over the samples inside
// the crop, with a parabola for the sub-step) give the spot layer's jitter, and the tile is averaged
// again with each cell realigned by its offset. Each cell's rotation against that tile gives the layer's
// rotation spread. The structure is every cell's tile (or its variant's) displaced by its offset and
// rotated by its rotation, as the synthesis draws it; the rest of the example goes to the grain.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <glm/mat2x2.hpp>
#include <glm/vec2.hpp>

#include "lcsn/fit/gaussians.hpp"
#include "lcsn/fit/lattice.hpp"
#include "lcsn/fit/plane.hpp"

namespace lcsn::fit::detail {

// The partition-of-unity window along one axis, t in blocks (block path, fit_pipeline.cpp) or
// lattice cells (lattice path) from the centre: 1 up to 0.5 - kPouOverlap, 0 from 0.5 + kPouOverlap,
// a squared-cosine ramp between, so that neighbouring windows sum to 1.
constexpr double kPouOverlap = 0.25;
double pou(double t);

struct LatticeModel {
    glm::dmat2 L{1.0};                // columns a, b (pixels)
    glm::dmat2 Linv{1.0};
    glm::dvec2 origin{0.0, 0.0};      // pixel position of lattice coordinates (0, 0)
    int tu = 8, tv = 8;               // tile samples along a and b
    int N = 1;                        // the spot layer's cell_size (texture units)
    std::array<int, 4> M{1, 0, 0, 1}; // its integer lattice (row-major), period vectors N M^-1 texture units
    double basis_error = 0.0;         // relative error of unit_px N M^-1 against (a, b)
    double jitter = 0.0;              // the spot layer's jitter (cells)
    int cells = 0;                    // cells (whole or partial) the first tile averaged
    std::vector<glm::ivec2> cell_index;    // cells whose offsets were measured
    std::vector<glm::dvec2> cell_offset;   // their offsets, lattice units (mean removed)
    glm::dvec2 centre{0.5, 0.5};      // lattice coordinates of the kernel's cell centre, in [0, 1)^2
    glm::dvec2 rotation_centre{0.5, 0.5};  // where the cells' rotations are measured about: the element's centroid
    std::vector<double> cell_rotation;     // the measured cells' rotations, radians (mean removed)
    double rotation_spread = 0.0;     // half-width of the layer's uniform impulse rotation, radians
    // Tile variants: the measured cells ranked by their mean brightness and cut into `variants` groups of
    // equal size (cell_variant, per measured cell); 1 when there are fewer than 4 cells per variant.
    int variants = 1;
    std::vector<int> cell_variant;
};

constexpr int kLatticeVariants = 4;        // tile variants at most (kernels, drawn at random per cell)

// The tile of variant k: the mean over that variant's cells (realigned), minus `offset` (the mean of the
// variants' means, so that the variants average to zero).
std::vector<Plane> variant_tiles(const Plane& example, const LatticeModel& lm);

// The variant image: every cell's tile (its variant's; cells not measured: `mean`) displaced by its
// offset and rotated by its rotation, under the cell kernel's partition-of-unity window; the structure
// the synthesis draws.
Plane variant_image(const std::vector<Plane>& tiles, const Plane& mean, const LatticeModel& lm, int w, int h);

// Decides whether the lattice path can be taken; fills lm (tile layout, integer lattice, offsets,
// jitter, centre) from the luminance. False with `reason` when it cannot (too few periods, degenerate
// or unrepresentable lattice).
bool plan_lattice(const Plane& example, const Lattice& lattice, double unit_px, LatticeModel& lm,
                  std::string& reason);

// The mean tile of a plane (the luminance or a colour channel) over the measured cells, each realigned
// by its offset (every cell, unaligned, when fewer than 4 were measured); mean removed.
Plane mean_tile(const Plane& example, const LatticeModel& lm);

// The tile's lattice-periodic image over a w x h crop.
Plane periodic_part(const Plane& tile, const LatticeModel& lm, int w, int h);

// The fit window of the one cell kernel: the tile's periodic image times the partition-of-unity window
// in lattice coordinates around the kernel's cell centre, in a pixel frame whose origin is that centre.
struct CellTarget {
    std::vector<float> t;
    FitWindow window;                 // target points into t
};
CellTarget cell_target(const Plane& tile, const LatticeModel& lm, int pitch);

// A Gaussian of the pixel frame of cell_target in the layer's cell coordinates g = L^-1 x.
PixelGaussian to_cell_frame(const PixelGaussian& g, const LatticeModel& lm);

}  // namespace lcsn::fit::detail
