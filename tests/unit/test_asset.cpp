// Asset format v1 (docs/asset-format.md): exact round trips, defaults from model.hpp, one failing
// asset per validation rule, malformed files, and atomic saving.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "lcsn/asset.hpp"
#include "lcsn/compiled.hpp"
#include "../common/test_files.hpp"

using namespace lcsn;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

// ---- Field-by-field model comparison (doubles bit for bit, so -0.0 != 0.0). ----

uint64_t bits(double x) {
    uint64_t u;
    std::memcpy(&u, &x, sizeof u);
    return u;
}

#define SAME_D(a, b) EXPECT_EQ(bits(a), bits(b)) << where << ": " #a " " << (a) << " vs " << (b)
#define SAME(a, b) EXPECT_EQ(a, b) << where << ": " #a

void same(const glm::dvec2& a, const glm::dvec2& b, const std::string& where) {
    SAME_D(a.x, b.x);
    SAME_D(a.y, b.y);
}

void same(const DensitySource& a, const DensitySource& b, const std::string& where) {
    ASSERT_EQ(a.index(), b.index()) << where;
    if (const auto* x = std::get_if<DensityConstant>(&a)) {
        SAME_D(x->value, std::get<DensityConstant>(b).value);
    } else if (const auto* x = std::get_if<DensityProfile>(&a)) {
        const auto& y = std::get<DensityProfile>(b);
        SAME(x->period, y.period);
        SAME_D(x->base, y.base);
        ASSERT_EQ(x->shapes.size(), y.shapes.size()) << where;
        for (size_t i = 0; i < x->shapes.size(); ++i) {
            const ProfileShape &s = x->shapes[i], &t = y.shapes[i];
            SAME(s.kind, t.kind);
            same(s.center, t.center, where + ".center");
            same(s.size, t.size, where + ".size");
            SAME_D(s.rotation, t.rotation);
            SAME_D(s.amplitude, t.amplitude);
            SAME_D(s.softness, t.softness);
        }
    } else if (const auto* x = std::get_if<DensityImage>(&a)) {
        const auto& y = std::get<DensityImage>(b);
        SAME(x->period, y.period);
        SAME(x->size, y.size);
        SAME(x->file, y.file);
        ASSERT_EQ(x->values.size(), y.values.size()) << where;
        for (size_t i = 0; i < x->values.size(); ++i) SAME_D(x->values[i], y.values[i]);
    } else if (const auto* x = std::get_if<DensityLayer>(&a)) {
        SAME(x->layer, std::get<DensityLayer>(b).layer);
    }
}

void same(const ImpulseParam& a, const ImpulseParam& b, const std::string& where) {
    SAME_D(a.min, b.min);
    SAME_D(a.max, b.max);
    SAME(a.source, b.source);
    SAME(a.layer, b.layer);
}

void same(const DensityMap& a, const DensityMap& b, const std::string& where) {
    SAME_D(a.mid, b.mid);
    SAME_D(a.amplitude, b.amplitude);
}

void same(const SpotLayer& a, const SpotLayer& b, const std::string& where) {
    SAME(a.name, b.name);
    SAME(a.role, b.role);
    SAME_D(a.weight, b.weight);
    SAME(a.seed, b.seed);
    SAME(a.cell_size, b.cell_size);
    SAME(a.lattice, b.lattice);
    SAME_D(a.cutoff, b.cutoff);
    SAME(a.distribution.type, b.distribution.type);
    SAME(a.distribution.subdivisions, b.distribution.subdivisions);
    SAME_D(a.distribution.jitter, b.distribution.jitter);
    SAME_D(a.distribution.mean, b.distribution.mean);
    SAME(a.weights, b.weights);
    same(a.density, b.density, where + ".density");
    SAME(a.kernel_select.mode, b.kernel_select.mode);
    SAME(a.kernel_select.grid, b.kernel_select.grid);
    same(a.kernel_select.density, b.kernel_select.density, where + ".kernel_select.density");
    same(a.rotation, b.rotation, where + ".rotation");
    same(a.scale, b.scale, where + ".scale");
    same(a.density_map, b.density_map, where + ".density_map");
    ASSERT_EQ(a.kernels.size(), b.kernels.size()) << where;
    for (size_t k = 0; k < a.kernels.size(); ++k) {
        ASSERT_EQ(a.kernels[k].gaussians.size(), b.kernels[k].gaussians.size()) << where;
        for (size_t i = 0; i < a.kernels[k].gaussians.size(); ++i) {
            const Gaussian &g = a.kernels[k].gaussians[i], &h = b.kernels[k].gaussians[i];
            SAME_D(g.amplitude, h.amplitude);
            same(g.center, h.center, where + ".center");
            same(g.sigma, h.sigma, where + ".sigma");
            SAME_D(g.rotation, h.rotation);
        }
    }
}

void same(const LrpLayer& a, const LrpLayer& b, const std::string& where) {
    SAME(a.name, b.name);
    SAME(a.role, b.role);
    SAME_D(a.weight, b.weight);
    SAME(a.seed, b.seed);
    same(a.density_map, b.density_map, where + ".density_map");
    ASSERT_EQ(a.strata.size(), b.strata.size()) << where;
    for (size_t s = 0; s < a.strata.size(); ++s) {
        SAME(a.strata[s].cell_size, b.strata[s].cell_size);
        SAME(a.strata[s].cosines, b.strata[s].cosines);
        ASSERT_EQ(a.strata[s].frequencies.size(), b.strata[s].frequencies.size()) << where;
        for (size_t i = 0; i < a.strata[s].frequencies.size(); ++i) {
            same(a.strata[s].frequencies[i].f, b.strata[s].frequencies[i].f, where + ".f");
            SAME_D(a.strata[s].frequencies[i].amplitude, b.strata[s].frequencies[i].amplitude);
        }
    }
}

void same(const Texture& a, const Texture& b) {
    const std::string where = "texture";
    SAME(a.version, b.version);
    SAME(a.name, b.name);
    SAME(a.description, b.description);
    SAME(a.seed, b.seed);
    SAME(a.tile_period, b.tile_period);
    ASSERT_EQ(a.render_scale.has_value(), b.render_scale.has_value());
    if (a.render_scale) SAME_D(*a.render_scale, *b.render_scale);
    SAME_D(a.output.mid, b.output.mid);
    SAME_D(a.output.amplitude, b.output.amplitude);
    SAME(a.output.clamp, b.output.clamp);
    ASSERT_EQ(a.layers.size(), b.layers.size());
    for (size_t i = 0; i < a.layers.size(); ++i) {
        const std::string w = "layers[" + std::to_string(i) + "]";
        ASSERT_EQ(a.layers[i].index(), b.layers[i].index()) << w;
        if (const auto* s = std::get_if<SpotLayer>(&a.layers[i])) same(*s, std::get<SpotLayer>(b.layers[i]), w);
        else same(std::get<LrpLayer>(a.layers[i]), std::get<LrpLayer>(b.layers[i]), w);
    }
}

Gaussian gauss(double amp, glm::dvec2 c, glm::dvec2 s, double rot) {
    Gaussian g;
    g.amplitude = amp;
    g.center = c;
    g.sigma = s;
    g.rotation = rot;
    return g;
}

