#include "harness.hpp"

#include "lcsn/specialize.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace lcsn::gputest {
namespace {

using gl::Api;
using gl::DataPath;
using gl::Dialect;

// The parity test main. Mode and argument come from lcsn_test_mode at run time (one program per
// dialect, data path and output type); inputs come from the texture lcsn_test_in, one texel per pixel.
const char* kGlslMain = R"(// tests/gpu test main (GLSL family)
uniform ivec4 lcsn_test_mode;            // (mode, arg, sub, 0)
uniform ivec4 lcsn_test_deriv;           // float bits of (dpdx.x, dpdx.y, dpdy.x, dpdy.y) (LCSN_TEST_DEBUG 2)
#if LCSN_TEST_UINT
uniform highp usampler2D lcsn_test_in;   // 4 words per pixel
out uvec4 lcsn_test_out;
void main() {
    uvec4 a = texelFetch(lcsn_test_in, ivec2(gl_FragCoord.xy), 0);
    uvec4 r = uvec4(0u, 0u, 0u, 0u);
    if (lcsn_test_mode.x == 4) {
        if (lcsn_test_mode.y == 0) {
            r = uvec4(lcsn_hash(a.x), lcsn_cell_seed(ivec2(int(a.x), int(a.y)), a.z), lcsn_layer_seed(a.x, a.y, a.z),
                      floatBitsToUint(lcsn_u01(a.w)));
        } else if (lcsn_test_mode.y == 1) {
            uint st = a.w;
            uint w0 = lcsn_rng_next(st);
            uint w1 = lcsn_rng_next(st);
            uint w2 = lcsn_rng_next(st);
            r = uvec4(w0, w1, w2, st);
        } else {
            r = uvec4(lcsn_rand_index(a.x, (a.y & 65535u) + 1u), lcsn_rand_index(a.x, 10u), lcsn_rand_index(a.x, 65536u),
                      floatBitsToUint(lcsn_u01(a.x)));
        }
    } else {
        int layer = lcsn_test_mode.y;
        ivec2 cell = ivec2(int(a.x), int(a.y));
        int k = int(a.z);
        int n = lcsn_impulse_count(layer, cell);
        vec3 tr = vec3(0.0, 0.0, 0.0);
        vec4 imp = vec4(0.0, 0.0, 0.0, 0.0);
        if (k < n) {
            imp = lcsn_impulse(layer, cell, k, tr);
        }
        if (lcsn_test_mode.z == 0) {
            r = uvec4(uint(n), floatBitsToUint(imp.z), uint(int(imp.w)), floatBitsToUint(imp.x));
        } else {
            r = uvec4(floatBitsToUint(imp.y), floatBitsToUint(tr.x), floatBitsToUint(tr.y), floatBitsToUint(tr.z));
        }
    }
    lcsn_test_out = r;
}
#else
uniform highp isampler2D lcsn_test_in;   // (cell.x, cell.y, float bits of offset.x, offset.y)
out vec4 lcsn_test_out;
void main() {
    ivec4 q = texelFetch(lcsn_test_in, ivec2(gl_FragCoord.xy), 0);
    ivec2 cell = q.xy;
    vec2 off = vec2(intBitsToFloat(q.z), intBitsToFloat(q.w));
    int mode = lcsn_test_mode.x;
    int arg = lcsn_test_mode.y;
    vec4 r = vec4(0.0, 0.0, 0.0, 0.0);
#if LCSN_TEST_DEBUG == 2
    vec2 ddx = vec2(intBitsToFloat(lcsn_test_deriv.x), intBitsToFloat(lcsn_test_deriv.y));
    vec2 ddy = vec2(intBitsToFloat(lcsn_test_deriv.z), intBitsToFloat(lcsn_test_deriv.w));
    if (mode == 10) {
        r = vec4(lcsn_eval_filtered(cell, off, ddx, ddy), 0.0);
    }
#elif LCSN_TEST_DEBUG
    if (mode == 2) {
        r = vec4(lcsn_layer_raw(arg, cell, off), 0.0);
    } else if (mode == 3) {
        r = vec4(lcsn_density_layer(arg, cell, off), 0.0, 0.0, 0.0);
    } else if (mode == 6) {
        r = vec4(lcsn_kernel(arg, cell.x, off), 0.0);
    }
#else
    if (mode == 9) {
        float s = 0.0;
        if (lcsn_supported()) {
            s = 1.0;
        }
        r = vec4(s, float(lcsn_layer_count()), 0.0, 0.0);
    } else {
        vec3 e = lcsn_eval(cell, off);   // the one call site (llvmpipe compiles each inlined copy)
        r = vec4(e, 0.0);
        if (mode == 8) {
            r = vec4(lcsn_normal(e, 0.05), 0.0);
        }
    }
#endif
    lcsn_test_out = r;
}
#endif
)";

