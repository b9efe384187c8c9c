// GENERATED FILE -- do not edit. Source: shaderlib/src/lcsn.lcsl; regenerate with
// `python3 shaderlib/generate.py` (a test fails when this file differs from the source).
// Dialect: Godot 3 shading language, flattened (no preprocessor).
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
// compiled asset into an array of vec4 that this file reads through ONE hook, lcsn_fetch(index).
// Two ready implementations (a uniform array and an RGBA32F texture), or bring your own.
//
// Naming: every public function and uniform starts with lcsn_, every macro with LCSN_;
// lcsn_impl_* is the private implementation (do not call it, it may change). No overloading.
// License: MIT (same as the lcsn repository).
// ============================================================================================
// Dialect: Godot 3 shading language (3.2 and later, GLES3), FLATTENED: Godot 3 has no preprocessor,
// no #include, no structs and no uniform arrays, so the generator resolved every option below to
// its default (the data texture path always), expanded the one struct into plain variables and
// rewrote uint literals as uint(N). Paste this text after your shader_type line (lcsn pack
// --format godot3 and integrations/godot3/ do it), then call the functions from fragment():
//   shader_type canvas_item;
//   <this file>
//   void fragment() {
//       vec3 e = lcsn_eval_uv(UV * 8.0);
//       COLOR = vec4(vec3(e.x), 1.0);
//   }
// Data: an Image of FORMAT_RGBAF, 256 texels wide, holding the packed array, in an ImageTexture
// created with flags 0 (no filter, no mipmaps, no repeat, no sRGB conversion) set as lcsn_data_tex.
// ============================================================================================

// ---- Options, resolved when this file was generated (Godot 3 has no preprocessor; the
// values are the #ifndef defaults of shaderlib/src/lcsn.lcsl, docs/shaderlib.md section 3):
//   LCSN_DATA_SIZE 1024
//   LCSN_DATA_TEXTURE 1
//   LCSN_DATA_WIDTH 256
//   LCSN_ENABLE_DENSITY_LAYERS 1
//   LCSN_ENABLE_DENSITY_MAPS 1
//   LCSN_ENABLE_FILTER_PER_IMPULSE 1
//   LCSN_ENABLE_KERNEL_PER_IMPULSE 1
//   LCSN_ENABLE_LRP 1
//   LCSN_FETCH_CUSTOM 0
//   LCSN_FILTER_HOIST 0
//   LCSN_KERNEL_BRANCHLESS 1
//   LCSN_KERNEL_HOIST 0
//   LCSN_MAX_CELL_SPAN 19
//   LCSN_MAX_COSINES 64
//   LCSN_MAX_FILTER_CELL_SPAN 34
//   LCSN_MAX_GAUSSIANS 64
//   LCSN_MAX_IMPULSES 512
//   LCSN_MAX_LAYERS 16
//   LCSN_MAX_SHAPES 32
//   LCSN_MAX_STRATA 16
//   LCSN_SEED_OFFSET 0
//   LCSN_SPEC_CELL_SPAN -1
//   LCSN_SPEC_DISTRIBUTION -1
//   LCSN_SPEC_GAUSSIANS -1
//   LCSN_SPEC_KEEP -1
//   LCSN_SPEC_KERNELS -1
//   LCSN_SPEC_LAYERS -1
//   LCSN_SPEC_OUTPUT_ONLY -1
//   LCSN_SPEC_POISSON_SCAN -1
//   LCSN_SPEC_SELECT_MODE -1
//   LCSN_SPEC_SELECT_TYPE -1
//   LCSN_SPEC_SUBDIVISIONS -1
//   LCSN_SPEC_WEIGHTS -1

// ---- The data hook ---------------------------------------------------------------------------
// lcsn_fetch -- vec4 number `index` of the packed texture data (pack_gpu(), docs/shaderlib.md).
//   index   0 .. packed size - 1; the library never reads outside the packed array
//   returns the vec4 exactly as packed (float32; integers as float values, 32-bit words as halves)
//   cost    one uniform or texel read; the library reads ~15 per layer and pixel, then 1.5 per
//           Gaussian tested, 1 per Poisson search step, 1 per LRP cosine
// Implementations: LCSN_DATA_TEXTURE 1: texelFetch of lcsn_data_tex (RGBA32F, LCSN_DATA_WIDTH
// texels per row, nearest, no mipmaps); LCSN_DATA_TEXTURE 0: the uniform array lcsn_data
// (LCSN_DATA_SIZE vec4); LCSN_FETCH_CUSTOM 1: yours, defined before including this file.
// Godot 3 has no sampler filter hints: the ImageTexture's flags (0) make it nearest, unrepeated.
// hint_black: with no texture set, lcsn_supported() is false (white would read layout version 1).
uniform sampler2D lcsn_data_tex : hint_black;
vec4 lcsn_fetch(int index) {
    return texelFetch(lcsn_data_tex, ivec2(index % 256, index / 256), 0);
}

// ==== Public API: PRNG (integer-only; identical to authoring/include/lcsn/prng.hpp) ==========

// lcsn_hash -- Chris Wellons' "lowbias32" integer hash: a bijection with near-ideal avalanche.
//   x        any 32-bit word
//   returns  the hashed word
//   cost     2 multiplies, 3 xor-shifts
uint lcsn_hash(uint x) {
    x = x ^ (x >> uint(16));
    x = x * uint(2146121005);
    x = x ^ (x >> uint(15));
    x = x * uint(-2073254261);
    x = x ^ (x >> uint(16));
    return x;
}

// lcsn_cell_seed -- seed of lattice cell `cell` of a layer: one hash of x * 0x9e3779b9 ^
// y * 0x85ebca6b ^ the layer seed (each product a bijection of its coordinate: no repetition along
// an axis before 2^32 cells, unlike Lagae's Morton seed).
//   cell        lattice cell (int32, reinterpreted as uint32: two's complement)
//   layer_seed  the layer's seed (lcsn_layer_seed)
//   returns     the first state of the cell's stream
//   cost        1 hash, 2 multiplies
uint lcsn_cell_seed(ivec2 cell, uint layer_seed) {
    return lcsn_hash((uint(cell.x) * uint(-1640531527)) ^ (uint(cell.y) * uint(-2048144789)) ^ layer_seed);
}

// lcsn_layer_seed -- seed of layer `index` of a texture (the packed data already holds it).
//   texture_seed  the asset's seed; index  0..15; layer_seed_value  the layer's own seed field
//   returns       hash(hash(texture_seed ^ 0x85ebca6b) ^ index * 0x27d4eb2f ^ hash(layer_seed_value))
//   cost          3 hashes
uint lcsn_layer_seed(uint texture_seed, uint index, uint layer_seed_value) {
    return lcsn_hash(lcsn_hash(texture_seed ^ uint(-2048144789)) ^ (index * uint(668265263)) ^ lcsn_hash(layer_seed_value));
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
    return state ^ (state >> uint(16));
}

// lcsn_rng_next -- one step of the cell stream: a full-period LCG (2^32) whose word is the state
// xor-shifted by 16. Every consumer reads the top bits, the LCG's good ones (docs/model.md section 7).
//   state    the stream state (inout), advanced by one LCG step
//   returns  a 32-bit random word
//   cost     1 multiply-add, 1 xor-shift
uint lcsn_rng_next(inout uint state) {
    state = state * uint(747796405) + uint(-1403630843);
    return lcsn_impl_rng_output(state);
}

// k LCG steps of the stream in one multiply-add: state_k = a^k state + c (a^(k-1) + ... + 1) mod 2^32
// (a = 747796405, c = 2891336453), for the k = 1..7 draws of an impulse.

// lcsn_u01 -- uniform float in [0, 1) from a random word: the top 24 bits times 2^-24 (exact, never 1).
//   word     a random word
//   returns  float in [0, 1), a multiple of 2^-24
float lcsn_u01(uint word) {
    return float(word >> uint(8)) * 5.9604644775390625e-08;
}

