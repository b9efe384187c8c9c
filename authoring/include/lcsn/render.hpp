// lcsn offline renderer (the baker): multi-threaded and tiled, bitwise identical for any thread count.
// Spot layers are splatted: each impulse's Gaussians are evaluated only over the pixels of their
// support (an exact row interval per Gaussian), so the cost per pixel is the number of
// (impulse, Gaussian) pairs that cover it. LRP layers are evaluated per pixel. The result matches
// the point evaluator (evaluate.hpp) to float rounding.
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "lcsn/compiled.hpp"

namespace lcsn {

enum class Channel { Value, Gradient, Normal };

// The normal of the height field bump x value (x right, y down): N = normalize(-bump dv/dx, -bump dv/dy, 1),
// as the shader library's lcsn_normal computes it. The Normal channel stores 0.5 + 0.5 N.
inline glm::vec3 surface_normal(glm::vec2 gradient, float bump) {
    const float nx = -bump * gradient.x, ny = -bump * gradient.y;
    const float inv = 1.f / std::sqrt(nx * nx + ny * ny + 1.f);
    return glm::vec3(nx * inv, ny * inv, inv);
}

struct RenderParams {
    int width = 512;                 // pixels
    int height = 512;
    glm::dvec2 origin{0.0, 0.0};     // texture point at the image's top-left corner
    double scale = 1.0 / 64.0;       // texture units per pixel; pixel (i, j) is at origin + (i + .5, j + .5) scale
    Channel channel = Channel::Value;
    float bump = 1.0f;               // Normal: N = normalize(-bump * dv/dx, -bump * dv/dy, 1), x right, y down
    int threads = 0;                 // 0 = all hardware threads
    bool splat = true;               // false: evaluate every pixel with the point evaluator (slow reference)
    // Anti-aliasing (docs/model.md section 12). Any of these renders per pixel with the point evaluator.
    bool filter = false;             // evaluate_filtered with each pixel's footprint
    float filter_sigma = static_cast<float>(filtering::kSigma);  // footprint std, pixels, finite >= 0
    double tilt_degrees = 0.0;       // > 0: a perspective view of the texture plane, top receding, [0, 63]
    int supersample = 1;             // N x N point samples per pixel, averaged (not with filter), 1..64
    bool supersample_gaussian = false;  // the N x N samples span +-2 filter_sigma pixels around the pixel centre,
                                        // weighted by the footprint Gaussian: the numerical footprint integral
    std::function<void(double)> progress;  // called with the fraction done, from the calling thread
};

struct Image {
    int width = 0, height = 0, channels = 0;
    std::vector<float> pixels;       // row-major, interleaved channels, row 0 at the top
};

struct RenderStats {
    double seconds = 0.0;
    uint64_t gaussian_evals = 0;     // (pixel, Gaussian) evaluations inside the support, splat path only
    int threads = 1;
};

// Channels: Value 1 (the output value), Gradient 2 (d value / d p per texture unit), Normal 3 (N * 0.5 + 0.5).
Image render(const CompiledTexture& tex, const RenderParams& params, RenderStats* stats = nullptr);

// The texture point seen at continuous image position (x, y) (pixel (i, j) has its centre at
// (i + 0.5, j + 0.5)) and its screen derivatives dp/dx, dp/dy (texture units per pixel).
// Orthographic: p = origin + (x, y) scale. Perspective (tilt t > 0, docs/model.md section 12): a pinhole
// camera of focal length H pixels looks at the plane through the image centre, which shows the same
// point as the orthographic view; the plane is tilted by t about the image's horizontal axis, the top
// receding: with sx = x - W/2, sy = y - H/2, d = H cos t + sy sin t,
//   p = centre + scale (sx H cos t / d, sy H / d).
struct PixelPoint {
    glm::dvec2 p{0.0};
    glm::dvec2 dpdx{0.0}, dpdy{0.0};
};
PixelPoint pixel_point(const RenderParams& params, double x, double y);
constexpr double kMaxTiltDegrees = 63.0;  // tan(t) < 2 keeps the horizon above the image

// Throws std::invalid_argument when width or height is outside 1..65536 or the pixel count above 2^28.
void check_render_size(int width, int height);

}  // namespace lcsn
