// By-example fitting: the pipeline of `lcsn fit` (see fit.hpp and docs/by-example.md).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <numeric>
#include <sstream>
#include <thread>

#include "lcsn/asset.hpp"
#include "lcsn/compiled.hpp"
#include "lcsn/fit/fit.hpp"
#include "lcsn/fit/spectrum.hpp"

#include "fit_lattice_path.hpp"

namespace lcsn::fit {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kFitMargin = 0.5;      // fit window margin around the block, blocks (zero target beyond the ramp)
constexpr double kSigmaMinPx = 0.5;     // smallest standard deviation, pixels
constexpr double kSigmaMaxBlocks = 0.5; // largest standard deviation, blocks
constexpr int kMaxCandidates = limits::kMaxFrequencies;
constexpr int kChoiceSize = 256;        // side of the square on which the two paths are compared

std::string str(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
}

using detail::pou;  // the partition-of-unity window (fit_lattice_path.hpp), t in blocks

// A kernel needs at least one Gaussian: one of amplitude 0 stands in for a block with none.
void keep_nonempty(Kernel& k) {
    if (!k.gaussians.empty()) return;
    Gaussian z;
    z.amplitude = 0.0;
    z.sigma = glm::dvec2(0.1, 0.1);
    k.gaussians.push_back(z);
}

struct BlockGeom {
    int margin = 0, size = 0;  // fit window: (B + 2 margin)^2
};

BlockGeom block_geom(int B) {
    BlockGeom g;
    g.margin = static_cast<int>(std::ceil(kFitMargin * B));
    g.size = B + 2 * g.margin;
    return g;
}

// Target of block (bx, by): the structure image times the block's window, sampled every `pitch` pixels
// over the fit window.
struct BlockTarget {
    std::vector<float> t;
    int n = 0;                 // samples per side
    int pitch = 1;
    double x0 = 0.0, y0 = 0.0;
};

BlockTarget block_target(const Plane& s, int bx, int by, int B, const BlockGeom& g, int pitch) {
    BlockTarget bt;
    bt.pitch = pitch;
    bt.n = g.size / pitch;
    bt.x0 = double(bx) * B - g.margin;
    bt.y0 = double(by) * B - g.margin;
    bt.t.assign(size_t(bt.n) * bt.n, 0.f);
    const double cx = (bx + 0.5) * B, cy = (by + 0.5) * B;
    std::vector<double> wx(bt.n), wy(bt.n);
    for (int i = 0; i < bt.n; ++i) {
        wx[i] = pou((bt.x0 + pitch * i + 0.5 - cx) / B);
        wy[i] = pou((bt.y0 + pitch * i + 0.5 - cy) / B);
    }
    for (int j = 0; j < bt.n; ++j)
        for (int i = 0; i < bt.n; ++i) {
            const double w = wx[i] * wy[j];
            if (w != 0.0)
                bt.t[size_t(j) * bt.n + i] =
                    static_cast<float>(w * s.wrapped(int(bt.x0) + pitch * i, int(bt.y0) + pitch * j));
        }
    return bt;
}

FitWindow make_window(const BlockTarget& bt, int B) {
    FitWindow w;
    w.width = w.height = bt.n;
    w.target = bt.t.data();
    w.x0 = bt.x0;
    w.y0 = bt.y0;
    w.pitch = bt.pitch;
    w.sigma_min = std::max(kSigmaMinPx, 0.5 * bt.pitch);
    w.sigma_max = std::max(kSigmaMaxBlocks * B, w.sigma_min);
    return w;
}

// Sampling pitch of the LM fit: a quarter of the shortest period in R along either axis, 1..max(1, B / 16)
// pixels (at least 16 samples per block side).
int fit_pitch(const std::vector<uint8_t>& region, int W, int H, int B) {
    double fmax = 0.0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x)
            if (region[size_t(y) * W + x])
                fmax = std::max({fmax, std::fabs(signed_frequency(x, W)), std::fabs(signed_frequency(y, H))});
    if (!(fmax > 0.0)) return 1;
    return std::clamp(static_cast<int>(std::floor(0.25 / fmax)), 1, std::max(1, B / 16));
}

// Runs f(i) for i in [0, n) on `threads` threads (the caller is one of them); reports progress from the
// calling thread after each item it finishes.
template <class F>
void parallel_for(int n, int threads, F f, const std::function<void(double)>& progress) {
    std::atomic<int> next{0}, done{0};
    const auto work = [&](bool report) {
        for (;;) {
            const int i = next.fetch_add(1);
            if (i >= n) return;
            f(i);
            const int d = done.fetch_add(1) + 1;
            if (report && progress) progress(double(d) / n);
        }
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t) pool.emplace_back(work, false);
    work(true);
    for (std::thread& t : pool) t.join();
    if (progress) progress(1.0);
}

// ---- LRP plan: strata of the remainder spectrum (shared by the colour channels) ----
struct StratumPlan {
    std::vector<size_t> groups;          // representative indices (lower of each conjugate pair)
    std::vector<size_t> candidates;      // representative indices of the candidates (may repeat)
    std::vector<double> weight;          // relative squared amplitude of each candidate (luminance)
    bool sampled = false;                // candidates drawn in proportion to power (equal amplitudes)
    int cell_size = 1;                   // texture units
    int cosines = 1;
};

struct LrpPlan {
    std::vector<StratumPlan> strata;
};

size_t conj_index(size_t i, int W, int H) {
    const int x = int(i % W), y = int(i / W);
    return size_t((H - y) % H) * W + size_t((W - x) % W);
}

