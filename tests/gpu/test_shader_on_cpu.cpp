// The shader library's own logic, run on the CPU: generate.py --cpp renders the GLSL dialect as C++
// over glm (out/inout -> references, float literals -> float, swizzles -> helpers), compiled here
// with -ffp-contract=off. It must match the CPU reference evaluator BIT FOR BIT on every texture:
// this proves the library mirrors authoring/src/evaluate.cpp operation for operation, independently
// of any GPU driver (the GPU tests then only measure the driver's exp / sin / cos / division).
#include <gtest/gtest.h>

#include <cstring>
#include <iterator>
#include <stdexcept>

#include "lcsn/prng.hpp"
#include "lcsn/specialize.hpp"
#include "textures.hpp"
#include "harness.hpp"

#include "lcsn_shader.hpp"  // generated into the build folder from shaderlib/src/lcsn.lcsl

using namespace lcsn;
using namespace lcsn::gputest;

namespace {

uint32_t bits(float f) {
    uint32_t u;
    std::memcpy(&u, &f, 4);
    return u;
}

TEST(ShaderOnCpu, EvalIsBitExactOnEveryTexture) {
    int checked = 0;
    std::vector<TestTexture> textures = all_textures();
    for (TestTexture& t : driver_issue_textures()) textures.push_back(std::move(t));
    for (const TestTexture& t : textures) {
        const GpuData data = pack_gpu_data(t.compiled);
        lcsn_shader::lcsn_test_data = &data.data;
        for (glm::dvec2 base : {glm::dvec2(0.0), glm::dvec2(10000.0, -10000.0), glm::dvec2(-1000000.0, 1000000.0)}) {
            int differ = 0;
            for (const Point& p : grid_points(base, t.step, kWidth * 16)) {
                const glm::vec3 s = lcsn_shader::lcsn_eval(p.cell, p.offset);
                const Sample r = evaluate(t.compiled, p);
                const bool same = bits(s.x) == bits(r.value) && bits(s.y) == bits(r.gradient.x) && bits(s.z) == bits(r.gradient.y);
                if (!same && differ++ < 3)
                    ADD_FAILURE() << t.name << " at cell (" << p.cell.x << ", " << p.cell.y << ") + (" << p.offset.x << ", "
                                  << p.offset.y << "): shader (" << s.x << ", " << s.y << ", " << s.z << ") vs reference ("
                                  << r.value << ", " << r.gradient.x << ", " << r.gradient.y << ")";
                ++checked;
            }
        }
    }
    std::printf("ShaderOnCpu: %d points, every value and gradient bit-identical to the reference\n", checked);
}

TEST(ShaderOnCpu, EvalUvMatchesTheReferenceAtTheFloatPoint) {
    for (const TestTexture& t : all_textures()) {
        const GpuData data = pack_gpu_data(t.compiled);
        lcsn_shader::lcsn_test_data = &data.data;
        for (const Point& p : grid_points({3.0, -5.0}, t.step, kWidth)) {
            const glm::vec2 fp(static_cast<float>(p.cell.x) + p.offset.x, static_cast<float>(p.cell.y) + p.offset.y);
            const glm::vec3 s = lcsn_shader::lcsn_eval_uv(fp);
            const Sample r = evaluate(t.compiled, split_point(glm::dvec2(fp)));
            ASSERT_EQ(bits(s.x), bits(r.value)) << t.name;
            ASSERT_EQ(bits(lcsn_shader::lcsn_eval_value_uv(fp)), bits(r.value)) << t.name << " (value-only entry)";
            ASSERT_EQ(bits(s.y), bits(r.gradient.x)) << t.name;
        }
    }
}

TEST(ShaderOnCpu, LayersDensityFieldsImpulsesKernelsAreBitExact) {
    for (const TestTexture& t : all_textures()) {
        const GpuData data = pack_gpu_data(t.compiled);
        lcsn_shader::lcsn_test_data = &data.data;
        const std::vector<Point> pts = grid_points({-3.0, 7.0}, t.step, kWidth * 4);
        for (int li = 0; li < static_cast<int>(t.compiled.layers.size()); ++li) {
            for (const Point& p : pts) {
                const glm::vec3 s = lcsn_shader::lcsn_layer_raw(li, p.cell, p.offset);
                const Sample r = eval_layer_raw(t.compiled, li, p);
                ASSERT_EQ(bits(s.x), bits(r.value)) << t.name << " layer " << li;
                ASSERT_EQ(bits(s.y), bits(r.gradient.x)) << t.name << " layer " << li;
                ASSERT_EQ(bits(s.z), bits(r.gradient.y)) << t.name << " layer " << li;
                if (t.compiled.layers[static_cast<size_t>(li)].role == LayerRole::Density)
                    ASSERT_EQ(bits(lcsn_shader::lcsn_density_layer(li, p.cell, p.offset)), bits(eval_density_layer(t.compiled, li, p)));
            }
            const auto* sp = std::get_if<CSpot>(&t.compiled.layers[static_cast<size_t>(li)].body);
            if (!sp) continue;
            for (int cy = -2; cy < 3; ++cy)
                for (int cx = -2; cx < 3; ++cx) {
                    const glm::ivec2 cell(cx * 1000003, cy * 999983);
                    glm::ivec2 wc = wrap_cell(cell, sp->period);
                    uint32_t rng = cell_seed(wc.x, wc.y, sp->seed);
                    const int n = impulse_count(*sp, rng);
                    ASSERT_EQ(lcsn_shader::lcsn_impulse_count(li, cell), n) << t.name;
                    for (int k = 0; k < n; ++k) {
                        const Impulse imp = make_impulse(t.compiled, *sp, cell, k, rng);
                        glm::vec3 tr;
                        const glm::vec4 g = lcsn_shader::lcsn_impulse(li, cell, k, tr);
                        ASSERT_EQ(bits(g.x), bits(imp.local.x));
                        ASSERT_EQ(bits(g.y), bits(imp.local.y));
                        ASSERT_EQ(bits(g.z), bits(imp.weight));
                        ASSERT_EQ(static_cast<int>(g.w), imp.kernel);
                        ASSERT_EQ(bits(tr.x), bits(imp.cos_r));
                        ASSERT_EQ(bits(tr.y), bits(imp.sin_r));
                        ASSERT_EQ(bits(tr.z), bits(imp.inv_scale));
                    }
                }
            for (int k = 0; k < static_cast<int>(sp->kernels.size()); ++k)
                for (float q : {-0.37f, 0.f, 0.11f, 0.52f}) {
                    const glm::vec3 s = lcsn_shader::lcsn_kernel(li, k, glm::vec2(q, 0.7f * q - 0.05f));
                    const Sample r = eval_kernel(*sp, k, glm::vec2(q, 0.7f * q - 0.05f));
                    ASSERT_EQ(bits(s.x), bits(r.value));
                    ASSERT_EQ(bits(s.y), bits(r.gradient.x));
                    ASSERT_EQ(bits(s.z), bits(r.gradient.y));
                }
        }
    }
}

}  // namespace

