// The baked density mode (docs/model.md section 5): a density-role spot layer with `bake` is evaluated
// once, tiled with its bake period, on a grid of texels_per_cell^2 texels per cell, and every density
// or kernel-choice source that reads it becomes an image density over that grid. These tests check the
// grid against the exact layer (tiled with the same period) at its texel centres, through a reader of
// another cell size, its periodicity, the bilinear bounds between texels, the packed features (the
// shader no longer evaluates the layer) and the JSON round trip.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "lcsn/asset.hpp"
#include "lcsn/compiled.hpp"
#include "lcsn/evaluate.hpp"
#include "lcsn/gpu_layout.hpp"
#include "lcsn/gpu_pack.hpp"

namespace {

using namespace lcsn;

constexpr glm::ivec2 kPeriod{4, 3};  // bake period, density-layer cells
constexpr int kTexels = 5;           // texels per cell
constexpr int kDensityCell = 4, kReaderCell = 2;

// Layer 0 (cell 2) keeps impulses by layer 2, layer 1 (cell 1) chooses its kernel by it; layer 2 is a
// cell-4 spot density layer, baked (`bake`) or not.
Texture model(bool bake) {
    Gaussian g;
    g.sigma = {0.12, 0.07};
    SpotLayer a;
    a.cell_size = kReaderCell;
    a.distribution.type = DistributionType::Poisson;
    a.distribution.mean = 5;
    a.weights = WeightMode::AbsoluteUniform;
    a.density = DensityLayer{2};
    a.kernels = {Kernel{{g}}};
    SpotLayer b = a;
    b.cell_size = 1;
    b.density = std::monostate{};
    b.kernel_select.mode = KernelSelectMode::Density;
    b.kernel_select.density = DensityLayer{2};
    b.kernels = {Kernel{{g}}, Kernel{{g}}};
    SpotLayer d;
    d.role = LayerRole::Density;
    d.cell_size = kDensityCell;
    d.distribution.type = DistributionType::Poisson;
    d.distribution.mean = 3;
    d.density_map = {0.5, 0.45};
    Gaussian big;
    big.sigma = {0.45, 0.45};
    d.kernels = {Kernel{{big}}};
    if (bake) {
        d.bake.period = kPeriod;
        d.bake.texels_per_cell = kTexels;
    }
    Texture t;
    t.name = "density-bake";
    t.seed = 11;
    t.layers = {a, b, d};
    validate(t, "bake");
    return t;
}

// The reader layer's density at texture point (x, y) (texture units).
float reader_density(const CompiledTexture& tex, int layer, const CDensity& d, double x, double y) {
    const int cs = std::get<CSpot>(tex.layers[static_cast<size_t>(layer)].body).cell_size;
    const double gx = x / cs, gy = y / cs;
    const glm::ivec2 cell(static_cast<int>(std::floor(gx)), static_cast<int>(std::floor(gy)));
    const glm::vec2 local(static_cast<float>(gx - cell.x), static_cast<float>(gy - cell.y));
    return eval_density(tex, d, cs, cell, local);
}

TEST(DensityBake, GridIsTheTiledLayerAtItsTexelCentres) {
    const CompiledTexture baked = compile(model(true));
    // The exact reference for the grid: the same layer tiled with the bake period (tile_period P x 4).
    Texture tiled_model = model(false);
    tiled_model.tile_period = kPeriod * kDensityCell;
    validate(tiled_model, "tiled");
    const CompiledTexture tiled = compile(tiled_model);
    const CSpot& a = std::get<CSpot>(baked.layers[0].body);
    const CSpot& b = std::get<CSpot>(baked.layers[1].body);
    ASSERT_EQ(a.density.type, CDensity::Image);
    ASSERT_TRUE(a.density.baked);
    EXPECT_EQ(a.density.period, kPeriod * kDensityCell / kReaderCell);
    EXPECT_EQ(a.density.size, kPeriod * kTexels);
    ASSERT_EQ(b.select_density.type, CDensity::Image);
    EXPECT_EQ(b.select_density.period, kPeriod * kDensityCell);
    EXPECT_EQ(b.select_density.texels, a.density.texels);
    // Texel centres over two periods (negative coordinates included), read through both readers.
    int checked = 0;
    float lo = 1.f, hi = 0.f;
    for (int j = -kPeriod.y * kTexels; j < kPeriod.y * kTexels; ++j)
        for (int i = -kPeriod.x * kTexels; i < kPeriod.x * kTexels; ++i) {
            const double x = (i + 0.5) / kTexels * kDensityCell, y = (j + 0.5) / kTexels * kDensityCell;
            const float exact = eval_density_layer(tiled, 2, split_point({x, y}));
            EXPECT_NEAR(reader_density(baked, 0, a.density, x, y), exact, 1e-5f) << i << ", " << j;
            EXPECT_NEAR(reader_density(baked, 1, b.select_density, x, y), exact, 1e-5f) << i << ", " << j;
            lo = std::min(lo, exact);
            hi = std::max(hi, exact);
            ++checked;
        }
    EXPECT_EQ(checked, 4 * kPeriod.x * kPeriod.y * kTexels * kTexels);
    EXPECT_LT(lo + 0.2f, hi) << "the field varies: the test would catch a misplaced grid";
}

TEST(DensityBake, ReadIsPeriodicAndBilinearBetweenTexels) {
    const CompiledTexture baked = compile(model(true));
    const CSpot& a = std::get<CSpot>(baked.layers[0].body);
    const glm::dvec2 span = glm::dvec2(kPeriod * kDensityCell);  // texture units of one baked period
    const int w = a.density.size.x, h = a.density.size.y;
    for (int k = 0; k < 200; ++k) {
        const double x = std::fmod(k * 0.7371, span.x), y = std::fmod(k * 1.1937, span.y);
        const float d = reader_density(baked, 0, a.density, x, y);
        EXPECT_EQ(d, reader_density(baked, 0, a.density, x - 3 * span.x, y + 2 * span.y));
        // Between the four texels around the point.
        const double u = x / span.x * w - 0.5, v = y / span.y * h - 0.5;
        const int i0 = static_cast<int>(std::floor(u)), j0 = static_cast<int>(std::floor(v));
        float lo = 1.f, hi = 0.f;
        for (int dj = 0; dj < 2; ++dj)
            for (int di = 0; di < 2; ++di) {
                const int ii = ((i0 + di) % w + w) % w, jj = ((j0 + dj) % h + h) % h;
                const float t = a.density.texels[static_cast<size_t>(jj * w + ii)];
                lo = std::min(lo, t);
                hi = std::max(hi, t);
            }
        EXPECT_GE(d, lo - 1e-6f);
        EXPECT_LE(d, hi + 1e-6f);
    }
}

TEST(DensityBake, PackedDataReadsAnImageNotTheLayer) {
    namespace L = gpu_layout;
    const GpuData exact = pack_gpu_data(compile(model(false)));
    const GpuData baked = pack_gpu_data(compile(model(true)));
    EXPECT_NE(exact.features & L::kFeatureDensityLayers, 0);
    EXPECT_EQ(baked.features & L::kFeatureDensityLayers, 0) << "no backend evaluates the baked layer";
    EXPECT_NE(baked.features & L::kFeatureDensityMaps, 0);
}

TEST(DensityBake, MomentsAreTheExactModes) {
    const CompiledTexture exact = compile(model(false)), baked = compile(model(true));
    for (int i = 0; i < 3; ++i) {
        EXPECT_EQ(layer_mean(exact.layers[static_cast<size_t>(i)]), layer_mean(baked.layers[static_cast<size_t>(i)])) << i;
        EXPECT_EQ(layer_stddev(exact.layers[static_cast<size_t>(i)]), layer_stddev(baked.layers[static_cast<size_t>(i)])) << i;
    }
}

TEST(DensityBake, RoundTripsThroughJson) {
    const Texture t = model(true);
    const std::string text = to_json(t);
    EXPECT_NE(text.find("\"bake\""), std::string::npos);
    const Texture back = parse_asset(text, "bake.lcsn.json");
    const auto& d = std::get<SpotLayer>(back.layers[2]);
    EXPECT_EQ(d.bake.period, kPeriod);
    EXPECT_EQ(d.bake.texels_per_cell, kTexels);
    EXPECT_EQ(to_json(back), text);
    EXPECT_EQ(to_json(model(false)).find("\"bake\""), std::string::npos) << "written only when set";
}

}  // namespace