double group_energy(const Plane& power, size_t i, int W, int H) {
    const size_t c = conj_index(i, W, H);
    return power.v[i] + (c != i ? power.v[c] : 0.f);
}

LrpPlan plan_lrp(const Plane& rem, int B) {
    const int W = rem.width, H = rem.height;
    std::vector<size_t> reps;
    std::vector<double> ge;
    double total = 0.0;
    for (size_t i = 1; i < rem.size(); ++i) {
        if (conj_index(i, W, H) < i) continue;
        const double e = group_energy(rem, i, W, H);
        if (!(e > 0.0)) continue;
        reps.push_back(i);
        ge.push_back(e);
        total += e;
    }
    LrpPlan plan;
    if (reps.empty() || !(total > 0.0)) return plan;
    std::vector<size_t> order(reps.size());
    std::iota(order.begin(), order.end(), size_t(0));
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return ge[a] > ge[b]; });
    const int K = static_cast<int>(std::min<size_t>(kStrata, reps.size()));
    const double unit_px = double(B) / kUnitsPerBlock;
    const int min_cell = std::max(1, static_cast<int>(std::ceil(8.0 / unit_px)));
    const int max_cell = std::max(min_cell, static_cast<int>(std::ceil(std::max(W, H) / unit_px)));
    size_t k = 0;
    double cum = 0.0;
    for (int s = 0; s < K; ++s) {
        StratumPlan st;
        const double end = total * double(s + 1) / K;
        double e_s = 0.0, f2 = 0.0;
        std::vector<double> es;
        // Equal-energy strata: take groups until the cumulative energy reaches the stratum's end (every
        // stratum gets at least one group; the last takes the rest).
        while (k < order.size() && (st.groups.empty() || cum < end * (1.0 - 1e-12) || s == K - 1)) {
            const size_t gi = order[k++];
            st.groups.push_back(reps[gi]);
            es.push_back(ge[gi]);
            cum += ge[gi];
            e_s += ge[gi];
            const double fx = signed_frequency(int(reps[gi] % W), W), fy = signed_frequency(int(reps[gi] / W), H);
            f2 += ge[gi] * (fx * fx + fy * fy);
            if (s < K - 1 && order.size() - k <= size_t(K - 1 - s)) break;  // leave one group per stratum
        }
        if (st.groups.empty()) break;
        if (st.groups.size() <= size_t(kMaxCandidates)) {
            st.candidates = st.groups;
            st.weight = es;
        } else {
            // Systematic sampling in proportion to energy: equal amplitudes.
            st.sampled = true;
            const double step = e_s / kMaxCandidates;
            double acc = 0.0;
            size_t g = 0;
            for (int c = 0; c < kMaxCandidates; ++c) {
                const double at = (c + 0.5) * step;
                while (g + 1 < es.size() && acc + es[g] < at) acc += es[g++];
                st.candidates.push_back(st.groups[g]);
                st.weight.push_back(1.0);
            }
        }
        st.cosines = std::min<int>(kCosines, static_cast<int>(st.candidates.size()));
        // Cell side: (a) the cosines of one cell, each spread by the window over ~1 / cell^2 of the
        // frequency plane, should cover the stratum's area (its bins x 1 / (W H)): cell = sqrt(W H cosines /
        // bins), so a stratum of a few isolated peaks gets large cells (sharp peaks) and a dense one small
        // cells; (b) at least kLrpPeriods periods of the stratum's RMS frequency.
        const double frms = std::sqrt(f2 / e_s);
        const double footprint_px = std::sqrt(double(W) * H * double(st.cosines) / double(st.groups.size()));
        const double cell_px = std::max(footprint_px, kLrpPeriods / std::max(frms, 1e-9));
        st.cell_size = std::clamp(static_cast<int>(std::lround(cell_px / unit_px)), min_cell, max_cell);
        plan.strata.push_back(std::move(st));
        if (k >= order.size()) break;
    }
    return plan;
}

// The LRP layer of one channel: the plan's frequencies, each stratum's variance = the channel's energy
// over the stratum's frequencies.
bool make_lrp(const LrpPlan& plan, const Plane& rem, int B, LrpLayer& layer) {
    const int W = rem.width, H = rem.height;
    const double unit_px = double(B) / kUnitsPerBlock;
    layer = LrpLayer{};
    layer.name = "grain";
    layer.seed = 2;
    for (const StratumPlan& sp : plan.strata) {
        double e_s = 0.0;
        for (size_t g : sp.groups) e_s += group_energy(rem, g, W, H);
        if (!(e_s > 0.0)) continue;
        std::vector<double> w2(sp.candidates.size());
        if (sp.sampled) {
            std::fill(w2.begin(), w2.end(), 1.0);
        } else {
            for (size_t c = 0; c < sp.candidates.size(); ++c) w2[c] = group_energy(rem, sp.candidates[c], W, H);
        }
        const double mean_w2 = std::accumulate(w2.begin(), w2.end(), 0.0) / double(w2.size());
        if (!(mean_w2 > 0.0)) continue;
        // variance of the stratum = cosines * E[A^2] / 2 = e_s
        const double scale = std::sqrt(2.0 * e_s / (sp.cosines * mean_w2));
        LrpStratum st;
        st.cell_size = sp.cell_size;
        st.cosines = sp.cosines;
        for (size_t c = 0; c < sp.candidates.size(); ++c) {
            const size_t i = sp.candidates[c];
            LrpFrequency f;
            f.f = glm::dvec2(signed_frequency(int(i % W), W) * unit_px, signed_frequency(int(i / W), H) * unit_px);
            f.amplitude = std::sqrt(w2[c]) * scale;
            st.frequencies.push_back(f);
        }
        layer.strata.push_back(std::move(st));
    }
    return !layer.strata.empty();
}

