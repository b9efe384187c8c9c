// GPU parity harness: the shader library's dialects on headless EGL contexts, fed the same inputs as
// the CPU reference evaluator. See docs/shaderlib.md, "The parity harness".
#pragma once

#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "lcsn/compiled.hpp"
#include "lcsn/evaluate.hpp"
#include "lcsn/gl/gl.hpp"
#include "lcsn/gl/shaderlib.hpp"
#include "lcsn/gpu_pack.hpp"

namespace lcsn::gputest {

// One way of running the library on a GL context.
struct DialectSpec {
    std::string key;                 // glsl330, glsl450, es300, hlsl, godot
    std::string name;                // for messages
    gl::Dialect dialect;
    gl::Api api;
    std::string version;             // #version of the fragment shader (HLSL: SPIRV-Cross's target)
    std::vector<gl::DataPath> paths; // the data paths this dialect offers
};
const std::vector<DialectSpec>& dialects();
const DialectSpec& dialect(const std::string& key);

// The process's contexts (created on first use, made current on every call).
gl::Context& context(gl::Api api);

// LCSN_DATA_SIZE of the harness's array / block programs (llvmpipe: 4096 uniform vectors).
constexpr int kDataSize = 4000;
// Framebuffer width of a run; height = ceil(inputs / width).
constexpr int kWidth = 64;

// Modes of the test main (uniform lcsn_test_mode.x). The float main exists as two programs (one
// lcsn_eval call site; the debug entry points), since llvmpipe's compile time grows with every
// inlined copy of the evaluator.
enum Mode : int {
    kEval = 1,          // float: lcsn_eval(cell, offset)                     -> (value, dx, dy)
    kLayerRaw = 2,      // float: lcsn_layer_raw(arg, cell, offset)          -> (value, dx, dy)
    kDensityLayer = 3,  // float: lcsn_density_layer(arg, cell, offset)      -> (d)
    kPrng = 4,          // uint : PRNG functions, sub-mode arg (0, 1, 2)
    kImpulse = 5,       // uint : lcsn_impulse_count / lcsn_impulse of layer arg, part sub (0, 1)
    kKernel = 6,        // float: lcsn_kernel(arg, cell.x, offset)           -> (value, dqx, dqy)
    kNormal = 8,        // float: lcsn_normal(lcsn_eval(cell, offset), 0.05) -> (nx, ny, nz)
    kInfo = 9,          // float: (lcsn_supported(), lcsn_layer_count(), 0, 0)
    kEvalFiltered = 10, // float: lcsn_eval_filtered(cell, offset, dpdx, dpdy) -> (value, dx, dy) (LCSN_TEST_DEBUG 2)
};

// The screen derivatives the filtered test main passes to lcsn_eval_filtered (uniform lcsn_test_deriv).
struct Derivatives {
    glm::vec2 dpdx{0.f}, dpdy{0.f};
};

// Runs the float program of a dialect / data path: inputs are points (cell, offset as float bits).
// Returns 4 floats per input.
std::vector<float> run_points(const DialectSpec& d, gl::DataPath path, const GpuData& data, int mode, int arg,
                              const std::vector<Point>& points, const gl::Defines& extra = {});
// run_points with the derivatives of the filtered main (mode kEvalFiltered).
std::vector<float> run_points_filtered(const DialectSpec& d, gl::DataPath path, const GpuData& data, int mode, int arg,
                                       const std::vector<Point>& points, const Derivatives& dv,
                                       const gl::Defines& extra = {});
// Runs the uint program (data through the texture path): 4 uint32 inputs and outputs per item.
std::vector<uint32_t> run_words(const DialectSpec& d, const GpuData* data, int mode, int arg, int sub,
                                const std::vector<uint32_t>& words);

// The test mains (GLSL family and HLSL); exposed for the option-matrix and error tests.
std::string glsl_test_main(bool uint_out);
std::string hlsl_test_main(bool uint_out);

// Builds (uncached) the program of a dialect with the test main and these defines; throws
// gl::ShaderError with the mapped log.
std::unique_ptr<gl::Program> build_test_program(const DialectSpec& d, const gl::Defines& defines, bool uint_out);

// Runs a program the caller built (a specialised shader, non-default options): the float test main's
// inputs as in run_points; the data through `path` when `data` is not null (a specialised shader has its
// own), mode (and arg) in lcsn_test_mode. Returns 4 floats per input.
std::vector<float> run_program(gl::Program& program, const GpuData* data, gl::DataPath path, int mode, int arg,
                               const std::vector<Point>& points, const Derivatives& dv = {});

// The specialised library of `data` (lcsn::specialized_library, what `lcsn pack --format glsl|glsl-es|hlsl|
// godot` writes) in the dialect of `d` (GLSL 3.30 / 4.50: glsl; ES: glsl-es; HLSL: hlsl through glslang and
// SPIRV-Cross; godot: the Godot 4 file as GLSL ES) with the float test main (LCSN_TEST_DEBUG 0).
// debug 2: the filtered test main (lcsn_eval_filtered; run_program with the derivatives).
std::unique_ptr<gl::Program> build_specialized_program(const DialectSpec& d, const GpuData& data, int debug = 0);

// Max absolute difference and where.
struct ErrorStat {
    double max_abs = 0.0;
    size_t index = 0;
    int component = 0;
    void add(double err, size_t i, int c) {
        if (err > max_abs || std::isnan(err)) {
            max_abs = std::isnan(err) ? 1e30 : err;
            index = i;
            component = c;
        }
    }
};

// Points of a test grid: `base` plus pixel (i % kWidth + 0.37, i / kWidth + 0.61) * step, split
// exactly like split_point.
std::vector<Point> grid_points(glm::dvec2 base, double step, int count);

// Range (max - min) of the gradient components of `v`; 0 when empty. The filtered parity tolerances
// scale with it (test_filter_parity.cpp).
double gradient_range(const std::vector<Sample>& v);
// gradient_range of the unfiltered reference (evaluate) at `pts`.
double unfiltered_gradient_range(const CompiledTexture& tex, const std::vector<Point>& pts);

// Where results are reported (one line per case, collected by the tests and printed at the end).
void report(const std::string& line);
void print_report(const std::string& title);

}  // namespace lcsn::gputest