// The specialisation seam (lcsn_layer_count, lcsn_impl_load_spot, lcsn_impl_kernel_range) with every
// texture's specialised values (specialization_defines, what lcsn pack writes as LCSN_SPEC_*): still
// bit-identical to the reference. The C++ rendition makes LCSN_SPEC_* variables, so one build runs them all.
namespace {

struct SpecScope {  // sets the LCSN_SPEC_* of a texture, restores -1 at the end
    std::vector<int*> set;
    explicit SpecScope(const GpuData& data) {
        for (const auto& [k, v] : specialization_defines(data)) {
            if (k.rfind("LCSN_SPEC_", 0) != 0) continue;
            int* var = lcsn_shader::lcsn_spec_variable(k.c_str());
            if (!var) throw std::runtime_error("the shader has no " + k);
            *var = std::stoi(v);
            set.push_back(var);
        }
    }
    ~SpecScope() {
        for (int* v : set) *v = -1;
    }
};

TEST(ShaderOnCpu, SpecializedStructureIsBitExactOnEveryTexture) {
    int checked = 0, specialised = 0, textures = 0, output_only = 0;
    std::vector<TestTexture> all = all_textures();
    for (TestTexture& t : driver_issue_textures()) all.push_back(std::move(t));
    for (const TestTexture& t : all) {
        const GpuData data = pack_gpu_data(t.compiled);
        lcsn_shader::lcsn_test_data = &data.data;
        const SpecScope scope(data);
        ASSERT_EQ(scope.set.size(), std::size(gpu_layout::kSpecFields)) << "every schema LCSN_SPEC_* is set";
        ++textures;
        for (int* v : scope.set) specialised += *v >= 0;
        output_only += *lcsn_shader::lcsn_spec_variable("LCSN_SPEC_OUTPUT_ONLY") == 1;
        for (const Point& p : grid_points({-1000000.0, 1000000.0}, t.step, kWidth * 4)) {
            const glm::vec3 s = lcsn_shader::lcsn_eval(p.cell, p.offset);
            const Sample r = evaluate(t.compiled, p);
            ASSERT_EQ(bits(s.x), bits(r.value)) << t.name;
            ASSERT_EQ(bits(lcsn_shader::lcsn_eval_value(p.cell, p.offset)), bits(r.value)) << t.name << " (value-only entry)";
            ASSERT_EQ(bits(s.y), bits(r.gradient.x)) << t.name;
            ASSERT_EQ(bits(s.z), bits(r.gradient.y)) << t.name;
            ++checked;
        }
        for (int li = 0; li < static_cast<int>(t.compiled.layers.size()); ++li)
            for (const Point& p : grid_points({3.0, -7.0}, t.step, kWidth)) {
                const glm::vec3 s = lcsn_shader::lcsn_layer_raw(li, p.cell, p.offset);
                ASSERT_EQ(bits(s.x), bits(eval_layer_raw(t.compiled, li, p).value)) << t.name << " layer " << li;
            }
    }
    EXPECT_GE(textures, 20);
    // A texture whose baked density layer is specialised apart (LCSN_SPEC_OUTPUT_ONLY 1), so that its
    // lcsn_layer_raw above runs the density layer with its own data's values.
    EXPECT_GE(output_only, 1) << "a texture with LCSN_SPEC_OUTPUT_ONLY 1";
    // Most fields of most textures are compile-time (a single spot layer has every field uniform).
    EXPECT_GE(specialised, textures * 6) << "specialised fields in all";
    std::printf("ShaderOnCpu (specialised): %d textures, %d fields made compile-time, %d points bit-identical\n", textures,
                specialised, checked);
}

// The seam is live: a wrong specialised value changes the result (so the test above checks something).
TEST(ShaderOnCpu, SpecializedValuesReachTheEvaluator) {
    const TestTexture t = all_textures().front();
    const GpuData data = pack_gpu_data(t.compiled);
    lcsn_shader::lcsn_test_data = &data.data;
    const std::vector<Point> pts = grid_points({0.0, 0.0}, t.step, kWidth);
    std::vector<glm::vec3> plain;
    for (const Point& p : pts) plain.push_back(lcsn_shader::lcsn_eval(p.cell, p.offset));
    // (GAUSSIANS only 0: a larger count would read past the kernel's block.)
    const std::vector<std::pair<const char*, std::vector<int>>> cases = {
        {"LCSN_SPEC_WEIGHTS", {0, 1, 2, 3}}, {"LCSN_SPEC_DISTRIBUTION", {0, 1}}, {"LCSN_SPEC_GAUSSIANS", {0}}};
    for (const auto& [name, values] : cases) {
        int* v = lcsn_shader::lcsn_spec_variable(name);
        ASSERT_NE(v, nullptr) << name;
        int differ = 0;
        for (int wrong : values) {
            *v = wrong;
            for (size_t i = 0; i < pts.size(); ++i) differ += bits(lcsn_shader::lcsn_eval(pts[i].cell, pts[i].offset).x) != bits(plain[i].x);
        }
        *v = -1;
        EXPECT_GT(differ, 0) << name << " never changed " << t.name;
    }
}

}  // namespace

