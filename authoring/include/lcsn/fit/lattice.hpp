// lcsn by-example fitting: lattice analysis of an example (issue 11 item 2; docs/by-example.md section 10).
//
// Does the example repeat on a lattice, and if so, what are its two period vectors? From the normalised
// circular autocorrelation of the periodic component (mean removed, 1 at lag 0):
//  1. candidates: local maxima (3 x 3) of the autocorrelation over the lags |dx| < W/2, |dy| < H/2 (one
//     half-plane: the autocorrelation is symmetric), at least kLatticeMinPeriod pixels long, of value at
//     least kLatticeMinPeak, and *prominent*: the autocorrelation dips by at least kLatticeMinProminence
//     below the peak somewhere on the segment from lag 0 to it (a ridge, e.g. a wood grain, has no dip);
//  2. the basis: among the candidates at least half as strong as the strongest, the shortest is a, the
//     shortest not within 12 degrees of a's direction is b; (a, b) is then Lagrange-Gauss reduced
//     (a shortest, |a.b| <= |a|^2 / 2), with a in the half-plane x > 0 (or x = 0, y > 0) and a x b > 0;
//  3. refinement: around every lattice point i a + j b (|i|, |j| <= 4) inside the lag window, the
//     autocorrelation's local maximum within a quarter period (quadratic sub-pixel peak); a and b by
//     linear least squares over every point found. Rotation and shear are any basis; the slight
//     perspective of a photo blurs the peaks and the least squares give the mean basis.
// No two independent prominent peaks: no lattice (reason says which case: none, or one period only).
#pragma once

#include <string>

#include <glm/vec2.hpp>

#include "lcsn/fit/plane.hpp"

namespace lcsn::fit {

constexpr double kLatticeMinPeak = 0.2;        // autocorrelation value of a period peak (1 at lag 0)
constexpr double kLatticeMinProminence = 0.15; // dip on the way to the peak
constexpr double kLatticeMinPeriod = 3.0;      // pixels

struct Lattice {
    bool found = false;
    glm::dvec2 a{0.0, 0.0}, b{0.0, 0.0};       // period vectors, pixels (x right, y down); reduced basis
    double strength = 0.0;                     // mean autocorrelation at the refined lattice points
    int points = 0;                            // lattice points used by the least squares
    std::string reason;                        // found: "lattice"; else why not
};

// std::invalid_argument for a plane smaller than 16 x 16.
Lattice detect_lattice(const Plane& example);

// The Lagrange-Gauss reduced basis of (a, b), with the sign conventions above.
void reduce_basis(glm::dvec2& a, glm::dvec2& b);

}  // namespace lcsn::fit