// Mean and variance of a rendered value image.
void image_stats(const Image& im, double& m, double& v) {
    double s = 0.0, s2 = 0.0;
    for (float x : im.pixels) s += x;
    m = s / double(im.pixels.size());
    for (float x : im.pixels) s2 += (x - m) * (x - m);
    v = s2 / double(im.pixels.size());
}

struct ChannelData {
    Plane example;                      // cropped channel
    Plane tile;                         // lattice path: the channel's mean tile
    std::vector<Plane> variants;        // lattice path: its tile variants
    Plane structure;                    // its structure image on R
    Plane remainder;                    // power outside R
    double structure_energy = 0.0, total_energy = 0.0;
};

}  // namespace

void check_options(const FitOptions& o) {
    const std::string& n = o.name;
    if (o.blocks_x < 1 || o.blocks_x > kMaxGrid || o.blocks_y < 1 || o.blocks_y > kMaxGrid)
        throw FitError(n + ": --blocks " + std::to_string(o.blocks_x) + "x" + std::to_string(o.blocks_y) +
                       " is out of range; expected GXxGY with each of GX, GY in 1.." + std::to_string(kMaxGrid));
    if (o.blocks_x * o.blocks_y > limits::kMaxKernels)
        throw FitError(n + ": --blocks " + std::to_string(o.blocks_x) + "x" + std::to_string(o.blocks_y) +
                       " needs more than " + std::to_string(limits::kMaxKernels) + " kernels");
    if (o.gaussians < 1 || o.gaussians > limits::kMaxGaussians)
        throw FitError(n + ": --gaussians " + std::to_string(o.gaussians) + " is out of range; expected 1.." +
                       std::to_string(limits::kMaxGaussians));
    if (!(o.ratio > 0.0 && o.ratio <= 1.0))
        throw FitError(n + ": --ratio " + str(o.ratio) + " is out of range; expected 0 < r <= 1");
    if (o.kernel_select != KernelSelectMode::Cell && o.kernel_select != KernelSelectMode::Random)
        throw FitError(n + ": --kernel-select must be cell or random");
    if (o.threads < 0) throw FitError(n + ": --threads must be >= 0");
}

Image render_fitted(const Texture& texture, double render_scale, int width, int height, glm::dvec2 origin,
                    int threads) {
    const CompiledTexture tex = compile(texture);
    RenderParams rp;
    rp.width = width;
    rp.height = height;
    rp.scale = render_scale;
    rp.origin = origin;
    rp.threads = threads;
    return render(tex, rp);
}

namespace {

// What the stages of fit_example share: the options, the block grid and the analysed crop.
struct FitContext {
    const FitOptions& o;
    int GX = 1, GY = 1, J = 1;
    int B = 0;                 // block size, pixels
    int nb = 1;                // blocks
    int w = 0, h = 0;          // analysed crop, pixels
    int threads = 1;
    BlockGeom geom;
    // Lattice path: the lattice model and the one cell kernel (pixel frame centred on its cell centre).
    const detail::LatticeModel* lattice = nullptr;
    std::vector<PixelGaussian> cell_kernel;
    std::vector<std::vector<PixelGaussian>> variant_kernels;  // one per tile variant (the layer's kernels)
    int cell_pitch = 1;