const char* kHlslMain = R"(// tests/gpu test main (HLSL)
cbuffer lcsn_test_cb : register(b1) {
    int4 lcsn_test_mode;                 // (mode, arg, sub, 0)
    int4 lcsn_test_deriv;                // float bits of (dpdx.x, dpdx.y, dpdy.x, dpdy.y) (LCSN_TEST_DEBUG 2)
};
#if LCSN_TEST_UINT
Texture2D<uint4> lcsn_test_in : register(t1);
uint4 main(float4 pos : SV_Position) : SV_Target {
    uint4 a = lcsn_test_in.Load(int3(int2(pos.xy), 0));
    uint4 r = uint4(0u, 0u, 0u, 0u);
    if (lcsn_test_mode.x == 4) {
        if (lcsn_test_mode.y == 0) {
            r = uint4(lcsn_hash(a.x), lcsn_cell_seed(int2(int(a.x), int(a.y)), a.z), lcsn_layer_seed(a.x, a.y, a.z),
                      asuint(lcsn_u01(a.w)));
        } else if (lcsn_test_mode.y == 1) {
            uint st = a.w;
            uint w0 = lcsn_rng_next(st);
            uint w1 = lcsn_rng_next(st);
            uint w2 = lcsn_rng_next(st);
            r = uint4(w0, w1, w2, st);
        } else {
            r = uint4(lcsn_rand_index(a.x, (a.y & 65535u) + 1u), lcsn_rand_index(a.x, 10u), lcsn_rand_index(a.x, 65536u),
                      asuint(lcsn_u01(a.x)));
        }
    } else {
        int layer = lcsn_test_mode.y;
        int2 cell = int2(int(a.x), int(a.y));
        int k = int(a.z);
        int n = lcsn_impulse_count(layer, cell);
        float3 tr = float3(0.0, 0.0, 0.0);
        float4 imp = float4(0.0, 0.0, 0.0, 0.0);
        if (k < n) {
            imp = lcsn_impulse(layer, cell, k, tr);
        }
        if (lcsn_test_mode.z == 0) {
            r = uint4(uint(n), asuint(imp.z), uint(int(imp.w)), asuint(imp.x));
        } else {
            r = uint4(asuint(imp.y), asuint(tr.x), asuint(tr.y), asuint(tr.z));
        }
    }
    return r;
}
#else
Texture2D<int4> lcsn_test_in : register(t1);
float4 main(float4 pos : SV_Position) : SV_Target {
    int4 q = lcsn_test_in.Load(int3(int2(pos.xy), 0));
    int2 cell = q.xy;
    float2 off = float2(asfloat(q.z), asfloat(q.w));
    int mode = lcsn_test_mode.x;
    int arg = lcsn_test_mode.y;
    float4 r = float4(0.0, 0.0, 0.0, 0.0);
#if LCSN_TEST_DEBUG == 2
    float2 ddx0 = float2(asfloat(lcsn_test_deriv.x), asfloat(lcsn_test_deriv.y));
    float2 ddy0 = float2(asfloat(lcsn_test_deriv.z), asfloat(lcsn_test_deriv.w));
    if (mode == 10) {
        r = float4(lcsn_eval_filtered(cell, off, ddx0, ddy0), 0.0);
    }
#elif LCSN_TEST_DEBUG
    if (mode == 2) {
        r = float4(lcsn_layer_raw(arg, cell, off), 0.0);
    } else if (mode == 3) {
        r = float4(lcsn_density_layer(arg, cell, off), 0.0, 0.0, 0.0);
    } else if (mode == 6) {
        r = float4(lcsn_kernel(arg, cell.x, off), 0.0);
    }
#else
    if (mode == 9) {
        float s = 0.0;
        if (lcsn_supported()) {
            s = 1.0;
        }
        r = float4(s, float(lcsn_layer_count()), 0.0, 0.0);
    } else {
        float3 e = lcsn_eval(cell, off);
        r = float4(e, 0.0);
        if (mode == 8) {
            r = float4(lcsn_normal(e, 0.05), 0.0);
        }
    }
#endif
    return r;
}
#endif
)";

