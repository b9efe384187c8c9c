// The affine lattice of a spot layer (SpotLayer::lattice, docs/model.md section 1): layer coordinates
// g = M p / N. Checked against the square lattice (the same layer with M = I, evaluated at M p), the
// splat renderer against the point evaluator, the GPU packer's LATTICE record; the moments are in
// test_statistics.cpp (Stats.AffineLatticeMoments).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <string>

#include "lcsn/gpu_pack.hpp"
#include "test_support.hpp"

using namespace lcsn_test;

namespace {

Texture lattice_texture(std::array<int, 4> m, int cell_size) {
    SpotLayer l = spot({kernel({gaussian(0.3, 0.15, 0.4, {0.1, -0.05})}), kernel({gaussian(0.2, 0.2)})}, jittered(1, 0.8),
                       WeightMode::SignedUniform);
    l.kernel_select.mode = KernelSelectMode::Cell;
    l.kernel_select.grid = {2, 1};
    l.cell_size = cell_size;
    l.lattice = m;
    return texture({l}, 5);
}

}  // namespace

// f_M(p) = f_I(M p) and grad f_M(p) = M^T grad f_I(M p): the affine layer is the square one seen through
// the linear map. Float tolerance: the two paths round M p differently (1e-5 of the value range,
// 1e-4 of the largest gradient), at points near the origin and far from it.
TEST(AffineLattice, IsTheSquareLatticeThroughTheMap) {
    const std::array<int, 4> m{3, -1, 1, 2};
    const int N = 8;
    const CompiledTexture a = compile(lattice_texture(m, N));
    const CompiledTexture id = compile(lattice_texture({1, 0, 0, 1}, N));
    ASSERT_TRUE(spot_of(a, 0).affine);
    ASSERT_FALSE(spot_of(id, 0).affine);
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(-40.0, 40.0);
    double vmax = 0.0, gmax = 0.0, dv = 0.0, dg = 0.0;
    int n = 0;
    for (const double base : {0.0, 3.0e6}) {
        for (int i = 0; i < 4000; ++i) {
            const glm::dvec2 p(base + u(rng), -base + u(rng));
            const glm::dvec2 q(m[0] * p.x + m[1] * p.y, m[2] * p.x + m[3] * p.y);
            const Sample sa = eval_layer_raw(a, 0, split_point(p)), si = eval_layer_raw(id, 0, split_point(q));
            const glm::vec2 gi(m[0] * si.gradient.x + m[2] * si.gradient.y, m[1] * si.gradient.x + m[3] * si.gradient.y);
            vmax = std::max(vmax, double(std::fabs(si.value)));
            gmax = std::max(gmax, double(std::max(std::fabs(gi.x), std::fabs(gi.y))));
            dv = std::max(dv, double(std::fabs(sa.value - si.value)));
            dg = std::max(dg, double(std::max(std::fabs(sa.gradient.x - gi.x), std::fabs(sa.gradient.y - gi.y))));
            ++n;
        }
    }
    std::printf("  affine vs square through M: %d points, max |dv| %.3g (max |v| %.3g), max |dg| %.3g (max |g| %.3g)\n", n,
                dv, vmax, dg, gmax);
    EXPECT_EQ(n, 8000);
    EXPECT_GT(vmax, 0.1);
    EXPECT_LE(dv, 1e-5 * vmax);
    EXPECT_LE(dg, 1e-4 * gmax);
}

// The splat renderer handles the affine map (parallelogram footprint per tile, gradient M^T / N) and
// agrees with the point evaluator as for square lattices (Render.SplatMatchesPointEvaluator's tolerances).
TEST(AffineLattice, SplatMatchesPointEvaluator) {
    for (const std::array<int, 4> m : {std::array<int, 4>{3, -1, 1, 2}, std::array<int, 4>{1, 1, 0, 1},
                                       std::array<int, 4>{-2, 0, 1, -3}}) {
        const CompiledTexture tex = compile(lattice_texture(m, 8));
        for (Channel ch : {Channel::Value, Channel::Gradient}) {
            RenderParams rp;
            rp.width = 100;
            rp.height = 70;
            rp.scale = 1.0 / 9.0;
            rp.origin = {101.7, -55.2};
            rp.channel = ch;
            rp.threads = 2;
            const Image sa = render(tex, rp);
            rp.splat = false;
            const Image pb = render(tex, rp);
            ASSERT_EQ(sa.pixels.size(), pb.pixels.size());
            double lo = 1e30, hi = -1e30, amax = 0.0, diff = 0.0;
            for (size_t i = 0; i < sa.pixels.size(); ++i) {
                lo = std::min(lo, double(pb.pixels[i]));
                hi = std::max(hi, double(pb.pixels[i]));
                amax = std::max(amax, std::fabs(double(pb.pixels[i])));
                diff = std::max(diff, std::fabs(double(sa.pixels[i]) - pb.pixels[i]));
            }
            std::printf("  M [[%d, %d], [%d, %d]] %s: max |splat - point| %.3g (range %.3g, max |x| %.3g)\n", m[0], m[1],
                        m[2], m[3], ch == Channel::Value ? "value" : "gradient", diff, hi - lo, amax);
            EXPECT_GT(hi - lo, 0.1);
            if (ch == Channel::Value)
                EXPECT_LE(diff, 1e-5 * (hi - lo));
            else
                EXPECT_LE(diff, 1e-4 * amax);
        }
    }
}

// The GPU data carries the lattice in the spot record's LATTICE vec4 (M row-major, exact integers);
// the identity is packed as (1, 0, 0, 1). Parity of the shaders: tests/gpu (targeted texture
// "affine-lattice-rotated-sheared"). An entry past the limit is refused, naming the field.
TEST(AffineLattice, GpuPackCarriesIt) {
    namespace L = lcsn::gpu_layout;
    const auto lattice_of = [](const std::vector<glm::vec4>& d) {
        const int rec = static_cast<int>(d[L::kHeaderLayers].x);
        const glm::vec4 v = d[static_cast<size_t>(rec + L::kSpotLattice)];
        return std::array<float, 4>{v.x, v.y, v.z, v.w};
    };
    EXPECT_EQ(lattice_of(lcsn::pack_gpu(compile(lattice_texture({3, -1, 1, 2}, 8)))), (std::array<float, 4>{3, -1, 1, 2}));
    EXPECT_EQ(lattice_of(lcsn::pack_gpu(compile(lattice_texture({1, 0, 0, 1}, 8)))), (std::array<float, 4>{1, 0, 0, 1}));
    CompiledTexture bad = compile(lattice_texture({3, -1, 1, 2}, 8));
    std::get<lcsn::CSpot>(bad.layers[0].body).lattice[2] = 65;
    try {
        lcsn::pack_gpu(bad);
        ADD_FAILURE() << "no error";
    } catch (const std::invalid_argument& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find("layers[0].lattice[1][0]"), std::string::npos) << msg;
    }
}
