// Fuzz target: the asset loader, end to end. Text -> parse_asset (parse + validate) -> save -> load,
// then compile -> pack_gpu_data and the CPU evaluator at a few points. A crash, a sanitizer report or
// one of these failed checks is a finding:
//   - parse_asset throws nothing but AssetError;
//   - compile / pack_gpu_data throw nothing but std::invalid_argument (their documented refusals);
//   - every evaluated value and gradient is finite;
//   - load -> save -> load is the identity: to_json of the reloaded model equals the first to_json.
//
// Two targets from this file (docs/reliability.md, "Fuzzing"):
//   - lcsn_fuzz_asset: every input is parsed, validated and round-tripped; compile, pack and evaluate
//     run on the models whose cost is bounded (small_model below). The moments computed by compile
//     (moments.cpp) grow with a kernel's reach in pixels of its period image, with the Gaussians of
//     the bank and with the density's period: a valid mutant of fig6 with one centre moved to 5 cells
//     takes 0.7 s of CPU under ASan, while a mutant that fails to parse takes 0.2 ms; the few slow
//     models set the rate.
//   - lcsn_fuzz_asset_full (LCSN_FUZZ_ASSET_FULL): the same checks on every valid model, no bound.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <variant>

#include "lcsn/asset.hpp"
#include "lcsn/compiled.hpp"
#include "lcsn/evaluate.hpp"
#include "lcsn/gpu_pack.hpp"
#include "lcsn/model.hpp"

namespace {

[[noreturn]] void finding(const std::string& what) {
    std::fprintf(stderr, "fuzz_asset: %s\n", what.c_str());
    std::abort();
}

#ifndef LCSN_FUZZ_ASSET_FULL
// The bound of lcsn_fuzz_asset: every spot layer reaches at most kMaxReach cells (R of `lcsn info`:
// kernel_support x the largest impulse scale), holds at most kMaxGaussians Gaussians in its bank,
// draws at most kMaxImpulses impulses per cell and has density periods and a kernel grid of at most
// kMaxPeriod cells per axis; at most kMaxLayers layers. The examples within it: every one but fig6
// (12 Gaussians). Under ASan a model within it compiles and evaluates in a few milliseconds.
constexpr double kMaxReach = 2.0;
constexpr size_t kMaxGaussians = 8;
constexpr double kMaxImpulses = 16.0;
constexpr int kMaxPeriod = 8;
constexpr size_t kMaxLayers = 4;

bool small_period(const lcsn::DensitySource& d) {
    glm::ivec2 p{1, 1};
    if (const auto* pr = std::get_if<lcsn::DensityProfile>(&d)) p = pr->period;
    if (const auto* im = std::get_if<lcsn::DensityImage>(&d)) p = im->period;
    return p.x <= kMaxPeriod && p.y <= kMaxPeriod;
}

bool small_model(const lcsn::Texture& t) {
    if (t.layers.size() > kMaxLayers) return false;
    for (const lcsn::Layer& layer : t.layers) {
        const auto* sp = std::get_if<lcsn::SpotLayer>(&layer);
        if (!sp) continue;
        const double cut = lcsn::cut_radius(sp->cutoff);
        size_t gaussians = 0;
        double reach = 0.0;
        for (const lcsn::Kernel& k : sp->kernels) {
            gaussians += k.gaussians.size();
            reach = std::max(reach, lcsn::kernel_support(k, cut) * std::max(sp->scale.min, sp->scale.max));
        }
        const lcsn::Distribution& d = sp->distribution;
        const double impulses = d.type == lcsn::DistributionType::Poisson ? d.mean
                                                                          : double(d.subdivisions) * d.subdivisions;
        const glm::ivec2 grid = sp->kernel_select.grid;
        if (reach > kMaxReach || gaussians > kMaxGaussians || impulses > kMaxImpulses || grid.x > kMaxPeriod ||
            grid.y > kMaxPeriod || !small_period(sp->density) || !small_period(sp->kernel_select.density))
            return false;
    }
    return true;
}
#endif

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    lcsn::Texture model;
    try {
        // No folder: a density image `file` resolves against the working directory (fuzz.sh runs in an
        // empty one), and an absolute path must be a regular image file.
        model = lcsn::parse_asset(text, "fuzz.lcsn.json");
    } catch (const lcsn::AssetError&) {
        return 0;
    }
    const std::string saved = lcsn::to_json(model);
    std::string again;
    try {
        again = lcsn::to_json(lcsn::parse_asset(saved, "fuzz.lcsn.json"));
    } catch (const lcsn::AssetError& e) {
        finding(std::string("the saved model does not load: ") + e.what() + "\n" + saved);
    }
    if (again != saved) finding("load -> save -> load differs:\n" + saved + "\n----\n" + again);

#ifndef LCSN_FUZZ_ASSET_FULL
    if (!small_model(model)) return 0;
#endif
    lcsn::CompiledTexture tex;
    try {
        tex = lcsn::compile(model);
        (void)lcsn::pack_gpu_data(tex);
    } catch (const std::invalid_argument&) {
        return 0;
    }
    const double points[][2] = {{0.0, 0.0}, {0.37, -1.5}, {-1234.5, 77.25}, {1e6 + 0.5, -3e5 - 0.25}};
    for (const auto& q : points) {
        const lcsn::Sample s = lcsn::evaluate(tex, lcsn::split_point({q[0], q[1]}));
        if (!std::isfinite(s.value) || !std::isfinite(s.gradient.x) || !std::isfinite(s.gradient.y))
            finding("non-finite sample at (" + std::to_string(q[0]) + ", " + std::to_string(q[1]) + "): value " +
                    std::to_string(s.value) + "\n" + saved);
    }
    return 0;
}
