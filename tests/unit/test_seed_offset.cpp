// The seed offset (docs/model.md section 7): realisation k of a texture, every layer seed replaced
// by reseed(seed, k) = seed ^ hash(uint(k)). The shaders apply the same function to the packed seeds
// (lcsn_reseed, LCSN_SEED_OFFSET), so the packed data of the offset texture must differ from the
// original's in the layer seed words only, by exactly that function. The Godot 4 pixel test checks
// a shader with LCSN_SEED_OFFSET against `lcsn render --reference --seed-offset`.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "../common/test_files.hpp"
#include "lcsn/asset.hpp"
#include "lcsn/compiled.hpp"
#include "lcsn/evaluate.hpp"
#include "lcsn/gpu_pack.hpp"
#include "lcsn/prng.hpp"

namespace {

using namespace lcsn;
namespace L = gpu_layout;

uint32_t word(const glm::vec4& v) { return (static_cast<uint32_t>(v.x) << 16) | static_cast<uint32_t>(v.y); }

TEST(SeedOffset, ZeroIsTheIdentityAndHashOfZeroIsZero) {
    EXPECT_EQ(hash_u32(0u), 0u);
    EXPECT_EQ(reseed(0x12345678u, 0), 0x12345678u);
    EXPECT_NE(reseed(0x12345678u, 1), 0x12345678u);
    EXPECT_NE(reseed(0x12345678u, 1), reseed(0x12345678u, 2));
}

// For every example: the offset texture's packed data equals the original's except the layer seed
// words, which are reseed(original, k); the statistics are the same; the values differ.
TEST(SeedOffset, PackedDataDiffersInTheLayerSeedsByReseed) {
    for (const char* name : {"fig1a-gaussian-noise", "fig3b-semi-regular", "fig6-fabric-weave",
                             "fig8-two-kernels-density-field"}) {
        SCOPED_TRACE(name);
        const CompiledTexture base = compile(load_asset(lcsn::test::example_path(name)));
        for (int k : {1, 7, -3}) {
            SCOPED_TRACE(k);
            CompiledTexture moved = base;
            apply_seed_offset(moved, k);
            const std::vector<glm::vec4> a = pack_gpu(base), b = pack_gpu(moved);
            ASSERT_EQ(a.size(), b.size());
            std::vector<bool> is_seed(a.size(), false);
            const int layers = static_cast<int>(a[L::kHeaderInfo].y);
            ASSERT_EQ(layers, static_cast<int>(base.layers.size()));
            for (int i = 0; i < layers; ++i) {
                const int rec = static_cast<int>(a[L::kHeaderLayers + i / 4][i % 4]);
                const size_t s = static_cast<size_t>(rec + L::kLayerSeed);
                is_seed[s] = true;
                EXPECT_EQ(word(b[s]), reseed(word(a[s]), k)) << "layer " << i;
                EXPECT_EQ(b[s].z, a[s].z) << "layer " << i << " mean";
                EXPECT_EQ(b[s].w, a[s].w) << "layer " << i << " stddev";
            }
            for (size_t i = 0; i < a.size(); ++i)
                if (!is_seed[i]) EXPECT_EQ(a[i], b[i]) << "vec4 " << i << " is not a seed and changed";
            // Another realisation: the value differs (fig3b's profile leaves areas with no impulses,
            // the same in every realisation: 25 of these 64 points differ there, 60+ elsewhere).
            int differ = 0;
            for (int j = 0; j < 64; ++j) {
                const glm::dvec2 p(0.37 + 1.13 * j, 0.61 + 0.71 * j);
                if (std::abs(evaluate(base, p).value - evaluate(moved, p).value) > 1e-4f) ++differ;
            }
            EXPECT_GT(differ, 16) << "of 64 points";
        }
        CompiledTexture same = base;
        apply_seed_offset(same, 0);
        EXPECT_EQ(pack_gpu(same), pack_gpu(base));
    }
}

}  // namespace