// Every layer, density and kernel-selection type, with values that do not print exactly.
Texture rich_texture() {
    Texture t;
    t.name = "rich \"quoted\" \u00e9";
    t.description = "line 1\nline 2\ttab";
    t.seed = 4294967295u;
    t.tile_period = {16, 8};
    t.render_scale = 0.1;
    t.output.mid = 0.1;
    t.output.amplitude = 1.0 / 3.0;
    t.output.clamp = true;

    SpotLayer a;  // cell selection, profile density, rotation from a density layer
    a.name = "bricks";
    a.weight = 0.1;
    a.seed = 7;
    a.cell_size = 2;
    a.cutoff = 1e-5;
    a.distribution.subdivisions = 2;
    a.distribution.jitter = 1.0 / 3.0;
    a.weights = WeightMode::SignedBinary;
    DensityProfile prof;
    prof.period = {4, 2};
    prof.base = 0.1;
    ProfileShape e, b, s;
    e.center = {1.0 / 3.0, 0.1};
    e.size = {1.0e-4 + 1e-9, 0.7};
    e.rotation = -0.0;
    e.amplitude = -1.0 / 3.0;
    b.kind = ShapeKind::Box;
    b.center = {4.0, 2.0};
    b.softness = 0.0;
    s.kind = ShapeKind::Stripe;
    s.size = {0.05, 1.0};
    s.rotation = 3.141592653589793;
    s.softness = 1.0;
    prof.shapes = {e, b, s};
    a.density = prof;
    a.kernel_select.mode = KernelSelectMode::Cell;
    a.kernel_select.grid = {2, 1};
    a.rotation = {-0.1, 1.0 / 3.0, ParamSource::Layer, 3};
    a.scale = {0.5, 1.0 / 3.0 + 1.0, ParamSource::Random, -1};
    a.kernels.resize(2);
    a.kernels[0].gaussians = {gauss(1e-7, {0.1, -1.0 / 3.0}, {0.1, 0.2}, 0.3),
                              gauss(-2.5, {0.0, 0.0}, {1e-4, 1.0 / 30.0}, -1e-7)};
    a.kernels[1].gaussians = {gauss(1.0, {-0.25, 0.25}, {0.15, 0.15}, 0.0)};

    SpotLayer p;  // Poisson, image density, density-selected kernels
    p.name = "poisson";
    p.cell_size = 1;
    p.distribution.type = DistributionType::Poisson;
    p.distribution.mean = 10.0 / 3.0;
    p.weights = WeightMode::AbsoluteUniform;
    DensityImage img;
    img.period = {2, 2};
    img.size = {3, 2};
    img.values = {0.0, 0.1, 1.0 / 3.0, 1.0, 1e-7, 0.5};
    p.density = img;
    p.kernel_select.mode = KernelSelectMode::Density;
    DensityConstant half;
    half.value = 1.0 / 3.0;
    p.kernel_select.density = half;
    p.kernels.resize(2);
    p.kernels[0].gaussians = {gauss(1.0, {0.0, 0.0}, {0.2, 0.1}, 1.0)};
    p.kernels[1].gaussians = {gauss(0.5, {0.1, 0.1}, {0.1, 0.3}, 2.0)};

    SpotLayer r;  // random selection, density from a density layer, constant weights
    r.name = "random";
    r.weight = 1.0 / 3.0;
    r.weights = WeightMode::Constant;
    r.density = DensityLayer{3};
    r.kernel_select.mode = KernelSelectMode::Random;
    r.kernel_select.grid = {3, 1};
    r.scale = {0.25, 2.0, ParamSource::Layer, 5};
    r.kernels.resize(3);
    for (Kernel& k : r.kernels) k.gaussians = {gauss(1.0, {0.0, 0.0}, {0.1, 0.1}, 0.0)};

    SpotLayer d;  // density-role spot layer
    d.name = "mask";
    d.role = LayerRole::Density;
    d.weight = 0.0;
    d.cell_size = 4;
    d.density_map = {0.4, 1.0 / 3.0};
    d.density = DensityConstant{};
    d.kernels.resize(1);
    d.kernels[0].gaussians = {gauss(1.0, {0.0, 0.0}, {0.3, 0.3}, 0.0)};

    LrpLayer l;
    l.name = "grain";
    l.weight = 0.25;
    l.seed = 123456;
    LrpStratum s1, s2;
    s1.cell_size = 4;
    s1.cosines = 3;
    s1.frequencies = {{{0.1, -1.0 / 3.0}, 1.0}, {{1e-7, 0.0}, 0.0}};
    s2.cell_size = 8;
    s2.cosines = 64;
    s2.frequencies = {{{0.05, 0.05}, 1.0 / 3.0}};
    l.strata = {s1, s2};

    LrpLayer ld;
    ld.name = "lrp mask";
    ld.role = LayerRole::Density;
    ld.density_map = {1.0, 0.0};
    LrpStratum s3;
    s3.frequencies = {{{0.125, 0.0}, 1.0}};
    ld.strata = {s3};

    t.layers = {a, p, r, d, l, ld};
    return t;
}

// A small valid asset for the table of bad ones: two output spot layers, a density spot layer, an LRP.
const char* kBase = R"({
  "format": "lcsn", "version": 1, "name": "base", "seed": 3,
  "layers": [
    { "type": "spot", "kernels": [ { "gaussians": [ { "sigma": [0.2, 0.2] } ] } ] },
    { "type": "spot", "role": "density", "kernels": [ { "gaussians": [ {} ] } ] },
    { "type": "lrp", "strata": [ { "frequencies": [ { "f": [0.1, 0] } ] } ] },
    { "type": "spot", "kernel_select": { "mode": "random" }, "kernels": [ { "gaussians": [ {} ] }, { "gaussians": [ {} ] } ] }
  ]
})";

json base() { return json::parse(kBase); }

struct BadCase {
    const char* name;
    std::function<void(json&)> mutate;
    const char* path;
    const char* fragment;
};

json profile(json shapes = json::array()) {
    return {{"type", "profile"}, {"period", {2, 2}}, {"shapes", shapes}};
}
json many(size_t n, const json& v) { return json(std::vector<json>(n, v)); }

using lcsn::test::TempDir;

void write_text(const fs::path& p, const std::string& text) {
    std::ofstream out(p, std::ios::binary);
    out << text;
}
std::string read_text(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

// Runs `f`, expecting an AssetError; returns it (a default one after a test failure).
AssetError expect_error(const std::function<void()>& f) {
    try {
        f();
    } catch (const AssetError& e) {
        return e;
    } catch (const std::exception& e) {
        ADD_FAILURE() << "not an AssetError: " << e.what();
        return AssetError("", "", "");
    }
    ADD_FAILURE() << "no error thrown";
    return AssetError("", "", "");
}

}  // namespace

TEST(Asset, RoundTripIsExact) {
    const Texture t = rich_texture();
    ASSERT_NO_THROW(validate(t, "rich"));
    const std::string text = to_json(t);
    const Texture u = parse_asset(text, "rich.lcsn.json");
    same(t, u);
    EXPECT_EQ(to_json(u), text);
    // Doubles written in shortest round-trip form.
    EXPECT_NE(text.find("0.3333333333333333"), std::string::npos);
    EXPECT_NE(text.find("1e-07"), std::string::npos);
    EXPECT_NE(text.find("-0.0"), std::string::npos);
    // Every field is written, defaults included.
    const json j = json::parse(text);
    EXPECT_EQ(j["layers"][0]["distribution"].size(), 4u);
    EXPECT_TRUE(j["layers"][2]["kernel_select"]["density"].is_null());
    EXPECT_EQ(j["layers"][3]["rotation"]["source"], "random");
    EXPECT_EQ(j["layers"][0]["density"]["shapes"][1]["shape"], "box");
    EXPECT_EQ(j["layers"][1]["weights"], "absolute_uniform");
    EXPECT_EQ(j["format"], "lcsn");
    EXPECT_EQ(j["version"], 1);
}

TEST(Asset, RichAssetCompiles) {
    // A validated model must be accepted by the compiler (limits agree), Poisson's extreme mean included.
    Texture t = rich_texture();
    EXPECT_NO_THROW(compile(t));
    std::get<SpotLayer>(t.layers[1]).distribution.mean = limits::kMaxPoissonMean;
    ASSERT_NO_THROW(validate(t));
    EXPECT_NO_THROW(compile(t));
}

TEST(Asset, SaveLoadSaveIsIdentical) {
    TempDir dir("roundtrip");
    const std::string path = (dir.path / "rich.lcsn.json").string();
    const Texture t = rich_texture();
    save_asset(t, path);
    const Texture u = load_asset(path);
    same(t, u);
    const std::string first = read_text(path);
    save_asset(u, path);
    EXPECT_EQ(read_text(path), first);
    same(load_asset(path), t);
    EXPECT_EQ(dir.names(), std::vector<std::string>{"rich.lcsn.json"});  // no temporary left
}

