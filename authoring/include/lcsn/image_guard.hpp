// Checks made on an image file before OpenImageIO opens it: malformed metadata that OpenImageIO 2.4
// (Debian 12) would read past the end of. Used by every reader of image files (read_image, density
// images of assets) and by the image fuzz target.
#pragma once

#include <string>

namespace lcsn {

// "" when `path` may be handed to OpenImageIO, else why not ("the APP13 IPTC block claims 139 bytes,
// the segment holds 37"). Only JPEG files (FF D8) are inspected: their APP1 (Exif, XMP) and APP13
// (Photoshop IPTC) segments before the first scan, which OpenImageIO 2.4's JPEG reader parses
// without bounds checks (found by the image fuzz target: docs/reliability.md, finding 6). Other
// files, and files that cannot be opened, give "" (the reader reports those itself).
std::string image_file_unsafe_reason(const std::string& path);

}  // namespace lcsn
