// PRNG: golden vectors from the independent Python implementation (tests/vectors/prng_reference.py)
// and the quality properties docs/model.md promises.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "lcsn/prng.hpp"

using namespace lcsn;

namespace {
nlohmann::json golden() {
    std::ifstream in(std::string(LCSN_SOURCE_DIR) + "/tests/vectors/prng.json");
    EXPECT_TRUE(in.good()) << "tests/vectors/prng.json missing";
    return nlohmann::json::parse(in);
}
}  // namespace

TEST(Prng, GoldenHash) {
    const auto j = golden();
    ASSERT_FALSE(j["hash_u32"].empty());
    for (const auto& v : j["hash_u32"]) EXPECT_EQ(hash_u32(v[0].get<uint32_t>()), v[1].get<uint32_t>());
}

TEST(Prng, GoldenCellStreams) {
    const auto j = golden();
    ASSERT_FALSE(j["cells"].empty());
    for (const auto& c : j["cells"]) {
        const uint32_t seed = cell_seed(c["x"].get<int32_t>(), c["y"].get<int32_t>(), c["layer_seed"].get<uint32_t>());
        ASSERT_EQ(seed, c["seed"].get<uint32_t>()) << c.dump();
        uint32_t st = seed;
        for (size_t i = 0; i < c["words"].size(); ++i) {
            const uint32_t w = rng_next(st);
            EXPECT_EQ(w, c["words"][i].get<uint32_t>());
            EXPECT_EQ(u01(w), c["u01"][i].get<float>());  // exact, not approximate
            EXPECT_EQ(rand_index(w, 10), c["index10"][i].get<uint32_t>());
        }
    }
}

TEST(Prng, GoldenLayerSeeds) {
    const auto j = golden();
    for (const auto& v : j["layer_seed"])
        EXPECT_EQ(layer_seed(v[0].get<uint32_t>(), v[1].get<uint32_t>(), v[2].get<uint32_t>()), v[3].get<uint32_t>());
}

TEST(Prng, UniformRange) {
    EXPECT_LT(u01(0xFFFFFFFFu), 1.0f);
    EXPECT_EQ(u01(0u), 0.0f);
    EXPECT_EQ(rand_index(0xFFFFFFFFu, 65536u), 65535u);
    EXPECT_EQ(rand_index(0xFFFFFFFFu, 3u), 2u);
}

// Lagae's Morton seed repeats every 2^16 cells; ours must not repeat for any power-of-two shift up to 2^31.
TEST(Prng, NoRepetitionAlongAxes) {
    for (int shift = 8; shift <= 31; ++shift) {
        const int64_t period = int64_t(1) << shift;
        int equal = 0;
        for (int32_t i = 0; i < 4096; ++i) {
            const int32_t x = i * 977 - 2000000;
            const int32_t x2 = static_cast<int32_t>(static_cast<uint32_t>(x) + static_cast<uint32_t>(period));
            equal += cell_seed(x, 5, 1) == cell_seed(x2, 5, 1);
            equal += cell_seed(5, x, 1) == cell_seed(5, x2, 1);
        }
        EXPECT_EQ(equal, 0) << "seeds repeat with period 2^" << shift;
    }
}

// Neighbouring cells' first draws are uncorrelated (Pearson r over 2^16 pairs, also 2^30 cells away).
TEST(Prng, NeighbourCellsUncorrelated) {
    for (int32_t base : {0, 1 << 30, -(1 << 30)}) {
        for (int axis = 0; axis < 2; ++axis) {
            double sa = 0, sb = 0, sab = 0, saa = 0, sbb = 0;
            const int n = 1 << 16;
            for (int i = 0; i < n; ++i) {
                const int32_t x = base + (i & 255), y = base + (i >> 8);
                uint32_t s1 = cell_seed(x, y, 3), s2 = axis ? cell_seed(x, y + 1, 3) : cell_seed(x + 1, y, 3);
                const double a = u01(rng_next(s1)), b = u01(rng_next(s2));
                sa += a; sb += b; sab += a * b; saa += a * a; sbb += b * b;
            }
            const double cov = sab / n - sa / n * sb / n;
            const double r = cov / std::sqrt((saa / n - sa / n * sa / n) * (sbb / n - sb / n * sb / n));
            EXPECT_LT(std::fabs(r), 0.02) << "base " << base << " axis " << axis;  // 5 sigma at n = 65536
        }
    }
}

// Flipping one input bit of a cell coordinate flips each seed bit with probability ~1/2.
TEST(Prng, CellSeedAvalanche) {
    for (int bit = 0; bit < 32; bit += 5) {
        int flips[32] = {0};
        const int n = 4000;
        for (int i = 0; i < n; ++i) {
            const int32_t x = i * 7919, y = i * 104729;
            const uint32_t d = cell_seed(x, y, 9) ^ cell_seed(static_cast<int32_t>(static_cast<uint32_t>(x) ^ (1u << bit)), y, 9);
            for (int o = 0; o < 32; ++o) flips[o] += (d >> o) & 1u;
        }
        for (int o = 0; o < 32; ++o) {
            const double p = double(flips[o]) / n;
            EXPECT_NEAR(p, 0.5, 0.05) << "input bit " << bit << " output bit " << o;
        }
    }
}

// The stream is uniform: chi-square over 64 buckets of 2^18 draws from consecutive cells.
TEST(Prng, StreamUniformChiSquare) {
    int buckets[64] = {0};
    const int n = 1 << 18;
    for (int i = 0; i < n / 8; ++i) {
        uint32_t st = cell_seed(i, 0, 11);
        for (int k = 0; k < 8; ++k) buckets[rand_index(rng_next(st), 64)]++;
    }
    double chi2 = 0;
    const double e = n / 64.0;
    for (int b : buckets) chi2 += (b - e) * (b - e) / e;
    EXPECT_LT(chi2, 110.0);  // 63 degrees of freedom: p ~ 2e-4
}