std::vector<std::string>& report_lines() {
    static std::vector<std::string> lines;
    return lines;
}

// A built program with its mode uniform (plain uniform, or HLSL's cbuffer as a UBO).
struct TestProgram {
    std::unique_ptr<gl::Program> program;
    GLint mode_location = -1;
    bool mode_block = false;
};

TestProgram& cached_program(const DialectSpec& d, DataPath path, bool uint_out, int debug = 0) {
    static std::map<std::string, TestProgram*> cache;  // never destroyed: contexts outlive nothing at exit
    const std::string key = d.key + "/" + gl::to_string(path) +
                            (uint_out ? "/uint" : debug == 2 ? "/filtered" : debug ? "/debug" : "/float");
    auto it = cache.find(key);
    if (it != cache.end()) return *it->second;
    auto* tp = new TestProgram();
    gl::Defines defs = gl::data_defines(path, kDataSize);
    defs.emplace_back("LCSN_TEST_DEBUG", std::to_string(debug));
    tp->program = build_test_program(d, defs, uint_out);
    tp->mode_location = tp->program->uniform("lcsn_test_mode");
    if (tp->mode_location < 0) {
        if (tp->program->bind_block("lcsn_test", 1) <= 0)
            throw std::runtime_error(d.name + ": the test program has no lcsn_test_mode uniform or block");
        tp->mode_block = true;
    }
    cache[key] = tp;
    return *tp;
}

// Sets (mode, arg, sub) and the derivatives of the filtered main; for HLSL the cbuffer is a UBO at
// binding 1, returned to keep it alive.
std::unique_ptr<gl::UniformBuffer> set_mode(gl::Program& program, GLint mode_location, bool mode_block, int mode, int arg,
                                            int sub, const Derivatives& dv = {}) {
    program.use();
    int32_t v[8] = {mode, arg, sub, 0, 0, 0, 0, 0};
    const float df[4] = {dv.dpdx.x, dv.dpdx.y, dv.dpdy.x, dv.dpdy.y};
    std::memcpy(&v[4], df, sizeof df);
    if (!mode_block) {
        gl::api().Uniform4i(mode_location, mode, arg, sub, 0);
        gl::check_error("glUniform4i(lcsn_test_mode)");
        const GLint dl = program.uniform("lcsn_test_deriv");
        if (dl >= 0) {
            gl::api().Uniform4i(dl, v[4], v[5], v[6], v[7]);
            gl::check_error("glUniform4i(lcsn_test_deriv)");
        }
        return nullptr;
    }
    auto buf = std::make_unique<gl::UniformBuffer>(v, sizeof v);
    buf->bind(1);
    return buf;
}
std::unique_ptr<gl::UniformBuffer> set_mode(const TestProgram& tp, int mode, int arg, int sub, const Derivatives& dv = {}) {
    return set_mode(*tp.program, tp.mode_location, tp.mode_block, mode, arg, sub, dv);
}

}  // namespace