namespace {
// lcsn_eval_filtered, the library's own logic on the CPU, against evaluate_filtered. Not bit-exact by
// design: the shader convolves each Gaussian in the frame of its packed precision matrix P
// ((Sigma + Sigma_q)^-1 = (P + det P adj(Sigma_q)) / d), the reference in its whitened frame
// (W = diag(1/s) R^T); both give the same m' and det(I + K) in exact arithmetic. Held to the GPU
// parity tolerances (test_filter_parity.cpp), the gradient's scale included: the larger of the
// filtered and the unfiltered gradient's range over the case. Where a footprint averages a regular
// lattice flat, the filtered gradient is a sum of terms of the unfiltered one's size that cancel,
// and the reference's own float rounding, against the same formula in double precision, is of that
// size (8e-8 on lattice-constant-weights at 1 cell, whose filtered gradient spans 5e-9).
TEST(ShaderOnCpu, EvalFilteredMatchesTheReference) {
    int cases = 0;
    for (const TestTexture& t : all_textures()) {
        const GpuData data = pack_gpu_data(t.compiled);
        lcsn_shader::lcsn_test_data = &data.data;
        int k = 1;
        for (int i : t.compiled.output_layers) {
            const CLayer& l = t.compiled.layers[static_cast<size_t>(i)];
            if (const auto* sp = std::get_if<CSpot>(&l.body)) k = std::max(k, sp->cell_size);
            else for (const CLrpStratum& st : std::get<CLrp>(l.body).strata) k = std::max(k, st.cell_size);
        }
        for (double cells : {0.1, 1.0, 4.0, 20.0}) {
            for (bool aniso : {false, true}) {
                const float a = static_cast<float>(cells * k), c = std::cos(0.5235987755982988f), s = std::sin(0.5235987755982988f);
                const glm::vec2 dx = aniso ? glm::vec2(a * c, a * s) : glm::vec2(a, 0.f);
                const glm::vec2 dy = aniso ? glm::vec2(-a / 16.f * s, a / 16.f * c) : glm::vec2(0.f, a);
                std::vector<Sample> ref;
                std::vector<glm::vec3> out;
                const std::vector<Point> pts = grid_points({-1000000.0, 1000000.0}, t.step, kWidth);
                for (const Point& p : pts) {
                    ref.push_back(evaluate_filtered(t.compiled, p, dx, dy));
                    out.push_back(lcsn_shader::lcsn_eval_filtered(p.cell, p.offset, dx, dy));
                }
                const double vtol = 1e-4 * 6.0 * t.compiled.output.amplitude,
                             gtol = 1e-4 * std::max({gradient_range(ref), unfiltered_gradient_range(t.compiled, pts), 1e-6});
                double ev = 0, eg = 0;
                for (size_t i = 0; i < ref.size(); ++i) {
                    ev = std::max(ev, double(std::fabs(out[i].x - ref[i].value)));
                    eg = std::max({eg, double(std::fabs(out[i].y - ref[i].gradient.x)), double(std::fabs(out[i].z - ref[i].gradient.y))});
                }
                EXPECT_LE(ev, vtol) << t.name << " " << cells << " cells" << (aniso ? " aniso" : "");
                EXPECT_LE(eg, gtol) << t.name << " " << cells << " cells" << (aniso ? " aniso" : "");
                ++cases;
            }
        }
    }
    EXPECT_GE(cases, 8 * 20);
}
}  // namespace
