// lcsn image files: writing rendered images (PNG, EXR, TIFF) through OpenImageIO, and reading them back.
//
// The format comes from the file's extension (case-insensitive): .png, .exr, .tif / .tiff.
//
// Bit depth (WriteOptions::bits, 0 = the format's default):
//   PNG   8 (default) or 16 bit unsigned integer
//   TIFF  8 (default) or 16 bit unsigned integer, 32 = 32-bit float
//   EXR   16 = half, 32 = float (default)
//
// Channel mapping by the image's channel count (see render.hpp's Channel):
//   1 (value)     grey. Integer formats clamp to [0, 1] (NaN becomes 0); float formats store it raw.
//   2 (gradient)  integer formats: RGB with R = 0.5 + s * gx, G = 0.5 + s * gy, B = 0, clamped to [0, 1], where
//                 s = WriteOptions::gradient_scale, or when that is 0 the default 0.5 / max|g| over both
//                 channels of the image (1 when the gradient is 0 everywhere), which maps the largest
//                 component to exactly 0 or 1. The scale used is reported in WriteReport::gradient_scale.
//                 Float formats store the two channels raw (channels "R", "G"), no scale.
//   3 (normal)    RGB, already encoded as N * 0.5 + 0.5 by the renderer; integer formats clamp.
//
// Writing is atomic: the image goes to a temporary file in the destination folder whose name keeps the
// real extension last, so that OpenImageIO picks the format (out.png -> out.tmp-<pid>-<n>.png), and is
// then renamed over the destination. On any failure the temporary file is removed, an
// existing destination is left untouched, and std::runtime_error names the path and the cause.
#pragma once

#include <cstdint>
#include <string>

#include "lcsn/render.hpp"

namespace lcsn {

enum class ImageFormat { Png, Exr, Tiff };

struct WriteOptions {
    int bits = 0;                  // 0 = the format's default (PNG 8, TIFF 8, EXR 32); see the table above
    double gradient_scale = 0.0;   // 2-channel images in integer formats: 0 = 0.5 / max|g| of the image
};

// What write_image() did, for the caller to report.
struct WriteReport {
    ImageFormat format = ImageFormat::Png;
    int bits = 8;                  // the bit depth actually written (32 = float, 16 in EXR = half)
    bool float_data = false;       // float samples (EXR, TIFF 32)
    bool gradient_encoded = false; // a 2-channel image was encoded as 0.5 + s g in an integer format
    double gradient_scale = 0.0;   // s, when gradient_encoded
};

// The format of `path` from its extension. Throws std::invalid_argument naming the extension and the
// allowed ones.
ImageFormat image_format_for(const std::string& path);

// The bit depth `options` selects for `format` (resolving 0 to the default). Throws
// std::invalid_argument when the format does not support it.
int resolve_bits(ImageFormat format, const WriteOptions& options);

// The default gradient scale of a 2-channel image: 0.5 / max|g| (1 when max|g| is 0 or not finite).
double default_gradient_scale(const Image& image);

// Writes `image` to `path` (see above). Throws std::invalid_argument for an unsupported extension,
// bit depth or channel count, std::runtime_error for an I/O failure; nothing is left behind either way.
void write_image(const Image& image, const std::string& path, const WriteOptions& options = {},
                 WriteReport* report = nullptr);

// Reads the first subimage of any file OpenImageIO can read, every channel, as float (integer
// formats normalised to [0, 1]). Throws std::runtime_error naming the path and OIIO's error.
// Images larger than this many values (width x height x channels, 2^28 = 1 GiB of floats) are refused
// from the header, before any pixel is allocated; so are 3D (volume) images.
constexpr uint64_t kMaxReadValues = uint64_t{1} << 28;
Image read_image(const std::string& path);

}  // namespace lcsn