    explicit FitContext(const FitOptions& options) : o(options) {}
    void progress(const char* stage, double f) const {
        if (o.progress) o.progress(stage, std::clamp(f, 0.0, 1.0));
    }
};

// ---- analyse: block grid, crop, spectrum and structure (luminance) ----
StructureSplit analyse(const Image& image, FitContext& fc, FitResult& res) {
    const FitOptions& o = fc.o;
    fc.progress("reading", 0.0);
    res.options = o;
    Plane lum = luminance_plane(image, o.name);
    res.colour = image.channels >= 3;
    res.source_width = image.width;
    res.source_height = image.height;
    fc.GX = o.blocks_x;
    fc.GY = o.blocks_y;
    fc.J = o.gaussians;
    const int GX = fc.GX, GY = fc.GY;
    const int B = std::min(image.width / GX, image.height / GY);
    if (B < kMinBlockPixels)
        throw FitError(o.name + ": " + std::to_string(image.width) + "x" + std::to_string(image.height) +
                       " is too small for " + std::to_string(GX) + "x" + std::to_string(GY) + " blocks (" +
                       std::to_string(B) + " pixels per block); expected at least " +
                       std::to_string(kMinBlockPixels) + " pixels per block, i.e. an image of at least " +
                       std::to_string(kMinBlockPixels * GX) + "x" + std::to_string(kMinBlockPixels * GY));
    fc.B = B;
    fc.nb = GX * GY;
    res.block_px = B;
    res.width = GX * B;
    res.height = GY * B;
    res.crop_x = (image.width - res.width) / 2;
    res.crop_y = (image.height - res.height) / 2;
    res.render_scale = double(kUnitsPerBlock) / B;
    fc.w = res.width;
    fc.h = res.height;
    res.example = crop(lum, res.crop_x, res.crop_y, fc.w, fc.h);

    fc.progress("spectrum", 0.01);
    const PeriodicSmooth ps = periodic_smooth(res.example);
    StructureSplit split = split_structure(ps.periodic, o.ratio);
    {
        const double m = split.mean;
        const double scale = std::max(m * m, 1e-12);
        if (!(split.total_energy > 1e-12 * scale)) {
            std::ostringstream s;
            s << o.name << ": the image is constant (every pixel " << (res.example.v.empty() ? 0.f : res.example.v[0])
              << (res.width != image.width || res.height != image.height ? " in the analysed crop" : "")
              << "): no energy to fit; expected a texture with some contrast";
            throw FitError(s.str());
        }
    }
    res.structure = split.structure;
    res.remainder_power = split.remainder_power;
    res.structure_fraction = split.fraction;
    return split;
}

// ---- fit blocks: J Gaussians per block of the structure image, their reconstruction and PSNR ----
void fit_blocks(FitContext& fc, const StructureSplit& split, FitResult& res) {
    const FitOptions& o = fc.o;
    const int GX = fc.GX, B = fc.B, nb = fc.nb;
    fc.geom = block_geom(B);
    const int pitch = fit_pitch(split.region, fc.w, fc.h, B);
    res.fit_pitch = o.method == Method::Lm ? pitch : 1;
    res.kernels.assign(nb, {});
    fc.threads = o.threads > 0 ? o.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    parallel_for(
        nb, std::min(fc.threads, nb),
        [&](int b) {
            const int bx = b % GX, by = b / GX;
            const BlockTarget bt = block_target(res.structure, bx, by, B, fc.geom, o.method == Method::Lm ? pitch : 1);
            res.kernels[b] = fit_gaussians(make_window(bt, B), fc.J, o.method);
        },
        [&](double f) { fc.progress("fitting blocks", 0.03 + 0.72 * f); });

    res.reconstruction = Plane(fc.w, fc.h);
    for (const auto& k : res.kernels) draw_gaussians(k, res.reconstruction, true);
    res.block_psnr.resize(nb);
    for (int b = 0; b < nb; ++b)
        res.block_psnr[b] = block_psnr(res.structure, res.reconstruction, (b % GX) * B, (b / GX) * B, B, B);
    res.mean_block_psnr = std::accumulate(res.block_psnr.begin(), res.block_psnr.end(), 0.0) / nb;
    res.min_block_psnr = *std::min_element(res.block_psnr.begin(), res.block_psnr.end());
}

// ---- prepare channels: luminance, plus R, G, B for colour (structure on the luminance's R) ----
std::vector<ChannelData> prepare_channels(const Image& image, const FitContext& fc, const StructureSplit& split,
                                          FitResult& res) {
    const int w = fc.w, h = fc.h;
    std::vector<ChannelData> chans;
    {
        ChannelData d;
        d.example = res.example;
        d.structure = res.structure;
        d.remainder = split.remainder_power;
        d.structure_energy = split.structure_energy;
        d.total_energy = split.total_energy;
        chans.push_back(std::move(d));
    }
    if (res.colour) {
        const std::vector<Plane> planes = colour_planes(image);
        for (const Plane& p : planes) {
            ChannelData d;
            d.example = crop(p, res.crop_x, res.crop_y, w, h);
            const Plane per = periodic_smooth(d.example).periodic;
            d.structure = restrict_to_region(per, split.region);
            const Plane pw = power_spectrum(per, false);
            d.remainder = Plane(w, h);
            for (size_t i = 1; i < pw.size(); ++i) {
                d.total_energy += pw.v[i];
                if (split.region[i])
                    d.structure_energy += pw.v[i];
                else
                    d.remainder.v[i] = pw.v[i];
            }
            res.example_channels.push_back(d.example);
            chans.push_back(std::move(d));
        }
    }
    return chans;
}

// ---- lattice path (fit_lattice_path.hpp): the mean tile's lattice-periodic image is the structure ----
// The remainder's spectral envelope: its power spectrum averaged over a (2 kEnvelopeRadius + 1)^2 periodic
// box (DC out, total kept), so that the grain is a noise of that smooth envelope rather than a few
// sharp frequencies (the brick-to-brick tone changes of a wall sit in narrow lobes around the lattice's
// harmonics and came back as streaks).
constexpr int kEnvelopeRadius = 2;
Plane smooth_envelope(Plane p) {
    const int W = p.width, H = p.height;
    p.v[0] = 0.f;
    double total = 0.0;
    for (float v : p.v) total += v;
    Plane s(W, H);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            double a = 0.0;
            for (int dy = -kEnvelopeRadius; dy <= kEnvelopeRadius; ++dy)
                for (int dx = -kEnvelopeRadius; dx <= kEnvelopeRadius; ++dx) a += p.wrapped(x + dx, y + dy);
            s(x, y) = static_cast<float>(a);
        }
    s.v[0] = 0.f;
    double st = 0.0;
    for (float v : s.v) st += v;
    if (st > 0.0)
        for (float& v : s.v) v = static_cast<float>(v * (total / st));
    return s;
}

// One channel: its mean tile over the lattice cells, the tile's periodic image, and the remainder
// (example minus mean minus periodic image) whose power goes to the grain.
ChannelData lattice_channel(const FitContext& fc, const Plane& example) {
    const detail::LatticeModel& lm = *fc.lattice;
    ChannelData d;
    d.example = example;
    d.tile = detail::mean_tile(example, lm);
    d.variants = detail::variant_tiles(example, lm);
    d.structure = detail::variant_image(d.variants, d.tile, lm, fc.w, fc.h);
    const double mu = mean(example);
    Plane r(fc.w, fc.h);
    for (size_t i = 0; i < r.size(); ++i) r.v[i] = static_cast<float>(example.v[i] - mu - d.structure.v[i]);
    d.remainder = smooth_envelope(power_spectrum(r, true));
    d.structure_energy = variance(d.structure);
    double rem = 0.0;
    for (size_t i = 1; i < d.remainder.size(); ++i) rem += d.remainder.v[i];
    d.total_energy = d.structure_energy + rem;
    return d;
}

