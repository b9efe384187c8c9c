// The shader library's own logic, run on the CPU: generate.py --cpp renders the GLSL dialect as C++
// over glm (out/inout -> references, float literals -> float, swizzles -> helpers), compiled here
// with -ffp-contract=off. It must match the CPU reference evaluator BIT FOR BIT on every texture:
// this proves the library mirrors authoring/src/evaluate.cpp operation for operation, independently
// of any GPU driver (the GPU tests then only measure the driver's exp / sin / cos / division).
#include <gtest/gtest.h>

#include <cstring>

#include "lcsn/prng.hpp"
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