TEST(Asset, MinimalAssetTakesModelDefaults) {
    const Texture t =
        parse_asset(R"({"format":"lcsn","version":1,"layers":[{"type":"spot","kernels":[{"gaussians":[{}]}]}]})");
    Texture expected;
    SpotLayer layer;
    layer.kernels.resize(1);
    layer.kernels[0].gaussians.resize(1);
    expected.layers = {layer};
    same(t, expected);
    // And an LRP layer with one default frequency.
    const Texture u = parse_asset(
        R"({"format":"lcsn","version":1,"layers":[{"type":"lrp","strata":[{"frequencies":[{"f":[1,0]}]}]}]})");
    LrpLayer lrp;
    lrp.strata.resize(1);
    lrp.strata[0].frequencies.resize(1);
    lrp.strata[0].frequencies[0].f = {1.0, 0.0};
    expected.layers = {lrp};
    same(u, expected);
}

// render_scale is optional: an asset without it reads and writes without it (other assets unchanged);
// one with it round-trips exactly.
TEST(Asset, RenderScaleIsOptional) {
    const Texture t = parse_asset(kBase, "base.lcsn.json");
    EXPECT_FALSE(t.render_scale.has_value());
    EXPECT_EQ(to_json(t).find("render_scale"), std::string::npos);
    json j = json::parse(std::string(kBase));
    j["render_scale"] = 0.125;
    const Texture u = parse_asset(j.dump(), "scaled.lcsn.json");
    ASSERT_TRUE(u.render_scale.has_value());
    EXPECT_EQ(*u.render_scale, 0.125);
    EXPECT_EQ(json::parse(to_json(u))["render_scale"], 0.125);
    same(parse_asset(to_json(u), "again.lcsn.json"), u);
}

// The affine lattice: written only when not the identity (other assets unchanged), round-trips exactly.
TEST(Asset, LatticeIsOptional) {
    const Texture t = parse_asset(kBase, "base.lcsn.json");
    EXPECT_EQ(to_json(t).find("lattice"), std::string::npos);
    json j = json::parse(std::string(kBase));
    j["layers"][0]["lattice"] = {{3, -1}, {1, 2}};
    const Texture u = parse_asset(j.dump(), "lattice.lcsn.json");
    EXPECT_EQ(std::get<SpotLayer>(u.layers[0]).lattice, (std::array<int, 4>{3, -1, 1, 2}));
    EXPECT_EQ(json::parse(to_json(u))["layers"][0]["lattice"], json({{3, -1}, {1, 2}}));
    same(parse_asset(to_json(u), "again.lcsn.json"), u);
    j["layers"][0]["lattice"] = {{1, 0}, {0, 1}};  // the identity, given explicitly: not written back
    EXPECT_EQ(to_json(parse_asset(j.dump(), "id.lcsn.json")).find("lattice"), std::string::npos);
}

TEST(Asset, BaseOfTheBadTableIsValid) { EXPECT_NO_THROW(parse_asset(kBase, "base.lcsn.json")); }

