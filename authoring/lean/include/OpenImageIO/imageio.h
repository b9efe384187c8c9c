// Lean build only (authoring/lean/README.md): the OpenImageIO names the model sources use, with
// no image I/O behind them. ImageInput::open and ImageOutput::create always fail, with an error
// saying the lean build reads and writes no images: an asset with an image density profile is
// rejected naming its file, and `lcsn pack` leaves the EXR out (pack.cpp asks lcsn_lean_images()).
#pragma once

#include <memory>
#include <string>
#include <vector>

#define LCSN_LEAN_NO_IMAGES 1

namespace OIIO {

struct TypeDesc {
    enum BASETYPE { UNKNOWN, UINT8, UINT16, FLOAT, DOUBLE };
    TypeDesc(BASETYPE b = UNKNOWN) : basetype(b) {}
    BASETYPE basetype;
};

struct ImageSpec {
    ImageSpec() = default;
    ImageSpec(int w, int h, int c, TypeDesc f) : width(w), height(h), nchannels(c), format(f) {}
    template <class T> void attribute(const std::string&, const T&) {}
    int width = 0, height = 0, nchannels = 0;
    TypeDesc format;
    std::vector<std::string> channelnames;
    int alpha_channel = -1;
};

inline std::string geterror() {
    return "this lean lcsn build reads and writes no image files (build lcsn with OpenImageIO: docs/building.md)";
}

class ImageInput {
public:
    static std::unique_ptr<ImageInput> open(const std::string&) { return nullptr; }
    const ImageSpec& spec() const { return spec_; }
    template <class T> bool read_image(int, int, int, int, TypeDesc, T*) { return false; }
    bool close() { return true; }
    std::string geterror() const { return OIIO::geterror(); }

private:
    ImageSpec spec_;
};

class ImageOutput {
public:
    static std::unique_ptr<ImageOutput> create(const std::string&) { return nullptr; }
    bool open(const std::string&, const ImageSpec&) { return false; }
    template <class T> bool write_image(TypeDesc, const T*) { return false; }
    bool close() { return false; }
    std::string geterror() const { return OIIO::geterror(); }
};

}  // namespace OIIO
