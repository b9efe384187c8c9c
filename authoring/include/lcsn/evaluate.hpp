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