// The one cell kernel: min(64, kLatticeGaussiansPerJ J) Gaussians fitted to the tile's periodic image
// times the partition-of-unity window of one lattice cell; for the report, the kernel on every lattice
// point (the reconstruction), per-block PSNR against the periodic image, and the kernel at every block
// centre (the kernel atlas).
void fit_cell(FitContext& fc, const ChannelData& d, FitResult& res) {
    const detail::LatticeModel& lm = *fc.lattice;
    const FitOptions& o = fc.o;
    const int Jl = std::min(limits::kMaxGaussians, kLatticeGaussiansPerJ * fc.J);
    const double side = 2.0 * std::max(std::fabs(lm.L[0].x) + std::fabs(lm.L[1].x), std::fabs(lm.L[0].y) + std::fabs(lm.L[1].y));
    const int pitch = o.method == Method::Lm ? std::max(1, static_cast<int>(side / 64.0)) : 1;
    fc.progress("fitting the lattice cell", 0.05);
    const detail::CellTarget ct = detail::cell_target(d.tile, lm, pitch);
    fc.cell_kernel = fit_gaussians(ct.window, Jl, o.method);
    fc.variant_kernels.clear();
    if (d.variants.size() >= 2) {
        fc.variant_kernels.resize(d.variants.size());
        parallel_for(
            static_cast<int>(d.variants.size()), std::min<int>(fc.threads, static_cast<int>(d.variants.size())),
            [&](int k) {
                const detail::CellTarget vt = detail::cell_target(d.variants[size_t(k)], lm, pitch);
                fc.variant_kernels[size_t(k)] = fit_gaussians(vt.window, Jl, o.method);
            },
            nullptr);
    } else {
        fc.variant_kernels.push_back(fc.cell_kernel);
    }
    fc.cell_pitch = pitch;
    res.fit_pitch = pitch;
    fc.progress("fitting the lattice cell", 0.75);

    const int GX = fc.GX, B = fc.B, nb = fc.nb;
    res.kernels.assign(nb, {});
    for (int b = 0; b < nb; ++b)
        for (PixelGaussian g : fc.cell_kernel) {
            g.cx += ((b % GX) + 0.5) * B;
            g.cy += ((b / GX) + 0.5) * B;
            res.kernels[b].push_back(g);
        }
    res.reconstruction = Plane(fc.w, fc.h);
    double ulo = 1e30, uhi = -1e30, vlo = 1e30, vhi = -1e30;
    for (int c = 0; c < 4; ++c) {
        const glm::dvec2 g = lm.Linv * (glm::dvec2((c & 1) ? fc.w : 0, (c & 2) ? fc.h : 0) - lm.origin);
        ulo = std::min(ulo, g.x);
        uhi = std::max(uhi, g.x);
        vlo = std::min(vlo, g.y);
        vhi = std::max(vhi, g.y);
    }
    std::vector<PixelGaussian> placed;
    for (int m = int(std::floor(vlo)) - 2; m <= int(std::ceil(vhi)) + 2; ++m)
        for (int n = int(std::floor(ulo)) - 2; n <= int(std::ceil(uhi)) + 2; ++n) {
            const glm::dvec2 c = lm.origin + lm.L * (glm::dvec2(n, m) + lm.centre);
            for (PixelGaussian g : fc.cell_kernel) {
                g.cx += c.x;
                g.cy += c.y;
                placed.push_back(g);
            }
        }
    draw_gaussians(placed, res.reconstruction, false);
    res.block_psnr.resize(nb);
    for (int b = 0; b < nb; ++b)
        res.block_psnr[b] = block_psnr(res.structure, res.reconstruction, (b % GX) * B, (b / GX) * B, B, B);
    res.mean_block_psnr = std::accumulate(res.block_psnr.begin(), res.block_psnr.end(), 0.0) / nb;
    res.min_block_psnr = *std::min_element(res.block_psnr.begin(), res.block_psnr.end());
}

// The lattice path's structure layer: the detected lattice (integer M, cell_size N), the jitter measured
// from the cells' offsets, one kernel (the luminance's shapes; a colour channel refits the amplitudes
// against its own tile).
SpotLayer lattice_layer(const FitContext& fc, const ChannelData& d, size_t c, double& amax) {
    const detail::LatticeModel& lm = *fc.lattice;
    std::vector<std::vector<PixelGaussian>> ks = fc.variant_kernels;
    if (c > 0)
        for (size_t v = 0; v < ks.size(); ++v) {
            const detail::CellTarget ct =
                detail::cell_target(ks.size() >= 2 ? d.variants[v] : d.tile, lm, 1);
            solve_amplitudes(ct.window, ks[v]);
        }
    SpotLayer spot;
    spot.name = "structure";
    spot.seed = 1;
    spot.cell_size = lm.N;
    spot.lattice = lm.M;
    spot.cutoff = kFitCutoff;
    spot.distribution.type = DistributionType::Jittered;
    spot.distribution.subdivisions = 1;
    spot.distribution.jitter = lm.jitter;
    if (lm.rotation_spread > 0.0) spot.rotation = ImpulseParam{-lm.rotation_spread, lm.rotation_spread};
    spot.weights = WeightMode::Constant;
    // One variant: the kernel of every cell; several: each cell draws one at random (the variants hold
    // equally many cells).
    spot.kernel_select.mode = ks.size() >= 2 ? KernelSelectMode::Random : KernelSelectMode::Cell;
    spot.kernel_select.grid = glm::ivec2(1, 1);
    amax = 0.0;
    for (const auto& k : ks)
        for (const PixelGaussian& g : k) amax = std::max(amax, std::fabs(g.amplitude));
    for (const auto& k : ks) {
        Kernel kr;
        for (const PixelGaussian& g : k) {
            if (!(std::fabs(g.amplitude) > 1e-9 * amax)) continue;
            Gaussian m = to_model(detail::to_cell_frame(g, lm), 0.0, 0.0, 1.0);
            m.sigma = glm::clamp(m.sigma, glm::dvec2(1e-4), glm::dvec2(4.0));
            kr.gaussians.push_back(m);
        }
        keep_nonempty(kr);
        spot.kernels.push_back(std::move(kr));
    }
    return spot;
}

