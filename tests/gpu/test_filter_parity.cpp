// lcsn_eval_filtered (docs/model.md section 12) in every dialect against the CPU reference
// evaluate_filtered, through the generic library and the specialised shaders (lcsn pack --format ...).
//
// Footprints: the pixel spans F reference cells (the coarsest lattice of the texture's output layers),
// F = 0.1, 1, 4 and 20: isotropic (dpdx = (F k, 0), dpdy = (0, F k)) and strongly anisotropic (16:1,
// rotated by 30 degrees: dpdx = F k (cos 30, sin 30), dpdy = F k / 16 (-sin 30, cos 30)).
// Locations: 0, 10^4 and 10^6 texture units (cells of the integer-cell API): GLSL 4.50 at all three,
// the other dialects at 10^6.
//
// Tolerances: the parity tolerances of test_parity.cpp, the gradient's scale taken from the
// unfiltered gradient at the same points when that is larger:
//   value     |gpu - cpu| <= 1e-4 * (6 * output.amplitude)
//   gradient  |gpu - cpu| <= 1e-4 * max(range of the filtered reference gradient over the case,
//                                       range of the unfiltered gradient over the same points)
// (the filtered gradient sums terms of the unfiltered one's size that cancel: its float rounding
// scales with them, not with the result, e.g. 3e-8 on a lattice whose filtered gradient spans 6e-9).
// The shader convolves each Gaussian in the frame of its packed precision matrix P (docs/model.md
// 12.2, "What the shaders evaluate"), the reference in its whitened frame (W = diag(1/s) R^T); both
// give the same m' and det(I + K) in exact arithmetic, so what differs is float rounding, as for the
// driver's exp / cos / sin.
//
// Mesa llvmpipe ends every loop of an invocation once 65535 loop iterations have run in all
// (LP_MAX_TGSI_LOOP_ITERATIONS; LlvmpipeLimits.LoopIterationLimitOf65535PerInvocation), and the
// filtered loop of textures whose impulses read density layers runs more (each impulse in the widened
// support evaluates the density layers, loops of their own). Each case's iterations are counted on the
// CPU rendition of the library (lcsn_shader.hpp, lcsn_loop_iterations; the most over its points). On
// llvmpipe a case is held to the tolerance when even 8 SIMD lanes (256 bits) of its most iterations
// stay under the limit; a case whose points each need more than the limit must be wrong there (so a
// driver that lifts the limit is noticed); the cases between depend on how the lanes' loops overlap
// and are counted, not run. On llvmpipe (CI time) these textures run in GLSL 4.50 at 10^6 only.
// Any other driver: every case of every texture to the tolerance.
// The generic programs compile the texture's unused features out (as GpuRenderer does).
//
// Non-finite derivatives: the documented fallback, the unfiltered value (lcsn_eval's, against the
// CPU evaluate at the same tolerance), and never NaN.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>

#include "harness.hpp"
#include "lcsn/specialize.hpp"
#include "lcsn_shader.hpp"  // the CPU rendition of the library: its loop iterations
#include "textures.hpp"

using namespace lcsn;
using namespace lcsn::gputest;

