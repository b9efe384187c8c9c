// GENERATED FILE -- do not edit. Source: shaderlib/src/lcsn.lcsl; regenerate with
// `python3 shaderlib/generate.py` (a test fails when this file differs from the source).
// Dialect: HLSL (Shader Model 5+).
// ============================================================================================
// lcsn shader library: Locally Controlled Spot Noise (Pavie, Gilet, Dischler, Ghazanfarpour,
// WSCG 2016), evaluated per pixel, bit-compatible with the CPU reference evaluator of lcsn
// (authoring/src/evaluate.cpp): integer and PRNG results are identical, float results agree to
// float rounding (docs/shaderlib.md states the tolerances the parity tests hold it to).
//
// Everything the model has: the PRNG and cell seeding, multi-Gaussian kernels with the tapered
// cut-off (value and analytic gradient), spot layers with jittered or Poisson impulses, density
// control by a constant, a periodic profile (analytic shapes or an image) or a global density
// layer, kernel choice per cell / at random / by density, per-impulse rotation and scale, the
// windowed cosine LRP layer, the normalised composite, normals, tileable mode, and the
// integer-cell + offset entry point for large worlds.
//
// The texture itself is data: lcsn's pack_gpu() (authoring/include/lcsn/gpu_pack.hpp) turns a
// compiled asset into an array of float4 that this file reads through ONE hook, lcsn_fetch(index).
// Two ready implementations (a uniform array and an RGBA32F texture), or bring your own.
//
// Naming: every public function and uniform starts with lcsn_, every macro with LCSN_;
// lcsn_impl_* is the private implementation (do not call it, it may change). No overloading.
// License: MIT (same as the lcsn repository).
// ============================================================================================
// Dialect: HLSL, Shader Model 5.0 and later (FXC, DXC, glslang), Unity and Unreal friendly.
//   #define LCSN_DATA_TEXTURE 1      // options first (see "Options" below)
//   #include "lcsn.hlsl"
//   float4 main(float4 pos : SV_Position, float2 uv : TEXCOORD0) : SV_Target {
//       float3 e = lcsn_eval_uv(uv * 8.0);
//       return float4(e.xxx, 1.0);
//   }
// Unity (Shader Graph Custom Function, File mode): include this file and wrap lcsn_eval_uv in a
// function named MyNoise_float(float2 UV, out float3 Out). Unreal: map the folder with
// AddShaderSourceDirectoryMapping and #include it from a .ush; call it from a Custom node.
// In an engine, LCSN_FETCH_CUSTOM=1 lets you read the data from a StructuredBuffer instead.
// ============================================================================================

#ifndef LCSN_HLSL
#define LCSN_HLSL

// ---- Options: define any of these before including this file. Defaults shown. ----------------
// Data access (the hook lcsn_fetch):
#ifndef LCSN_FETCH_CUSTOM
#define LCSN_FETCH_CUSTOM 0        // 1: you define float4 lcsn_fetch(int index) before including this file
#endif
#ifndef LCSN_DATA_TEXTURE
#define LCSN_DATA_TEXTURE 0        // 1: data in the RGBA32F texture lcsn_data_tex; 0: in the uniform array lcsn_data
#endif
#ifndef LCSN_DATA_SIZE
#define LCSN_DATA_SIZE 1024        // float4 in the uniform array; at least the packed size (GpuData::data.size())
#endif
#ifndef LCSN_DATA_WIDTH
#define LCSN_DATA_WIDTH 256        // texels per row of lcsn_data_tex (gpu_layout::kTexelsPerRow)
#endif
// Realisation:
#ifndef LCSN_SEED_OFFSET
#define LCSN_SEED_OFFSET 0         // int expression (e.g. a uniform's name): realisation lcsn_reseed(seed, it) of every layer; 0 = as packed
#endif
// Features (compile out what a texture does not use; lcsn_supported() tells whether it fits):
#ifndef LCSN_ENABLE_LRP
#define LCSN_ENABLE_LRP 1          // 0: no cosine LRP layers (they evaluate to 0)
#endif
#ifndef LCSN_ENABLE_DENSITY_LAYERS
#define LCSN_ENABLE_DENSITY_LAYERS 1  // 0: no global density fields from density-role layers (read as d = 1)
#endif
#ifndef LCSN_ENABLE_DENSITY_MAPS
#define LCSN_ENABLE_DENSITY_MAPS 1    // 0: no periodic profile or image densities (keep test, kernel choice; read as d = 1)
#endif
#ifndef LCSN_ENABLE_KERNEL_PER_IMPULSE
#define LCSN_ENABLE_KERNEL_PER_IMPULSE 1  // 0 (with LCSN_KERNEL_HOIST 1): no per-impulse kernel read in output layers (one of several kernels evaluates to 0)
#endif
#ifndef LCSN_ENABLE_FILTER_PER_IMPULSE
#define LCSN_ENABLE_FILTER_PER_IMPULSE 1  // 0 (with LCSN_FILTER_HOIST 1): lcsn_eval_filtered has no per-impulse footprint convolution (an output spot layer with a rotation or scale range or several kernels filters to 0)
#endif
// Speed (the values do not change):
#ifndef LCSN_KERNEL_BRANCHLESS
#define LCSN_KERNEL_BRANCHLESS 1   // 1: every Gaussian term computed, its amplitude zeroed past the cut (no branch); 0: a branch per term
#endif
#ifndef LCSN_KERNEL_HOIST
#define LCSN_KERNEL_HOIST 0        // 1: an output spot layer of one kernel reads its Gaussians from the data once per point (a local array of LCSN_MAX_GAUSSIANS float4 + float2), not per impulse (gl::feature_defines sets it where it pays on llvmpipe; unmeasured on GPUs); 0: per impulse
#endif
#ifndef LCSN_FILTER_HOIST
#define LCSN_FILTER_HOIST 0        // 1: lcsn_eval_filtered convolves a one-kernel, fixed-frame layer's Gaussians with the footprint once per point (a local array of LCSN_MAX_GAUSSIANS float4 + float2; gl::feature_defines sets it where it pays on llvmpipe; unmeasured on GPUs); 0: per impulse
#endif
// Loop bounds (compile-time, for GLSL ES / HLSL / Godot; the defaults are the model's limits, so
// every valid texture is evaluated exactly; smaller values are faster but truncate silently:
// compare with GpuData's max_* fields):
#ifndef LCSN_MAX_LAYERS
#define LCSN_MAX_LAYERS 16         // layers of a texture
#endif
#ifndef LCSN_MAX_GAUSSIANS
#define LCSN_MAX_GAUSSIANS 64      // Gaussians per kernel
#endif
#ifndef LCSN_MAX_IMPULSES
#define LCSN_MAX_IMPULSES 512      // impulses per lattice cell (jittered: s*s <= 64; Poisson: lo + table <= 512)
#endif
#ifndef LCSN_MAX_CELL_SPAN
#define LCSN_MAX_CELL_SPAN 19      // lattice cells visited per axis: ceil(2 * support) + 1, support <= 8
#endif
#ifndef LCSN_MAX_FILTER_CELL_SPAN
#define LCSN_MAX_FILTER_CELL_SPAN 34 // lattice cells visited per axis by the filtered evaluation: ceil(2 (support + reach)) + 1, reach <= 8
#endif
#ifndef LCSN_MAX_SHAPES
#define LCSN_MAX_SHAPES 32         // shapes of a density profile
#endif
#ifndef LCSN_MAX_STRATA
#define LCSN_MAX_STRATA 16         // strata of an LRP layer
#endif
#ifndef LCSN_MAX_COSINES
#define LCSN_MAX_COSINES 64        // cosines per LRP cell
#endif
// Specialisation (docs/shaderlib.md section 9): lcsn pack --format glsl|glsl-es|hlsl|godot|godot3 sets
// these to an asset's structure (the value every spot layer has; -1: read from the data). Read only at
// the seam: lcsn_layer_count, lcsn_impl_load_spot, lcsn_impl_kernel_range.
#ifndef LCSN_SPEC_LAYERS
#define LCSN_SPEC_LAYERS -1        // layer count (header INFO.y)
#endif
#ifndef LCSN_SPEC_DISTRIBUTION
#define LCSN_SPEC_DISTRIBUTION -1  // distribution of every spot layer (LCSN_DIST_*)
#endif
#ifndef LCSN_SPEC_SUBDIVISIONS
#define LCSN_SPEC_SUBDIVISIONS -1  // jittered subdivisions s of every spot layer
#endif
#ifndef LCSN_SPEC_WEIGHTS
#define LCSN_SPEC_WEIGHTS -1       // weights mode of every spot layer (LCSN_WEIGHTS_*)
#endif
#ifndef LCSN_SPEC_SELECT_MODE
#define LCSN_SPEC_SELECT_MODE -1   // kernel choice of every spot layer (LCSN_SELECT_*)
#endif
#ifndef LCSN_SPEC_KEEP
#define LCSN_SPEC_KEEP -1          // keep-test density type of every spot layer (LCSN_DENSITY_*)
#endif
#ifndef LCSN_SPEC_SELECT_TYPE
#define LCSN_SPEC_SELECT_TYPE -1   // kernel-choice density type of every spot layer (LCSN_DENSITY_*)
#endif
#ifndef LCSN_SPEC_KERNELS
#define LCSN_SPEC_KERNELS -1       // kernel bank size of every spot layer
#endif
#ifndef LCSN_SPEC_GAUSSIANS
#define LCSN_SPEC_GAUSSIANS -1     // Gaussian count of every kernel of every spot layer
#endif
#ifndef LCSN_SPEC_CELL_SPAN
#define LCSN_SPEC_CELL_SPAN -1     // cells visited per axis by every spot layer (ceil(2 r + window span - 1) + 1, ceil(2 r) + 1 for the whole cell; the same for all), a compile-time trip count
#endif
#ifndef LCSN_SPEC_POISSON_SCAN
#define LCSN_SPEC_POISSON_SCAN -1  // Poisson tables of at most this many entries (1..16) counted by a linear scan, not a binary search
#endif
#ifndef LCSN_SPEC_OUTPUT_ONLY
#define LCSN_SPEC_OUTPUT_ONLY -1   // 1: DISTRIBUTION, SUBDIVISIONS, WEIGHTS, SELECT_MODE, KEEP, SELECT_TYPE and KERNELS describe the output-role spot layers only, and density-role spot layers keep their data's values (set when no density layer is evaluated at run time, every one baked: then only lcsn_layer_raw and lcsn_impulse read them); -1: those describe every spot layer
#endif
// Footprint filtering (docs/model.md section 12): GENERATED from the one copy of the constants,
// authoring/include/lcsn/model.hpp namespace filtering. LCSN_FILTER_SIGMA is an option.
#ifndef LCSN_FILTER_SIGMA
#define LCSN_FILTER_SIGMA 0.5                // footprint standard deviation, pixels (LCSN_FILTER_SIGMA in shaders)
#endif
#define LCSN_FILTER_MAX_ANISOTROPY 16.0      // footprint axes ratio cap: the minor axis is widened to major / 16
#define LCSN_FILTER_FADE_START 0.125         // bound on filtered / unfiltered std at which a layer starts fading to its mean
#define LCSN_FILTER_FADE_END 0.0625          // at or below this bound the layer returns its mean (nothing is evaluated)
#define LCSN_FILTER_MAX_REACH 8.0            // layer cells: sqrt(m_max x footprint major variance) is capped at this
#define LCSN_POISSON_SEARCH_STEPS 9  // binary search steps: ceil(log2(256 + 1)) for a 256-entry table

// Packed layout and enum values: GENERATED from shaderlib/src/layout.json (docs/shaderlib.md
// section 4), the one table the packer (gpu_layout.hpp) is generated from too.
#define LCSN_LAYOUT_VERSION 3                // layout version (header INFO.x; lcsn_supported checks it)
#define LCSN_FEATURE_LRP 1                   // feature bit (header INFO.w): has an LRP layer (needs LCSN_ENABLE_LRP)
#define LCSN_FEATURE_DENSITY_LAYERS 2        // feature bit (header INFO.w): references a density-role layer (needs LCSN_ENABLE_DENSITY_LAYERS)
#define LCSN_FEATURE_DENSITY_MAPS 4          // feature bit (header INFO.w): a profile or image density in a keep test or kernel choice (needs LCSN_ENABLE_DENSITY_MAPS)
#define LCSN_FEATURE_FILTER_PER_IMPULSE 8    // feature bit (header INFO.w): an output spot layer with a rotation or scale range or more than one kernel: lcsn_eval_filtered convolves its kernels with the footprint per impulse (needs LCSN_ENABLE_FILTER_PER_IMPULSE)
#define LCSN_FEATURE_KERNEL_PER_IMPULSE 16   // feature bit (header INFO.w): an output spot layer with more than one kernel: its kernel is read per impulse (needs LCSN_ENABLE_KERNEL_PER_IMPULSE)
#define LCSN_HDR_INFO 0                      // (layout version, layer count, total float4 count, feature bits)
#define LCSN_HDR_OUTPUT 1                    // (output.mid, float(output_norm * output.amplitude), clamp (0/1), summed layer count)
#define LCSN_HDR_TILE 2                      // (tile_period.x (texture units; informative), tile_period.y, 0, 0)
#define LCSN_HDR_NEEDS 3                     // (max impulses per cell, max Gaussians per kernel, max lattice cells per axis, max profile shapes)
#define LCSN_HDR_NEEDS2 4                    // (max cosines per LRP cell, max LRP strata, max frequencies per stratum, max Poisson table size)
#define LCSN_HDR_LAYERS 5                    // float4 5 + k holds layers 4 k .. 4 k + 3
#define LCSN_HDR_SIZE 9                      // float4 per header
#define LCSN_REC_KIND 0                      // (type (LCSN_LAYER_*), role (LCSN_ROLE_*), summed (output with weight > 0), spot: cell_size; LRP: strata count)
#define LCSN_REC_SEED 1                      // (seed hi16, seed lo16, float(mean), float(stddev))
#define LCSN_REC_NORM 2                      // (float(weight / stddev) (Eq. 4; 0 if not summed), float(density_map.mid), float(density_map.amplitude), spot: support (cells))
#define LCSN_REC_SPOT_PERIOD_CUT 3           // (period.x (layer cells, 0 = not tiled), period.y, m_max, alpha)
#define LCSN_REC_SPOT_TAPER_DIST 4           // (beta, weights mode (LCSN_WEIGHTS_*), distribution (LCSN_DIST_*), subdivisions)
#define LCSN_REC_SPOT_POISSON 5              // (jitter, poisson_lo, Poisson table size, Poisson table offset)
#define LCSN_REC_SPOT_SELECT 6               // (kernel choice (LCSN_SELECT_*), grid.x, grid.y, kernel count)
#define LCSN_REC_SPOT_ROTATION 7             // (kernel table offset, rotation.min, rotation.range, rotation.layer (-1: random))
#define LCSN_REC_SPOT_SCALE 8                // (scale.min, scale.range, scale.layer (-1: random), 0)
#define LCSN_REC_SPOT_DENSITY 9              // density source of the keep test
#define LCSN_REC_SPOT_SELECT_DENSITY 12      // density source of kernel choice by density
#define LCSN_REC_SPOT_LATTICE 15             // (lattice M[0][0] (g = M p / cell_size), M[0][1], M[1][0], M[1][1])
#define LCSN_REC_SPOT_FILTER 16              // (filter_campbell (mean switch bound), filter_field, filter_field_freq2, filter_floor)
#define LCSN_REC_SPOT_FILTER_SUPPORT 17      // (support_center (cells), support_sigma (cells), 0, 0)
#define LCSN_REC_SPOT_WINDOW 18              // (impulse window lo.x (cell-local; 0 = the whole cell), lo.y, span.x (1 = the whole cell), span.y)
#define LCSN_REC_SPOT_SIZE 19                // float4 per spot record
#define LCSN_DSRC_TYPE 0                     // (type (LCSN_DENSITY_*), constant value, period.x (profile, image; else 1), period.y)
#define LCSN_DSRC_SHAPES 1                   // (profile base, shape count, image size.x, image size.y)
#define LCSN_DSRC_DATA 2                     // (payload offset (shapes or texels), layer index (LCSN_DENSITY_LAYER) or -1, 0, 0)
#define LCSN_DSRC_SIZE 3                     // float4 per density source
#define LCSN_SHAPE_REC_CENTER 0              // (kind (LCSN_SHAPE_*), center.x, center.y, amplitude)
#define LCSN_SHAPE_REC_FRAME 1               // (1 / size.x, 1 / size.y, cos rotation, sin rotation)
#define LCSN_SHAPE_REC_EDGE 2                // (edge0 = 1 - softness, 0, 0, 0)
#define LCSN_SHAPE_REC_SIZE 3                // float4 per profile shape
#define LCSN_GAUSS_FIRST 0                   // (amp of 2 i (A / (1 - alpha)), center.x, center.y, pxx)
#define LCSN_GAUSS_SECOND 1                  // (amp of 2 i + 1, center.x, center.y, pxx)
#define LCSN_GAUSS_CROSS 2                   // (pxy of 2 i, pyy of 2 i, pxy of 2 i + 1, pyy of 2 i + 1)
#define LCSN_GAUSS_SIZE 3                    // float4 per gaussian pair
#define LCSN_REC_LRP_STRATA 3                // (stratum 0: cell_size, period.x, period.y, cosines)
#define LCSN_REC_LRP_STRATUM_FREQS 4         // (stratum 0: frequency offset, frequency count, min_freq2 (filter fade bound), 0)
#define LCSN_REC_LRP_STRATUM_SIZE 2          // float4 per lrp record
#define LCSN_LAYER_SPOT 0                    // layer type (record +0.x): spot noise
#define LCSN_LAYER_LRP 1                     // layer type (record +0.x): cosine LRP
#define LCSN_ROLE_OUTPUT 0                   // layer role (record +0.y): summed into the output
#define LCSN_ROLE_DENSITY 1                  // layer role (record +0.y): a global density field
#define LCSN_DIST_JITTERED 0                 // impulse distribution (spot +4.z): s x s jittered impulses
#define LCSN_DIST_POISSON 1                  // impulse distribution (spot +4.z): Poisson count from the table
#define LCSN_WEIGHTS_SIGNED_UNIFORM 0        // impulse weights (spot +4.y): uniform in [-1, 1)
#define LCSN_WEIGHTS_SIGNED_BINARY 1         // impulse weights (spot +4.y): -1 or +1
#define LCSN_WEIGHTS_ABSOLUTE_UNIFORM 2      // impulse weights (spot +4.y): uniform in [0, 1)
#define LCSN_WEIGHTS_CONSTANT 3              // impulse weights (spot +4.y): 1
#define LCSN_SELECT_CELL 0                   // kernel choice (spot +6.x): by the cell's place in the grid
#define LCSN_SELECT_RANDOM 1                 // kernel choice (spot +6.x): at random
#define LCSN_SELECT_DENSITY 2                // kernel choice (spot +6.x): kernel 0 where a draw is below the density, else 1
#define LCSN_DENSITY_NONE 0                  // density source type (source +0.x): none (reads 1)
#define LCSN_DENSITY_CONSTANT 1              // density source type (source +0.x): a constant
#define LCSN_DENSITY_PROFILE 2               // density source type (source +0.x): a periodic profile of shapes
#define LCSN_DENSITY_IMAGE 3                 // density source type (source +0.x): a periodic image, bilinear
#define LCSN_DENSITY_LAYER 4                 // density source type (source +0.x): a density-role layer
#define LCSN_SHAPE_ELLIPSE 0                 // profile shape kind (shape +0.x): ellipse
#define LCSN_SHAPE_BOX 1                     // profile shape kind (shape +0.x): box
#define LCSN_SHAPE_STRIPE 2                  // profile shape kind (shape +0.x): stripe

