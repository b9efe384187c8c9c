// Integer outputs on the GPU, bit-exact against the CPU (RGBA32UI render targets, floats compared
// by their bits): lcsn_hash, lcsn_cell_seed, lcsn_layer_seed, lcsn_rng_next streams, lcsn_u01,
// lcsn_rand_index over the golden vectors of tests/vectors/prng.json plus thousands of
// pseudo-random and edge-case inputs; impulse counts and kernel indices of every spot layer of every
// test texture (positions / weights / rotation / scale within 1e-6: they go through cos / sin / division).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>

#include "harness.hpp"
#include "lcsn/prng.hpp"
#include "textures.hpp"

using namespace lcsn;
using namespace lcsn::gputest;

namespace {

struct Inputs {
    std::vector<uint32_t> words;  // 4 per item
    void add(uint32_t a, uint32_t b, uint32_t c, uint32_t d) { words.insert(words.end(), {a, b, c, d}); }
    size_t size() const { return words.size() / 4; }
};

// Golden vectors + edge cases + 4096 pseudo-random items.
Inputs prng_inputs() {
    Inputs in;
    std::ifstream f(std::string(LCSN_SOURCE_DIR) + "/tests/vectors/prng.json");
    if (!f) throw std::runtime_error("tests/vectors/prng.json missing");
    const auto j = nlohmann::json::parse(f);
    for (const auto& v : j["hash_u32"]) in.add(v[0].get<uint32_t>(), 0, 0, v[0].get<uint32_t>());
    for (const auto& c : j["cells"])
        in.add(static_cast<uint32_t>(c["x"].get<int32_t>()), static_cast<uint32_t>(c["y"].get<int32_t>()),
               c["layer_seed"].get<uint32_t>(), c["seed"].get<uint32_t>());
    for (const auto& v : j["layer_seed"]) in.add(v[0].get<uint32_t>(), v[1].get<uint32_t>(), v[2].get<uint32_t>(), 0);
    for (uint32_t e : {0u, 1u, 2u, 0x7fffffffu, 0x80000000u, 0xfffffffeu, 0xffffffffu, 0x00ffffffu, 0x01000000u, 0xffff0000u})
        for (uint32_t f2 : {0u, 1u, 0x80000000u, 0xffffffffu}) in.add(e, f2, e ^ f2, e + f2);
    uint32_t s = 12345u;
    while (in.size() < 4096 + 200) {
        const uint32_t a = rng_next(s), b = rng_next(s), c = rng_next(s), d = rng_next(s);
        in.add(a, b, c, d);
    }
    return in;
}

class GpuInteger : public ::testing::TestWithParam<std::string> {};

TEST_P(GpuInteger, PrngBitExact) {
    const DialectSpec& d = dialect(GetParam());
    const Inputs in = prng_inputs();
    const auto o0 = run_words(d, nullptr, kPrng, 0, 0, in.words);
    const auto o1 = run_words(d, nullptr, kPrng, 1, 0, in.words);
    const auto o2 = run_words(d, nullptr, kPrng, 2, 0, in.words);
    int bad = 0;
    for (size_t i = 0; i < in.size() && bad < 10; ++i) {
        const uint32_t a = in.words[i * 4], b = in.words[i * 4 + 1], c = in.words[i * 4 + 2], w = in.words[i * 4 + 3];
        float u = u01(w);
        uint32_t ub;
        std::memcpy(&ub, &u, 4);
        const uint32_t e0[4] = {hash_u32(a), cell_seed(static_cast<int32_t>(a), static_cast<int32_t>(b), c), layer_seed(a, b, c), ub};
        uint32_t st = w;
        const uint32_t w0 = rng_next(st), w1 = rng_next(st), w2 = rng_next(st);
        const uint32_t e1[4] = {w0, w1, w2, st};
        float ua = u01(a);
        uint32_t uab;
        std::memcpy(&uab, &ua, 4);
        const uint32_t e2[4] = {rand_index(a, (b & 65535u) + 1u), rand_index(a, 10u), rand_index(a, 65536u), uab};
        for (int k = 0; k < 4; ++k) {
            if (o0[i * 4 + k] != e0[k] || o1[i * 4 + k] != e1[k] || o2[i * 4 + k] != e2[k]) {
                ++bad;
                ADD_FAILURE() << d.name << ": input " << i << " (" << a << ", " << b << ", " << c << ", " << w << ") output "
                              << k << ": gpu " << o0[i * 4 + k] << "/" << o1[i * 4 + k] << "/" << o2[i * 4 + k] << ", cpu " << e0[k]
                              << "/" << e1[k] << "/" << e2[k];
            }
        }
    }
    // The golden vectors themselves (independent Python implementation), not only the C++ twin.
    std::ifstream f(std::string(LCSN_SOURCE_DIR) + "/tests/vectors/prng.json");
    const auto j = nlohmann::json::parse(f);
    size_t i = 0;
    for (const auto& v : j["hash_u32"]) EXPECT_EQ(o0[(i++) * 4], v[1].get<uint32_t>()) << d.name << " golden hash_u32";
    for (const auto& c : j["cells"]) {
        EXPECT_EQ(o0[i * 4 + 1], c["seed"].get<uint32_t>()) << d.name << " golden cell seed";
        EXPECT_EQ(o1[i * 4], c["words"][0].get<uint32_t>()) << d.name << " golden first word of the stream";
        EXPECT_EQ(o1[i * 4 + 1], c["words"][1].get<uint32_t>()) << d.name << " golden second word";
        ++i;
    }
    for (const auto& v : j["layer_seed"]) EXPECT_EQ(o0[(i++) * 4 + 2], v[3].get<uint32_t>()) << d.name << " golden layer seed";
    std::printf("%s: %zu PRNG inputs x 12 outputs bit-exact (golden vectors included)\n", d.name.c_str(), in.size());
}

TEST_P(GpuInteger, ImpulseCountsKernelsBitExact) {
    const DialectSpec& d = dialect(GetParam());
    size_t items = 0;
    double worst = 0.0;
    for (const TestTexture& t : all_textures()) {
        const GpuData data = pack_gpu_data(t.compiled);
        for (int li = 0; li < static_cast<int>(t.compiled.layers.size()); ++li) {
            const auto* sp = std::get_if<CSpot>(&t.compiled.layers[static_cast<size_t>(li)].body);
            if (!sp) continue;
            Inputs in;
            const int kmax = sp->distribution == 0 ? sp->subdivisions * sp->subdivisions : 12;
            for (int cy = -2; cy < 2; ++cy)
                for (int cx = -2; cx < 2; ++cx)
                    for (int base : {0, 1000000}) {
                        const int32_t x = cx + base, y = cy - base;
                        for (int k = 0; k < kmax; ++k) in.add(static_cast<uint32_t>(x), static_cast<uint32_t>(y), static_cast<uint32_t>(k), 0u);
                    }
            const auto a = run_words(d, &data, kImpulse, li, 0, in.words);
            const auto b = run_words(d, &data, kImpulse, li, 1, in.words);
            for (size_t i = 0; i < in.size(); ++i) {
                const glm::ivec2 cell(static_cast<int32_t>(in.words[i * 4]), static_cast<int32_t>(in.words[i * 4 + 1]));
                const int k = static_cast<int>(in.words[i * 4 + 2]);
                const glm::ivec2 wc = wrap_cell(cell, sp->period);
                uint32_t rng = cell_seed(wc.x, wc.y, sp->seed);
                const int n = impulse_count(*sp, rng);
                ASSERT_EQ(a[i * 4], static_cast<uint32_t>(n)) << d.name << " " << t.name << " layer " << li << ": impulse count";
                if (k >= n) continue;
                for (int j = 0; j < 7 * k; ++j) rng_next(rng);
                const Impulse imp = make_impulse(t.compiled, *sp, cell, k, rng);
                ASSERT_EQ(a[i * 4 + 2], static_cast<uint32_t>(imp.kernel)) << d.name << " " << t.name << " layer " << li << ": kernel";
                float g[6];
                std::memcpy(&g[0], &a[i * 4 + 1], 4);  // weight
                std::memcpy(&g[1], &a[i * 4 + 3], 4);  // local.x
                std::memcpy(&g[2], &b[i * 4], 4);      // local.y
                std::memcpy(&g[3], &b[i * 4 + 1], 4);  // cos
                std::memcpy(&g[4], &b[i * 4 + 2], 4);  // sin
                std::memcpy(&g[5], &b[i * 4 + 3], 4);  // 1 / scale
                const float e[6] = {imp.weight, imp.local.x, imp.local.y, imp.cos_r, imp.sin_r, imp.inv_scale};
                // Weights are exact (2 u - 1, +-1, u, 1, or 0 when dropped): bit-exact unless a density
                // test falls within float rounding of its threshold (then a kept/dropped flip shows here).
                EXPECT_EQ(g[0], e[0]) << d.name << " " << t.name << " layer " << li << " impulse weight";
                for (int q = 1; q < 6; ++q) {
                    worst = std::max(worst, static_cast<double>(std::fabs(g[q] - e[q])));
                    EXPECT_NEAR(g[q], e[q], 1e-6) << d.name << " " << t.name << " layer " << li << " impulse field " << q;
                }
                ++items;
            }
        }
    }
    std::printf("%s: %zu impulses: counts, kernel indices and weights bit-exact; positions, rotation, scale max err %.2e (tol 1e-6)\n",
                d.name.c_str(), items, worst);
}

std::string name_of(const ::testing::TestParamInfo<std::string>& i) { return i.param; }
INSTANTIATE_TEST_SUITE_P(Dialects, GpuInteger, ::testing::Values("glsl330", "glsl450", "es300", "hlsl", "godot"), name_of);

}  // namespace
