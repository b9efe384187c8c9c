// lcsn::gl::GpuRenderer (the runner `lcsn render --backend gl` and the viewer will use) against the
// CPU point evaluator: value, gradient and normal images, pixel for pixel like lcsn::render().
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "harness.hpp"
#include "lcsn/render.hpp"
#include "textures.hpp"

using namespace lcsn;
using namespace lcsn::gputest;

TEST(GpuRenderer, MatchesCpuRenderInEveryChannel) {
    // Desktop through the texture, ES through the uniform array (one program each: llvmpipe's JIT is the cost).
    for (auto [api, path] : {std::pair{gl::Api::Desktop, gl::DataPath::Texture}, std::pair{gl::Api::ES, gl::DataPath::Array}}) {
        gl::Context& ctx = context(api);
        {
            gl::GpuRenderer::Options o;
            o.path = path;
            o.tile = 32;  // several tiles, a partial one included
            gl::GpuRenderer r(ctx, o);
            int cases = 0;
            for (const TestTexture& t : all_textures()) {
                if (t.name != "fig6-fabric-weave" && t.name != "tileable") continue;
                ++cases;
                r.set_texture(t.compiled);
                for (Channel ch : {Channel::Value, Channel::Gradient, Channel::Normal}) {
                    RenderParams rp;
                    rp.width = 40;
                    rp.height = 36;
                    rp.origin = {-1000003.25, 20.5};
                    rp.scale = 1.0 / 7.0;
                    rp.channel = ch;
                    rp.bump = 0.05f;
                    rp.splat = false;  // the CPU point evaluator, pixel by pixel
                    rp.threads = 1;
                    const Image cpu = render(t.compiled, rp);
                    const Image gpu = r.render(rp);
                    ASSERT_EQ(gpu.pixels.size(), cpu.pixels.size());
                    double err = 0.0, lo = 1e30, hi = -1e30;
                    for (size_t i = 0; i < cpu.pixels.size(); ++i) {
                        err = std::max(err, static_cast<double>(std::fabs(gpu.pixels[i] - cpu.pixels[i])));
                        lo = std::min(lo, static_cast<double>(cpu.pixels[i]));
                        hi = std::max(hi, static_cast<double>(cpu.pixels[i]));
                    }
                    const double tol = ch == Channel::Value ? 1e-4 : 1e-4 * std::max(hi - lo, 1e-6);
                    EXPECT_LE(err, tol) << ctx.info().summary() << " " << gl::to_string(path) << " " << t.name << " channel "
                                        << static_cast<int>(ch);
                }
            }
            EXPECT_EQ(cases, 2) << "fig6-fabric-weave or tileable is missing from the catalogue";
        }
    }
}

// gl::feature_defines compiles out the features a texture does not use (LRP, density layers,
// profile / image densities): every texture, rendered by a program built with its own feature
// options, matches the CPU point evaluator as the full program does. One program per distinct set.
TEST(GpuRenderer, FeatureDefinesKeepEveryTextureExact) {
    gl::Context& ctx = context(gl::Api::Desktop);
    std::map<std::string, std::vector<const TestTexture*>> by_defines;
    std::map<std::string, gl::Defines> defines_of;
    const std::vector<TestTexture> all = all_textures();
    for (const TestTexture& t : all) {
        const gl::Defines d = gl::feature_defines(pack_gpu_data(t.compiled));
        std::string key;
        for (const auto& [n, v] : d) key += n + "=" + v + " ";
        by_defines[key].push_back(&t);
        defines_of[key] = d;
    }
    EXPECT_GE(by_defines.size(), 3u);  // the texture set covers several feature combinations
    for (const auto& [key, textures] : by_defines) {
        gl::GpuRenderer::Options o;
        o.asset_features = false;          // the options explicitly, as feature_defines gives them
        o.extra_defines = defines_of[key];
        gl::GpuRenderer r(ctx, o);
        for (const TestTexture* t : textures) {
            r.set_texture(t->compiled);
            RenderParams rp;
            rp.width = 24;
            rp.height = 16;
            rp.origin = {-3.25, 20.5};
            rp.scale = 1.0 / 5.0;
            rp.channel = Channel::Value;
            rp.splat = false;
            rp.threads = 1;
            const Image cpu = render(t->compiled, rp);
            const Image gpu = r.render(rp);
            ASSERT_EQ(gpu.pixels.size(), cpu.pixels.size());
            double err = 0.0;
            for (size_t i = 0; i < cpu.pixels.size(); ++i)
                err = std::max(err, static_cast<double>(std::fabs(gpu.pixels[i] - cpu.pixels[i])));
            EXPECT_LE(err, 1e-4) << t->name << " with {" << key << "}";
        }
    }
}
