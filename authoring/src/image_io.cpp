#include "lcsn/image_io.hpp"
#include "lcsn/image_guard.hpp"
#include "lcsn/temp_files.hpp"
#include "oiio_write.hpp"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <fcntl.h>
#include <unistd.h>

#include <OpenImageIO/imageio.h>

namespace lcsn {
namespace {

std::string lower(std::string s) {
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

// Splits "dir/name.ext" into "dir/name" and ".ext" (the extension of the file name only).
void split_extension(const std::string& path, std::string& stem, std::string& ext) {
    const size_t slash = path.find_last_of('/');
    const size_t dot = path.find_last_of('.');
    if (dot == std::string::npos || (slash != std::string::npos && dot < slash) ||
        dot == (slash == std::string::npos ? 0 : slash + 1)) {  // no dot in the name, or a dot file
        stem = path;
        ext.clear();
        return;
    }
    stem = path.substr(0, dot);
    ext = path.substr(dot);
}

const char* format_name(ImageFormat f) {
    switch (f) {
        case ImageFormat::Png: return "PNG";
        case ImageFormat::Exr: return "EXR";
        case ImageFormat::Tiff: return "TIFF";
    }
    return "?";
}

float clamp01(float v) {
    if (!(v > 0.f)) return 0.f;  // NaN and negatives
    return v < 1.f ? v : 1.f;
}

}  // namespace

namespace {
using detail::oiio_error;
}  // namespace

ImageFormat image_format_for(const std::string& path) {
    std::string stem, ext;
    split_extension(path, stem, ext);
    const std::string e = lower(ext);
    if (e == ".png") return ImageFormat::Png;
    if (e == ".exr") return ImageFormat::Exr;
    if (e == ".tif" || e == ".tiff") return ImageFormat::Tiff;
    throw std::invalid_argument(path + ": " + (ext.empty() ? std::string("no file extension") : "extension \"" + ext + "\"") +
                                " is not an image format this build writes; use .png, .exr, .tif or .tiff");
}

int resolve_bits(ImageFormat format, const WriteOptions& options) {
    const int b = options.bits;
    switch (format) {
        case ImageFormat::Png:
            if (b == 0) return 8;
            if (b == 8 || b == 16) return b;
            break;
        case ImageFormat::Tiff:
            if (b == 0) return 8;
            if (b == 8 || b == 16 || b == 32) return b;
            break;
        case ImageFormat::Exr:
            if (b == 0) return 32;
            if (b == 16 || b == 32) return b;
            break;
    }
    const char* allowed = format == ImageFormat::Png ? "8 or 16" : format == ImageFormat::Tiff ? "8, 16 or 32 (float)"
                                                                                            : "16 (half) or 32 (float)";
    throw std::invalid_argument(std::string(format_name(format)) + " cannot be written with " + std::to_string(b) +
                                " bits per channel; use " + allowed);
}

double default_gradient_scale(const Image& image) {
    float m = 0.f;
    for (float v : image.pixels)
        if (std::isfinite(v)) m = std::max(m, std::fabs(v));
    return m > 0.f ? 0.5 / static_cast<double>(m) : 1.0;
}

void write_image(const Image& image, const std::string& path, const WriteOptions& options, WriteReport* report) {
    const ImageFormat format = image_format_for(path);
    const int bits = resolve_bits(format, options);
    if (image.channels < 1 || image.channels > 3)
        throw std::invalid_argument(path + ": cannot write an image with " + std::to_string(image.channels) +
                                    " channels (1, 2 or 3 expected)");
    if (image.width < 1 || image.height < 1 ||
        image.pixels.size() != static_cast<size_t>(image.width) * image.height * image.channels)
        throw std::invalid_argument(path + ": image of " + std::to_string(image.width) + "x" +
                                    std::to_string(image.height) + "x" + std::to_string(image.channels) +
                                    " with " + std::to_string(image.pixels.size()) + " samples is inconsistent");
    if (!(options.gradient_scale >= 0.0) || !std::isfinite(options.gradient_scale))
        throw std::invalid_argument("gradient scale must be finite and >= 0");

    WriteReport rep;
    rep.format = format;
    rep.bits = bits;
    rep.float_data = format == ImageFormat::Exr || bits == 32;

    // Samples to write, as float, in the file's channel layout.
    const size_t npix = static_cast<size_t>(image.width) * image.height;
    int out_channels = image.channels;
    std::vector<float> data;
    const float* src = image.pixels.data();
    if (rep.float_data) {
        // Raw: the render's own samples.
    } else if (image.channels == 2) {
        const double s = options.gradient_scale > 0.0 ? options.gradient_scale : default_gradient_scale(image);
        rep.gradient_encoded = true;
        rep.gradient_scale = s;
        out_channels = 3;
        data.resize(npix * 3);
        for (size_t i = 0; i < npix; ++i) {
            data[3 * i + 0] = clamp01(static_cast<float>(0.5 + s * src[2 * i + 0]));
            data[3 * i + 1] = clamp01(static_cast<float>(0.5 + s * src[2 * i + 1]));
            data[3 * i + 2] = 0.f;
        }
        src = data.data();
    } else {
        data.resize(image.pixels.size());
        for (size_t i = 0; i < data.size(); ++i) data[i] = clamp01(src[i]);
        src = data.data();
    }

    OIIO::TypeDesc type = OIIO::TypeDesc::UINT8;
    if (bits == 16) type = format == ImageFormat::Exr ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::UINT16;
    if (bits == 32) type = OIIO::TypeDesc::FLOAT;
    OIIO::ImageSpec spec(image.width, image.height, out_channels, type);
    if (out_channels == 2) spec.channelnames = {"R", "G"};
    if (out_channels == 3) spec.channelnames = {"R", "G", "B"};
    spec.attribute("Software", "lcsn");
    if (format == ImageFormat::Exr) spec.attribute("compression", "zip");
    if (format == ImageFormat::Tiff) spec.attribute("compression", "zip");

    std::string stem, ext;
    split_extension(path, stem, ext);
    const std::string tmp = create_temp_file(path, stem, ext);
    std::string error = detail::oiio_write_float_image(tmp, spec, src);
    if (error.empty() && std::rename(tmp.c_str(), path.c_str()) != 0) error = std::strerror(errno);
    if (!error.empty()) std::remove(tmp.c_str());
    untrack_temp_file(tmp);
    if (!error.empty()) throw std::runtime_error("cannot write " + path + ": " + error);
    if (report) *report = rep;
}

namespace {

// A scanline image's values as float. OpenImageIO's read_image, asked for float, stages a scanline
// image in a buffer of about 64 MiB whatever the image's size (ImageInput::read_scanlines, 2.4: one
// allocation per read, most of the time of reading a small image). Here: the file's own (native)
// values, at most kReadChunkBytes of rows at a time, then OpenImageIO's conversion (convert_image, as
// read_scanlines does), channel by channel where the channels have their own formats. Tiled files are
// read by read_image, which converts tile by tile.
constexpr size_t kReadChunkBytes = size_t{1} << 20;

bool read_scanlines_as_float(OIIO::ImageInput& in, const OIIO::ImageSpec& spec, float* out) {
    const int w = spec.width, nch = spec.nchannels;
    const size_t pixel_bytes = spec.pixel_bytes(true);
    const size_t row_bytes = pixel_bytes * static_cast<size_t>(w);
    const int rows = static_cast<int>(std::clamp<size_t>(kReadChunkBytes / row_bytes, 1, size_t(spec.height)));
    const OIIO::stride_t fx = OIIO::stride_t(nch) * OIIO::stride_t(sizeof(float)), fy = fx * w;
    std::vector<unsigned char> buf(row_bytes * static_cast<size_t>(rows));
    for (int y = 0; y < spec.height; y += rows) {
        const int n = std::min(rows, spec.height - y);
        if (!in.read_scanlines(0, 0, spec.y + y, spec.y + y + n, spec.z, 0, nch, OIIO::TypeDesc::UNKNOWN, buf.data()))
            return false;
        float* dst = out + static_cast<size_t>(y) * static_cast<size_t>(w) * static_cast<size_t>(nch);
        if (spec.channelformats.empty()) {
            if (!OIIO::convert_image(nch, w, n, 1, buf.data(), spec.format, OIIO::AutoStride, OIIO::AutoStride,
                                     OIIO::AutoStride, dst, OIIO::TypeDesc::FLOAT, fx, fy, OIIO::AutoStride))
                return false;
            continue;
        }
        if (spec.channelformats.size() != static_cast<size_t>(nch)) return false;
        size_t offset = 0;
        for (int c = 0; c < nch; ++c) {
            const OIIO::TypeDesc f = spec.channelformats[static_cast<size_t>(c)];
            if (!OIIO::convert_image(1, w, n, 1, buf.data() + offset, f, OIIO::stride_t(pixel_bytes),
                                     OIIO::stride_t(row_bytes), OIIO::AutoStride, dst + c, OIIO::TypeDesc::FLOAT, fx,
                                     fy, OIIO::AutoStride))
                return false;
            offset += f.size();
        }
    }
    return true;
}

}  // namespace

Image read_image(const std::string& path) {
    const std::string unsafe = image_file_unsafe_reason(path);
    if (!unsafe.empty()) throw std::runtime_error("cannot read " + path + ": " + unsafe);
    std::unique_ptr<OIIO::ImageInput> in = OIIO::ImageInput::open(path);
    if (!in) throw std::runtime_error("cannot read " + path + ": " + oiio_error(""));
    const OIIO::ImageSpec& spec = in->spec();
    // The header decides the allocation: a few bytes may claim 65535 x 65535 pixels.
    const uint64_t values = uint64_t(std::max(spec.width, 0)) * uint64_t(std::max(spec.height, 0)) *
                            uint64_t(std::max(spec.depth, 1)) * uint64_t(std::max(spec.nchannels, 0));
    if (spec.width < 1 || spec.height < 1 || spec.nchannels < 1 || spec.depth > 1 || values > kMaxReadValues) {
        in->close();
        throw std::runtime_error("cannot read " + path + ": " + std::to_string(spec.width) + " x " +
                                 std::to_string(spec.height) + " pixels of " + std::to_string(spec.nchannels) +
                                 " channels; expected a 2D image of at most " + std::to_string(kMaxReadValues) +
                                 " values (2^28)");
    }
    Image img;
    img.width = spec.width;
    img.height = spec.height;
    img.channels = spec.nchannels;
    img.pixels.resize(static_cast<size_t>(spec.width) * spec.height * spec.nchannels);
    const bool ok = spec.tile_width > 0
                        ? in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, img.pixels.data())
                        : read_scanlines_as_float(*in, spec, img.pixels.data());
    if (!ok) {
        const std::string e = oiio_error(in->geterror());
        in->close();
        throw std::runtime_error("cannot read " + path + ": " + e);
    }
    in->close();
    return img;
}

}  // namespace lcsn
