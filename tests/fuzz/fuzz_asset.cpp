// Fuzz target: the asset loader, end to end. Text -> parse_asset (parse + validate) -> compile ->
// pack_gpu_data, then the CPU evaluator at a few points. A crash, a sanitizer report or one of these
// failed checks is a finding:
//   - parse_asset throws nothing but AssetError;
//   - compile / pack_gpu_data throw nothing but std::invalid_argument (their documented refusals);
//   - every evaluated value and gradient is finite;
//   - load -> save -> load is the identity: to_json of the reloaded model equals the first to_json.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "lcsn/asset.hpp"
#include "lcsn/compiled.hpp"
#include "lcsn/evaluate.hpp"
#include "lcsn/gpu_pack.hpp"

namespace {

[[noreturn]] void finding(const std::string& what) {
    std::fprintf(stderr, "fuzz_asset: %s\n", what.c_str());
    std::abort();
}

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