TEST(Asset, EachRuleHasItsError) {
    const json g1 = {{"gaussians", {json::object()}}};
    const std::vector<BadCase> cases = {
        // Whole file, structure, JSON types.
        {"root not object", [](json& j) { j = json::array({1, 2}); }, "", "must be a JSON object"},
        {"format missing", [](json& j) { j.erase("format"); }, "format", "missing"},
        {"format wrong", [](json& j) { j["format"] = "lcsm"; }, "format", "\"lcsm\" must be \"lcsn\""},
        {"version missing", [](json& j) { j.erase("version"); }, "version", "missing"},
        {"version 1.5", [](json& j) { j["version"] = 1.5; }, "version", "1.5 must be a positive integer"},
        {"version -1", [](json& j) { j["version"] = -1; }, "version", "-1 must be a positive integer"},
        {"unknown top key", [](json& j) { j["colour"] = 1; }, "colour", "unknown key; allowed keys here: format, version"},
        {"typo in distribution", [](json& j) { j["layers"][0]["distribution"] = {{"subdivison", 2}}; },
         "layers[0].distribution.subdivison", "allowed keys here: type, subdivisions, jitter, mean"},
        {"spot key on lrp", [](json& j) { j["layers"][2]["cell_size"] = 2; }, "layers[2].cell_size",
         "allowed keys here: type, name, role, weight, seed, density_map, strata"},
        {"unknown gaussian key", [](json& j) { j["layers"][0]["kernels"][0]["gaussians"][0]["sigmaa"] = 1; },
         "layers[0].kernels[0].gaussians[0].sigmaa", "unknown key"},
        {"name not string", [](json& j) { j["name"] = 5; }, "name", "5 must be a string"},
        {"seed negative", [](json& j) { j["seed"] = -1; }, "seed", "-1 must be an integer in 0..4294967295"},
        {"seed too big", [](json& j) { j["layers"][0]["seed"] = 4294967296LL; }, "layers[0].seed", "0..4294967295"},
        {"weight string", [](json& j) { j["layers"][0]["weight"] = "1"; }, "layers[0].weight", "\"1\" must be a number"},
        {"weight null", [](json& j) { j["layers"][0]["weight"] = nullptr; }, "layers[0].weight", "null must be a number"},
        {"clamp not bool", [](json& j) { j["output"] = {{"clamp", 1}}; }, "output.clamp", "1 must be true or false"},
        {"output mid string", [](json& j) { j["output"] = {{"mid", "x"}}; }, "output.mid", "must be a number"},
        {"output not object", [](json& j) { j["output"] = 0.5; }, "output", "0.5 must be an object"},
        {"layers not array", [](json& j) { j["layers"] = json::object(); }, "layers", "must be an array"},
        {"layer not object", [](json& j) { j["layers"][1] = 3; }, "layers[1]", "3 must be an object"},
        {"layer type missing", [](json& j) { j["layers"][0].erase("type"); }, "layers[0].type",
         "missing; must be one of spot, lrp"},
        {"layer type unknown", [](json& j) { j["layers"][0]["type"] = "gabor"; }, "layers[0].type",
         "\"gabor\" must be one of spot, lrp"},
        {"role unknown", [](json& j) { j["layers"][0]["role"] = "mask"; }, "layers[0].role",
         "\"mask\" must be one of output, density"},
        {"weights unknown", [](json& j) { j["layers"][0]["weights"] = "signed"; }, "layers[0].weights",
         "must be one of signed_uniform, signed_binary, absolute_uniform, constant"},
        {"kernel not object", [](json& j) { j["layers"][0]["kernels"][0] = json::array(); }, "layers[0].kernels[0]",
         "must be an object"},
        {"center one number", [](json& j) { j["layers"][0]["kernels"][0]["gaussians"][0]["center"] = {1}; },
         "layers[0].kernels[0].gaussians[0].center", "must be an array of 2 numbers"},
        {"center string item", [](json& j) { j["layers"][0]["kernels"][0]["gaussians"][0]["center"] = {0, "a"}; },
         "layers[0].kernels[0].gaussians[0].center[1]", "must be a number"},
        {"cell_size 1.5", [](json& j) { j["layers"][0]["cell_size"] = 1.5; }, "layers[0].cell_size",
         "1.5 must be an integer"},
        {"cell_size huge", [](json& j) { j["layers"][0]["cell_size"] = 1e12; }, "layers[0].cell_size", "out of range"},
        {"grid 1.5", [](json& j) { j["layers"][0]["kernel_select"] = {{"grid", {1.5, 1}}}; },
         "layers[0].kernel_select.grid[0]", "1.5 must be an integer"},
        // Texture.
        {"no layers", [](json& j) { j["layers"] = json::array(); }, "layers", "0 layers; must have 1..16"},
        {"17 layers", [](json& j) { for (int i = 0; i < 13; ++i) j["layers"].push_back(j["layers"][0]); }, "layers",
         "17 layers; must have 1..16"},
        {"no output weight", [](json& j) { j["layers"][0]["weight"] = 0; j["layers"][2]["weight"] = 0;
                                           j["layers"][3]["role"] = "density"; },
         "layers", "no layer has role \"output\" and weight > 0"},
        {"weight negative", [](json& j) { j["layers"][2]["weight"] = -1; }, "layers[2].weight", "-1 must be >= 0"},
        {"lattice degenerate", [](json& j) { j["layers"][0]["lattice"] = {{2, 4}, {1, 2}}; }, "layers[0].lattice",
         "[[2, 4], [1, 2]] is degenerate (determinant 0)"},
        {"lattice entry too large", [](json& j) { j["layers"][0]["lattice"] = {{65, 0}, {0, 1}}; },
         "layers[0].lattice[0][0]", "65 must be in -64..64"},
        {"lattice not a matrix", [](json& j) { j["layers"][0]["lattice"] = {1, 0, 0, 1}; }, "layers[0].lattice",
         "must be an array of 2 rows"},
        {"lattice fraction", [](json& j) { j["layers"][0]["lattice"] = {{1.5, 0}, {0, 1}}; }, "layers[0].lattice[0][0]",
         "must be an integer"},
        {"lattice tiled", [](json& j) { j["layers"][0]["lattice"] = {{2, 1}, {0, 1}}; j["tile_period"] = {8, 8}; },
         "layers[0].lattice", "cannot be tiled yet"},
        {"lattice density from a layer",
         [](json& j) { j["layers"][0]["lattice"] = {{2, 1}, {0, 1}}; j["layers"][0]["density"] = {{"type", "layer"}, {"layer", 1}}; },
         "layers[0].lattice", "cannot yet read density"},
        // Unbounded reals are evaluated in float32: beyond +-1e6 they would overflow to inf (fuzz finding).
        {"lrp frequency huge", [](json& j) { j["layers"][2]["strata"][0]["frequencies"][0]["f"] = {0, 2.2e121}; },
         "layers[2].strata[0].frequencies[0].f[1]", "must be within [-1000000, 1000000] (evaluated in float32)"},
        {"lrp amplitude huge", [](json& j) { j["layers"][2]["strata"][0]["frequencies"][0]["amplitude"] = 1e300; },
         "layers[2].strata[0].frequencies[0].amplitude", "must be within [-1000000, 1000000]"},
        {"gaussian amplitude huge", [](json& j) { j["layers"][0]["kernels"][0]["gaussians"][0]["amplitude"] = -3e38; },
         "layers[0].kernels[0].gaussians[0].amplitude", "must be within [-1000000, 1000000]"},
        {"gaussian rotation huge", [](json& j) { j["layers"][0]["kernels"][0]["gaussians"][0]["rotation"] = 1e40; },
         "layers[0].kernels[0].gaussians[0].rotation", "must be within"},
        {"weight huge", [](json& j) { j["layers"][0]["weight"] = 1e7; }, "layers[0].weight", "must be within"},
        {"output amplitude huge", [](json& j) { j["output"]["amplitude"] = 1e39; }, "output.amplitude", "must be within"},
        {"rotation range huge", [](json& j) { j["layers"][0]["rotation"] = {{"min", 0}, {"max", 1e300}}; },
         "layers[0].rotation.max", "must be within"},
        {"render scale zero", [](json& j) { j["render_scale"] = 0; }, "render_scale", "0 must be > 0"},
        {"render scale negative", [](json& j) { j["render_scale"] = -0.5; }, "render_scale", "must be > 0"},
        {"render scale huge", [](json& j) { j["render_scale"] = 1e9; }, "render_scale", "must be <= 65536"},
        {"render scale text", [](json& j) { j["render_scale"] = "1/8"; }, "render_scale", "must be a number"},
        {"tile half zero", [](json& j) { j["tile_period"] = {0, 4}; }, "tile_period", "must be [0, 0]"},
        {"tile negative", [](json& j) { j["tile_period"] = {-4, 4}; }, "tile_period[0]", "-4 must be in 0..1048576"},
        {"tile not cell multiple", [](json& j) { j["tile_period"] = {6, 6}; j["layers"][0]["cell_size"] = 4; },
         "tile_period", "[6, 6] must be a multiple of layers[0].cell_size (4)"},
        {"tile not stratum multiple",
         [](json& j) { j["tile_period"] = {6, 6}; j["layers"][2]["strata"][0]["cell_size"] = 4; }, "tile_period",
         "must be a multiple of layers[2].strata[0].cell_size (4)"},
        {"tile not profile multiple",
         [](json& j) { j["tile_period"] = {12, 12}; j["layers"][0]["cell_size"] = 2;
                       j["layers"][0]["density"] = profile(); j["layers"][0]["density"]["period"] = {4, 2}; },
         "tile_period", "[6, 6] cells of layers[0] (cell_size 2), which must be a multiple of layers[0].density.period [4, 2]"},
        {"tile not image multiple",
         [](json& j) { j["tile_period"] = {6, 6};
                       j["layers"][3]["kernel_select"] = {{"mode", "density"}, {"density", {{"type", "image"},
                           {"period", {4, 4}}, {"size", {1, 1}}, {"values", {0.5}}}}}; },
         "tile_period", "layers[3].kernel_select.density.period [4, 4]"},
        {"tile not grid multiple",
         [](json& j) { j["tile_period"] = {6, 6}; j["layers"][3]["kernel_select"] = {{"mode", "cell"}, {"grid", {4, 1}}};
                       for (int i = 0; i < 2; ++i) j["layers"][3]["kernels"].push_back(j["layers"][3]["kernels"][0]); },
         "tile_period", "layers[3].kernel_select.grid [4, 1]"},
        // Spot layer scalars.
        {"cell_size 0", [](json& j) { j["layers"][0]["cell_size"] = 0; }, "layers[0].cell_size", "0 must be in 1..65536"},
        {"cell_size big", [](json& j) { j["layers"][0]["cell_size"] = 65537; }, "layers[0].cell_size", "1..65536"},
        {"cutoff big", [](json& j) { j["layers"][0]["cutoff"] = 0.5; }, "layers[0].cutoff", "0.5 must be in [1e-06, 0.1]"},
        {"cutoff small", [](json& j) { j["layers"][0]["cutoff"] = 1e-7; }, "layers[0].cutoff", "1e-07 must be in"},
        {"distribution type", [](json& j) { j["layers"][0]["distribution"] = {{"type", "gaussian"}}; },
         "layers[0].distribution.type", "\"gaussian\" must be one of jittered, poisson"},
        {"subdivisions 0", [](json& j) { j["layers"][0]["distribution"] = {{"subdivisions", 0}}; },
         "layers[0].distribution.subdivisions", "0 must be in 1..8"},
        {"subdivisions 9", [](json& j) { j["layers"][0]["distribution"] = {{"subdivisions", 9}}; },
         "layers[0].distribution.subdivisions", "9 must be in 1..8"},
        {"jitter", [](json& j) { j["layers"][0]["distribution"] = {{"jitter", 1.5}}; }, "layers[0].distribution.jitter",
         "1.5 must be in [0, 1]"},
        {"mean 0", [](json& j) { j["layers"][0]["distribution"] = {{"type", "poisson"}, {"mean", 0}}; },
         "layers[0].distribution.mean", "0 must be in (0, 256]"},
        {"mean 257", [](json& j) { j["layers"][0]["distribution"] = {{"mean", 257}}; }, "layers[0].distribution.mean",
         "257 must be in (0, 256]"},
        {"density_map mid", [](json& j) { j["layers"][1]["density_map"] = {{"mid", 2}}; }, "layers[1].density_map.mid",
         "2 must be in [0, 1]"},
        {"density_map amplitude", [](json& j) { j["layers"][2]["density_map"] = {{"amplitude", -0.5}}; },
         "layers[2].density_map.amplitude", "-0.5 must be >= 0"},
        // Kernels and Gaussians.
        {"no kernels", [](json& j) { j["layers"][3]["kernels"] = json::array(); }, "layers[3].kernels",
         "0 kernels; must have 1..256"},
        {"257 kernels", [g1](json& j) { j["layers"][3]["kernels"] = many(257, g1); }, "layers[3].kernels",
         "257 kernels; must have 1..256"},
        {"no gaussians", [](json& j) { j["layers"][0]["kernels"][0]["gaussians"] = json::array(); },
         "layers[0].kernels[0].gaussians", "0 Gaussians; must have 1..64"},
        {"65 gaussians", [](json& j) { j["layers"][0]["kernels"][0]["gaussians"] = many(65, json::object()); },
         "layers[0].kernels[0].gaussians", "65 Gaussians; must have 1..64"},
        {"sigma negative", [](json& j) { j["layers"][3]["kernels"][1]["gaussians"][0]["sigma"] = {-2, 0.1}; },
         "layers[3].kernels[1].gaussians[0].sigma[0]", "-2 must be > 0"},
        {"sigma tiny", [](json& j) { j["layers"][0]["kernels"][0]["gaussians"][0]["sigma"] = {0.1, 1e-5}; },
         "layers[0].kernels[0].gaussians[0].sigma[1]", "1e-05 must be in [0.0001, 4]"},
        {"sigma big", [](json& j) { j["layers"][0]["kernels"][0]["gaussians"][0]["sigma"] = {4.5, 0.1}; },
         "layers[0].kernels[0].gaussians[0].sigma[0]", "4.5 must be in [0.0001, 4]"},
        {"sigma anisotropic", [](json& j) { j["layers"][0]["kernels"][0]["gaussians"][0]["sigma"] = {0.5, 1e-4}; },
         "layers[0].kernels[0].gaussians[0].sigma", "[0.5, 0.0001] is too anisotropic"},
        {"center far", [](json& j) { j["layers"][0]["kernels"][0]["gaussians"][0]["center"] = {0, -8.5}; },
         "layers[0].kernels[0].gaussians[0].center[1]", "-8.5 must be in [-8, 8]"},
        {"support", [](json& j) { j["layers"][0]["kernels"][0]["gaussians"][0]["sigma"] = {2.5, 0.1}; },
         "layers[0].kernels[0]", "must be <= 8 layer cells"},
        {"support with scale",
         [](json& j) { j["layers"][0]["scale"] = {{"min", 1}, {"max", 4}}; j["layers"][0]["kernels"][0]["gaussians"][0]["center"] = {1.5, 0}; },
         "layers[0].kernels[0]", "x max scale 4 ="},
        // Kernel selection.
        {"cell grid mismatch", [](json& j) { j["layers"][0]["kernel_select"] = {{"grid", {2, 2}}}; },
         "layers[0].kernel_select.grid", "[2, 2] needs 4 kernels (mode \"cell\"); the layer has 1"},
        {"grid zero", [](json& j) { j["layers"][3]["kernel_select"]["grid"] = {0, 1}; }, "layers[3].kernel_select.grid[0]",
         "0 must be in 1..256"},
        {"select mode unknown", [](json& j) { j["layers"][0]["kernel_select"] = {{"mode", "block"}}; },
         "layers[0].kernel_select.mode", "must be one of cell, random, density"},
        {"density mode one kernel",
         [](json& j) { j["layers"][0]["kernel_select"] = {{"mode", "density"}, {"density", {{"type", "constant"}}}}; },
         "layers[0].kernels", "1 kernels; mode \"density\" needs exactly 2"},
        {"density mode null", [](json& j) { j["layers"][3]["kernel_select"]["mode"] = "density"; },
         "layers[3].kernel_select.density", "null must be a density source"},
        {"density with random mode",
         [](json& j) { j["layers"][3]["kernel_select"]["density"] = {{"type", "constant"}}; },
         "layers[3].kernel_select.density", "must be null unless mode is \"density\""},
        // Rotation and scale.
        {"rotation min > max", [](json& j) { j["layers"][0]["rotation"] = {{"min", 1}, {"max", 0.5}}; },
         "layers[0].rotation.max", "0.5 must be >= min (1)"},
        {"rotation source", [](json& j) { j["layers"][0]["rotation"] = {{"source", "noise"}}; },
         "layers[0].rotation.source", "must be one of random, layer"},
        {"layer without source", [](json& j) { j["layers"][0]["rotation"] = {{"layer", 1}}; },
         "layers[0].rotation.layer", "1 must be -1 (unused) unless source is \"layer\""},
        {"scale zero", [](json& j) { j["layers"][0]["scale"] = {{"min", 0}}; }, "layers[0].scale.min", "0 must be > 0"},
        {"scale negative", [](json& j) { j["layers"][0]["scale"] = {{"min", -1}}; }, "layers[0].scale.min",
         "-1 must be > 0"},
        {"scale big", [](json& j) { j["layers"][0]["scale"] = {{"max", 9}}; }, "layers[0].scale.max", "9 must be <= 8"},
        // Layer references.
        {"ref missing layer", [](json& j) { j["layers"][0]["scale"] = {{"source", "layer"}, {"layer", 4}}; },
         "layers[0].scale.layer", "4 must be the index of a layer (0..3)"},
        {"ref default -1", [](json& j) { j["layers"][0]["rotation"] = {{"source", "layer"}}; },
         "layers[0].rotation.layer", "-1 must be the index of a layer"},
        {"ref self", [](json& j) { j["layers"][1]["density"] = {{"type", "layer"}, {"layer", 1}}; },
         "layers[1].density.layer", "1 must not be the layer itself"},
        {"ref output role", [](json& j) { j["layers"][0]["density"] = {{"type", "layer"}, {"layer", 2}}; },
         "layers[0].density.layer", "2 must refer to a layer with role \"density\" (layers[2] has role \"output\")"},
        {"ref chain",
         [](json& j) { j["layers"][2]["role"] = "density"; j["layers"][1]["rotation"] = {{"source", "layer"}, {"layer", 2}}; },
         "layers[1].rotation.layer", "a density layer must not reference another layer"},
        {"ref in select density",
         [](json& j) { j["layers"][3]["kernel_select"] = {{"mode", "density"}, {"density", {{"type", "layer"}, {"layer", 0}}}}; },
         "layers[3].kernel_select.density.layer", "must refer to a layer with role \"density\""},
        // Density sources.
        {"density not object", [](json& j) { j["layers"][0]["density"] = 5; }, "layers[0].density",
         "5 must be null or a density object"},
        {"density type missing", [](json& j) { j["layers"][0]["density"] = {{"value", 1}}; }, "layers[0].density.type",
         "missing; must be one of constant, profile, image, layer"},
        {"density type unknown", [](json& j) { j["layers"][0]["density"] = {{"type", "noise"}}; },
         "layers[0].density.type", "\"noise\" must be one of constant, profile, image, layer"},
        {"density key of other type", [](json& j) { j["layers"][0]["density"] = {{"type", "constant"}, {"period", {1, 1}}}; },
         "layers[0].density.period", "allowed keys here: type, value"},
        {"constant range", [](json& j) { j["layers"][0]["density"] = {{"type", "constant"}, {"value", 1.5}}; },
         "layers[0].density.value", "1.5 must be in [0, 1]"},
        {"profile period 0", [](json& j) { j["layers"][0]["density"] = profile(); j["layers"][0]["density"]["period"] = {0, 1}; },
         "layers[0].density.period[0]", "0 must be in 1..4096"},
        {"profile period big", [](json& j) { j["layers"][0]["density"] = profile(); j["layers"][0]["density"]["period"] = {1, 5000}; },
         "layers[0].density.period[1]", "5000 must be in 1..4096"},
        {"profile base", [](json& j) { j["layers"][0]["density"] = profile(); j["layers"][0]["density"]["base"] = -0.1; },
         "layers[0].density.base", "-0.1 must be in [0, 1]"},
        {"33 shapes", [](json& j) { j["layers"][0]["density"] = profile(many(33, json::object())); },
         "layers[0].density.shapes", "33 shapes; must have at most 32"},
        {"shape kind", [](json& j) { j["layers"][0]["density"] = profile({{{"shape", "circle"}}}); },
         "layers[0].density.shapes[0].shape", "\"circle\" must be one of ellipse, box, stripe"},
        {"shape amplitude", [](json& j) { j["layers"][0]["density"] = profile({json::object(), {{"amplitude", 2}}}); },
         "layers[0].density.shapes[1].amplitude", "2 must be in [-1, 1]"},
        {"shape softness", [](json& j) { j["layers"][0]["density"] = profile({{{"softness", -1}}}); },
         "layers[0].density.shapes[0].softness", "-1 must be in [0, 1]"},
        {"shape size", [](json& j) { j["layers"][0]["density"] = profile({{{"size", {0.5, 0}}}}); },
         "layers[0].density.shapes[0].size[1]", "0 must be in [0.0001, 4096]"},
        {"shape center", [](json& j) { j["layers"][0]["density"] = profile({{{"center", {2.5, 0}}}}); },
         "layers[0].density.shapes[0].center[0]", "2.5 must be in [0, 2]"},
        {"image size 0",
         [](json& j) { j["layers"][0]["density"] = {{"type", "image"}, {"values", json::array()}}; },
         "layers[0].density.size[0]", "0 must be in 1..256"},
        {"image size big",
         [](json& j) { j["layers"][0]["density"] = {{"type", "image"}, {"size", {257, 1}}, {"values", json::array()}}; },
         "layers[0].density.size[0]", "257 must be in 1..256"},
        {"image values count",
         [](json& j) { j["layers"][0]["density"] = {{"type", "image"}, {"size", {2, 2}}, {"values", {0, 1, 0}}}; },
         "layers[0].density.values", "3 values; must have size[0] x size[1] = 4"},
        {"image value range",
         [](json& j) { j["layers"][0]["density"] = {{"type", "image"}, {"size", {2, 1}}, {"values", {0, 1.25}}}; },
         "layers[0].density.values[1]", "1.25 must be in [0, 1]"},
        {"image value type",
         [](json& j) { j["layers"][0]["density"] = {{"type", "image"}, {"size", {2, 1}}, {"values", {0, true}}}; },
         "layers[0].density.values[1]", "true must be a number"},
        {"image period",
         [](json& j) { j["layers"][0]["density"] = {{"type", "image"}, {"period", {1, 0}}, {"size", {1, 1}}, {"values", {0}}}; },
         "layers[0].density.period[1]", "0 must be in 1..4096"},
        {"image file and values",
         [](json& j) { j["layers"][0]["density"] = {{"type", "image"}, {"file", "a.png"}, {"values", {0}}}; },
         "layers[0].density.values", "must not be given together with \"file\""},
        {"image file missing",
         [](json& j) { j["layers"][0]["density"] = {{"type", "image"}, {"file", "no_such_mask.png"}}; },
         "layers[0].density.file", "\"no_such_mask.png\" cannot be read"},
        // LRP layers.
        {"no strata", [](json& j) { j["layers"][2]["strata"] = json::array(); }, "layers[2].strata",
         "0 strata; must have 1..16"},
        {"17 strata", [](json& j) { j["layers"][2]["strata"] = many(17, j["layers"][2]["strata"][0]); },
         "layers[2].strata", "17 strata; must have 1..16"},
        {"stratum cell_size", [](json& j) { j["layers"][2]["strata"][0]["cell_size"] = 0; },
         "layers[2].strata[0].cell_size", "0 must be in 1..65536"},
        {"cosines 0", [](json& j) { j["layers"][2]["strata"][0]["cosines"] = 0; }, "layers[2].strata[0].cosines",
         "0 must be in 1..64"},
        {"cosines 65", [](json& j) { j["layers"][2]["strata"][0]["cosines"] = 65; }, "layers[2].strata[0].cosines",
         "65 must be in 1..64"},
        {"no frequencies", [](json& j) { j["layers"][2]["strata"][0]["frequencies"] = json::array(); },
         "layers[2].strata[0].frequencies", "0 frequencies; must have 1..256"},
        {"257 frequencies",
         [](json& j) { j["layers"][2]["strata"][0]["frequencies"] = many(257, {{"f", {1, 0}}}); },
         "layers[2].strata[0].frequencies", "257 frequencies; must have 1..256"},
        {"frequency amplitude", [](json& j) { j["layers"][2]["strata"][0]["frequencies"][0]["amplitude"] = -1; },
         "layers[2].strata[0].frequencies[0].amplitude", "-1 must be >= 0"},
        {"all amplitudes zero", [](json& j) { j["layers"][2]["strata"][0]["frequencies"][0]["amplitude"] = 0; },
         "layers[2].strata[0].frequencies", "at least one must be > 0"},
        {"frequency key", [](json& j) { j["layers"][2]["strata"][0]["frequencies"][0]["phase"] = 0; },
         "layers[2].strata[0].frequencies[0].phase", "allowed keys here: f, amplitude"},
        // The baked density mode (docs/model.md section 5).
        {"bake on output layer", [](json& j) { j["layers"][0]["bake"] = {{"period", {4, 4}}}; }, "layers[0].bake",
         "is only for a layer with role \"density\" (this layer has role \"output\")"},
        {"bake without period", [](json& j) { j["layers"][1]["bake"] = {{"texels_per_cell", 4}}; },
         "layers[1].bake.period", "missing; expected [PX, PY] cells of this layer"},
        {"bake key", [](json& j) { j["layers"][1]["bake"] = {{"period", {4, 4}}, {"texels", 4}}; }, "layers[1].bake.texels",
         "allowed keys here: period, texels_per_cell"},
        {"bake period 0", [](json& j) { j["layers"][1]["bake"] = {{"period", {4, 0}}}; }, "layers[1].bake.period[1]",
         "0 must be in 1..256"},
        {"bake texels 0", [](json& j) { j["layers"][1]["bake"] = {{"period", {4, 4}}, {"texels_per_cell", 0}}; },
         "layers[1].bake.texels_per_cell", "0 must be in 1..64"},
        {"bake grid too big", [](json& j) { j["layers"][1]["bake"] = {{"period", {65, 4}}, {"texels_per_cell", 4}}; },
         "layers[1].bake.period[0]", "65 cells x texels_per_cell 4 = 260 texels; must be <= 256 per axis"},
        {"bake lattice", [](json& j) { j["layers"][1]["bake"] = {{"period", {4, 4}}}; j["layers"][1]["lattice"] = {{1, 1}, {0, 1}}; },
         "layers[1].bake", "a baked layer must have the square lattice"},
        {"bake reader cells",
         [](json& j) {
             j["layers"][1]["bake"] = {{"period", {3, 4}}};
             j["layers"][1]["cell_size"] = 2;
             j["layers"][0]["cell_size"] = 4;
             j["layers"][0]["density"] = {{"type", "layer"}, {"layer", 1}};
         },
         "layers[1].bake.period", "[3, 4] cells of cell_size 2 = [6, 8] texture units must be a multiple of layers[0].cell_size (4)"},
        {"bake read as rotation",
         [](json& j) { j["layers"][1]["bake"] = {{"period", {4, 4}}}; j["layers"][0]["rotation"] = {{"source", "layer"}, {"layer", 1}}; },
         "layers[1].bake", "this layer is read by layers[0].rotation, which always reads the exact layer"},
        {"bake and tiling",
         [](json& j) { j["layers"][1]["bake"] = {{"period", {3, 4}}}; j["tile_period"] = {8, 8}; },
         "layers[1].bake.period", "[3, 4] must divide the tile period in this layer's cells ([8, 8], tile_period [8, 8])"},
        {"bake on lrp", [](json& j) { j["layers"][2]["bake"] = {{"period", {4, 4}}}; }, "layers[2].bake",
         "allowed keys here"},
    };
    for (const BadCase& c : cases) {
        json j = base();
        c.mutate(j);
        const std::string text = j.dump(2);
        const AssetError e = expect_error([&] { parse_asset(text, "bad.lcsn.json"); });
        EXPECT_EQ(e.path(), c.path) << c.name << ": " << e.what();
        EXPECT_NE(e.message().find(c.fragment), std::string::npos)
            << c.name << ": \"" << e.message() << "\" lacks \"" << c.fragment << "\"";
        EXPECT_EQ(e.file(), "bad.lcsn.json") << c.name;
        EXPECT_EQ(std::string(e.what()),
                  "bad.lcsn.json: " + (e.path().empty() ? "" : e.path() + ": ") + e.message())
            << c.name;
    }
}

