// By-example fitting: planes, reading examples, grey / colour conversion.
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "lcsn/fit/fit.hpp"
#include "lcsn/fit/plane.hpp"
#include "lcsn/image_io.hpp"

namespace lcsn::fit {

double mean(const Plane& p) {
    if (p.v.empty()) return 0.0;
    double s = 0.0;
    for (float x : p.v) s += x;
    return s / double(p.v.size());
}

double variance(const Plane& p) {
    if (p.v.empty()) return 0.0;
    const double m = mean(p);
    double s = 0.0;
    for (float x : p.v) s += (x - m) * (x - m);
    return s / double(p.v.size());
}

Plane crop(const Plane& p, int x, int y, int w, int h) {
    if (x < 0 || y < 0 || w < 0 || h < 0 || x + w > p.width || y + h > p.height)
        throw std::invalid_argument("crop: rectangle outside the plane");
    Plane out(w, h);
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) out(i, j) = p(x + i, y + j);
    return out;
}

namespace {

const char* channel_name(int c, int channels) {
    static const char* rgba[] = {"R", "G", "B", "A"};
    if (channels <= 2) return c == 0 ? "grey" : "alpha";
    return c < 4 ? rgba[c] : "extra";
}

// NaN / Inf / magnitude check over the channels that are fitted (alpha and extra channels are ignored).
void check_finite(const Image& image, const std::string& name) {
    if (image.width <= 0 || image.height <= 0 || image.channels <= 0)
        throw FitError(name + ": the image is empty (" + std::to_string(image.width) + "x" +
                       std::to_string(image.height) + ", " + std::to_string(image.channels) +
                       " channels); expected a non-empty image");
    const int used = image.channels >= 3 ? 3 : 1;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x)
            for (int c = 0; c < used; ++c) {
                const float v = image.pixels[(size_t(y) * image.width + x) * image.channels + c];
                if (!std::isfinite(v)) {
                    std::ostringstream s;
                    s << name << ": pixel (" << x << ", " << y << ") channel " << channel_name(c, image.channels)
                      << " is " << (std::isnan(v) ? "NaN" : (v > 0 ? "+Inf" : "-Inf"))
                      << "; expected finite values in every pixel";
                    throw FitError(s.str());
                }
                if (std::fabs(double(v)) > kMaxPixelMagnitude) {
                    std::ostringstream s;
                    s << name << ": pixel (" << x << ", " << y << ") channel " << channel_name(c, image.channels)
                      << " is " << v << "; expected values of magnitude at most " << kMaxPixelMagnitude
                      << " in every pixel";
                    throw FitError(s.str());
                }
            }
}

}  // namespace

Plane luminance_plane(const Image& image, const std::string& name) {
    check_finite(image, name);
    return image_luminance(image);
}

std::vector<Plane> colour_planes(const Image& image) {
    const int n = image.channels >= 3 ? 3 : 1;
    std::vector<Plane> out(n, Plane(image.width, image.height));
    for (int c = 0; c < n; ++c)
        for (size_t i = 0; i < out[c].size(); ++i) out[c].v[i] = image.pixels[i * image.channels + c];
    return out;
}

Plane image_luminance(const Image& image) {
    Plane p(image.width, image.height);
    const int ch = image.channels;
    for (size_t i = 0; i < p.size(); ++i) {
        const float* px = &image.pixels[i * ch];
        p.v[i] = ch >= 3 ? 0.2126f * px[0] + 0.7152f * px[1] + 0.0722f * px[2] : px[0];
    }
    return p;
}

Image plane_image(const Plane& p) {
    Image im;
    im.width = p.width;
    im.height = p.height;
    im.channels = 1;
    im.pixels = p.v;
    return im;
}

Image read_example(const std::string& path) {
    try {
        Image img = read_image(path);
        if (img.width <= 0 || img.height <= 0 || img.channels <= 0 ||
            img.pixels.size() != size_t(img.width) * img.height * img.channels)
            throw FitError(path + ": not a readable image (no pixels); expected an image file (PNG, JPEG, TIFF, EXR, ...)");
        return img;
    } catch (const FitError&) {
        throw;
    } catch (const std::exception& e) {
        // One line: OpenImageIO's messages may hold several.
        std::string msg = e.what();
        while (!msg.empty() && (msg.back() == '\n' || msg.back() == ' ')) msg.pop_back();
        for (size_t i = 0; (i = msg.find('\n', i)) != std::string::npos;) msg.replace(i, 1, "; ");
        throw FitError(msg + "; expected a readable image file (PNG, JPEG, TIFF, EXR, ...)");
    }
}

}  // namespace lcsn::fit