// The layers of one channel's texture, before measurement: indices -1 when absent.
struct Assembled {
    Texture t;
    int ispot = -1, ilrp = -1;
};

// The structure layer: the channel's kernels (the luminance's; a colour channel refits the
// amplitudes of the same shapes), one per block. amax: the largest |amplitude|.
SpotLayer structure_layer(const FitContext& fc, const FitResult& res, const ChannelData& d, size_t c, double& amax) {
    const FitOptions& o = fc.o;
    const int GX = fc.GX, GY = fc.GY, B = fc.B, nb = fc.nb;
    std::vector<std::vector<PixelGaussian>> kernels = res.kernels;
    if (c > 0) {
        parallel_for(
            nb, std::min(fc.threads, nb),
            [&](int b) {
                const BlockTarget bt = block_target(d.structure, b % GX, b / GX, B, fc.geom, 1);
                solve_amplitudes(make_window(bt, B), kernels[b]);
            },
            nullptr);
    }

    SpotLayer spot;
    spot.name = "structure";
    spot.seed = 1;
    spot.cell_size = kUnitsPerBlock;
    spot.cutoff = kFitCutoff;
    spot.distribution.type = DistributionType::Jittered;
    spot.distribution.subdivisions = 1;
    spot.distribution.jitter = kJitter;
    spot.weights = WeightMode::Constant;
    spot.kernel_select.mode = o.kernel_select;
    spot.kernel_select.grid = o.kernel_select == KernelSelectMode::Cell ? glm::ivec2(GX, GY) : glm::ivec2(1, 1);
    amax = 0.0;
    for (const auto& k : kernels)
        for (const PixelGaussian& g : k) amax = std::max(amax, std::fabs(g.amplitude));
    for (int b = 0; b < nb; ++b) {
        Kernel k;
        const double ox = ((b % GX) + 0.5) * B, oy = ((b / GX) + 0.5) * B;
        for (const PixelGaussian& g : kernels[b])
            if (std::fabs(g.amplitude) > 1e-9 * amax) k.gaussians.push_back(to_model(g, ox, oy, B));
        keep_nonempty(k);
        spot.kernels.push_back(std::move(k));
    }
    return spot;
}

// ---- assemble: channel c's statistics, structure and grain layers, name and description ----
Assembled assemble(const FitContext& fc, const FitResult& res, const LrpPlan& plan, const ChannelData& d, size_t c,
                   ChannelFit& cf) {
    const FitOptions& o = fc.o;
    const std::string& src = o.name;
    const char* labels[] = {res.colour ? "luminance" : "grey", "R", "G", "B"};
    cf.label = labels[c];
    cf.mean = mean(d.example);
    cf.variance = variance(d.example);
    cf.structure_energy = d.structure_energy;
    cf.remainder_energy = std::max(d.total_energy - d.structure_energy, 0.0);

    double amax = 0.0;
    const SpotLayer spot = fc.lattice ? lattice_layer(fc, d, c, amax) : structure_layer(fc, res, d, c, amax);
    LrpLayer lrp;
    const bool has_lrp = cf.remainder_energy > 0.0 && make_lrp(plan, d.remainder, fc.B, lrp);
    const bool has_spot = amax > 0.0 && cf.structure_energy > 0.0;

    Assembled a;
    Texture& t = a.t;
    t.name = src + (c == 0 ? "" : std::string(".") + cf.label);
    {
        std::ostringstream s;
        s << "Fitted by lcsn fit from " << src << " (" << (c == 0 ? cf.label : std::string("channel ") + cf.label)
          << "; " << fc.w << "x" << fc.h << " px analysed, " << fc.GX << "x" << fc.GY << " blocks of " << fc.B
          << " px, J = " << fc.J << ", method " << method_name(o.method) << ", r = " << o.ratio
          << "; " << res.path << " path: " << res.path_reason << "). One block = " << kUnitsPerBlock << " texture units: render_scale " << res.render_scale
          << " (the default scale of lcsn render) is the example's pixel size.";
        t.description = s.str();
    }
    t.seed = 1;
    t.render_scale = res.render_scale;  // lcsn render's default scale: the example's pixel scale
    if (!has_spot && !has_lrp)
        throw FitError(src + ": nothing could be fitted (no structure and no grain energy); expected a texture "
                             "with some contrast");
    if (has_spot) t.layers.push_back(spot);
    if (has_lrp) t.layers.push_back(lrp);
    a.ispot = has_spot ? 0 : -1;
    a.ilrp = has_lrp ? (has_spot ? 1 : 0) : -1;
    return a;
}

void set_weight(Layer& l, double wgt) {
    std::visit([&](auto& x) { x.weight = wgt; }, l);
}