namespace {

struct Location {
    const char* name;
    glm::dvec2 base;
};
const Location kLocations[] = {{"origin", {0.0, 0.0}}, {"1e4", {10000.0, -10000.0}}, {"1e6", {-1000000.0, 1000000.0}}};
constexpr int kPoints = kWidth;  // 64 points per case (llvmpipe: the full matrix is ~500 cases per dialect)

struct Footprint {
    std::string name;
    double cells;       // the pixel's extent along its major axis, reference cells
    bool anisotropic;
};
const std::vector<Footprint>& footprints() {
    static const std::vector<Footprint> f = {{"iso 0.1", 0.1, false}, {"iso 1", 1.0, false},   {"iso 4", 4.0, false},
                                             {"iso 20", 20.0, false}, {"aniso16 1", 1.0, true}, {"aniso16 4", 4.0, true},
                                             {"aniso16 20", 20.0, true}};
    return f;
}

// The coarsest lattice of the output layers (texture units per cell).
double reference_cell(const CompiledTexture& tex) {
    int k = 1;
    for (int i : tex.output_layers) {
        const CLayer& l = tex.layers[static_cast<size_t>(i)];
        if (const auto* sp = std::get_if<CSpot>(&l.body))
            k = std::max(k, sp->cell_size);
        else
            for (const CLrpStratum& st : std::get<CLrp>(l.body).strata) k = std::max(k, st.cell_size);
    }
    return k;
}

Derivatives derivatives(const Footprint& f, double k) {
    const float a = static_cast<float>(f.cells * k);
    Derivatives d;
    if (!f.anisotropic) {
        d.dpdx = {a, 0.f};
        d.dpdy = {0.f, a};
    } else {
        const float c = std::cos(0.5235987755982988f), s = std::sin(0.5235987755982988f);
        d.dpdx = {a * c, a * s};
        d.dpdy = {-a / 16.f * s, a / 16.f * c};
    }
    return d;
}

std::string fmt(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.2e", v);
    return b;
}

// Compares GPU output with reference samples at the parity tolerances; returns (value, gradient) error / tol.
// `unfiltered`: the gradient range of the unfiltered evaluation at the same points (0: not used).
std::pair<double, double> check(const std::vector<float>& out, const std::vector<Sample>& ref, const TestTexture& t,
                                const std::string& what, double unfiltered = 0.0) {
    const double vtol = 1e-4 * 6.0 * t.compiled.output.amplitude,
                 gtol = 1e-4 * std::max({gradient_range(ref), unfiltered, 1e-6});
    ErrorStat ev, eg;
    int nans = 0;
    for (size_t i = 0; i < ref.size(); ++i) {
        nans += std::isnan(out[i * 4]) || std::isnan(out[i * 4 + 1]) || std::isnan(out[i * 4 + 2]);
        ev.add(std::fabs(out[i * 4] - ref[i].value), i, 0);
        eg.add(std::fabs(out[i * 4 + 1] - ref[i].gradient.x), i, 1);
        eg.add(std::fabs(out[i * 4 + 2] - ref[i].gradient.y), i, 2);
    }
    EXPECT_EQ(nans, 0) << what;
    EXPECT_LE(ev.max_abs, vtol) << what << ": value at point " << ev.index << ": gpu " << out[ev.index * 4] << ", cpu "
                                << ref[ev.index].value;
    EXPECT_LE(eg.max_abs, gtol) << what << ": gradient[" << eg.component - 1 << "] at point " << eg.index << ": gpu "
                                << out[eg.index * 4 + eg.component] << ", cpu "
                                << (eg.component == 1 ? ref[eg.index].gradient.x : ref[eg.index].gradient.y);
    report(what + ": value err " + fmt(ev.max_abs) + " (tol " + fmt(vtol) + "), gradient err " + fmt(eg.max_abs) + " (tol " +
           fmt(gtol) + ")");
    return {ev.max_abs / vtol, eg.max_abs / gtol};
}

std::vector<Sample> filtered_reference(const TestTexture& t, const std::vector<Point>& pts, const Derivatives& d) {
    std::vector<Sample> r;
    for (const Point& p : pts) r.push_back(evaluate_filtered(t.compiled, p, d.dpdx, d.dpdy));
    return r;
}

bool full_matrix(const std::string& key) { return key == "glsl450"; }

// The filtered test program of a dialect with the texture's unused features compiled out
// (gl::feature_defines, what GpuRenderer and lcsn render --backend gl do by default), cached per
// feature set. With every feature compiled in, Mesa llvmpipe 22.3 mis-executes the filtered spot loop
// of the larger footprints (errors up to 0.4 where the same source as C++, ShaderOnCpu.EvalFiltered*,
// matches the reference; docs/shaderlib.md section 7).
std::vector<float> run_filtered(const DialectSpec& d, const GpuData& data, const std::vector<Point>& pts,
                                const Derivatives& dv) {
    static std::map<std::string, std::unique_ptr<gl::Program>> cache;
    gl::Defines defs = gl::data_defines(gl::DataPath::Texture, kDataSize);
    defs.emplace_back("LCSN_TEST_DEBUG", "2");
    std::string key = d.key;
    for (const auto& f : gl::feature_defines(data)) {
        defs.push_back(f);
        key += ";" + f.first + "=" + f.second;
    }
    auto& prog = cache[key];
    if (!prog) prog = build_test_program(d, defs, false);
    return run_program(*prog, &data, gl::DataPath::Texture, kEvalFiltered, 0, pts, dv);
}

class GpuFilterParity : public ::testing::TestWithParam<std::string> {};

// Every texture of the catalogue (the examples and the targeted textures: every layer type and
// feature), every footprint; GLSL 4.50 at every location, the others at 10^6.
TEST_P(GpuFilterParity, EvalFilteredAllTexturesFootprints) {
    const DialectSpec& d = dialect(GetParam());
    int cases = 0;
    double worst_v = 0, worst_g = 0;
    const std::vector<TestTexture> catalogue = all_textures();
    const bool llvmpipe = context(d.api).info().renderer.find("llvmpipe") != std::string::npos;
    constexpr long long kLimit = 65535, kLanes = 8;
    int over_limit = 0, between = 0, skipped = 0, skipped_locations = 0;
    for (const TestTexture& t : catalogue) {
        const GpuData data = pack_gpu_data(t.compiled);
        const bool density_layers = (data.features & gpu_layout::kFeatureDensityLayers) != 0;
        // On llvmpipe (CI time) the density-layer textures run in GLSL 4.50 at 10^6 only.
        const bool few = llvmpipe && density_layers;
        if (few && d.key != "glsl450") {
            ++skipped;
            continue;
        }
        const double k = reference_cell(t.compiled);
        for (const Location& loc : kLocations) {
            if ((!full_matrix(d.key) || few) && std::string(loc.name) != "1e6") {
                if (full_matrix(d.key)) skipped_locations += static_cast<int>(footprints().size());
                continue;
            }
            const std::vector<Point> pts = grid_points(loc.base, t.step, kPoints);
            const double ur = unfiltered_gradient_range(t.compiled, pts);
            for (const Footprint& f : footprints()) {
                const Derivatives dv = derivatives(f, k);
                const std::string what = d.key + " " + t.name + " @" + loc.name + " " + f.name;
                long long most = 0, least = -1;
                if (few) {
                    lcsn_shader::lcsn_test_data = &data.data;
                    for (const Point& p : pts) {
                        lcsn_shader::lcsn_loop_iterations = 0;
                        lcsn_shader::lcsn_eval_filtered(p.cell, p.offset, dv.dpdx, dv.dpdy);
                        most = std::max(most, lcsn_shader::lcsn_loop_iterations);
                        least = least < 0 ? lcsn_shader::lcsn_loop_iterations : std::min(least, lcsn_shader::lcsn_loop_iterations);
                    }
                    if (most * kLanes > kLimit && least <= kLimit) {   // near the limit: counted, not run
                        report(what + ": " + std::to_string(least) + " to " + std::to_string(most) +
                               " loop iterations per point, near llvmpipe's limit " + std::to_string(kLimit) + " (not run)");
                        ++between;
                        ++cases;
                        continue;
                    }
                }
                const std::vector<Sample> ref = filtered_reference(t, pts, dv);
                const std::vector<float> out = run_filtered(d, data, pts, dv);
                if (few) {
                    if (most * kLanes > kLimit) {
                        double err = 0.0;
                        for (size_t i = 0; i < ref.size(); ++i) err = std::max(err, static_cast<double>(std::fabs(out[i * 4] - ref[i].value)));
                        const double vtol = 1e-4 * 6.0 * t.compiled.output.amplitude;
                        EXPECT_GT(err, vtol) << what << ": every point runs " << least << "+ loop iterations, past llvmpipe's "
                                             << kLimit << ", yet the value is exact: has llvmpipe lifted its loop limit?";
                        ++over_limit;
                        report(what + ": " + std::to_string(least) + " to " + std::to_string(most) +
                               " loop iterations per point (llvmpipe limit " + std::to_string(kLimit) + "), value err " + fmt(err) +
                               " (asserted > tol)");
                        ++cases;
                        continue;
                    }
                }
                const auto [v, g] = check(out, ref, t, what, ur);
                worst_v = std::max(worst_v, v);
                worst_g = std::max(worst_g, g);
                ++cases;
            }
        }
    }
    const int locations = full_matrix(d.key) ? 3 : 1;
    EXPECT_EQ(cases + skipped_locations, static_cast<int>((catalogue.size() - skipped) * footprints().size()) * locations)
        << "every case ran";
    EXPECT_LE(skipped, 3) << "only the density-layer textures are left to GLSL 4.50";
    if (llvmpipe && d.key == "glsl450") {
        // fig8 and density-layers at 4 and 20 cells (measured 2026-12-17: 120 000 to 600 000
        // iterations per point) exceed the limit at every point.
        EXPECT_GE(over_limit, 8) << "the cases past llvmpipe's loop limit";
    }
    EXPECT_GE(catalogue.size(), 20u);
    if (llvmpipe) report(d.key + ": on llvmpipe " + std::to_string(over_limit) + " cases past its loop limit (asserted wrong), " +
                         std::to_string(between) + " near it (not run), " + std::to_string(skipped) +
                         " density-layer textures left to GLSL 4.50");
    report(d.key + ": " + std::to_string(cases) + " cases x " + std::to_string(kPoints) + " points, worst value error " +
           fmt(worst_v) + " x tol, worst gradient error " + fmt(worst_g) + " x tol");
    print_report("lcsn_eval_filtered parity, " + d.name);
}

// The other data paths (array, block) on two textures at one footprint.
TEST_P(GpuFilterParity, EvalFilteredOtherDataPaths) {
    const DialectSpec& d = dialect(GetParam());
    int cases = 0;
    for (const TestTexture& t : all_textures()) {
        if (t.name != "fig6-fabric-weave" && t.name != "lrp-two-strata") continue;
        const GpuData data = pack_gpu_data(t.compiled);
        const std::vector<Point> pts = grid_points(kLocations[2].base, t.step, kPoints);
        const Derivatives dv = derivatives(footprints()[4], reference_cell(t.compiled));
        const std::vector<Sample> ref = filtered_reference(t, pts, dv);
        for (gl::DataPath path : d.paths) {
            if (path == gl::DataPath::Texture) continue;
            const std::vector<float> out = run_points_filtered(d, path, data, kEvalFiltered, 0, pts, dv);
            check(out, ref, t, d.key + " " + gl::to_string(path) + " " + t.name + " @1e6 aniso16 1", unfiltered_gradient_range(t.compiled, pts));
            ++cases;
        }
    }
    EXPECT_EQ(cases, 2 * static_cast<int>(d.paths.size() - 1));
    print_report("lcsn_eval_filtered data paths, " + d.name);
}

// Both kernel loops in one program: LCSN_FILTER_HOIST and LCSN_KERNEL_HOIST 1 with the per-impulse
// loops kept (LCSN_ENABLE_*_PER_IMPULSE at their default 1), where gl::feature_defines compiles one
// of the two out and the library's defaults compile the per-point one out. lcsn_eval_filtered and
// lcsn_eval, two textures of each kind, three footprints.
TEST_P(GpuFilterParity, BothKernelLoopsInOneProgram) {
    const DialectSpec& d = dialect(GetParam());
    gl::Defines defs = gl::data_defines(gl::DataPath::Texture, kDataSize);
    defs.emplace_back("LCSN_FILTER_HOIST", "1");
    defs.emplace_back("LCSN_KERNEL_HOIST", "1");
    const std::unique_ptr<gl::Program> plain = build_test_program(d, defs, false);   // lcsn_eval
    defs.emplace_back("LCSN_TEST_DEBUG", "2");
    const std::unique_ptr<gl::Program> prog = build_test_program(d, defs, false);    // lcsn_eval_filtered
    int per_point = 0, per_impulse = 0;
    for (const TestTexture& t : all_textures()) {
        if (t.name != "fig1b-gabor-like" && t.name != "fig3c-regular" && t.name != "fig2b-three-gaussian-spot" &&
            t.name != "fig6-fabric-weave")
            continue;
        const GpuData data = pack_gpu_data(t.compiled);
        ((data.features & gpu_layout::kFeatureFilterPerImpulse) ? per_impulse : per_point) += 1;
        const std::vector<Point> pts = grid_points(kLocations[2].base, t.step, kPoints);
        const double ur = unfiltered_gradient_range(t.compiled, pts);
        for (const size_t fi : {size_t{0}, size_t{1}, size_t{4}}) {
            const Derivatives dv = derivatives(footprints()[fi], reference_cell(t.compiled));
            const std::vector<float> out = run_program(*prog, &data, gl::DataPath::Texture, kEvalFiltered, 0, pts, dv);
            check(out, filtered_reference(t, pts, dv), t, d.key + " both loops " + t.name + " @1e6 " + footprints()[fi].name, ur);
        }
        // lcsn_eval with both of its kernel loops compiled in.
        const std::vector<float> out = run_program(*plain, &data, gl::DataPath::Texture, kEval, 0, pts, Derivatives{});
        std::vector<Sample> ref;
        for (const Point& p : pts) ref.push_back(evaluate(t.compiled, p));
        check(out, ref, t, d.key + " both loops " + t.name + " @1e6 lcsn_eval", ur);
    }
    EXPECT_EQ(per_point, 2) << "fig1b and fig3c: one kernel, fixed frame";
    EXPECT_EQ(per_impulse, 2) << "fig2b and fig6 need the per-impulse convolution";
    print_report("lcsn_eval_filtered and lcsn_eval, both kernel loops in one program, " + d.name);
}

// NaN or infinite derivatives: the unfiltered value (the reference's evaluate), never NaN.
TEST_P(GpuFilterParity, NonFiniteDerivativesGiveTheUnfilteredValue) {
    const DialectSpec& d = dialect(GetParam());
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    const std::vector<Derivatives> bad = {{{nan, 0.f}, {0.f, 0.01f}}, {{0.01f, 0.f}, {0.f, inf}}, {{-inf, nan}, {nan, -inf}}};
    int cases = 0;
    for (const TestTexture& t : all_textures()) {
        if (t.name != "fig6-fabric-weave" && t.name != "lrp-two-strata" && t.name != "poisson-mean-200") continue;
        const GpuData data = pack_gpu_data(t.compiled);
        const std::vector<Point> pts = grid_points(kLocations[1].base, t.step, kPoints);
        std::vector<Sample> ref;
        for (const Point& p : pts) ref.push_back(evaluate(t.compiled, p));
        for (const Derivatives& dv : bad) {
            // The CPU reference's own fallback is the unfiltered value exactly.
            const Sample c = evaluate_filtered(t.compiled, pts[0], dv.dpdx, dv.dpdy);
            EXPECT_EQ(c.value, ref[0].value) << t.name;
            const std::vector<float> out = run_points_filtered(d, gl::DataPath::Texture, data, kEvalFiltered, 0, pts, dv);
            check(out, ref, t, d.key + " " + t.name + " non-finite derivatives (" + std::to_string(cases % 3) + ")");
            ++cases;
        }
    }
    EXPECT_EQ(cases, 9);
    print_report("lcsn_eval_filtered, non-finite derivatives, " + d.name);
}

// The specialised shaders (lcsn pack --format glsl|glsl-es|hlsl|godot|godot3) through the same seam.
class SpecializedFilterParity : public ::testing::TestWithParam<std::string> {};

TEST_P(SpecializedFilterParity, FilteredMatchesTheReference) {
    const std::string key = GetParam();
    const bool godot3 = key == "godot3";
    const DialectSpec& d = dialect(godot3 ? "es300" : key);
    int cases = 0;
    for (const TestTexture& t : all_textures()) {
        if (t.name != "fig6-fabric-weave" && t.name != "lrp-two-strata" && t.name != "fig3c-regular" &&
            t.name != "poisson-mean-200")
            continue;
        const GpuData data = pack_gpu_data(t.compiled);
        std::unique_ptr<gl::Program> prog;
        if (godot3) {
            std::string lib = specialized_library(data, ShaderDialect::Godot3, t.name);
            const std::string hinted = "uniform sampler2D lcsn_data_tex : hint_black;";
            const size_t at = lib.find(hinted);
            ASSERT_NE(at, std::string::npos) << "the Godot 3 data texture declaration";
            lib.replace(at, hinted.size(), "uniform sampler2D lcsn_data_tex;");
            context(gl::Api::ES);
            prog = std::make_unique<gl::Program>(
                "Godot 3 specialised (as GLSL ES)", std::vector<gl::ShaderPart>{gl::fullscreen_vertex_shader("300 es")},
                std::vector<gl::ShaderPart>{
                    {"prelude", "#version 300 es\nprecision highp float;\nprecision highp int;\nprecision highp sampler2D;\n#define LCSN_TEST_DEBUG 2\n", 1},
                    {"specialised godot3", lib, 1},
                    {"tests/gpu test main", glsl_test_main(false), 0}});
        } else {
            prog = build_specialized_program(d, data, 2);
        }
        const GpuData* bound = godot3 ? &data : nullptr;
        const double k = reference_cell(t.compiled);
        const std::vector<Point> pts = grid_points(kLocations[2].base, t.step, kPoints);
        for (const Footprint& f : {footprints()[1], footprints()[5]}) {
            const Derivatives dv = derivatives(f, k);
            const std::vector<float> out = run_program(*prog, bound, gl::DataPath::Texture, kEvalFiltered, 0, pts, dv);
            check(out, filtered_reference(t, pts, dv), t, key + " specialised " + t.name + " @1e6 " + f.name,
                  unfiltered_gradient_range(t.compiled, pts));
            ++cases;
        }
    }
    EXPECT_EQ(cases, 8);
    print_report("lcsn_eval_filtered, specialised shaders, " + key);
}

std::string name_of(const ::testing::TestParamInfo<std::string>& i) { return i.param; }

INSTANTIATE_TEST_SUITE_P(Dialects, GpuFilterParity, ::testing::Values("glsl330", "glsl450", "es300", "hlsl", "godot"), name_of);
INSTANTIATE_TEST_SUITE_P(Dialects, SpecializedFilterParity,
                         ::testing::Values("glsl330", "glsl450", "es300", "hlsl", "godot", "godot3"), name_of);

}  // namespace

