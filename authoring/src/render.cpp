#include "lcsn/render.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>
#include <thread>

#include "lcsn/evaluate.hpp"
#include "lcsn/prng.hpp"

namespace lcsn {
namespace {

constexpr int kTile = 64;  // fixed tile size: the work split never depends on the thread count

int floor_to_int(double v) { return static_cast<int>(std::floor(v)); }

struct TileBuffers {
    std::vector<float> value, gx, gy;
    void reset(size_t n, bool grad) {
        value.assign(n, 0.f);
        if (grad) {
            gx.assign(n, 0.f);
            gy.assign(n, 0.f);
        }
    }
};

// Adds one spot layer's raw value (and gradient) over a tile by splatting its impulses.
uint64_t splat_spot(const CompiledTexture& tex, const CSpot& sp, const RenderParams& rp, int i0, int j0, int tw,
                    int th, bool grad, TileBuffers& out) {
    const double k = sp.cell_size;
    const double h = rp.scale / k;  // layer cells per pixel
    // Layer coordinates of the tile's first pixel centre, split into an integer base and a local part.
    const double x0 = rp.origin.x + (i0 + 0.5) * rp.scale, y0 = rp.origin.y + (j0 + 0.5) * rp.scale;
    // Affine lattice: g = M p / k; ea, eb = the layer-coordinate steps of one pixel along a and b.
    const double m00 = sp.lattice[0], m01 = sp.lattice[1], m10 = sp.lattice[2], m11 = sp.lattice[3];
    const double u0 = sp.affine ? (m00 * x0 + m01 * y0) / k : x0 / k;
    const double v0 = sp.affine ? (m10 * x0 + m11 * y0) / k : y0 / k;
    const double sax = sp.affine ? m00 * h : h, say = sp.affine ? m10 * h : 0.0;
    const double sbx = sp.affine ? m01 * h : 0.0, sby = sp.affine ? m11 * h : h;
    const int bx = floor_to_int(u0), by = floor_to_int(v0);
    const double lx0 = u0 - bx, ly0 = v0 - by;  // tile origin relative to base cell
    const double r = sp.support + double(kSupportMargin);
    // The cells whose impulses can reach the tile: the bounding box of its parallelogram, widened by r.
    const double ax = (tw - 1) * sax, ay = (tw - 1) * say, bxx = (th - 1) * sbx, byy = (th - 1) * sby;
    const double xlo = std::min({0.0, ax, bxx, ax + bxx}), xhi = std::max({0.0, ax, bxx, ax + bxx});
    const double ylo = std::min({0.0, ay, byy, ay + byy}), yhi = std::max({0.0, ay, byy, ay + byy});
    const int cx0 = floor_to_int(lx0 + xlo - r) - 1, cx1 = floor_to_int(lx0 + xhi + r);
    const int cy0 = floor_to_int(ly0 + ylo - r) - 1, cy1 = floor_to_int(ly0 + yhi + r);
    const double M = sp.m_max, alpha = sp.alpha, beta = sp.beta;
    const float inv_k = 1.f / static_cast<float>(sp.cell_size);
    uint64_t evals = 0;
    for (int dy = cy0; dy <= cy1; ++dy) {
        for (int dx = cx0; dx <= cx1; ++dx) {
            const glm::ivec2 c(static_cast<int32_t>(static_cast<uint32_t>(bx) + static_cast<uint32_t>(dx)),
                               static_cast<int32_t>(static_cast<uint32_t>(by) + static_cast<uint32_t>(dy)));
            for_each_impulse(tex, sp, c, [&](const Impulse& imp) {
                const double px = dx + double(imp.local.x), py = dy + double(imp.local.y);  // relative to base
                const double cr = imp.cos_r, sr = imp.sin_r, is = imp.inv_scale;
                // q(a, b) = R(-theta) (l(a, b) - p) / s, affine in the tile pixel indices (a, b).
                const double ddx = lx0 - px, ddy = ly0 - py;
                const double q0x = (cr * ddx + sr * ddy) * is, q0y = (cr * ddy - sr * ddx) * is;
                // d q / d a = R(-theta) ea / s, d q / d b = R(-theta) eb / s (identity: ea = (h, 0), eb = (0, h)).
                const double qax = sp.affine ? (cr * sax + sr * say) * is : cr * h * is;
                const double qay = sp.affine ? (cr * say - sr * sax) * is : -sr * h * is;
                const double qbx = sp.affine ? (cr * sbx + sr * sby) * is : sr * h * is;
                const double qby = sp.affine ? (cr * sby - sr * sbx) * is : cr * h * is;
                const CKernel& kr = sp.kernels[static_cast<size_t>(imp.kernel)];
                for (int gi = kr.first; gi < kr.first + kr.count; ++gi) {
                    const CGaussian& g = sp.gaussians[static_cast<size_t>(gi)];
                    const double pxx = g.pxx, pxy = g.pxy, pyy = g.pyy;
                    const double e0x = q0x - g.center.x, e0y = q0y - g.center.y;
                    // Quadratic form in (a, b): m = [a b] Q [a b]^T + 2 [a b] l + e0^T P e0.
                    const double Qaa = qax * (pxx * qax + pxy * qay) + qay * (pxy * qax + pyy * qay);
                    const double Qab = qax * (pxx * qbx + pxy * qby) + qay * (pxy * qbx + pyy * qby);
                    const double Qbb = qbx * (pxx * qbx + pxy * qby) + qby * (pxy * qbx + pyy * qby);
                    const double la = qax * (pxx * e0x + pxy * e0y) + qay * (pxy * e0x + pyy * e0y);
                    const double lb = qbx * (pxx * e0x + pxy * e0y) + qby * (pxy * e0x + pyy * e0y);
                    const double c0 = e0x * (pxx * e0x + pxy * e0y) + e0y * (pxy * e0x + pyy * e0y);
                    const double det = Qaa * Qbb - Qab * Qab;
                    // Centre row of the ellipse and its half extent in b: m < M.
                    const double bc = (la * Qab - lb * Qaa) / det;
                    const double hb = std::sqrt(M * Qaa / det);
                    const int b_lo = std::max(0, static_cast<int>(std::ceil(bc - hb)));
                    const int b_hi = std::min(th - 1, static_cast<int>(std::floor(bc + hb)));
                    if (b_lo > b_hi) continue;
                    const double amp = double(g.amp) * imp.weight;
                    for (int b = b_lo; b <= b_hi; ++b) {
                        // m(a) = Qaa a^2 + 2 (Qab b + la) a + (Qbb b^2 + 2 lb b + c0)
                        const double B = 2.0 * (Qab * b + la);
                        const double C = Qbb * b * b + 2.0 * lb * b + c0 - M;
                        const double disc = B * B - 4.0 * Qaa * C;
                        if (disc <= 0.0) continue;
                        const double sq = std::sqrt(disc);
                        const int a_lo = std::max(0, static_cast<int>(std::ceil((-B - sq) / (2.0 * Qaa))));
                        const int a_hi = std::min(tw - 1, static_cast<int>(std::floor((-B + sq) / (2.0 * Qaa))));
                        if (a_lo > a_hi) continue;
                        float* vrow = out.value.data() + static_cast<size_t>(b) * kTile;
                        const double ebx = e0x + b * qbx, eby = e0y + b * qby;
                        for (int a = a_lo; a <= a_hi; ++a) {
                            const double ex = ebx + a * qax, ey = eby + a * qay;
                            const double pex = pxx * ex + pxy * ey, pey = pxy * ex + pyy * ey;
                            const double m = ex * pex + ey * pey;
                            if (m >= M) continue;
                            const double e = std::exp(-0.5 * m);
                            vrow[a] += static_cast<float>(amp * (e - alpha + beta * m));
                            ++evals;
                            if (grad) {
                                const double gf = amp * (2.0 * beta - e) * is;
                                const size_t o = static_cast<size_t>(b) * kTile + static_cast<size_t>(a);
                                if (sp.affine) {  // d/dp = M^T d/dg / k
                                    const double Gx = gf * (cr * pex - sr * pey), Gy = gf * (sr * pex + cr * pey);
                                    out.gx[o] += static_cast<float>(m00 * Gx + m10 * Gy) * inv_k;
                                    out.gy[o] += static_cast<float>(m01 * Gx + m11 * Gy) * inv_k;
                                } else {
                                    out.gx[o] += static_cast<float>(gf * (cr * pex - sr * pey)) * inv_k;
                                    out.gy[o] += static_cast<float>(gf * (sr * pex + cr * pey)) * inv_k;
                                }
                            }
                        }
                    }
                }
            });
        }
    }
    return evals;
}

// Writes one output sample (already through map_output) in the channel's form.
void write_pixel(const RenderParams& rp, Image& img, int x, int y, float value, glm::vec2 grad) {
    float* px = img.pixels.data() + (static_cast<size_t>(y) * img.width + x) * img.channels;
    switch (rp.channel) {
        case Channel::Value: px[0] = value; break;
        case Channel::Gradient: px[0] = grad.x; px[1] = grad.y; break;
        case Channel::Normal: {
            const glm::vec3 nrm = surface_normal(grad, rp.bump);
            px[0] = 0.5f + 0.5f * nrm.x;
            px[1] = 0.5f + 0.5f * nrm.y;
            px[2] = 0.5f + 0.5f * nrm.z;
            break;
        }
    }
}

bool per_pixel_options(const RenderParams& rp) { return rp.filter || rp.tilt_degrees != 0.0 || rp.supersample > 1; }

// One pixel of the per-pixel path: filtered, supersampled or a single point sample.
Sample pixel_value(const CompiledTexture& tex, const RenderParams& rp, int i, int j) {
    if (rp.supersample > 1) {
        const int n = rp.supersample;
        double v = 0.0, gx = 0.0, gy = 0.0, wsum = 0.0;
        for (int b = 0; b < n; ++b)
            for (int a = 0; a < n; ++a) {
                double ox = (a + 0.5) / n, oy = (b + 0.5) / n, w = 1.0;
                if (rp.supersample_gaussian) {  // +-2 sigma, Gaussian weights
                    const double za = 4.0 * ((a + 0.5) / n - 0.5), zb = 4.0 * ((b + 0.5) / n - 0.5);
                    ox = 0.5 + za * rp.filter_sigma;
                    oy = 0.5 + zb * rp.filter_sigma;
                    w = std::exp(-0.5 * (za * za + zb * zb));
                }
                const PixelPoint pp = pixel_point(rp, i + ox, j + oy);
                const Sample s = evaluate(tex, split_point(pp.p));
                v += w * s.value;
                gx += w * s.gradient.x;
                gy += w * s.gradient.y;
                wsum += w;
            }
        Sample acc;
        acc.value = static_cast<float>(v / wsum);
        acc.gradient = glm::vec2(static_cast<float>(gx / wsum), static_cast<float>(gy / wsum));
        return acc;
    }
    const PixelPoint pp = pixel_point(rp, i + 0.5, j + 0.5);
    if (rp.filter)
        return evaluate_filtered(tex, split_point(pp.p), glm::vec2(pp.dpdx), glm::vec2(pp.dpdy), rp.filter_sigma);
    return evaluate(tex, split_point(pp.p));
}

uint64_t render_tile(const CompiledTexture& tex, const RenderParams& rp, Image& img, int tile_x, int tile_y) {
    const int i0 = tile_x * kTile, j0 = tile_y * kTile;
    const int tw = std::min(kTile, rp.width - i0), th = std::min(kTile, rp.height - j0);
    const bool grad = rp.channel != Channel::Value;
    uint64_t evals = 0;
    if (per_pixel_options(rp)) {
        for (int b = 0; b < th; ++b)
            for (int a = 0; a < tw; ++a) {
                const Sample s = pixel_value(tex, rp, i0 + a, j0 + b);
                write_pixel(rp, img, i0 + a, j0 + b, s.value, s.gradient);
            }
        return 0;
    }
    if (!rp.splat) {
        for (int b = 0; b < th; ++b)
            for (int a = 0; a < tw; ++a) {
                const glm::dvec2 p = rp.origin + glm::dvec2(i0 + a + 0.5, j0 + b + 0.5) * rp.scale;
                Sample s = evaluate(tex, split_point(p));
                write_pixel(rp, img, i0 + a, j0 + b, s.value, s.gradient);  // evaluate() ends with map_output
            }
        return 0;
    }
    const size_t n = static_cast<size_t>(kTile) * kTile;
    std::vector<float> total(n, 0.f), tgx(grad ? n : 0, 0.f), tgy(grad ? n : 0, 0.f);
    TileBuffers buf;
    for (int index : tex.output_layers) {
        const CLayer& layer = tex.layers[static_cast<size_t>(index)];
        buf.reset(n, grad);
        if (const auto* sp = std::get_if<CSpot>(&layer.body)) {
            evals += splat_spot(tex, *sp, rp, i0, j0, tw, th, grad, buf);
        } else {
            for (int b = 0; b < th; ++b)
                for (int a = 0; a < tw; ++a) {
                    const glm::dvec2 p = rp.origin + glm::dvec2(i0 + a + 0.5, j0 + b + 0.5) * rp.scale;
                    const Sample s = eval_layer_raw(tex, index, split_point(p));
                    const size_t o = static_cast<size_t>(b) * kTile + a;
                    buf.value[o] = s.value;
                    if (grad) {
                        buf.gx[o] = s.gradient.x;
                        buf.gy[o] = s.gradient.y;
                    }
                }
        }
        const float w = static_cast<float>(layer.weight / layer_stddev(layer));
        const float mean = static_cast<float>(layer_mean(layer));
        for (size_t o = 0; o < n; ++o) {
            total[o] += w * (buf.value[o] - mean);
            if (grad) {
                tgx[o] += w * buf.gx[o];
                tgy[o] += w * buf.gy[o];
            }
        }
    }
    for (int b = 0; b < th; ++b)
        for (int a = 0; a < tw; ++a) {
            const size_t o = static_cast<size_t>(b) * kTile + a;
            const Sample s = map_output(tex, total[o], grad ? glm::vec2(tgx[o], tgy[o]) : glm::vec2(0.f));
            write_pixel(rp, img, i0 + a, j0 + b, s.value, s.gradient);
        }
    return evals;
}

}  // namespace

PixelPoint pixel_point(const RenderParams& rp, double x, double y) {
    PixelPoint r;
    if (rp.tilt_degrees == 0.0) {
        r.p = rp.origin + glm::dvec2(x, y) * rp.scale;
        r.dpdx = glm::dvec2(rp.scale, 0.0);
        r.dpdy = glm::dvec2(0.0, rp.scale);
        return r;
    }
    const double t = rp.tilt_degrees * 3.14159265358979323846 / 180.0;
    const double ct = std::cos(t), st = std::sin(t), f = rp.height;
    const double sx = x - 0.5 * rp.width, sy = y - 0.5 * rp.height;
    const double d = f * ct + sy * st;
    const glm::dvec2 centre = rp.origin + glm::dvec2(0.5 * rp.width, 0.5 * rp.height) * rp.scale;
    r.p = centre + rp.scale * glm::dvec2(sx * f * ct / d, sy * f / d);
    r.dpdx = rp.scale * glm::dvec2(f * ct / d, 0.0);
    r.dpdy = rp.scale * (f * ct / (d * d)) * glm::dvec2(-sx * st, f);
    return r;
}

void check_render_size(int width, int height) {
    if (width < 1 || height < 1 || width > 65536 || height > 65536)
        throw std::invalid_argument("size " + std::to_string(width) + "x" + std::to_string(height) +
                                    ": each side must be in 1..65536");
    if (static_cast<int64_t>(width) * height > (int64_t(1) << 28))
        throw std::invalid_argument("size " + std::to_string(width) + "x" + std::to_string(height) +
                                    ": at most 268435456 pixels");
}

Image render(const CompiledTexture& tex, const RenderParams& rp, RenderStats* stats) {
    check_render_size(rp.width, rp.height);
    if (!(rp.scale > 0.0) || !std::isfinite(rp.scale)) throw std::invalid_argument("scale must be finite and > 0");
    if (!std::isfinite(rp.origin.x) || !std::isfinite(rp.origin.y)) throw std::invalid_argument("origin must be finite");
    if (!(rp.filter_sigma >= 0.f) || !std::isfinite(rp.filter_sigma))
        throw std::invalid_argument("filter sigma must be finite and >= 0 (pixels)");
    if (!(rp.tilt_degrees >= 0.0 && rp.tilt_degrees <= kMaxTiltDegrees))
        throw std::invalid_argument("perspective tilt must be in [0, 63] degrees");
    if (rp.supersample < 1 || rp.supersample > 64) throw std::invalid_argument("supersample must be in 1..64");
    if (rp.supersample > 1 && rp.filter) throw std::invalid_argument("supersample and filter are exclusive");
    const auto t0 = std::chrono::steady_clock::now();
    Image img;
    img.width = rp.width;
    img.height = rp.height;
    img.channels = rp.channel == Channel::Value ? 1 : rp.channel == Channel::Gradient ? 2 : 3;
    img.pixels.assign(static_cast<size_t>(rp.width) * rp.height * img.channels, 0.f);
    const int tiles_x = (rp.width + kTile - 1) / kTile, tiles_y = (rp.height + kTile - 1) / kTile;
    const int tiles = tiles_x * tiles_y;
    int threads = rp.threads > 0 ? rp.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    threads = std::min(threads, tiles);
    std::atomic<int> next{0}, done{0};
    std::atomic<uint64_t> evals{0};
    // The calling thread renders too, and is the only one that reports progress (between its tiles).
    const auto worker = [&](bool report) {
        for (int t; (t = next.fetch_add(1)) < tiles;) {
            evals += render_tile(tex, rp, img, t % tiles_x, t / tiles_x);
            const int d = ++done;
            if (report && rp.progress) rp.progress(static_cast<double>(d) / tiles);
        }
    };
    std::vector<std::thread> pool;
    for (int i = 1; i < threads; ++i) pool.emplace_back(worker, false);
    worker(true);
    for (auto& th : pool) th.join();
    if (rp.progress) rp.progress(1.0);
    if (stats) {
        stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        stats->gaussian_evals = evals.load();
        stats->threads = threads;
    }
    return img;
}

}  // namespace lcsn