// Constants (float32 values of the reference's constants).
#define LCSN_TWO_PI 6.28318530717958647692        // 2 pi
#define LCSN_HALF_PI 1.57079632679489661923       // pi / 2
#define LCSN_INV_2_24 5.9604644775390625e-08      // 2^-24, exact: u01 = float(word >> 8) * 2^-24
#define LCSN_SUPPORT_MARGIN 0.0001                 // cell ranges widened by this (reference: kSupportMargin)
#define LCSN_IMPULSE_DRAWS 7                        // PRNG words one impulse draws (lcsn_impl_impulse_*)
#define LCSN_TWO_PI2 19.7392088021787172            // 2 pi^2 (the footprint's Fourier transform)

// ---- The data hook ---------------------------------------------------------------------------
// lcsn_fetch -- float4 number `index` of the packed texture data (pack_gpu(), docs/shaderlib.md).
//   index   0 .. packed size - 1; the library never reads outside the packed array
//   returns the float4 exactly as packed (float32; integers as float values, 32-bit words as halves)
//   cost    one uniform or texel read; the library reads ~15 per layer and pixel, then 1.5 per
//           Gaussian tested, 1 per Poisson search step, 1 per LRP cosine
// Implementations: LCSN_DATA_TEXTURE 1: texelFetch of lcsn_data_tex (RGBA32F, LCSN_DATA_WIDTH
// texels per row, nearest, no mipmaps); LCSN_DATA_TEXTURE 0: the uniform array lcsn_data
// (LCSN_DATA_SIZE float4); LCSN_FETCH_CUSTOM 1: yours, defined before including this file.
#if LCSN_FETCH_CUSTOM == 0
#if LCSN_DATA_TEXTURE
#ifndef LCSN_DATA_TEX_REGISTER
#define LCSN_DATA_TEX_REGISTER t0   // register of lcsn_data_tex
#endif
Texture2D<float4> lcsn_data_tex : register(LCSN_DATA_TEX_REGISTER);
float4 lcsn_fetch(int index) {
    return lcsn_data_tex.Load(int3(index % LCSN_DATA_WIDTH, index / LCSN_DATA_WIDTH, 0));
}
#else
#ifndef LCSN_DATA_CB_REGISTER
#define LCSN_DATA_CB_REGISTER b0    // register of the constant buffer lcsn_data_cb
#endif
cbuffer lcsn_data_cb : register(LCSN_DATA_CB_REGISTER) {
    float4 lcsn_data[LCSN_DATA_SIZE];
};
float4 lcsn_fetch(int index) {
    return lcsn_data[index];
}
#endif
#endif

// ==== Public API: PRNG (integer-only; identical to authoring/include/lcsn/prng.hpp) ==========

// lcsn_hash -- Chris Wellons' "lowbias32" integer hash: a bijection with near-ideal avalanche.
//   x        any 32-bit word
//   returns  the hashed word
//   cost     2 multiplies, 3 xor-shifts
uint lcsn_hash(uint x) {
    x = x ^ (x >> 16u);
    x = x * 0x7feb352du;
    x = x ^ (x >> 15u);
    x = x * 0x846ca68bu;
    x = x ^ (x >> 16u);
    return x;
}

// lcsn_cell_seed -- seed of lattice cell `cell` of a layer: one hash of x * 0x9e3779b9 ^
// y * 0x85ebca6b ^ the layer seed (each product a bijection of its coordinate: no repetition along
// an axis before 2^32 cells, unlike Lagae's Morton seed).
//   cell        lattice cell (int32, reinterpreted as uint32: two's complement)
//   layer_seed  the layer's seed (lcsn_layer_seed)
//   returns     the first state of the cell's stream
//   cost        1 hash, 2 multiplies
uint lcsn_cell_seed(int2 cell, uint layer_seed) {
    return lcsn_hash((uint(cell.x) * 0x9e3779b9u) ^ (uint(cell.y) * 0x85ebca6bu) ^ layer_seed);
}

// lcsn_layer_seed -- seed of layer `index` of a texture (the packed data already holds it).
//   texture_seed  the asset's seed; index  0..15; layer_seed_value  the layer's own seed field
//   returns       hash(hash(texture_seed ^ 0x85ebca6b) ^ index * 0x27d4eb2f ^ hash(layer_seed_value))
//   cost          3 hashes
uint lcsn_layer_seed(uint texture_seed, uint index, uint layer_seed_value) {
    return lcsn_hash(lcsn_hash(texture_seed ^ 0x85ebca6bu) ^ (index * 0x27d4eb2fu) ^ lcsn_hash(layer_seed_value));
}

// lcsn_reseed -- a layer seed moved to realisation `offset` (docs/model.md section 7): the seed
// xor hash(uint(offset)). Offset 0 is the texture as packed (hash(0) = 0); any other gives another
// realisation with the same statistics (the closed-form mean and variance do not use the seed).
// The library applies it to every layer seed it reads, with offset LCSN_SEED_OFFSET; the CPU
// reference does the same (lcsn::apply_seed_offset, `lcsn render --seed-offset`).
//   layer_seed  a layer's seed as packed; offset  any int
//   returns     the seed the layer is evaluated with
//   cost        one hash
uint lcsn_reseed(uint layer_seed, int offset) {
    return layer_seed ^ lcsn_hash(uint(offset));
}

// The word of a stream state (what lcsn_rng_next returns after stepping to it): the state
// xor-shifted by 16.
uint lcsn_impl_rng_output(uint state) {
    return state ^ (state >> 16u);
}

// lcsn_rng_next -- one step of the cell stream: a full-period LCG (2^32) whose word is the state
// xor-shifted by 16. Every consumer reads the top bits, the LCG's good ones (docs/model.md section 7).
//   state    the stream state (inout), advanced by one LCG step
//   returns  a 32-bit random word
//   cost     1 multiply-add, 1 xor-shift
uint lcsn_rng_next(inout uint state) {
    state = state * 747796405u + 2891336453u;
    return lcsn_impl_rng_output(state);
}

// k LCG steps of the stream in one multiply-add: state_k = a^k state + c (a^(k-1) + ... + 1) mod 2^32
// (a = 747796405, c = 2891336453), for the k = 1..7 draws of an impulse.
#define LCSN_LCG_MUL_1 0x2c9277b5u
#define LCSN_LCG_ADD_1 0xac564b05u
#define LCSN_LCG_MUL_2 0xfa6dc5f9u
#define LCSN_LCG_ADD_2 0x4712a88eu
#define LCSN_LCG_MUL_3 0xcaa5b80du
#define LCSN_LCG_ADD_3 0x21dd796bu
#define LCSN_LCG_MUL_4 0x83232c31u
#define LCSN_LCG_ADD_4 0x3463e0acu
#define LCSN_LCG_MUL_5 0xb15b05a5u
#define LCSN_LCG_ADD_5 0xd67c18a1u
#define LCSN_LCG_MUL_6 0x4914b0a9u
#define LCSN_LCG_ADD_6 0xb9588bdau
#define LCSN_LCG_MUL_7 0x1621767du
#define LCSN_LCG_ADD_7 0x1b478227u

// lcsn_u01 -- uniform float in [0, 1) from a random word: the top 24 bits times 2^-24 (exact, never 1).
//   word     a random word
//   returns  float in [0, 1), a multiple of 2^-24
float lcsn_u01(uint word) {
    return float(word >> 8u) * LCSN_INV_2_24;
}

// lcsn_rand_index -- uniform index in [0, n) from a random word, integer-only.
//   word     a random word; n  1..65536
//   returns  ((word >> 16) * n) >> 16
uint lcsn_rand_index(uint word, uint n) {
    return ((word >> 16u) * n) >> 16u;
}

// ==== Private implementation: integer lattice arithmetic =====================================

// floor(a / k) for k > 0, defined for every int32 a (GLSL leaves / and % of negatives undefined):
// one division, of a non-negative operand.
int lcsn_impl_floor_div(int a, int k) {
    int n = a;
    if (a < 0) {
        n = -(a + 1);
    }
    int q = n / k;
    if (a < 0) {
        q = -1 - q;
    }
    return q;
}

// a mod k in [0, k) for k > 0 (wrapping arithmetic: exact for every int32 a).
int lcsn_impl_floor_mod(int a, int k) {
    return int(uint(a) - uint(lcsn_impl_floor_div(a, k)) * uint(k));
}

// floor_mod(a, k) for a in [-k, 2k) without a division; clamped into [0, k) for anything else.
int lcsn_impl_wrap_index(int a, int k) {
    int r = a;
    if (r < 0) {
        r = r + k;
    }
    if (r >= k) {
        r = r - k;
    }
    return min(max(r, 0), k - 1);
}

// a + b with 32-bit wrap-around (cells wrap at 2^32).
int lcsn_impl_wrap_add(int a, int b) {
    return int(uint(a) + uint(b));
}

// Cell taken modulo the tile period (per axis; 0 = not tiled) before seeding.
int2 lcsn_impl_wrap_cell(int2 cell, int2 period) {
    int2 c = cell;
    if (period.x > 0) {
        c.x = lcsn_impl_floor_mod(c.x, period.x);
    }
    if (period.y > 0) {
        c.y = lcsn_impl_floor_mod(c.y, period.y);
    }
    return c;
}

// Texture point (integer cell + offset, texture units) -> lattice cell + local position of a layer.
void lcsn_impl_to_layer(int2 pcell, float2 poff, int cell_size, out int2 cell, out float2 local) {
    cell = pcell;
    local = poff;
    if (cell_size != 1) {
        float k = float(cell_size);
        cell = int2(lcsn_impl_floor_div(pcell.x, cell_size), lcsn_impl_floor_div(pcell.y, cell_size));
        int rx = int(uint(pcell.x) - uint(cell.x) * uint(cell_size));   // floor_mod, from the quotient
        int ry = int(uint(pcell.y) - uint(cell.y) * uint(cell_size));
        local = float2((float(rx) + poff.x) / k, (float(ry) + poff.y) / k);
    }
}

// Lattice cell + local position of a layer -> texture point (integer cell + offset).
void lcsn_impl_from_layer(int2 cell, float2 local, int cell_size, out int2 pcell, out float2 poff) {
    float k = float(cell_size);
    float lkx = local.x * k;
    float lky = local.y * k;
    float wx = floor(lkx);
    float wy = floor(lky);
    pcell = int2(int(uint(cell.x) * uint(cell_size) + uint(int(wx))), int(uint(cell.y) * uint(cell_size) + uint(int(wy))));
    poff = float2(lkx - wx, lky - wy);
}

// Texture point (integer cell + offset) -> lattice cell + local position of a spot layer with the
// affine lattice M = (m.x, m.y; m.z, m.w) (integer entries, det != 0): g = M p / cell_size
// (docs/model.md section 1). p = c + o: M c is exact in wrapping integers, the cell is floor_div of
// it by cell_size and the local part (floor_mod + M o) / cell_size, renormalised into [0, 1).
// Cost: 4 integer and 4 float multiply-adds, 2 divisions; exact cells at any distance.
void lcsn_impl_to_affine_layer(int2 pcell, float2 poff, int4 m, int cell_size, out int2 cell, out float2 local) {
    int tx = int(uint(m.x) * uint(pcell.x) + uint(m.y) * uint(pcell.y));
    int ty = int(uint(m.z) * uint(pcell.x) + uint(m.w) * uint(pcell.y));
    float mox = float(m.x) * poff.x + float(m.y) * poff.y;
    float moy = float(m.z) * poff.x + float(m.w) * poff.y;
    float k = float(cell_size);
    int qx = lcsn_impl_floor_div(tx, cell_size);
    int qy = lcsn_impl_floor_div(ty, cell_size);
    float lx = (float(int(uint(tx) - uint(qx) * uint(cell_size))) + mox) / k;
    float ly = (float(int(uint(ty) - uint(qy) * uint(cell_size))) + moy) / k;
    float wx = floor(lx);
    float wy = floor(ly);
    qx = lcsn_impl_wrap_add(qx, int(wx));
    qy = lcsn_impl_wrap_add(qy, int(wy));
    lx = lx - wx;
    ly = ly - wy;
    if (!(lx < 1.0)) {    // l - floor(l) can round up to 1: the next cell's 0
        qx = lcsn_impl_wrap_add(qx, 1);
        lx = 0.0;
    }
    if (!(ly < 1.0)) {
        qy = lcsn_impl_wrap_add(qy, 1);
        ly = 0.0;
    }
    cell = int2(qx, qy);
    local = float2(lx, ly);
}

// Component i (0..3) of v, without dynamic vector indexing.
float lcsn_impl_component(float4 v, int i) {
    float2 h = v.zw;
    if (i < 2) {
        h = v.xy;
    }
    float c = h.y;
    if ((i & 1) == 0) {                // i >= 0: no modulo (an integer division per lane on llvmpipe)
        c = h.x;
    }
    return c;
}

// Component i (0..3) of an int4.
int lcsn_impl_icomponent(int4 v, int i) {
    int2 h = v.zw;
    if (i < 2) {
        h = v.xy;
    }
    int c = h.y;
    if (i % 2 == 0) {
        c = h.x;
    }
    return c;
}

// v with component i (0..3) replaced by x.
float4 lcsn_impl_set_component(float4 v, int i, float x) {
    float4 r = v;
    if (i == 0) {
        r.x = x;
    }
    if (i == 1) {
        r.y = x;
    }
    if (i == 2) {
        r.z = x;
    }
    if (i == 3) {
        r.w = x;
    }
    return r;
}

// A 32-bit word stored as two 16-bit halves (hi, lo).
uint lcsn_impl_word(float hi, float lo) {
    return (uint(hi) << 16u) | uint(lo);
}

// Record offset of layer `layer` (header float4 LCSN_HDR_LAYERS + layer / 4).
int lcsn_impl_layer_record(int layer) {
    return int(lcsn_impl_component(lcsn_fetch(LCSN_HDR_LAYERS + layer / 4), layer % 4));
}

// ==== Private implementation: kernels, profiles, windows =====================================

// One tapered Gaussian term at m = e^T P e: (A (exp(-m/2) - alpha + beta m), A (2 beta - exp(-m/2)))
// for m < m_max, the value and the factor of its gradient P e; (0, 0) past the cut. cut = (m_max,
// alpha, beta). LCSN_KERNEL_BRANCHLESS 1: no branch, the amplitude zeroed past the cut and m clamped to
// it (so never 0 * inf); inside the cut the same operations on the same values as with the branch.
float2 lcsn_impl_taper(float amp, float m, float3 cut) {
    float2 t = float2(0.0, 0.0);
    if (LCSN_KERNEL_BRANCHLESS != 0) {
        float a = amp;
        if (!(m < cut.x)) {
            a = 0.0;
        }
        float mc = min(m, cut.x);
        float e = exp(-0.5 * mc);
        t = float2(a * (e - cut.y + cut.z * mc), a * (2.0 * cut.z - e));
    } else if (m < cut.x) {
        float e = exp(-0.5 * m);
        t = float2(amp * (e - cut.y + cut.z * m), amp * (2.0 * cut.z - e));
    }
    return t;
}

// Gaussian i of the pairs at `pair` (LCSN_GAUSS_SIZE float4 hold two; odd = i & 1): returns
// (amp, cx, cy, pxx) and sets pc = (pxy, pyy). Two fetches.
float4 lcsn_impl_gaussian(int pair, int odd, out float2 pc) {
    float4 gp = lcsn_fetch(pair + LCSN_GAUSS_CROSS);
    pc = gp.xy;
    if (odd == 1) {
        pc = gp.zw;
    }
    return lcsn_fetch(pair + LCSN_GAUSS_FIRST + odd * (LCSN_GAUSS_SECOND - LCSN_GAUSS_FIRST));
}

// One Gaussian, (amp, cx, cy, pxx) = ga and (pxy, pyy) = pc, tapered, at q: adds (value, d/dq) to s.
// The term of every unfiltered kernel loop, and of the filtered ones over Gaussians already convolved
// with the footprint (ga, pc then hold A / sqrt(d) and P'), so that all of them run the same operations.
void lcsn_impl_gaussian_term(float4 ga, float2 pc, float3 cut, float2 q, inout float3 s) {
    float ex = q.x - ga.y;
    float ey = q.y - ga.z;
    float px = ga.w * ex + pc.x * ey;   // P e
    float py = pc.x * ex + pc.y * ey;
    float m = ex * px + ey * py;
    float2 t = lcsn_impl_taper(ga.x, m, cut);
    s.x = s.x + t.x;
    s.y = s.y + t.y * px;
    s.z = s.z + t.y * py;
}

// Gaussian `odd` (0 or 1) of the pair at `pair`, tapered, at q: adds (value, d/dq) to s. The body of
// lcsn_impl_kernel's loop, written once for its two loop forms.
void lcsn_impl_kernel_term(int pair, int odd, float3 cut, float2 q, inout float3 s) {
    float2 pc;
    float4 ga = lcsn_impl_gaussian(pair, odd, pc);
    lcsn_impl_gaussian_term(ga, pc, cut, q, s);
}

// Kernel value and gradient at q (kernel coordinates, layer cells): a sum of tapered Gaussians,
// value A (exp(-m/2) - alpha + beta m), m = e^T P e, e = q - center, for m < m_max.
// block: offset of the kernel's Gaussian pairs; count: its Gaussians; cut = (m_max, alpha, beta).
// Two loop forms over the same terms in the same order: specialised, the count is a compile-time
// constant and a top-tested loop is unrolled away (a bottom-tested one is not, and then every
// Gaussian is a dynamically indexed read: 3.5x slower); generic, the loop is tested at the bottom,
// as llvmpipe runs a top-tested loop's body once more with every lane masked off.
float3 lcsn_impl_kernel(int block, int count, float3 cut, float2 q) {
    float3 s = float3(0.0, 0.0, 0.0);
    int n = min(count, LCSN_MAX_GAUSSIANS);
    int pair = block;                  // Gaussian i in the LCSN_GAUSS_SIZE float4 at pair, slot i & 1
    if (LCSN_SPEC_GAUSSIANS >= 0) {
        [loop] for (int i = 0; i < n; ++i) {
            lcsn_impl_kernel_term(pair, i & 1, cut, q, s);
            pair = pair + (i & 1) * LCSN_GAUSS_SIZE;
        }
    } else if (0 < n) {
        int i = 0;
        [loop] do {
            lcsn_impl_kernel_term(pair, i & 1, cut, q, s);
            pair = pair + (i & 1) * LCSN_GAUSS_SIZE;
            i = i + 1;
        } while (i < n);
    }
    return s;
}