namespace {
// GpuRenderer (lcsn render --backend gl) with --filter and --perspective: the CPU renderer's pixels
// (evaluate_filtered at pixel_point's point and derivatives) at the parity tolerances.
TEST(GpuFilterRenderer, FilteredPerspectiveMatchesTheCpuRenderer) {
    int cases = 0;
    for (const TestTexture& t : all_textures()) {
        if (t.name != "fig3c-regular" && t.name != "fig6-fabric-weave" && t.name != "lrp-two-strata") continue;
        context(gl::Api::Desktop);
        gl::GpuRenderer gpu(context(gl::Api::Desktop));
        gpu.set_texture(t.compiled);
        for (double tilt : {0.0, 60.0}) {
            RenderParams rp;
            rp.width = 32;
            rp.height = 24;
            rp.scale = 0.08 * reference_cell(t.compiled);
            rp.tilt_degrees = tilt;
            rp.filter = true;
            rp.threads = 1;
            const Image g = gpu.render(rp);
            const Image c = render(t.compiled, rp);
            ASSERT_EQ(g.pixels.size(), c.pixels.size());
            double err = 0;
            size_t at = 0;
            for (size_t i = 0; i < g.pixels.size(); ++i)
                if (std::fabs(g.pixels[i] - c.pixels[i]) > err) err = std::fabs(g.pixels[i] - c.pixels[at = i]);
            const double tol = 1e-4 * 6.0 * t.compiled.output.amplitude;
            EXPECT_LE(err, tol) << t.name << " tilt " << tilt << " at pixel " << at << ": gpu " << g.pixels[at] << ", cpu "
                                << c.pixels[at];
            report(t.name + " tilt " + std::to_string(tilt) + ": value err " + fmt(err) + " (tol " + fmt(tol) + ")");
            ++cases;
        }
    }
    EXPECT_EQ(cases, 6);
    print_report("GpuRenderer --filter --perspective");
}
}  // namespace
