// lcsn CPU reference evaluator: the executable specification every other backend is checked against.
// Arithmetic is float32, in the order the shader library uses, so GPU results differ only by the
// transcendental functions' last bits. The precision contract: points are given as an integer
// cell (texture units, int32) plus a float offset in [0, 1), so results do not degrade far from
// the origin.
#pragma once

#include <algorithm>
#include <cstdint>

#include <glm/vec2.hpp>

#include "lcsn/compiled.hpp"

namespace lcsn {

struct Sample {
    float value = 0.f;
    glm::vec2 gradient{0.f};         // d value / d p, per texture unit
};

// A point in texture units: cell + offset, offset in [0, 1).
struct Point {
    glm::ivec2 cell{0};
    glm::vec2 offset{0.f};
};

// Splits a double-precision point (exact enough up to ~2^31 texture units).
Point split_point(glm::dvec2 p);

// One impulse, as generated for a lattice cell of a spot layer.
struct Impulse {
    glm::vec2 local{0.f};            // position inside its cell, [0, 1)^2 layer cells
    float weight = 0.f;              // 0 when the density test dropped it
    int kernel = 0;
    float cos_r = 1.f, sin_r = 0.f;  // rotation
    float inv_scale = 1.f;
};

// Number of impulses a cell holds before the density test. `rng` is the cell's stream, seeded with
// cell_seed(); Poisson layers take one draw from it, jittered layers none.
int impulse_count(const CSpot& spot, uint32_t& rng);

// Generates impulse `k` of a cell; `rng` is the cell's stream, advanced by exactly 7 draws.
// `cell` is the unwrapped cell (used for the density profile and the kernel grid).
Impulse make_impulse(const CompiledTexture& tex, const CSpot& spot, glm::ivec2 cell, int k,
                     uint32_t& rng);

// Wrapped cell (tile period) and its seed.
glm::ivec2 wrap_cell(glm::ivec2 cell, glm::ivec2 period);

// Calls f(impulse) for every impulse of lattice cell `cell` (unwrapped) of `spot` that the density
// test keeps, in generation order: the one loop the point evaluator and the renderer share.
template <typename F>
void for_each_impulse(const CompiledTexture& tex, const CSpot& spot, glm::ivec2 cell, F&& f);

// Density d in [0, 1] of a density source at a point of the owning layer's lattice.
float eval_density(const CompiledTexture& tex, const CDensity& density, int cell_size, glm::ivec2 cell,
                   glm::vec2 local);

// Density-role layer `index` mapped to [0, 1] at a texture point.
float eval_density_layer(const CompiledTexture& tex, int index, Point p);

// Raw (un-normalised) value and gradient of one layer.
Sample eval_layer_raw(const CompiledTexture& tex, int index, Point p);

// Kernel value and gradient at q (kernel coordinates, layer cells).
Sample eval_kernel(const CSpot& spot, int kernel, glm::vec2 q);

// The output map of compiled.hpp applied to the normalised Eq. 4 sum n and its gradient.
inline Sample map_output(const CompiledTexture& tex, float n, glm::vec2 grad) {
    const float scale = output_scale(tex);
    Sample s;
    s.value = static_cast<float>(tex.output.mid) + scale * n;
    s.gradient = scale * grad;
    if (tex.output.clamp) {
        if (s.value <= 0.f || s.value >= 1.f) s.gradient = glm::vec2(0.f);
        s.value = std::min(std::max(s.value, 0.f), 1.f);
    }
    return s;
}

// The texture's output value and gradient.
Sample evaluate(const CompiledTexture& tex, Point p);
inline Sample evaluate(const CompiledTexture& tex, glm::dvec2 p) { return evaluate(tex, split_point(p)); }

uint32_t cell_seed_of(const CSpot& spot, glm::ivec2 cell);

// ---- Footprint filtering (docs/model.md section 12) ----

// The footprint Gaussian, texture units^2: Sigma_f = sigma^2 (dpdx dpdx^T + dpdy dpdy^T), its minor axis
// widened to at most filtering::kMaxAnisotropy times shorter than the major one. lmax, lmin: eigenvalues
// (after widening), det = lmax * lmin.
struct Footprint {
    float xx = 0.f, xy = 0.f, yy = 0.f;
    float lmax = 0.f, lmin = 0.f, det = 0.f;
};
// Non-finite derivatives give the zero footprint (the unfiltered value): `finite` is then false.
Footprint make_footprint(glm::vec2 dpdx, glm::vec2 dpdy, float sigma, bool* finite = nullptr);

// Filtered value of layer `index`, faded towards its mean by the mean switch: mean + t (n_f - mean),
// gradient t grad n_f (the footprint held fixed).
Sample eval_layer_filtered(const CompiledTexture& tex, int index, Point p, const Footprint& fp);

// The footprint of a spot layer with an affine lattice M: M Sigma_f M^T (the layer's footprint in cells
// times cell_size^2, so it is used as a square lattice's); fp itself for the square lattice.
Footprint lattice_footprint(const CSpot& spot, const Footprint& fp);

// The reach cap of a spot layer: its footprint (lattice_footprint's) is scaled by this factor (<= 1) so
// that sqrt(m_max lmax) <= filtering::kMaxReach layer cells (beyond, the layer is under-filtered).
float filter_reach_scale(const CSpot& spot, const Footprint& fp);

// The layer's bound rho on (filtered std) / (unfiltered std), in [0, 1] (spot layers; for LRP layers the
// largest of its strata's), and the RMS bound of the mean switch's error in raw layer units:
// (1 - t) rho sigma (LRP: summed over strata in quadrature).
double filter_std_ratio(const CompiledTexture& tex, int index, const Footprint& fp);
double filter_switch_rms(const CompiledTexture& tex, int index, const Footprint& fp);

// The filtered output value and gradient; `dpdx`, `dpdy` are the screen derivatives of p (texture
// units per pixel), `sigma` the footprint's standard deviation in pixels. Non-finite derivatives
// fall back to evaluate(tex, p).
Sample evaluate_filtered(const CompiledTexture& tex, Point p, glm::vec2 dpdx, glm::vec2 dpdy,
                         float sigma = static_cast<float>(filtering::kSigma));
inline Sample evaluate_filtered(const CompiledTexture& tex, glm::dvec2 p, glm::vec2 dpdx, glm::vec2 dpdy,
                                float sigma = static_cast<float>(filtering::kSigma)) {
    return evaluate_filtered(tex, split_point(p), dpdx, dpdy, sigma);
}

template <typename F>
void for_each_impulse(const CompiledTexture& tex, const CSpot& spot, glm::ivec2 cell, F&& f) {
    uint32_t rng = cell_seed_of(spot, cell);
    const int n = impulse_count(spot, rng);
    for (int k = 0; k < n; ++k) {
        const Impulse imp = make_impulse(tex, spot, cell, k, rng);
        if (imp.weight != 0.f) f(imp);
    }
}

}  // namespace lcsn