// lcsn_rand_index -- uniform index in [0, n) from a random word, integer-only.
//   word     a random word; n  1..65536
//   returns  ((word >> 16) * n) >> 16
uint lcsn_rand_index(uint word, uint n) {
    return ((word >> uint(16)) * n) >> uint(16);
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
ivec2 lcsn_impl_wrap_cell(ivec2 cell, ivec2 period) {
    ivec2 c = cell;
    if (period.x > 0) {
        c.x = lcsn_impl_floor_mod(c.x, period.x);
    }
    if (period.y > 0) {
        c.y = lcsn_impl_floor_mod(c.y, period.y);
    }
    return c;
}

// Texture point (integer cell + offset, texture units) -> lattice cell + local position of a layer.
void lcsn_impl_to_layer(ivec2 pcell, vec2 poff, int cell_size, out ivec2 cell, out vec2 local) {
    cell = pcell;
    local = poff;
    if (cell_size != 1) {
        float k = float(cell_size);
        cell = ivec2(lcsn_impl_floor_div(pcell.x, cell_size), lcsn_impl_floor_div(pcell.y, cell_size));
        int rx = int(uint(pcell.x) - uint(cell.x) * uint(cell_size));   // floor_mod, from the quotient
        int ry = int(uint(pcell.y) - uint(cell.y) * uint(cell_size));
        local = vec2((float(rx) + poff.x) / k, (float(ry) + poff.y) / k);
    }
}

// Lattice cell + local position of a layer -> texture point (integer cell + offset).
void lcsn_impl_from_layer(ivec2 cell, vec2 local, int cell_size, out ivec2 pcell, out vec2 poff) {
    float k = float(cell_size);
    float lkx = local.x * k;
    float lky = local.y * k;
    float wx = floor(lkx);
    float wy = floor(lky);
    pcell = ivec2(int(uint(cell.x) * uint(cell_size) + uint(int(wx))), int(uint(cell.y) * uint(cell_size) + uint(int(wy))));
    poff = vec2(lkx - wx, lky - wy);
}

// Texture point (integer cell + offset) -> lattice cell + local position of a spot layer with the
// affine lattice M = (m.x, m.y; m.z, m.w) (integer entries, det != 0): g = M p / cell_size
// (docs/model.md section 1). p = c + o: M c is exact in wrapping integers, the cell is floor_div of
// it by cell_size and the local part (floor_mod + M o) / cell_size, renormalised into [0, 1).
// Cost: 4 integer and 4 float multiply-adds, 2 divisions; exact cells at any distance.
void lcsn_impl_to_affine_layer(ivec2 pcell, vec2 poff, ivec4 m, int cell_size, out ivec2 cell, out vec2 local) {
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
    cell = ivec2(qx, qy);
    local = vec2(lx, ly);
}

// Component i (0..3) of v, without dynamic vector indexing.
float lcsn_impl_component(vec4 v, int i) {
    vec2 h = v.zw;
    if (i < 2) {
        h = v.xy;
    }
    float c = h.y;
    if ((i & 1) == 0) {                // i >= 0: no modulo (an integer division per lane on llvmpipe)
        c = h.x;
    }
    return c;
}

// Component i (0..3) of an ivec4.
int lcsn_impl_icomponent(ivec4 v, int i) {
    ivec2 h = v.zw;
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
vec4 lcsn_impl_set_component(vec4 v, int i, float x) {
    vec4 r = v;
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
    return (uint(hi) << uint(16)) | uint(lo);
}

// Record offset of layer `layer` (header vec4 LCSN_HDR_LAYERS + layer / 4).
int lcsn_impl_layer_record(int layer) {
    return int(lcsn_impl_component(lcsn_fetch(5 + layer / 4), layer % 4));
}

// ==== Private implementation: kernels, profiles, windows =====================================

// One tapered Gaussian term at m = e^T P e: (A (exp(-m/2) - alpha + beta m), A (2 beta - exp(-m/2)))
// for m < m_max, the value and the factor of its gradient P e; (0, 0) past the cut. cut = (m_max,
// alpha, beta). LCSN_KERNEL_BRANCHLESS 1: no branch, the amplitude zeroed past the cut and m clamped to
// it (so never 0 * inf); inside the cut the same operations on the same values as with the branch.
vec2 lcsn_impl_taper(float amp, float m, vec3 cut) {
    vec2 t = vec2(0.0, 0.0);
    if (1 != 0) {
        float a = amp;
        if (!(m < cut.x)) {
            a = 0.0;
        }
        float mc = min(m, cut.x);
        float e = exp(-0.5 * mc);
        t = vec2(a * (e - cut.y + cut.z * mc), a * (2.0 * cut.z - e));
    } else if (m < cut.x) {
        float e = exp(-0.5 * m);
        t = vec2(amp * (e - cut.y + cut.z * m), amp * (2.0 * cut.z - e));
    }
    return t;
}

// Gaussian i of the pairs at `pair` (LCSN_GAUSS_SIZE vec4 hold two; odd = i & 1): returns
// (amp, cx, cy, pxx) and sets pc = (pxy, pyy). Two fetches.
vec4 lcsn_impl_gaussian(int pair, int odd, out vec2 pc) {
    vec4 gp = lcsn_fetch(pair + 2);
    pc = gp.xy;
    if (odd == 1) {
        pc = gp.zw;
    }
    return lcsn_fetch(pair + 0 + odd * (1 - 0));
}

// One Gaussian, (amp, cx, cy, pxx) = ga and (pxy, pyy) = pc, tapered, at q: adds (value, d/dq) to s.
// The term of every unfiltered kernel loop, and of the filtered ones over Gaussians already convolved
// with the footprint (ga, pc then hold A / sqrt(d) and P'), so that all of them run the same operations.
void lcsn_impl_gaussian_term(vec4 ga, vec2 pc, vec3 cut, vec2 q, inout vec3 s) {
    float ex = q.x - ga.y;
    float ey = q.y - ga.z;
    float px = ga.w * ex + pc.x * ey;   // P e
    float py = pc.x * ex + pc.y * ey;
    float m = ex * px + ey * py;
    vec2 t = lcsn_impl_taper(ga.x, m, cut);
    s.x = s.x + t.x;
    s.y = s.y + t.y * px;
    s.z = s.z + t.y * py;
}

// Gaussian `odd` (0 or 1) of the pair at `pair`, tapered, at q: adds (value, d/dq) to s. The body of
// lcsn_impl_kernel's loop, written once for its two loop forms.
void lcsn_impl_kernel_term(int pair, int odd, vec3 cut, vec2 q, inout vec3 s) {
    vec2 pc;
    vec4 ga = lcsn_impl_gaussian(pair, odd, pc);
    lcsn_impl_gaussian_term(ga, pc, cut, q, s);
}

// Kernel value and gradient at q (kernel coordinates, layer cells): a sum of tapered Gaussians,
// value A (exp(-m/2) - alpha + beta m), m = e^T P e, e = q - center, for m < m_max.
// block: offset of the kernel's Gaussian pairs; count: its Gaussians; cut = (m_max, alpha, beta).
// Two loop forms over the same terms in the same order: specialised, the count is a compile-time
// constant and a top-tested loop is unrolled away (a bottom-tested one is not, and then every
// Gaussian is a dynamically indexed read: 3.5x slower); generic, the loop is tested at the bottom,
// as llvmpipe runs a top-tested loop's body once more with every lane masked off.
vec3 lcsn_impl_kernel(int block, int count, vec3 cut, vec2 q) {
    vec3 s = vec3(0.0, 0.0, 0.0);
    int n = min(count, 64);
    int pair = block;                  // Gaussian i in the LCSN_GAUSS_SIZE vec4 at pair, slot i & 1
    if (-1 >= 0) {
        for (int i = 0; i < n; ++i) {
            lcsn_impl_kernel_term(pair, i & 1, cut, q, s);
            pair = pair + (i & 1) * 3;
        }
    } else if (0 < n) {
        int i = 0;
        do {
            lcsn_impl_kernel_term(pair, i & 1, cut, q, s);
            pair = pair + (i & 1) * 3;
            i = i + 1;
        } while (i < n);
    }
    return s;
}

// Whether kernel (block, count) can be nonzero at q: some Gaussian's m = e^T P e below the cut. The
// same operations on the same values as lcsn_impl_kernel, so false means that the kernel returns
// exact zeros at q. Cost: per Gaussian two fetches and five multiply-adds.
bool lcsn_impl_kernel_reaches(int block, int count, vec3 cut, vec2 q) {
    bool reaches = false;
    int n = min(count, 64);
    int pair = block;
    for (int i = 0; i < n; ++i) {
        int odd = i & 1;
        vec2 pc;
        vec4 ga = lcsn_impl_gaussian(pair, odd, pc);
        float ex = q.x - ga.y;
        float ey = q.y - ga.z;
        float px = ga.w * ex + pc.x * ey;
        float py = pc.x * ex + pc.y * ey;
        if (ex * px + ey * py < cut.x) {
            reaches = true;
        }
        pair = pair + odd * 3;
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
float lcsn_impl_density_profile(int src, ivec2 cell, vec2 local) {
    vec4 h = lcsn_fetch(src + 0);     // (type profile, value, period.x, period.y)
    vec4 sh = lcsn_fetch(src + 1);  // (base, shape count, size.x, size.y)
    int payload = int(lcsn_fetch(src + 2).x);
    vec2 per = vec2(h.z, h.w);
    vec2 pp = vec2(float(cell.x) + local.x, float(cell.y) + local.y);   // cell in [0, period)
    float d = sh.x;
    int count = min(int(sh.y), 32);
    if (0 < count) {
        int i = 0;
        do {
            int shape = payload + 3 * i;
            vec4 s0 = lcsn_fetch(shape + 0);  // (kind, center.x, center.y, amplitude)
            vec4 s1 = lcsn_fetch(shape + 1);   // (inv_size.x, inv_size.y, cos_r, sin_r)
            float edge0 = lcsn_fetch(shape + 2).x;
            float dx = pp.x - s0.y;
            float dy = pp.y - s0.z;
            dx = dx - per.x * floor(dx / per.x + 0.5);  // nearest periodic image
            dy = dy - per.y * floor(dy / per.y + 0.5);
            float rx = s1.z * dx + s1.w * dy;
            float ry = s1.z * dy - s1.w * dx;
            int kind = int(s0.x);
            float t = abs(ry) * s1.x;                                          // stripe (LCSN_SHAPE_STRIPE)
            if (kind == 0) {
                t = sqrt(rx * s1.x * rx * s1.x + ry * s1.y * ry * s1.y);      // ellipse
            }
            if (kind == 1) {
                t = max(abs(rx) * s1.x, abs(ry) * s1.y);                       // box
            }
            d = d + s0.w * lcsn_impl_shape_falloff(t, edge0);
            i = i + 1;
        } while (i < count);
    }
    return min(max(d, 0.0), 1.0);
}

// Image: bilinear, periodic, texel centres at (i + 0.5) / size of the period.
float lcsn_impl_density_image(int src, ivec2 cell, vec2 local) {
    vec4 h = lcsn_fetch(src + 0);     // (type image, value, period.x, period.y)
    vec4 sh = lcsn_fetch(src + 1);  // (base, shape count, size.x, size.y)
    int payload = int(lcsn_fetch(src + 2).x);
    vec2 per = vec2(h.z, h.w);
    vec2 pp = vec2(float(cell.x) + local.x, float(cell.y) + local.y);   // cell in [0, period)
    int w = max(int(sh.z), 1);          // (max: no division by 0 in lanes that skip this function)
    int hh = max(int(sh.w), 1);
    float u = pp.x / per.x * float(w) - 0.5;
    float v = pp.y / per.y * float(hh) - 0.5;
    float fu = floor(u);
    float fv = floor(v);
    float au = u - fu;
    float av = v - fv;
    // pp is in [0, per), so fu is in [-1, w - 1]: the floor_mod of the reference by one conditional add,
    // and the neighbours' wrap and the texel's vec4 and component by compares and bit operations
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
float lcsn_impl_density_local(int type, int src, ivec2 cell, vec2 local) {
    vec4 h = lcsn_fetch(src + 0);     // (type, value, period.x, period.y)
    float d = 1.0;
    if (type == 1) {
        d = h.y;
    }
    if (type == 2) {
        d = lcsn_impl_density_profile(src, cell, local);
    }
    if (type == 3) {
        d = lcsn_impl_density_image(src, cell, local);
    }
    return d;
}

// LRP window along one axis: w(t) = cos(pi/2 smoothstep(|t|)), w(t)^2 + w(t - 1)^2 = 1 on [0, 1].
float lcsn_impl_lrp_window(float t, out float dw) {
    float a = min(abs(t), 1.0);
    float phi = a * a * (3.0 - 2.0 * a);
    float dphi = 6.0 * a * (1.0 - a);
    float w = cos(1.57079632679489661923 * phi);
    float sgn = 1.0;
    if (t < 0.0) {
        sgn = -1.0;
    }
    dw = -sin(1.57079632679489661923 * phi) * 1.57079632679489661923 * dphi * sgn;
    return w;
}

// ==== Private implementation: spot layer parameters and impulse count ======================

// A spot layer record (pack_gpu), read once per layer and pixel.

// Whether the per-layer LCSN_SPEC_* constants describe the spot layer at record `rec`: every spot
// layer, or with LCSN_SPEC_OUTPUT_ONLY 1 (every density layer baked) the output-role ones only.
bool lcsn_impl_spec_covers(int rec) {
    return -1 != 1 || int(lcsn_fetch(rec + 0).y) != 1;
}

void lcsn_impl_load_spot(int rec, bool spec, out int p_rec, out uint p_seed, out int p_cell_size, out ivec2 p_period, out float p_support, out vec3 p_cut, out int p_distribution, out int p_subdivisions, out float p_jitter, out int p_weights, out int p_poisson_lo, out int p_poisson_size, out int p_poisson_table, out int p_search_steps, out int p_keep, out int p_keep_layer, out int p_select_mode, out int p_select_type, out int p_select_layer, out ivec2 p_grid, out int p_kernels, out int p_kernel_table, out vec3 p_rotation, out vec3 p_scale, out vec2 p_rot0, out float p_inv_scale0, out ivec4 p_lattice, out bool p_affine, out vec2 p_window_lo, out vec2 p_window_span) {
    vec4 kd = lcsn_fetch(rec + 0);             // (type, role, summed, cell_size)
    vec4 sd = lcsn_fetch(rec + 1);             // (seed hi, seed lo, mean, stddev)
    vec4 nm = lcsn_fetch(rec + 2);             // (wnorm, mid, amplitude, support)
    vec4 pc = lcsn_fetch(rec + 3);  // (period.x, period.y, m_max, alpha)
    vec4 td = lcsn_fetch(rec + 4);  // (beta, weights, distribution, subdivisions)
    vec4 pt = lcsn_fetch(rec + 5);     // (jitter, poisson_lo, table size, table offset)
    vec4 sl = lcsn_fetch(rec + 6);      // (select mode, grid.x, grid.y, kernel count)
    vec4 rp = lcsn_fetch(rec + 7);    // (kernel table, rotation min, range, layer)
    vec4 sp = lcsn_fetch(rec + 8);       // (scale min, range, layer, 0)
    p_rec = rec;
    p_seed = lcsn_reseed(lcsn_impl_word(sd.x, sd.y), 0);
    p_cell_size = int(kd.w);
    p_period = ivec2(int(pc.x), int(pc.y));
    p_support = nm.w;
    p_cut = vec3(pc.z, pc.w, td.x);
    p_distribution = int(td.z);
    p_subdivisions = int(td.w);
    p_jitter = pt.x;
    p_weights = int(td.y);
    p_poisson_lo = int(pt.y);
    p_poisson_size = int(pt.z);
    p_poisson_table = int(pt.w);
    p_keep = int(lcsn_fetch(rec + 9 + 0).x);
    p_keep_layer = int(lcsn_fetch(rec + 9 + 2).y);
    p_select_type = int(lcsn_fetch(rec + 12 + 0).x);
    p_select_layer = int(lcsn_fetch(rec + 12 + 2).y);
    p_select_mode = int(sl.x);
    p_grid = ivec2(int(sl.y), int(sl.z));
    p_kernels = int(sl.w);
    p_kernel_table = int(rp.x);
    p_rotation = rp.yzw;
    p_scale = sp.xyz;
    // The specialisation seam: in a specialised shader each LCSN_SPEC_* >= 0 is a compile-time
    // constant that replaces the data's value, so the compiler folds it and drops the other modes'
    // branches; the generic library (-1) keeps the data's value (the tests cover both). `spec`:
    // whether they describe this layer (lcsn_impl_spec_covers); a compile-time true on the paths that
    // only evaluate output layers, so that those fold (read from the data here, the role test was not
    // folded by Mesa and made fig8 baked 1.5x slower on llvmpipe).
    if (-1 >= 0 && spec) {
        p_distribution = -1;
    }
    if (-1 >= 0 && spec) {
        p_subdivisions = -1;
    }
    if (-1 >= 0 && spec) {
        p_weights = -1;
    }
    if (-1 >= 0 && spec) {
        p_select_mode = -1;
    }
    if (-1 >= 0 && spec) {
        p_keep = -1;
    }
    if (-1 >= 0 && spec) {
        p_select_type = -1;
    }
    if (-1 >= 0 && spec) {
        p_kernels = -1;
    }
    p_search_steps = 0;
    for (int b = 0; b < 9; ++b) {
        if (p_distribution != 0 && (p_poisson_size >> b) != 0) {
            p_search_steps = b + 1;
        }
    }
    p_rot0 = vec2(cos(rp.y), sin(rp.y));
    p_inv_scale0 = 1.0 / sp.x;
    vec4 lt = lcsn_fetch(rec + 15);     // (m00, m01, m10, m11)
    p_lattice = ivec4(int(lt.x), int(lt.y), int(lt.z), int(lt.w));
    p_affine = p_lattice.x != 1 || p_lattice.y != 0 || p_lattice.z != 0 || p_lattice.w != 1;
    vec4 wn = lcsn_fetch(rec + 18);      // (lo.x, lo.y, span.x, span.y)
    p_window_lo = wn.xy;
    p_window_span = wn.zw;
}

// The periods of the keep test's and the kernel choice's density sources, (keep.x, keep.y,
// select.x, select.y), for profile and image sources (the only ones that wrap the cell); 1 for the
// others, whose cell is not read.
ivec4 lcsn_impl_density_periods(int p_rec, uint p_seed, int p_cell_size, ivec2 p_period, float p_support, vec3 p_cut, int p_distribution, int p_subdivisions, float p_jitter, int p_weights, int p_poisson_lo, int p_poisson_size, int p_poisson_table, int p_search_steps, int p_keep, int p_keep_layer, int p_select_mode, int p_select_type, int p_select_layer, ivec2 p_grid, int p_kernels, int p_kernel_table, vec3 p_rotation, vec3 p_scale, vec2 p_rot0, float p_inv_scale0, ivec4 p_lattice, bool p_affine, vec2 p_window_lo, vec2 p_window_span) {
    ivec4 per = ivec4(1, 1, 1, 1);
    if (p_keep == 2 || p_keep == 3) {
        vec4 h = lcsn_fetch(p_rec + 9 + 0);
        per = ivec4(max(int(h.z), 1), max(int(h.w), 1), 1, 1);
    }
    if (p_select_mode == 2 && (p_select_type == 2 || p_select_type == 3)) {
        vec4 h = lcsn_fetch(p_rec + 12 + 0);
        per = ivec4(per.x, per.y, max(int(h.z), 1), max(int(h.w), 1));
    }
    return per;
}

// Cell `cell` wrapped by the periods `per` (lcsn_impl_density_periods): the cells the two density
// sources read. Periods of 1 give 0 without a division.
ivec4 lcsn_impl_density_cells(ivec2 cell, ivec4 per) {
    ivec2 k = ivec2(0, 0);
    if (per.x != 1 || per.y != 1) {
        k = ivec2(lcsn_impl_floor_mod(cell.x, per.x), lcsn_impl_floor_mod(cell.y, per.y));
    }
    ivec2 c = ivec2(0, 0);
    if (per.z != 1 || per.w != 1) {
        c = ivec2(lcsn_impl_floor_mod(cell.x, per.z), lcsn_impl_floor_mod(cell.y, per.w));
    }
    return ivec4(k.x, k.y, c.x, c.y);
}

// Texture point -> the spot layer's lattice cell + local position (square or affine lattice):
// the spot loop's entry. Cost: one branch on the layer, then lcsn_impl_to_layer or
// lcsn_impl_to_affine_layer.
void lcsn_impl_spot_entry(int p_rec, uint p_seed, int p_cell_size, ivec2 p_period, float p_support, vec3 p_cut, int p_distribution, int p_subdivisions, float p_jitter, int p_weights, int p_poisson_lo, int p_poisson_size, int p_poisson_table, int p_search_steps, int p_keep, int p_keep_layer, int p_select_mode, int p_select_type, int p_select_layer, ivec2 p_grid, int p_kernels, int p_kernel_table, vec3 p_rotation, vec3 p_scale, vec2 p_rot0, float p_inv_scale0, ivec4 p_lattice, bool p_affine, vec2 p_window_lo, vec2 p_window_span, ivec2 pcell, vec2 poff, out ivec2 cell, out vec2 local) {
    if (p_affine) {
        lcsn_impl_to_affine_layer(pcell, poff, p_lattice, p_cell_size, cell, local);
    } else {
        lcsn_impl_to_layer(pcell, poff, p_cell_size, cell, local);
    }
}

// (value, d/dg) of a spot layer -> (value, M^T d/dg): the gradient back through an affine lattice
// (the caller then divides by cell_size). The identity lattice returns s unchanged.
vec3 lcsn_impl_spot_lattice_grad(int p_rec, uint p_seed, int p_cell_size, ivec2 p_period, float p_support, vec3 p_cut, int p_distribution, int p_subdivisions, float p_jitter, int p_weights, int p_poisson_lo, int p_poisson_size, int p_poisson_table, int p_search_steps, int p_keep, int p_keep_layer, int p_select_mode, int p_select_type, int p_select_layer, ivec2 p_grid, int p_kernels, int p_kernel_table, vec3 p_rotation, vec3 p_scale, vec2 p_rot0, float p_inv_scale0, ivec4 p_lattice, bool p_affine, vec2 p_window_lo, vec2 p_window_span, vec3 s) {
    vec3 r = s;
    if (p_affine) {
        r.y = float(p_lattice.x) * s.y + float(p_lattice.z) * s.z;
        r.z = float(p_lattice.y) * s.y + float(p_lattice.w) * s.z;
    }
    return r;
}

// Impulses of a cell before the density test; Poisson layers draw one word from `rng`.
int lcsn_impl_impulse_count(int p_rec, uint p_seed, int p_cell_size, ivec2 p_period, float p_support, vec3 p_cut, int p_distribution, int p_subdivisions, float p_jitter, int p_weights, int p_poisson_lo, int p_poisson_size, int p_poisson_table, int p_search_steps, int p_keep, int p_keep_layer, int p_select_mode, int p_select_type, int p_select_layer, ivec2 p_grid, int p_kernels, int p_kernel_table, vec3 p_rotation, vec3 p_scale, vec2 p_rot0, float p_inv_scale0, ivec4 p_lattice, bool p_affine, vec2 p_window_lo, vec2 p_window_span, inout uint rng) {
    int n = p_subdivisions * p_subdivisions;
    if (p_distribution != 0) {
        uint word = lcsn_rng_next(rng);
        // Binary search, a fixed number of steps without break: the number of table entries <= word
        // (the table is non-decreasing).
        int lo = 0;
        int hi = p_poisson_size;
        int steps = p_search_steps;
        if (-1 >= 0) {
            // Specialised, small tables: the entries <= word counted one by one, a compile-time trip
            // count and compile-time fetch indices (the same count as the binary search).
            steps = 0;
            for (int t = 0; t < -1; ++t) {
                vec4 te = lcsn_fetch(p_poisson_table + (t >> 1));
                vec2 thw = te.xy;
                if ((t & 1) == 1) {
                    thw = te.zw;
                }
                if (t < p_poisson_size && lcsn_impl_word(thw.x, thw.y) <= word) {
                    lo = lo + 1;
                }
            }
        }
        if (0 < steps) {
            int it = 0;
            do {
                int mid = min((lo + hi) >> 1, max(p_poisson_size - 1, 0));   // lo, hi >= 0
                vec4 e = lcsn_fetch(p_poisson_table + (mid >> 1));
                vec2 hw = e.xy;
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
        n = p_poisson_lo + lo;
    }
    return n;
}

// Gaussian block offset and count of kernel `kernel` (kernel table: 2 kernels per vec4).
ivec2 lcsn_impl_kernel_range(int table, int kernel) {
    vec4 kt = lcsn_fetch(table + (kernel >> 1));   // kernel >= 0
    ivec2 r = ivec2(int(kt.x), int(kt.y));
    if ((kernel & 1) == 1) {
        r = ivec2(int(kt.z), int(kt.w));
    }
    if (-1 >= 0) {    // the specialisation seam (see lcsn_impl_load_spot)
        r.y = -1;
    }
    return r;
}

// Kernel of every impulse of lattice cell `cell` (unwrapped) in select mode 0 (cell): its place in
// the period grid; 0 in the other modes (they choose per impulse).
int lcsn_impl_cell_kernel(int p_rec, uint p_seed, int p_cell_size, ivec2 p_period, float p_support, vec3 p_cut, int p_distribution, int p_subdivisions, float p_jitter, int p_weights, int p_poisson_lo, int p_poisson_size, int p_poisson_table, int p_search_steps, int p_keep, int p_keep_layer, int p_select_mode, int p_select_type, int p_select_layer, ivec2 p_grid, int p_kernels, int p_kernel_table, vec3 p_rotation, vec3 p_scale, vec2 p_rot0, float p_inv_scale0, ivec4 p_lattice, bool p_affine, vec2 p_window_lo, vec2 p_window_span, ivec2 cell) {
    int kernel = 0;
    if (p_select_mode == 0) {
        kernel = lcsn_impl_floor_mod(cell.x, p_grid.x) + p_grid.x * lcsn_impl_floor_mod(cell.y, p_grid.y);
    }
    return kernel;
}

// Position in its cell of the impulse whose draws follow stream state s0 (words 1 and 2): jittered
// in sub-cell (kx, ky) = (k % s, k / s), or uniform in the impulse window (Poisson; the whole cell
// gives exactly (ux, uy)).
vec2 lcsn_impl_impulse_local(int p_rec, uint p_seed, int p_cell_size, ivec2 p_period, float p_support, vec3 p_cut, int p_distribution, int p_subdivisions, float p_jitter, int p_weights, int p_poisson_lo, int p_poisson_size, int p_poisson_table, int p_search_steps, int p_keep, int p_keep_layer, int p_select_mode, int p_select_type, int p_select_layer, ivec2 p_grid, int p_kernels, int p_kernel_table, vec3 p_rotation, vec3 p_scale, vec2 p_rot0, float p_inv_scale0, ivec4 p_lattice, bool p_affine, vec2 p_window_lo, vec2 p_window_span, uint s0, int kx, int ky) {
    float ux = lcsn_u01(lcsn_impl_rng_output(s0 * uint(747796405) + uint(-1403630843)));
    float uy = lcsn_u01(lcsn_impl_rng_output(s0 * uint(-93469191) + uint(1192405134)));
    vec2 local = p_window_lo + p_window_span * vec2(ux, uy);
    if (p_distribution == 0) {
        float fs = float(p_subdivisions);
        local = vec2((float(kx) + 0.5 + p_jitter * (ux - 0.5)) / fs, (float(ky) + 0.5 + p_jitter * (uy - 0.5)) / fs);
    }
    return local;
}

// ==== Private implementation: LRP layer ======================================================
// Raw value and gradient of the LRP layer at record `rec`.
vec3 lcsn_impl_lrp(int rec, ivec2 pcell, vec2 poff) {
    vec3 s = vec3(0.0, 0.0, 0.0);
    vec4 kind = lcsn_fetch(rec + 0);   // (type, role, summed, strata)
    vec4 sd = lcsn_fetch(rec + 1);
    uint seed = lcsn_reseed(lcsn_impl_word(sd.x, sd.y), 0);
    int nstrata = min(int(kind.w), 16);
    if (0 < nstrata) {
        int si = 0;
        do {
            // Each stratum has its own stream (strata sharing a cell size must not get locked phases).
            uint stratum_seed = seed ^ (uint(si) * uint(-1640531527));
            int srec = rec + 2 * si;
            vec4 st = lcsn_fetch(srec + 3);         // (cell_size, period.x, period.y, cosines)
            vec4 sf = lcsn_fetch(srec + 4);  // (frequency offset, count, 0, 0)
            int cell_size = int(st.x);
            ivec2 period = ivec2(int(st.y), int(st.z));
            int cosines = min(int(st.w), 64);
            int freqs = int(sf.x);
            uint nf = uint(int(sf.y));
            ivec2 cell;
            vec2 g;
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
            for (int ci = 0; ci < 4; ++ci) {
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
                    ivec2 wc = lcsn_impl_wrap_cell(ivec2(lcsn_impl_wrap_add(cell.x, dx), lcsn_impl_wrap_add(cell.y, dy)), period);
                    uint rng = lcsn_cell_seed(wc, stratum_seed);
                    float ox = tx * k;   // offset from the cell centre, texture units
                    float oy = ty * k;
                    float sum = 0.0;
                    float dsx = 0.0;
                    float dsy = 0.0;
                    if (0 < cosines) {
                        int j = 0;
                        do {
                            vec4 fr = lcsn_fetch(freqs + int(lcsn_rand_index(lcsn_rng_next(rng), nf)));
                            float phase = 6.28318530717958647692 * lcsn_u01(lcsn_rng_next(rng));
                            float arg = 6.28318530717958647692 * (fr.x * ox + fr.y * oy) + phase;
                            float c = cos(arg);
                            float sn = sin(arg);
                            sum = sum + fr.z * c;
                            dsx = dsx - fr.z * sn * 6.28318530717958647692 * fr.x;
                            dsy = dsy - fr.z * sn * 6.28318530717958647692 * fr.y;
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

// ==== Private implementation: spot layers ====================================================
// The spot evaluator exists twice: level 0 never reads a density layer (density-role layers are
// evaluated with it: they cannot depend on a layer, and GLSL has no recursion), level 1 reads
// density layers through lcsn_impl_dlayer_1, which evaluates them at level 0.

// Level 0: layer references are unreachable (rejected by pack_gpu for density-role layers).
float lcsn_impl_dlayer_0(int layer, ivec2 pcell, vec2 poff) {
    return 1.0;
}

// The spot sum's cell loops' form. Where at most 2 cells are visited per axis (LCSN_MAX_CELL_SPAN, a
// specialised shader's own bound), the top-tested loops are kept: fig3a's specialised shader ran 5x
// slower with the bottom-tested form (Mesa seems to unroll them; docs/benchmarks.md, 2026-12-25). Otherwise they are bottom-tested
// (if (0 < n) do ... while), as llvmpipe runs a top-tested loop's body once more with every lane
// masked off: same work, specialised, 1.25x to 1.4x faster.
// The filtered spot sum's cell loops, by the same rule on their own bound (generic path, 64 x 64,
// one core: 0.1-cell filtered / unfiltered 1.44 -> 1.07 to 1.11 on jittered J = 1, docs/benchmarks.md).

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
void lcsn_impl_impulse_0(int p_rec, uint p_seed, int p_cell_size, ivec2 p_period, float p_support, vec3 p_cut, int p_distribution, int p_subdivisions, float p_jitter, int p_weights, int p_poisson_lo, int p_poisson_size, int p_poisson_table, int p_search_steps, int p_keep, int p_keep_layer, int p_select_mode, int p_select_type, int p_select_layer, ivec2 p_grid, int p_kernels, int p_kernel_table, vec3 p_rotation, vec3 p_scale, vec2 p_rot0, float p_inv_scale0, ivec4 p_lattice, bool p_affine, vec2 p_window_lo, vec2 p_window_span, ivec2 cell, ivec4 dcell, int cell_kernel, uint s0, vec2 local,
                          out float weight, out int kernel, out vec2 rot, out float inv_scale) {
    weight = 1.0;                                          // constant
    if (p_weights != 3) {
        uint w_weight = lcsn_impl_rng_output(s0 * uint(-895109107) + uint(568162667));
        if (p_weights == 0) {
            weight = 2.0 * lcsn_u01(w_weight) - 1.0;      // signed uniform [-1, 1)
        }
        if (p_weights == 1) {
            weight = -1.0;                                 // signed binary: top bit
            if ((w_weight >> uint(31)) != uint(0)) {
                weight = 1.0;
            }
        }
        if (p_weights == 2) {
            weight = lcsn_u01(w_weight);                   // absolute uniform [0, 1)
        }
    }
    vec4 dl = vec4(1.0, 1.0, 1.0, 1.0);
    if (p_keep != 0) {
        float d = dl.x;
        if (p_keep != 4) {
            d = lcsn_impl_density_local(p_keep, p_rec + 9, dcell.xy, local);
        }
        if (!(lcsn_u01(lcsn_impl_rng_output(s0 * uint(-2094846927) + uint(878960812))) < d)) {
            weight = 0.0;
        }
    }
    kernel = cell_kernel;                                  // select mode cell: per cell (lcsn_impl_cell_kernel)
    if (p_select_mode == 1) {
        kernel = int(lcsn_rand_index(lcsn_impl_rng_output(s0 * uint(-1319434843) + uint(-696510303)), uint(p_kernels)));
    }
    if (p_select_mode == 2) {
        float ds = dl.y;
        if (p_select_type != 4) {
            ds = lcsn_impl_density_local(p_select_type, p_rec + 12, dcell.zw, local);
        }
        kernel = 1;
        if (lcsn_u01(lcsn_impl_rng_output(s0 * uint(-1319434843) + uint(-696510303))) < ds) {
            kernel = 0;
        }
    }
    rot = p_rot0;                                          // constant rotation: (cos, sin) of the layer
    if (p_rotation.y != 0.0) {
        float tr = dl.z;
        if (p_rotation.z < 0.0) {
            tr = lcsn_u01(lcsn_impl_rng_output(s0 * uint(1226092713) + uint(-1185379366)));
        }
        float theta = p_rotation.x + p_rotation.y * tr;
        rot = vec2(cos(theta), sin(theta));
    }
    inv_scale = p_inv_scale0;                              // constant scale: 1 / scale of the layer
    if (p_scale.y != 0.0) {
        float ts = dl.w;
        if (p_scale.z < 0.0) {
            ts = lcsn_u01(lcsn_impl_rng_output(s0 * uint(371291773) + uint(457671207)));
        }
        inv_scale = 1.0 / (p_scale.x + p_scale.y * ts);
    }
}

// Raw value and gradient (per texture unit) of the spot layer at record `rec`.
// Cells y0..y1 x x0..x1 row by row, each cell's impulses in order (the reference's loops). Per
// impulse, only its position is drawn first; an impulse farther than the layer support (+ the
// margin) from the point contributes exact zeros in the reference (every Gaussian is past its
// cut), so it is skipped before its other words, its density fields, its rotation and its
// Gaussians are touched. Its stream still advances by 7 draws (one multiply-add).
vec3 lcsn_impl_spot_0(int rec, bool spec, ivec2 pcell, vec2 poff) {
    int p_rec; uint p_seed; int p_cell_size; ivec2 p_period; float p_support; vec3 p_cut; int p_distribution; int p_subdivisions; float p_jitter; int p_weights; int p_poisson_lo; int p_poisson_size; int p_poisson_table; int p_search_steps; int p_keep; int p_keep_layer; int p_select_mode; int p_select_type; int p_select_layer; ivec2 p_grid; int p_kernels; int p_kernel_table; vec3 p_rotation; vec3 p_scale; vec2 p_rot0; float p_inv_scale0; ivec4 p_lattice; bool p_affine; vec2 p_window_lo; vec2 p_window_span; lcsn_impl_load_spot(rec, spec, p_rec, p_seed, p_cell_size, p_period, p_support, p_cut, p_distribution, p_subdivisions, p_jitter, p_weights, p_poisson_lo, p_poisson_size, p_poisson_table, p_search_steps, p_keep, p_keep_layer, p_select_mode, p_select_type, p_select_layer, p_grid, p_kernels, p_kernel_table, p_rotation, p_scale, p_rot0, p_inv_scale0, p_lattice, p_affine, p_window_lo, p_window_span);
    ivec2 cell;
    vec2 g;
    lcsn_impl_spot_entry(p_rec, p_seed, p_cell_size, p_period, p_support, p_cut, p_distribution, p_subdivisions, p_jitter, p_weights, p_poisson_lo, p_poisson_size, p_poisson_table, p_search_steps, p_keep, p_keep_layer, p_select_mode, p_select_type, p_select_layer, p_grid, p_kernels, p_kernel_table, p_rotation, p_scale, p_rot0, p_inv_scale0, p_lattice, p_affine, p_window_lo, p_window_span, pcell, poff, cell, g);
    float r = p_support + 0.0001;
    float r2 = r * r;
    int hoisted = 0;          // Gaussians read once per point (0: per impulse)
    // Cells whose impulse window [lo, hi] comes within r of g (the whole cell: floor(g -+ r)).
    vec2 hi_gap = 1.0 - (p_window_lo + p_window_span);
    int x0 = int(floor((g.x - r) + hi_gap.x));
    int x1 = int(floor((g.x + r) - p_window_lo.x));
    int y0 = int(floor((g.y - r) + hi_gap.y));
    int y1 = int(floor((g.y + r) - p_window_lo.y));
    int nx = min(x1 - x0 + 1, 19);
    int ny = min(y1 - y0 + 1, 19);
    if (-1 >= 0) {
        // Specialised: always the asset's span, a compile-time trip count. Exact: an impulse of a
        // cell past x1 (y1) is farther than r from the point, so the disc test below skips it.
        nx = -1;      // <= LCSN_MAX_CELL_SPAN: both from the same asset
        ny = -1;
    }
    vec3 s = vec3(0.0, 0.0, 0.0);
    // The first visited cell's seeding cell (wrapped by the tile period) and place in the kernel
    // grid (select mode cell); both are then stepped along rows and columns, so the integer
    // divisions are per point, not per cell.
    ivec2 first = ivec2(lcsn_impl_wrap_add(cell.x, x0), lcsn_impl_wrap_add(cell.y, y0));
    ivec2 w0 = lcsn_impl_wrap_cell(first, p_period);
    ivec2 grid = max(p_grid, ivec2(1, 1));
    ivec2 k0 = ivec2(lcsn_impl_floor_mod(first.x, grid.x), lcsn_impl_floor_mod(first.y, grid.y));
    int wy = w0.y;
    int gy = k0.y;
    // The cells the keep test's and the kernel choice's density sources read (profile and image:
    // wrapped by their periods), stepped like the seeding cell.
    ivec4 dper = lcsn_impl_density_periods(p_rec, p_seed, p_cell_size, p_period, p_support, p_cut, p_distribution, p_subdivisions, p_jitter, p_weights, p_poisson_lo, p_poisson_size, p_poisson_table, p_search_steps, p_keep, p_keep_layer, p_select_mode, p_select_type, p_select_layer, p_grid, p_kernels, p_kernel_table, p_rotation, p_scale, p_rot0, p_inv_scale0, p_lattice, p_affine, p_window_lo, p_window_span);
    ivec4 dfirst = lcsn_impl_density_cells(first, dper);
    int dky = dfirst.y;
    int dsy = dfirst.w;
    int iy = 0;
    if (0 < ny && 0 < nx) {
    do {
        int dy = y0 + iy;
        int wx = w0.x;
        int gx = k0.x;
        int dkx = dfirst.x;
        int dsx = dfirst.z;
        int ix = 0;
        do {
            int dx = x0 + ix;
            ivec2 c = ivec2(lcsn_impl_wrap_add(cell.x, dx), lcsn_impl_wrap_add(cell.y, dy));
            ivec4 dcell = ivec4(dkx, dky, dsx, dsy);
            dkx = dkx + 1;
            if (dkx == dper.x) {
                dkx = 0;
            }
            dsx = dsx + 1;
            if (dsx == dper.z) {
                dsx = 0;
            }
            uint rng = lcsn_cell_seed(ivec2(wx, wy), p_seed);
            int n = lcsn_impl_impulse_count(p_rec, p_seed, p_cell_size, p_period, p_support, p_cut, p_distribution, p_subdivisions, p_jitter, p_weights, p_poisson_lo, p_poisson_size, p_poisson_table, p_search_steps, p_keep, p_keep_layer, p_select_mode, p_select_type, p_select_layer, p_grid, p_kernels, p_kernel_table, p_rotation, p_scale, p_rot0, p_inv_scale0, p_lattice, p_affine, p_window_lo, p_window_span, rng);
            if (-1 < 0) {
                // Clamped, except when specialised with a scanned Poisson table: there the count is at
                // most lo + table size, LCSN_MAX_IMPULSES's own value, and without the clamp the
                // compiler sees no constant bound to unroll the impulse loop to (with it, Mesa unrolled
                // the value-only Poisson 1 loop to its 12 iterations: about 4x slower on llvmpipe).
                n = min(n, 512);
            }
            int cell_kernel = 0;
            if (p_select_mode == 0) {
                cell_kernel = gx + grid.x * gy;
            }
            wx = lcsn_impl_wrap_add(wx, 1);
            if (wx == p_period.x) {            // not tiled (period 0): wx is already 0 when this holds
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
                do {
                    vec2 local = lcsn_impl_impulse_local(p_rec, p_seed, p_cell_size, p_period, p_support, p_cut, p_distribution, p_subdivisions, p_jitter, p_weights, p_poisson_lo, p_poisson_size, p_poisson_table, p_search_steps, p_keep, p_keep_layer, p_select_mode, p_select_type, p_select_layer, p_grid, p_kernels, p_kernel_table, p_rotation, p_scale, p_rot0, p_inv_scale0, p_lattice, p_affine, p_window_lo, p_window_span, rng, kx, ky);
                    float ddx = g.x - (float(dx) + local.x);
                    float ddy = g.y - (float(dy) + local.y);
                    bool in_reach = ddx * ddx + ddy * ddy < r2;
                    // Kernel choice by a density layer, the impulse's frame fixed (rotation and scale
                    // ranges 0): the layer (a whole spot evaluation per impulse) is read only where one of
                    // the two kernels reaches the point; elsewhere either choice adds exact zeros. Not for
                    // profile or image densities: there the test costs more than the read it saves (fig8
                    // baked: 0.87x to 0.9x; exact: 2.1x to 2.3x faster).
                    if (in_reach && p_select_mode == 2 && p_select_type == 4 && p_rotation.y == 0.0 && p_scale.y == 0.0) {
                        vec2 q0 = vec2((p_rot0.x * ddx + p_rot0.y * ddy) * p_inv_scale0, (p_rot0.x * ddy - p_rot0.y * ddx) * p_inv_scale0);
                        ivec2 kr0 = lcsn_impl_kernel_range(p_kernel_table, 0);
                        ivec2 kr1 = lcsn_impl_kernel_range(p_kernel_table, 1);
                        in_reach = lcsn_impl_kernel_reaches(kr0.x, kr0.y, p_cut, q0) || lcsn_impl_kernel_reaches(kr1.x, kr1.y, p_cut, q0);
                    }
                    // Specialised without density tests or density layers: no branch (the impulse's work
                    // is a few words, and past the support its Gaussians give exact zeros).
                    if (in_reach || (-1 >= 0 && 1 == 0 && -1 == 0 && -1 >= 0 && -1 != 2)) {
                        float weight;
                        int kernel;
                        vec2 rot;
                        float inv_scale;
                        lcsn_impl_impulse_0(p_rec, p_seed, p_cell_size, p_period, p_support, p_cut, p_distribution, p_subdivisions, p_jitter, p_weights, p_poisson_lo, p_poisson_size, p_poisson_table, p_search_steps, p_keep, p_keep_layer, p_select_mode, p_select_type, p_select_layer, p_grid, p_kernels, p_kernel_table, p_rotation, p_scale, p_rot0, p_inv_scale0, p_lattice, p_affine, p_window_lo, p_window_span, c, dcell, cell_kernel, rng, local, weight, kernel, rot, inv_scale);
                        if (weight != 0.0 || (-1 >= 0 && 1 == 0 && -1 == 0 && -1 >= 0 && -1 != 2)) {
                            vec2 q = vec2((rot.x * ddx + rot.y * ddy) * inv_scale, (rot.x * ddy - rot.y * ddx) * inv_scale);
                            vec3 ks = vec3(0.0, 0.0, 0.0);
                            // Compiled out where no output layer needs it (feature KERNEL_PER_IMPULSE):
                            // llvmpipe pays for code no lane runs.
                            if (hoisted == 0) {
                                if (p_kernels == 1) {
                                    kernel = 0;    // the only index a one-kernel bank has: compile-time when specialised
                                }
                                ivec2 kr = lcsn_impl_kernel_range(p_kernel_table, kernel);
                                ks = lcsn_impl_kernel(kr.x, kr.y, p_cut, q);
                            }
                            s.x = s.x + weight * ks.x;
                            s.y = s.y + weight * (rot.x * ks.y - rot.y * ks.z) * inv_scale;
                            s.z = s.z + weight * (rot.y * ks.y + rot.x * ks.z) * inv_scale;
                        }
                    }
                    rng = rng * uint(371291773) + uint(457671207);    // the impulse's 7 draws in one step
                    kx = kx + 1;
                    if (kx == p_subdivisions) {
                        kx = 0;
                        ky = ky + 1;
                    }
                    k = k + 1;
                } while (k < n);
            }
            ix = ix + 1;
        } while (ix < nx);
        wy = lcsn_impl_wrap_add(wy, 1);
        if (wy == p_period.y) {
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
        iy = iy + 1;
    } while (iy < ny);
    }
    s = lcsn_impl_spot_lattice_grad(p_rec, p_seed, p_cell_size, p_period, p_support, p_cut, p_distribution, p_subdivisions, p_jitter, p_weights, p_poisson_lo, p_poisson_size, p_poisson_table, p_search_steps, p_keep, p_keep_layer, p_select_mode, p_select_type, p_select_layer, p_grid, p_kernels, p_kernel_table, p_rotation, p_scale, p_rot0, p_inv_scale0, p_lattice, p_affine, p_window_lo, p_window_span, s);
    s.y = s.y / float(p_cell_size);
    s.z = s.z / float(p_cell_size);
    return s;
}

// Level 1: density layer `layer` at a texture point, mapped to [0, 1] by its density_map.
float lcsn_impl_dlayer_1(int layer, ivec2 pcell, vec2 poff) {
    int rec = lcsn_impl_layer_record(layer);
    vec4 kd = lcsn_fetch(rec + 0);     // (type, role, summed, ...)
    vec4 sd = lcsn_fetch(rec + 1);     // (seed hi, seed lo, mean, stddev)
    vec4 nm = lcsn_fetch(rec + 2);     // (wnorm, density_map.mid, density_map.amplitude, support)
    vec3 raw = vec3(0.0, 0.0, 0.0);
    if (int(kd.x) == 0) {
        raw = lcsn_impl_spot_0(rec, -1 != 1, pcell, poff);   // a density layer
    } else {
        raw = lcsn_impl_lrp(rec, pcell, poff);
    }
    float n = (raw.x - sd.z) / sd.w;
    float d = nm.y + nm.z * n;
    return min(max(d, 0.0), 1.0);
}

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
void lcsn_impl_impulse_1(int p_rec, uint p_seed, int p_cell_size, ivec2 p_period, float p_support, vec3 p_cut, int p_distribution, int p_subdivisions, float p_jitter, int p_weights, int p_poisson_lo, int p_poisson_size, int p_poisson_table, int p_search_steps, int p_keep, int p_keep_layer, int p_select_mode, int p_select_type, int p_select_layer, ivec2 p_grid, int p_kernels, int p_kernel_table, vec3 p_rotation, vec3 p_scale, vec2 p_rot0, float p_inv_scale0, ivec4 p_lattice, bool p_affine, vec2 p_window_lo, vec2 p_window_span, ivec2 cell, ivec4 dcell, int cell_kernel, uint s0, vec2 local,
                          out float weight, out int kernel, out vec2 rot, out float inv_scale) {
    weight = 1.0;                                          // constant
    if (p_weights != 3) {
        uint w_weight = lcsn_impl_rng_output(s0 * uint(-895109107) + uint(568162667));
        if (p_weights == 0) {
            weight = 2.0 * lcsn_u01(w_weight) - 1.0;      // signed uniform [-1, 1)
        }
        if (p_weights == 1) {
            weight = -1.0;                                 // signed binary: top bit
            if ((w_weight >> uint(31)) != uint(0)) {
                weight = 1.0;
            }
        }
        if (p_weights == 2) {
            weight = lcsn_u01(w_weight);                   // absolute uniform [0, 1)
        }
    }
    vec4 dl = vec4(1.0, 1.0, 1.0, 1.0);
    // Density layers: slot 0 keep test, 1 kernel choice, 2 rotation, 3 scale (-1 = none).
    ivec4 layers = ivec4(-1, -1, -1, -1);
    if (p_keep == 4) {
        layers.x = p_keep_layer;
    }
    if (p_select_mode == 2 && p_select_type == 4) {
        layers.y = p_select_layer;
    }
    if (p_rotation.y != 0.0 && p_rotation.z >= 0.0) {
        layers.z = int(p_rotation.z);
    }
    if (p_scale.y != 0.0 && p_scale.z >= 0.0) {
        layers.w = int(p_scale.z);
    }
    if (layers.x >= 0 || layers.y >= 0 || layers.z >= 0 || layers.w >= 0) {
        ivec2 pc;
        vec2 po;
        lcsn_impl_from_layer(cell, local, p_cell_size, pc, po);
        for (int j = 0; j < 4; ++j) {
            int layer = lcsn_impl_icomponent(layers, j);
            float v = -1.0;
            for (int i = 0; i < j; ++i) {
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
    if (p_keep != 0) {
        float d = dl.x;
        if (p_keep != 4) {
            d = lcsn_impl_density_local(p_keep, p_rec + 9, dcell.xy, local);
        }
        if (!(lcsn_u01(lcsn_impl_rng_output(s0 * uint(-2094846927) + uint(878960812))) < d)) {
            weight = 0.0;
        }
    }
    kernel = cell_kernel;                                  // select mode cell: per cell (lcsn_impl_cell_kernel)
    if (p_select_mode == 1) {
        kernel = int(lcsn_rand_index(lcsn_impl_rng_output(s0 * uint(-1319434843) + uint(-696510303)), uint(p_kernels)));
    }
    if (p_select_mode == 2) {
        float ds = dl.y;
        if (p_select_type != 4) {
            ds = lcsn_impl_density_local(p_select_type, p_rec + 12, dcell.zw, local);
        }
        kernel = 1;
        if (lcsn_u01(lcsn_impl_rng_output(s0 * uint(-1319434843) + uint(-696510303))) < ds) {
            kernel = 0;
        }
    }
    rot = p_rot0;                                          // constant rotation: (cos, sin) of the layer
    if (p_rotation.y != 0.0) {
        float tr = dl.z;
        if (p_rotation.z < 0.0) {
            tr = lcsn_u01(lcsn_impl_rng_output(s0 * uint(1226092713) + uint(-1185379366)));
        }
        float theta = p_rotation.x + p_rotation.y * tr;
        rot = vec2(cos(theta), sin(theta));
    }
    inv_scale = p_inv_scale0;                              // constant scale: 1 / scale of the layer
    if (p_scale.y != 0.0) {
        float ts = dl.w;
        if (p_scale.z < 0.0) {
            ts = lcsn_u01(lcsn_impl_rng_output(s0 * uint(371291773) + uint(457671207)));
        }
        inv_scale = 1.0 / (p_scale.x + p_scale.y * ts);
    }
}

// Raw value and gradient (per texture unit) of the spot layer at record `rec`.
// Cells y0..y1 x x0..x1 row by row, each cell's impulses in order (the reference's loops). Per
// impulse, only its position is drawn first; an impulse farther than the layer support (+ the
// margin) from the point contributes exact zeros in the reference (every Gaussian is past its
// cut), so it is skipped before its other words, its density fields, its rotation and its
// Gaussians are touched. Its stream still advances by 7 draws (one multiply-add).
vec3 lcsn_impl_spot_1(int rec, bool spec, ivec2 pcell, vec2 poff) {
    int p_rec; uint p_seed; int p_cell_size; ivec2 p_period; float p_support; vec3 p_cut; int p_distribution; int p_subdivisions; float p_jitter; int p_weights; int p_poisson_lo; int p_poisson_size; int p_poisson_table; int p_search_steps; int p_keep; int p_keep_layer; int p_select_mode; int p_select_type; int p_select_layer; ivec2 p_grid; int p_kernels; int p_kernel_table; vec3 p_rotation; vec3 p_scale; vec2 p_rot0; float p_inv_scale0; ivec4 p_lattice; bool p_affine; vec2 p_window_lo; vec2 p_window_span; lcsn_impl_load_spot(rec, spec, p_rec, p_seed, p_cell_size, p_period, p_support, p_cut, p_distribution, p_subdivisions, p_jitter, p_weights, p_poisson_lo, p_poisson_size, p_poisson_table, p_search_steps, p_keep, p_keep_layer, p_select_mode, p_select_type, p_select_layer, p_grid, p_kernels, p_kernel_table, p_rotation, p_scale, p_rot0, p_inv_scale0, p_lattice, p_affine, p_window_lo, p_window_span);
    ivec2 cell;
    vec2 g;
    lcsn_impl_spot_entry(p_rec, p_seed, p_cell_size, p_period, p_support, p_cut, p_distribution, p_subdivisions, p_jitter, p_weights, p_poisson_lo, p_poisson_size, p_poisson_table, p_search_steps, p_keep, p_keep_layer, p_select_mode, p_select_type, p_select_layer, p_grid, p_kernels, p_kernel_table, p_rotation, p_scale, p_rot0, p_inv_scale0, p_lattice, p_affine, p_window_lo, p_window_span, pcell, poff, cell, g);
    float r = p_support + 0.0001;
    float r2 = r * r;
    int hoisted = 0;          // Gaussians read once per point (0: per impulse)
    // Cells whose impulse window [lo, hi] comes within r of g (the whole cell: floor(g -+ r)).
    vec2 hi_gap = 1.0 - (p_window_lo + p_window_span);
    int x0 = int(floor((g.x - r) + hi_gap.x));
    int x1 = int(floor((g.x + r) - p_window_lo.x));
    int y0 = int(floor((g.y - r) + hi_gap.y));
    int y1 = int(floor((g.y + r) - p_window_lo.y));
    int nx = min(x1 - x0 + 1, 19);
    int ny = min(y1 - y0 + 1, 19);
    if (-1 >= 0) {
        // Specialised: always the asset's span, a compile-time trip count. Exact: an impulse of a
        // cell past x1 (y1) is farther than r from the point, so the disc test below skips it.
        nx = -1;      // <= LCSN_MAX_CELL_SPAN: both from the same asset
        ny = -1;
    }
    vec3 s = vec3(0.0, 0.0, 0.0);
    // The first visited cell's seeding cell (wrapped by the tile period) and place in the kernel
    // grid (select mode cell); both are then stepped along rows and columns, so the integer
    // divisions are per point, not per cell.
    ivec2 first = ivec2(lcsn_impl_wrap_add(cell.x, x0), lcsn_impl_wrap_add(cell.y, y0));
    ivec2 w0 = lcsn_impl_wrap_cell(first, p_period);
    ivec2 grid = max(p_grid, ivec2(1, 1));
    ivec2 k0 = ivec2(lcsn_impl_floor_mod(first.x, grid.x), lcsn_impl_floor_mod(first.y, grid.y));
    int wy = w0.y;
    int gy = k0.y;
    // The cells the keep test's and the kernel choice's density sources read (profile and image:
    // wrapped by their periods), stepped like the seeding cell.
    ivec4 dper = lcsn_impl_density_periods(p_rec, p_seed, p_cell_size, p_period, p_support, p_cut, p_distribution, p_subdivisions, p_jitter, p_weights, p_poisson_lo, p_poisson_size, p_poisson_table, p_search_steps, p_keep, p_keep_layer, p_select_mode, p_select_type, p_select_layer, p_grid, p_kernels, p_kernel_table, p_rotation, p_scale, p_rot0, p_inv_scale0, p_lattice, p_affine, p_window_lo, p_window_span);
    ivec4 dfirst = lcsn_impl_density_cells(first, dper);
    int dky = dfirst.y;
    int dsy = dfirst.w;
    int iy = 0;
    if (0 < ny && 0 < nx) {
    do {
        int dy = y0 + iy;
        int wx = w0.x;
        int gx = k0.x;
        int dkx = dfirst.x;
        int dsx = dfirst.z;
        int ix = 0;
        do {
            int dx = x0 + ix;
            ivec2 c = ivec2(lcsn_impl_wrap_add(cell.x, dx), lcsn_impl_wrap_add(cell.y, dy));
            ivec4 dcell = ivec4(dkx, dky, dsx, dsy);
            dkx = dkx + 1;
            if (dkx == dper.x) {
                dkx = 0;
            }
            dsx = dsx + 1;
            if (dsx == dper.z) {
                dsx = 0;
            }
            uint rng = lcsn_cell_seed(ivec2(wx, wy), p_seed);
            int n = lcsn_impl_impulse_count(p_rec, p_seed, p_cell_size, p_period, p_support, p_cut, p_distribution, p_subdivisions, p_jitter, p_weights, p_poisson_lo, p_poisson_size, p_poisson_table, p_search_steps, p_keep, p_keep_layer, p_select_mode, p_select_type, p_select_layer, p_grid, p_kernels, p_kernel_table, p_rotation, p_scale, p_rot0, p_inv_scale0, p_lattice, p_affine, p_window_lo, p_window_span, rng);
            if (-1 < 0) {
                // Clamped, except when specialised with a scanned Poisson table: there the count is at
                // most lo + table size, LCSN_MAX_IMPULSES's own value, and without the clamp the
                // compiler sees no constant bound to unroll the impulse loop to (with it, Mesa unrolled
                // the value-only Poisson 1 loop to its 12 iterations: about 4x slower on llvmpipe).
                n = min(n, 512);
            }
            int cell_kernel = 0;
            if (p_select_mode == 0) {
                cell_kernel = gx + grid.x * gy;
            }
            wx = lcsn_impl_wrap_add(wx, 1);
            if (wx == p_period.x) {            // not tiled (period 0): wx is already 0 when this holds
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
                do {
                    vec2 local = lcsn_impl_impulse_local(p_rec, p_seed, p_cell_size, p_period, p_support, p_cut, p_distribution, p_subdivisions, p_jitter, p_weights, p_poisson_lo, p_poisson_size, p_poisson_table, p_search_steps, p_keep, p_keep_layer, p_select_mode, p_select_type, p_select_layer, p_grid, p_kernels, p_kernel_table, p_rotation, p_scale, p_rot0, p_inv_scale0, p_lattice, p_affine, p_window_lo, p_window_span, rng, kx, ky);
                    float ddx = g.x - (float(dx) + local.x);
                    float ddy = g.y - (float(dy) + local.y);
                    bool in_reach = ddx * ddx + ddy * ddy < r2;
                    // Kernel choice by a density layer, the impulse's frame fixed (rotation and scale
                    // ranges 0): the layer (a whole spot evaluation per impulse) is read only where one of
                    // the two kernels reaches the point; elsewhere either choice adds exact zeros. Not for
                    // profile or image densities: there the test costs more than the read it saves (fig8
                    // baked: 0.87x to 0.9x; exact: 2.1x to 2.3x faster).
                    if (in_reach && p_select_mode == 2 && p_select_type == 4 && p_rotation.y == 0.0 && p_scale.y == 0.0) {
                        vec2 q0 = vec2((p_rot0.x * ddx + p_rot0.y * ddy) * p_inv_scale0, (p_rot0.x * ddy - p_rot0.y * ddx) * p_inv_scale0);
                        ivec2 kr0 = lcsn_impl_kernel_range(p_kernel_table, 0);
                        ivec2 kr1 = lcsn_impl_kernel_range(p_kernel_table, 1);
                        in_reach = lcsn_impl_kernel_reaches(kr0.x, kr0.y, p_cut, q0) || lcsn_impl_kernel_reaches(kr1.x, kr1.y, p_cut, q0);
                    }
                    // Specialised without density tests or density layers: no branch (the impulse's work
                    // is a few words, and past the support its Gaussians give exact zeros).
                    if (in_reach || (-1 >= 0 && 1 == 0 && -1 == 0 && -1 >= 0 && -1 != 2)) {
                        float weight;
                        int kernel;
                        vec2 rot;
                        float inv_scale;
                        lcsn_impl_impulse_1(p_rec, p_seed, p_cell_size, p_period, p_support, p_cut, p_distribution, p_subdivisions, p_jitter, p_weights, p_poisson_lo, p_poisson_size, p_poisson_table, p_search_steps, p_keep, p_keep_layer, p_select_mode, p_select_type, p_select_layer, p_grid, p_kernels, p_kernel_table, p_rotation, p_scale, p_rot0, p_inv_scale0, p_lattice, p_affine, p_window_lo, p_window_span, c, dcell, cell_kernel, rng, local, weight, kernel, rot, inv_scale);
                        if (weight != 0.0 || (-1 >= 0 && 1 == 0 && -1 == 0 && -1 >= 0 && -1 != 2)) {
                            vec2 q = vec2((rot.x * ddx + rot.y * ddy) * inv_scale, (rot.x * ddy - rot.y * ddx) * inv_scale);
                            vec3 ks = vec3(0.0, 0.0, 0.0);
                            // Compiled out where no output layer needs it (feature KERNEL_PER_IMPULSE):
                            // llvmpipe pays for code no lane runs.
                            if (hoisted == 0) {
                                if (p_kernels == 1) {
                                    kernel = 0;    // the only index a one-kernel bank has: compile-time when specialised
                                }
                                ivec2 kr = lcsn_impl_kernel_range(p_kernel_table, kernel);
                                ks = lcsn_impl_kernel(kr.x, kr.y, p_cut, q);
                            }
                            s.x = s.x + weight * ks.x;
                            s.y = s.y + weight * (rot.x * ks.y - rot.y * ks.z) * inv_scale;
                            s.z = s.z + weight * (rot.y * ks.y + rot.x * ks.z) * inv_scale;
                        }
                    }
                    rng = rng * uint(371291773) + uint(457671207);    // the impulse's 7 draws in one step
                    kx = kx + 1;
                    if (kx == p_subdivisions) {
                        kx = 0;
                        ky = ky + 1;
                    }
                    k = k + 1;
                } while (k < n);
            }
            ix = ix + 1;
        } while (ix < nx);
        wy = lcsn_impl_wrap_add(wy, 1);
        if (wy == p_period.y) {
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
        iy = iy + 1;
    } while (iy < ny);
    }
    s = lcsn_impl_spot_lattice_grad(p_rec, p_seed, p_cell_size, p_period, p_support, p_cut, p_distribution, p_subdivisions, p_jitter, p_weights, p_poisson_lo, p_poisson_size, p_poisson_table, p_search_steps, p_keep, p_keep_layer, p_select_mode, p_select_type, p_select_layer, p_grid, p_kernels, p_kernel_table, p_rotation, p_scale, p_rot0, p_inv_scale0, p_lattice, p_affine, p_window_lo, p_window_span, s);
    s.y = s.y / float(p_cell_size);
    s.z = s.z / float(p_cell_size);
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
void lcsn_impl_footprint(vec2 dpdx, vec2 dpdy, out vec3 fs, out vec3 fl) {
    fs = vec3(0.0, 0.0, 0.0);
    fl = vec3(0.0, 0.0, 0.0);
    ivec4 b = floatBitsToInt(vec4(dpdx.x, dpdx.y, dpdy.x, dpdy.y));
    // 2139095040 = 0x7f800000, the exponent bits of inf and NaN (decimal: Godot 3 reads no hex literal).
    bool ok = (b.x & 2139095040) != 2139095040 && (b.y & 2139095040) != 2139095040;
    ok = ok && (b.z & 2139095040) != 2139095040 && (b.w & 2139095040) != 2139095040;
    float s2 = float(0.5) * float(0.5);
    float xx = s2 * (dpdx.x * dpdx.x + dpdy.x * dpdy.x);
    float xy = s2 * (dpdx.x * dpdx.y + dpdy.x * dpdy.y);
    float yy = s2 * (dpdx.y * dpdx.y + dpdy.y * dpdy.y);
    float cr = s2 * (dpdx.x * dpdy.y - dpdx.y * dpdy.x);   // det = cr^2, without cancellation
    float hd = 0.5 * (xx - yy);
    float lmax = 0.5 * (xx + yy) + sqrt(hd * hd + xy * xy);
    if (ok && lmax > 0.0) {
        float lmin = cr * cr / lmax;
        float lfloor = lmax / (float(16.0) * float(16.0));
        if (lmin < lfloor) {           // widen the minor axis: add (lfloor - lmin) I
            float d = lfloor - lmin;
            xx = xx + d;
            yy = yy + d;
            lmax = lmax + d;
            lmin = lfloor;
        }
        fs = vec3(xx, xy, yy);
        fl = vec3(lmax, lmin, lmax * lmin);
    }
}

// The footprint (fs, fl as lcsn_impl_footprint's) of a spot layer whose affine lattice is
// m = (m00, m01, m10, m11): M Sigma_f M^T, i.e. the layer's footprint in cells times cell_size^2,
// so that its users divide by cell_size^2 as for square lattices (evaluate.cpp lattice_footprint).
// The identity lattice, or the zero footprint, returns the input unchanged.
void lcsn_impl_lattice_footprint(vec4 m, vec3 fs, vec3 fl, out vec3 lfs, out vec3 lfl) {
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
        lfs = vec3(xx, xy, yy);
        lfl = vec3(lmax, lmin, det);
    }
}

// Fade of the mean switch from the bound rho on (filtered std) / (unfiltered std): 1 at or above
// LCSN_FILTER_FADE_START, 0 at or below LCSN_FILTER_FADE_END, smoothstep between.
float lcsn_impl_filter_fade(float rho) {
    float hi = float(0.125);
    float lo = float(0.0625);
    float t = lcsn_impl_smoothstep01((rho - lo) / (hi - lo));
    if (rho >= hi) {
        t = 1.0;
    }
    if (rho <= lo) {
        t = 0.0;
    }
    return t;
}

// The bound rho of a spot layer: fa = its LCSN_REC_SPOT_FILTER vec4 (campbell, field, field_freq2,
// floor); det_c, lmin_c: the footprint's determinant and minor eigenvalue in layer cells^4, cells^2.
float lcsn_impl_spot_ratio(vec4 fa, float det_c, float lmin_c) {
    float r2 = 1.0;
    if (det_c > 0.0) {
        r2 = min(1.0, fa.x / sqrt(det_c));
    }
    if (fa.y > 0.0) {
        float att = 1.0;
        if (fa.z > 0.0) {
            att = exp(-19.7392088021787172 * lmin_c * fa.z);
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
vec3 lcsn_impl_gaussian_filtered(vec4 ga, vec2 pc, vec2 q, vec4 sq, vec3 cut) {
    vec3 s = vec3(0.0, 0.0, 0.0);
    float ex = q.x - ga.y;
    float ey = q.y - ga.z;
    float px = ga.w * ex + pc.x * ey;               // P e
    float py = pc.x * ex + pc.y * ey;
    float ax = sq.z * ex - sq.y * ey;               // adj(Sigma_q) e
    float ay = sq.x * ey - sq.y * ex;
    float det_p = max(ga.w * pc.y - pc.x * pc.x, 0.0);
    float r = inversesqrt(1.0 + ga.w * sq.x + 2.0 * pc.x * sq.y + pc.y * sq.z + det_p * sq.w);
    float inv = r * r;
    float vx = (px + det_p * ax) * inv;
    float vy = (py + det_p * ay) * inv;
    float m = ex * vx + ey * vy;
    vec2 t = lcsn_impl_taper(ga.x * r, m, cut);
    s = vec3(t.x, t.y * vx, t.y * vy);
    return s;
}

// The footprint Sigma_q = a0 a0^T + a1 a1^T in kernel coordinates as (sxx, sxy, syy, det Sigma_q):
// the columns a0, a1 are those of the factor F (f00, f10; 0, f11) turned by rot and scaled by
// inv_scale (the impulse's frame, as q). det = (a0 x a1)^2: no cancellation.
vec4 lcsn_impl_footprint_in_kernel(vec2 rot, float inv_scale, float f00, float f10, float f11) {
    vec2 a0 = vec2((rot.x * f00 + rot.y * f10) * inv_scale, (rot.x * f10 - rot.y * f00) * inv_scale);
    vec2 a1 = vec2((rot.y * f11) * inv_scale, (rot.x * f11) * inv_scale);
    float cr = a0.x * a1.y - a0.y * a1.x;
    return vec4(a0.x * a0.x + a1.x * a1.x, a0.x * a0.y + a1.x * a1.y, a0.y * a0.y + a1.y * a1.y, cr * cr);
}

// Filtered kernel value and gradient at q (kernel coordinates): each Gaussian convolved with the
// footprint sq (lcsn_impl_footprint_in_kernel; lcsn_impl_gaussian_filtered), one
// Gaussian per iteration as in lcsn_impl_kernel.
vec3 lcsn_impl_kernel_filtered(int block, int count, vec3 cut, vec2 q, vec4 sq) {
    vec3 s = vec3(0.0, 0.0, 0.0);
    int n = min(count, 64);
    int pair = block;                  // Gaussian i in the LCSN_GAUSS_SIZE vec4 at pair, slot i & 1
    for (int i = 0; i < n; ++i) {
        int odd = i & 1;
        vec2 pc;
        vec4 ga = lcsn_impl_gaussian(pair, odd, pc);
        s = s + lcsn_impl_gaussian_filtered(ga, pc, q, sq, cut);
        pair = pair + odd * 3;
    }
    return s;
}

// Raw filtered value and gradient (per texture unit) of the spot layer at record `rec` (no fade):
// the cells of the support widened by the footprint (per axis the smaller of the two bounds of
// docs/model.md 12.2), each impulse's kernel convolved with the footprint (capped at
// LCSN_FILTER_MAX_REACH cells). fs, fl: lcsn_impl_footprint's output. Density layers read by the
// impulses are evaluated unfiltered at the impulse (12.4), as by the reference.
vec3 lcsn_impl_spot_filtered(int rec, bool spec, ivec2 pcell, vec2 poff, vec3 fs, vec3 fl) {
    int p_rec; uint p_seed; int p_cell_size; ivec2 p_period; float p_support; vec3 p_cut; int p_distribution; int p_subdivisions; float p_jitter; int p_weights; int p_poisson_lo; int p_poisson_size; int p_poisson_table; int p_search_steps; int p_keep; int p_keep_layer; int p_select_mode; int p_select_type; int p_select_layer; ivec2 p_grid; int p_kernels; int p_kernel_table; vec3 p_rotation; vec3 p_scale; vec2 p_rot0; float p_inv_scale0; ivec4 p_lattice; bool p_affine; vec2 p_window_lo; vec2 p_window_span; lcsn_impl_load_spot(rec, spec, p_rec, p_seed, p_cell_size, p_period, p_support, p_cut, p_distribution, p_subdivisions, p_jitter, p_weights, p_poisson_lo, p_poisson_size, p_poisson_table, p_search_steps, p_keep, p_keep_layer, p_select_mode, p_select_type, p_select_layer, p_grid, p_kernels, p_kernel_table, p_rotation, p_scale, p_rot0, p_inv_scale0, p_lattice, p_affine, p_window_lo, p_window_span);
    vec4 fb = lcsn_fetch(rec + 17);   // (support_center, support_sigma, 0, 0)
    ivec2 cell;
    vec2 g;
    lcsn_impl_spot_entry(p_rec, p_seed, p_cell_size, p_period, p_support, p_cut, p_distribution, p_subdivisions, p_jitter, p_weights, p_poisson_lo, p_poisson_size, p_poisson_table, p_search_steps, p_keep, p_keep_layer, p_select_mode, p_select_type, p_select_layer, p_grid, p_kernels, p_kernel_table, p_rotation, p_scale, p_rot0, p_inv_scale0, p_lattice, p_affine, p_window_lo, p_window_span, pcell, poff, cell, g);   // fs, fl: already mapped by an affine lattice
    float k2 = float(p_cell_size) * float(p_cell_size);
    float reach_max = float(8.0);
    float reach2 = p_cut.x * fl.x / k2;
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
    float ss2 = fb.y * fb.y;
    float rx = min(p_support + sqrt(p_cut.x * xx), fb.x + sqrt(p_cut.x * (ss2 + xx))) + 0.0001;
    float ry = min(p_support + sqrt(p_cut.x * yy), fb.x + sqrt(p_cut.x * (ss2 + yy))) + 0.0001;
    // An impulse farther than rf contributes exact zeros: each of its filtered Gaussians (centre s R c,
    // covariance s^2 R Sigma R^T + Sigma_f) is past its cut beyond |c| s + sqrt(m_max (sigma_max^2 s^2 +
    // lambda_max(Sigma_f))), the cells' bound above taken isotropically, and beyond the unfiltered
    // support + sqrt(m_max lambda_max(Sigma_f)). The first is the tighter where the footprint is small
    // against the kernel (at 0.1 cell it admits about 1.4x fewer impulses than the second alone).
    float rf = min(p_support + sqrt(p_cut.x * lmax), fb.x + sqrt(p_cut.x * (ss2 + lmax))) + 0.0001;
    float rf2 = rf * rf;
    vec2 hi_gap = 1.0 - (p_window_lo + p_window_span);    // the impulse window, as lcsn_impl_spot
    int x0 = int(floor((g.x - rx) + hi_gap.x));
    int x1 = int(floor((g.x + rx) - p_window_lo.x));
    int y0 = int(floor((g.y - ry) + hi_gap.y));
    int y1 = int(floor((g.y + ry) - p_window_lo.y));
    int nx = min(x1 - x0 + 1, 34);
    int ny = min(y1 - y0 + 1, 34);
    vec3 s = vec3(0.0, 0.0, 0.0);
    // The cell walk of lcsn_impl_spot_0 / _1 (seeding cell and kernel-grid place stepped along rows and
    // columns): the same loop shape, which llvmpipe is known to execute correctly (docs/shaderlib.md 7).
    ivec2 first = ivec2(lcsn_impl_wrap_add(cell.x, x0), lcsn_impl_wrap_add(cell.y, y0));
    ivec2 w0 = lcsn_impl_wrap_cell(first, p_period);
    ivec2 grid = max(p_grid, ivec2(1, 1));
    ivec2 k0 = ivec2(lcsn_impl_floor_mod(first.x, grid.x), lcsn_impl_floor_mod(first.y, grid.y));
    int wy = w0.y;
    int gy = k0.y;
    // The cells the keep test's and the kernel choice's density sources read (profile and image:
    // wrapped by their periods), stepped like the seeding cell.
    ivec4 dper = lcsn_impl_density_periods(p_rec, p_seed, p_cell_size, p_period, p_support, p_cut, p_distribution, p_subdivisions, p_jitter, p_weights, p_poisson_lo, p_poisson_size, p_poisson_table, p_search_steps, p_keep, p_keep_layer, p_select_mode, p_select_type, p_select_layer, p_grid, p_kernels, p_kernel_table, p_rotation, p_scale, p_rot0, p_inv_scale0, p_lattice, p_affine, p_window_lo, p_window_span);
    ivec4 dfirst = lcsn_impl_density_cells(first, dper);
    int dky = dfirst.y;
    int dsy = dfirst.w;
    int iy = 0;
    if (0 < ny && 0 < nx) {
    do {
        int dy = y0 + iy;
        int wx = w0.x;
        int gx = k0.x;
        int dkx = dfirst.x;
        int dsx = dfirst.z;
        int ix = 0;
        do {
            int dx = x0 + ix;
            ivec2 c = ivec2(lcsn_impl_wrap_add(cell.x, dx), lcsn_impl_wrap_add(cell.y, dy));
            ivec4 dcell = ivec4(dkx, dky, dsx, dsy);
            dkx = dkx + 1;
            if (dkx == dper.x) {
                dkx = 0;
            }
            dsx = dsx + 1;
            if (dsx == dper.z) {
                dsx = 0;
            }
            uint rng = lcsn_cell_seed(ivec2(wx, wy), p_seed);
            int n = min(lcsn_impl_impulse_count(p_rec, p_seed, p_cell_size, p_period, p_support, p_cut, p_distribution, p_subdivisions, p_jitter, p_weights, p_poisson_lo, p_poisson_size, p_poisson_table, p_search_steps, p_keep, p_keep_layer, p_select_mode, p_select_type, p_select_layer, p_grid, p_kernels, p_kernel_table, p_rotation, p_scale, p_rot0, p_inv_scale0, p_lattice, p_affine, p_window_lo, p_window_span, rng), 512);
            int cell_kernel = 0;
            if (p_select_mode == 0) {
                cell_kernel = gx + grid.x * gy;
            }
            wx = lcsn_impl_wrap_add(wx, 1);
            if (wx == p_period.x) {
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
                do {
                    vec2 local = lcsn_impl_impulse_local(p_rec, p_seed, p_cell_size, p_period, p_support, p_cut, p_distribution, p_subdivisions, p_jitter, p_weights, p_poisson_lo, p_poisson_size, p_poisson_table, p_search_steps, p_keep, p_keep_layer, p_select_mode, p_select_type, p_select_layer, p_grid, p_kernels, p_kernel_table, p_rotation, p_scale, p_rot0, p_inv_scale0, p_lattice, p_affine, p_window_lo, p_window_span, rng, kx, ky);
                    float ddx = g.x - (float(dx) + local.x);
                    float ddy = g.y - (float(dy) + local.y);
                    if (ddx * ddx + ddy * ddy < rf2) {
                        float weight;
                        int kernel;
                        vec2 rot;
                        float inv_scale;
                        lcsn_impl_impulse_1(p_rec, p_seed, p_cell_size, p_period, p_support, p_cut, p_distribution, p_subdivisions, p_jitter, p_weights, p_poisson_lo, p_poisson_size, p_poisson_table, p_search_steps, p_keep, p_keep_layer, p_select_mode, p_select_type, p_select_layer, p_grid, p_kernels, p_kernel_table, p_rotation, p_scale, p_rot0, p_inv_scale0, p_lattice, p_affine, p_window_lo, p_window_span, c, dcell, cell_kernel, rng, local, weight, kernel, rot, inv_scale);
                        if (weight != 0.0) {
                            vec2 q = vec2((rot.x * ddx + rot.y * ddy) * inv_scale, (rot.x * ddy - rot.y * ddx) * inv_scale);
                            vec3 ks = vec3(0.0, 0.0, 0.0);
                            // Compiled out where no layer needs it (feature FILTER_PER_IMPULSE): llvmpipe pays
                            // for code no lane runs, and counts the loop in it against its iteration limit.
                            if (hoisted == 0) {
                                ivec2 kr = lcsn_impl_kernel_range(p_kernel_table, kernel);
                                ks = lcsn_impl_kernel_filtered(kr.x, kr.y, p_cut, q, lcsn_impl_footprint_in_kernel(rot, inv_scale, f00, f10, f11));
                            }
                            s.x = s.x + weight * ks.x;
                            s.y = s.y + weight * (rot.x * ks.y - rot.y * ks.z) * inv_scale;
                            s.z = s.z + weight * (rot.y * ks.y + rot.x * ks.z) * inv_scale;
                        }
                    }
                    rng = rng * uint(371291773) + uint(457671207);    // the impulse's 7 draws in one step
                    kx = kx + 1;
                    if (kx == p_subdivisions) {
                        kx = 0;
                        ky = ky + 1;
                    }
                    k = k + 1;
                } while (k < n);
            }
            ix = ix + 1;
        } while (ix < nx);
        wy = lcsn_impl_wrap_add(wy, 1);
        if (wy == p_period.y) {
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
        iy = iy + 1;
    } while (iy < ny);
    }
    s = lcsn_impl_spot_lattice_grad(p_rec, p_seed, p_cell_size, p_period, p_support, p_cut, p_distribution, p_subdivisions, p_jitter, p_weights, p_poisson_lo, p_poisson_size, p_poisson_table, p_search_steps, p_keep, p_keep_layer, p_select_mode, p_select_type, p_select_layer, p_grid, p_kernels, p_kernel_table, p_rotation, p_scale, p_rot0, p_inv_scale0, p_lattice, p_affine, p_window_lo, p_window_span, s);
    s.y = s.y / float(p_cell_size);
    s.z = s.z / float(p_cell_size);
    return s;
}

// LRP window along one axis with its first and second derivatives (for the filtered layer).
float lcsn_impl_lrp_window2(float t, out float dw, out float d2w) {
    float a = min(abs(t), 1.0);
    float phi = a * a * (3.0 - 2.0 * a);
    float dphi = 6.0 * a * (1.0 - a);
    float d2phi = 0.0;
    if (a < 1.0) {
        d2phi = 6.0 - 12.0 * a;
    }
    float c = cos(1.57079632679489661923 * phi);
    float sn = sin(1.57079632679489661923 * phi);
    float sgn = 1.0;
    if (t < 0.0) {
        sgn = -1.0;
    }
    dw = -sn * 1.57079632679489661923 * dphi * sgn;
    d2w = -c * (1.57079632679489661923 * dphi) * (1.57079632679489661923 * dphi) - sn * 1.57079632679489661923 * d2phi;
    return c;
}

// Filtered value and gradient of the LRP layer at record `rec`, each stratum faded to 0 (its mean)
// by its bound: each windowed cosine W A cos(theta) becomes, to first order in the window's
// variation over the footprint, a A [W cos(theta) - (grad W . v) sin(theta)] with
// a = exp(-2 pi^2 f^T Sigma_f f), v = 2 pi Sigma_f f (docs/model.md 12.3).
vec3 lcsn_impl_lrp_filtered(int rec, ivec2 pcell, vec2 poff, vec3 fs, vec3 fl) {
    vec3 s = vec3(0.0, 0.0, 0.0);
    vec4 kind = lcsn_fetch(rec + 0);   // (type, role, summed, strata)
    vec4 sd = lcsn_fetch(rec + 1);
    uint seed = lcsn_reseed(lcsn_impl_word(sd.x, sd.y), 0);
    int nstrata = min(int(kind.w), 16);
    if (0 < nstrata) {
        int si = 0;
        do {
            uint stratum_seed = seed ^ (uint(si) * uint(-1640531527));
            int srec = rec + 2 * si;
            vec4 st = lcsn_fetch(srec + 3);         // (cell_size, period.x, period.y, cosines)
            vec4 sf = lcsn_fetch(srec + 4);  // (frequency offset, count, min_freq2, 0)
            int cell_size = int(st.x);
            float k = float(cell_size);
            float fmin = max(sqrt(sf.z) - 1.0 / k, 0.0);
            float t = lcsn_impl_filter_fade(exp(-19.7392088021787172 * fl.y * fmin * fmin));
            if (t != 0.0) {
                ivec2 period = ivec2(int(st.y), int(st.z));
                int cosines = min(int(st.w), 64);
                int freqs = int(sf.x);
                uint nf = uint(int(sf.y));
                ivec2 cell;
                vec2 g;
                lcsn_impl_to_layer(pcell, poff, cell_size, cell, g);
                int bx = 0;
                int by = 0;
                if (g.x < 0.5) {
                    bx = -1;
                }
                if (g.y < 0.5) {
                    by = -1;
                }
                for (int ci = 0; ci < 4; ++ci) {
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
                        ivec2 wc = lcsn_impl_wrap_cell(ivec2(lcsn_impl_wrap_add(cell.x, dx), lcsn_impl_wrap_add(cell.y, dy)), period);
                        uint rng = lcsn_cell_seed(wc, stratum_seed);
                        float ox = tx * k;
                        float oy = ty * k;
                        if (0 < cosines) {
                            int j = 0;
                            do {
                                vec4 fr = lcsn_fetch(freqs + int(lcsn_rand_index(lcsn_rng_next(rng), nf)));
                                float phase = 6.28318530717958647692 * lcsn_u01(lcsn_rng_next(rng));
                                float vx = 6.28318530717958647692 * (fs.x * fr.x + fs.y * fr.y);
                                float vy = 6.28318530717958647692 * (fs.y * fr.x + fs.z * fr.y);
                                float fq = (fr.x * vx + fr.y * vy) / 6.28318530717958647692;   // f^T Sigma_f f
                                float b = fr.z * t * exp(-19.7392088021787172 * fq);
                                float arg = 6.28318530717958647692 * (fr.x * ox + fr.y * oy) + phase;
                                float c = cos(arg);
                                float sn = sin(arg);
                                float gv = gwx * vx + gwy * vy;                     // grad W . v
                                float kx = 6.28318530717958647692 * fr.x;
                                float ky = 6.28318530717958647692 * fr.y;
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

// ==== Public API: evaluation =================================================================

// lcsn_supported -- whether the loaded data fits this build: layout version LCSN_LAYOUT_VERSION,
// every feature it uses compiled in (LCSN_ENABLE_LRP, LCSN_ENABLE_DENSITY_LAYERS,
// LCSN_ENABLE_DENSITY_MAPS) and every loop bound it needs (header NEEDS, NEEDS2) within this
// build's LCSN_MAX_* (smaller bounds would truncate silently).
//   returns  true when lcsn_eval computes the texture exactly; show a debug colour otherwise
//   cost     three fetches
bool lcsn_supported() {
    vec4 h = lcsn_fetch(0);     // (version, layer count, size, feature bits)
    vec4 nd = lcsn_fetch(3);   // (impulses per cell, Gaussians per kernel, cells per axis, shapes)
    vec4 nd2 = lcsn_fetch(4); // (cosines per cell, strata, frequencies, Poisson table size)
    int features = int(h.w);
    bool ok = int(h.x) == 3;
    if (1 == 0 && ((features / 1) % 2) == 1) {
        ok = false;
    }
    if (1 == 0 && ((features / 2) % 2) == 1) {
        ok = false;
    }
    if (int(h.y) > 16 || int(nd.x) > 512 || int(nd.y) > 64) {
        ok = false;
    }
    if (1 == 0 && ((features / 4) % 2) == 1) {
        ok = false;
    }
    if (1 == 0 && 0 != 0 && ((features / 16) % 2) == 1) {
        ok = false;
    }
    if (1 == 0 && 0 != 0 && ((features / 8) % 2) == 1) {
        ok = false;
    }
    if (int(nd.z) > 19 || int(nd.w) > 32) {
        ok = false;
    }
    if (int(nd2.x) > 64 || int(nd2.y) > 16) {
        ok = false;
    }
    return ok;
}

// lcsn_layer_count -- number of layers of the loaded texture (1..16).
int lcsn_layer_count() {
    int n = int(lcsn_fetch(0).y);
    if (-1 >= 0) {       // the specialisation seam (see lcsn_impl_load_spot)
        n = -1;
    }
    return n;
}

// lcsn_layer_raw -- raw (un-normalised) value and gradient of one layer, for debugging views.
//   layer    0 .. lcsn_layer_count() - 1 (output or density role)
//   cell     integer part of the point, texture units; offset  fractional part, [0, 1)
//   returns  vec3(value, d/dx, d/dy), gradient per texture unit
//   cost     that layer's share of lcsn_eval
vec3 lcsn_layer_raw(int layer, ivec2 cell, vec2 offset) {
    int rec = lcsn_impl_layer_record(layer);
    if (int(lcsn_fetch(rec + 0).x) == 0) {
        return lcsn_impl_spot_1(rec, lcsn_impl_spec_covers(rec), cell, offset);
    }
    return lcsn_impl_lrp(rec, cell, offset);
}

// lcsn_density_layer -- the density field d in [0, 1] of a density-role layer at a point (the
// value impulses are tested against, Eq. 5).
//   layer    index of a density-role layer; cell, offset  the point as in lcsn_eval
//   returns  clamp(mid + amplitude * (raw - mean) / stddev, 0, 1); 1 when density layers are compiled out
//   cost     one spot or LRP layer evaluation
float lcsn_density_layer(int layer, ivec2 cell, vec2 offset) {
    return lcsn_impl_dlayer_1(layer, cell, offset);
}

// Layer i's share of lcsn_eval: adds its weighted, centred value and gradient to n and grad.
void lcsn_impl_eval_layer(int i, ivec2 cell, vec2 offset, inout float n, inout vec2 grad) {
    int rec = lcsn_impl_layer_record(i);
    vec4 kd = lcsn_fetch(rec + 0);     // (type, role, summed, ...)
    if (int(kd.z) != 0) {          // summed: an output layer with weight > 0
        vec4 sd = lcsn_fetch(rec + 1);     // (seed hi, seed lo, mean, stddev)
        float w = lcsn_fetch(rec + 2).x;   // weight / stddev (Eq. 4 energy normalisation)
        vec3 raw = vec3(0.0, 0.0, 0.0);
        if (int(kd.x) == 0) {
            raw = lcsn_impl_spot_1(rec, true, cell, offset);      // an output layer
        } else {
            raw = lcsn_impl_lrp(rec, cell, offset);
        }
        n = n + w * (raw.x - sd.z);
        grad = grad + vec2(w * raw.y, w * raw.z);
    }
}

// lcsn_eval -- the texture's output value and gradient at a point given as integer cell + offset.
//   cell     integer part of the point, texture units; any int32 (cells wrap at 2^32): pass the
//            integer part of a large-world coordinate here and results keep full precision
//   offset   fractional part, [0, 1) per axis
//   returns  vec3(value, d value/dx, d value/dy), gradient per texture unit. value = mid +
//            amplitude * n with n of zero mean and unit variance (+-3 sigma spans [0, 1] by
//            default); clamped to [0, 1] (gradient 0 where clamped) when the asset asks for it
//   cost     per output spot layer: (cells visited, ~(2 support + 1)^2) x (impulses per cell) x
//            (7 PRNG draws + Gaussians per kernel, one exp each inside the support); density
//            layers add one layer evaluation per impulse; LRP: 4 cells x cosines x strata
vec3 lcsn_eval(ivec2 cell, vec2 offset) {
    vec4 outp = lcsn_fetch(1);   // (mid, scale, clamp, summed layers)
    int nlayers = lcsn_layer_count();
    float n = 0.0;
    vec2 grad = vec2(0.0, 0.0);
    // Two loop forms over the same layers in the same order: specialised, the count is a compile-time
    // constant and the top-tested loop is unrolled away, so each layer's record reads fold into
    // constants (a bottom-tested loop is not unrolled); generic, tested at the bottom, as llvmpipe
    // runs a top-tested loop's body (here a whole layer) once more with every lane masked off.
    if (-1 >= 0) {
        for (int i = 0; i < min(nlayers, 16); ++i) {
            lcsn_impl_eval_layer(i, cell, offset, n, grad);
        }
    } else if (0 < nlayers) {
        int layers = min(nlayers, 16);
        int i = 0;
        do {
            lcsn_impl_eval_layer(i, cell, offset, n, grad);
            i = i + 1;
        } while (i < layers);
    }
    float value = outp.x + outp.y * n;
    grad = vec2(outp.y * grad.x, outp.y * grad.y);
    if (outp.z != 0.0) {
        if (value <= 0.0 || value >= 1.0) {
            grad = vec2(0.0, 0.0);
        }
        value = min(max(value, 0.0), 1.0);
    }
    return vec3(value, grad.x, grad.y);
}

// lcsn_eval_uv -- lcsn_eval at a float point p (texture units), split into floor(p) + fract(p).
//   p        texture units; precision degrades with |p| (float32: 0.06 units at 10^6), so for
//            large worlds call lcsn_eval with the integer part kept separately
//   returns  as lcsn_eval
vec3 lcsn_eval_uv(vec2 p) {
    vec2 f = floor(p);
    return lcsn_eval(ivec2(int(f.x), int(f.y)), p - f);
}

// lcsn_eval_value -- the texture's output value alone at a point: lcsn_eval(cell, offset).x, bit for
// bit. Call it where no gradient is needed (a colour, a mask): the gradient sums become dead code
// that the shader compiler removes after inlining (no second evaluator to keep in step).
//   cell, offset  the point, as in lcsn_eval
//   returns  the value of lcsn_eval (clamped as it is)
//   cost     lcsn_eval less the two gradient sums per Gaussian and their per-impulse rotation
//            (llvmpipe, specialised, same work as gn-perf: 1.1x (Poisson 1) to 1.2x (jittered 4)
//            lcsn_eval's speed; see docs/benchmarks.md, "Shader speed")
float lcsn_eval_value(ivec2 cell, vec2 offset) {
    return lcsn_eval(cell, offset).x;
}

// lcsn_eval_value_uv -- lcsn_eval_value at a float point p (texture units), as lcsn_eval_uv.
//   p        texture units (precision as lcsn_eval_uv)
//   returns  lcsn_eval_uv(p).x, bit for bit
//   cost     as lcsn_eval_value
float lcsn_eval_value_uv(vec2 p) {
    return lcsn_eval_uv(p).x;
}

// Layer i's share of lcsn_eval_filtered (footprint fs, fl): adds its weighted, centred value and
// gradient to n and grad.
void lcsn_impl_eval_layer_filtered(int i, ivec2 cell, vec2 offset, vec3 fs, vec3 fl, inout float n, inout vec2 grad) {
    int rec = lcsn_impl_layer_record(i);
    vec4 kd = lcsn_fetch(rec + 0);     // (type, role, summed, cell_size or strata)
    if (int(kd.z) != 0) {
        vec4 sd = lcsn_fetch(rec + 1);     // (seed hi, seed lo, mean, stddev)
        float w = lcsn_fetch(rec + 2).x;   // weight / stddev
        vec3 raw = vec3(sd.z, 0.0, 0.0);
        if (int(kd.x) == 0) {
            float k2 = kd.w * kd.w;
            vec3 lfs;
            vec3 lfl;
            lcsn_impl_lattice_footprint(lcsn_fetch(rec + 15), fs, fl, lfs, lfl);
            float t = lcsn_impl_filter_fade(lcsn_impl_spot_ratio(lcsn_fetch(rec + 16), lfl.z / (k2 * k2), lfl.y / k2));
            if (t != 0.0) {        // t == 0: the mean switch, nothing evaluated
                vec3 fv = lcsn_impl_spot_filtered(rec, true, cell, offset, lfs, lfl);   // an output layer
                raw = vec3(sd.z + t * (fv.x - sd.z), t * fv.y, t * fv.z);
            }
        } else {
            raw = lcsn_impl_lrp_filtered(rec, cell, offset, fs, fl);
        }
        n = n + w * (raw.x - sd.z);
        grad = grad + vec2(w * raw.y, w * raw.z);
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
//   returns  vec3(value, d/dx, d/dy) as lcsn_eval: the filtered value and the gradient of the
//            filtered noise for this footprint; NaN or infinite derivatives give the documented
//            fallback, the unfiltered value (computed as the zero footprint), never NaN
//   cost     footprints under a cell: about lcsn_eval plus a square root and a division per
//            Gaussian; per spot layer the cells visited grow with the footprint (up to
//            (2 (support + 8) + 1)^2) until the mean switch makes the layer one bound; LRP: as
//            lcsn_eval, strata past the switch skipped
vec3 lcsn_eval_filtered(ivec2 cell, vec2 offset, vec2 dpdx, vec2 dpdy) {
    vec3 fs;
    vec3 fl;
    lcsn_impl_footprint(dpdx, dpdy, fs, fl);
    vec4 outp = lcsn_fetch(1);   // (mid, scale, clamp, summed layers)
    int nlayers = lcsn_layer_count();
    float n = 0.0;
    vec2 grad = vec2(0.0, 0.0);
    // Two loop forms over the same layers in the same order: specialised, the count is a compile-time
    // constant and the top-tested loop is unrolled away, so each layer's record reads fold into
    // constants (a bottom-tested loop is not unrolled); generic, tested at the bottom, as llvmpipe
    // runs a top-tested loop's body (here a whole layer) once more with every lane masked off.
    if (-1 >= 0) {
        for (int i = 0; i < min(nlayers, 16); ++i) {
            lcsn_impl_eval_layer_filtered(i, cell, offset, fs, fl, n, grad);
        }
    } else if (0 < nlayers) {
        int layers = min(nlayers, 16);
        int i = 0;
        do {
            lcsn_impl_eval_layer_filtered(i, cell, offset, fs, fl, n, grad);
            i = i + 1;
        } while (i < layers);
    }
    float value = outp.x + outp.y * n;
    grad = vec2(outp.y * grad.x, outp.y * grad.y);
    if (outp.z != 0.0) {
        if (value <= 0.0 || value >= 1.0) {
            grad = vec2(0.0, 0.0);
        }
        value = min(max(value, 0.0), 1.0);
    }
    return vec3(value, grad.x, grad.y);
}

// lcsn_eval_uv_filtered -- lcsn_eval_filtered at a float point p (texture units), split into
// floor(p) + fract(p); in a fragment shader: lcsn_eval_uv_filtered(p, dFdx(p), dFdy(p)).
//   p           texture units (precision as lcsn_eval_uv); dpdx, dpdy  as lcsn_eval_filtered
//   returns     as lcsn_eval_filtered
//   cost        as lcsn_eval_filtered
vec3 lcsn_eval_uv_filtered(vec2 p, vec2 dpdx, vec2 dpdy) {
    vec2 f = floor(p);
    return lcsn_eval_filtered(ivec2(int(f.x), int(f.y)), p - f, dpdx, dpdy);
}

// lcsn_normal -- unit normal of the height field bump * value, from an lcsn_eval result.
//   e        lcsn_eval's vec3(value, d/dx, d/dy); bump  height per value unit, texture units (any)
//   returns  normalize(-bump d/dx, -bump d/dy, 1) (x right, y down as in lcsn renders; flip y for
//            a y-up tangent space); components in [-1, 1] (encode with * 0.5 + 0.5)
//   cost     one square root
vec3 lcsn_normal(vec3 e, float bump) {
    float nx = -bump * e.y;
    float ny = -bump * e.z;
    float inv = 1.0 / sqrt(nx * nx + ny * ny + 1.0);
    return vec3(nx * inv, ny * inv, inv);
}

// lcsn_kernel -- value and gradient of kernel `kernel` of spot layer `layer` at q (kernel coordinates).
//   layer    a spot layer; kernel  0 .. its bank size - 1; q  layer cells from the impulse
//   returns  vec3(value, d/dqx, d/dqy)
//   cost     1.5 fetches and at most one exp per Gaussian
vec3 lcsn_kernel(int layer, int kernel, vec2 q) {
    int rec = lcsn_impl_layer_record(layer);
    int p_rec; uint p_seed; int p_cell_size; ivec2 p_period; float p_support; vec3 p_cut; int p_distribution; int p_subdivisions; float p_jitter; int p_weights; int p_poisson_lo; int p_poisson_size; int p_poisson_table; int p_search_steps; int p_keep; int p_keep_layer; int p_select_mode; int p_select_type; int p_select_layer; ivec2 p_grid; int p_kernels; int p_kernel_table; vec3 p_rotation; vec3 p_scale; vec2 p_rot0; float p_inv_scale0; ivec4 p_lattice; bool p_affine; vec2 p_window_lo; vec2 p_window_span; lcsn_impl_load_spot(rec, lcsn_impl_spec_covers(rec), p_rec, p_seed, p_cell_size, p_period, p_support, p_cut, p_distribution, p_subdivisions, p_jitter, p_weights, p_poisson_lo, p_poisson_size, p_poisson_table, p_search_steps, p_keep, p_keep_layer, p_select_mode, p_select_type, p_select_layer, p_grid, p_kernels, p_kernel_table, p_rotation, p_scale, p_rot0, p_inv_scale0, p_lattice, p_affine, p_window_lo, p_window_span);
    ivec2 kr = lcsn_impl_kernel_range(p_kernel_table, kernel);
    return lcsn_impl_kernel(kr.x, kr.y, p_cut, q);
}

// lcsn_impulse_count -- impulses of lattice cell `cell` of spot layer `layer`, before the density test.
//   cell     the layer's lattice cell (texture cell / cell_size), unwrapped (the tile period applies)
//   returns  s*s (jittered) or the Poisson count drawn from the cell's stream
//   cost     3 hashes, 1 PRNG step and <= 9 fetches
int lcsn_impulse_count(int layer, ivec2 cell) {
    int rec = lcsn_impl_layer_record(layer);
    int p_rec; uint p_seed; int p_cell_size; ivec2 p_period; float p_support; vec3 p_cut; int p_distribution; int p_subdivisions; float p_jitter; int p_weights; int p_poisson_lo; int p_poisson_size; int p_poisson_table; int p_search_steps; int p_keep; int p_keep_layer; int p_select_mode; int p_select_type; int p_select_layer; ivec2 p_grid; int p_kernels; int p_kernel_table; vec3 p_rotation; vec3 p_scale; vec2 p_rot0; float p_inv_scale0; ivec4 p_lattice; bool p_affine; vec2 p_window_lo; vec2 p_window_span; lcsn_impl_load_spot(rec, lcsn_impl_spec_covers(rec), p_rec, p_seed, p_cell_size, p_period, p_support, p_cut, p_distribution, p_subdivisions, p_jitter, p_weights, p_poisson_lo, p_poisson_size, p_poisson_table, p_search_steps, p_keep, p_keep_layer, p_select_mode, p_select_type, p_select_layer, p_grid, p_kernels, p_kernel_table, p_rotation, p_scale, p_rot0, p_inv_scale0, p_lattice, p_affine, p_window_lo, p_window_span);
    uint rng = lcsn_cell_seed(lcsn_impl_wrap_cell(cell, p_period), p_seed);
    return lcsn_impl_impulse_count(p_rec, p_seed, p_cell_size, p_period, p_support, p_cut, p_distribution, p_subdivisions, p_jitter, p_weights, p_poisson_lo, p_poisson_size, p_poisson_table, p_search_steps, p_keep, p_keep_layer, p_select_mode, p_select_type, p_select_layer, p_grid, p_kernels, p_kernel_table, p_rotation, p_scale, p_rot0, p_inv_scale0, p_lattice, p_affine, p_window_lo, p_window_span, rng);
}

// lcsn_impulse -- impulse k of lattice cell `cell` of spot layer `layer` (debug views, tests).
//   k          0 .. lcsn_impulse_count(layer, cell) - 1
//   transform  out: (cos rotation, sin rotation, 1 / scale)
//   returns    vec4(local.x, local.y, weight (0 when the density test drops it), kernel index)
//   cost       k + LCSN_IMPULSE_DRAWS stream steps plus one impulse's density evaluations
vec4 lcsn_impulse(int layer, ivec2 cell, int k, out vec3 transform) {
    int rec = lcsn_impl_layer_record(layer);
    int p_rec; uint p_seed; int p_cell_size; ivec2 p_period; float p_support; vec3 p_cut; int p_distribution; int p_subdivisions; float p_jitter; int p_weights; int p_poisson_lo; int p_poisson_size; int p_poisson_table; int p_search_steps; int p_keep; int p_keep_layer; int p_select_mode; int p_select_type; int p_select_layer; ivec2 p_grid; int p_kernels; int p_kernel_table; vec3 p_rotation; vec3 p_scale; vec2 p_rot0; float p_inv_scale0; ivec4 p_lattice; bool p_affine; vec2 p_window_lo; vec2 p_window_span; lcsn_impl_load_spot(rec, lcsn_impl_spec_covers(rec), p_rec, p_seed, p_cell_size, p_period, p_support, p_cut, p_distribution, p_subdivisions, p_jitter, p_weights, p_poisson_lo, p_poisson_size, p_poisson_table, p_search_steps, p_keep, p_keep_layer, p_select_mode, p_select_type, p_select_layer, p_grid, p_kernels, p_kernel_table, p_rotation, p_scale, p_rot0, p_inv_scale0, p_lattice, p_affine, p_window_lo, p_window_span);
    uint rng = lcsn_cell_seed(lcsn_impl_wrap_cell(cell, p_period), p_seed);
    int n = lcsn_impl_impulse_count(p_rec, p_seed, p_cell_size, p_period, p_support, p_cut, p_distribution, p_subdivisions, p_jitter, p_weights, p_poisson_lo, p_poisson_size, p_poisson_table, p_search_steps, p_keep, p_keep_layer, p_select_mode, p_select_type, p_select_layer, p_grid, p_kernels, p_kernel_table, p_rotation, p_scale, p_rot0, p_inv_scale0, p_lattice, p_affine, p_window_lo, p_window_span, rng);
    if (0 < min(k, 512)) {
        int j = 0;
        do {
            rng = rng * uint(371291773) + uint(457671207);   // skip one impulse (its LCSN_IMPULSE_DRAWS draws)
            j = j + 1;
        } while (j < min(k, 512));
    }
    int s = max(p_subdivisions, 1);
    vec2 local = lcsn_impl_impulse_local(p_rec, p_seed, p_cell_size, p_period, p_support, p_cut, p_distribution, p_subdivisions, p_jitter, p_weights, p_poisson_lo, p_poisson_size, p_poisson_table, p_search_steps, p_keep, p_keep_layer, p_select_mode, p_select_type, p_select_layer, p_grid, p_kernels, p_kernel_table, p_rotation, p_scale, p_rot0, p_inv_scale0, p_lattice, p_affine, p_window_lo, p_window_span, rng, k % s, k / s);
    float weight;
    int kernel;
    vec2 rot;
    float inv_scale;
    lcsn_impl_impulse_1(p_rec, p_seed, p_cell_size, p_period, p_support, p_cut, p_distribution, p_subdivisions, p_jitter, p_weights, p_poisson_lo, p_poisson_size, p_poisson_table, p_search_steps, p_keep, p_keep_layer, p_select_mode, p_select_type, p_select_layer, p_grid, p_kernels, p_kernel_table, p_rotation, p_scale, p_rot0, p_inv_scale0, p_lattice, p_affine, p_window_lo, p_window_span, cell, lcsn_impl_density_cells(cell, lcsn_impl_density_periods(p_rec, p_seed, p_cell_size, p_period, p_support, p_cut, p_distribution, p_subdivisions, p_jitter, p_weights, p_poisson_lo, p_poisson_size, p_poisson_table, p_search_steps, p_keep, p_keep_layer, p_select_mode, p_select_type, p_select_layer, p_grid, p_kernels, p_kernel_table, p_rotation, p_scale, p_rot0, p_inv_scale0, p_lattice, p_affine, p_window_lo, p_window_span)), lcsn_impl_cell_kernel(p_rec, p_seed, p_cell_size, p_period, p_support, p_cut, p_distribution, p_subdivisions, p_jitter, p_weights, p_poisson_lo, p_poisson_size, p_poisson_table, p_search_steps, p_keep, p_keep_layer, p_select_mode, p_select_type, p_select_layer, p_grid, p_kernels, p_kernel_table, p_rotation, p_scale, p_rot0, p_inv_scale0, p_lattice, p_affine, p_window_lo, p_window_span, cell), rng, local, weight, kernel, rot, inv_scale);
    transform = vec3(rot.x, rot.y, inv_scale);
    return vec4(local.x, local.y, weight, float(kernel));
}

