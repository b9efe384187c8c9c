// read_ubo / read_texture (pack.hpp): what `lcsn pack` writes reads back to the same data, and each
// disagreement between the description and the binary is refused naming the field.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "lcsn/asset.hpp"
#include "lcsn/compiled.hpp"
#include "lcsn/gpu_pack.hpp"
#include "lcsn/pack.hpp"

namespace {

lcsn::GpuData example_gpu() {
    return lcsn::pack_gpu_data(lcsn::compile(
        lcsn::load_asset(std::string(LCSN_SOURCE_DIR) + "/examples/fig8-two-kernels-density-field.lcsn.json")));
}

std::string error_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const std::runtime_error& e) {
        return e.what();
    }
    return "";
}

TEST(PackRead, WhatIsWrittenReadsBack) {
    const lcsn::GpuData gpu = example_gpu();
    const lcsn::GpuData ubo = lcsn::read_ubo(lcsn::ubo_json(gpu, "x"), lcsn::ubo_binary(gpu));
    EXPECT_EQ(ubo.data, gpu.data);
    EXPECT_EQ(ubo.features, gpu.features);
    const lcsn::GpuData tex = lcsn::read_texture(lcsn::texture_json(gpu, "x"), lcsn::texture_raw(gpu));
    EXPECT_EQ(tex.data, gpu.data);
    EXPECT_EQ(tex.height, gpu.height);
    EXPECT_EQ(tex.width, 256);
}

TEST(PackRead, DisagreementsNameTheField) {
    const lcsn::GpuData gpu = example_gpu();
    const std::string bin = lcsn::ubo_binary(gpu), raw = lcsn::texture_raw(gpu);
    const nlohmann::json ubo = nlohmann::json::parse(lcsn::ubo_json(gpu, "x"));
    const nlohmann::json tex = nlohmann::json::parse(lcsn::texture_json(gpu, "x"));
    auto with = [](nlohmann::json j, const char* k, const nlohmann::json& v) {
        j[k] = v;
        return j.dump();
    };
    EXPECT_NE(error_of([&] { lcsn::read_ubo(ubo.dump(), bin.substr(16), "x"); }).find("x.ubo.bin: "), std::string::npos);
    EXPECT_NE(error_of([&] { lcsn::read_ubo(with(ubo, "vec4_count", 3), bin, "x"); }).find("size_bytes"), std::string::npos);
    EXPECT_NE(error_of([&] { lcsn::read_ubo(with(ubo, "byte_order", "big-endian"), bin, "x"); }).find("byte_order"),
              std::string::npos);
    EXPECT_NE(error_of([&] { lcsn::read_ubo(with(ubo, "format", "lcsn-texture"), bin, "x"); }).find("format"),
              std::string::npos);
    EXPECT_NE(error_of([&] { lcsn::read_texture(with(tex, "height", gpu.height + 1), raw, "x"); }).find("height"),
              std::string::npos);
    EXPECT_NE(error_of([&] { lcsn::read_ubo("[[[[", bin, "x"); }).find("invalid JSON"), std::string::npos);
    EXPECT_NE(error_of([&] { lcsn::read_ubo(std::string(100, '[') + std::string(100, ']'), bin, "x"); })
                  .find("nested deeper than 64"),
              std::string::npos);
    // A NaN in the data, and a header that disagrees with the description.
    std::string nan = bin;
    const float q = std::nanf("");
    std::memcpy(&nan[16 * 9], &q, 4);
    EXPECT_NE(error_of([&] { lcsn::read_ubo(ubo.dump(), nan, "x"); }).find("not finite"), std::string::npos);
    std::string version = bin;
    const float other = static_cast<float>(lcsn::gpu_layout::kVersion + 1);  // a version this build does not read
    std::memcpy(&version[0], &other, 4);
    EXPECT_NE(error_of([&] { lcsn::read_ubo(ubo.dump(), version, "x"); }).find("layout version"), std::string::npos);
    // The layer count and the layer table are whole numbers in range (a fuzzed header's layer count of
    // 3.3e35 reached an int conversion: tests/fuzz/regressions/pack_read/layer-count-overflows-int).
    const auto with_word = [&](size_t word, float v) {
        std::string b = bin;
        std::memcpy(&b[4 * word], &v, 4);
        return b;
    };
    for (const float count : {3.32307e35f, 0.f, 17.f, 1.5f, -1.f})
        EXPECT_NE(error_of([&] { lcsn::read_ubo(ubo.dump(), with_word(1, count), "x"); }).find("x.ubo.bin: data[0].y: the layer count"),
                  std::string::npos)
            << count;
    const size_t table = 4 * static_cast<size_t>(lcsn::gpu_layout::kHeaderLayers);  // layer 0's record offset
    for (const float at : {0.f, 8.f, 2.5f, static_cast<float>(gpu.data.size()), 1e30f})
        EXPECT_NE(error_of([&] { lcsn::read_ubo(ubo.dump(), with_word(table, at), "x"); }).find("data[5].x: layer 0's record offset"),
                  std::string::npos)
            << at;
    // Texels after the array must be zero.
    if (raw.size() > bin.size()) {
        std::string tail = raw;
        tail.back() = 1;
        EXPECT_NE(error_of([&] { lcsn::read_texture(tex.dump(), tail, "x"); }).find("after vec4_count"),
                  std::string::npos);
    }
}

}  // namespace