// ---- measure: layer weights (Eq. 4 energies) and the output map from renders at the example's size ----
void measure(const FitContext& fc, const FitResult& res, const ChannelData& d, Assembled& a, ChannelFit& cf) {
    const std::string& src = fc.o.name;
    const int w = fc.w, h = fc.h;
    Texture& t = a.t;
    const int ispot = a.ispot, ilrp = a.ilrp;
    // Measure each layer alone (normalised: mid 0, amplitude 1; the other layer at weight 0, so that
    // every layer keeps its index and so its seed) at the example's size.
    const auto measure_layer = [&](int index, double& v) {
        Texture one = t;
        one.output = OutputMap{0.0, 1.0, false};
        for (size_t i = 0; i < one.layers.size(); ++i) set_weight(one.layers[i], int(i) == index ? 1.0 : 0.0);
        const Image im = render_fitted(one, res.render_scale, w, h, {0.0, 0.0}, fc.o.threads);
        double m = 0.0;
        image_stats(im, m, v);
    };
    double vs = 0.0, vl = 0.0;
    if (ispot >= 0) measure_layer(ispot, vs);
    if (ilrp >= 0) measure_layer(ilrp, vl);
    const bool use_spot = ispot >= 0 && vs > 1e-12, use_lrp = ilrp >= 0 && vl > 1e-12;
    if (!use_spot && !use_lrp)
        throw FitError(src + ": nothing could be fitted (the fitted layers have no variance); expected a "
                             "texture with some contrast");
    const double es = use_spot ? cf.structure_energy : 0.0, el = use_lrp ? cf.remainder_energy : 0.0;
    const double fs = es / (es + el), fl = el / (es + el);
    const double Ws = use_spot ? std::sqrt(fs / vs) : 0.0, Wl = use_lrp ? std::sqrt(fl / vl) : 0.0;
    if (ispot >= 0) set_weight(t.layers[ispot], Ws);
    if (ilrp >= 0) set_weight(t.layers[ilrp], Wl);
    // The output map from the combined render at the example's size: over a finite region the two
    // layers are not exactly uncorrelated, so matching each alone would miss the mean and variance.
    double mc = 0.0, vc = 0.0;
    {
        Texture both = t;
        both.output = OutputMap{0.0, 1.0, false};
        image_stats(render_fitted(both, res.render_scale, w, h, {0.0, 0.0}, fc.o.threads), mc, vc);
    }
    const double sd = std::sqrt(std::max(cf.variance, 0.0));
    t.output.amplitude = sd / std::sqrt(std::max(vc, 1e-30));
    t.output.mid = cf.mean - t.output.amplitude * mc;
    bool in01 = true;
    for (float v : d.example.v) in01 = in01 && v >= 0.f && v <= 1.f;
    t.output.clamp = in01;
    // A layer that measured no variance is dropped (its weight would be 0).
    if (ilrp >= 0 && !use_lrp) t.layers.erase(t.layers.begin() + ilrp);
    if (ispot >= 0 && !use_spot) t.layers.erase(t.layers.begin() + ispot);
    validate(t, t.name);
    cf.texture = std::move(t);
}

}  // namespace