// Whether kernel (block, count) can be nonzero at q: some Gaussian's m = e^T P e below the cut. The
// same operations on the same values as lcsn_impl_kernel, so false means that the kernel returns
// exact zeros at q. Cost: per Gaussian two fetches and five multiply-adds.
bool lcsn_impl_kernel_reaches(int block, int count, float3 cut, float2 q) {
    bool reaches = false;
    int n = min(count, LCSN_MAX_GAUSSIANS);
    int pair = block;
    [loop] for (int i = 0; i < n; ++i) {
        int odd = i & 1;
        float2 pc;
        float4 ga = lcsn_impl_gaussian(pair, odd, pc);
        float ex = q.x - ga.y;
        float ey = q.y - ga.z;
        float px = ga.w * ex + pc.x * ey;
        float py = pc.x * ex + pc.y * ey;
        if (ex * px + ey * py < cut.x) {
            reaches = true;
        }
        pair = pair + odd * LCSN_GAUSS_SIZE;
    }
    return reaches;
}

float lcsn_impl_smoothstep01(float x) {
    float c = min(max(x, 0.0), 1.0);
    return c * c * (3.0 - 2.0 * c);
}

// Profile shape falloff of the normalised distance t: 1 inside, 0 outside, smooth over [edge0, 1].
float lcsn_impl_shape_falloff(float t, float edge0) {
    float f = 0.0;
    if (edge0 >= 1.0) {
        if (t < 1.0) {
            f = 1.0;
        }
    } else {
        f = 1.0 - lcsn_impl_smoothstep01((t - edge0) / (1.0 - edge0));
    }
    return f;
}

// Density of a constant, profile or image source (record `src`) at local position `local` of
// lattice cell `cell`, already wrapped by the source's period (lcsn_impl_density_cells: the cell
// loops step it, so its floor_mod, an integer division per lane on llvmpipe, is per point, not per
// impulse); layer sources are handled by the callers (lcsn_impl_density_*).
// (Single exit, flat branches: see "Control flow" in docs/shaderlib.md.)
float lcsn_impl_density_profile(int src, int2 cell, float2 local) {
    float4 h = lcsn_fetch(src + LCSN_DSRC_TYPE);     // (type profile, value, period.x, period.y)
    float4 sh = lcsn_fetch(src + LCSN_DSRC_SHAPES);  // (base, shape count, size.x, size.y)
    int payload = int(lcsn_fetch(src + LCSN_DSRC_DATA).x);
    float2 per = float2(h.z, h.w);
    float2 pp = float2(float(cell.x) + local.x, float(cell.y) + local.y);   // cell in [0, period)
    float d = sh.x;
    int count = min(int(sh.y), LCSN_MAX_SHAPES);
    if (0 < count) {
        int i = 0;
        [loop] do {
            int shape = payload + LCSN_SHAPE_REC_SIZE * i;
            float4 s0 = lcsn_fetch(shape + LCSN_SHAPE_REC_CENTER);  // (kind, center.x, center.y, amplitude)
            float4 s1 = lcsn_fetch(shape + LCSN_SHAPE_REC_FRAME);   // (inv_size.x, inv_size.y, cos_r, sin_r)
            float edge0 = lcsn_fetch(shape + LCSN_SHAPE_REC_EDGE).x;
            float dx = pp.x - s0.y;
            float dy = pp.y - s0.z;
            dx = dx - per.x * floor(dx / per.x + 0.5);  // nearest periodic image
            dy = dy - per.y * floor(dy / per.y + 0.5);
            float rx = s1.z * dx + s1.w * dy;
            float ry = s1.z * dy - s1.w * dx;
            int kind = int(s0.x);
            float t = abs(ry) * s1.x;                                          // stripe (LCSN_SHAPE_STRIPE)
            if (kind == LCSN_SHAPE_ELLIPSE) {
                t = sqrt(rx * s1.x * rx * s1.x + ry * s1.y * ry * s1.y);      // ellipse
            }
            if (kind == LCSN_SHAPE_BOX) {
                t = max(abs(rx) * s1.x, abs(ry) * s1.y);                       // box
            }
            d = d + s0.w * lcsn_impl_shape_falloff(t, edge0);
            i = i + 1;
        } while (i < count);
    }
    return min(max(d, 0.0), 1.0);
}

// Image: bilinear, periodic, texel centres at (i + 0.5) / size of the period.
float lcsn_impl_density_image(int src, int2 cell, float2 local) {
    float4 h = lcsn_fetch(src + LCSN_DSRC_TYPE);     // (type image, value, period.x, period.y)
    float4 sh = lcsn_fetch(src + LCSN_DSRC_SHAPES);  // (base, shape count, size.x, size.y)
    int payload = int(lcsn_fetch(src + LCSN_DSRC_DATA).x);
    float2 per = float2(h.z, h.w);
    float2 pp = float2(float(cell.x) + local.x, float(cell.y) + local.y);   // cell in [0, period)
    int w = max(int(sh.z), 1);          // (max: no division by 0 in lanes that skip this function)
    int hh = max(int(sh.w), 1);
    float u = pp.x / per.x * float(w) - 0.5;
    float v = pp.y / per.y * float(hh) - 0.5;
    float fu = floor(u);
    float fv = floor(v);
    float au = u - fu;
    float av = v - fv;
    // pp is in [0, per), so fu is in [-1, w - 1]: the floor_mod of the reference by one conditional add,
    // and the neighbours' wrap and the texel's float4 and component by compares and bit operations
    // (integer division and modulo are a division per lane on llvmpipe). The clamp keeps a fetch in
    // the payload whatever the input (NaN local).
    int i0 = lcsn_impl_wrap_index(int(fu), w);
    int j0 = lcsn_impl_wrap_index(int(fv), hh);
    int i1 = i0 + 1;
    if (i1 == w) {
        i1 = 0;
    }
    int j1 = j0 + 1;
    if (j1 == hh) {
        j1 = 0;
    }
    int t00 = j0 * w + i0;
    int t10 = j0 * w + i1;
    int t01 = j1 * w + i0;
    int t11 = j1 * w + i1;
    float v00 = lcsn_impl_component(lcsn_fetch(payload + (t00 >> 2)), t00 & 3);
    float v10 = lcsn_impl_component(lcsn_fetch(payload + (t10 >> 2)), t10 & 3);
    float v01 = lcsn_impl_component(lcsn_fetch(payload + (t01 >> 2)), t01 & 3);
    float v11 = lcsn_impl_component(lcsn_fetch(payload + (t11 >> 2)), t11 & 3);
    float top = v00 + au * (v10 - v00);
    float bot = v01 + au * (v11 - v01);
    return top + av * (bot - top);
}

// Constant, profile or image source (LCSN_DENSITY_*); none reads 1. `type` is the source's type
// field as the caller already holds it (lcsn_impl_Spot.keep or .select_type): in a specialised
// shader it is the compile-time LCSN_SPEC_KEEP / LCSN_SPEC_SELECT_TYPE, so only that type's code is
// compiled (read from the data here, llvmpipe ran fig3c's keep test about 7x slower).
float lcsn_impl_density_local(int type, int src, int2 cell, float2 local) {
    float4 h = lcsn_fetch(src + LCSN_DSRC_TYPE);     // (type, value, period.x, period.y)
    float d = 1.0;
    if (type == LCSN_DENSITY_CONSTANT) {
        d = h.y;
    }
#if LCSN_ENABLE_DENSITY_MAPS
    if (type == LCSN_DENSITY_PROFILE) {
        d = lcsn_impl_density_profile(src, cell, local);
    }
    if (type == LCSN_DENSITY_IMAGE) {
        d = lcsn_impl_density_image(src, cell, local);
    }
#endif
    return d;
}

// LRP window along one axis: w(t) = cos(pi/2 smoothstep(|t|)), w(t)^2 + w(t - 1)^2 = 1 on [0, 1].
float lcsn_impl_lrp_window(float t, out float dw) {
    float a = min(abs(t), 1.0);
    float phi = a * a * (3.0 - 2.0 * a);
    float dphi = 6.0 * a * (1.0 - a);
    float w = cos(LCSN_HALF_PI * phi);
    float sgn = 1.0;
    if (t < 0.0) {
        sgn = -1.0;
    }
    dw = -sin(LCSN_HALF_PI * phi) * LCSN_HALF_PI * dphi * sgn;
    return w;
}

// ==== Private implementation: spot layer parameters and impulse count ======================

// A spot layer record (pack_gpu), read once per layer and pixel.
struct lcsn_impl_Spot {
    int rec;            // record offset
    uint seed;          // layer seed
    int cell_size;      // texture units per lattice cell
    int2 period;       // tile period in cells, 0 = not tiled
    float support;      // layer support radius, cells
    float3 cut;           // (m_max, alpha, beta) of the tapered cut-off
    int distribution;   // LCSN_DIST_*
    int subdivisions;   // jittered: s
    float jitter;       // jittered: [0, 1]
    int weights;        // LCSN_WEIGHTS_*
    int poisson_lo;     // Poisson count = poisson_lo + #{k : word >= table[k]}
    int poisson_size;   // table entries
    int poisson_table;  // table offset
    int search_steps;   // binary search steps over the table: its bit length (0 when jittered)
    int keep;           // density type of the keep test (LCSN_DENSITY_*)
    int keep_layer;     // keep = LCSN_DENSITY_LAYER: the density layer
    int select_mode;    // LCSN_SELECT_*
    int select_type;    // select_mode = LCSN_SELECT_DENSITY: density type of the kernel choice
    int select_layer;   // select_type = LCSN_DENSITY_LAYER: the density layer
    int2 grid;         // cell selection grid
    int kernels;        // bank size
    int kernel_table;   // kernel table offset
    float3 rotation;      // (min, range, layer or -1)
    float3 scale;         // (min, range, layer or -1)
    float2 rot0;          // (cos, sin) of rotation.min: the rotation when its range is 0
    float inv_scale0;   // 1 / scale.min: the inverse scale when its range is 0
    int4 lattice;      // affine lattice M, row-major (m00, m01, m10, m11): g = M p / cell_size
    bool affine;        // M != identity
    float2 window_lo;     // Poisson: the impulse window, lo + span * u in the cell (whole cell: 0, 1)
    float2 window_span;
};

// Whether the per-layer LCSN_SPEC_* constants describe the spot layer at record `rec`: every spot
// layer, or with LCSN_SPEC_OUTPUT_ONLY 1 (every density layer baked) the output-role ones only.
bool lcsn_impl_spec_covers(int rec) {
    return LCSN_SPEC_OUTPUT_ONLY != 1 || int(lcsn_fetch(rec + LCSN_REC_KIND).y) != LCSN_ROLE_DENSITY;
}

lcsn_impl_Spot lcsn_impl_load_spot(int rec, bool spec) {
    float4 kd = lcsn_fetch(rec + LCSN_REC_KIND);             // (type, role, summed, cell_size)
    float4 sd = lcsn_fetch(rec + LCSN_REC_SEED);             // (seed hi, seed lo, mean, stddev)
    float4 nm = lcsn_fetch(rec + LCSN_REC_NORM);             // (wnorm, mid, amplitude, support)
    float4 pc = lcsn_fetch(rec + LCSN_REC_SPOT_PERIOD_CUT);  // (period.x, period.y, m_max, alpha)
    float4 td = lcsn_fetch(rec + LCSN_REC_SPOT_TAPER_DIST);  // (beta, weights, distribution, subdivisions)
    float4 pt = lcsn_fetch(rec + LCSN_REC_SPOT_POISSON);     // (jitter, poisson_lo, table size, table offset)
    float4 sl = lcsn_fetch(rec + LCSN_REC_SPOT_SELECT);      // (select mode, grid.x, grid.y, kernel count)
    float4 rp = lcsn_fetch(rec + LCSN_REC_SPOT_ROTATION);    // (kernel table, rotation min, range, layer)
    float4 sp = lcsn_fetch(rec + LCSN_REC_SPOT_SCALE);       // (scale min, range, layer, 0)
    lcsn_impl_Spot p;
    p.rec = rec;
    p.seed = lcsn_reseed(lcsn_impl_word(sd.x, sd.y), LCSN_SEED_OFFSET);
    p.cell_size = int(kd.w);
    p.period = int2(int(pc.x), int(pc.y));
    p.support = nm.w;
    p.cut = float3(pc.z, pc.w, td.x);
    p.distribution = int(td.z);
    p.subdivisions = int(td.w);
    p.jitter = pt.x;
    p.weights = int(td.y);
    p.poisson_lo = int(pt.y);
    p.poisson_size = int(pt.z);
    p.poisson_table = int(pt.w);
    p.keep = int(lcsn_fetch(rec + LCSN_REC_SPOT_DENSITY + LCSN_DSRC_TYPE).x);
    p.keep_layer = int(lcsn_fetch(rec + LCSN_REC_SPOT_DENSITY + LCSN_DSRC_DATA).y);
    p.select_type = int(lcsn_fetch(rec + LCSN_REC_SPOT_SELECT_DENSITY + LCSN_DSRC_TYPE).x);
    p.select_layer = int(lcsn_fetch(rec + LCSN_REC_SPOT_SELECT_DENSITY + LCSN_DSRC_DATA).y);
    p.select_mode = int(sl.x);
    p.grid = int2(int(sl.y), int(sl.z));
    p.kernels = int(sl.w);
    p.kernel_table = int(rp.x);
    p.rotation = rp.yzw;
    p.scale = sp.xyz;
    // The specialisation seam: in a specialised shader each LCSN_SPEC_* >= 0 is a compile-time
    // constant that replaces the data's value, so the compiler folds it and drops the other modes'
    // branches; the generic library (-1) keeps the data's value (the tests cover both). `spec`:
    // whether they describe this layer (lcsn_impl_spec_covers); a compile-time true on the paths that
    // only evaluate output layers, so that those fold (read from the data here, the role test was not
    // folded by Mesa and made fig8 baked 1.5x slower on llvmpipe).
    if (LCSN_SPEC_DISTRIBUTION >= 0 && spec) {
        p.distribution = LCSN_SPEC_DISTRIBUTION;
    }
    if (LCSN_SPEC_SUBDIVISIONS >= 0 && spec) {
        p.subdivisions = LCSN_SPEC_SUBDIVISIONS;
    }
    if (LCSN_SPEC_WEIGHTS >= 0 && spec) {
        p.weights = LCSN_SPEC_WEIGHTS;
    }
    if (LCSN_SPEC_SELECT_MODE >= 0 && spec) {
        p.select_mode = LCSN_SPEC_SELECT_MODE;
    }
    if (LCSN_SPEC_KEEP >= 0 && spec) {
        p.keep = LCSN_SPEC_KEEP;
    }
    if (LCSN_SPEC_SELECT_TYPE >= 0 && spec) {
        p.select_type = LCSN_SPEC_SELECT_TYPE;
    }
    if (LCSN_SPEC_KERNELS >= 0 && spec) {
        p.kernels = LCSN_SPEC_KERNELS;
    }
    p.search_steps = 0;
    [loop] for (int b = 0; b < LCSN_POISSON_SEARCH_STEPS; ++b) {
        if (p.distribution != LCSN_DIST_JITTERED && (p.poisson_size >> b) != 0) {
            p.search_steps = b + 1;
        }
    }
    p.rot0 = float2(cos(rp.y), sin(rp.y));
    p.inv_scale0 = 1.0 / sp.x;
    float4 lt = lcsn_fetch(rec + LCSN_REC_SPOT_LATTICE);     // (m00, m01, m10, m11)
    p.lattice = int4(int(lt.x), int(lt.y), int(lt.z), int(lt.w));
    p.affine = p.lattice.x != 1 || p.lattice.y != 0 || p.lattice.z != 0 || p.lattice.w != 1;
    float4 wn = lcsn_fetch(rec + LCSN_REC_SPOT_WINDOW);      // (lo.x, lo.y, span.x, span.y)
    p.window_lo = wn.xy;
    p.window_span = wn.zw;
    return p;
}

// The periods of the keep test's and the kernel choice's density sources, (keep.x, keep.y,
// select.x, select.y), for profile and image sources (the only ones that wrap the cell); 1 for the
// others, whose cell is not read.
int4 lcsn_impl_density_periods(lcsn_impl_Spot p) {
    int4 per = int4(1, 1, 1, 1);
#if LCSN_ENABLE_DENSITY_MAPS
    if (p.keep == LCSN_DENSITY_PROFILE || p.keep == LCSN_DENSITY_IMAGE) {
        float4 h = lcsn_fetch(p.rec + LCSN_REC_SPOT_DENSITY + LCSN_DSRC_TYPE);
        per = int4(max(int(h.z), 1), max(int(h.w), 1), 1, 1);
    }
    if (p.select_mode == LCSN_SELECT_DENSITY && (p.select_type == LCSN_DENSITY_PROFILE || p.select_type == LCSN_DENSITY_IMAGE)) {
        float4 h = lcsn_fetch(p.rec + LCSN_REC_SPOT_SELECT_DENSITY + LCSN_DSRC_TYPE);
        per = int4(per.x, per.y, max(int(h.z), 1), max(int(h.w), 1));
    }
#endif
    return per;
}

// Cell `cell` wrapped by the periods `per` (lcsn_impl_density_periods): the cells the two density
// sources read. Periods of 1 give 0 without a division.
int4 lcsn_impl_density_cells(int2 cell, int4 per) {
    int2 k = int2(0, 0);
    if (per.x != 1 || per.y != 1) {
        k = int2(lcsn_impl_floor_mod(cell.x, per.x), lcsn_impl_floor_mod(cell.y, per.y));
    }
    int2 c = int2(0, 0);
    if (per.z != 1 || per.w != 1) {
        c = int2(lcsn_impl_floor_mod(cell.x, per.z), lcsn_impl_floor_mod(cell.y, per.w));
    }
    return int4(k.x, k.y, c.x, c.y);
}

// Texture point -> the spot layer's lattice cell + local position (square or affine lattice):
// the spot loop's entry. Cost: one branch on the layer, then lcsn_impl_to_layer or
// lcsn_impl_to_affine_layer.
void lcsn_impl_spot_entry(lcsn_impl_Spot p, int2 pcell, float2 poff, out int2 cell, out float2 local) {
    if (p.affine) {
        lcsn_impl_to_affine_layer(pcell, poff, p.lattice, p.cell_size, cell, local);
    } else {
        lcsn_impl_to_layer(pcell, poff, p.cell_size, cell, local);
    }
}