TEST(Asset, MessageFormatMatchesTheHeaderExample) {
    json j = base();
    json& kernels = j["layers"][1]["kernels"];
    j["layers"][1]["kernel_select"] = {{"mode", "random"}};
    for (int i = 0; i < 3; ++i) kernels.push_back(json{{"gaussians", {json::object()}}});
    kernels[3]["gaussians"][0]["sigma"] = {-2, 0.1};
    const AssetError e = expect_error([&] { parse_asset(j.dump(), "fabric.lcsn.json"); });
    EXPECT_STREQ(e.what(), "fabric.lcsn.json: layers[1].kernels[3].gaussians[0].sigma[0]: -2 must be > 0");
}

TEST(Asset, DuplicateKeysAreRejected) {
    const AssetError e = expect_error([] {
        parse_asset(R"({"format":"lcsn","version":1,"layers":[{"type":"spot","cell_size":2,"cell_size":3,
                       "kernels":[{"gaussians":[{}]}]}]})");
    });
    EXPECT_EQ(e.path(), "layers[0].cell_size");
    EXPECT_EQ(e.message(), "duplicate key");
    const AssetError f = expect_error([] {
        parse_asset(R"({"format":"lcsn","version":1,"layers":[{"type":"lrp","strata":[{"frequencies":
                       [{"f":[1,0]},{"f":[2,0],"f":[3,0]}]}]}]})");
    });
    EXPECT_EQ(f.path(), "layers[0].strata[0].frequencies[1].f");
}

