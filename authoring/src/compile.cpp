#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "lcsn/compiled.hpp"
#include "lcsn/evaluate.hpp"
#include "lcsn/moments.hpp"
#include "lcsn/prng.hpp"

namespace lcsn {
namespace {

CGaussian compile_gaussian(const Gaussian& g, double alpha) {
    CGaussian c;
    const double cr = std::cos(g.rotation), sr = std::sin(g.rotation);
    const double a = 1.0 / (g.sigma.x * g.sigma.x), b = 1.0 / (g.sigma.y * g.sigma.y);
    c.amp = static_cast<float>(g.amplitude / (1.0 - alpha));
    c.center = glm::vec2(static_cast<float>(g.center.x), static_cast<float>(g.center.y));
    c.pxx = static_cast<float>(a * cr * cr + b * sr * sr);
    c.pxy = static_cast<float>((a - b) * cr * sr);
    c.pyy = static_cast<float>(a * sr * sr + b * cr * cr);
    c.w00 = static_cast<float>(cr / g.sigma.x);
    c.w01 = static_cast<float>(sr / g.sigma.x);
    c.w10 = static_cast<float>(-sr / g.sigma.y);
    c.w11 = static_cast<float>(cr / g.sigma.y);
    return c;
}

CDensity compile_density(const DensitySource& src) {
    CDensity d;
    if (const auto* c = std::get_if<DensityConstant>(&src)) {
        d.type = CDensity::Constant;
        d.value = static_cast<float>(c->value);
    } else if (const auto* p = std::get_if<DensityProfile>(&src)) {
        d.type = CDensity::Profile;
        d.period = p->period;
        d.base = static_cast<float>(p->base);
        for (const ProfileShape& s : p->shapes) {
            CShape cs;
            cs.kind = static_cast<int>(s.kind);
            cs.center = glm::vec2(static_cast<float>(s.center.x), static_cast<float>(s.center.y));
            cs.inv_size = glm::vec2(static_cast<float>(1.0 / s.size.x), static_cast<float>(1.0 / s.size.y));
            cs.cos_r = static_cast<float>(std::cos(s.rotation));
            cs.sin_r = static_cast<float>(std::sin(s.rotation));
            cs.amplitude = static_cast<float>(s.amplitude);
            cs.edge0 = static_cast<float>(1.0 - s.softness);
            d.shapes.push_back(cs);
        }
    } else if (const auto* im = std::get_if<DensityImage>(&src)) {
        d.type = CDensity::Image;
        d.period = im->period;
        d.size = im->size;
        d.texels.assign(im->values.begin(), im->values.end());
    } else if (const auto* l = std::get_if<DensityLayer>(&src)) {
        d.type = CDensity::Layer;
        d.layer = l->layer;
    }
    return d;
}

CParam compile_param(const ImpulseParam& p) {
    CParam c;
    c.min = static_cast<float>(p.min);
    c.range = static_cast<float>(p.max - p.min);
    c.layer = p.source == ParamSource::Layer ? p.layer : -1;
    return c;
}

glm::ivec2 layer_period(glm::ivec2 tile, int cell_size) {
    return glm::ivec2(tile.x > 0 ? tile.x / cell_size : 0, tile.y > 0 ? tile.y / cell_size : 0);
}

CSpot compile_spot(const SpotLayer& l, uint32_t seed, glm::ivec2 tile) {
    CSpot c;
    c.seed = seed;
    c.cell_size = l.cell_size;
    for (int i = 0; i < 4; ++i) c.lattice[i] = l.lattice[static_cast<size_t>(i)];
    c.affine = !(l.lattice[0] == 1 && l.lattice[1] == 0 && l.lattice[2] == 0 && l.lattice[3] == 1);
    c.period = layer_period(tile, l.cell_size);
    if (l.role == LayerRole::Density && l.bake.enabled()) {
        c.bake_period = l.bake.period;
        c.bake_texels = l.bake.texels_per_cell;
    }
    const double eps = l.cutoff;
    const double m_max = 2.0 * std::log(1.0 / eps);
    const double alpha = eps * (1.0 + 0.5 * m_max);
    c.m_max = static_cast<float>(m_max);
    c.alpha = static_cast<float>(alpha);
    c.beta = static_cast<float>(0.5 * eps);
    c.distribution = static_cast<int>(l.distribution.type);
    c.subdivisions = l.distribution.subdivisions;
    c.jitter = static_cast<float>(l.distribution.jitter);
    c.weights = static_cast<int>(l.weights);
    c.density = compile_density(l.density);
    if (l.distribution.type == DistributionType::Poisson) {
        // The count of the impulse window: mean x its area (exactly the mean for the whole cell).
        impulse_window(c.density, c.window_lo, c.window_span);
        const double area = static_cast<double>(c.window_span.x) * static_cast<double>(c.window_span.y);
        poisson_table(l.distribution.mean * area, c.poisson_lo, c.poisson_table);
    }
    c.select_mode = static_cast<int>(l.kernel_select.mode);
    c.grid = l.kernel_select.grid;
    c.select_density = compile_density(l.kernel_select.density);
    c.rotation = compile_param(l.rotation);
    c.scale = compile_param(l.scale);
    float max_support = 0.f;
    double max_center = 0.0, max_sigma = 0.0;
    for (const Kernel& k : l.kernels) {
        CKernel ck;
        ck.first = static_cast<int>(c.gaussians.size());
        ck.count = static_cast<int>(k.gaussians.size());
        for (const Gaussian& g : k.gaussians) {
            c.gaussians.push_back(compile_gaussian(g, alpha));
            max_center = std::max(max_center, std::hypot(g.center.x, g.center.y));
            max_sigma = std::max(max_sigma, std::max(g.sigma.x, g.sigma.y));
        }
        ck.support = static_cast<float>(kernel_support(k, cut_radius(eps)));
        max_support = std::max(max_support, ck.support);
        c.kernels.push_back(ck);
    }
    const double smax = std::max(std::fabs(l.scale.min), std::fabs(l.scale.max));
    c.support = max_support * static_cast<float>(smax);
    c.support_center = static_cast<float>(max_center * smax);
    c.support_sigma = static_cast<float>(max_sigma * smax);
    return c;
}

CLrp compile_lrp(const LrpLayer& l, uint32_t seed, glm::ivec2 tile) {
    CLrp c;
    c.seed = seed;
    for (const LrpStratum& s : l.strata) {
        CLrpStratum cs;
        cs.cell_size = s.cell_size;
        cs.period = layer_period(tile, s.cell_size);
        cs.cosines = s.cosines;
        double min_f2 = -1.0;
        for (const LrpFrequency& f : s.frequencies) {
            cs.freqs.emplace_back(static_cast<float>(f.f.x), static_cast<float>(f.f.y), static_cast<float>(f.amplitude));
            const double f2 = f.f.x * f.f.x + f.f.y * f.f.y;
            if (f.amplitude > 0.0 && (min_f2 < 0.0 || f2 < min_f2)) min_f2 = f2;
        }
        cs.min_freq2 = static_cast<float>(std::max(min_f2, 0.0));
        c.strata.push_back(std::move(cs));
    }
    return c;
}

// The baked density mode (docs/model.md section 5). Each density-role spot layer with a bake is
// evaluated, tiled with its bake period P (its own cells), at the centres ((i + 0.5) / R, (j + 0.5) / R)
// cells of a (P R) x (P R) grid, by the reference itself (eval_density_layer: normalised, mapped by
// density_map, clamped). Every density or kernel-choice source that reads the layer becomes an image
// density over that grid, whose period is P x cell_size / the reader's cell_size reader cells (whole,
// validated): its texel centres are the same points, and its periodic bilinear read is the one every
// backend already has. Runs after the moments, which keep the exact source's view; the seed offset
// (apply_seed_offset, LCSN_SEED_OFFSET) leaves the grid as it is, like any other packed data.
void bake_density_layers(CompiledTexture& c) {
    for (size_t i = 0; i < c.layers.size(); ++i) {
        auto* sp = std::get_if<CSpot>(&c.layers[i].body);
        if (!sp || c.layers[i].role != LayerRole::Density || sp->bake_period.x <= 0) continue;
        const int r = sp->bake_texels;
        const glm::ivec2 size = sp->bake_period * r;
        const glm::ivec2 saved = sp->period;
        sp->period = sp->bake_period;  // the layer tiled with the bake period
        std::vector<float> texels(static_cast<size_t>(size.x) * static_cast<size_t>(size.y));
        for (int y = 0; y < size.y; ++y)
            for (int x = 0; x < size.x; ++x) {
                const glm::ivec2 cell(x / r, y / r);
                const glm::vec2 local((static_cast<float>(x % r) + 0.5f) / static_cast<float>(r),
                                      (static_cast<float>(y % r) + 0.5f) / static_cast<float>(r));
                Point p;  // the texel centre in texture units: (cell + local) x cell_size
                const float k = static_cast<float>(sp->cell_size);
                for (int a = 0; a < 2; ++a) {
                    const float lk = local[a] * k;
                    const float whole = std::floor(lk);
                    p.cell[a] = cell[a] * sp->cell_size + static_cast<int>(whole);
                    p.offset[a] = lk - whole;
                }
                texels[static_cast<size_t>(y) * static_cast<size_t>(size.x) + static_cast<size_t>(x)] =
                    eval_density_layer(c, static_cast<int>(i), p);
            }
        sp->period = saved;
        const int layer_cells = sp->cell_size;
        for (CLayer& reader : c.layers) {
            auto* rs = std::get_if<CSpot>(&reader.body);
            if (!rs) continue;
            for (CDensity* d : {&rs->density, &rs->select_density}) {
                if (d->type != CDensity::Layer || d->layer != static_cast<int>(i)) continue;
                d->type = CDensity::Image;
                d->baked = true;
                d->period = sp->bake_period * layer_cells / rs->cell_size;
                d->size = size;
                d->texels = texels;
            }
        }
    }
}

// Half-extents (cells) of the box around a profile shape's centre that holds its support t < 1. The
// shape is read at the periodic image of the point nearest its centre, so the offset never exceeds
// half the period (+ m): that bounds a stripe, which is otherwise unbounded along its direction.
glm::dvec2 shape_half_extent(const CShape& sh, glm::dvec2 half_period) {
    const double sx = 1.0 / static_cast<double>(sh.inv_size.x), sy = 1.0 / static_cast<double>(sh.inv_size.y);
    const double c = std::fabs(static_cast<double>(sh.cos_r)), s = std::fabs(static_cast<double>(sh.sin_r));
    const double inf = std::numeric_limits<double>::infinity();
    switch (static_cast<ShapeKind>(sh.kind)) {
        case ShapeKind::Ellipse: return {std::hypot(sx * c, sy * s), std::hypot(sx * s, sy * c)};
        case ShapeKind::Box: return {sx * c + sy * s, sx * s + sy * c};
        case ShapeKind::Stripe:  // |c dy - s dx| < sx (signs aside) with |dx|, |dy| <= half the period
            return {s > 0.0 ? (sx + c * half_period.y) / s : inf, c > 0.0 ? (sx + s * half_period.x) / c : inf};
    }
    return {inf, inf};
}

}  // namespace

void impulse_window(const CDensity& d, glm::vec2& lo_out, glm::vec2& span_out) {
    lo_out = glm::vec2(0.f);
    span_out = glm::vec2(1.f);
    // d > 0 only inside a shape of positive amplitude when the base is <= 0 (the sum is clamped).
    if (d.type != CDensity::Profile || !(d.base <= 0.f)) return;
    // Float rounding of the profile's own arithmetic: the offset from a centre is formed from values
    // up to the period's size, so the margin grows with it.
    const double pmax = std::max(d.period.x, d.period.y);
    double lo[2] = {1.0, 1.0}, hi[2] = {0.0, 0.0};
    bool any = false;
    for (const CShape& sh : d.shapes) {
        if (!(sh.amplitude > 0.f)) continue;
        any = true;
        const double m = static_cast<double>(kSupportMargin) +
                         1e-6 * (pmax + std::fabs(static_cast<double>(sh.center.x)) + std::fabs(static_cast<double>(sh.center.y)));
        const glm::dvec2 e = shape_half_extent(sh, glm::dvec2(0.5 * d.period.x + m, 0.5 * d.period.y + m));
        const double centre[2] = {sh.center.x, sh.center.y};
        for (int a = 0; a < 2; ++a) {
            const double from = centre[a] - e[a] - m, to = centre[a] + e[a] + m;
            // Every cell sees the interval's image modulo 1 (periods are whole cells); an interval
            // as wide as a cell, or one that crosses a cell edge, covers the whole axis.
            const double f = from - std::floor(from), t = f + (to - from);
            if (!(to - from < 1.0) || t > 1.0) {
                lo[a] = 0.0;
                hi[a] = 1.0;
            } else {
                lo[a] = std::min(lo[a], f);
                hi[a] = std::max(hi[a], t);
            }
        }
    }
    if (!any) return;  // d = 0 everywhere: nothing is kept whatever is drawn
    for (int a = 0; a < 2; ++a) {
        // Rounded outwards to float: the float box holds the double one.
        float l = static_cast<float>(std::max(lo[a], 0.0));
        if (static_cast<double>(l) > lo[a]) l = std::nextafter(l, 0.f);
        float w = static_cast<float>(std::min(hi[a], 1.0) - static_cast<double>(l));
        if (static_cast<double>(l) + static_cast<double>(w) < std::min(hi[a], 1.0)) w = std::nextafter(w, 2.f);
        if (l <= 0.f && w >= 1.f) continue;  // the whole axis
        lo_out[a] = l;  // >= 0: rounded down from max(lo, 0) towards 0
        span_out[a] = std::min(w, 1.f - l);
    }
}

void poisson_table(double mean, int& lo, std::vector<uint32_t>& table) {
    // table[k] = round(CDF(lo + k) * 2^32), from the pmf in double. Counts whose cumulative
    // probability rounds to 0 (below lo) or to 1 (past the last entry) are folded into the ends.
    constexpr double kTwo32 = 4294967296.0;
    table.clear();
    lo = -1;
    double cdf = 0.0;
    for (int n = 0; n < 100000; ++n) {
        cdf += std::exp(n * std::log(mean) - mean - std::lgamma(n + 1.0));
        const double t = std::floor(std::min(cdf, 1.0) * kTwo32 + 0.5);  // nearest 2^-32 step
        if (lo < 0) {
            if (t < 1.0) continue;
            lo = n;
        }
        if (t >= kTwo32) break;
        table.push_back(static_cast<uint32_t>(t));
        if (static_cast<int>(table.size()) > limits::kMaxPoissonTable)
            throw std::invalid_argument("Poisson mean " + std::to_string(mean) + " needs a table over " +
                                        std::to_string(limits::kMaxPoissonTable) + " entries");
    }
}

CompiledTexture compile(const Texture& t) {
    CompiledTexture c;
    c.source = t;
    c.output = t.output;
    c.tile_period = t.tile_period;
    double sum_w2 = 0.0;
    for (size_t i = 0; i < t.layers.size(); ++i) {
        CLayer cl;
        if (const auto* sp = std::get_if<SpotLayer>(&t.layers[i])) {
            cl.role = sp->role;
            cl.weight = sp->weight;
            cl.density_map = sp->density_map;
            cl.body = compile_spot(*sp, layer_seed(t.seed, static_cast<uint32_t>(i), sp->seed), t.tile_period);
        } else {
            const LrpLayer& lr = std::get<LrpLayer>(t.layers[i]);
            cl.role = lr.role;
            cl.weight = lr.weight;
            cl.density_map = lr.density_map;
            cl.body = compile_lrp(lr, layer_seed(t.seed, static_cast<uint32_t>(i), lr.seed), t.tile_period);
        }
        if (cl.role == LayerRole::Output && cl.weight > 0.0) {
            c.output_layers.push_back(static_cast<int>(i));
            sum_w2 += cl.weight * cl.weight;
        }
        c.layers.push_back(std::move(cl));
    }
    if (sum_w2 <= 0.0) throw std::invalid_argument("texture has no output layer with a weight > 0");
    c.output_norm = 1.0 / std::sqrt(sum_w2);
    compute_moments(c);
    bake_density_layers(c);
    return c;
}

void apply_seed_offset(CompiledTexture& tex, int32_t offset) {
    for (CLayer& l : tex.layers) {
        if (auto* sp = std::get_if<CSpot>(&l.body)) sp->seed = reseed(sp->seed, offset);
        else std::get<CLrp>(l.body).seed = reseed(std::get<CLrp>(l.body).seed, offset);
    }
}

}  // namespace lcsn
