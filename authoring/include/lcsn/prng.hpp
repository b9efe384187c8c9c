// lcsn PRNG: integer-only (uint32, wrapping), so that C++ and every shader dialect agree bit for bit.
// - lcsn_hash: Chris Wellons' "lowbias32" integer hash (full avalanche, bijective).
// - cell seeding: one hash of x * 0x9e3779b9 ^ y * 0x85ebca6b ^ layer seed. Each product is a
//   bijection of its coordinate, so nothing repeats within 2^32 cells per axis (Lagae's Morton seed
//   repeats every 2^16), and the hash makes neighbouring cells' seeds unrelated. (Until 2026-12-22:
//   the hash chained three times; one hash is about 1.3x faster per pixel on llvmpipe.)
// - stream: a full-period LCG (2^32) whose output is the state xor-shifted by 16. Every consumer
//   reads the top bits (u01 the top 24, rand_index the top 16, the Poisson count compares whole
//   words, the sign the top bit): those are the LCG's good bits, and the xor-shift folds them into
//   the low half. (Until 2026-12-22: PCG-RXS-M-XS's output permutation, which repairs the low bits
//   nothing here reads, at about 1.5x the per-pixel cost on llvmpipe.)
// - uniforms: the top 24 bits scaled by 2^-24, so the value is exact in float and lies in [0, 1).
// Every shader dialect mirrors these functions line by line; tests/unit/test_prng.cpp holds the
// golden vectors they all run.
#pragma once

#include <cstdint>

namespace lcsn {

inline uint32_t hash_u32(uint32_t x) {
    x ^= x >> 16;
    x *= 0x7feb352du;
    x ^= x >> 15;
    x *= 0x846ca68bu;
    x ^= x >> 16;
    return x;
}

// Seed of cell (x, y) of a layer. Cells are int32 cast to uint32 (two's complement, as in GLSL).
inline uint32_t cell_seed(int32_t x, int32_t y, uint32_t layer_seed) {
    return hash_u32((static_cast<uint32_t>(x) * 0x9e3779b9u) ^ (static_cast<uint32_t>(y) * 0x85ebca6bu) ^ layer_seed);
}

// Seed of layer `index` of a texture with seed `texture_seed` and per-layer seed `layer_seed`.
inline uint32_t layer_seed(uint32_t texture_seed, uint32_t index, uint32_t layer_seed_value) {
    return hash_u32(hash_u32(texture_seed ^ 0x85ebca6bu) ^ (index * 0x27d4eb2fu) ^ hash_u32(layer_seed_value));
}

// A layer seed moved to realisation `offset` (docs/model.md section 7): seed ^ hash(uint(offset)).
// Offset 0 is the identity (hash(0) = 0). The shader library's lcsn_reseed (LCSN_SEED_OFFSET).
inline uint32_t reseed(uint32_t seed, int32_t offset) { return seed ^ hash_u32(static_cast<uint32_t>(offset)); }

// The word a stream state gives: the state xor-shifted by 16 (its top 16 bits are the state's).
inline uint32_t rng_output(uint32_t state) { return state ^ (state >> 16u); }
// One stream step: the LCG state * 747796405 + 2891336453 (full period 2^32), then its output word.
inline uint32_t rng_next(uint32_t& state) {
    state = state * 747796405u + 2891336453u;
    return rng_output(state);
}

// Uniform float in [0, 1) from a random word: exact in float32.
inline float u01(uint32_t word) { return static_cast<float>(word >> 8u) * (1.0f / 16777216.0f); }

// Uniform index in [0, n) from a random word, n <= 65536; integer-only so shaders agree exactly.
inline uint32_t rand_index(uint32_t word, uint32_t n) { return ((word >> 16u) * n) >> 16u; }

}  // namespace lcsn
