// The by-example development set (tests/common/devset.hpp): gimp-data's photographs converted from .pat
// to PNG at test time, and the project's generated set beside them; every one fitted with `lcsn fit`'s
// defaults (8 x 8 blocks, J = 8, r = 0.2, lm) and its synthesis judged against the photo's own baselines
// (random phase, halves). The measurements are deterministic.
//
// LCSN_DEVSET_OUT=DIR keeps the converted PNGs and one JSON line per photo (DIR/devset.jsonl) for the
// notes in docs/by-example.md.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "../common/devset.hpp"
#include "../common/far_origins.hpp"
#include "../common/test_files.hpp"
#include "lcsn/fit/fit.hpp"
#include "lcsn/fit/metrics.hpp"
#include "lcsn/fit/testset.hpp"
#include "lcsn/image_io.hpp"

namespace fs = std::filesystem;
using namespace lcsn::fit;

namespace {

struct Entry {
    std::string name;
    bool near_regular = false;
    lcsn::Image image;
};

// The photographs (through PNG, as a user would give them) and the generated set (128 x 128, seed 1).
std::vector<Entry> dev_set(const fs::path& dir) {
    std::vector<Entry> out;
    for (const lcsn::test::DevPhoto& p : lcsn::test::dev_photos()) {
        const lcsn::Image pat = lcsn::test::read_gimp_pattern(std::string(lcsn::test::gimp_pattern_dir()) + "/" + p.path);
        const std::string png = (dir / (std::string(p.name) + ".png")).string();
        lcsn::write_image(pat, png);
        out.push_back({p.name, p.near_regular, read_example(png)});
    }
    for (TestTexture t : test_textures())
        out.push_back({std::string("generated-") + test_texture_name(t),
                       t == TestTexture::Bricks || t == TestTexture::Weave,
                       plane_image(generate_test_texture(t, 128, 128, 1))});
    return out;
}

}  // namespace

// Every chosen pattern converts: a valid header, the pixels through PNG unchanged (8-bit exact).
TEST(DevSet, GimpPatternsConvertToPng) {
    lcsn::test::TempDir dir("devset-convert");
    size_t n = 0;
    for (const lcsn::test::DevPhoto& p : lcsn::test::dev_photos()) {
        const lcsn::Image pat = lcsn::test::read_gimp_pattern(std::string(lcsn::test::gimp_pattern_dir()) + "/" + p.path);
        EXPECT_GE(std::min(pat.width, pat.height), 64) << p.name;
        EXPECT_TRUE(pat.channels == 1 || pat.channels == 3) << p.name;
        const std::string png = (dir.path / (std::string(p.name) + ".png")).string();
        lcsn::write_image(pat, png);
        const lcsn::Image back = lcsn::read_image(png);
        ASSERT_EQ(back.width, pat.width) << p.name;
        ASSERT_EQ(back.height, pat.height) << p.name;
        ASSERT_EQ(back.channels, pat.channels) << p.name;
        for (size_t i = 0; i < pat.pixels.size(); ++i)
            ASSERT_EQ(std::lround(back.pixels[i] * 255.f), std::lround(pat.pixels[i] * 255.f)) << p.name << " " << i;
        ++n;
    }
    EXPECT_EQ(n, lcsn::test::dev_photos().size());
    EXPECT_GE(n, 15u);
    // A malformed file is refused with its name.
    const fs::path bad = dir.path / "bad.pat";
    std::ofstream(bad, std::ios::binary) << "not a pattern at all, no magic here";
    try {
        lcsn::test::read_gimp_pattern(bad.string());
        ADD_FAILURE() << "no error";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("bad.pat"), std::string::npos) << e.what();
    }
}