TEST(Asset, WrongVersion) {
    const auto with_version = [](const json& v) {
        json j = base();
        j["version"] = v;
        return j.dump();
    };
    AssetError e = expect_error([&] { parse_asset(with_version(2), "a.lcsn.json"); });
    EXPECT_STREQ(e.what(), "a.lcsn.json: version: 2 is newer than this build supports (1); upgrade lcsn");
    // A newer file is reported as such even when it has fields this build does not know.
    json newer = base();
    newer["version"] = 3;
    newer["layers"][0]["future_field"] = true;
    e = expect_error([&] { parse_asset(newer.dump()); });
    EXPECT_EQ(e.path(), "version");
    EXPECT_NE(e.message().find("3 is newer"), std::string::npos);
    e = expect_error([&] { parse_asset(with_version(0)); });
    EXPECT_EQ(e.path(), "version");
    EXPECT_EQ(e.message(), "0 must be a positive integer (this build reads version 1)");
    e = expect_error([&] { parse_asset(with_version("1")); });
    EXPECT_EQ(e.path(), "version");
    EXPECT_EQ(e.message(), "\"1\" must be a positive integer (this build reads version 1)");
    // In-memory models are checked too.
    Texture t = rich_texture();
    t.version = 2;
    e = expect_error([&] { validate(t, "mem"); });
    EXPECT_STREQ(e.what(), "mem: version: 2 is newer than this build supports (1); upgrade lcsn");
    t.version = 0;
    e = expect_error([&] { validate(t); });
    EXPECT_STREQ(e.what(), "<asset>: version: 0 must be 1");
}