// (value, d/dg) of a spot layer -> (value, M^T d/dg): the gradient back through an affine lattice
// (the caller then divides by cell_size). The identity lattice returns s unchanged.
float3 lcsn_impl_spot_lattice_grad(lcsn_impl_Spot p, float3 s) {
    float3 r = s;
    if (p.affine) {
        r.y = float(p.lattice.x) * s.y + float(p.lattice.z) * s.z;
        r.z = float(p.lattice.y) * s.y + float(p.lattice.w) * s.z;
    }
    return r;
}

// Impulses of a cell before the density test; Poisson layers draw one word from `rng`.
int lcsn_impl_impulse_count(lcsn_impl_Spot p, inout uint rng) {
    int n = p.subdivisions * p.subdivisions;
    if (p.distribution != LCSN_DIST_JITTERED) {
        uint word = lcsn_rng_next(rng);
        // Binary search, a fixed number of steps without break: the number of table entries <= word
        // (the table is non-decreasing).
        int lo = 0;
        int hi = p.poisson_size;
        int steps = p.search_steps;
        if (LCSN_SPEC_POISSON_SCAN >= 0) {
            // Specialised, small tables: the entries <= word counted one by one, a compile-time trip
            // count and compile-time fetch indices (the same count as the binary search).
            steps = 0;
            [loop] for (int t = 0; t < LCSN_SPEC_POISSON_SCAN; ++t) {
                float4 te = lcsn_fetch(p.poisson_table + (t >> 1));
                float2 thw = te.xy;
                if ((t & 1) == 1) {
                    thw = te.zw;
                }
                if (t < p.poisson_size && lcsn_impl_word(thw.x, thw.y) <= word) {
                    lo = lo + 1;
                }
            }
        }
        if (0 < steps) {
            int it = 0;
            [loop] do {
                int mid = min((lo + hi) >> 1, max(p.poisson_size - 1, 0));   // lo, hi >= 0
                float4 e = lcsn_fetch(p.poisson_table + (mid >> 1));
                float2 hw = e.xy;
                if ((mid & 1) == 1) {
                    hw = e.zw;
                }
                bool le = lcsn_impl_word(hw.x, hw.y) <= word;
                if (lo < hi && le) {
                    lo = mid + 1;
                }
                if (lo < hi && !le) {
                    hi = mid;
                }
                it = it + 1;
            } while (it < steps);
        }
        n = p.poisson_lo + lo;
    }
    return n;
}

// Gaussian block offset and count of kernel `kernel` (kernel table: 2 kernels per float4).
int2 lcsn_impl_kernel_range(int table, int kernel) {
    float4 kt = lcsn_fetch(table + (kernel >> 1));   // kernel >= 0
    int2 r = int2(int(kt.x), int(kt.y));
    if ((kernel & 1) == 1) {
        r = int2(int(kt.z), int(kt.w));
    }
    if (LCSN_SPEC_GAUSSIANS >= 0) {    // the specialisation seam (see lcsn_impl_load_spot)
        r.y = LCSN_SPEC_GAUSSIANS;
    }
    return r;
}

// Kernel of every impulse of lattice cell `cell` (unwrapped) in select mode 0 (cell): its place in
// the period grid; 0 in the other modes (they choose per impulse).
int lcsn_impl_cell_kernel(lcsn_impl_Spot p, int2 cell) {
    int kernel = 0;
    if (p.select_mode == LCSN_SELECT_CELL) {
        kernel = lcsn_impl_floor_mod(cell.x, p.grid.x) + p.grid.x * lcsn_impl_floor_mod(cell.y, p.grid.y);
    }
    return kernel;
}

// Position in its cell of the impulse whose draws follow stream state s0 (words 1 and 2): jittered
// in sub-cell (kx, ky) = (k % s, k / s), or uniform in the impulse window (Poisson; the whole cell
// gives exactly (ux, uy)).
float2 lcsn_impl_impulse_local(lcsn_impl_Spot p, uint s0, int kx, int ky) {
    float ux = lcsn_u01(lcsn_impl_rng_output(s0 * LCSN_LCG_MUL_1 + LCSN_LCG_ADD_1));
    float uy = lcsn_u01(lcsn_impl_rng_output(s0 * LCSN_LCG_MUL_2 + LCSN_LCG_ADD_2));
    float2 local = p.window_lo + p.window_span * float2(ux, uy);
    if (p.distribution == LCSN_DIST_JITTERED) {
        float fs = float(p.subdivisions);
        local = float2((float(kx) + 0.5 + p.jitter * (ux - 0.5)) / fs, (float(ky) + 0.5 + p.jitter * (uy - 0.5)) / fs);
    }
    return local;
}

// ==== Private implementation: LRP layer ======================================================
#if LCSN_ENABLE_LRP
// Raw value and gradient of the LRP layer at record `rec`.
float3 lcsn_impl_lrp(int rec, int2 pcell, float2 poff) {
    float3 s = float3(0.0, 0.0, 0.0);
    float4 kind = lcsn_fetch(rec + LCSN_REC_KIND);   // (type, role, summed, strata)
    float4 sd = lcsn_fetch(rec + LCSN_REC_SEED);
    uint seed = lcsn_reseed(lcsn_impl_word(sd.x, sd.y), LCSN_SEED_OFFSET);
    int nstrata = min(int(kind.w), LCSN_MAX_STRATA);
    if (0 < nstrata) {
        int si = 0;
        [loop] do {
            // Each stratum has its own stream (strata sharing a cell size must not get locked phases).
            uint stratum_seed = seed ^ (uint(si) * 0x9e3779b9u);
            int srec = rec + LCSN_REC_LRP_STRATUM_SIZE * si;
            float4 st = lcsn_fetch(srec + LCSN_REC_LRP_STRATA);         // (cell_size, period.x, period.y, cosines)
            float4 sf = lcsn_fetch(srec + LCSN_REC_LRP_STRATUM_FREQS);  // (frequency offset, count, 0, 0)
            int cell_size = int(st.x);
            int2 period = int2(int(st.y), int(st.z));
            int cosines = min(int(st.w), LCSN_MAX_COSINES);
            int freqs = int(sf.x);
            uint nf = uint(int(sf.y));
            int2 cell;
            float2 g;
            lcsn_impl_to_layer(pcell, poff, cell_size, cell, g);
            float k = float(cell_size);
            int bx = 0;
            int by = 0;
            if (g.x < 0.5) {
                bx = -1;
            }
            if (g.y < 0.5) {
                by = -1;
            }
            // The 2 x 2 nearest cell centres, row by row as the reference visits them.
            [loop] for (int ci = 0; ci < 4; ++ci) {
                int dx = bx + ci % 2;
                int dy = by + ci / 2;
                float tx = g.x - (float(dx) + 0.5);
                float ty = g.y - (float(dy) + 0.5);
                float dwx;
                float dwy;
                float wx = lcsn_impl_lrp_window(tx, dwx);
                float wy = lcsn_impl_lrp_window(ty, dwy);
                float w = wx * wy;
                if (w != 0.0) {
                    int2 wc = lcsn_impl_wrap_cell(int2(lcsn_impl_wrap_add(cell.x, dx), lcsn_impl_wrap_add(cell.y, dy)), period);
                    uint rng = lcsn_cell_seed(wc, stratum_seed);
                    float ox = tx * k;   // offset from the cell centre, texture units
                    float oy = ty * k;
                    float sum = 0.0;
                    float dsx = 0.0;
                    float dsy = 0.0;
                    if (0 < cosines) {
                        int j = 0;
                        [loop] do {
                            float4 fr = lcsn_fetch(freqs + int(lcsn_rand_index(lcsn_rng_next(rng), nf)));
                            float phase = LCSN_TWO_PI * lcsn_u01(lcsn_rng_next(rng));
                            float arg = LCSN_TWO_PI * (fr.x * ox + fr.y * oy) + phase;
                            float c = cos(arg);
                            float sn = sin(arg);
                            sum = sum + fr.z * c;
                            dsx = dsx - fr.z * sn * LCSN_TWO_PI * fr.x;
                            dsy = dsy - fr.z * sn * LCSN_TWO_PI * fr.y;
                            j = j + 1;
                        } while (j < cosines);
                    }
                    s.x = s.x + w * sum;
                    s.y = s.y + (w * dsx + sum * (dwx * wy) / k);
                    s.z = s.z + (w * dsy + sum * (wx * dwy) / k);
                }
            }
            si = si + 1;
        } while (si < nstrata);
    }
    return s;
}
#endif

// ==== Private implementation: spot layers ====================================================
// The spot evaluator exists twice: level 0 never reads a density layer (density-role layers are
// evaluated with it: they cannot depend on a layer, and GLSL has no recursion), level 1 reads
// density layers through lcsn_impl_dlayer_1, which evaluates them at level 0.

// Level 0: layer references are unreachable (rejected by pack_gpu for density-role layers).
float lcsn_impl_dlayer_0(int layer, int2 pcell, float2 poff) {
    return 1.0;
}

// The spot sum's cell loops' form. Where at most 2 cells are visited per axis (LCSN_MAX_CELL_SPAN, a
// specialised shader's own bound), the top-tested loops are kept: fig3a's specialised shader ran 5x
// slower with the bottom-tested form (Mesa seems to unroll them; docs/benchmarks.md, 2026-12-25). Otherwise they are bottom-tested
// (if (0 < n) do ... while), as llvmpipe runs a top-tested loop's body once more with every lane
// masked off: same work, specialised, 1.25x to 1.4x faster.
#if LCSN_MAX_CELL_SPAN <= 2
#define LCSN_IMPL_CELL_LOOP_FOR 1
#else
#define LCSN_IMPL_CELL_LOOP_FOR 0
#endif
// The filtered spot sum's cell loops, by the same rule on their own bound (generic path, 64 x 64,
// one core: 0.1-cell filtered / unfiltered 1.44 -> 1.07 to 1.11 on jittered J = 1, docs/benchmarks.md).
#if LCSN_MAX_FILTER_CELL_SPAN <= 2
#define LCSN_IMPL_FILTER_CELL_LOOP_FOR 1
#else
#define LCSN_IMPL_FILTER_CELL_LOOP_FOR 0
#endif

// ---- template spot expanded with L=0 ----
// Impulse k of lattice cell `cell` (unwrapped) of spot layer p, from the cell stream's state `s0`
// before the impulse's 7 draws (x, y, weight, keep, kernel, rotation, scale) and its position
// `local` (drawn by the caller from words 1 and 2: lcsn_impl_impulse_local). Word i is
// lcsn_impl_rng_output(a^i s0 + c_i) (LCSN_LCG_MUL_i, LCSN_LCG_ADD_i): only the words the layer
// uses pay the output permutation, and the stream is bit for bit the reference's.
// Outputs: weight (0 = dropped by the density test), kernel index, (cos, sin) of the rotation and
// 1 / scale.
// Density layers read by the impulse (keep test, kernel choice, rotation, scale: the 4 slots of
// `layers`) are evaluated in one loop, once per distinct layer, through ONE call site of the
// density-layer evaluator: the same field at the same point gives the same value as the
// reference's separate evaluations, and the shader stays small (one inlined copy).
void lcsn_impl_impulse_0(lcsn_impl_Spot p, int2 cell, int4 dcell, int cell_kernel, uint s0, float2 local,
                          out float weight, out int kernel, out float2 rot, out float inv_scale) {
    weight = 1.0;                                          // constant
    if (p.weights != LCSN_WEIGHTS_CONSTANT) {
        uint w_weight = lcsn_impl_rng_output(s0 * LCSN_LCG_MUL_3 + LCSN_LCG_ADD_3);
        if (p.weights == LCSN_WEIGHTS_SIGNED_UNIFORM) {
            weight = 2.0 * lcsn_u01(w_weight) - 1.0;      // signed uniform [-1, 1)
        }
        if (p.weights == LCSN_WEIGHTS_SIGNED_BINARY) {
            weight = -1.0;                                 // signed binary: top bit
            if ((w_weight >> 31u) != 0u) {
                weight = 1.0;
            }
        }
        if (p.weights == LCSN_WEIGHTS_ABSOLUTE_UNIFORM) {
            weight = lcsn_u01(w_weight);                   // absolute uniform [0, 1)
        }
    }
    float4 dl = float4(1.0, 1.0, 1.0, 1.0);
#if LCSN_ENABLE_DENSITY_LAYERS && 0 == 1
    // Density layers: slot 0 keep test, 1 kernel choice, 2 rotation, 3 scale (-1 = none).
    int4 layers = int4(-1, -1, -1, -1);
    if (p.keep == LCSN_DENSITY_LAYER) {
        layers.x = p.keep_layer;
    }
    if (p.select_mode == LCSN_SELECT_DENSITY && p.select_type == LCSN_DENSITY_LAYER) {
        layers.y = p.select_layer;
    }
    if (p.rotation.y != 0.0 && p.rotation.z >= 0.0) {
        layers.z = int(p.rotation.z);
    }
    if (p.scale.y != 0.0 && p.scale.z >= 0.0) {
        layers.w = int(p.scale.z);
    }
    if (layers.x >= 0 || layers.y >= 0 || layers.z >= 0 || layers.w >= 0) {
        int2 pc;
        float2 po;
        lcsn_impl_from_layer(cell, local, p.cell_size, pc, po);
        [loop] for (int j = 0; j < 4; ++j) {
            int layer = lcsn_impl_icomponent(layers, j);
            float v = -1.0;
            [loop] for (int i = 0; i < j; ++i) {
                if (lcsn_impl_icomponent(layers, i) == layer) {
                    v = lcsn_impl_component(dl, i);
                }
            }
            if (layer >= 0 && v < 0.0) {
                v = lcsn_impl_dlayer_0(layer, pc, po);    // the single call site
            }
            if (layer >= 0) {
                dl = lcsn_impl_set_component(dl, j, v);
            }
        }
    }
#endif
    if (p.keep != LCSN_DENSITY_NONE) {
        float d = dl.x;
        if (p.keep != LCSN_DENSITY_LAYER) {
            d = lcsn_impl_density_local(p.keep, p.rec + LCSN_REC_SPOT_DENSITY, dcell.xy, local);
        }
        if (!(lcsn_u01(lcsn_impl_rng_output(s0 * LCSN_LCG_MUL_4 + LCSN_LCG_ADD_4)) < d)) {
            weight = 0.0;
        }
    }
    kernel = cell_kernel;                                  // select mode cell: per cell (lcsn_impl_cell_kernel)
    if (p.select_mode == LCSN_SELECT_RANDOM) {
        kernel = int(lcsn_rand_index(lcsn_impl_rng_output(s0 * LCSN_LCG_MUL_5 + LCSN_LCG_ADD_5), uint(p.kernels)));
    }
    if (p.select_mode == LCSN_SELECT_DENSITY) {
        float ds = dl.y;
        if (p.select_type != LCSN_DENSITY_LAYER) {
            ds = lcsn_impl_density_local(p.select_type, p.rec + LCSN_REC_SPOT_SELECT_DENSITY, dcell.zw, local);
        }
        kernel = 1;
        if (lcsn_u01(lcsn_impl_rng_output(s0 * LCSN_LCG_MUL_5 + LCSN_LCG_ADD_5)) < ds) {
            kernel = 0;
        }
    }
    rot = p.rot0;                                          // constant rotation: (cos, sin) of the layer
    if (p.rotation.y != 0.0) {
        float tr = dl.z;
        if (p.rotation.z < 0.0) {
            tr = lcsn_u01(lcsn_impl_rng_output(s0 * LCSN_LCG_MUL_6 + LCSN_LCG_ADD_6));
        }
        float theta = p.rotation.x + p.rotation.y * tr;
        rot = float2(cos(theta), sin(theta));
    }
    inv_scale = p.inv_scale0;                              // constant scale: 1 / scale of the layer
    if (p.scale.y != 0.0) {
        float ts = dl.w;
        if (p.scale.z < 0.0) {
            ts = lcsn_u01(lcsn_impl_rng_output(s0 * LCSN_LCG_MUL_7 + LCSN_LCG_ADD_7));
        }
        inv_scale = 1.0 / (p.scale.x + p.scale.y * ts);
    }
}

