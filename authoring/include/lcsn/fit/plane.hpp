// lcsn by-example fitting: a single-channel float image (a "plane"), the working type of the fitting
// pipeline. Row-major, row 0 at the top, pixel (x, y) covers [x, x + 1) x [y, y + 1) and its centre is
// at (x + 0.5, y + 0.5) in pixel coordinates (x right, y down, as in texture space).
#pragma once

#include <cstddef>
#include <vector>

namespace lcsn::fit {

struct Plane {
    int width = 0, height = 0;
    std::vector<float> v;            // width * height values

    Plane() = default;
    Plane(int w, int h, float fill = 0.f) : width(w), height(h), v(static_cast<size_t>(w) * h, fill) {}

    size_t size() const { return v.size(); }
    float& operator()(int x, int y) { return v[static_cast<size_t>(y) * width + x]; }
    float operator()(int x, int y) const { return v[static_cast<size_t>(y) * width + x]; }
    // Periodic access: coordinates are wrapped into the plane.
    float wrapped(int x, int y) const {
        x %= width;
        y %= height;
        if (x < 0) x += width;
        if (y < 0) y += height;
        return (*this)(x, y);
    }
};

// Mean and (population) variance of a plane's values.
double mean(const Plane& p);
double variance(const Plane& p);

// The rectangle [x, x + w) x [y, y + h) of a plane (must lie inside it).
Plane crop(const Plane& p, int x, int y, int w, int h);

}  // namespace lcsn::fit