TEST(Asset, TruncatedFile) {
    const std::string text = to_json(rich_texture());
    // Cut at a line end near the middle, so the text ends between tokens.
    const std::string cut = text.substr(0, text.find('\n', text.size() / 2) + 1);
    const AssetError e = expect_error([&] { parse_asset(cut, "cut.lcsn.json"); });
    EXPECT_EQ(e.path(), "");
    EXPECT_EQ(e.message().rfind("invalid JSON: parse error at line ", 0), 0u) << e.message();
    EXPECT_NE(e.message().find("unexpected end of input"), std::string::npos) << e.message();
    EXPECT_EQ(std::string(e.what()).rfind("cut.lcsn.json: invalid JSON", 0), 0u);
    // Same through a file.
    TempDir dir("truncated");
    write_text(dir.path / "cut.lcsn.json", cut);
    EXPECT_THROW(load_asset((dir.path / "cut.lcsn.json").string()), AssetError);
    // Empty text.
    EXPECT_NE(expect_error([] { parse_asset(""); }).message().find("invalid JSON"), std::string::npos);
}

TEST(Asset, NanTextIsAParseErrorWithLineAndColumn) {
    const std::string text = "{\n  \"format\": \"lcsn\", \"version\": 1,\n  \"seed\": NaN\n}";
    const AssetError e = expect_error([&] { parse_asset(text, "nan.lcsn.json"); });
    EXPECT_EQ(e.path(), "");
    EXPECT_NE(e.message().find("invalid JSON: parse error at line 3, column"), std::string::npos) << e.message();
    EXPECT_EQ(e.message().find("json.exception"), std::string::npos) << e.message();
}

TEST(Asset, OverflowingNumberIsRejected) {
    // nlohmann 3.11 refuses 1e999 while parsing; versions that read it as inf meet the finiteness check.
    const auto check = [](const std::string& text, const std::string& field, const std::string& token,
                          const std::string& where) {
        const AssetError e = expect_error([&] { parse_asset(text, "big.lcsn.json"); });
        if (e.path().empty()) {
            EXPECT_NE(e.message().find("invalid JSON: " + where), std::string::npos) << e.message();
            EXPECT_NE(e.message().find(token), std::string::npos) << e.message();
        } else {
            EXPECT_EQ(e.path(), field);
            EXPECT_NE(e.message().find("must be"), std::string::npos) << e.message();
        }
    };
    check("{\"format\":\"lcsn\",\"version\":1,\n\"output\":{\"amplitude\":-1e999},\"layers\":[]}",
          "output.amplitude", "-1e999", "parse error at line 2, column 23: number -1e999 overflows a double");
    check(R"({"format":"lcsn","version":1,"layers":[{"type":"spot","kernels":[{"gaussians":[{"amplitude":1e999}]}]}]})",
          "layers[0].kernels[0].gaussians[0].amplitude", "1e999", "parse error at line 1, column 93: number 1e999 overflows");
    check(R"({"format":"lcsn","version":1,"layers":[{"type":"spot","cell_size":1E+400,"kernels":[{"gaussians":[{}]}]}]})",
          "layers[0].cell_size", "1E+400", "parse error at line 1, column 67: number 1E+400 overflows");
}

TEST(Asset, InMemoryNonFiniteValuesAreRejected) {
    Texture t = rich_texture();
    std::get<SpotLayer>(t.layers[0]).kernels[1].gaussians[0].rotation = std::nan("");
    const AssetError e = expect_error([&] { validate(t); });
    EXPECT_EQ(e.path(), "layers[0].kernels[1].gaussians[0].rotation");
    EXPECT_EQ(e.message(), "nan must be a finite number");
}

TEST(Asset, IntegralFloatsAreIntegers) {
    const Texture t = parse_asset(
        R"({"format":"lcsn","version":1.0,"seed":5.0,"layers":[{"type":"spot","cell_size":2.0,"kernels":[{"gaussians":[{}]}]}]})");
    EXPECT_EQ(std::get<SpotLayer>(t.layers[0]).cell_size, 2);
    EXPECT_EQ(t.seed, 5u);
}

TEST(Asset, MissingOrUnreadableFile) {
    TempDir dir("missing");
    const std::string missing = (dir.path / "nope.lcsn.json").string();
    AssetError e = expect_error([&] { load_asset(missing); });
    EXPECT_EQ(e.file(), missing);
    EXPECT_EQ(e.path(), "");
    EXPECT_NE(e.message().find("cannot read"), std::string::npos) << e.message();
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos);
    e = expect_error([&] { load_asset(dir.path.string()); });
    EXPECT_NE(e.message().find("is a directory"), std::string::npos) << e.message();
}

