// Values and gradients of every example asset and every targeted test texture, GPU against the CPU
// reference evaluator, for each dialect and data path, at the origin and 10^4 and 10^6 texture units
// (cells of the integer-cell API) away.
//
// Tolerances (stated per quantity, all at most 1e-4 of the output range):
//   value            |gpu - cpu| <= 1e-4 * (6 * output.amplitude), the +-3 sigma span the output maps to
//   gradient         |gpu - cpu| <= 1e-4 * (max - min of the reference gradient over the case)
//   layer raw value  |gpu - cpu| <= 1e-4 * (max - min of the reference raw value over the case), same for its gradient
//   density layer    |gpu - cpu| <= 1e-4 (d lies in [0, 1])
// The errors are float rounding of exp / cos / sin / division in the driver; they are printed.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "harness.hpp"
#include "textures.hpp"

using namespace lcsn;
using namespace lcsn::gputest;

namespace {

struct Location {
    const char* name;
    glm::dvec2 base;
};
const Location kLocations[] = {{"origin", {0.0, 0.0}}, {"1e4", {10000.0, -10000.0}}, {"1e6", {-1000000.0, 1000000.0}}};
constexpr int kPoints = kWidth * 8;  // a 64 x 8 framebuffer per case (512 points)

// GLSL 4.50 and GLSL ES 3.00 run every location through every data path; GLSL 3.30 (the same text
// as 4.50 under another #version), HLSL and Godot run the farthest location through every data path
// (keeping the suite within ~2 minutes on 2 llvmpipe cores), and every location for the affine-lattice
// textures.
// The affine-lattice textures (issue 11) run every location in every dialect.
bool full_matrix(const DialectSpec& d) { return d.key == "glsl450" || d.key == "es300"; }
bool every_location(const DialectSpec& d, const TestTexture& t) {
    return full_matrix(d) || t.name.rfind("affine-lattice", 0) == 0;
}

const std::vector<TestTexture>& textures() {
    static const std::vector<TestTexture> t = all_textures();
    return t;
}

double range_of(const std::vector<double>& v) {
    double lo = 1e300, hi = -1e300;
    for (double x : v) {
        lo = std::min(lo, x);
        hi = std::max(hi, x);
    }
    return v.empty() ? 0.0 : hi - lo;
}

std::string fmt(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.2e", v);
    return b;
}

struct Reference {
    std::vector<Point> points;
    std::vector<Sample> samples;
    double value_tol = 0, grad_tol = 0, grad_range = 0;
};

Reference reference(const TestTexture& t, const Location& loc) {
    Reference r;
    r.points = grid_points(loc.base, t.step, kPoints);
    std::vector<double> g;
    for (const Point& p : r.points) {
        r.samples.push_back(evaluate(t.compiled, p));
        g.push_back(r.samples.back().gradient.x);
        g.push_back(r.samples.back().gradient.y);
    }
    r.value_tol = 1e-4 * 6.0 * t.compiled.output.amplitude;
    r.grad_range = range_of(g);
    r.grad_tol = 1e-4 * std::max(r.grad_range, 1e-6);
    return r;
}

class GpuParity : public ::testing::TestWithParam<std::string> {};

// lcsn_eval through every data path of the dialect.
TEST_P(GpuParity, EvalAllTexturesAllPaths) {
    const DialectSpec& d = dialect(GetParam());
    const auto t0 = std::chrono::steady_clock::now();
    double worst_value = 0, worst_grad = 0;  // relative to the tolerances
    int cases = 0;
    for (const TestTexture& t : textures()) {
        const GpuData data = pack_gpu_data(t.compiled);
        for (const Location& loc : kLocations) {
            if (!every_location(d, t) && std::string(loc.name) != "1e6") continue;
            const Reference ref = reference(t, loc);
            for (gl::DataPath path : d.paths) {
                const std::vector<float> out = run_points(d, path, data, kEval, 0, ref.points);
                ErrorStat ev, eg;
                for (size_t i = 0; i < ref.points.size(); ++i) {
                    ev.add(std::fabs(out[i * 4] - ref.samples[i].value), i, 0);
                    eg.add(std::fabs(out[i * 4 + 1] - ref.samples[i].gradient.x), i, 1);
                    eg.add(std::fabs(out[i * 4 + 2] - ref.samples[i].gradient.y), i, 2);
                }
                ++cases;
                worst_value = std::max(worst_value, ev.max_abs / ref.value_tol);
                worst_grad = std::max(worst_grad, eg.max_abs / ref.grad_tol);
                report(d.key + " " + gl::to_string(path) + " " + t.name + " @" + loc.name + ": value err " + fmt(ev.max_abs) +
                       " (tol " + fmt(ref.value_tol) + "), gradient err " + fmt(eg.max_abs) + " (tol " + fmt(ref.grad_tol) + ")");
                const Point& pv = ref.points[ev.index];
                EXPECT_LE(ev.max_abs, ref.value_tol)
                    << d.name << " / " << gl::to_string(path) << " / " << t.name << " @ " << loc.name << ": value at cell ("
                    << pv.cell.x << ", " << pv.cell.y << ") + (" << pv.offset.x << ", " << pv.offset.y << "): gpu "
                    << out[ev.index * 4] << ", cpu " << ref.samples[ev.index].value;
                const Point& pg = ref.points[eg.index];
                EXPECT_LE(eg.max_abs, ref.grad_tol)
                    << d.name << " / " << gl::to_string(path) << " / " << t.name << " @ " << loc.name << ": gradient["
                    << eg.component - 1 << "] at cell (" << pg.cell.x << ", " << pg.cell.y << ") + (" << pg.offset.x << ", "
                    << pg.offset.y << "): gpu " << out[eg.index * 4 + eg.component] << ", cpu "
                    << (eg.component == 1 ? ref.samples[eg.index].gradient.x : ref.samples[eg.index].gradient.y);
            }
        }
    }
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    report(d.key + ": " + std::to_string(cases) + " cases x " + std::to_string(kPoints) + " points, worst value error " +
           fmt(worst_value) + " x tol, worst gradient error " + fmt(worst_grad) + " x tol, " + fmt(secs) + " s");
    report(d.key + ": renderer " + context(d.api).info().summary());
    print_report("lcsn_eval parity, " + d.name);
}

// Every layer's raw value and every density layer's field, and the entry points lcsn_normal,
// lcsn_supported and lcsn_layer_count, through the texture path.
class GpuLayers : public ::testing::TestWithParam<std::string> {};

TEST_P(GpuLayers, LayersDensityFieldsAndEntryPoints) {
    const DialectSpec& d = dialect(GetParam());
    const gl::DataPath path = gl::DataPath::Texture;
    for (const TestTexture& t : textures()) {
        const GpuData data = pack_gpu_data(t.compiled);
        const int nl = static_cast<int>(t.compiled.layers.size());
        for (const Location& loc : {kLocations[0], kLocations[2]}) {
            const std::vector<Point> pts = grid_points(loc.base, t.step, kWidth * 4);
            for (int li = 0; li < nl; ++li) {
                std::vector<Sample> ref;
                std::vector<double> vals, grads;
                for (const Point& p : pts) {
                    ref.push_back(eval_layer_raw(t.compiled, li, p));
                    vals.push_back(ref.back().value);
                    grads.push_back(ref.back().gradient.x);
                    grads.push_back(ref.back().gradient.y);
                }
                const double vt = 1e-4 * std::max(range_of(vals), 1e-6), gt = 1e-4 * std::max(range_of(grads), 1e-6);
                const std::vector<float> out = run_points(d, path, data, kLayerRaw, li, pts);
                ErrorStat ev, eg;
                for (size_t i = 0; i < pts.size(); ++i) {
                    ev.add(std::fabs(out[i * 4] - ref[i].value), i, 0);
                    eg.add(std::fabs(out[i * 4 + 1] - ref[i].gradient.x), i, 1);
                    eg.add(std::fabs(out[i * 4 + 2] - ref[i].gradient.y), i, 2);
                }
                EXPECT_LE(ev.max_abs, vt) << d.name << " " << t.name << " layer " << li << " raw value @" << loc.name;
                EXPECT_LE(eg.max_abs, gt) << d.name << " " << t.name << " layer " << li << " raw gradient @" << loc.name;
                report(d.key + " " + t.name + " layer " + std::to_string(li) + " raw @" + loc.name + ": value err " +
                       fmt(ev.max_abs) + " (tol " + fmt(vt) + "), gradient err " + fmt(eg.max_abs) + " (tol " + fmt(gt) + ")");
                if (t.compiled.layers[static_cast<size_t>(li)].role == LayerRole::Density) {
                    const std::vector<float> dv = run_points(d, path, data, kDensityLayer, li, pts);
                    ErrorStat ed;
                    for (size_t i = 0; i < pts.size(); ++i)
                        ed.add(std::fabs(dv[i * 4] - eval_density_layer(t.compiled, li, pts[i])), i, 0);
                    EXPECT_LE(ed.max_abs, 1e-4) << d.name << " " << t.name << " density layer " << li << " @" << loc.name;
                    report(d.key + " " + t.name + " density layer " + std::to_string(li) + " @" + loc.name + ": err " +
                           fmt(ed.max_abs) + " (tol 1.00e-04)");
                }
            }
        }
        // lcsn_supported, lcsn_layer_count.
        const std::vector<Point> one(1);
        const std::vector<float> info = run_points(d, path, data, kInfo, 0, one);
        EXPECT_EQ(info[0], 1.f) << d.name << " " << t.name << ": lcsn_supported()";
        EXPECT_EQ(info[1], static_cast<float>(nl)) << d.name << " " << t.name << ": lcsn_layer_count()";
    }
    // lcsn_normal, on two textures (lcsn_eval_uv, a two-line wrapper, is checked bit-exact in ShaderOnCpu).
    int normal_cases = 0;
    for (const TestTexture& t : textures()) {
        if (t.name != "fig6-fabric-weave" && t.name != "rotation-scale-random") continue;
        ++normal_cases;
        const GpuData data = pack_gpu_data(t.compiled);
        const std::vector<Point> pts = grid_points({3.0, -5.0}, t.step, kWidth * 8);
        const std::vector<float> nrm = run_points(d, path, data, kNormal, 0, pts);
        ErrorStat en;
        for (size_t i = 0; i < pts.size(); ++i) {
            const Sample e = evaluate(t.compiled, pts[i]);
            const float nx = -0.05f * e.gradient.x, ny = -0.05f * e.gradient.y;
            const float inv = 1.f / std::sqrt(nx * nx + ny * ny + 1.f);
            en.add(std::fabs(nrm[i * 4] - nx * inv), i, 0);
            en.add(std::fabs(nrm[i * 4 + 1] - ny * inv), i, 1);
            en.add(std::fabs(nrm[i * 4 + 2] - inv), i, 2);
        }
        EXPECT_LE(en.max_abs, 2e-4) << d.name << " " << t.name << ": lcsn_normal (components in [-1, 1])";
        report(d.key + " " + t.name + ": lcsn_normal err " + fmt(en.max_abs) + " (tol 2.00e-04: 1e-4 of the [-1, 1] range)");
    }
    EXPECT_EQ(normal_cases, 2) << "lcsn_normal: fig6-fabric-weave or rotation-scale-random is missing from the catalogue";
    print_report("layers, density fields, entry points, " + d.name);
}

// Tileable mode on the GPU: value(p) == value(p + k * period) bit for bit, far from the origin too.
TEST_P(GpuParity, TileableRepeatsExactly) {
    const DialectSpec& d = dialect(GetParam());
    int tiled = 0;
    for (const TestTexture& t : textures()) {
        if (t.compiled.tile_period == glm::ivec2(0)) continue;
        ++tiled;
        const GpuData data = pack_gpu_data(t.compiled);
        const glm::ivec2 T = t.compiled.tile_period;
        const std::vector<Point> a = grid_points({0.0, 0.0}, t.step, kWidth * 16);
        for (glm::dvec2 shift : {glm::dvec2(T.x, 0), glm::dvec2(0, T.y), glm::dvec2(T.x * 41667.0, -T.y * 62500.0)}) {
            std::vector<Point> b = a;
            for (Point& p : b) {
                p.cell.x = static_cast<int32_t>(static_cast<uint32_t>(p.cell.x) + static_cast<uint32_t>(static_cast<int64_t>(shift.x)));
                p.cell.y = static_cast<int32_t>(static_cast<uint32_t>(p.cell.y) + static_cast<uint32_t>(static_cast<int64_t>(shift.y)));
            }
            const std::vector<float> va = run_points(d, gl::DataPath::Texture, data, kEval, 0, a);
            const std::vector<float> vb = run_points(d, gl::DataPath::Texture, data, kEval, 0, b);
            int differ = 0;
            for (size_t i = 0; i < va.size(); ++i) differ += va[i] != vb[i];
            EXPECT_EQ(differ, 0) << d.name << " " << t.name << ": shift by (" << shift.x << ", " << shift.y << ") changed "
                                 << differ << " outputs";
        }
        report(d.key + " " + t.name + ": value and gradient repeat bit for bit under shifts by the tile period (up to 10^6 units)");
    }
    EXPECT_EQ(tiled, 2) << "tileable textures in the catalogue: expected fig6-fabric-weave and tileable";
    print_report("tileable, " + d.name);
}

// LCSN_KERNEL_BRANCHLESS (docs/shaderlib.md): 1 (the default, what every parity test above runs) zeroes
// each Gaussian term's amplitude past the cut instead of branching around it. Both settings must give
// the same values and gradients, plain and filtered (a footprint of a quarter cell), on every texture,
// equal as floats (+0 == -0). Exact, not within a tolerance: past the cut the terms are tiny anyway
// (m is clamped to the cut, where the tapered profile is ~0), so a tolerance of even a few ulps would
// not see a missing zeroing. llvmpipe gives exact equality; a driver contracting multiply-adds into
// fmas differently in the two code shapes could differ in the last bit, and this test would say so.
TEST_P(GpuParity, KernelBranchlessGivesTheSameValues) {
    const DialectSpec& d = dialect(GetParam());
    std::unique_ptr<gl::Program> prog[2][2];  // [branchless][filtered]
    for (int b = 0; b < 2; ++b)
        for (int f = 0; f < 2; ++f) {
            gl::Defines defs = gl::data_defines(gl::DataPath::Texture, kDataSize);
            defs.emplace_back("LCSN_TEST_DEBUG", f ? "2" : "0");
            defs.emplace_back("LCSN_KERNEL_BRANCHLESS", b ? "1" : "0");
            prog[b][f] = build_test_program(d, defs, false);
        }
    int cases = 0, exact = 0;
    for (const TestTexture& t : textures()) {
        const GpuData data = pack_gpu_data(t.compiled);
        const std::vector<Point> pts = grid_points({0.0, 0.0}, t.step, kPoints);
        const Derivatives dv{{0.25f * 0.5f, 0.0f}, {0.0f, 0.25f * 0.5f}};  // sigma_f 0.5 px: a quarter cell
        for (int f = 0; f < 2; ++f) {
            const int mode = f ? kEvalFiltered : kEval;
            const std::vector<float> a = run_program(*prog[0][f], &data, gl::DataPath::Texture, mode, 0, pts, dv);
            const std::vector<float> b = run_program(*prog[1][f], &data, gl::DataPath::Texture, mode, 0, pts, dv);
            ASSERT_EQ(a.size(), b.size());
            double scale = 0.0, worst = 0.0;
            for (float v : a) scale = std::max(scale, double(std::fabs(v)));
            size_t where = 0;
            for (size_t i = 0; i < a.size(); ++i) {
                const double e = std::fabs(double(a[i]) - double(b[i]));
                if (e > worst || std::isnan(e)) worst = std::isnan(e) ? 1e30 : e, where = i;
            }
            ++cases;
            exact += worst == 0.0;
            report(d.key + " " + t.name + (f ? " filtered" : " plain") + ": branch vs branchless max diff " + fmt(worst) +
                   " (largest magnitude " + fmt(scale) + ")");
            EXPECT_EQ(worst, 0.0) << d.name << " / " << t.name << (f ? " (filtered)" : "") << ": output " << where
                                  << " is " << a[where] << " with the branch, " << b[where] << " without";
        }
    }
    report(d.key + ": " + std::to_string(exact) + " of " + std::to_string(cases) + " cases bit for bit equal");
    print_report("LCSN_KERNEL_BRANCHLESS 0 against 1, " + d.name);
}

std::string name_of(const ::testing::TestParamInfo<std::string>& i) { return i.param; }

INSTANTIATE_TEST_SUITE_P(Dialects, GpuParity, ::testing::Values("glsl330", "glsl450", "es300", "hlsl", "godot"), name_of);
INSTANTIATE_TEST_SUITE_P(Dialects, GpuLayers, ::testing::Values("glsl450", "es300", "hlsl"), name_of);

}  // namespace
