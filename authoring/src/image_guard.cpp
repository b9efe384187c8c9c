// image_guard.hpp: JPEG metadata segments that OpenImageIO 2.4's JPEG reader would read past.
//
// What that reader does with the segments libjpeg saves (jpeginput.cpp, 2.4): for APP1 it compares
// the data with "Exif" and with the XMP namespace using strcmp (which runs past data holding a
// strict, unterminated prefix of either), and hands Exif data from byte 6 on with length - 6. For
// APP13 it compares with "Photoshop 3.0" (strcmp), then "8BIM" at byte 14 (strncmp), reads the
// resource type at 18, and for type 0x0404 (IPTC) reads a 16-bit size at 24 and parses that many
// bytes from byte 26, trusting the size. Each of those reads must stay inside the segment.
#include "lcsn/image_guard.hpp"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

namespace lcsn {
namespace {

// True when the first n bytes of `data` match `pattern` (NUL included) but n is shorter than it:
// strcmp/strncmp would read on past the segment.
bool strict_prefix(const std::vector<unsigned char>& data, const char* pattern, size_t pattern_bytes) {
    if (data.size() >= pattern_bytes) return false;
    return data.empty() || std::memcmp(data.data(), pattern, data.size()) == 0;  // empty: strcmp reads byte 0
}

bool starts_with(const std::vector<unsigned char>& data, const char* pattern, size_t pattern_bytes) {
    return data.size() >= pattern_bytes && std::memcmp(data.data(), pattern, pattern_bytes) == 0;
}

std::string check_app1(const std::vector<unsigned char>& d) {
    static const char kExif[] = "Exif";                           // 5 bytes with the NUL
    static const char kXmp[] = "http://ns.adobe.com/xap/1.0/";  // 29 bytes with the NUL
    if (strict_prefix(d, kExif, sizeof kExif) || strict_prefix(d, kXmp, sizeof kXmp))
        return "an APP1 segment of " + std::to_string(d.size()) + " bytes ends inside its Exif/XMP signature";
    if (starts_with(d, kExif, sizeof kExif) && d.size() < 6)
        return "an APP1 Exif segment of " + std::to_string(d.size()) + " bytes is shorter than its 6-byte header";
    return "";
}

std::string check_app13(const std::vector<unsigned char>& d) {
    static const char kPhotoshop[] = "Photoshop 3.0";  // 14 bytes with the NUL
    if (strict_prefix(d, kPhotoshop, sizeof kPhotoshop))
        return "an APP13 segment of " + std::to_string(d.size()) + " bytes ends inside its Photoshop signature";
    if (!starts_with(d, kPhotoshop, sizeof kPhotoshop)) return "";
    const size_t n = d.size();
    // strncmp(data + 14, "8BIM", 4): reads while the bytes match.
    for (size_t i = 0; i < 4; ++i) {
        if (14 + i >= n) return "an APP13 segment of " + std::to_string(n) + " bytes ends inside its 8BIM signature";
        if (d[14 + i] != static_cast<unsigned char>("8BIM"[i])) return "";
    }
    if (n < 20) return "an APP13 segment of " + std::to_string(n) + " bytes ends inside its resource type";
    if (((d[18] << 8) | d[19]) != 0x0404) return "";
    if (n < 26) return "an APP13 IPTC segment of " + std::to_string(n) + " bytes ends inside its header";
    const size_t claimed = static_cast<size_t>((d[24] << 8) | d[25]);
    if (26 + claimed > n)
        return "the APP13 IPTC block claims " + std::to_string(claimed) + " bytes, the segment holds " +
               std::to_string(n - 26);
    return "";
}

}  // namespace

std::string image_file_unsafe_reason(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    if (!f) return "";
    unsigned char soi[2] = {0, 0};
    if (!f.read(reinterpret_cast<char*>(soi), 2) || soi[0] != 0xFF || soi[1] != 0xD8) return "";
    const std::string where = "malformed JPEG metadata: ";
    for (;;) {
        // The next marker as libjpeg finds it (next_marker): bytes before an FF are skipped (a
        // warning), FF fill bytes too, and FF 00 is a stuffed zero, not a marker.
        int c = 0;
        for (;;) {
            do c = f.get();
            while (c != EOF && c != 0xFF);
            if (c == EOF) return "";
            do c = f.get();
            while (c == 0xFF);
            if (c == EOF) return "";
            if (c != 0) break;
        }
        const int marker = c;
        if (marker == 0x01 || (marker >= 0xD0 && marker <= 0xD8)) continue;  // no length field
        if (marker == 0xDA || marker == 0xD9) return "";                     // first scan or end: done
        const int hi = f.get(), lo = f.get();
        if (hi == EOF || lo == EOF) return "";
        const size_t length = static_cast<size_t>((hi << 8) | lo);
        // A bogus length (0 or 1) does not stop libjpeg: it reads the segment as empty (a saved
        // APP1/APP13 then has no data, which OpenImageIO still compares) and goes on right after
        // the length field, so the segments after it are read too.
        std::vector<unsigned char> data(length < 2 ? 0 : length - 2);
        f.read(reinterpret_cast<char*>(data.data()), static_cast<std::streamsize>(data.size()));
        const bool complete = static_cast<size_t>(f.gcount()) == data.size();
        if (marker == 0xE1 || marker == 0xED) {
            // libjpeg pads a segment cut short by the end of the file and hands it over as complete.
            if (!complete)
                return where + "the file ends inside an APP" + std::to_string(marker - 0xE0) + " segment (" +
                       std::to_string(f.gcount()) + " of " + std::to_string(data.size()) + " bytes)";
            const std::string why = marker == 0xE1 ? check_app1(data) : check_app13(data);
            if (!why.empty()) return where + why;
        }
        if (!complete) return "";
    }
}

}  // namespace lcsn
