// Fuzz target: image input for fitting. The bytes become a file (byte 0 picks the extension: PNG,
// TIFF, OpenEXR, BMP, PNM, HDR, JPEG, TGA), read by read_example (OpenImageIO), then the fit's
// preprocessing: luminance_plane, colour_planes, periodic_smooth and split_structure (ratio 0.2).
// Small images only (at most 64 x 64, 4 channels: the header is checked first). Findings: a crash, a
// sanitizer report, an exception other than FitError, or a non-finite value in the planes computed.
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <string>

#include <OpenImageIO/imageio.h>

#include "lcsn/fit/fit.hpp"
#include "lcsn/fit/spectrum.hpp"

namespace {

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
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (size < 2) return 0;
    static const char* kExt[] = {".png", ".tif", ".exr", ".bmp", ".pnm", ".hdr", ".jpg", ".tga"};
    const char* dir = std::getenv("TMPDIR");
    const std::string path = std::string(dir && *dir ? dir : "/tmp") + "/lcsn_fuzz_image_" +
                             std::to_string(::getpid()) + kExt[data[0] % 8];
    {
        std::ofstream f(path, std::ios::binary | std::ios::trunc);
        f.write(reinterpret_cast<const char*>(data) + 1, static_cast<std::streamsize>(size - 1));
    }
    {
        auto in = OIIO::ImageInput::open(path);
        if (!in) {
            (void)OIIO::geterror();
            std::remove(path.c_str());
            return 0;
        }
        const OIIO::ImageSpec& s = in->spec();
        const bool small = s.width >= 1 && s.height >= 1 && s.width <= 64 && s.height <= 64 && s.depth <= 1 &&
                           s.nchannels >= 1 && s.nchannels <= 4;
        in->close();
        if (!small) {
            std::remove(path.c_str());
            return 0;
        }
    }
    try {
        const lcsn::Image img = lcsn::fit::read_example(path);
        std::remove(path.c_str());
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
        std::remove(path.c_str());
    }
    return 0;
}