// Raw value and gradient (per texture unit) of the spot layer at record `rec`.
// Cells y0..y1 x x0..x1 row by row, each cell's impulses in order (the reference's loops). Per
// impulse, only its position is drawn first; an impulse farther than the layer support (+ the
// margin) from the point contributes exact zeros in the reference (every Gaussian is past its
// cut), so it is skipped before its other words, its density fields, its rotation and its
// Gaussians are touched. Its stream still advances by 7 draws (one multiply-add).
float3 lcsn_impl_spot_0(int rec, bool spec, int2 pcell, float2 poff) {
    lcsn_impl_Spot p = lcsn_impl_load_spot(rec, spec);
    int2 cell;
    float2 g;
    lcsn_impl_spot_entry(p, pcell, poff, cell, g);
    float r = p.support + LCSN_SUPPORT_MARGIN;
    float r2 = r * r;
    int hoisted = 0;          // Gaussians read once per point (0: per impulse)
#if LCSN_KERNEL_HOIST && 0 == 1
    // An output layer with a bank of one kernel: every impulse evaluates the same Gaussians, so they
    // are read from the data once per point (per impulse they cost two fetches each, the dearest part
    // of the generic path's kernel on llvmpipe). Not in a density layer (_0): it is evaluated per
    // impulse of the layer reading it, and the extra loop took a two-output-layer texture past
    // llvmpipe's loop limit (DriverIssues.TwoOutputLayersReadingDensityLayers).
    float4 hoist_a[LCSN_MAX_GAUSSIANS];     // Gaussian i: (amp, cx, cy, pxx)
    float2 hoist_p[LCSN_MAX_GAUSSIANS];     // (pxy, pyy)
    if (p.kernels == 1) {
        int2 kr0 = lcsn_impl_kernel_range(p.kernel_table, 0);
        hoisted = min(kr0.y, LCSN_MAX_GAUSSIANS);
        int pair = kr0.x;
        if (0 < hoisted) {
            int i = 0;
            [loop] do {
                int odd = i & 1;
                float2 pc;
                hoist_a[i] = lcsn_impl_gaussian(pair, odd, pc);
                hoist_p[i] = pc;
                pair = pair + odd * LCSN_GAUSS_SIZE;
                i = i + 1;
            } while (i < hoisted);
        }
    }
#endif
    // Cells whose impulse window [lo, hi] comes within r of g (the whole cell: floor(g -+ r)).
    float2 hi_gap = 1.0 - (p.window_lo + p.window_span);
    int x0 = int(floor((g.x - r) + hi_gap.x));
    int x1 = int(floor((g.x + r) - p.window_lo.x));
    int y0 = int(floor((g.y - r) + hi_gap.y));
    int y1 = int(floor((g.y + r) - p.window_lo.y));
    int nx = min(x1 - x0 + 1, LCSN_MAX_CELL_SPAN);
    int ny = min(y1 - y0 + 1, LCSN_MAX_CELL_SPAN);
    if (LCSN_SPEC_CELL_SPAN >= 0) {
        // Specialised: always the asset's span, a compile-time trip count. Exact: an impulse of a
        // cell past x1 (y1) is farther than r from the point, so the disc test below skips it.
        nx = LCSN_SPEC_CELL_SPAN;      // <= LCSN_MAX_CELL_SPAN: both from the same asset
        ny = LCSN_SPEC_CELL_SPAN;
    }
    float3 s = float3(0.0, 0.0, 0.0);
    // The first visited cell's seeding cell (wrapped by the tile period) and place in the kernel
    // grid (select mode cell); both are then stepped along rows and columns, so the integer
    // divisions are per point, not per cell.
    int2 first = int2(lcsn_impl_wrap_add(cell.x, x0), lcsn_impl_wrap_add(cell.y, y0));
    int2 w0 = lcsn_impl_wrap_cell(first, p.period);
    int2 grid = max(p.grid, int2(1, 1));
    int2 k0 = int2(lcsn_impl_floor_mod(first.x, grid.x), lcsn_impl_floor_mod(first.y, grid.y));
    int wy = w0.y;
    int gy = k0.y;
    // The cells the keep test's and the kernel choice's density sources read (profile and image:
    // wrapped by their periods), stepped like the seeding cell.
    int4 dper = lcsn_impl_density_periods(p);
    int4 dfirst = lcsn_impl_density_cells(first, dper);
    int dky = dfirst.y;
    int dsy = dfirst.w;
#if LCSN_IMPL_CELL_LOOP_FOR
    [loop] for (int iy = 0; iy < ny; ++iy) {
#else
    int iy = 0;
    if (0 < ny && 0 < nx) {
    [loop] do {
#endif
        int dy = y0 + iy;
        int wx = w0.x;
        int gx = k0.x;
        int dkx = dfirst.x;
        int dsx = dfirst.z;
#if LCSN_IMPL_CELL_LOOP_FOR
        [loop] for (int ix = 0; ix < nx; ++ix) {
#else
        int ix = 0;
        [loop] do {
#endif
            int dx = x0 + ix;
            int2 c = int2(lcsn_impl_wrap_add(cell.x, dx), lcsn_impl_wrap_add(cell.y, dy));
            int4 dcell = int4(dkx, dky, dsx, dsy);
            dkx = dkx + 1;
            if (dkx == dper.x) {
                dkx = 0;
            }
            dsx = dsx + 1;
            if (dsx == dper.z) {
                dsx = 0;
            }
            uint rng = lcsn_cell_seed(int2(wx, wy), p.seed);
            int n = lcsn_impl_impulse_count(p, rng);
            if (LCSN_SPEC_POISSON_SCAN < 0) {
                // Clamped, except when specialised with a scanned Poisson table: there the count is at
                // most lo + table size, LCSN_MAX_IMPULSES's own value, and without the clamp the
                // compiler sees no constant bound to unroll the impulse loop to (with it, Mesa unrolled
                // the value-only Poisson 1 loop to its 12 iterations: about 4x slower on llvmpipe).
                n = min(n, LCSN_MAX_IMPULSES);
            }
            int cell_kernel = 0;
            if (p.select_mode == LCSN_SELECT_CELL) {
                cell_kernel = gx + grid.x * gy;
            }
            wx = lcsn_impl_wrap_add(wx, 1);
            if (wx == p.period.x) {            // not tiled (period 0): wx is already 0 when this holds
                wx = 0;
            }
            gx = gx + 1;
            if (gx == grid.x) {
                gx = 0;
            }
            // Jittered: impulse k sits in sub-cell (kx, ky) = (k % s, k / s), kept as two counters.
            int kx = 0;
            int ky = 0;
            // Bottom-tested: llvmpipe runs a loop's body until no lane is left, so a top-tested
            // loop of n trips runs it n + 1 times (the last with every lane masked off); a
            // do-while runs it max(n, 1) times. The impulses and their order are unchanged.
            if (n > 0) {
                int k = 0;
                [loop] do {
                    float2 local = lcsn_impl_impulse_local(p, rng, kx, ky);
                    float ddx = g.x - (float(dx) + local.x);
                    float ddy = g.y - (float(dy) + local.y);
                    bool in_reach = ddx * ddx + ddy * ddy < r2;
#if LCSN_ENABLE_DENSITY_LAYERS
                    // Kernel choice by a density layer, the impulse's frame fixed (rotation and scale
                    // ranges 0): the layer (a whole spot evaluation per impulse) is read only where one of
                    // the two kernels reaches the point; elsewhere either choice adds exact zeros. Not for
                    // profile or image densities: there the test costs more than the read it saves (fig8
                    // baked: 0.87x to 0.9x; exact: 2.1x to 2.3x faster).
                    if (in_reach && p.select_mode == LCSN_SELECT_DENSITY && p.select_type == LCSN_DENSITY_LAYER && p.rotation.y == 0.0 && p.scale.y == 0.0) {
                        float2 q0 = float2((p.rot0.x * ddx + p.rot0.y * ddy) * p.inv_scale0, (p.rot0.x * ddy - p.rot0.y * ddx) * p.inv_scale0);
                        int2 kr0 = lcsn_impl_kernel_range(p.kernel_table, 0);
                        int2 kr1 = lcsn_impl_kernel_range(p.kernel_table, 1);
                        in_reach = lcsn_impl_kernel_reaches(kr0.x, kr0.y, p.cut, q0) || lcsn_impl_kernel_reaches(kr1.x, kr1.y, p.cut, q0);
                    }
#endif
                    // Specialised without density tests or density layers: no branch (the impulse's work
                    // is a few words, and past the support its Gaussians give exact zeros).
                    if (in_reach || (LCSN_SPEC_CELL_SPAN >= 0 && LCSN_ENABLE_DENSITY_LAYERS == 0 && LCSN_SPEC_KEEP == LCSN_DENSITY_NONE && LCSN_SPEC_SELECT_MODE >= 0 && LCSN_SPEC_SELECT_MODE != LCSN_SELECT_DENSITY)) {
                        float weight;
                        int kernel;
                        float2 rot;
                        float inv_scale;
                        lcsn_impl_impulse_0(p, c, dcell, cell_kernel, rng, local, weight, kernel, rot, inv_scale);
                        if (weight != 0.0 || (LCSN_SPEC_CELL_SPAN >= 0 && LCSN_ENABLE_DENSITY_LAYERS == 0 && LCSN_SPEC_KEEP == LCSN_DENSITY_NONE && LCSN_SPEC_SELECT_MODE >= 0 && LCSN_SPEC_SELECT_MODE != LCSN_SELECT_DENSITY)) {
                            float2 q = float2((rot.x * ddx + rot.y * ddy) * inv_scale, (rot.x * ddy - rot.y * ddx) * inv_scale);
                            float3 ks = float3(0.0, 0.0, 0.0);
#if LCSN_ENABLE_KERNEL_PER_IMPULSE || !LCSN_KERNEL_HOIST || 0 == 0
                            // Compiled out where no output layer needs it (feature KERNEL_PER_IMPULSE):
                            // llvmpipe pays for code no lane runs.
                            if (hoisted == 0) {
                                if (p.kernels == 1) {
                                    kernel = 0;    // the only index a one-kernel bank has: compile-time when specialised
                                }
                                int2 kr = lcsn_impl_kernel_range(p.kernel_table, kernel);
                                ks = lcsn_impl_kernel(kr.x, kr.y, p.cut, q);
                            }
#endif
#if LCSN_KERNEL_HOIST && 0 == 1
                            // lcsn_impl_kernel's loop on the Gaussians read above: the same operations.
                            if (0 < hoisted) {
                                int i = 0;
                                [loop] do {
                                    lcsn_impl_gaussian_term(hoist_a[i], hoist_p[i], p.cut, q, ks);
                                    i = i + 1;
                                } while (i < hoisted);
                            }
#endif
                            s.x = s.x + weight * ks.x;
                            s.y = s.y + weight * (rot.x * ks.y - rot.y * ks.z) * inv_scale;
                            s.z = s.z + weight * (rot.y * ks.y + rot.x * ks.z) * inv_scale;
                        }
                    }
                    rng = rng * LCSN_LCG_MUL_7 + LCSN_LCG_ADD_7;    // the impulse's 7 draws in one step
                    kx = kx + 1;
                    if (kx == p.subdivisions) {
                        kx = 0;
                        ky = ky + 1;
                    }
                    k = k + 1;
                } while (k < n);
            }
#if LCSN_IMPL_CELL_LOOP_FOR
        }
#else
            ix = ix + 1;
        } while (ix < nx);
#endif
        wy = lcsn_impl_wrap_add(wy, 1);
        if (wy == p.period.y) {
            wy = 0;
        }
        gy = gy + 1;
        if (gy == grid.y) {
            gy = 0;
        }
        dky = dky + 1;
        if (dky == dper.y) {
            dky = 0;
        }
        dsy = dsy + 1;
        if (dsy == dper.w) {
            dsy = 0;
        }
#if LCSN_IMPL_CELL_LOOP_FOR
    }
#else
        iy = iy + 1;
    } while (iy < ny);
    }
#endif
    s = lcsn_impl_spot_lattice_grad(p, s);
    s.y = s.y / float(p.cell_size);
    s.z = s.z / float(p.cell_size);
    return s;
}

#if LCSN_ENABLE_DENSITY_LAYERS
// Level 1: density layer `layer` at a texture point, mapped to [0, 1] by its density_map.
float lcsn_impl_dlayer_1(int layer, int2 pcell, float2 poff) {
    int rec = lcsn_impl_layer_record(layer);
    float4 kd = lcsn_fetch(rec + LCSN_REC_KIND);     // (type, role, summed, ...)
    float4 sd = lcsn_fetch(rec + LCSN_REC_SEED);     // (seed hi, seed lo, mean, stddev)
    float4 nm = lcsn_fetch(rec + LCSN_REC_NORM);     // (wnorm, density_map.mid, density_map.amplitude, support)
    float3 raw = float3(0.0, 0.0, 0.0);
    if (int(kd.x) == LCSN_LAYER_SPOT) {
        raw = lcsn_impl_spot_0(rec, LCSN_SPEC_OUTPUT_ONLY != 1, pcell, poff);   // a density layer
    } else {
#if LCSN_ENABLE_LRP
        raw = lcsn_impl_lrp(rec, pcell, poff);
#endif
    }
    float n = (raw.x - sd.z) / sd.w;
    float d = nm.y + nm.z * n;
    return min(max(d, 0.0), 1.0);
}
#else
float lcsn_impl_dlayer_1(int layer, int2 pcell, float2 poff) {
    return 1.0;
}
#endif

// ---- template spot expanded with L=1 ----
// Impulse k of lattice cell `cell` (unwrapped) of spot layer p, from the cell stream's state `s0`
// before the impulse's 7 draws (x, y, weight, keep, kernel, rotation, scale) and its position
// `local` (drawn by the caller from words 1 and 2: lcsn_impl_impulse_local). Word i is
// lcsn_impl_rng_output(a^i s0 + c_i) (LCSN_LCG_MUL_i, LCSN_LCG_ADD_i): only the words the layer
// uses pay the output permutation, and the stream is bit for bit the reference's.
// Outputs: weight (0 = dropped by the density test), kernel index, (cos, sin) of the rotation and
// 1 / scale.
// Density layers read by the impulse (keep test, kernel choice, rotation, scale: the 4 slots of
// `layers`) are evaluated in one loop, once per distinct layer, through ONE call site of the
// density-layer evaluator: the same field at the same point gives the same value as the
// reference's separate evaluations, and the shader stays small (one inlined copy).
void lcsn_impl_impulse_1(lcsn_impl_Spot p, int2 cell, int4 dcell, int cell_kernel, uint s0, float2 local,
                          out float weight, out int kernel, out float2 rot, out float inv_scale) {
    weight = 1.0;                                          // constant
    if (p.weights != LCSN_WEIGHTS_CONSTANT) {
        uint w_weight = lcsn_impl_rng_output(s0 * LCSN_LCG_MUL_3 + LCSN_LCG_ADD_3);
        if (p.weights == LCSN_WEIGHTS_SIGNED_UNIFORM) {
            weight = 2.0 * lcsn_u01(w_weight) - 1.0;      // signed uniform [-1, 1)
        }
        if (p.weights == LCSN_WEIGHTS_SIGNED_BINARY) {
            weight = -1.0;                                 // signed binary: top bit
            if ((w_weight >> 31u) != 0u) {
                weight = 1.0;
            }
        }
        if (p.weights == LCSN_WEIGHTS_ABSOLUTE_UNIFORM) {
            weight = lcsn_u01(w_weight);                   // absolute uniform [0, 1)
        }
    }
    float4 dl = float4(1.0, 1.0, 1.0, 1.0);
#if LCSN_ENABLE_DENSITY_LAYERS && 1 == 1
    // Density layers: slot 0 keep test, 1 kernel choice, 2 rotation, 3 scale (-1 = none).
    int4 layers = int4(-1, -1, -1, -1);
    if (p.keep == LCSN_DENSITY_LAYER) {
        layers.x = p.keep_layer;
    }
    if (p.select_mode == LCSN_SELECT_DENSITY && p.select_type == LCSN_DENSITY_LAYER) {
        layers.y = p.select_layer;
    }
    if (p.rotation.y != 0.0 && p.rotation.z >= 0.0) {
        layers.z = int(p.rotation.z);
    }
    if (p.scale.y != 0.0 && p.scale.z >= 0.0) {
        layers.w = int(p.scale.z);
    }
    if (layers.x >= 0 || layers.y >= 0 || layers.z >= 0 || layers.w >= 0) {
        int2 pc;
        float2 po;
        lcsn_impl_from_layer(cell, local, p.cell_size, pc, po);
        [loop] for (int j = 0; j < 4; ++j) {
            int layer = lcsn_impl_icomponent(layers, j);
            float v = -1.0;
            [loop] for (int i = 0; i < j; ++i) {
                if (lcsn_impl_icomponent(layers, i) == layer) {
                    v = lcsn_impl_component(dl, i);
                }
            }
            if (layer >= 0 && v < 0.0) {
                v = lcsn_impl_dlayer_1(layer, pc, po);    // the single call site
            }
            if (layer >= 0) {
                dl = lcsn_impl_set_component(dl, j, v);
            }
        }
    }
#endif
    if (p.keep != LCSN_DENSITY_NONE) {
        float d = dl.x;
        if (p.keep != LCSN_DENSITY_LAYER) {
            d = lcsn_impl_density_local(p.keep, p.rec + LCSN_REC_SPOT_DENSITY, dcell.xy, local);
        }
        if (!(lcsn_u01(lcsn_impl_rng_output(s0 * LCSN_LCG_MUL_4 + LCSN_LCG_ADD_4)) < d)) {
            weight = 0.0;
        }
    }
    kernel = cell_kernel;                                  // select mode cell: per cell (lcsn_impl_cell_kernel)
    if (p.select_mode == LCSN_SELECT_RANDOM) {
        kernel = int(lcsn_rand_index(lcsn_impl_rng_output(s0 * LCSN_LCG_MUL_5 + LCSN_LCG_ADD_5), uint(p.kernels)));
    }
    if (p.select_mode == LCSN_SELECT_DENSITY) {
        float ds = dl.y;
        if (p.select_type != LCSN_DENSITY_LAYER) {
            ds = lcsn_impl_density_local(p.select_type, p.rec + LCSN_REC_SPOT_SELECT_DENSITY, dcell.zw, local);
        }
        kernel = 1;
        if (lcsn_u01(lcsn_impl_rng_output(s0 * LCSN_LCG_MUL_5 + LCSN_LCG_ADD_5)) < ds) {
            kernel = 0;
        }
    }
    rot = p.rot0;                                          // constant rotation: (cos, sin) of the layer
    if (p.rotation.y != 0.0) {
        float tr = dl.z;
        if (p.rotation.z < 0.0) {
            tr = lcsn_u01(lcsn_impl_rng_output(s0 * LCSN_LCG_MUL_6 + LCSN_LCG_ADD_6));
        }
        float theta = p.rotation.x + p.rotation.y * tr;
        rot = float2(cos(theta), sin(theta));
    }
    inv_scale = p.inv_scale0;                              // constant scale: 1 / scale of the layer
    if (p.scale.y != 0.0) {
        float ts = dl.w;
        if (p.scale.z < 0.0) {
            ts = lcsn_u01(lcsn_impl_rng_output(s0 * LCSN_LCG_MUL_7 + LCSN_LCG_ADD_7));
        }
        inv_scale = 1.0 / (p.scale.x + p.scale.y * ts);
    }
}