TEST(Asset, ImageFileDensity) {
    TempDir dir("image");
    // A 3 x 2 binary PGM: texels k / 255, row 0 first.
    const unsigned char px[] = {0, 51, 255, 128, 1, 254};
    std::string pgm = "P5\n3 2\n255\n";
    pgm.append(reinterpret_cast<const char*>(px), sizeof px);
    fs::create_directories(dir.path / "masks");
    write_text(dir.path / "masks" / "m.pgm", pgm);
    json j = base();
    j["layers"][0]["density"] = {{"type", "image"}, {"period", {2, 1}}, {"file", "masks/m.pgm"}};
    const fs::path asset = dir.path / "a.lcsn.json";
    write_text(asset, j.dump(2));
    const Texture t = load_asset(asset.string());
    const auto& im = std::get<DensityImage>(std::get<SpotLayer>(t.layers[0]).density);
    EXPECT_EQ(im.file, "masks/m.pgm");
    EXPECT_EQ(im.size, glm::ivec2(3, 2));
    ASSERT_EQ(im.values.size(), 6u);
    for (size_t i = 0; i < 6; ++i) EXPECT_EQ(im.values[i], px[i] / 255.0) << i;
    // The writer keeps the reference, not the texels; reloading reads the same values.
    const std::string text = to_json(t);
    const json w = json::parse(text);
    EXPECT_EQ(w["layers"][0]["density"]["file"], "masks/m.pgm");
    EXPECT_FALSE(w["layers"][0]["density"].contains("values"));
    EXPECT_EQ(w["layers"][0]["density"]["size"], json({3, 2}));
    const std::string saved = (dir.path / "b.lcsn.json").string();
    save_asset(t, saved);
    same(load_asset(saved), t);
    // A size that disagrees with the file is an error.
    j["layers"][0]["density"]["size"] = {2, 2};
    write_text(asset, j.dump());
    const AssetError e = expect_error([&] { load_asset(asset.string()); });
    EXPECT_EQ(e.path(), "layers[0].density.size");
    EXPECT_NE(e.message().find("does not match the image file"), std::string::npos) << e.message();
    // Relative to the asset's folder (named by `file`), not the working directory.
    j["layers"][0]["density"].erase("size");
    EXPECT_NO_THROW(parse_asset(j.dump(), (dir.path / "any.lcsn.json").string()));
    EXPECT_THROW(parse_asset(j.dump(), "elsewhere/a.lcsn.json"), AssetError);
}

TEST(Asset, SaveIsAtomicAndCleansUp) {
    TempDir dir("save");
    const Texture t = rich_texture();
    const std::string target = (dir.path / "t.lcsn.json").string();
    write_text(target, "previous contents");

    // Invalid model: nothing written, the target untouched.
    Texture bad = t;
    std::get<SpotLayer>(bad.layers[0]).cell_size = 0;
    EXPECT_THROW(save_asset(bad, target), AssetError);
    EXPECT_EQ(read_text(target), "previous contents");

    // Parent folder missing: throws with the path, leaves nothing behind.
    const std::string orphan = (dir.path / "missing" / "t.lcsn.json").string();
    try {
        save_asset(t, orphan);
        ADD_FAILURE() << "no error";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find(orphan), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(dir.path / "missing"));

    // Rename fails (the target is a non-empty folder): the temporary is removed, the folder kept.
    const fs::path folder = dir.path / "folder.lcsn.json";
    fs::create_directories(folder);
    write_text(folder / "keep", "x");
    EXPECT_THROW(save_asset(t, folder.string()), std::runtime_error);
    EXPECT_TRUE(fs::is_directory(folder));
    EXPECT_EQ(read_text(folder / "keep"), "x");

    // Success replaces the target; only the expected files remain.
    save_asset(t, target);
    same(load_asset(target), t);
    std::vector<std::string> names = dir.names();
    std::sort(names.begin(), names.end());
    EXPECT_EQ(names, (std::vector<std::string>{"folder.lcsn.json", "t.lcsn.json"}));
}

TEST(Asset, DocumentedExampleIsValid) {
    // The annotated example of docs/asset-format.md loads, compiles and survives a round trip.
    const std::string doc = read_text(fs::path(LCSN_SOURCE_DIR) / "docs" / "asset-format.md");
    const size_t open = doc.find("```json\n");
    ASSERT_NE(open, std::string::npos);
    const size_t close = doc.find("\n```", open + 8);
    ASSERT_NE(close, std::string::npos);
    const std::string example = doc.substr(open + 8, close - open - 8);
    const Texture t = parse_asset(example, "fabric.lcsn.json");
    EXPECT_EQ(t.name, "fabric");
    EXPECT_EQ(t.layers.size(), 3u);
    EXPECT_NO_THROW(compile(t));
    same(parse_asset(to_json(t)), t);
    // The writer's canonical form holds the same values as the hand-written layout.
    EXPECT_EQ(json::parse(to_json(t)), json::parse(example));
}

// ---- Size limits (asset.hpp, lcsn::limits): checked while parsing, with the path where it stopped. ----

TEST(AssetLimits, DeepNestingStopsAtTheLimitWithItsPath) {
    // 100000 levels used to overflow the stack (issue 12); now the parser stops at level 65.
    const std::string deep = std::string(100000, '[') + std::string(100000, ']');
    const AssetError e = expect_error([&] { parse_asset(deep, "deep.lcsn.json"); });
    std::string path;
    for (int i = 0; i < limits::kMaxNesting; ++i) path += "[0]";
    EXPECT_EQ(e.path(), path);
    EXPECT_EQ(e.message(), "nested deeper than 64 levels of arrays and objects (the limit of the format)");
    // Inside an asset: the path names the field.
    std::string nested = "1";
    for (int i = 0; i < 70; ++i) nested = "[" + nested + "]";
    const AssetError f = expect_error([&] {
        parse_asset(R"({"format":"lcsn","version":1,"seed":)" + nested + "}", "n.lcsn.json");
    });
    EXPECT_EQ(f.path().rfind("seed[0][0]", 0), 0u) << f.path();
    EXPECT_NE(std::string(f.what()).find("n.lcsn.json: seed[0]"), std::string::npos) << f.what();
    // Exactly 64 levels is not a nesting error (the reader then rejects the value's type).
    std::string at_limit = "{\"a\":" + std::string(63, '[') + std::string(63, ']') + "}";
    const AssetError g = expect_error([&] { parse_asset(at_limit); });
    EXPECT_EQ(g.message().find("nested deeper"), std::string::npos) << g.what();
}

TEST(AssetLimits, LongStringsKeysArraysAndObjects) {
    const std::string big(limits::kMaxStringBytes + 1, 'x');
    AssetError e = expect_error([&] { parse_asset(R"({"format":"lcsn","version":1,"name":")" + big + "\"}"); });
    EXPECT_EQ(e.path(), "name");
    EXPECT_EQ(e.message(), "string of 65537 bytes; strings must have at most 65536");
    e = expect_error([&] { parse_asset("{\"" + big + "\": 1}"); });
    EXPECT_EQ(e.message(), "key of 65537 bytes; keys and strings must have at most 65536");
    // A string at the limit passes the parser (and is then a valid name).
    json ok = base();
    ok["name"] = std::string(limits::kMaxStringBytes, 'y');
    EXPECT_NO_THROW(parse_asset(ok.dump()));
    // Arrays: element 65537 (index 65536) is refused, at its path.
    std::string arr = R"({"format":"lcsn","version":1,"layers":[)";
    for (size_t i = 0; i <= limits::kMaxArrayLength; ++i) arr += i ? ",0" : "0";
    arr += "]}";
    e = expect_error([&] { parse_asset(arr, "a.lcsn.json"); });
    EXPECT_EQ(e.path(), "layers[65536]");
    EXPECT_EQ(e.message(), "array with more than 65536 elements (the limit of the format)");
    std::string obj = "{";
    for (size_t i = 0; i <= limits::kMaxArrayLength; ++i) obj += (i ? ",\"k" : "\"k") + std::to_string(i) + "\":0";
    obj += "}";
    e = expect_error([&] { parse_asset(obj); });
    EXPECT_EQ(e.message(), "object with more than 65536 members (the limit of the format)");
}

TEST(AssetLimits, FileSize) {
    const std::string huge(limits::kMaxAssetBytes + 1, ' ');
    AssetError e = expect_error([&] { parse_asset(huge, "big.lcsn.json"); });
    EXPECT_EQ(e.path(), "");
    EXPECT_EQ(e.message(), "67108865 bytes; an asset must have at most 67108864 (64 MiB)");
    TempDir dir("asset_limits");
    write_text(dir.path / "big.lcsn.json", huge);
    e = expect_error([&] { load_asset((dir.path / "big.lcsn.json").string()); });
    EXPECT_EQ(e.message(), "67108865 bytes; an asset must have at most 67108864 (64 MiB)");
    EXPECT_EQ(e.file(), (dir.path / "big.lcsn.json").string());
}
