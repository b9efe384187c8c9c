// Readers of `lcsn pack`'s ubo and texture files (pack.hpp, docs/asset-format.md "Packed layouts"):
// what an engine's loader checks before it uploads the data. Fuzzed by tests/fuzz/fuzz_pack_read.cpp.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "lcsn/pack.hpp"

namespace lcsn {
namespace {

namespace L = gpu_layout;
using Json = nlohmann::json;

constexpr size_t kMaxBytes = size_t{1} << 30;
constexpr int64_t kMaxVec4 = int64_t{1} << 24;  // gpu_pack.hpp: data.size() <= 2^24

[[noreturn]] void fail(const std::string& what, const std::string& field, const std::string& message) {
    throw std::runtime_error(what + ": " + (field.empty() ? "" : field + ": ") + message);
}

// The JSON description, parsed with a depth limit (a hostile file must not cost stack).
Json parse(const std::string& text, const std::string& what) {
    if (text.size() > kMaxBytes) fail(what, "", "JSON of " + std::to_string(text.size()) + " bytes; expected at most 1 GiB");
    int deepest = 0;
    const auto check = [&](int depth, Json::parse_event_t event, Json&) {
        if (event == Json::parse_event_t::object_start || event == Json::parse_event_t::array_start) {
            if (depth >= 64) fail(what, "", "JSON nested deeper than 64 levels");
            deepest = depth > deepest ? depth : deepest;
        }
        return true;
    };
    Json j;
    try {
        j = Json::parse(text, check, true, false);
    } catch (const Json::exception& e) {
        std::string m = e.what();
        const size_t close = m.find("] ");
        fail(what, "", "invalid JSON: " + (close == std::string::npos ? m : m.substr(close + 2)));
    }
    if (!j.is_object()) fail(what, "", "expected a JSON object");
    return j;
}

int64_t integer(const Json& j, const char* field, const std::string& what, int64_t lo, int64_t hi) {
    const auto it = j.find(field);
    if (it == j.end()) fail(what, field, "missing");
    if (!it->is_number_integer()) fail(what, field, it->dump().substr(0, 40) + " must be an integer");
    const int64_t v = it->is_number_unsigned() ? (it->get<uint64_t>() > uint64_t(INT64_MAX) ? INT64_MAX
                                                                                             : int64_t(it->get<uint64_t>()))
                                               : it->get<int64_t>();
    if (v < lo || v > hi) fail(what, field, std::to_string(v) + " must be in " + std::to_string(lo) + ".." + std::to_string(hi));
    return v;
}

void string_is(const Json& j, const char* field, const std::string& expected, const std::string& what) {
    const auto it = j.find(field);
    if (it == j.end()) fail(what, field, "missing; expected \"" + expected + "\"");
    if (!it->is_string() || it->get_ref<const std::string&>() != expected)
        fail(what, field, it->dump().substr(0, 40) + " must be \"" + expected + "\"");
}

std::string number_text(float v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.9g", static_cast<double>(v));
    return b;
}

float f32(const std::string& bytes, size_t i) {
    uint32_t w = 0;
    for (int b = 3; b >= 0; --b) w = (w << 8) | static_cast<unsigned char>(bytes[4 * i + static_cast<size_t>(b)]);
    float f;
    std::memcpy(&f, &w, 4);
    return f;
}

// The common fields, then the vec4 array from `bytes` (count vectors used of the bytes given).
GpuData read_common(const Json& j, const char* format, const std::string& bytes, int64_t count, const std::string& what) {
    GpuData gpu;
    gpu.features = static_cast<int>(integer(j, "feature_bits", what, 0, L::kFeatureMask));
    gpu.data.resize(static_cast<size_t>(count));
    for (int64_t i = 0; i < count; ++i)
        for (int c = 0; c < 4; ++c) {
            const float v = f32(bytes, static_cast<size_t>(4 * i + c));
            if (!std::isfinite(v))
                fail(what, "data", "vec4 " + std::to_string(i) + " component " + std::to_string(c) + " is not finite");
            gpu.data[static_cast<size_t>(i)][c] = v;
        }
    if (count < L::kHeaderSize) fail(what, "vec4_count", std::to_string(count) + " is less than the header (" +
                                                            std::to_string(L::kHeaderSize) + " vec4)");
    const glm::vec4 info = gpu.data[L::kHeaderInfo];
    if (info.x != static_cast<float>(L::kVersion))
        fail(what, "data[0].x", "layout version " + std::to_string(info.x) + " must be " + std::to_string(L::kVersion));
    // The layer count and the layer table: whole numbers the shader (and needs_json) may cast to int.
    if (!(info.y >= 1.f && info.y <= static_cast<float>(limits::kMaxLayers)) || info.y != std::floor(info.y))
        fail(what, "data[0].y", "the layer count " + number_text(info.y) + " must be a whole number in 1.." +
                                    std::to_string(limits::kMaxLayers));
    for (int i = 0; i < static_cast<int>(info.y); ++i) {
        const float at = gpu.data[static_cast<size_t>(L::kHeaderLayers + i / 4)][i % 4];
        if (!(at >= static_cast<float>(L::kHeaderSize) && at < static_cast<float>(count)) || at != std::floor(at))
            fail(what, "data[" + std::to_string(L::kHeaderLayers + i / 4) + "]." + std::string(1, "xyzw"[i % 4]),
                 "layer " + std::to_string(i) + "'s record offset " + number_text(at) + " must be a whole number in " +
                     std::to_string(L::kHeaderSize) + ".." + std::to_string(count - 1));
    }
    if (info.z != static_cast<float>(count))
        fail(what, "data[0].z", "the header's vec4 count " + std::to_string(info.z) + " must equal vec4_count " +
                                    std::to_string(count));
    if (info.w != static_cast<float>(gpu.features))
        fail(what, "data[0].w", "the header's feature bits " + std::to_string(info.w) + " must equal feature_bits " +
                                    std::to_string(gpu.features));
    (void)format;
    return gpu;
}

void check_format(const Json& j, const char* format, const std::string& what) {
    string_is(j, "format", format, what);
    integer(j, "layout_version", what, L::kVersion, L::kVersion);
    string_is(j, "scalar", "float32", what);
    string_is(j, "byte_order", "little-endian", what);
}

}  // namespace

GpuData read_ubo(const std::string& json_text, const std::string& binary, const std::string& what) {
    const Json j = parse(json_text, what + ".ubo.json");
    const std::string w = what + ".ubo.json";
    check_format(j, "lcsn-ubo", w);
    const int64_t count = integer(j, "vec4_count", w, 1, kMaxVec4);
    const int64_t size = integer(j, "size_bytes", w, 0, int64_t{1} << 40);
    if (size != count * 16) fail(w, "size_bytes", std::to_string(size) + " must be 16 x vec4_count = " + std::to_string(count * 16));
    if (binary.size() != static_cast<size_t>(size))
        fail(what + ".ubo.bin", "", std::to_string(binary.size()) + " bytes; the JSON says size_bytes " + std::to_string(size));
    GpuData gpu = read_common(j, "lcsn-ubo", binary, count, what + ".ubo.bin");
    gpu.height = static_cast<int>((count + L::kTexelsPerRow - 1) / L::kTexelsPerRow);
    return gpu;
}

GpuData read_texture(const std::string& json_text, const std::string& raw, const std::string& what) {
    const Json j = parse(json_text, what + ".tex.json");
    const std::string w = what + ".tex.json";
    check_format(j, "lcsn-texture", w);
    const int64_t count = integer(j, "vec4_count", w, 1, kMaxVec4);
    integer(j, "width", w, L::kTexelsPerRow, L::kTexelsPerRow);
    const int64_t rows = (count + L::kTexelsPerRow - 1) / L::kTexelsPerRow;
    const int64_t height = integer(j, "height", w, rows, rows);
    integer(j, "channels", w, 4, 4);
    string_is(j, "texel_format", "RGBA32F", w);
    const int64_t size = integer(j, "size_bytes", w, 0, int64_t{1} << 40);
    if (size != L::kTexelsPerRow * height * 16)
        fail(w, "size_bytes", std::to_string(size) + " must be 256 x height x 16 = " + std::to_string(L::kTexelsPerRow * height * 16));
    if (raw.size() != static_cast<size_t>(size))
        fail(what + ".tex.f32", "", std::to_string(raw.size()) + " bytes; the JSON says size_bytes " + std::to_string(size));
    GpuData gpu = read_common(j, "lcsn-texture", raw, count, what + ".tex.f32");
    // The texels after the array are +0 (texture_raw writes them so): all four bytes zero, so that -0
    // (equal to 0 as a float) is refused too and an accepted file is exactly what the writer writes.
    for (size_t i = static_cast<size_t>(count) * 4; i < raw.size() / 4; ++i)
        if (raw.compare(4 * i, 4, std::string(4, '\0')) != 0)
            fail(what + ".tex.f32", "", "float " + std::to_string(i) + " after vec4_count is not +0");
    gpu.height = static_cast<int>(height);
    return gpu;
}

}  // namespace lcsn