const std::vector<DialectSpec>& dialects() {
    static const std::vector<DialectSpec> d = {
        {"glsl330", "GLSL 3.30 core", Dialect::Glsl, Api::Desktop, "330 core",
         {DataPath::Array, DataPath::Block, DataPath::Texture}},
        {"glsl450", "GLSL 4.50 core", Dialect::Glsl, Api::Desktop, "450 core",
         {DataPath::Array, DataPath::Block, DataPath::Texture}},
        {"es300", "GLSL ES 3.00", Dialect::Es, Api::ES, "300 es", {DataPath::Array, DataPath::Block, DataPath::Texture}},
        {"hlsl", "HLSL (glslang -> SPIR-V -> SPIRV-Cross GLSL 4.50)", Dialect::Hlsl, Api::Desktop, "450 core",
         {DataPath::Array, DataPath::Texture}},
        {"godot", "Godot 4 .gdshaderinc (as GLSL ES 3.00)", Dialect::GodotShim, Api::ES, "300 es",
         {DataPath::Array, DataPath::Texture}},
    };
    return d;
}

const DialectSpec& dialect(const std::string& key) {
    for (const auto& d : dialects())
        if (d.key == key) return d;
    throw std::invalid_argument("no dialect " + key);
}

gl::Context& context(gl::Api api) {
    static std::unique_ptr<gl::Context>* contexts[2] = {nullptr, nullptr};
    const int i = api == Api::ES ? 1 : 0;
    if (!contexts[i]) {
        auto* c = new std::unique_ptr<gl::Context>(gl::Context::create(api, api == Api::ES ? 3 : 4, 0));
        contexts[i] = c;  // never destroyed (see cached_program)
    }
    (*contexts[i])->make_current();
    return **contexts[i];
}

std::string glsl_test_main(bool uint_out) {
    return std::string("#define LCSN_TEST_UINT ") + (uint_out ? "1\n" : "0\n") + "#ifndef LCSN_TEST_DEBUG\n#define LCSN_TEST_DEBUG 0\n#endif\n" + kGlslMain;
}
std::string hlsl_test_main(bool uint_out) {
    return std::string("#define LCSN_TEST_UINT ") + (uint_out ? "1\n" : "0\n") + "#ifndef LCSN_TEST_DEBUG\n#define LCSN_TEST_DEBUG 0\n#endif\n" + kHlslMain;
}

std::unique_ptr<gl::Program> build_test_program(const DialectSpec& d, const gl::Defines& defines, bool uint_out) {
    context(d.api);
    const std::string vs_version = d.api == Api::ES ? "300 es" : "330 core";
    std::vector<gl::ShaderPart> vs = {gl::fullscreen_vertex_shader(vs_version)};
    if (d.dialect == Dialect::Hlsl) {
        const std::string glsl = gl::hlsl_to_glsl(hlsl_test_main(uint_out), defines, 450);
        return std::make_unique<gl::Program>(d.name, vs, std::vector<gl::ShaderPart>{{"HLSL via SPIRV-Cross (generated GLSL)", glsl, 1}});
    }
    gl::ShaderPart main_part{"tests/gpu test main", glsl_test_main(uint_out), 0};
    return std::make_unique<gl::Program>(d.name, vs, gl::library_fragment(d.dialect, d.version, defines, main_part));
}