// Raw value and gradient (per texture unit) of the spot layer at record `rec`.
// Cells y0..y1 x x0..x1 row by row, each cell's impulses in order (the reference's loops). Per
// impulse, only its position is drawn first; an impulse farther than the layer support (+ the
// margin) from the point contributes exact zeros in the reference (every Gaussian is past its
// cut), so it is skipped before its other words, its density fields, its rotation and its
// Gaussians are touched. Its stream still advances by 7 draws (one multiply-add).
float3 lcsn_impl_spot_1(int rec, bool spec, int2 pcell, float2 poff) {
    lcsn_impl_Spot p = lcsn_impl_load_spot(rec, spec);
    int2 cell;
    float2 g;
    lcsn_impl_spot_entry(p, pcell, poff, cell, g);
    float r = p.support + LCSN_SUPPORT_MARGIN;
    float r2 = r * r;
    int hoisted = 0;          // Gaussians read once per point (0: per impulse)
#if LCSN_KERNEL_HOIST && 1 == 1
    // An output layer with a bank of one kernel: every impulse evaluates the same Gaussians, so they
    // are read from the data once per point (per impulse they cost two fetches each, the dearest part
    // of the generic path's kernel on llvmpipe). Not in a density layer (_0): it is evaluated per
    // impulse of the layer reading it, and the extra loop took a two-output-layer texture past
    // llvmpipe's loop limit (DriverIssues.TwoOutputLayersReadingDensityLayers).
    float4 hoist_a[LCSN_MAX_GAUSSIANS];     // Gaussian i: (amp, cx, cy, pxx)
    float2 hoist_p[LCSN_MAX_GAUSSIANS];     // (pxy, pyy)
    if (p.kernels == 1) {
        int2 kr0 = lcsn_impl_kernel_range(p.kernel_table, 0);
        hoisted = min(kr0.y, LCSN_MAX_GAUSSIANS);
        int pair = kr0.x;
        if (0 < hoisted) {
            int i = 0;
            [loop] do {
                int odd = i & 1;
                float2 pc;
                hoist_a[i] = lcsn_impl_gaussian(pair, odd, pc);
                hoist_p[i] = pc;
                pair = pair + odd * LCSN_GAUSS_SIZE;
                i = i + 1;
            } while (i < hoisted);
        }
    }
#endif
    // Cells whose impulse window [lo, hi] comes within r of g (the whole cell: floor(g -+ r)).
    float2 hi_gap = 1.0 - (p.window_lo + p.window_span);
    int x0 = int(floor((g.x - r) + hi_gap.x));
    int x1 = int(floor((g.x + r) - p.window_lo.x));
    int y0 = int(floor((g.y - r) + hi_gap.y));
    int y1 = int(floor((g.y + r) - p.window_lo.y));
    int nx = min(x1 - x0 + 1, LCSN_MAX_CELL_SPAN);
    int ny = min(y1 - y0 + 1, LCSN_MAX_CELL_SPAN);
    if (LCSN_SPEC_CELL_SPAN >= 0) {
        // Specialised: always the asset's span, a compile-time trip count. Exact: an impulse of a
        // cell past x1 (y1) is farther than r from the point, so the disc test below skips it.
        nx = LCSN_SPEC_CELL_SPAN;      // <= LCSN_MAX_CELL_SPAN: both from the same asset
        ny = LCSN_SPEC_CELL_SPAN;
    }
    float3 s = float3(0.0, 0.0, 0.0);
    // The first visited cell's seeding cell (wrapped by the tile period) and place in the kernel
    // grid (select mode cell); both are then stepped along rows and columns, so the integer
    // divisions are per point, not per cell.
    int2 first = int2(lcsn_impl_wrap_add(cell.x, x0), lcsn_impl_wrap_add(cell.y, y0));
    int2 w0 = lcsn_impl_wrap_cell(first, p.period);
    int2 grid = max(p.grid, int2(1, 1));
    int2 k0 = int2(lcsn_impl_floor_mod(first.x, grid.x), lcsn_impl_floor_mod(first.y, grid.y));
    int wy = w0.y;
    int gy = k0.y;
    // The cells the keep test's and the kernel choice's density sources read (profile and image:
    // wrapped by their periods), stepped like the seeding cell.
    int4 dper = lcsn_impl_density_periods(p);
    int4 dfirst = lcsn_impl_density_cells(first, dper);
    int dky = dfirst.y;
    int dsy = dfirst.w;
#if LCSN_IMPL_CELL_LOOP_FOR
    [loop] for (int iy = 0; iy < ny; ++iy) {
#else
    int iy = 0;
    if (0 < ny && 0 < nx) {
    [loop] do {
#endif
        int dy = y0 + iy;
        int wx = w0.x;
        int gx = k0.x;
        int dkx = dfirst.x;
        int dsx = dfirst.z;
#if LCSN_IMPL_CELL_LOOP_FOR
        [loop] for (int ix = 0; ix < nx; ++ix) {
#else
        int ix = 0;
        [loop] do {
#endif
            int dx = x0 + ix;
            int2 c = int2(lcsn_impl_wrap_add(cell.x, dx), lcsn_impl_wrap_add(cell.y, dy));
            int4 dcell = int4(dkx, dky, dsx, dsy);
            dkx = dkx + 1;
            if (dkx == dper.x) {
                dkx = 0;
            }
            dsx = dsx + 1;
            if (dsx == dper.z) {
                dsx = 0;
            }
            uint rng = lcsn_cell_seed(int2(wx, wy), p.seed);
            int n = lcsn_impl_impulse_count(p, rng);
            if (LCSN_SPEC_POISSON_SCAN < 0) {
                // Clamped, except when specialised with a scanned Poisson table: there the count is at
                // most lo + table size, LCSN_MAX_IMPULSES's own value, and without the clamp the
                // compiler sees no constant bound to unroll the impulse loop to (with it, Mesa unrolled
                // the value-only Poisson 1 loop to its 12 iterations: about 4x slower on llvmpipe).
                n = min(n, LCSN_MAX_IMPULSES);
            }
            int cell_kernel = 0;
            if (p.select_mode == LCSN_SELECT_CELL) {
                cell_kernel = gx + grid.x * gy;
            }
            wx = lcsn_impl_wrap_add(wx, 1);
            if (wx == p.period.x) {            // not tiled (period 0): wx is already 0 when this holds
                wx = 0;
            }
            gx = gx + 1;
            if (gx == grid.x) {
                gx = 0;
            }
            // Jittered: impulse k sits in sub-cell (kx, ky) = (k % s, k / s), kept as two counters.
            int kx = 0;
            int ky = 0;
            // Bottom-tested: llvmpipe runs a loop's body until no lane is left, so a top-tested
            // loop of n trips runs it n + 1 times (the last with every lane masked off); a
            // do-while runs it max(n, 1) times. The impulses and their order are unchanged.
            if (n > 0) {
                int k = 0;
                [loop] do {
                    float2 local = lcsn_impl_impulse_local(p, rng, kx, ky);
                    float ddx = g.x - (float(dx) + local.x);
                    float ddy = g.y - (float(dy) + local.y);
                    bool in_reach = ddx * ddx + ddy * ddy < r2;
#if LCSN_ENABLE_DENSITY_LAYERS
                    // Kernel choice by a density layer, the impulse's frame fixed (rotation and scale
                    // ranges 0): the layer (a whole spot evaluation per impulse) is read only where one of
                    // the two kernels reaches the point; elsewhere either choice adds exact zeros. Not for
                    // profile or image densities: there the test costs more than the read it saves (fig8
                    // baked: 0.87x to 0.9x; exact: 2.1x to 2.3x faster).
                    if (in_reach && p.select_mode == LCSN_SELECT_DENSITY && p.select_type == LCSN_DENSITY_LAYER && p.rotation.y == 0.0 && p.scale.y == 0.0) {
                        float2 q0 = float2((p.rot0.x * ddx + p.rot0.y * ddy) * p.inv_scale0, (p.rot0.x * ddy - p.rot0.y * ddx) * p.inv_scale0);
                        int2 kr0 = lcsn_impl_kernel_range(p.kernel_table, 0);
                        int2 kr1 = lcsn_impl_kernel_range(p.kernel_table, 1);
                        in_reach = lcsn_impl_kernel_reaches(kr0.x, kr0.y, p.cut, q0) || lcsn_impl_kernel_reaches(kr1.x, kr1.y, p.cut, q0);
                    }
#endif
                    // Specialised without density tests or density layers: no branch (the impulse's work
                    // is a few words, and past the support its Gaussians give exact zeros).
                    if (in_reach || (LCSN_SPEC_CELL_SPAN >= 0 && LCSN_ENABLE_DENSITY_LAYERS == 0 && LCSN_SPEC_KEEP == LCSN_DENSITY_NONE && LCSN_SPEC_SELECT_MODE >= 0 && LCSN_SPEC_SELECT_MODE != LCSN_SELECT_DENSITY)) {
                        float weight;
                        int kernel;
                        float2 rot;
                        float inv_scale;
                        lcsn_impl_impulse_1(p, c, dcell, cell_kernel, rng, local, weight, kernel, rot, inv_scale);
                        if (weight != 0.0 || (LCSN_SPEC_CELL_SPAN >= 0 && LCSN_ENABLE_DENSITY_LAYERS == 0 && LCSN_SPEC_KEEP == LCSN_DENSITY_NONE && LCSN_SPEC_SELECT_MODE >= 0 && LCSN_SPEC_SELECT_MODE != LCSN_SELECT_DENSITY)) {
                            float2 q = float2((rot.x * ddx + rot.y * ddy) * inv_scale, (rot.x * ddy - rot.y * ddx) * inv_scale);
                            float3 ks = float3(0.0, 0.0, 0.0);
#if LCSN_ENABLE_KERNEL_PER_IMPULSE || !LCSN_KERNEL_HOIST || 1 == 0
                            // Compiled out where no output layer needs it (feature KERNEL_PER_IMPULSE):
                            // llvmpipe pays for code no lane runs.
                            if (hoisted == 0) {
                                if (p.kernels == 1) {
                                    kernel = 0;    // the only index a one-kernel bank has: compile-time when specialised
                                }
                                int2 kr = lcsn_impl_kernel_range(p.kernel_table, kernel);
                                ks = lcsn_impl_kernel(kr.x, kr.y, p.cut, q);
                            }
#endif
#if LCSN_KERNEL_HOIST && 1 == 1
                            // lcsn_impl_kernel's loop on the Gaussians read above: the same operations.
                            if (0 < hoisted) {
                                int i = 0;
                                [loop] do {
                                    lcsn_impl_gaussian_term(hoist_a[i], hoist_p[i], p.cut, q, ks);
                                    i = i + 1;
                                } while (i < hoisted);
                            }
#endif
                            s.x = s.x + weight * ks.x;
                            s.y = s.y + weight * (rot.x * ks.y - rot.y * ks.z) * inv_scale;
                            s.z = s.z + weight * (rot.y * ks.y + rot.x * ks.z) * inv_scale;
                        }
                    }
                    rng = rng * LCSN_LCG_MUL_7 + LCSN_LCG_ADD_7;    // the impulse's 7 draws in one step
                    kx = kx + 1;
                    if (kx == p.subdivisions) {
                        kx = 0;
                        ky = ky + 1;
                    }
                    k = k + 1;
                } while (k < n);
            }
#if LCSN_IMPL_CELL_LOOP_FOR
        }
#else
            ix = ix + 1;
        } while (ix < nx);
#endif
        wy = lcsn_impl_wrap_add(wy, 1);
        if (wy == p.period.y) {
            wy = 0;
        }
        gy = gy + 1;
        if (gy == grid.y) {
            gy = 0;
        }
        dky = dky + 1;
        if (dky == dper.y) {
            dky = 0;
        }
        dsy = dsy + 1;
        if (dsy == dper.w) {
            dsy = 0;
        }
#if LCSN_IMPL_CELL_LOOP_FOR
    }
#else
        iy = iy + 1;
    } while (iy < ny);
    }
#endif
    s = lcsn_impl_spot_lattice_grad(p, s);
    s.y = s.y / float(p.cell_size);
    s.z = s.z / float(p.cell_size);
    return s;
}

// ==== Private implementation: footprint filtering (docs/model.md section 12) =================
// The filtered evaluation reads the same records as lcsn_eval through the same seam
// (lcsn_impl_load_spot, lcsn_impl_kernel_range, lcsn_layer_count, so LCSN_SPEC_* specialise it too)
// and the per-layer filter constants of the spot record (LCSN_REC_SPOT_FILTER*) and of each LRP
// stratum (LCSN_REC_LRP_STRATUM_FREQS.z). Its loops mirror evaluate.cpp's eval_spot_filtered and
// eval_lrp_filtered.

// The footprint Sigma_f = sigma_f^2 (dpdx dpdx^T + dpdy dpdy^T), texture units^2, its minor axis
// widened to at least major / LCSN_FILTER_MAX_ANISOTROPY: fs = (xx, xy, yy), fl = (lambda_max,
// lambda_min, det). Non-finite derivatives (tested on the bits: NaN compares are not reliable in
// drivers) give the zero footprint, i.e. the unfiltered value.
void lcsn_impl_footprint(float2 dpdx, float2 dpdy, out float3 fs, out float3 fl) {
    fs = float3(0.0, 0.0, 0.0);
    fl = float3(0.0, 0.0, 0.0);
    int4 b = asint(float4(dpdx.x, dpdx.y, dpdy.x, dpdy.y));
    // 2139095040 = 0x7f800000, the exponent bits of inf and NaN (decimal: Godot 3 reads no hex literal).
    bool ok = (b.x & 2139095040) != 2139095040 && (b.y & 2139095040) != 2139095040;
    ok = ok && (b.z & 2139095040) != 2139095040 && (b.w & 2139095040) != 2139095040;
    float s2 = float(LCSN_FILTER_SIGMA) * float(LCSN_FILTER_SIGMA);
    float xx = s2 * (dpdx.x * dpdx.x + dpdy.x * dpdy.x);
    float xy = s2 * (dpdx.x * dpdx.y + dpdy.x * dpdy.y);
    float yy = s2 * (dpdx.y * dpdx.y + dpdy.y * dpdy.y);
    float cr = s2 * (dpdx.x * dpdy.y - dpdx.y * dpdy.x);   // det = cr^2, without cancellation
    float hd = 0.5 * (xx - yy);
    float lmax = 0.5 * (xx + yy) + sqrt(hd * hd + xy * xy);
    if (ok && lmax > 0.0) {
        float lmin = cr * cr / lmax;
        float lfloor = lmax / (float(LCSN_FILTER_MAX_ANISOTROPY) * float(LCSN_FILTER_MAX_ANISOTROPY));
        if (lmin < lfloor) {           // widen the minor axis: add (lfloor - lmin) I
            float d = lfloor - lmin;
            xx = xx + d;
            yy = yy + d;
            lmax = lmax + d;
            lmin = lfloor;
        }
        fs = float3(xx, xy, yy);
        fl = float3(lmax, lmin, lmax * lmin);
    }
}

// The footprint (fs, fl as lcsn_impl_footprint's) of a spot layer whose affine lattice is
// m = (m00, m01, m10, m11): M Sigma_f M^T, i.e. the layer's footprint in cells times cell_size^2,
// so that its users divide by cell_size^2 as for square lattices (evaluate.cpp lattice_footprint).
// The identity lattice, or the zero footprint, returns the input unchanged.
void lcsn_impl_lattice_footprint(float4 m, float3 fs, float3 fl, out float3 lfs, out float3 lfl) {
    lfs = fs;
    lfl = fl;
    bool affine = m.x != 1.0 || m.y != 0.0 || m.z != 0.0 || m.w != 1.0;
    if (affine && fl.x > 0.0) {
        float xx = m.x * m.x * fs.x + 2.0 * m.x * m.y * fs.y + m.y * m.y * fs.z;
        float xy = m.x * m.z * fs.x + (m.x * m.w + m.y * m.z) * fs.y + m.y * m.w * fs.z;
        float yy = m.z * m.z * fs.x + 2.0 * m.z * m.w * fs.y + m.w * m.w * fs.z;
        float dm = m.x * m.w - m.y * m.z;
        float hd = 0.5 * (xx - yy);
        float lmax = 0.5 * (xx + yy) + sqrt(hd * hd + xy * xy);
        float det = dm * dm * fl.z;
        float lmin = 0.0;
        if (lmax > 0.0) {
            lmin = det / lmax;
        }
        lfs = float3(xx, xy, yy);
        lfl = float3(lmax, lmin, det);
    }
}

// Fade of the mean switch from the bound rho on (filtered std) / (unfiltered std): 1 at or above
// LCSN_FILTER_FADE_START, 0 at or below LCSN_FILTER_FADE_END, smoothstep between.
float lcsn_impl_filter_fade(float rho) {
    float hi = float(LCSN_FILTER_FADE_START);
    float lo = float(LCSN_FILTER_FADE_END);
    float t = lcsn_impl_smoothstep01((rho - lo) / (hi - lo));
    if (rho >= hi) {
        t = 1.0;
    }
    if (rho <= lo) {
        t = 0.0;
    }
    return t;
}

// The bound rho of a spot layer: fa = its LCSN_REC_SPOT_FILTER float4 (campbell, field, field_freq2,
// floor); det_c, lmin_c: the footprint's determinant and minor eigenvalue in layer cells^4, cells^2.
float lcsn_impl_spot_ratio(float4 fa, float det_c, float lmin_c) {
    float r2 = 1.0;
    if (det_c > 0.0) {
        r2 = min(1.0, fa.x / sqrt(det_c));
    }
    if (fa.y > 0.0) {
        float att = 1.0;
        if (fa.z > 0.0) {
            att = exp(-LCSN_TWO_PI2 * lmin_c * fa.z);
        }
        float a = att + fa.w;
        r2 = r2 + fa.y * a * a;
    }
    return sqrt(min(r2, 1.0));
}

// One Gaussian (ga = (amp, cx, cy, pxx), pc = (pxy, pyy): precision P, covariance Sigma = P^-1)
// convolved with the footprint Sigma_q (sq = (sxx, sxy, syy, det Sigma_q), kernel coordinates), tapered:
// A c (exp(-m'/2) - alpha + beta m') for m' < m_max, and its gradient A c (2 beta - exp(-m'/2)) v'.
// For 2 x 2 matrices (Sigma + Sigma_q)^-1 = (P + D adj(Sigma_q)) / d and det(I + K) = d, with
// D = det P and d = 1 + tr(P Sigma_q) + D det Sigma_q; so m' = (m + D e^T adj(Sigma_q) e) / d,
// v' = (P e + D adj(Sigma_q) e) / d and c = 1 / sqrt(d): one inversesqrt, sums of non-negative
// terms (only D itself subtracts), the values of the reference's whitened frame (docs/model.md 12.2).
float3 lcsn_impl_gaussian_filtered(float4 ga, float2 pc, float2 q, float4 sq, float3 cut) {
    float3 s = float3(0.0, 0.0, 0.0);
    float ex = q.x - ga.y;
    float ey = q.y - ga.z;
    float px = ga.w * ex + pc.x * ey;               // P e
    float py = pc.x * ex + pc.y * ey;
    float ax = sq.z * ex - sq.y * ey;               // adj(Sigma_q) e
    float ay = sq.x * ey - sq.y * ex;
    float det_p = max(ga.w * pc.y - pc.x * pc.x, 0.0);
    float r = rsqrt(1.0 + ga.w * sq.x + 2.0 * pc.x * sq.y + pc.y * sq.z + det_p * sq.w);
    float inv = r * r;
    float vx = (px + det_p * ax) * inv;
    float vy = (py + det_p * ay) * inv;
    float m = ex * vx + ey * vy;
    float2 t = lcsn_impl_taper(ga.x * r, m, cut);
    s = float3(t.x, t.y * vx, t.y * vy);
    return s;
}

// The footprint Sigma_q = a0 a0^T + a1 a1^T in kernel coordinates as (sxx, sxy, syy, det Sigma_q):
// the columns a0, a1 are those of the factor F (f00, f10; 0, f11) turned by rot and scaled by
// inv_scale (the impulse's frame, as q). det = (a0 x a1)^2: no cancellation.
float4 lcsn_impl_footprint_in_kernel(float2 rot, float inv_scale, float f00, float f10, float f11) {
    float2 a0 = float2((rot.x * f00 + rot.y * f10) * inv_scale, (rot.x * f10 - rot.y * f00) * inv_scale);
    float2 a1 = float2((rot.y * f11) * inv_scale, (rot.x * f11) * inv_scale);
    float cr = a0.x * a1.y - a0.y * a1.x;
    return float4(a0.x * a0.x + a1.x * a1.x, a0.x * a0.y + a1.x * a1.y, a0.y * a0.y + a1.y * a1.y, cr * cr);
}