// Fits every photo with the defaults and measures the synthesis (prints the table of docs/by-example.md
// section 9). Asserts what holds today: the measures are finite and deterministic.
TEST(DevSet, MeasureDefaults) {
    lcsn::test::TempDir tmp("devset-measure");
    const char* keep = std::getenv("LCSN_DEVSET_OUT");
    const fs::path dir = keep && *keep ? fs::path(keep) : tmp.path;
    fs::create_directories(dir);
    std::ofstream jsonl;
    if (keep && *keep) jsonl.open(dir / "devset.jsonl");
    const std::vector<Entry> set = dev_set(dir);
    ASSERT_EQ(set.size(), lcsn::test::dev_photos().size() + test_textures().size());
    std::cout << std::left << std::setw(22) << "[ measured ] photo" << std::right << std::setw(9) << "size" << std::setw(8)
              << "S" << std::setw(9) << "swd" << std::setw(9) << "swd_rp" << std::setw(9) << "swd_hv" << std::setw(9)
              << "psd" << std::setw(9) << "psd_rp" << std::setw(9) << "psd_gf" << std::setw(9) << "psd_o8" << "\n";
    int ran = 0;
    for (const Entry& e : set) {
        FitOptions o;
        o.name = e.name;
        const FitResult fit = fit_example(e.image, o);
        const Plane syn = image_luminance(synthesize(fit, fit.width, fit.height));
        const StructureMetrics m = structure_metrics(fit.example, syn);
        // The synthesis' psd_distance over 8 other realisations (origins far apart): how much of it is the
        // realisation's periodogram noise, to set beside the Gaussian-field floor psd_gf. Only for the
        // documentation run (LCSN_DEVSET_OUT): 8 more syntheses per photo would slow CI's sanitizer run.
        double psd_o8 = std::numeric_limits<double>::quiet_NaN();
        if (jsonl.is_open()) {
            const std::vector<glm::dvec2> origins = lcsn::test::far_origins(8);
            psd_o8 = mean_psd_distance(fit.example, fit, origins);
        }
        std::cout << std::left << std::setw(22) << ("[ measured ] " + e.name) << std::right << std::setw(9)
                  << (std::to_string(fit.width) + "x" + std::to_string(fit.height)) << std::fixed
                  << std::setprecision(3) << std::setw(8) << m.structure_score << std::setprecision(4) << std::setw(9)
                  << m.swd << std::setw(9) << m.swd_random_phase << std::setw(9) << m.swd_halves << std::setw(9)
                  << m.psd_distance << std::setw(9) << m.psd_distance_random_phase << std::setw(9)
                  << m.psd_distance_gaussian_field << std::setw(9) << psd_o8 << "  " << fit.path << "\n";
        if (jsonl.is_open()) {
            nlohmann::ordered_json j;
            j["photo"] = e.name;
            j["near_regular"] = e.near_regular;
            j["size"] = {fit.width, fit.height};
            j["path"] = fit.path;
            j["path_reason"] = fit.path_reason;
            j["structure_score"] = std::isfinite(m.structure_score) ? nlohmann::json(m.structure_score) : nlohmann::json();
            j["swd"] = m.swd;
            j["swd_random_phase"] = m.swd_random_phase;
            j["swd_halves"] = m.swd_halves;
            j["psd_distance"] = m.psd_distance;
            j["psd_distance_random_phase"] = m.psd_distance_random_phase;
            j["psd_distance_gaussian_field"] = m.psd_distance_gaussian_field;
            j["psd_distance_mean_8_origins"] = psd_o8;
            jsonl << j.dump() << "\n";
        }
        EXPECT_TRUE(std::isfinite(m.swd) && std::isfinite(m.psd_distance)) << e.name;
        EXPECT_GT(m.swd_random_phase, 0.0) << e.name;
        EXPECT_TRUE(std::isfinite(m.psd_distance_gaussian_field)) << e.name;
        if (jsonl.is_open()) EXPECT_TRUE(std::isfinite(psd_o8)) << e.name;
        const StructureMetrics again = structure_metrics(fit.example, syn);
        EXPECT_EQ(again.swd, m.swd) << e.name;
        ++ran;
    }
    EXPECT_EQ(ran, int(set.size()));
}

// The targets of issue 11 on the development set, with its thresholds: every photo psd_distance <=
// psd_distance_random_phase + 0.05 and structure_score >= 0 (an undefined score fails: no headroom to
// judge), the near-regular ones structure_score >= 0.5. Deterministic. DISABLED_ because today's
// pipeline does not reach them (docs/by-example.md section 9 has the numbers); run it with
// --gtest_also_run_disabled_tests, and enable it when the lattice-following structure lands. The
// thresholds are the issue's: do not lower them. Note (section 9): on 13 of the 18 photos even a
// Gaussian field of the photo's exact spectrum misses the psd threshold (psd_distance_gaussian_field).
TEST(DevSet, DISABLED_StructureTargets) {
    lcsn::test::TempDir tmp("devset-targets");
    const std::vector<Entry> set = dev_set(tmp.path);
    int ran = 0;
    for (const Entry& e : set) {
        FitOptions o;
        o.name = e.name;
        const FitResult fit = fit_example(e.image, o);
        const Plane syn = image_luminance(synthesize(fit, fit.width, fit.height));
        const StructureMetrics m = structure_metrics(fit.example, syn);
        EXPECT_LE(m.psd_distance, m.psd_distance_random_phase + 0.05) << e.name;
        EXPECT_TRUE(std::isfinite(m.structure_score)) << e.name << ": no structure headroom";
        if (std::isfinite(m.structure_score)) {
            EXPECT_GE(m.structure_score, 0.0) << e.name;
            if (e.near_regular) EXPECT_GE(m.structure_score, 0.5) << e.name;
        }
        ++ran;
    }
    EXPECT_EQ(ran, int(set.size()));
}
