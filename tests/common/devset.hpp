// The by-example development set (issue 11, docs/by-example.md section 9): real photographs from
// Debian's gimp-data patterns (installed by scripts/setup.sh), converted from GIMP's .pat format at test
// time, beside the project's generated set (testset.hpp). Never python3-skimage's data images nor
// gimp-data-extras: those are kept back for independent evaluation.
//
// GIMP pattern (.pat) format: a big-endian header of 32-bit words header_size, version (1), width,
// height, bytes per pixel (1 grey, 2 grey + alpha, 3 RGB, 4 RGBA), the magic "GPAT", then the pattern's
// name (UTF-8, NUL-terminated) up to header_size; then width x height x bytes 8-bit samples, row-major,
// top row first.
#pragma once

#include <cstdint>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "lcsn/render.hpp"

namespace lcsn::test {

// Where Debian installs gimp-data's patterns.
inline const char* gimp_pattern_dir() { return "/usr/share/gimp/2.0/patterns"; }

struct DevPhoto {
    const char* name;      // short name (file stem)
    const char* path;      // relative to gimp_pattern_dir()
    bool near_regular;     // a visible lattice of elements (bricks, weave, parquet): structure target 0.5
};

// The chosen photographs.
inline const std::vector<DevPhoto>& dev_photos() {
    static const std::vector<DevPhoto> v = {
        {"brick", "Stone/brick.pat", true},       {"burlap", "Fabric/burlap.pat", true},
        {"parque1", "Wood/parque1.pat", true},    {"parque2", "Wood/parque2.pat", true},
        {"slate", "Stone/slate.pat", false},      {"stone33", "Stone/stone33.pat", false},
        {"rock", "Stone/rock.pat", false},        {"granite1", "Stone/granite1.pat", false},
        {"ground1", "Stone/ground1.pat", false},  {"cracked", "Stone/cracked.pat", false},
        {"leather", "Animal/leather.pat", false}, {"wood1", "Wood/wood1.pat", false},
        {"wood2", "Wood/wood2.pat", false},       {"walnut", "Wood/walnut.pat", false},
        {"bark", "Wood/bark.pat", false},         {"crinklepaper", "Paper/crinklepaper.pat", false},
        {"java", "Food/java.pat", false},         {"burlwood", "Wood/burlwood.pat", false},
    };
    return v;
}

// Reads a .pat file into a float image in [0, 1] (1 to 4 channels). std::runtime_error naming the file
// and the problem when it is missing, truncated or malformed.
inline Image read_gimp_pattern(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    if (!f) throw std::runtime_error(path + ": cannot open; expected Debian's gimp-data (scripts/setup.sh installs it)");
    std::ostringstream s;
    s << f.rdbuf();
    const std::string d = s.str();
    const auto word = [&](size_t i) {
        return (uint32_t(uint8_t(d[4 * i])) << 24) | (uint32_t(uint8_t(d[4 * i + 1])) << 16) |
               (uint32_t(uint8_t(d[4 * i + 2])) << 8) | uint32_t(uint8_t(d[4 * i + 3]));
    };
    if (d.size() < 24 || d.compare(20, 4, "GPAT") != 0)
        throw std::runtime_error(path + ": not a GIMP pattern (no GPAT magic at byte 20)");
    const uint32_t header = word(0), version = word(1), w = word(2), h = word(3), bytes = word(4);
    if (version != 1 || w < 1 || h < 1 || w > 8192 || h > 8192 || bytes < 1 || bytes > 4 || header < 24 ||
        header > d.size())
        throw std::runtime_error(path + ": unsupported GIMP pattern header (version " + std::to_string(version) + ", " +
                                 std::to_string(w) + "x" + std::to_string(h) + ", " + std::to_string(bytes) +
                                 " bytes per pixel)");
    const size_t n = size_t(w) * h * bytes;
    if (d.size() < header + n)
        throw std::runtime_error(path + ": truncated: " + std::to_string(d.size() - header) + " pixel bytes, expected " +
                                 std::to_string(n));
    Image im;
    im.width = int(w);
    im.height = int(h);
    im.channels = int(bytes);
    im.pixels.resize(n);
    for (size_t i = 0; i < n; ++i) im.pixels[i] = float(uint8_t(d[header + i])) / 255.f;
    return im;
}

}  // namespace lcsn::test