// Filtered kernel value and gradient at q (kernel coordinates): each Gaussian convolved with the
// footprint sq (lcsn_impl_footprint_in_kernel; lcsn_impl_gaussian_filtered), one
// Gaussian per iteration as in lcsn_impl_kernel.
float3 lcsn_impl_kernel_filtered(int block, int count, float3 cut, float2 q, float4 sq) {
    float3 s = float3(0.0, 0.0, 0.0);
    int n = min(count, LCSN_MAX_GAUSSIANS);
    int pair = block;                  // Gaussian i in the LCSN_GAUSS_SIZE float4 at pair, slot i & 1
    [loop] for (int i = 0; i < n; ++i) {
        int odd = i & 1;
        float2 pc;
        float4 ga = lcsn_impl_gaussian(pair, odd, pc);
        s = s + lcsn_impl_gaussian_filtered(ga, pc, q, sq, cut);
        pair = pair + odd * LCSN_GAUSS_SIZE;
    }
    return s;
}

// Raw filtered value and gradient (per texture unit) of the spot layer at record `rec` (no fade):
// the cells of the support widened by the footprint (per axis the smaller of the two bounds of
// docs/model.md 12.2), each impulse's kernel convolved with the footprint (capped at
// LCSN_FILTER_MAX_REACH cells). fs, fl: lcsn_impl_footprint's output. Density layers read by the
// impulses are evaluated unfiltered at the impulse (12.4), as by the reference.
float3 lcsn_impl_spot_filtered(int rec, bool spec, int2 pcell, float2 poff, float3 fs, float3 fl) {
    lcsn_impl_Spot p = lcsn_impl_load_spot(rec, spec);
    float4 fb = lcsn_fetch(rec + LCSN_REC_SPOT_FILTER_SUPPORT);   // (support_center, support_sigma, 0, 0)
    int2 cell;
    float2 g;
    lcsn_impl_spot_entry(p, pcell, poff, cell, g);   // fs, fl: already mapped by an affine lattice
    float k2 = float(p.cell_size) * float(p.cell_size);
    float reach_max = float(LCSN_FILTER_MAX_REACH);
    float reach2 = p.cut.x * fl.x / k2;
    float kappa = 1.0;
    if (reach2 > reach_max * reach_max) {
        kappa = reach_max * reach_max / reach2;
    }
    float xx = kappa * fs.x / k2;
    float xy = kappa * fs.y / k2;
    float yy = kappa * fs.z / k2;
    float lmax = kappa * fl.x / k2;
    // Footprint factor F (F F^T = Sigma_f, lower triangular): columns (f00, f10), (0, f11).
    float f00 = 0.0;
    float f10 = 0.0;
    float f11 = 0.0;
    if (xx > 0.0) {
        f00 = sqrt(xx);
        f10 = xy / f00;
        f11 = sqrt(max(yy - f10 * f10, 0.0));
    }
    int hoisted = 0;          // Gaussians convolved once per point (0: per impulse)
#if LCSN_FILTER_HOIST
    // Every impulse in one frame with one kernel (rotation and scale ranges 0, a bank of one kernel)
    // sees the same footprint Sigma_q in kernel coordinates, so each Gaussian's filtered precision
    // P' = (P + D adj(Sigma_q)) / d and amplitude A / sqrt(d) (lcsn_impl_gaussian_filtered) are formed
    // once per point, as evaluate.cpp's per-point terms, and each impulse then costs about what it
    // costs in lcsn_impl_kernel.
    float4 hoist_a[LCSN_MAX_GAUSSIANS];     // Gaussian i: (A / sqrt(d), cx, cy, P'xx)
    float2 hoist_p[LCSN_MAX_GAUSSIANS];     // (P'xy, P'yy)
    if (p.rotation.y == 0.0 && p.scale.y == 0.0 && p.kernels == 1) {
        int2 kr0 = lcsn_impl_kernel_range(p.kernel_table, 0);
        hoisted = min(kr0.y, LCSN_MAX_GAUSSIANS);
        float4 sq = lcsn_impl_footprint_in_kernel(p.rot0, p.inv_scale0, f00, f10, f11);
        int pair = kr0.x;
        if (0 < hoisted) {
            int i = 0;
            [loop] do {
                int odd = i & 1;
                float2 pc;
                float4 ga = lcsn_impl_gaussian(pair, odd, pc);
                float det_p = max(ga.w * pc.y - pc.x * pc.x, 0.0);
                float r = rsqrt(1.0 + ga.w * sq.x + 2.0 * pc.x * sq.y + pc.y * sq.z + det_p * sq.w);
                float inv = r * r;
                hoist_a[i] = float4(ga.x * r, ga.y, ga.z, (ga.w + det_p * sq.z) * inv);
                hoist_p[i] = float2((pc.x - det_p * sq.y) * inv, (pc.y + det_p * sq.x) * inv);
                pair = pair + odd * LCSN_GAUSS_SIZE;
                i = i + 1;
            } while (i < hoisted);
        }
    }
#endif
    float ss2 = fb.y * fb.y;
    float rx = min(p.support + sqrt(p.cut.x * xx), fb.x + sqrt(p.cut.x * (ss2 + xx))) + LCSN_SUPPORT_MARGIN;
    float ry = min(p.support + sqrt(p.cut.x * yy), fb.x + sqrt(p.cut.x * (ss2 + yy))) + LCSN_SUPPORT_MARGIN;
    // An impulse farther than rf contributes exact zeros: each of its filtered Gaussians (centre s R c,
    // covariance s^2 R Sigma R^T + Sigma_f) is past its cut beyond |c| s + sqrt(m_max (sigma_max^2 s^2 +
    // lambda_max(Sigma_f))), the cells' bound above taken isotropically, and beyond the unfiltered
    // support + sqrt(m_max lambda_max(Sigma_f)). The first is the tighter where the footprint is small
    // against the kernel (at 0.1 cell it admits about 1.4x fewer impulses than the second alone).
    float rf = min(p.support + sqrt(p.cut.x * lmax), fb.x + sqrt(p.cut.x * (ss2 + lmax))) + LCSN_SUPPORT_MARGIN;
    float rf2 = rf * rf;
    float2 hi_gap = 1.0 - (p.window_lo + p.window_span);    // the impulse window, as lcsn_impl_spot
    int x0 = int(floor((g.x - rx) + hi_gap.x));
    int x1 = int(floor((g.x + rx) - p.window_lo.x));
    int y0 = int(floor((g.y - ry) + hi_gap.y));
    int y1 = int(floor((g.y + ry) - p.window_lo.y));
    int nx = min(x1 - x0 + 1, LCSN_MAX_FILTER_CELL_SPAN);
    int ny = min(y1 - y0 + 1, LCSN_MAX_FILTER_CELL_SPAN);
    float3 s = float3(0.0, 0.0, 0.0);
    // The cell walk of lcsn_impl_spot_0 / _1 (seeding cell and kernel-grid place stepped along rows and
    // columns): the same loop shape, which llvmpipe is known to execute correctly (docs/shaderlib.md 7).
    int2 first = int2(lcsn_impl_wrap_add(cell.x, x0), lcsn_impl_wrap_add(cell.y, y0));
    int2 w0 = lcsn_impl_wrap_cell(first, p.period);
    int2 grid = max(p.grid, int2(1, 1));
    int2 k0 = int2(lcsn_impl_floor_mod(first.x, grid.x), lcsn_impl_floor_mod(first.y, grid.y));
    int wy = w0.y;
    int gy = k0.y;
    // The cells the keep test's and the kernel choice's density sources read (profile and image:
    // wrapped by their periods), stepped like the seeding cell.
    int4 dper = lcsn_impl_density_periods(p);
    int4 dfirst = lcsn_impl_density_cells(first, dper);
    int dky = dfirst.y;
    int dsy = dfirst.w;
#if LCSN_IMPL_FILTER_CELL_LOOP_FOR
    [loop] for (int iy = 0; iy < ny; ++iy) {
#else
    int iy = 0;
    if (0 < ny && 0 < nx) {
    [loop] do {
#endif
        int dy = y0 + iy;
        int wx = w0.x;
        int gx = k0.x;
        int dkx = dfirst.x;
        int dsx = dfirst.z;
#if LCSN_IMPL_FILTER_CELL_LOOP_FOR
        [loop] for (int ix = 0; ix < nx; ++ix) {
#else
        int ix = 0;
        [loop] do {
#endif
            int dx = x0 + ix;
            int2 c = int2(lcsn_impl_wrap_add(cell.x, dx), lcsn_impl_wrap_add(cell.y, dy));
            int4 dcell = int4(dkx, dky, dsx, dsy);
            dkx = dkx + 1;
            if (dkx == dper.x) {
                dkx = 0;
            }
            dsx = dsx + 1;
            if (dsx == dper.z) {
                dsx = 0;
            }
            uint rng = lcsn_cell_seed(int2(wx, wy), p.seed);
            int n = min(lcsn_impl_impulse_count(p, rng), LCSN_MAX_IMPULSES);
            int cell_kernel = 0;
            if (p.select_mode == LCSN_SELECT_CELL) {
                cell_kernel = gx + grid.x * gy;
            }
            wx = lcsn_impl_wrap_add(wx, 1);
            if (wx == p.period.x) {
                wx = 0;
            }
            gx = gx + 1;
            if (gx == grid.x) {
                gx = 0;
            }
            int kx = 0;
            int ky = 0;
            // Bottom-tested: llvmpipe runs a loop's body until no lane is left, so a top-tested
            // loop of n trips runs it n + 1 times (the last with every lane masked off); a
            // do-while runs it max(n, 1) times. The impulses and their order are unchanged.
            if (n > 0) {
                int k = 0;
                [loop] do {
                    float2 local = lcsn_impl_impulse_local(p, rng, kx, ky);
                    float ddx = g.x - (float(dx) + local.x);
                    float ddy = g.y - (float(dy) + local.y);
                    if (ddx * ddx + ddy * ddy < rf2) {
                        float weight;
                        int kernel;
                        float2 rot;
                        float inv_scale;
                        lcsn_impl_impulse_1(p, c, dcell, cell_kernel, rng, local, weight, kernel, rot, inv_scale);
                        if (weight != 0.0) {
                            float2 q = float2((rot.x * ddx + rot.y * ddy) * inv_scale, (rot.x * ddy - rot.y * ddx) * inv_scale);
                            float3 ks = float3(0.0, 0.0, 0.0);
#if LCSN_ENABLE_FILTER_PER_IMPULSE || !LCSN_FILTER_HOIST
                            // Compiled out where no layer needs it (feature FILTER_PER_IMPULSE): llvmpipe pays
                            // for code no lane runs, and counts the loop in it against its iteration limit.
                            if (hoisted == 0) {
                                int2 kr = lcsn_impl_kernel_range(p.kernel_table, kernel);
                                ks = lcsn_impl_kernel_filtered(kr.x, kr.y, p.cut, q, lcsn_impl_footprint_in_kernel(rot, inv_scale, f00, f10, f11));
                            }
#endif
#if LCSN_FILTER_HOIST
                            if (0 < hoisted) {
                                int i = 0;
                                [loop] do {
                                    lcsn_impl_gaussian_term(hoist_a[i], hoist_p[i], p.cut, q, ks);   // P' e
                                    i = i + 1;
                                } while (i < hoisted);
                            }
#endif
                            s.x = s.x + weight * ks.x;
                            s.y = s.y + weight * (rot.x * ks.y - rot.y * ks.z) * inv_scale;
                            s.z = s.z + weight * (rot.y * ks.y + rot.x * ks.z) * inv_scale;
                        }
                    }
                    rng = rng * LCSN_LCG_MUL_7 + LCSN_LCG_ADD_7;    // the impulse's 7 draws in one step
                    kx = kx + 1;
                    if (kx == p.subdivisions) {
                        kx = 0;
                        ky = ky + 1;
                    }
                    k = k + 1;
                } while (k < n);
            }
#if LCSN_IMPL_FILTER_CELL_LOOP_FOR
        }
#else
            ix = ix + 1;
        } while (ix < nx);
#endif
        wy = lcsn_impl_wrap_add(wy, 1);
        if (wy == p.period.y) {
            wy = 0;
        }
        gy = gy + 1;
        if (gy == grid.y) {
            gy = 0;
        }
        dky = dky + 1;
        if (dky == dper.y) {
            dky = 0;
        }
        dsy = dsy + 1;
        if (dsy == dper.w) {
            dsy = 0;
        }
#if LCSN_IMPL_FILTER_CELL_LOOP_FOR
    }
#else
        iy = iy + 1;
    } while (iy < ny);
    }
#endif
    s = lcsn_impl_spot_lattice_grad(p, s);
    s.y = s.y / float(p.cell_size);
    s.z = s.z / float(p.cell_size);
    return s;
}

#if LCSN_ENABLE_LRP
// LRP window along one axis with its first and second derivatives (for the filtered layer).
float lcsn_impl_lrp_window2(float t, out float dw, out float d2w) {
    float a = min(abs(t), 1.0);
    float phi = a * a * (3.0 - 2.0 * a);
    float dphi = 6.0 * a * (1.0 - a);
    float d2phi = 0.0;
    if (a < 1.0) {
        d2phi = 6.0 - 12.0 * a;
    }
    float c = cos(LCSN_HALF_PI * phi);
    float sn = sin(LCSN_HALF_PI * phi);
    float sgn = 1.0;
    if (t < 0.0) {
        sgn = -1.0;
    }
    dw = -sn * LCSN_HALF_PI * dphi * sgn;
    d2w = -c * (LCSN_HALF_PI * dphi) * (LCSN_HALF_PI * dphi) - sn * LCSN_HALF_PI * d2phi;
    return c;
}

// Filtered value and gradient of the LRP layer at record `rec`, each stratum faded to 0 (its mean)
// by its bound: each windowed cosine W A cos(theta) becomes, to first order in the window's
// variation over the footprint, a A [W cos(theta) - (grad W . v) sin(theta)] with
// a = exp(-2 pi^2 f^T Sigma_f f), v = 2 pi Sigma_f f (docs/model.md 12.3).
float3 lcsn_impl_lrp_filtered(int rec, int2 pcell, float2 poff, float3 fs, float3 fl) {
    float3 s = float3(0.0, 0.0, 0.0);
    float4 kind = lcsn_fetch(rec + LCSN_REC_KIND);   // (type, role, summed, strata)
    float4 sd = lcsn_fetch(rec + LCSN_REC_SEED);
    uint seed = lcsn_reseed(lcsn_impl_word(sd.x, sd.y), LCSN_SEED_OFFSET);
    int nstrata = min(int(kind.w), LCSN_MAX_STRATA);
    if (0 < nstrata) {
        int si = 0;
        [loop] do {
            uint stratum_seed = seed ^ (uint(si) * 0x9e3779b9u);
            int srec = rec + LCSN_REC_LRP_STRATUM_SIZE * si;
            float4 st = lcsn_fetch(srec + LCSN_REC_LRP_STRATA);         // (cell_size, period.x, period.y, cosines)
            float4 sf = lcsn_fetch(srec + LCSN_REC_LRP_STRATUM_FREQS);  // (frequency offset, count, min_freq2, 0)
            int cell_size = int(st.x);
            float k = float(cell_size);
            float fmin = max(sqrt(sf.z) - 1.0 / k, 0.0);
            float t = lcsn_impl_filter_fade(exp(-LCSN_TWO_PI2 * fl.y * fmin * fmin));
            if (t != 0.0) {
                int2 period = int2(int(st.y), int(st.z));
                int cosines = min(int(st.w), LCSN_MAX_COSINES);
                int freqs = int(sf.x);
                uint nf = uint(int(sf.y));
                int2 cell;
                float2 g;
                lcsn_impl_to_layer(pcell, poff, cell_size, cell, g);
                int bx = 0;
                int by = 0;
                if (g.x < 0.5) {
                    bx = -1;
                }
                if (g.y < 0.5) {
                    by = -1;
                }
                [loop] for (int ci = 0; ci < 4; ++ci) {
                    int dx = bx + ci % 2;
                    int dy = by + ci / 2;
                    float tx = g.x - (float(dx) + 0.5);
                    float ty = g.y - (float(dy) + 0.5);
                    float dwx;
                    float dwy;
                    float d2wx;
                    float d2wy;
                    float wx = lcsn_impl_lrp_window2(tx, dwx, d2wx);
                    float wy = lcsn_impl_lrp_window2(ty, dwy, d2wy);
                    float w = wx * wy;
                    if (w != 0.0) {
                        // grad W and its Hessian, per texture unit.
                        float gwx = dwx * wy / k;
                        float gwy = wx * dwy / k;
                        float hxx = d2wx * wy / (k * k);
                        float hxy = dwx * dwy / (k * k);
                        float hyy = wx * d2wy / (k * k);
                        int2 wc = lcsn_impl_wrap_cell(int2(lcsn_impl_wrap_add(cell.x, dx), lcsn_impl_wrap_add(cell.y, dy)), period);
                        uint rng = lcsn_cell_seed(wc, stratum_seed);
                        float ox = tx * k;
                        float oy = ty * k;
                        if (0 < cosines) {
                            int j = 0;
                            [loop] do {
                                float4 fr = lcsn_fetch(freqs + int(lcsn_rand_index(lcsn_rng_next(rng), nf)));
                                float phase = LCSN_TWO_PI * lcsn_u01(lcsn_rng_next(rng));
                                float vx = LCSN_TWO_PI * (fs.x * fr.x + fs.y * fr.y);
                                float vy = LCSN_TWO_PI * (fs.y * fr.x + fs.z * fr.y);
                                float fq = (fr.x * vx + fr.y * vy) / LCSN_TWO_PI;   // f^T Sigma_f f
                                float b = fr.z * t * exp(-LCSN_TWO_PI2 * fq);
                                float arg = LCSN_TWO_PI * (fr.x * ox + fr.y * oy) + phase;
                                float c = cos(arg);
                                float sn = sin(arg);
                                float gv = gwx * vx + gwy * vy;                     // grad W . v
                                float kx = LCSN_TWO_PI * fr.x;
                                float ky = LCSN_TWO_PI * fr.y;
                                s.x = s.x + b * (w * c - gv * sn);
                                s.y = s.y + b * (gwx * c - w * sn * kx - (hxx * vx + hxy * vy) * sn - gv * c * kx);
                                s.z = s.z + b * (gwy * c - w * sn * ky - (hxy * vx + hyy * vy) * sn - gv * c * ky);
                                j = j + 1;
                            } while (j < cosines);
                        }
                    }
                }
            }
            si = si + 1;
        } while (si < nstrata);
    }
    return s;
}
#endif

// ==== Public API: evaluation =================================================================

