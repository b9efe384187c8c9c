// The GPU data packer (authoring/include/lcsn/gpu_pack.hpp): layout, exact integers, validation.
#include <gtest/gtest.h>

#include <stdexcept>

#include "lcsn/gpu_pack.hpp"
#include "lcsn/prng.hpp"
#include "textures.hpp"

using namespace lcsn;
using namespace lcsn::gputest;
namespace L = lcsn::gpu_layout;

namespace {

uint32_t word(float hi, float lo) { return (static_cast<uint32_t>(hi) << 16u) | static_cast<uint32_t>(lo); }
int rec_of(const GpuData& g, int i) { return static_cast<int>(g.data[static_cast<size_t>(L::kHeaderLayers + i / 4)][i % 4]); }

TEST(GpuPack, HeaderAndRecordsOfEveryTexture) {
    for (const TestTexture& t : all_textures()) {
        const GpuData g = pack_gpu_data(t.compiled);
        SCOPED_TRACE(t.name);
        ASSERT_GE(g.data.size(), static_cast<size_t>(L::kHeaderSize));
        EXPECT_EQ(g.data[L::kHeaderInfo].x, static_cast<float>(L::kVersion));
        EXPECT_EQ(static_cast<size_t>(g.data[L::kHeaderInfo].y), t.compiled.layers.size());
        EXPECT_EQ(static_cast<size_t>(g.data[L::kHeaderInfo].z), g.data.size());
        EXPECT_EQ(g.height, static_cast<int>((g.data.size() + 255) / 256));
        EXPECT_EQ(g.data[L::kHeaderOutput].y, static_cast<float>(t.compiled.output_norm * t.compiled.output.amplitude));
        for (size_t i = 0; i < t.compiled.layers.size(); ++i) {
            const int rec = rec_of(g, static_cast<int>(i));
            ASSERT_GT(rec, 0);
            ASSERT_LT(static_cast<size_t>(rec), g.data.size());
            const CLayer& l = t.compiled.layers[i];
            const glm::vec4 seed = g.data[static_cast<size_t>(rec + L::kLayerSeed)];
            const auto* sp = std::get_if<CSpot>(&l.body);
            const uint32_t s = sp ? sp->seed : std::get<CLrp>(l.body).seed;
            EXPECT_EQ(word(seed.x, seed.y), s) << "seed survives as two 16-bit halves";
            if (!sp) continue;
            const glm::vec4 pt = g.data[static_cast<size_t>(rec + L::kSpotPoisson)];
            ASSERT_EQ(static_cast<size_t>(pt.z), sp->poisson_table.size());
            for (size_t k = 0; k < sp->poisson_table.size(); ++k) {
                const glm::vec4 e = g.data[static_cast<size_t>(pt.w) + k / 2];
                EXPECT_EQ(k % 2 ? word(e.z, e.w) : word(e.x, e.y), sp->poisson_table[k]) << "Poisson entry " << k;
            }
            // Gaussians: pairs of 3 vec4 per kernel, exactly the compiled float32 values.
            const int table = static_cast<int>(g.data[static_cast<size_t>(rec + L::kSpotRotation)].x);
            for (size_t k = 0; k < sp->kernels.size(); ++k) {
                const glm::vec4 kt = g.data[static_cast<size_t>(table) + k / 2];
                const int block = static_cast<int>(k % 2 ? kt.z : kt.x), count = static_cast<int>(k % 2 ? kt.w : kt.y);
                ASSERT_EQ(count, sp->kernels[k].count);
                for (int j = 0; j < count; ++j) {
                    const CGaussian& c = sp->gaussians[static_cast<size_t>(sp->kernels[k].first + j)];
                    const glm::vec4 a = g.data[static_cast<size_t>(block + 3 * (j / 2) + j % 2)];
                    const glm::vec4 p = g.data[static_cast<size_t>(block + 3 * (j / 2) + 2)];
                    EXPECT_EQ(a, glm::vec4(c.amp, c.center.x, c.center.y, c.pxx));
                    EXPECT_EQ(j % 2 ? p.z : p.x, c.pxy);
                    EXPECT_EQ(j % 2 ? p.w : p.y, c.pyy);
                }
            }
        }
        EXPECT_FALSE(describe_gpu_data(g).empty());
        EXPECT_EQ(gpu_texture_texels(g).size(), static_cast<size_t>(g.width) * g.height * 4u);
    }
}

TEST(GpuPack, FeatureBitsAndNeeds) {
    for (const TestTexture& t : all_textures()) {
        const GpuData g = pack_gpu_data(t.compiled);
        bool lrp = false, dl = false;
        for (const CLayer& l : t.compiled.layers) {
            if (std::holds_alternative<CLrp>(l.body)) lrp = true;
            if (const auto* sp = std::get_if<CSpot>(&l.body))
                dl |= sp->density.type == CDensity::Layer || sp->select_density.type == CDensity::Layer || sp->rotation.layer >= 0 ||
                      sp->scale.layer >= 0;
        }
        EXPECT_EQ((g.features & L::kFeatureLrp) != 0, lrp) << t.name;
        EXPECT_EQ((g.features & L::kFeatureDensityLayers) != 0, dl) << t.name;
        EXPECT_LE(g.max_impulses, 512) << t.name;
        EXPECT_LE(g.max_cell_span, 19) << t.name;
        EXPECT_LE(g.max_gaussians, 64) << t.name;
    }
}

TEST(GpuPack, RejectsWhatTheShaderCannotEvaluate) {
    const TestTexture base = targeted_textures().front();
    {  // A density-role layer that itself reads a layer (the shader's density path is not recursive).
        CompiledTexture c = base.compiled;
        CLayer d = c.layers[0];
        d.role = LayerRole::Density;
        std::get<CSpot>(d.body).density.type = CDensity::Layer;
        std::get<CSpot>(d.body).density.layer = 1;
        c.layers.push_back(d);
        c.layers.push_back(d);
        EXPECT_THROW(pack_gpu_data(c), std::invalid_argument);
    }
    {  // A layer reference to an output layer.
        CompiledTexture c = base.compiled;
        std::get<CSpot>(c.layers[0].body).scale.layer = 0;
        std::get<CSpot>(c.layers[0].body).scale.range = 1.f;
        try {
            pack_gpu_data(c);
            FAIL();
        } catch (const std::invalid_argument& e) {
            EXPECT_NE(std::string(e.what()).find("layers[0].scale.layer"), std::string::npos) << e.what();
        }
    }
    {  // A kernel grid larger than the bank.
        CompiledTexture c = base.compiled;
        std::get<CSpot>(c.layers[0].body).grid = glm::ivec2(2, 2);
        EXPECT_THROW(pack_gpu_data(c), std::invalid_argument);
    }
}

}  // namespace