std::unique_ptr<gl::Program> build_specialized_program(const DialectSpec& d, const GpuData& data, int debug) {
    context(d.api);
    const gl::Defines defs = {{"LCSN_TEST_DEBUG", std::to_string(debug)}};
    if (d.dialect == Dialect::Hlsl) {
        const std::string lib = specialized_library(data, ShaderDialect::Hlsl, "test");
        // The specialised text first; the harness's #include "lcsn.hlsl" after it is then empty (include guard).
        const std::string glsl = gl::hlsl_to_glsl(hlsl_test_main(false), defs, 450, lib);
        return std::make_unique<gl::Program>(d.name + " (specialised)", std::vector<gl::ShaderPart>{gl::fullscreen_vertex_shader("330 core")},
                                             std::vector<gl::ShaderPart>{{"HLSL via SPIRV-Cross (generated GLSL)", glsl, 1}});
    }
    const ShaderDialect sd = d.dialect == Dialect::Es ? ShaderDialect::GlslEs
                             : d.dialect == Dialect::GodotShim ? ShaderDialect::Godot : ShaderDialect::Glsl;
    std::string lib = specialized_library(data, sd, "test");
    if (d.dialect == Dialect::GodotShim) lib = gl::godot_as_glsl_es(lib);
    std::string prelude = "#version " + d.version + "\n";
    for (const auto& [k, v] : defs) prelude += "#define " + k + " " + v + "\n";
    if (d.dialect == Dialect::GodotShim) prelude += "precision highp float;\nprecision highp int;\n";
    const std::string vs_version = d.api == Api::ES ? "300 es" : "330 core";
    return std::make_unique<gl::Program>(
        d.name + " (specialised)", std::vector<gl::ShaderPart>{gl::fullscreen_vertex_shader(vs_version)},
        std::vector<gl::ShaderPart>{{"prelude", prelude, 1}, {std::string("specialised ") + to_string(sd), lib, 1},
                                    {"tests/gpu test main", glsl_test_main(false), 0}});
}

std::vector<float> run_program(gl::Program& program, const GpuData* data, gl::DataPath path, int mode, int arg,
                               const std::vector<Point>& points, const Derivatives& dv) {
    struct {
        GLint mode_location = -1;
        bool mode_block = false;
    } tp;
    tp.mode_location = program.uniform("lcsn_test_mode");
    if (tp.mode_location < 0) {
        if (program.bind_block("lcsn_test", 1) <= 0) throw std::runtime_error("the test program has no lcsn_test_mode");
        tp.mode_block = true;
    }
    const int n = static_cast<int>(points.size());
    const int h = (n + kWidth - 1) / kWidth;
    std::vector<int32_t> in(static_cast<size_t>(kWidth) * h * 4u, 0);
    for (int i = 0; i < n; ++i) {
        int32_t* t = in.data() + static_cast<size_t>(i) * 4u;
        t[0] = points[static_cast<size_t>(i)].cell.x;
        t[1] = points[static_cast<size_t>(i)].cell.y;
        std::memcpy(&t[2], &points[static_cast<size_t>(i)].offset.x, 4);
        std::memcpy(&t[3], &points[static_cast<size_t>(i)].offset.y, 4);
    }
    std::unique_ptr<gl::DataBinding> binding;
    if (data) binding = std::make_unique<gl::DataBinding>(*data, path, kDataSize);
    gl::Texture2D input(gl::Format::RGBA32I, kWidth, h, in.data());
    gl::Target target(gl::Format::RGBA32F, kWidth, h);
    program.use();
    if (binding) binding->apply(program, 0);
    program.bind_sampler("lcsn_test_in", 1);
    input.bind(1);
    const auto mode_buffer = set_mode(program, tp.mode_location, tp.mode_block, mode, arg, 0, dv);
    target.draw();
    std::vector<float> out = target.read_float();
    out.resize(static_cast<size_t>(n) * 4u);
    return out;
}

std::vector<Point> grid_points(glm::dvec2 base, double step, int count) {
    std::vector<Point> pts;
    pts.reserve(static_cast<size_t>(count));
    for (int i = 0; i < count; ++i) {
        const glm::dvec2 p = base + glm::dvec2((i % kWidth) + 0.37, (i / kWidth) + 0.61) * step;
        pts.push_back(split_point(p));
    }
    return pts;
}

double gradient_range(const std::vector<Sample>& v) {
    double lo = 1e300, hi = -1e300;
    for (const Sample& s : v) {
        lo = std::min({lo, static_cast<double>(s.gradient.x), static_cast<double>(s.gradient.y)});
        hi = std::max({hi, static_cast<double>(s.gradient.x), static_cast<double>(s.gradient.y)});
    }
    return v.empty() ? 0.0 : hi - lo;
}