// The pipeline: analyse, fit blocks, prepare channels, then assemble and measure each channel.
FitResult fit_example(const Image& image, const FitOptions& o) {
    const auto t0 = std::chrono::steady_clock::now();
    check_options(o);
    FitContext fc(o);
    FitResult res;
    const StructureSplit split = analyse(image, fc, res);

    // The path: the lattice path when a lattice is found with enough periods, else lattice-free.
    detail::LatticeModel lm;
    bool use_lattice = false;
    if (std::min(fc.w, fc.h) < 16) {
        res.lattice.reason = "not analysed: the analysed image is smaller than 16x16 pixels";
        res.path_reason = "lattice " + res.lattice.reason;
    } else {
        res.lattice = detect_lattice(res.example);
        if (!o.lattice) {
            res.path_reason = "the lattice path is off (--path lattice-free)";
        } else {
            std::string why;
            use_lattice = plan_lattice(res.example, res.lattice, double(fc.B) / kUnitsPerBlock, lm, why);
            res.path_reason = why;
        }
    }
    LrpPlan plan;
    std::vector<ChannelData> chans;
    if (use_lattice) {
        res.path = "lattice";
        res.lattice_matrix = lm.M;
        res.lattice_cell_size = lm.N;
        res.lattice_cells = lm.cells;
        res.lattice_offset_cells = static_cast<int>(lm.cell_index.size());
        res.lattice_jitter = lm.jitter;
        res.lattice_rotation_spread = lm.rotation_spread;
        {
            std::ostringstream s;
            s << "a lattice of (" << res.lattice.a.x << ", " << res.lattice.a.y << ") and (" << res.lattice.b.x
              << ", " << res.lattice.b.y << ") px, mean tile over " << lm.cells << " cells, jitter " << lm.jitter
              << " from " << lm.cell_index.size() << " cells' offsets, rotation spread +-" << lm.rotation_spread * 180.0 / 3.14159265358979323846
              << " degrees, " << lm.variants << " tile variant" << (lm.variants > 1 ? "s" : "");
            res.path_reason = s.str();
        }
        fc.lattice = &lm;
        fc.threads = o.threads > 0 ? o.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
        ChannelData d = lattice_channel(fc, res.example);
        res.structure = detail::periodic_part(d.tile, lm, fc.w, fc.h);  // the report's: the mean tile's
        res.remainder_power = d.remainder;
        res.structure_fraction = d.total_energy > 0.0 ? d.structure_energy / d.total_energy : 0.0;
        fit_cell(fc, d, res);
        fc.progress("grain", 0.76);
        plan = plan_lrp(d.remainder, fc.B);
        chans.push_back(std::move(d));
        if (res.colour)
            for (const Plane& p : colour_planes(image)) {
                res.example_channels.push_back(crop(p, res.crop_x, res.crop_y, fc.w, fc.h));
                chans.push_back(lattice_channel(fc, res.example_channels.back()));
            }
    } else {
        fit_blocks(fc, split, res);
        fc.progress("grain", 0.76);
        plan = plan_lrp(split.remainder_power, fc.B);
        chans = prepare_channels(image, fc, split, res);
    }
    for (size_t c = 0; c < chans.size(); ++c) {
        fc.progress("assembling", 0.78 + 0.2 * double(c) / chans.size());
        ChannelFit cf;
        Assembled a = assemble(fc, res, plan, chans[c], c, cf);
        measure(fc, res, chans[c], a, cf);
        if (c == 0)
            res.main = std::move(cf);
        else
            res.channels.push_back(std::move(cf));
    }
    if (use_lattice && !o.lattice_forced) {
        // The lattice path is kept only when its synthesis (at the example's size) is closer to the
        // example's radial spectrum than the lattice-free path's (psd_distance, lcsn/fit/metrics.hpp): a
        // grain with a spurious second period, or a weave denser than the cell kernel can follow, is
        // better served by the lattice-free path.
        FitOptions o2 = o;
        o2.lattice = false;
        o2.progress = nullptr;
        FitResult free = fit_example(image, o2);
        // On the top-left square of at most kChoiceSize pixels (psd_distance's bands are relative to
        // Nyquist, so sizes compare): a render of the whole 512 x 512 example would cost seconds. Each
        // path's distance is the mean over kPathChoiceRealisations syntheses (fit.hpp): one synthesis'
        // distance is as noisy as the difference between the paths.
        const int cs = std::min({fc.w, fc.h, kChoiceSize});
        const Plane ex = crop(res.example, 0, 0, cs, cs);
        const double dl = mean_psd_distance(ex, res, path_choice_origins());
        const double df = mean_psd_distance(ex, free, path_choice_origins());
        res.choice_psd_lattice = free.choice_psd_lattice = dl;
        res.choice_psd_lattice_free = free.choice_psd_lattice_free = df;
        std::ostringstream s;
        s << "psd_distance " << dl << " on the lattice path against " << df << " lattice-free (mean of "
          << kPathChoiceRealisations << " syntheses each)";
        if (!(dl < df)) {
            free.lattice = res.lattice;
            free.path_reason = "the lattice path was tried and its synthesis is further from the example's spectrum (" +
                               s.str() + "; " + res.path_reason + ")";
            free.options = o;
            fc.progress("done", 1.0);
            free.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            return free;
        }
        res.path_reason += "; " + s.str();
    } else if (use_lattice) {
        res.path_reason += "; kept without comparing spectra (--path lattice)";
    }
    fc.progress("done", 1.0);
    res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return res;
}

Image synthesize(const FitResult& fit, int width, int height, glm::dvec2 origin) {
    if (!fit.colour) return render_fitted(fit.main.texture, fit.render_scale, width, height, origin, fit.options.threads);
    Image out;
    out.width = width;
    out.height = height;
    out.channels = 3;
    out.pixels.resize(size_t(width) * height * 3);
    for (int c = 0; c < 3; ++c) {
        const Image ch = render_fitted(fit.channels[c].texture, fit.render_scale, width, height, origin,
                                       fit.options.threads);
        for (size_t i = 0; i < size_t(width) * height; ++i) out.pixels[i * 3 + c] = ch.pixels[i];
    }
    return out;
}

std::vector<glm::dvec2> path_choice_origins() {
    std::vector<glm::dvec2> origins;
    for (int i = 0; i < kPathChoiceRealisations; ++i) origins.emplace_back(-3001.0 * i, 1877.0 * i);
    return origins;
}

double mean_psd_distance(const Plane& example, const FitResult& fit, const std::vector<glm::dvec2>& origins) {
    const std::vector<double> example_bands = psd_bands(example);  // once, not once per synthesis
    double sum = 0.0;
    for (const glm::dvec2& origin : origins)
        sum += psd_distance_of_bands(example_bands,
                                     psd_bands(image_luminance(synthesize(fit, example.width, example.height, origin))));
    return sum / static_cast<double>(origins.size());
}

Plane kernel_atlas(const FitResult& fit, int tile) {
    const int GX = fit.options.blocks_x, GY = fit.options.blocks_y, B = fit.block_px;
    Plane atlas(GX * (tile + 1) - 1, GY * (tile + 1) - 1, 0.f);
    const double s = tile / (2.0 * B);  // tile pixels per example pixel
    for (int b = 0; b < GX * GY; ++b) {
        const int bx = b % GX, by = b / GX;
        const double cx = (bx + 0.5) * B, cy = (by + 0.5) * B;
        std::vector<PixelGaussian> gs;
        for (PixelGaussian g : fit.kernels[b]) {
            g.cx = (g.cx - cx) * s + 0.5 * tile;
            g.cy = (g.cy - cy) * s + 0.5 * tile;
            g.pxx /= s * s;
            g.pxy /= s * s;
            g.pyy /= s * s;
            gs.push_back(g);
        }
        Plane t(tile, tile);
        draw_gaussians(gs, t, false);
        for (int j = 0; j < tile; ++j)
            for (int i = 0; i < tile; ++i) atlas(bx * (tile + 1) + i, by * (tile + 1) + j) = t(i, j);
    }
    return atlas;
}

}  // namespace lcsn::fit
