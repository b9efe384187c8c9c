// Private to the authoring library: the one OpenImageIO float-image writer behind write_image
// (image_io.cpp) and lcsn pack's EXR data texture (pack.cpp).
#pragma once

#include <string>

#include <OpenImageIO/imageio.h>

namespace lcsn::detail {

// OpenImageIO's message for a failure: `primary` (an ImageOutput/ImageInput's geterror()) and the
// global error joined, trailing newlines removed; never empty.
std::string oiio_error(const std::string& primary);

// Writes `pixels` (spec.nchannels floats per pixel, rows top to bottom) to `file` in the format of its
// extension, converting to spec.format. Returns "" on success, else OpenImageIO's message. The output
// is closed and destroyed before it returns, so the caller may rename or remove the file at once.
std::string oiio_write_float_image(const std::string& file, const OIIO::ImageSpec& spec, const float* pixels);

}  // namespace lcsn::detail
