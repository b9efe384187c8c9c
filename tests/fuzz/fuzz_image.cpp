// Fuzz target: image input for fitting. The bytes become a file (byte 0 picks the extension: PNG,
// TIFF, OpenEXR, BMP, PNM, HDR, JPEG, TGA), read by read_example (OpenImageIO), then the fit's
// preprocessing: luminance_plane, colour_planes, periodic_smooth and split_structure (ratio 0.2).
// Small images only (at most 64 x 64, 4 channels: the header is checked first, by the extension's
// plugin alone). Findings: a crash, a sanitizer report, an exception other than FitError, or a
// non-finite value in the planes computed (kept findings: tests/fuzz/regressions/image).
#include <fcntl.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include <OpenImageIO/imageio.h>

#include "lcsn/fit/fit.hpp"
#include "lcsn/image_guard.hpp"
#include "lcsn/fit/spectrum.hpp"

namespace {

const char* const kExt[] = {".png", ".tif", ".exr", ".bmp", ".pnm", ".hdr", ".jpg", ".tga"};
// One scratch file per extension in $TMPDIR (fuzz.sh: a tmpfs folder where there is one), rewritten in
// place by every input (no file created and removed per input) and removed at exit.
std::string g_path[8];

void remove_scratch() {
    for (const std::string& p : g_path)
        if (!p.empty()) ::unlink(p.c_str());
}

void write_scratch(const std::string& path, const uint8_t* data, size_t size) {
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
    bool ok = fd >= 0;
    while (ok && size > 0) {
        const ssize_t n = ::write(fd, data, size);
        ok = n > 0;
        if (ok) data += n, size -= static_cast<size_t>(n);
    }
    if (fd >= 0) ok = ::close(fd) == 0 && ok;
    if (!ok) {
        std::fprintf(stderr, "fuzz_image: cannot write %s\n", path.c_str());
        std::abort();
    }
}

void check_finite(const lcsn::fit::Plane& p, const char* what) {
    for (float v : p.v)
        if (!std::isfinite(v)) {
            std::fprintf(stderr, "fuzz_image: non-finite value in %s (%d x %d)\n", what, p.width, p.height);
            std::abort();
        }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    OIIO::attribute("threads", 1);
    OIIO::attribute("exr_threads", 1);
    const char* dir = std::getenv("TMPDIR");
    for (int i = 0; i < 8; ++i)
        g_path[i] = std::string(dir && *dir ? dir : "/tmp") + "/lcsn_fuzz_image_" + std::to_string(::getpid()) + kExt[i];
    std::atexit(remove_scratch);
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (size < 2) return 0;
    const int format = data[0] % 8;
    const std::string& path = g_path[format];
    write_scratch(path, data + 1, size - 1);
    // The product's own check before any OpenImageIO call (read_example makes it too): files whose
    // metadata OpenImageIO 2.4 would read past are refused there with a message.
    if (!lcsn::image_file_unsafe_reason(path).empty()) return 0;
    {
        // The plugin the extension names, and only it: ImageInput::open(path) would try every other
        // format's reader on a file this one refuses (most mutated inputs), several milliseconds each.
        // A file it opens, read_example's own open(path) opens with the same plugin.
        auto in = OIIO::ImageInput::create(kExt[format] + 1);
        OIIO::ImageSpec opened;
        if (!in || !in->open(path, opened)) {
            if (in) (void)in->geterror();
            (void)OIIO::geterror();
            return 0;
        }
        const OIIO::ImageSpec& s = in->spec();
        const bool small = s.width >= 1 && s.height >= 1 && s.width <= 64 && s.height <= 64 && s.depth <= 1 &&
                           s.nchannels >= 1 && s.nchannels <= 4;
        in->close();
        if (!small) return 0;
    }
    try {
        const lcsn::Image img = lcsn::fit::read_example(path);
        const lcsn::fit::Plane lum = lcsn::fit::luminance_plane(img, "fuzz");
        check_finite(lum, "luminance");
        for (const lcsn::fit::Plane& p : lcsn::fit::colour_planes(img)) check_finite(p, "colour plane");
        const lcsn::fit::PeriodicSmooth ps = lcsn::fit::periodic_smooth(lum);
        check_finite(ps.periodic, "periodic component");
        const lcsn::fit::StructureSplit split = lcsn::fit::split_structure(ps.periodic, 0.2);
        check_finite(split.structure, "structure");
        check_finite(split.remainder_power, "remainder power");
        if (!std::isfinite(split.total_energy) || !std::isfinite(split.fraction)) {
            std::fprintf(stderr, "fuzz_image: non-finite energy\n");
            std::abort();
        }
    } catch (const lcsn::fit::FitError&) {
    }
    return 0;
}
