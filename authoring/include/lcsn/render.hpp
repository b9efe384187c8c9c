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

// Throws std::invalid_argument when width or height is outside 1..65536 or the pixel count above 2^28.
void check_render_size(int width, int height);

}  // namespace lcsn