double unfiltered_gradient_range(const CompiledTexture& tex, const std::vector<Point>& pts) {
    std::vector<Sample> r;
    r.reserve(pts.size());
    for (const Point& p : pts) r.push_back(evaluate(tex, p));
    return gradient_range(r);
}

std::vector<float> run_points(const DialectSpec& d, DataPath path, const GpuData& data, int mode, int arg,
                              const std::vector<Point>& points, const gl::Defines& extra) {
    return run_points_filtered(d, path, data, mode, arg, points, {}, extra);
}

std::vector<float> run_points_filtered(const DialectSpec& d, DataPath path, const GpuData& data, int mode, int arg,
                                       const std::vector<Point>& points, const Derivatives& dv, const gl::Defines& extra) {
    if (!extra.empty()) throw std::invalid_argument("run_points: extra defines are not cached");
    context(d.api);
    const int debug = mode == kEvalFiltered ? 2 : (mode == kLayerRaw || mode == kDensityLayer || mode == kKernel) ? 1 : 0;
    TestProgram& tp = cached_program(d, path, false, debug);
    const int n = static_cast<int>(points.size());
    const int h = (n + kWidth - 1) / kWidth;
    std::vector<int32_t> in(static_cast<size_t>(kWidth) * h * 4u, 0);
    for (int i = 0; i < n; ++i) {
        int32_t* t = in.data() + static_cast<size_t>(i) * 4u;
        t[0] = points[static_cast<size_t>(i)].cell.x;
        t[1] = points[static_cast<size_t>(i)].cell.y;
        std::memcpy(&t[2], &points[static_cast<size_t>(i)].offset.x, 4);
        std::memcpy(&t[3], &points[static_cast<size_t>(i)].offset.y, 4);
    }
    gl::DataBinding binding(data, path, kDataSize);
    gl::Texture2D input(gl::Format::RGBA32I, kWidth, h, in.data());
    gl::Target target(gl::Format::RGBA32F, kWidth, h);
    binding.apply(*tp.program, 0);
    tp.program->bind_sampler("lcsn_test_in", 1);
    input.bind(1);
    const auto mode_buffer = set_mode(tp, mode, arg, 0, dv);
    target.draw();
    std::vector<float> out = target.read_float();
    out.resize(static_cast<size_t>(n) * 4u);
    return out;
}

std::vector<uint32_t> run_words(const DialectSpec& d, const GpuData* data, int mode, int arg, int sub,
                                const std::vector<uint32_t>& words) {
    context(d.api);
    TestProgram& tp = cached_program(d, DataPath::Texture, true);
    const int n = static_cast<int>(words.size() / 4);
    const int h = (n + kWidth - 1) / kWidth;
    std::vector<uint32_t> in(static_cast<size_t>(kWidth) * h * 4u, 0u);
    std::copy(words.begin(), words.end(), in.begin());
    // The PRNG modes read no data; bind a minimal valid array anyway (the sampler must be complete).
    GpuData empty;
    empty.data.assign(gpu_layout::kHeaderSize, glm::vec4(0.f));
    empty.height = 1;
    gl::DataBinding binding(data ? *data : empty, DataPath::Texture, kDataSize);
    gl::Texture2D input(gl::Format::RGBA32UI, kWidth, h, in.data());
    gl::Target target(gl::Format::RGBA32UI, kWidth, h);
    binding.apply(*tp.program, 0);
    tp.program->bind_sampler("lcsn_test_in", 1);
    input.bind(1);
    const auto mode_buffer = set_mode(tp, mode, arg, sub);
    target.draw();
    std::vector<uint32_t> out = target.read_uint();
    out.resize(static_cast<size_t>(n) * 4u);
    return out;
}

void report(const std::string& line) { report_lines().push_back(line); }

void print_report(const std::string& title) {
    std::printf("---- %s ----\n", title.c_str());
    for (const auto& l : report_lines()) std::printf("%s\n", l.c_str());
    std::fflush(stdout);
    report_lines().clear();
}

}  // namespace lcsn::gputest
