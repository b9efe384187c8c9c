// The one OpenImageIO float-image writer (oiio_write.hpp). In lcsn_model, since lcsn pack's EXR data
// texture needs it; the lean build compiles it against authoring/lean/include's stand-in.
#include "oiio_write.hpp"

#include <memory>

namespace lcsn::detail {

std::string oiio_error(const std::string& primary) {
    std::string e = primary;
    const std::string global = OIIO::geterror();
    if (!global.empty()) e += e.empty() ? global : "; " + global;
    while (!e.empty() && (e.back() == '\n' || e.back() == ' ')) e.pop_back();
    return e.empty() ? std::string("unknown OpenImageIO error") : e;
}

std::string oiio_write_float_image(const std::string& file, const OIIO::ImageSpec& spec, const float* pixels) {
    std::unique_ptr<OIIO::ImageOutput> out = OIIO::ImageOutput::create(file);
    if (!out) return oiio_error("");
    if (!out->open(file, spec)) return oiio_error(out->geterror());
    std::string error;
    if (!out->write_image(OIIO::TypeDesc::FLOAT, pixels)) error = oiio_error(out->geterror());
    if (!out->close() && error.empty()) error = oiio_error(out->geterror());
    return error;
}

}  // namespace lcsn::detail
