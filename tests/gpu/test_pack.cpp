// The GPU data packer (authoring/include/lcsn/gpu_pack.hpp): layout, exact integers, validation.
// The records are read back through the SHADER's own reading (lcsn_impl_load_spot and friends of the
// shader-as-C++ build, generate.py --cpp), so a packer/shader offset mismatch fails here.
#include <gtest/gtest.h>

#include <sstream>
#include <stdexcept>

#include "lcsn/gpu_pack.hpp"
#include "lcsn/evaluate.hpp"
#include "lcsn/prng.hpp"
#include "textures.hpp"
#include "lcsn_shader.hpp"  // the shader library as C++ (generated into the build folder)

using namespace lcsn;
using namespace lcsn::gputest;
namespace L = lcsn::gpu_layout;

namespace {

uint32_t word(float hi, float lo) { return (static_cast<uint32_t>(hi) << 16u) | static_cast<uint32_t>(lo); }
int rec_of(const GpuData& g, int i) { return static_cast<int>(g.data[static_cast<size_t>(L::kHeaderLayers + i / 4)][i % 4]); }

TEST(GpuPack, HeaderAndRecordsOfEveryTexture) {
    namespace S = lcsn_shader;
    int spot_layers = 0, lrp_layers = 0, textures = 0;
    for (const TestTexture& t : all_textures()) {
        const GpuData g = pack_gpu_data(t.compiled);
        SCOPED_TRACE(t.name);
        ++textures;
        ASSERT_GE(g.data.size(), static_cast<size_t>(L::kHeaderSize));
        S::lcsn_test_data = &g.data;
        EXPECT_TRUE(S::lcsn_supported());
        EXPECT_EQ(static_cast<size_t>(S::lcsn_layer_count()), t.compiled.layers.size());
        EXPECT_EQ(static_cast<size_t>(g.data[L::kHeaderInfo].z), g.data.size());
        EXPECT_EQ(g.height, static_cast<int>((g.data.size() + 255) / 256));
        EXPECT_EQ(g.data[L::kHeaderOutput].y, static_cast<float>(t.compiled.output_norm * t.compiled.output.amplitude));
        for (size_t i = 0; i < t.compiled.layers.size(); ++i) {
            const int rec = S::lcsn_impl_layer_record(static_cast<int>(i));
            ASSERT_GE(rec, L::kHeaderSize);
            ASSERT_LT(static_cast<size_t>(rec), g.data.size());
            const CLayer& l = t.compiled.layers[i];
            const auto* sp = std::get_if<CSpot>(&l.body);
            if (!sp) {
                ++lrp_layers;
                const CLrp& lr = std::get<CLrp>(l.body);
                const glm::vec4 sd = S::lcsn_fetch(rec + LCSN_REC_SEED);
                EXPECT_EQ(S::lcsn_impl_word(sd.x, sd.y), lr.seed) << "LRP seed survives as two 16-bit halves";
                EXPECT_EQ(static_cast<size_t>(S::lcsn_fetch(rec + LCSN_REC_KIND).w), lr.strata.size());
                continue;
            }
            ++spot_layers;
            // The spot record as the shader loads it (every field of lcsn_impl_Spot).
            const S::lcsn_impl_Spot p = S::lcsn_impl_load_spot(rec, S::lcsn_impl_spec_covers(rec));
            EXPECT_EQ(p.seed, sp->seed) << "seed survives as two 16-bit halves";
            EXPECT_EQ(p.cell_size, sp->cell_size);
            EXPECT_EQ(p.period, sp->period);
            EXPECT_EQ(p.support, sp->support);
            EXPECT_EQ(p.cut, glm::vec3(sp->m_max, sp->alpha, sp->beta));
            EXPECT_EQ(p.distribution, sp->distribution);
            EXPECT_EQ(p.subdivisions, sp->subdivisions);
            EXPECT_EQ(p.jitter, sp->jitter);
            EXPECT_EQ(p.weights, sp->weights);
            EXPECT_EQ(p.poisson_lo, sp->poisson_lo);
            ASSERT_EQ(static_cast<size_t>(p.poisson_size), sp->poisson_table.size());
            EXPECT_EQ(p.keep, sp->density.type);
            if (sp->density.type == CDensity::Layer) EXPECT_EQ(p.keep_layer, sp->density.layer);
            EXPECT_EQ(p.select_mode, sp->select_mode);
            EXPECT_EQ(p.select_type, sp->select_density.type);
            if (sp->select_density.type == CDensity::Layer) EXPECT_EQ(p.select_layer, sp->select_density.layer);
            EXPECT_EQ(p.grid, sp->grid);
            EXPECT_EQ(static_cast<size_t>(p.kernels), sp->kernels.size());
            EXPECT_EQ(p.rotation, glm::vec3(sp->rotation.min, sp->rotation.range, static_cast<float>(sp->rotation.layer)));
            EXPECT_EQ(p.scale, glm::vec3(sp->scale.min, sp->scale.range, static_cast<float>(sp->scale.layer)));
            // Poisson entries as the shader's binary search reads them.
            for (size_t k = 0; k < sp->poisson_table.size(); ++k) {
                const glm::vec4 e = S::lcsn_fetch(p.poisson_table + static_cast<int>(k / 2));
                EXPECT_EQ(k % 2 ? S::lcsn_impl_word(e.z, e.w) : S::lcsn_impl_word(e.x, e.y), sp->poisson_table[k]) << "Poisson entry " << k;
            }
            // Impulse counts as the shader draws them, against the reference's, for a few cell streams.
            for (uint32_t c = 0; c < 8; ++c) {
                uint32_t rs = cell_seed(static_cast<int32_t>(c * 7919u), -static_cast<int32_t>(c), sp->seed), rc = rs;
                S::lcsn_impl_Spot q = p;
                EXPECT_EQ(S::lcsn_impl_impulse_count(q, rs), impulse_count(*sp, rc));
                EXPECT_EQ(rs, rc) << "the count draws as many words as the reference";
            }
            // Kernels: the shader's kernel table gives each kernel's Gaussian block and count; the pairs
            // hold exactly the compiled float32 values (pair layout from the schema, LCSN_GAUSS_*).
            for (size_t k = 0; k < sp->kernels.size(); ++k) {
                const glm::ivec2 kr = S::lcsn_impl_kernel_range(p.kernel_table, static_cast<int>(k));
                ASSERT_EQ(kr.y, sp->kernels[k].count);
                for (int j = 0; j < kr.y; ++j) {
                    const CGaussian& c = sp->gaussians[static_cast<size_t>(sp->kernels[k].first + j)];
                    const int pair = kr.x + LCSN_GAUSS_SIZE * (j / 2);
                    const glm::vec4 a = S::lcsn_fetch(pair + (j % 2 ? LCSN_GAUSS_SECOND : LCSN_GAUSS_FIRST));
                    const glm::vec4 x = S::lcsn_fetch(pair + LCSN_GAUSS_CROSS);
                    EXPECT_EQ(a, glm::vec4(c.amp, c.center.x, c.center.y, c.pxx));
                    EXPECT_EQ(j % 2 ? x.z : x.x, c.pxy);
                    EXPECT_EQ(j % 2 ? x.w : x.y, c.pyy);
                }
            }
        }
        // describe_gpu_data: one line per vec4 of the header and of every record, named by the schema.
        const std::string text = describe_gpu_data(g);
        size_t described = 0;
        std::istringstream lines(text);
        for (std::string ln; std::getline(lines, ln);)
            if (ln.find_first_not_of(' ') != std::string::npos && ln[ln.find_first_not_of(' ')] == '[') ++described;
        size_t expected = L::kHeaderSize;
        for (const CLayer& l : t.compiled.layers) {
            const auto* lr = std::get_if<CLrp>(&l.body);
            expected += lr ? static_cast<size_t>(L::kLrpStrata + L::kLrpStratumSize * static_cast<int>(lr->strata.size()))
                           : static_cast<size_t>(L::kSpotSize);
        }
        EXPECT_EQ(described, expected) << text;
        for (const L::Field& f : L::kFields)
            if (std::string(f.record) == "HDR") EXPECT_NE(text.find(std::string(") ") + f.name), std::string::npos) << f.name;
        const std::string info = "[" + std::to_string(L::kHeaderInfo) + "] (" + std::to_string(L::kVersion) + ", " +
                                 std::to_string(t.compiled.layers.size()) + ", " + std::to_string(g.data.size()) + ", ";
        EXPECT_NE(text.find(info), std::string::npos) << "header INFO printed with its values: " << info;
        EXPECT_EQ(gpu_texture_texels(g).size(), static_cast<size_t>(g.width) * g.height * 4u);
    }
    // The catalogue really was walked (a renamed or filtered catalogue cannot pass empty).
    EXPECT_GE(textures, 20);
    EXPECT_GE(spot_layers, textures);
    EXPECT_GE(lrp_layers, 2);
}

TEST(GpuPack, FeatureBitsAndNeeds) {
    int with_per_impulse = 0, with_kernel_choice = 0, textures = 0;
    for (const TestTexture& t : all_textures()) {
        ++textures;
        const GpuData g = pack_gpu_data(t.compiled);
        bool lrp = false, dl = false, maps = false, per_impulse = false, kernel_choice = false;
        for (const CLayer& l : t.compiled.layers) {
            if (std::holds_alternative<CLrp>(l.body)) lrp = true;
            if (const auto* sp = std::get_if<CSpot>(&l.body)) {
                dl |= sp->density.type == CDensity::Layer || sp->select_density.type == CDensity::Layer || sp->rotation.layer >= 0 ||
                      sp->scale.layer >= 0;
                for (const CDensity* d : {&sp->density, &sp->select_density})
                    maps |= d->type == CDensity::Profile || d->type == CDensity::Image;
                kernel_choice |= l.role == LayerRole::Output && sp->kernels.size() != 1;
                per_impulse |= l.role == LayerRole::Output &&
                               (sp->rotation.range != 0.f || sp->scale.range != 0.f || sp->kernels.size() != 1);
            }
        }
        EXPECT_EQ((g.features & L::kFeatureLrp) != 0, lrp) << t.name;
        EXPECT_EQ((g.features & L::kFeatureDensityLayers) != 0, dl) << t.name;
        EXPECT_EQ((g.features & L::kFeatureDensityMaps) != 0, maps) << t.name;
        EXPECT_EQ((g.features & L::kFeatureFilterPerImpulse) != 0, per_impulse) << t.name;
        with_per_impulse += per_impulse ? 1 : 0;
        EXPECT_EQ((g.features & L::kFeatureKernelPerImpulse) != 0, kernel_choice) << t.name;
        with_kernel_choice += kernel_choice ? 1 : 0;
        // Within the shader's default loop bounds (from the schema, as the shader's LCSN_MAX_* are).
        EXPECT_LE(g.max_impulses, L::kShaderMaxImpulses) << t.name;
        EXPECT_LE(g.max_cell_span, L::kShaderMaxCellSpan) << t.name;
        EXPECT_LE(g.max_gaussians, L::kShaderMaxGaussians) << t.name;
        EXPECT_LE(g.max_shapes, L::kShaderMaxShapes) << t.name;
        EXPECT_LE(g.max_cosines, L::kShaderMaxCosines) << t.name;
        EXPECT_LE(g.max_strata, L::kShaderMaxStrata) << t.name;
        EXPECT_LE(static_cast<int>(g.data[L::kHeaderInfo].y), L::kShaderMaxLayers) << t.name;
    }
    // Both kinds are in the catalogue, so the filtered parity tests run both programs.
    EXPECT_GT(with_per_impulse, 0);
    EXPECT_LT(with_per_impulse, textures);
    EXPECT_GT(with_kernel_choice, 0);
    EXPECT_LT(with_kernel_choice, textures);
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