// lcsn_supported -- whether the loaded data fits this build: layout version LCSN_LAYOUT_VERSION,
// every feature it uses compiled in (LCSN_ENABLE_LRP, LCSN_ENABLE_DENSITY_LAYERS,
// LCSN_ENABLE_DENSITY_MAPS) and every loop bound it needs (header NEEDS, NEEDS2) within this
// build's LCSN_MAX_* (smaller bounds would truncate silently).
//   returns  true when lcsn_eval computes the texture exactly; show a debug colour otherwise
//   cost     three fetches
bool lcsn_supported() {
    float4 h = lcsn_fetch(LCSN_HDR_INFO);     // (version, layer count, size, feature bits)
    float4 nd = lcsn_fetch(LCSN_HDR_NEEDS);   // (impulses per cell, Gaussians per kernel, cells per axis, shapes)
    float4 nd2 = lcsn_fetch(LCSN_HDR_NEEDS2); // (cosines per cell, strata, frequencies, Poisson table size)
    int features = int(h.w);
    bool ok = int(h.x) == LCSN_LAYOUT_VERSION;
    if (LCSN_ENABLE_LRP == 0 && ((features / LCSN_FEATURE_LRP) % 2) == 1) {
        ok = false;
    }
    if (LCSN_ENABLE_DENSITY_LAYERS == 0 && ((features / LCSN_FEATURE_DENSITY_LAYERS) % 2) == 1) {
        ok = false;
    }
    if (int(h.y) > LCSN_MAX_LAYERS || int(nd.x) > LCSN_MAX_IMPULSES || int(nd.y) > LCSN_MAX_GAUSSIANS) {
        ok = false;
    }
    if (LCSN_ENABLE_DENSITY_MAPS == 0 && ((features / LCSN_FEATURE_DENSITY_MAPS) % 2) == 1) {
        ok = false;
    }
    if (LCSN_ENABLE_KERNEL_PER_IMPULSE == 0 && LCSN_KERNEL_HOIST != 0 && ((features / LCSN_FEATURE_KERNEL_PER_IMPULSE) % 2) == 1) {
        ok = false;
    }
    if (LCSN_ENABLE_FILTER_PER_IMPULSE == 0 && LCSN_FILTER_HOIST != 0 && ((features / LCSN_FEATURE_FILTER_PER_IMPULSE) % 2) == 1) {
        ok = false;
    }
    if (int(nd.z) > LCSN_MAX_CELL_SPAN || int(nd.w) > LCSN_MAX_SHAPES) {
        ok = false;
    }
    if (int(nd2.x) > LCSN_MAX_COSINES || int(nd2.y) > LCSN_MAX_STRATA) {
        ok = false;
    }
    return ok;
}

// lcsn_layer_count -- number of layers of the loaded texture (1..16).
int lcsn_layer_count() {
    int n = int(lcsn_fetch(LCSN_HDR_INFO).y);
    if (LCSN_SPEC_LAYERS >= 0) {       // the specialisation seam (see lcsn_impl_load_spot)
        n = LCSN_SPEC_LAYERS;
    }
    return n;
}

// lcsn_layer_raw -- raw (un-normalised) value and gradient of one layer, for debugging views.
//   layer    0 .. lcsn_layer_count() - 1 (output or density role)
//   cell     integer part of the point, texture units; offset  fractional part, [0, 1)
//   returns  float3(value, d/dx, d/dy), gradient per texture unit
//   cost     that layer's share of lcsn_eval
float3 lcsn_layer_raw(int layer, int2 cell, float2 offset) {
    int rec = lcsn_impl_layer_record(layer);
    if (int(lcsn_fetch(rec + LCSN_REC_KIND).x) == LCSN_LAYER_SPOT) {
        return lcsn_impl_spot_1(rec, lcsn_impl_spec_covers(rec), cell, offset);
    }
#if LCSN_ENABLE_LRP
    return lcsn_impl_lrp(rec, cell, offset);
#else
    return float3(0.0, 0.0, 0.0);
#endif
}

// lcsn_density_layer -- the density field d in [0, 1] of a density-role layer at a point (the
// value impulses are tested against, Eq. 5).
//   layer    index of a density-role layer; cell, offset  the point as in lcsn_eval
//   returns  clamp(mid + amplitude * (raw - mean) / stddev, 0, 1); 1 when density layers are compiled out
//   cost     one spot or LRP layer evaluation
float lcsn_density_layer(int layer, int2 cell, float2 offset) {
    return lcsn_impl_dlayer_1(layer, cell, offset);
}

// Layer i's share of lcsn_eval: adds its weighted, centred value and gradient to n and grad.
void lcsn_impl_eval_layer(int i, int2 cell, float2 offset, inout float n, inout float2 grad) {
    int rec = lcsn_impl_layer_record(i);
    float4 kd = lcsn_fetch(rec + LCSN_REC_KIND);     // (type, role, summed, ...)
    if (int(kd.z) != 0) {          // summed: an output layer with weight > 0
        float4 sd = lcsn_fetch(rec + LCSN_REC_SEED);     // (seed hi, seed lo, mean, stddev)
        float w = lcsn_fetch(rec + LCSN_REC_NORM).x;   // weight / stddev (Eq. 4 energy normalisation)
        float3 raw = float3(0.0, 0.0, 0.0);
        if (int(kd.x) == LCSN_LAYER_SPOT) {
            raw = lcsn_impl_spot_1(rec, true, cell, offset);      // an output layer
        } else {
#if LCSN_ENABLE_LRP
            raw = lcsn_impl_lrp(rec, cell, offset);
#endif
        }
        n = n + w * (raw.x - sd.z);
        grad = grad + float2(w * raw.y, w * raw.z);
    }
}

// lcsn_eval -- the texture's output value and gradient at a point given as integer cell + offset.
//   cell     integer part of the point, texture units; any int32 (cells wrap at 2^32): pass the
//            integer part of a large-world coordinate here and results keep full precision
//   offset   fractional part, [0, 1) per axis
//   returns  float3(value, d value/dx, d value/dy), gradient per texture unit. value = mid +
//            amplitude * n with n of zero mean and unit variance (+-3 sigma spans [0, 1] by
//            default); clamped to [0, 1] (gradient 0 where clamped) when the asset asks for it
//   cost     per output spot layer: (cells visited, ~(2 support + 1)^2) x (impulses per cell) x
//            (7 PRNG draws + Gaussians per kernel, one exp each inside the support); density
//            layers add one layer evaluation per impulse; LRP: 4 cells x cosines x strata
float3 lcsn_eval(int2 cell, float2 offset) {
    float4 outp = lcsn_fetch(LCSN_HDR_OUTPUT);   // (mid, scale, clamp, summed layers)
    int nlayers = lcsn_layer_count();
    float n = 0.0;
    float2 grad = float2(0.0, 0.0);
    // Two loop forms over the same layers in the same order: specialised, the count is a compile-time
    // constant and the top-tested loop is unrolled away, so each layer's record reads fold into
    // constants (a bottom-tested loop is not unrolled); generic, tested at the bottom, as llvmpipe
    // runs a top-tested loop's body (here a whole layer) once more with every lane masked off.
    if (LCSN_SPEC_LAYERS >= 0) {
        [loop] for (int i = 0; i < min(nlayers, LCSN_MAX_LAYERS); ++i) {
            lcsn_impl_eval_layer(i, cell, offset, n, grad);
        }
    } else if (0 < nlayers) {
        int layers = min(nlayers, LCSN_MAX_LAYERS);
        int i = 0;
        [loop] do {
            lcsn_impl_eval_layer(i, cell, offset, n, grad);
            i = i + 1;
        } while (i < layers);
    }
    float value = outp.x + outp.y * n;
    grad = float2(outp.y * grad.x, outp.y * grad.y);
    if (outp.z != 0.0) {
        if (value <= 0.0 || value >= 1.0) {
            grad = float2(0.0, 0.0);
        }
        value = min(max(value, 0.0), 1.0);
    }
    return float3(value, grad.x, grad.y);
}

// lcsn_eval_uv -- lcsn_eval at a float point p (texture units), split into floor(p) + fract(p).
//   p        texture units; precision degrades with |p| (float32: 0.06 units at 10^6), so for
//            large worlds call lcsn_eval with the integer part kept separately
//   returns  as lcsn_eval
float3 lcsn_eval_uv(float2 p) {
    float2 f = floor(p);
    return lcsn_eval(int2(int(f.x), int(f.y)), p - f);
}

// lcsn_eval_value -- the texture's output value alone at a point: lcsn_eval(cell, offset).x, bit for
// bit. Call it where no gradient is needed (a colour, a mask): the gradient sums become dead code
// that the shader compiler removes after inlining (no second evaluator to keep in step).
//   cell, offset  the point, as in lcsn_eval
//   returns  the value of lcsn_eval (clamped as it is)
//   cost     lcsn_eval less the two gradient sums per Gaussian and their per-impulse rotation
//            (llvmpipe, specialised, same work as gn-perf: 1.1x (Poisson 1) to 1.2x (jittered 4)
//            lcsn_eval's speed; see docs/benchmarks.md, "Shader speed")
float lcsn_eval_value(int2 cell, float2 offset) {
    return lcsn_eval(cell, offset).x;
}

// lcsn_eval_value_uv -- lcsn_eval_value at a float point p (texture units), as lcsn_eval_uv.
//   p        texture units (precision as lcsn_eval_uv)
//   returns  lcsn_eval_uv(p).x, bit for bit
//   cost     as lcsn_eval_value
float lcsn_eval_value_uv(float2 p) {
    return lcsn_eval_uv(p).x;
}

// Layer i's share of lcsn_eval_filtered (footprint fs, fl): adds its weighted, centred value and
// gradient to n and grad.
void lcsn_impl_eval_layer_filtered(int i, int2 cell, float2 offset, float3 fs, float3 fl, inout float n, inout float2 grad) {
    int rec = lcsn_impl_layer_record(i);
    float4 kd = lcsn_fetch(rec + LCSN_REC_KIND);     // (type, role, summed, cell_size or strata)
    if (int(kd.z) != 0) {
        float4 sd = lcsn_fetch(rec + LCSN_REC_SEED);     // (seed hi, seed lo, mean, stddev)
        float w = lcsn_fetch(rec + LCSN_REC_NORM).x;   // weight / stddev
        float3 raw = float3(sd.z, 0.0, 0.0);
        if (int(kd.x) == LCSN_LAYER_SPOT) {
            float k2 = kd.w * kd.w;
            float3 lfs;
            float3 lfl;
            lcsn_impl_lattice_footprint(lcsn_fetch(rec + LCSN_REC_SPOT_LATTICE), fs, fl, lfs, lfl);
            float t = lcsn_impl_filter_fade(lcsn_impl_spot_ratio(lcsn_fetch(rec + LCSN_REC_SPOT_FILTER), lfl.z / (k2 * k2), lfl.y / k2));
            if (t != 0.0) {        // t == 0: the mean switch, nothing evaluated
                float3 fv = lcsn_impl_spot_filtered(rec, true, cell, offset, lfs, lfl);   // an output layer
                raw = float3(sd.z + t * (fv.x - sd.z), t * fv.y, t * fv.z);
            }
        } else {
#if LCSN_ENABLE_LRP
            raw = lcsn_impl_lrp_filtered(rec, cell, offset, fs, fl);
#endif
        }
        n = n + w * (raw.x - sd.z);
        grad = grad + float2(w * raw.y, w * raw.z);
    }
}

// lcsn_eval_filtered -- lcsn_eval anti-aliased: the texture convolved with the pixel's footprint,
// the Gaussian of covariance LCSN_FILTER_SIGMA^2 (dpdx dpdx^T + dpdy dpdy^T) (docs/model.md section
// 12; the CPU reference is evaluate_filtered). Each spot Gaussian is convolved with it in closed
// form, each LRP cosine attenuated; a layer whose filtered std falls to 1/8 of its own starts fading
// to its mean and at 1/16 returns it without evaluating anything, so distant surfaces get cheaper.
//   cell, offset  the point, as in lcsn_eval
//   dpdx, dpdy    screen derivatives of the point, texture units per pixel: dFdx(p), dFdy(p)
//                 (ddx/ddy in HLSL) of the continuous texture coordinate; any finite values (zero:
//                 the unfiltered value to float rounding; the axes ratio is capped at 16)
//   returns  float3(value, d/dx, d/dy) as lcsn_eval: the filtered value and the gradient of the
//            filtered noise for this footprint; NaN or infinite derivatives give the documented
//            fallback, the unfiltered value (computed as the zero footprint), never NaN
//   cost     footprints under a cell: about lcsn_eval plus a square root and a division per
//            Gaussian; per spot layer the cells visited grow with the footprint (up to
//            (2 (support + 8) + 1)^2) until the mean switch makes the layer one bound; LRP: as
//            lcsn_eval, strata past the switch skipped
float3 lcsn_eval_filtered(int2 cell, float2 offset, float2 dpdx, float2 dpdy) {
    float3 fs;
    float3 fl;
    lcsn_impl_footprint(dpdx, dpdy, fs, fl);
    float4 outp = lcsn_fetch(LCSN_HDR_OUTPUT);   // (mid, scale, clamp, summed layers)
    int nlayers = lcsn_layer_count();
    float n = 0.0;
    float2 grad = float2(0.0, 0.0);
    // Two loop forms over the same layers in the same order: specialised, the count is a compile-time
    // constant and the top-tested loop is unrolled away, so each layer's record reads fold into
    // constants (a bottom-tested loop is not unrolled); generic, tested at the bottom, as llvmpipe
    // runs a top-tested loop's body (here a whole layer) once more with every lane masked off.
    if (LCSN_SPEC_LAYERS >= 0) {
        [loop] for (int i = 0; i < min(nlayers, LCSN_MAX_LAYERS); ++i) {
            lcsn_impl_eval_layer_filtered(i, cell, offset, fs, fl, n, grad);
        }
    } else if (0 < nlayers) {
        int layers = min(nlayers, LCSN_MAX_LAYERS);
        int i = 0;
        [loop] do {
            lcsn_impl_eval_layer_filtered(i, cell, offset, fs, fl, n, grad);
            i = i + 1;
        } while (i < layers);
    }
    float value = outp.x + outp.y * n;
    grad = float2(outp.y * grad.x, outp.y * grad.y);
    if (outp.z != 0.0) {
        if (value <= 0.0 || value >= 1.0) {
            grad = float2(0.0, 0.0);
        }
        value = min(max(value, 0.0), 1.0);
    }
    return float3(value, grad.x, grad.y);
}

// lcsn_eval_uv_filtered -- lcsn_eval_filtered at a float point p (texture units), split into
// floor(p) + fract(p); in a fragment shader: lcsn_eval_uv_filtered(p, dFdx(p), dFdy(p)).
//   p           texture units (precision as lcsn_eval_uv); dpdx, dpdy  as lcsn_eval_filtered
//   returns     as lcsn_eval_filtered
//   cost        as lcsn_eval_filtered
float3 lcsn_eval_uv_filtered(float2 p, float2 dpdx, float2 dpdy) {
    float2 f = floor(p);
    return lcsn_eval_filtered(int2(int(f.x), int(f.y)), p - f, dpdx, dpdy);
}

// lcsn_normal -- unit normal of the height field bump * value, from an lcsn_eval result.
//   e        lcsn_eval's float3(value, d/dx, d/dy); bump  height per value unit, texture units (any)
//   returns  normalize(-bump d/dx, -bump d/dy, 1) (x right, y down as in lcsn renders; flip y for
//            a y-up tangent space); components in [-1, 1] (encode with * 0.5 + 0.5)
//   cost     one square root
float3 lcsn_normal(float3 e, float bump) {
    float nx = -bump * e.y;
    float ny = -bump * e.z;
    float inv = 1.0 / sqrt(nx * nx + ny * ny + 1.0);
    return float3(nx * inv, ny * inv, inv);
}

// lcsn_kernel -- value and gradient of kernel `kernel` of spot layer `layer` at q (kernel coordinates).
//   layer    a spot layer; kernel  0 .. its bank size - 1; q  layer cells from the impulse
//   returns  float3(value, d/dqx, d/dqy)
//   cost     1.5 fetches and at most one exp per Gaussian
float3 lcsn_kernel(int layer, int kernel, float2 q) {
    int rec = lcsn_impl_layer_record(layer);
    lcsn_impl_Spot p = lcsn_impl_load_spot(rec, lcsn_impl_spec_covers(rec));
    int2 kr = lcsn_impl_kernel_range(p.kernel_table, kernel);
    return lcsn_impl_kernel(kr.x, kr.y, p.cut, q);
}

// lcsn_impulse_count -- impulses of lattice cell `cell` of spot layer `layer`, before the density test.
//   cell     the layer's lattice cell (texture cell / cell_size), unwrapped (the tile period applies)
//   returns  s*s (jittered) or the Poisson count drawn from the cell's stream
//   cost     3 hashes, 1 PRNG step and <= 9 fetches
int lcsn_impulse_count(int layer, int2 cell) {
    int rec = lcsn_impl_layer_record(layer);
    lcsn_impl_Spot p = lcsn_impl_load_spot(rec, lcsn_impl_spec_covers(rec));
    uint rng = lcsn_cell_seed(lcsn_impl_wrap_cell(cell, p.period), p.seed);
    return lcsn_impl_impulse_count(p, rng);
}

// lcsn_impulse -- impulse k of lattice cell `cell` of spot layer `layer` (debug views, tests).
//   k          0 .. lcsn_impulse_count(layer, cell) - 1
//   transform  out: (cos rotation, sin rotation, 1 / scale)
//   returns    float4(local.x, local.y, weight (0 when the density test drops it), kernel index)
//   cost       k + LCSN_IMPULSE_DRAWS stream steps plus one impulse's density evaluations
float4 lcsn_impulse(int layer, int2 cell, int k, out float3 transform) {
    int rec = lcsn_impl_layer_record(layer);
    lcsn_impl_Spot p = lcsn_impl_load_spot(rec, lcsn_impl_spec_covers(rec));
    uint rng = lcsn_cell_seed(lcsn_impl_wrap_cell(cell, p.period), p.seed);
    int n = lcsn_impl_impulse_count(p, rng);
    if (0 < min(k, LCSN_MAX_IMPULSES)) {
        int j = 0;
        [loop] do {
            rng = rng * LCSN_LCG_MUL_7 + LCSN_LCG_ADD_7;   // skip one impulse (its LCSN_IMPULSE_DRAWS draws)
            j = j + 1;
        } while (j < min(k, LCSN_MAX_IMPULSES));
    }
    int s = max(p.subdivisions, 1);
    float2 local = lcsn_impl_impulse_local(p, rng, k % s, k / s);
    float weight;
    int kernel;
    float2 rot;
    float inv_scale;
    lcsn_impl_impulse_1(p, cell, lcsn_impl_density_cells(cell, lcsn_impl_density_periods(p)), lcsn_impl_cell_kernel(p, cell), rng, local, weight, kernel, rot, inv_scale);
    transform = float3(rot.x, rot.y, inv_scale);
    return float4(local.x, local.y, weight, float(kernel));
}

#endif

