#include "textures.hpp"

#include <algorithm>
#include <cmath>
#include <dirent.h>
#include <stdexcept>

#include "lcsn/asset.hpp"

namespace lcsn::gputest {
namespace {

Gaussian gauss(double amp, double cx, double cy, double sx, double sy, double rot) {
    Gaussian g;
    g.amplitude = amp;
    g.center = {cx, cy};
    g.sigma = {sx, sy};
    g.rotation = rot;
    return g;
}

Kernel kernel(std::vector<Gaussian> g) {
    Kernel k;
    k.gaussians = std::move(g);
    return k;
}

ProfileShape shape(ShapeKind kind, double cx, double cy, double sx, double sy, double rot, double amp, double soft) {
    ProfileShape s;
    s.kind = kind;
    s.center = {cx, cy};
    s.size = {sx, sy};
    s.rotation = rot;
    s.amplitude = amp;
    s.softness = soft;
    return s;
}

SpotLayer poisson_layer(double mean, std::vector<Kernel> kernels) {
    SpotLayer l;
    l.distribution.type = DistributionType::Poisson;
    l.distribution.mean = mean;
    l.kernels = std::move(kernels);
    return l;
}

SpotLayer jittered_layer(int s, double jitter, std::vector<Kernel> kernels) {
    SpotLayer l;
    l.distribution.type = DistributionType::Jittered;
    l.distribution.subdivisions = s;
    l.distribution.jitter = jitter;
    l.kernels = std::move(kernels);
    return l;
}

Texture texture_of(std::vector<Layer> layers, uint32_t seed = 7) {
    Texture t;
    t.name = "test";
    t.seed = seed;
    t.layers = std::move(layers);
    return t;
}

LrpLayer lrp_layer() {
    LrpLayer l;
    LrpStratum a;
    a.cell_size = 8;
    a.cosines = 6;
    a.frequencies = {{{0.11, 0.02}, 1.0}, {{-0.05, 0.13}, 0.7}, {{0.21, -0.17}, 0.5}, {{0.31, 0.05}, 0.3}, {{0.02, 0.38}, 0.2}};
    LrpStratum b;
    b.cell_size = 3;
    b.cosines = 3;
    b.frequencies = {{{0.45, 0.1}, 0.4}, {{-0.3, 0.35}, 0.3}, {{0.12, -0.48}, 0.25}, {{0.6, 0.6}, 0.1}};
    l.strata = {a, b};
    return l;
}

LrpLayer lrp_density_layer() {
    LrpLayer dlrp;
    dlrp.role = LayerRole::Density;
    LrpStratum st;
    st.cell_size = 6;
    st.cosines = 4;
    st.frequencies = {{{0.05, 0.01}, 1.0}, {{-0.02, 0.06}, 0.8}, {{0.07, 0.07}, 0.5}};
    dlrp.strata = {st};
    dlrp.density_map = {0.5, 0.3};
    return dlrp;
}

// Output layer 0 reads a spot density layer (keep test, scale) and an LRP density layer (rotation);
// with `two_outputs`, a second output layer chooses its kernel by the LRP density layer.
Texture density_layers_model(bool two_outputs) {
    const double pi = 3.14159265358979323846;
    const int dspot = two_outputs ? 2 : 1, dlrp = two_outputs ? 3 : 2;
    SpotLayer a = poisson_layer(10, {kernel({gauss(1, 0, 0, 0.12, 0.05, 0)})});
    a.weights = WeightMode::AbsoluteUniform;
    a.density = DensityLayer{dspot};
    a.rotation = {0.0, pi, ParamSource::Layer, dlrp};
    a.scale = {0.6, 1.4, ParamSource::Layer, dspot};
    SpotLayer b = poisson_layer(6, {kernel({gauss(1, 0, 0, 0.05, 0.05, 0)}), kernel({gauss(1, 0, 0, 0.2, 0.05, 0.5)})});
    b.kernel_select.mode = KernelSelectMode::Density;
    b.kernel_select.density = DensityLayer{dlrp};
    b.weight = 0.7;
    SpotLayer dl = poisson_layer(3, {kernel({gauss(1, 0, 0, 0.45, 0.45, 0)})});
    dl.role = LayerRole::Density;
    dl.cell_size = 4;
    dl.density_map = {0.5, 0.45};
    if (two_outputs) return texture_of({a, b, dl, lrp_density_layer()});
    return texture_of({a, dl, lrp_density_layer()});
}

int coarsest_cell(const Texture& t) {
    int c = 1;
    for (const Layer& l : t.layers) {
        if (const auto* s = std::get_if<SpotLayer>(&l)) c = std::max(c, s->cell_size);
        else
            for (const LrpStratum& st : std::get<LrpLayer>(l).strata) c = std::max(c, st.cell_size);
    }
    return c;
}

}  // namespace

TestTexture make_test_texture(const std::string& name, const Texture& model) {
    TestTexture t;
    t.name = name;
    t.model = model;
    t.compiled = compile(model);
    // ~6 cells of the coarsest lattice across the 64-pixel grid (an irrational-looking step so that
    // sample points fall everywhere in the cells).
    t.step = 6.0 * coarsest_cell(model) / 64.0 * 1.0137;
    return t;
}

std::vector<TestTexture> example_textures() {
    const std::string dir = std::string(LCSN_SOURCE_DIR) + "/examples";
    std::vector<std::string> files;
    if (DIR* d = opendir(dir.c_str())) {
        while (dirent* e = readdir(d)) {
            const std::string n = e->d_name;
            if (n.size() > 10 && n.compare(n.size() - 10, 10, ".lcsn.json") == 0) files.push_back(n);
        }
        closedir(d);
    }
    std::sort(files.begin(), files.end());
    if (files.empty()) throw std::runtime_error("no examples/*.lcsn.json in " + dir);
    std::vector<TestTexture> out;
    for (const std::string& f : files) out.push_back(make_test_texture(f.substr(0, f.size() - 10), load_asset(dir + "/" + f)));
    return out;
}

std::vector<TestTexture> targeted_textures() {
    std::vector<std::pair<std::string, Texture>> m;
    const double pi = 3.14159265358979323846;

    {  // Jittered, one impulse per cell, signed uniform weights.
        SpotLayer l = jittered_layer(1, 1.0, {kernel({gauss(1, 0, 0, 0.2, 0.12, 0.3)})});
        m.emplace_back("jittered-basic", texture_of({l}));
    }
    {  // Jittered 3x3 sub-cells, half jitter, signed binary weights, cell size 4, coarse cut-off.
        SpotLayer l = jittered_layer(3, 0.5, {kernel({gauss(1, 0.05, 0, 0.08, 0.05, 0.9), gauss(-0.6, -0.06, 0.02, 0.04, 0.07, 0)})});
        l.cell_size = 4;
        l.weights = WeightMode::SignedBinary;
        l.cutoff = 1e-2;
        m.emplace_back("jittered-3x3-binary-cell4", texture_of({l}));
    }
    {  // A regular lattice: no jitter, constant weights.
        SpotLayer l = jittered_layer(4, 0.0, {kernel({gauss(1, 0, 0, 0.05, 0.05, 0)})});
        l.weights = WeightMode::Constant;
        m.emplace_back("lattice-constant-weights", texture_of({l}));
    }
    {  // Poisson with a constant density and absolute weights (Eq. 5).
        SpotLayer l = poisson_layer(30, {kernel({gauss(1, 0, 0, 0.1, 0.1, 0), gauss(0.5, 0.12, 0, 0.05, 0.08, 0.4),
                                                 gauss(0.3, -0.1, 0.1, 0.06, 0.06, 0)})});
        l.weights = WeightMode::AbsoluteUniform;
        l.density = DensityConstant{0.6};
        m.emplace_back("poisson-constant-density", texture_of({l}));
    }
    {  // A large Poisson mean: a long inverse-CDF table and its binary search.
        SpotLayer l = poisson_layer(200, {kernel({gauss(1, 0, 0, 0.04, 0.03, 0.2)})});
        m.emplace_back("poisson-mean-200", texture_of({l}));
    }
    {  // Periodic profile density: ellipse, box and stripe shapes, hard and soft edges, rotations.
        SpotLayer l = poisson_layer(12, {kernel({gauss(1, 0, 0, 0.07, 0.07, 0)})});
        l.weights = WeightMode::AbsoluteUniform;
        DensityProfile p;
        p.period = {3, 2};
        p.base = 0.1;
        p.shapes = {shape(ShapeKind::Ellipse, 1.0, 1.0, 0.6, 0.3, 0.4, 0.8, 0.5),
                    shape(ShapeKind::Box, 2.2, 0.5, 0.3, 0.2, -0.3, 0.7, 0.0),
                    shape(ShapeKind::Stripe, 0.5, 0.5, 0.15, 0.15, 1.0, -0.3, 1.0)};
        l.density = p;
        m.emplace_back("profile-density", texture_of({l}));
    }
    {  // The impulse window (docs/model.md section 3): a profile with base 0 whose shapes all lie in
       // x [0.58, 0.95], y [0.1, 0.41] of their cells (one of them negative), cell size 2, and a kernel
       // reaching past the cell, so the window's draws and its cell ranges are both exercised.
        SpotLayer l = poisson_layer(40, {kernel({gauss(1, 0, 0, 0.12, 0.08, 0.5)})});
        l.cell_size = 2;
        l.weights = WeightMode::AbsoluteUniform;
        DensityProfile p;
        p.period = {3, 2};
        p.base = 0.0;
        p.shapes = {shape(ShapeKind::Ellipse, 0.75, 0.3, 0.15, 0.1, 0.3, 1.0, 0.4),
                    shape(ShapeKind::Box, 1.8, 1.25, 0.1, 0.12, -0.5, 0.9, 0.2),
                    shape(ShapeKind::Ellipse, 2.75, 1.3, 0.08, 0.08, 0.0, 1.0, 0.0),
                    shape(ShapeKind::Ellipse, 0.8, 0.3, 0.05, 0.05, 0.0, -0.7, 0.5)};
        l.density = p;
        m.emplace_back("profile-density-window", texture_of({l}));
    }
    {  // Image profile density (bilinear, periodic), jittered 2x2.
        SpotLayer l = jittered_layer(2, 1.0, {kernel({gauss(1, 0, 0, 0.09, 0.06, 0.7)})});
        l.weights = WeightMode::AbsoluteUniform;
        DensityImage im;
        im.period = {2, 3};
        im.size = {5, 3};
        for (int i = 0; i < 15; ++i) im.values.push_back(std::fmod(0.37 * i * i + 0.11, 1.0));
        l.density = im;
        m.emplace_back("image-density", texture_of({l}));
    }
    {  // Kernel per cell from a 2x2 grid, cell size 2.
        SpotLayer l = jittered_layer(1, 1.0, {kernel({gauss(1, 0, 0, 0.2, 0.05, 0)}), kernel({gauss(1, 0, 0, 0.05, 0.2, 0)}),
                                              kernel({gauss(1, 0, 0, 0.12, 0.12, 0), gauss(-1, 0, 0, 0.06, 0.06, 0)}),
                                              kernel({gauss(1, 0.1, 0.1, 0.08, 0.08, 0), gauss(1, -0.1, -0.1, 0.08, 0.08, 0)})});
        l.cell_size = 2;
        l.kernel_select.mode = KernelSelectMode::Cell;
        l.kernel_select.grid = {2, 2};
        m.emplace_back("select-cell-grid", texture_of({l}));
    }
    {  // Kernel at random among 5 kernels of 1, 2, 5, 8 and 9 Gaussians (odd counts: pair padding).
        std::vector<Kernel> ks;
        for (int n : {1, 2, 5, 8, 9}) {
            std::vector<Gaussian> g;
            for (int i = 0; i < n; ++i)
                g.push_back(gauss(1.0 - 0.15 * i, 0.1 * std::cos(i * 1.3), 0.1 * std::sin(i * 1.7), 0.03 + 0.01 * i, 0.05, 0.4 * i));
            ks.push_back(kernel(g));
        }
        SpotLayer l = poisson_layer(6, ks);
        l.kernel_select.mode = KernelSelectMode::Random;
        l.cutoff = 1e-4;
        m.emplace_back("select-random-multi-gaussian", texture_of({l}));
    }
    {  // Kernel by a density test against a profile (Fig. 8's test, with a profile source).
        SpotLayer l = poisson_layer(8, {kernel({gauss(1, 0, 0, 0.06, 0.06, 0)}), kernel({gauss(1, 0, 0, 0.2, 0.04, 0.8)})});
        l.weights = WeightMode::AbsoluteUniform;
        l.kernel_select.mode = KernelSelectMode::Density;
        DensityProfile p;
        p.period = {4, 4};
        p.shapes = {shape(ShapeKind::Ellipse, 2, 2, 1.5, 1.0, 0.2, 1.0, 0.8)};
        l.kernel_select.density = p;
        m.emplace_back("select-density-profile", texture_of({l}));
    }
    {  // Random rotation and scale per impulse.
        SpotLayer l = poisson_layer(5, {kernel({gauss(1, 0.05, 0, 0.15, 0.04, 0), gauss(-0.5, -0.08, 0, 0.05, 0.05, 0)})});
        l.rotation = {0.0, 2 * pi, ParamSource::Random, -1};
        l.scale = {0.5, 1.5, ParamSource::Random, -1};
        m.emplace_back("rotation-scale-random", texture_of({l}));
    }
    {  // Global density fields: a spot density layer drives the keep test and the scale, an LRP
       // density layer the rotation (both read at every impulse).
        m.emplace_back("density-layers", density_layers_model(false));
    }
    {  // Kernel choice by the density test against an LRP density layer.
        SpotLayer b = poisson_layer(6, {kernel({gauss(1, 0, 0, 0.05, 0.05, 0)}), kernel({gauss(1, 0, 0, 0.2, 0.05, 0.5)})});
        b.kernel_select.mode = KernelSelectMode::Density;
        b.kernel_select.density = DensityLayer{1};
        m.emplace_back("density-layer-kernel-select", texture_of({b, lrp_density_layer()}));
    }
    {  // The baked density mode (docs/model.md section 5): a spot density layer (cell 4) baked with
       // period 4 x 3 cells at 5 texels per cell drives the keep test of a cell-2 layer (the grid read as
       // an image density of period 8 x 6 reader cells) and the kernel choice of a cell-1 layer.
        SpotLayer a = poisson_layer(6, {kernel({gauss(1, 0, 0, 0.15, 0.06, 0.4)})});
        a.cell_size = 2;
        a.weights = WeightMode::AbsoluteUniform;
        a.density = DensityLayer{2};
        SpotLayer b = poisson_layer(5, {kernel({gauss(1, 0, 0, 0.1, 0.1, 0)}), kernel({gauss(1, 0, 0, 0.28, 0.05, 0.8)})});
        b.weights = WeightMode::AbsoluteUniform;
        b.kernel_select.mode = KernelSelectMode::Density;
        b.kernel_select.density = DensityLayer{2};
        b.weight = 0.8;
        SpotLayer dl = poisson_layer(3, {kernel({gauss(1, 0, 0, 0.45, 0.45, 0)})});
        dl.role = LayerRole::Density;
        dl.cell_size = 4;
        dl.density_map = {0.5, 0.45};
        dl.bake.period = {4, 3};
        dl.bake.texels_per_cell = 5;
        m.emplace_back("density-layer-baked", texture_of({a, b, dl}));
    }
    {  // The cosine LRP layer, two strata.
        m.emplace_back("lrp-two-strata", texture_of({lrp_layer()}));
    }
    {  // Tileable: spot (cell 2, profile density) + LRP (cells 8 and 4), period 24 x 16.
        SpotLayer l = jittered_layer(2, 1.0, {kernel({gauss(1, 0, 0, 0.15, 0.1, 0.3)})});
        l.cell_size = 2;
        DensityProfile p;
        p.period = {3, 2};
        p.base = 0.3;
        p.shapes = {shape(ShapeKind::Ellipse, 1.5, 1.0, 1.0, 0.6, 0.0, 0.6, 0.5)};
        l.density = p;
        LrpLayer lr = lrp_layer();
        lr.strata[1].cell_size = 4;
        lr.weight = 0.5;
        Texture t = texture_of({l, lr});
        t.tile_period = {24, 16};
        m.emplace_back("tileable", t);
    }
    {  // Several output layers with weights, a clamped output.
        SpotLayer a = poisson_layer(4, {kernel({gauss(1, 0, 0, 0.2, 0.2, 0)})});
        SpotLayer b = jittered_layer(2, 0.8, {kernel({gauss(1, 0, 0, 0.06, 0.15, 1.2)})});
        b.weight = 0.5;
        b.seed = 99;
        Texture t = texture_of({a, b});
        t.output.amplitude = 0.4;
        t.output.clamp = true;
        m.emplace_back("composite-clamped", t);
    }
    {  // Affine lattice (docs/model.md section 1): rotated and sheared, g = M p / 8 with M = [[5, -3], [2, 4]]
       // (det 26), jittered 2x2, kernel per cell from a 2x1 grid and a profile density in layer coordinates.
        SpotLayer l = jittered_layer(2, 0.7, {kernel({gauss(1, 0.05, 0, 0.15, 0.06, 0.3)}), kernel({gauss(-0.8, 0, 0, 0.08, 0.12, 0)})});
        l.cell_size = 8;
        l.lattice = {5, -3, 2, 4};
        l.kernel_select.mode = KernelSelectMode::Cell;
        l.kernel_select.grid = {2, 1};
        DensityProfile p;
        p.period = {3, 2};
        p.base = 0.2;
        p.shapes = {shape(ShapeKind::Ellipse, 1.0, 1.0, 0.8, 0.5, 0.3, 1.0, 0.5)};
        l.density = p;
        m.emplace_back("affine-lattice-rotated-sheared", texture_of({l}));
    }
    {  // Affine lattice with cell size 1 and a negative entry, Poisson impulses, random rotation.
        SpotLayer l = poisson_layer(3, {kernel({gauss(1, 0, 0, 0.2, 0.07, 0.2), gauss(0.4, 0.1, 0.05, 0.05, 0.05, 0)})});
        l.lattice = {1, 1, -1, 2};
        l.rotation = {0.0, 2 * pi, ParamSource::Random, -1};
        m.emplace_back("affine-lattice-poisson", texture_of({l}));
    }
    {  // Large cells (1000 texture units), negative and far coordinates: integer floor division.
        SpotLayer l = poisson_layer(4, {kernel({gauss(1, 0, 0, 0.3, 0.2, 0.5)})});
        l.cell_size = 1000;
        m.emplace_back("large-cells", texture_of({l}));
    }
    std::vector<TestTexture> out;
    for (auto& [name, model] : m) {
        validate(model, name);
        out.push_back(make_test_texture(name, model));
    }
    return out;
}

std::vector<TestTexture> driver_issue_textures() {
    Texture t = density_layers_model(true);
    validate(t, "density-layers-two-outputs");
    return {make_test_texture("density-layers-two-outputs", t)};
}

std::vector<TestTexture> all_textures() {
    std::vector<TestTexture> a = example_textures();
    std::vector<TestTexture> b = targeted_textures();
    a.insert(a.end(), b.begin(), b.end());
    return a;
}

}  // namespace lcsn::gputest
