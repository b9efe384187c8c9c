// Asset format v1 (*.lcsn.json): strict reader, validator and writer. The specification is
// docs/asset-format.md; every default comes from the default member initializers of model.hpp (the
// reader starts from default-constructed structs and only overwrites the fields a file names).
#include "lcsn/asset.hpp"
#include "lcsn/image_guard.hpp"
#include "lcsn/temp_files.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <set>
#include <sstream>
#include <utility>
#include <vector>

#include <OpenImageIO/imageio.h>
#include <nlohmann/json.hpp>

namespace lcsn {
namespace {

using json = nlohmann::json;
using ojson = nlohmann::ordered_json;
namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------------
// Names of enum values, shared by the reader and the writer.

template <class E>
struct EnumName {
    E value;
    const char* name;
};

constexpr EnumName<DistributionType> kDistributionNames[] = {{DistributionType::Jittered, "jittered"},
                                                             {DistributionType::Poisson, "poisson"}};
constexpr EnumName<WeightMode> kWeightNames[] = {{WeightMode::SignedUniform, "signed_uniform"},
                                                 {WeightMode::SignedBinary, "signed_binary"},
                                                 {WeightMode::AbsoluteUniform, "absolute_uniform"},
                                                 {WeightMode::Constant, "constant"}};
constexpr EnumName<KernelSelectMode> kSelectNames[] = {{KernelSelectMode::Cell, "cell"},
                                                       {KernelSelectMode::Random, "random"},
                                                       {KernelSelectMode::Density, "density"}};
constexpr EnumName<ParamSource> kSourceNames[] = {{ParamSource::Random, "random"}, {ParamSource::Layer, "layer"}};
constexpr EnumName<LayerRole> kRoleNames[] = {{LayerRole::Output, "output"}, {LayerRole::Density, "density"}};
constexpr EnumName<ShapeKind> kShapeNames[] = {
    {ShapeKind::Ellipse, "ellipse"}, {ShapeKind::Box, "box"}, {ShapeKind::Stripe, "stripe"}};

template <class E, size_t N>
const char* enum_name(const EnumName<E> (&table)[N], E value) {
    for (const auto& e : table)
        if (e.value == value) return e.name;
    return "?";
}

template <class E, size_t N>
std::string enum_list(const EnumName<E> (&table)[N]) {
    std::string s;
    for (size_t i = 0; i < N; ++i) s += (i ? ", " : "") + std::string(table[i].name);
    return s;
}

// ---------------------------------------------------------------------------------------------
// Formatting of values in messages.

// Shortest round-trip text of a double, without a trailing ".0" (so -2.0 reads "-2").
std::string num(double x) {
    if (std::isnan(x)) return "nan";
    if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
    std::string s = json(x).dump();
    if (s.size() > 2 && s.compare(s.size() - 2, 2, ".0") == 0) s.resize(s.size() - 2);
    return s;
}
// A derived quantity, to 4 significant digits.
std::string approx(double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g", x);
    return buf;
}
std::string num(int x) { return std::to_string(x); }
std::string num(size_t x) { return std::to_string(x); }
std::string vec(glm::ivec2 v) { return "[" + num(v.x) + ", " + num(v.y) + "]"; }
std::string qstr(const std::string& s) { return json(s).dump(); }

// A JSON value as it appears in the file, shortened for messages.
std::string describe(const json& v) {
    if (v.is_number_float()) return num(v.get<double>());
    std::string s = v.dump();
    if (s.size() > 48) s = s.substr(0, 45) + "...";
    return s;
}

std::string key(const std::string& path, const std::string& k) { return path.empty() ? k : path + "." + k; }
std::string idx(const std::string& path, size_t i) { return path + "[" + std::to_string(i) + "]"; }

// ---------------------------------------------------------------------------------------------
// Reader: JSON -> model. Checks structure and JSON types; ranges are validate()'s job.

class Reader {
public:
    Reader(std::string file, fs::path base) : file_(std::move(file)), base_(std::move(base)) {}

    Texture texture(const json& root) {
        if (!root.is_object()) fail("", describe(root) + " must be a JSON object (an lcsn asset)");
        const auto f = root.find("format");
        if (f == root.end()) fail("format", "missing; an lcsn asset starts with \"format\": \"lcsn\"");
        if (!f->is_string() || f->get<std::string>() != "lcsn") fail("format", describe(*f) + " must be \"lcsn\"");
        Texture t;
        t.version = version(root);
        keys(root, "", {"format", "version", "name", "description", "seed", "tile_period", "render_scale", "output",
                        "layers"});
        opt_string(root, "", "name", t.name);
        opt_string(root, "", "description", t.description);
        opt_u32(root, "", "seed", t.seed);
        opt_ivec2(root, "", "tile_period", t.tile_period);
        if (root.contains("render_scale")) {
            double rs = 0.0;
            opt_double(root, "", "render_scale", rs);
            t.render_scale = rs;
        }
        if (const json* o = object_field(root, "", "output", {"mid", "amplitude", "clamp"})) {
            opt_double(*o, "output", "mid", t.output.mid);
            opt_double(*o, "output", "amplitude", t.output.amplitude);
            opt_bool(*o, "output", "clamp", t.output.clamp);
        }
        if (const json* a = array_field(root, "", "layers"))
            for (size_t i = 0; i < a->size(); ++i) t.layers.push_back(layer((*a)[i], idx("layers", i)));
        return t;
    }

private:
    [[noreturn]] void fail(const std::string& path, const std::string& message) const {
        throw AssetError(file_, path, message);
    }

    int version(const json& root) const {
        const auto v = root.find("version");
        if (v == root.end())
            fail("version", "missing; an lcsn asset declares \"version\": " + num(limits::kFormatVersion));
        const std::string expect = " must be a positive integer (this build reads version " +
                                   num(limits::kFormatVersion) + ")";
        if (!v->is_number()) fail("version", describe(*v) + expect);
        const double d = v->get<double>();
        if (!std::isfinite(d) || std::floor(d) != d || d < 1.0) fail("version", describe(*v) + expect);
        if (d > limits::kFormatVersion)
            fail("version", describe(*v) + " is newer than this build supports (" + num(limits::kFormatVersion) +
                                "); upgrade lcsn");
        return static_cast<int>(d);
    }

    // Rejects keys outside `allowed`, naming the allowed ones.
    void keys(const json& o, const std::string& path, std::initializer_list<const char*> allowed) const {
        for (auto it = o.begin(); it != o.end(); ++it) {
            bool ok = false;
            for (const char* a : allowed) ok = ok || it.key() == a;
            if (ok) continue;
            std::string list;
            for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
            fail(key(path, it.key()), "unknown key; allowed keys here: " + list);
        }
    }

    const json& object(const json& v, const std::string& path, std::initializer_list<const char*> allowed) const {
        if (!v.is_object()) fail(path, describe(v) + " must be an object");
        keys(v, path, allowed);
        return v;
    }
    const json* object_field(const json& o, const std::string& path, const char* name,
                             std::initializer_list<const char*> allowed) const {
        const auto it = o.find(name);
        if (it == o.end()) return nullptr;
        return &object(*it, key(path, name), allowed);
    }
    const json* array_field(const json& o, const std::string& path, const char* name) const {
        const auto it = o.find(name);
        if (it == o.end()) return nullptr;
        if (!it->is_array()) fail(key(path, name), describe(*it) + " must be an array");
        return &*it;
    }

    double number(const json& v, const std::string& path) const {
        if (!v.is_number()) fail(path, describe(v) + " must be a number");
        const double d = v.get<double>();
        if (!std::isfinite(d)) fail(path, describe(v) + " must be a finite number");
        return d;
    }
    int64_t integral(const json& v, const std::string& path) const {
        if (v.is_number_unsigned()) {
            const uint64_t u = v.get<uint64_t>();
            if (u > static_cast<uint64_t>(std::numeric_limits<int64_t>::max())) fail(path, describe(v) + " is too large");
            return static_cast<int64_t>(u);
        }
        if (v.is_number_integer()) return v.get<int64_t>();
        if (v.is_number_float()) {
            const double d = v.get<double>();
            if (std::isfinite(d) && std::floor(d) == d) {
                if (std::fabs(d) > 9.0e15) fail(path, describe(v) + " is too large");
                return static_cast<int64_t>(d);
            }
        }
        fail(path, describe(v) + " must be an integer");
    }
    int integer(const json& v, const std::string& path) const {
        const int64_t i = integral(v, path);
        if (i < std::numeric_limits<int>::min() || i > std::numeric_limits<int>::max())
            fail(path, describe(v) + " is out of range for an integer field");
        return static_cast<int>(i);
    }

    void opt_double(const json& o, const std::string& path, const char* name, double& out) const {
        if (const auto it = o.find(name); it != o.end()) out = number(*it, key(path, name));
    }
    void opt_int(const json& o, const std::string& path, const char* name, int& out) const {
        if (const auto it = o.find(name); it != o.end()) out = integer(*it, key(path, name));
    }
    void opt_u32(const json& o, const std::string& path, const char* name, uint32_t& out) const {
        const auto it = o.find(name);
        if (it == o.end()) return;
        const std::string p = key(path, name);
        if (!it->is_number()) fail(p, describe(*it) + " must be an integer in 0..4294967295");
        const int64_t i = integral(*it, p);
        if (i < 0 || i > 0xffffffffLL) fail(p, describe(*it) + " must be an integer in 0..4294967295");
        out = static_cast<uint32_t>(i);
    }
    void opt_bool(const json& o, const std::string& path, const char* name, bool& out) const {
        const auto it = o.find(name);
        if (it == o.end()) return;
        if (!it->is_boolean()) fail(key(path, name), describe(*it) + " must be true or false");
        out = it->get<bool>();
    }
    void opt_string(const json& o, const std::string& path, const char* name, std::string& out) const {
        const auto it = o.find(name);
        if (it == o.end()) return;
        if (!it->is_string()) fail(key(path, name), describe(*it) + " must be a string");
        out = it->get<std::string>();
    }
    const json& pair(const json& v, const std::string& path, const char* what) const {
        if (!v.is_array() || v.size() != 2) fail(path, describe(v) + " must be an array of 2 " + what);
        return v;
    }
    void opt_dvec2(const json& o, const std::string& path, const char* name, glm::dvec2& out) const {
        const auto it = o.find(name);
        if (it == o.end()) return;
        const std::string p = key(path, name);
        const json& a = pair(*it, p, "numbers");
        out = glm::dvec2(number(a[0], idx(p, 0)), number(a[1], idx(p, 1)));
    }
    void opt_ivec2(const json& o, const std::string& path, const char* name, glm::ivec2& out) const {
        const auto it = o.find(name);
        if (it == o.end()) return;
        const std::string p = key(path, name);
        const json& a = pair(*it, p, "integers");
        out = glm::ivec2(integer(a[0], idx(p, 0)), integer(a[1], idx(p, 1)));
    }
    template <class E, size_t N>
    E enum_value(const json& v, const std::string& path, const EnumName<E> (&table)[N]) const {
        if (v.is_string())
            for (const auto& e : table)
                if (v.get<std::string>() == e.name) return e.value;
        fail(path, describe(v) + " must be one of " + enum_list(table));
    }
    template <class E, size_t N>
    void opt_enum(const json& o, const std::string& path, const char* name, const EnumName<E> (&table)[N],
                  E& out) const {
        if (const auto it = o.find(name); it != o.end()) out = enum_value(*it, key(path, name), table);
    }
    // A required "type" string among `types`.
    std::string type(const json& o, const std::string& path, const char* field,
                     std::initializer_list<const char*> types) const {
        std::string list;
        for (const char* t : types) list += (list.empty() ? "" : ", ") + std::string(t);
        const auto it = o.find(field);
        if (it == o.end()) fail(key(path, field), "missing; must be one of " + list);
        if (it->is_string())
            for (const char* t : types)
                if (it->get<std::string>() == t) return t;
        fail(key(path, field), describe(*it) + " must be one of " + list);
    }

    Layer layer(const json& v, const std::string& path) const {
        if (!v.is_object()) fail(path, describe(v) + " must be an object");
        if (type(v, path, "type", {"spot", "lrp"}) == "spot") {
            keys(v, path, {"type", "name", "role", "weight", "seed", "cell_size", "lattice", "cutoff", "distribution",
                           "weights", "density", "kernel_select", "rotation", "scale", "density_map", "bake", "kernels"});
            SpotLayer l;
            opt_string(v, path, "name", l.name);
            opt_enum(v, path, "role", kRoleNames, l.role);
            opt_double(v, path, "weight", l.weight);
            opt_u32(v, path, "seed", l.seed);
            opt_int(v, path, "cell_size", l.cell_size);
            if (const auto it = v.find("lattice"); it != v.end()) {
                const std::string lp = key(path, "lattice");
                const json& rows = pair(*it, lp, "rows [[m00, m01], [m10, m11]]");
                for (size_t r = 0; r < 2; ++r) {
                    const json& row = pair(rows[r], idx(lp, r), "integers");
                    for (size_t c = 0; c < 2; ++c) l.lattice[2 * r + c] = integer(row[c], idx(idx(lp, r), c));
                }
            }
            opt_double(v, path, "cutoff", l.cutoff);
            if (const json* d = object_field(v, path, "distribution", {"type", "subdivisions", "jitter", "mean"})) {
                const std::string p = key(path, "distribution");
                opt_enum(*d, p, "type", kDistributionNames, l.distribution.type);
                opt_int(*d, p, "subdivisions", l.distribution.subdivisions);
                opt_double(*d, p, "jitter", l.distribution.jitter);
                opt_double(*d, p, "mean", l.distribution.mean);
            }
            opt_enum(v, path, "weights", kWeightNames, l.weights);
            if (const auto it = v.find("density"); it != v.end()) l.density = density(*it, key(path, "density"));
            if (const json* s = object_field(v, path, "kernel_select", {"mode", "grid", "density"})) {
                const std::string p = key(path, "kernel_select");
                opt_enum(*s, p, "mode", kSelectNames, l.kernel_select.mode);
                opt_ivec2(*s, p, "grid", l.kernel_select.grid);
                if (const auto it = s->find("density"); it != s->end())
                    l.kernel_select.density = density(*it, key(p, "density"));
            }
            param(v, path, "rotation", l.rotation);
            param(v, path, "scale", l.scale);
            density_map(v, path, l.density_map);
            if (const json* b = object_field(v, path, "bake", {"period", "texels_per_cell"})) {
                const std::string bp = key(path, "bake");
                if (b->find("period") == b->end()) fail(key(bp, "period"), "missing; expected [PX, PY] cells of this layer");
                opt_ivec2(*b, bp, "period", l.bake.period);
                opt_int(*b, bp, "texels_per_cell", l.bake.texels_per_cell);
            }
            if (const json* a = array_field(v, path, "kernels")) {
                for (size_t k = 0; k < a->size(); ++k) {
                    const std::string kp = idx(key(path, "kernels"), k);
                    const json& kj = object((*a)[k], kp, {"gaussians"});
                    Kernel kernel;
                    if (const json* g = array_field(kj, kp, "gaussians"))
                        for (size_t i = 0; i < g->size(); ++i) {
                            const std::string gp = idx(key(kp, "gaussians"), i);
                            const json& gj = object((*g)[i], gp, {"amplitude", "center", "sigma", "rotation"});
                            Gaussian gs;
                            opt_double(gj, gp, "amplitude", gs.amplitude);
                            opt_dvec2(gj, gp, "center", gs.center);
                            opt_dvec2(gj, gp, "sigma", gs.sigma);
                            opt_double(gj, gp, "rotation", gs.rotation);
                            kernel.gaussians.push_back(gs);
                        }
                    l.kernels.push_back(std::move(kernel));
                }
            }
            return l;
        }
        keys(v, path, {"type", "name", "role", "weight", "seed", "density_map", "strata"});
        LrpLayer l;
        opt_string(v, path, "name", l.name);
        opt_enum(v, path, "role", kRoleNames, l.role);
        opt_double(v, path, "weight", l.weight);
        opt_u32(v, path, "seed", l.seed);
        density_map(v, path, l.density_map);
        if (const json* a = array_field(v, path, "strata")) {
            for (size_t s = 0; s < a->size(); ++s) {
                const std::string sp = idx(key(path, "strata"), s);
                const json& sj = object((*a)[s], sp, {"cell_size", "cosines", "frequencies"});
                LrpStratum st;
                opt_int(sj, sp, "cell_size", st.cell_size);
                opt_int(sj, sp, "cosines", st.cosines);
                if (const json* f = array_field(sj, sp, "frequencies"))
                    for (size_t i = 0; i < f->size(); ++i) {
                        const std::string fp = idx(key(sp, "frequencies"), i);
                        const json& fj = object((*f)[i], fp, {"f", "amplitude"});
                        LrpFrequency fr;
                        opt_dvec2(fj, fp, "f", fr.f);
                        opt_double(fj, fp, "amplitude", fr.amplitude);
                        st.frequencies.push_back(fr);
                    }
                l.strata.push_back(std::move(st));
            }
        }
        return l;
    }

    void param(const json& o, const std::string& path, const char* name, ImpulseParam& out) const {
        if (const json* p = object_field(o, path, name, {"min", "max", "source", "layer"})) {
            const std::string pp = key(path, name);
            opt_double(*p, pp, "min", out.min);
            opt_double(*p, pp, "max", out.max);
            opt_enum(*p, pp, "source", kSourceNames, out.source);
            opt_int(*p, pp, "layer", out.layer);
        }
    }
    void density_map(const json& o, const std::string& path, DensityMap& out) const {
        if (const json* m = object_field(o, path, "density_map", {"mid", "amplitude"})) {
            const std::string p = key(path, "density_map");
            opt_double(*m, p, "mid", out.mid);
            opt_double(*m, p, "amplitude", out.amplitude);
        }
    }

    DensitySource density(const json& v, const std::string& path) const {
        if (v.is_null()) return std::monostate{};
        if (!v.is_object()) fail(path, describe(v) + " must be null or a density object");
        const std::string t = type(v, path, "type", {"constant", "profile", "image", "layer"});
        if (t == "constant") {
            keys(v, path, {"type", "value"});
            DensityConstant c;
            opt_double(v, path, "value", c.value);
            return c;
        }
        if (t == "profile") {
            keys(v, path, {"type", "period", "base", "shapes"});
            DensityProfile p;
            opt_ivec2(v, path, "period", p.period);
            opt_double(v, path, "base", p.base);
            if (const json* a = array_field(v, path, "shapes"))
                for (size_t i = 0; i < a->size(); ++i) {
                    const std::string sp = idx(key(path, "shapes"), i);
                    const json& sj =
                        object((*a)[i], sp, {"shape", "center", "size", "rotation", "amplitude", "softness"});
                    ProfileShape s;
                    opt_enum(sj, sp, "shape", kShapeNames, s.kind);
                    opt_dvec2(sj, sp, "center", s.center);
                    opt_dvec2(sj, sp, "size", s.size);
                    opt_double(sj, sp, "rotation", s.rotation);
                    opt_double(sj, sp, "amplitude", s.amplitude);
                    opt_double(sj, sp, "softness", s.softness);
                    p.shapes.push_back(s);
                }
            return p;
        }
        if (t == "image") {
            keys(v, path, {"type", "period", "size", "values", "file"});
            DensityImage im;
            opt_ivec2(v, path, "period", im.period);
            opt_ivec2(v, path, "size", im.size);
            const bool has_size = v.contains("size");
            if (v.contains("file")) {
                if (v.contains("values")) fail(key(path, "values"), "must not be given together with \"file\"");
                opt_string(v, path, "file", im.file);
                if (im.file.empty()) fail(key(path, "file"), "\"\" must name an image file");
                const glm::ivec2 expected = im.size;
                read_image(im, key(path, "file"));
                if (has_size && expected != im.size)
                    fail(key(path, "size"), vec(expected) + " does not match the image file " + qstr(im.file) +
                                                " (" + vec(im.size) + ")");
            } else if (const json* a = array_field(v, path, "values")) {
                im.values.reserve(a->size());
                for (size_t i = 0; i < a->size(); ++i) im.values.push_back(number((*a)[i], idx(key(path, "values"), i)));
            }
            return im;
        }
        keys(v, path, {"type", "layer"});
        DensityLayer l;
        opt_int(v, path, "layer", l.layer);
        return l;
    }

    // Reads the first channel of an image file (relative to the asset's folder) as values in [0, 1].
    void read_image(DensityImage& im, const std::string& path) const {
        fs::path p(im.file);
        if (p.is_relative()) p = base_ / p;
        // A device or pipe (/dev/stdin, /dev/zero) would block or never end: files only.
        std::error_code ec;
        if (fs::exists(p, ec) && !fs::is_regular_file(p, ec))
            fail(path, qstr(im.file) + " cannot be read (" + p.string() + "): not a regular file");
        const std::string unsafe = image_file_unsafe_reason(p.string());
        if (!unsafe.empty())
            fail(path, qstr(im.file) + " cannot be read (" + p.string() + "): " + unsafe + "; expected a well-formed image file");
        auto in = OIIO::ImageInput::open(p.string());
        if (!in) {
            std::string err = OIIO::geterror();
            if (err.empty()) err = "cannot open";
            fail(path, qstr(im.file) + " cannot be read (" + p.string() + "): " + err);
        }
        const OIIO::ImageSpec& spec = in->spec();
        if (spec.width < 1 || spec.height < 1 || spec.width > limits::kMaxProfileImage ||
            spec.height > limits::kMaxProfileImage)
            fail(path, qstr(im.file) + " is " + num(spec.width) + " x " + num(spec.height) +
                           " texels; must be 1.." + num(limits::kMaxProfileImage) + " per axis");
        const size_t n = static_cast<size_t>(spec.width) * static_cast<size_t>(spec.height);
        std::vector<double> data(n);
        // Integer texels are divided by their maximum in double (OIIO would round through float).
        bool ok = true;
        const auto read = [&](OIIO::TypeDesc type, auto* pixels, double scale) {
            ok = in->read_image(0, 0, 0, 1, type, pixels);
            for (size_t i = 0; ok && i < n; ++i) data[i] = static_cast<double>(pixels[i]) / scale;
        };
        if (spec.format.basetype == OIIO::TypeDesc::UINT8) {
            std::vector<uint8_t> px(n);
            read(OIIO::TypeDesc::UINT8, px.data(), 255.0);
        } else if (spec.format.basetype == OIIO::TypeDesc::UINT16) {
            std::vector<uint16_t> px(n);
            read(OIIO::TypeDesc::UINT16, px.data(), 65535.0);
        } else {
            ok = in->read_image(0, 0, 0, 1, OIIO::TypeDesc::DOUBLE, data.data());
        }
        if (!ok) fail(path, qstr(im.file) + " cannot be read (" + p.string() + "): " + in->geterror());
        in->close();
        im.size = glm::ivec2(spec.width, spec.height);
        im.values = std::move(data);
    }

    std::string file_;
    fs::path base_;
};

// Checks made while parsing, before the document exists: nlohmann keeps the last of duplicate keys
// silently, so duplicates are rejected here with their path; and the size limits of asset.hpp
// (nesting, string and array length) stop a hostile file before it costs stack or memory.
class ParseCheck {
public:
    explicit ParseCheck(const std::string& file) : file_(file) {}

    bool operator()(int /*depth*/, json::parse_event_t event, json& parsed) {
        switch (event) {
            case json::parse_event_t::object_start:
            case json::parse_event_t::array_start:
                element();
                if (frames_.size() >= static_cast<size_t>(limits::kMaxNesting))
                    throw AssetError(file_, path(),
                                     "nested deeper than " + std::to_string(limits::kMaxNesting) +
                                         " levels of arrays and objects (the limit of the format)");
                frames_.push_back({event == json::parse_event_t::object_start, {}, {}, 0});
                break;
            case json::parse_event_t::object_end:
            case json::parse_event_t::array_end:
                frames_.pop_back();
                break;
            case json::parse_event_t::key: {
                Frame& f = frames_.back();
                f.key = parsed.get<std::string>();
                if (f.key.size() > limits::kMaxStringBytes)
                    throw AssetError(file_, path(), "key of " + std::to_string(f.key.size()) +
                                                        " bytes; keys and strings must have at most " +
                                                        std::to_string(limits::kMaxStringBytes));
                if (++f.count > limits::kMaxArrayLength)
                    throw AssetError(file_, path(), "object with more than " + std::to_string(limits::kMaxArrayLength) +
                                                        " members (the limit of the format)");
                if (!f.seen.insert(f.key).second) throw AssetError(file_, path(), "duplicate key");
                break;
            }
            case json::parse_event_t::value:
                element();
                if (parsed.is_string() && parsed.get_ref<const std::string&>().size() > limits::kMaxStringBytes)
                    throw AssetError(file_, path(), "string of " +
                                                        std::to_string(parsed.get_ref<const std::string&>().size()) +
                                                        " bytes; strings must have at most " +
                                                        std::to_string(limits::kMaxStringBytes));
                break;
        }
        return true;
    }

private:
    struct Frame {
        bool object;
        std::set<std::string> seen;
        std::string key;
        size_t count;
    };
    // A value starts: inside an array it takes the next index.
    void element() {
        if (frames_.empty() || frames_.back().object) return;
        Frame& f = frames_.back();
        if (f.count == limits::kMaxArrayLength) {
            f.key = std::to_string(f.count);  // the path names the element refused
            throw AssetError(file_, path(), "array with more than " + std::to_string(limits::kMaxArrayLength) +
                                                " elements (the limit of the format)");
        }
        f.key = std::to_string(f.count++);
    }
    std::string path() const {
        std::string s;
        for (const Frame& f : frames_) s = f.object ? key(s, f.key) : s + "[" + f.key + "]";
        return s;
    }
    const std::string& file_;
    std::vector<Frame> frames_;
};

// ---------------------------------------------------------------------------------------------
// Validation of an in-memory model.

// SpotLayer::scale multiplies the kernel, (0, 8] (model.hpp).
constexpr double kMaxScale = 8.0;

class Validator {
public:
    Validator(const Texture& t, const std::string& file) : t_(t), file_(file) {}

    void run() {
        if (t_.version > limits::kFormatVersion)
            fail("version", num(t_.version) + " is newer than this build supports (" + num(limits::kFormatVersion) +
                                "); upgrade lcsn");
        if (t_.version != limits::kFormatVersion)
            fail("version", num(t_.version) + " must be " + num(limits::kFormatVersion));
        for (int a = 0; a < 2; ++a)
            irange(t_.tile_period[a], 0, limits::kMaxTilePeriod, idx("tile_period", static_cast<size_t>(a)));
        if ((t_.tile_period.x > 0) != (t_.tile_period.y > 0))
            fail("tile_period", vec(t_.tile_period) + " must be [0, 0] (not tileable) or have both components > 0");
        if (t_.render_scale) {
            positive(*t_.render_scale, "render_scale");
            if (*t_.render_scale > limits::kMaxRenderScale)
                fail("render_scale", num(*t_.render_scale) + " must be <= " + num(limits::kMaxRenderScale) +
                                         " texture units per pixel (omit it for the renderer's default)");
        }
        magnitude(t_.output.mid, "output.mid");
        magnitude(t_.output.amplitude, "output.amplitude");
        const size_t n = t_.layers.size();
        if (n < 1 || n > static_cast<size_t>(limits::kMaxLayers))
            fail("layers", num(n) + " layers; must have 1.." + num(limits::kMaxLayers));
        bool output = false;
        for (size_t i = 0; i < n; ++i) {
            const std::string p = idx("layers", i);
            if (const auto* s = std::get_if<SpotLayer>(&t_.layers[i])) {
                spot(*s, static_cast<int>(i), p);
                output = output || (s->role == LayerRole::Output && s->weight > 0.0);
            } else {
                const LrpLayer& l = std::get<LrpLayer>(t_.layers[i]);
                lrp(l, p);
                output = output || (l.role == LayerRole::Output && l.weight > 0.0);
            }
        }
        if (!output) fail("layers", "no layer has role \"output\" and weight > 0; at least one must");
        tiling();
    }

private:
    [[noreturn]] void fail(const std::string& path, const std::string& message) const {
        throw AssetError(file_, path, message);
    }
    void finite(double x, const std::string& path) const {
        if (!std::isfinite(x)) fail(path, num(x) + " must be a finite number");
    }
    // A real without a range of its own: finite and within +-limits::kMaxMagnitude.
    void magnitude(double x, const std::string& path) const {
        finite(x, path);
        if (std::fabs(x) > limits::kMaxMagnitude)
            fail(path, num(x) + " must be within [-" + num(limits::kMaxMagnitude) + ", " + num(limits::kMaxMagnitude) +
                           "] (evaluated in float32)");
    }
    void closed(double x, double lo, double hi, const std::string& path) const {
        finite(x, path);
        if (x < lo || x > hi) fail(path, num(x) + " must be in [" + num(lo) + ", " + num(hi) + "]");
    }
    void at_least(double x, double lo, const std::string& path) const {
        finite(x, path);
        if (x < lo) fail(path, num(x) + " must be >= " + num(lo));
    }
    void positive(double x, const std::string& path) const {
        finite(x, path);
        if (!(x > 0.0)) fail(path, num(x) + " must be > 0");
    }
    void irange(int x, int lo, int hi, const std::string& path) const {
        if (x < lo || x > hi) fail(path, num(x) + " must be in " + num(lo) + ".." + num(hi));
    }
    void count(size_t n, int lo, int hi, const std::string& path, const char* what) const {
        if (n < static_cast<size_t>(lo) || n > static_cast<size_t>(hi))
            fail(path, num(n) + " " + what + "; must have " + num(lo) + ".." + num(hi));
    }
    static LayerRole role(const Layer& l) {
        if (const auto* s = std::get_if<SpotLayer>(&l)) return s->role;
        return std::get<LrpLayer>(l).role;
    }

    // A reference from layer `self` to a density layer.
    void reference(int target, int self, const std::string& path) const {
        const int n = static_cast<int>(t_.layers.size());
        if (target < 0 || target >= n)
            fail(path, num(target) + " must be the index of a layer (0.." + num(n - 1) + ")");
        if (target == self) fail(path, num(target) + " must not be the layer itself");
        if (role(t_.layers[static_cast<size_t>(target)]) != LayerRole::Density)
            fail(path, num(target) + " must refer to a layer with role \"density\" (layers[" + num(target) +
                           "] has role \"" + enum_name(kRoleNames, role(t_.layers[static_cast<size_t>(target)])) +
                           "\")");
        if (role(t_.layers[static_cast<size_t>(self)]) == LayerRole::Density)
            fail(path, num(target) + " is not allowed: this layer has role \"density\", and a density layer must "
                                     "not reference another layer (no chains or cycles)");
    }

    void density(const DensitySource& src, int self, const std::string& path) const {
        if (const auto* c = std::get_if<DensityConstant>(&src)) {
            closed(c->value, 0.0, 1.0, key(path, "value"));
        } else if (const auto* p = std::get_if<DensityProfile>(&src)) {
            period(p->period, key(path, "period"));
            closed(p->base, 0.0, 1.0, key(path, "base"));
            if (p->shapes.size() > static_cast<size_t>(limits::kMaxProfileShapes))
                fail(key(path, "shapes"),
                     num(p->shapes.size()) + " shapes; must have at most " + num(limits::kMaxProfileShapes));
            for (size_t i = 0; i < p->shapes.size(); ++i) {
                const ProfileShape& s = p->shapes[i];
                const std::string sp = idx(key(path, "shapes"), i);
                for (int a = 0; a < 2; ++a)
                    closed(s.center[a], 0.0, p->period[a], idx(key(sp, "center"), static_cast<size_t>(a)));
                for (int a = 0; a < 2; ++a)
                    closed(s.size[a], limits::kMinShapeSize, limits::kMaxProfilePeriod, idx(key(sp, "size"), static_cast<size_t>(a)));
                magnitude(s.rotation, key(sp, "rotation"));
                closed(s.amplitude, -1.0, 1.0, key(sp, "amplitude"));
                closed(s.softness, 0.0, 1.0, key(sp, "softness"));
            }
        } else if (const auto* im = std::get_if<DensityImage>(&src)) {
            period(im->period, key(path, "period"));
            for (int a = 0; a < 2; ++a)
                irange(im->size[a], 1, limits::kMaxProfileImage, idx(key(path, "size"), static_cast<size_t>(a)));
            const size_t texels = static_cast<size_t>(im->size.x) * static_cast<size_t>(im->size.y);
            if (im->values.size() != texels)
                fail(key(path, "values"), num(im->values.size()) + " values; must have size[0] x size[1] = " +
                                              num(texels));
            for (size_t i = 0; i < texels; ++i) closed(im->values[i], 0.0, 1.0, idx(key(path, "values"), i));
        } else if (const auto* l = std::get_if<DensityLayer>(&src)) {
            reference(l->layer, self, key(path, "layer"));
        }
    }
    void period(glm::ivec2 p, const std::string& path) const {
        for (int a = 0; a < 2; ++a) irange(p[a], 1, limits::kMaxProfilePeriod, idx(path, static_cast<size_t>(a)));
    }

    void param(const ImpulseParam& p, int self, const std::string& path) const {
        magnitude(p.min, key(path, "min"));
        magnitude(p.max, key(path, "max"));
        if (p.max < p.min) fail(key(path, "max"), num(p.max) + " must be >= min (" + num(p.min) + ")");
        if (p.source == ParamSource::Layer) {
            reference(p.layer, self, key(path, "layer"));
        } else if (p.layer != -1) {
            fail(key(path, "layer"), num(p.layer) + " must be -1 (unused) unless source is \"layer\"");
        }
    }

    void density_map(const DensityMap& m, const std::string& path) const {
        closed(m.mid, 0.0, 1.0, key(path, "mid"));
        at_least(m.amplitude, 0.0, key(path, "amplitude"));
        magnitude(m.amplitude, key(path, "amplitude"));
    }

    // The affine lattice M (g = M p / cell_size): integer entries within +-kMaxLatticeEntry, det != 0.
    // Not yet combined with tiling or with values read from another layer at the impulse (those need
    // the inverse map p = cell_size M^-1 g, which is not exact in integers).
    void lattice(const SpotLayer& l, const std::string& path) const {
        const std::string lp = key(path, "lattice");
        const auto& m = l.lattice;
        for (size_t i = 0; i < 4; ++i)
            irange(m[i], -limits::kMaxLatticeEntry, limits::kMaxLatticeEntry, idx(idx(lp, i / 2), i % 2));
        const bool identity = m[0] == 1 && m[1] == 0 && m[2] == 0 && m[3] == 1;
        if (identity) return;
        const long det = long(m[0]) * m[3] - long(m[1]) * m[2];
        if (det == 0)
            fail(lp, "[[" + num(m[0]) + ", " + num(m[1]) + "], [" + num(m[2]) + ", " + num(m[3]) +
                         "]] is degenerate (determinant 0); expected two independent rows, e.g. [[1, 0], [0, 1]]");
        if (t_.tile_period.x > 0 || t_.tile_period.y > 0)
            fail(lp, "a non-identity lattice cannot be tiled yet; expected tile_period [0, 0] or lattice [[1, 0], [0, 1]]");
        const auto from_layer_source = [](const DensitySource& d) { return std::holds_alternative<DensityLayer>(d); };
        if (from_layer_source(l.density) || from_layer_source(l.kernel_select.density) ||
            l.rotation.source == ParamSource::Layer || l.scale.source == ParamSource::Layer)
            fail(lp, "a non-identity lattice cannot yet read density, kernel choice, rotation or scale from another "
                     "layer; expected sources other than \"layer\" or lattice [[1, 0], [0, 1]]");
    }

    void spot(const SpotLayer& l, int self, const std::string& path) const {
        at_least(l.weight, 0.0, key(path, "weight"));
        magnitude(l.weight, key(path, "weight"));
        irange(l.cell_size, 1, limits::kMaxCellSize, key(path, "cell_size"));
        lattice(l, path);
        closed(l.cutoff, limits::kMinCutoff, limits::kMaxCutoff, key(path, "cutoff"));
        const std::string dp = key(path, "distribution");
        irange(l.distribution.subdivisions, 1, limits::kMaxSubdivisions, key(dp, "subdivisions"));
        closed(l.distribution.jitter, 0.0, 1.0, key(dp, "jitter"));
        finite(l.distribution.mean, key(dp, "mean"));
        if (!(l.distribution.mean > 0.0) || l.distribution.mean > limits::kMaxPoissonMean)
            fail(key(dp, "mean"), num(l.distribution.mean) + " must be in (0, " + num(limits::kMaxPoissonMean) + "]");
        density(l.density, self, key(path, "density"));

        const size_t nk = l.kernels.size();
        const std::string sp = key(path, "kernel_select");
        const glm::ivec2 grid = l.kernel_select.grid;
        for (int a = 0; a < 2; ++a) irange(grid[a], 1, limits::kMaxKernels, idx(key(sp, "grid"), static_cast<size_t>(a)));
        count(nk, 1, limits::kMaxKernels, key(path, "kernels"), "kernels");
        switch (l.kernel_select.mode) {
            case KernelSelectMode::Cell:
                if (static_cast<size_t>(grid.x) * static_cast<size_t>(grid.y) != nk)
                    fail(key(sp, "grid"), vec(grid) + " needs " + num(grid.x * grid.y) +
                                              " kernels (mode \"cell\"); the layer has " + num(nk));
                break;
            case KernelSelectMode::Random: break;
            case KernelSelectMode::Density:
                if (nk != 2) fail(key(path, "kernels"), num(nk) + " kernels; mode \"density\" needs exactly 2");
                if (std::holds_alternative<std::monostate>(l.kernel_select.density))
                    fail(key(sp, "density"), "null must be a density source (mode \"density\")");
                break;
        }
        if (l.kernel_select.mode != KernelSelectMode::Density &&
            !std::holds_alternative<std::monostate>(l.kernel_select.density))
            fail(key(sp, "density"), "must be null unless mode is \"density\"");
        density(l.kernel_select.density, self, key(sp, "density"));

        param(l.rotation, self, key(path, "rotation"));
        param(l.scale, self, key(path, "scale"));
        positive(l.scale.min, key(key(path, "scale"), "min"));
        if (l.scale.max > kMaxScale)
            fail(key(key(path, "scale"), "max"), num(l.scale.max) + " must be <= " + num(kMaxScale));
        density_map(l.density_map, key(path, "density_map"));
        bake(l, self, path);

        const double reach = cut_radius(l.cutoff);  // Mahalanobis radius of the cut
        for (size_t k = 0; k < nk; ++k) {
            const std::string kp = idx(key(path, "kernels"), k);
            const Kernel& kernel = l.kernels[k];
            count(kernel.gaussians.size(), 1, limits::kMaxGaussians, key(kp, "gaussians"), "Gaussians");
            for (size_t i = 0; i < kernel.gaussians.size(); ++i) {
                const Gaussian& g = kernel.gaussians[i];
                const std::string gp = idx(key(kp, "gaussians"), i);
                magnitude(g.amplitude, key(gp, "amplitude"));
                for (int a = 0; a < 2; ++a)
                    closed(g.center[a], -limits::kMaxCenter, limits::kMaxCenter,
                           idx(key(gp, "center"), static_cast<size_t>(a)));
                for (int a = 0; a < 2; ++a) {
                    const std::string p = idx(key(gp, "sigma"), static_cast<size_t>(a));
                    positive(g.sigma[a], p);
                    closed(g.sigma[a], limits::kMinSigma, limits::kMaxSigma, p);
                }
                if (std::max(g.sigma.x, g.sigma.y) > limits::kMaxAnisotropy * std::min(g.sigma.x, g.sigma.y))
                    fail(key(gp, "sigma"), "[" + num(g.sigma.x) + ", " + num(g.sigma.y) +
                                               "] is too anisotropic; the larger sigma must be at most " +
                                               num(limits::kMaxAnisotropy) + " x the smaller");
                magnitude(g.rotation, key(gp, "rotation"));
            }
            const double support = kernel_support(kernel, reach);
            if (support * l.scale.max > limits::kMaxSupport)
                fail(kp, "support radius " + approx(support) + " x max scale " + num(l.scale.max) + " = " +
                             approx(support * l.scale.max) + " must be <= " + num(limits::kMaxSupport) +
                             " layer cells (support = |center| + sqrt(2 ln(1/cutoff)) x max sigma)");
        }
    }

    // The baked density mode (docs/model.md section 5): a density-role layer with a square lattice; the grid
    // (period x texels_per_cell per axis) fits an image density; every layer that reads it as a density or
    // kernel-choice source has a whole number of its own cells per baked period; none reads it as a
    // rotation or scale source (those read the exact layer); with tiling, the layer's tile is a whole
    // number of baked periods.
    void bake(const SpotLayer& l, int self, const std::string& path) const {
        if (!l.bake.enabled()) return;
        const std::string bp = key(path, "bake");
        if (l.role != LayerRole::Density)
            fail(bp, std::string("is only for a layer with role \"density\" (this layer has role \"") + enum_name(kRoleNames, l.role) +
                         "\"); remove it");
        const bool identity = l.lattice[0] == 1 && l.lattice[1] == 0 && l.lattice[2] == 0 && l.lattice[3] == 1;
        if (!identity) fail(bp, "a baked layer must have the square lattice; expected lattice [[1, 0], [0, 1]] or no bake");
        const int r = l.bake.texels_per_cell;
        irange(r, 1, limits::kMaxBakeTexelsPerCell, key(bp, "texels_per_cell"));
        for (int a = 0; a < 2; ++a) {
            const std::string pp = idx(key(bp, "period"), static_cast<size_t>(a));
            irange(l.bake.period[a], 1, limits::kMaxProfileImage, pp);
            if (l.bake.period[a] * r > limits::kMaxProfileImage)
                fail(pp, num(l.bake.period[a]) + " cells x texels_per_cell " + num(r) + " = " + num(l.bake.period[a] * r) +
                             " texels; must be <= " + num(limits::kMaxProfileImage) + " per axis");
        }
        const glm::ivec2 span = l.bake.period * l.cell_size;  // texture units of one baked period
        if (t_.tile_period.x > 0) {
            const glm::ivec2 cells = t_.tile_period / l.cell_size;
            if (cells.x % l.bake.period.x != 0 || cells.y % l.bake.period.y != 0)
                fail(key(bp, "period"), vec(l.bake.period) + " must divide the tile period in this layer's cells (" +
                                            vec(cells) + ", tile_period " + vec(t_.tile_period) + ")");
        }
        for (size_t j = 0; j < t_.layers.size(); ++j) {
            const auto* s = std::get_if<SpotLayer>(&t_.layers[j]);
            if (!s || static_cast<int>(j) == self) continue;
            const std::string lj = idx("layers", j);
            const auto reads = [&](const DensitySource& d) {
                const auto* dl = std::get_if<DensityLayer>(&d);
                return dl && dl->layer == self;
            };
            if (reads(s->density) || reads(s->kernel_select.density)) {
                if (span.x % s->cell_size != 0 || span.y % s->cell_size != 0)
                    fail(key(bp, "period"), vec(l.bake.period) + " cells of cell_size " + num(l.cell_size) + " = " +
                                                vec(span) + " texture units must be a multiple of " +
                                                key(lj, "cell_size") + " (" + num(s->cell_size) +
                                                "), which reads this layer");
            }
            for (const auto* prm : {&s->rotation, &s->scale})
                if (prm->source == ParamSource::Layer && prm->layer == self)
                    fail(bp, "this layer is read by " + lj + (prm == &s->rotation ? ".rotation" : ".scale") +
                                 ", which always reads the exact layer; a baked layer serves density and kernel_select "
                                 "sources only (remove bake, or read rotation/scale from another density layer)");
        }
    }

    void lrp(const LrpLayer& l, const std::string& path) const {
        at_least(l.weight, 0.0, key(path, "weight"));
        magnitude(l.weight, key(path, "weight"));
        density_map(l.density_map, key(path, "density_map"));
        count(l.strata.size(), 1, limits::kMaxStrata, key(path, "strata"), "strata");
        for (size_t s = 0; s < l.strata.size(); ++s) {
            const LrpStratum& st = l.strata[s];
            const std::string sp = idx(key(path, "strata"), s);
            irange(st.cell_size, 1, limits::kMaxCellSize, key(sp, "cell_size"));
            irange(st.cosines, 1, limits::kMaxCosines, key(sp, "cosines"));
            count(st.frequencies.size(), 1, limits::kMaxFrequencies, key(sp, "frequencies"), "frequencies");
            bool any = false;
            for (size_t i = 0; i < st.frequencies.size(); ++i) {
                const std::string fp = idx(key(sp, "frequencies"), i);
                magnitude(st.frequencies[i].f.x, idx(key(fp, "f"), 0));
                magnitude(st.frequencies[i].f.y, idx(key(fp, "f"), 1));
                at_least(st.frequencies[i].amplitude, 0.0, key(fp, "amplitude"));
                magnitude(st.frequencies[i].amplitude, key(fp, "amplitude"));
                any = any || st.frequencies[i].amplitude > 0.0;
            }
            if (!any) fail(key(sp, "frequencies"), "every amplitude is 0; at least one must be > 0");
        }
    }

    // tile_period must be a whole number of every lattice period.
    void tiling() const {
        const glm::ivec2 tile = t_.tile_period;
        if (tile.x == 0) return;
        const auto multiple = [&](glm::ivec2 of, glm::ivec2 by) { return of.x % by.x == 0 && of.y % by.y == 0; };
        for (size_t i = 0; i < t_.layers.size(); ++i) {
            const std::string lp = idx("layers", i);
            if (const auto* s = std::get_if<SpotLayer>(&t_.layers[i])) {
                const glm::ivec2 cs(s->cell_size);
                if (!multiple(tile, cs))
                    fail("tile_period", vec(tile) + " must be a multiple of " + key(lp, "cell_size") + " (" +
                                            num(s->cell_size) + ")");
                const glm::ivec2 cells = tile / cs;
                const auto cells_multiple = [&](glm::ivec2 by, const std::string& what) {
                    if (!multiple(cells, by))
                        fail("tile_period", vec(tile) + " is " + vec(cells) + " cells of " + lp + " (cell_size " +
                                                num(s->cell_size) + "), which must be a multiple of " + what + " " +
                                                vec(by));
                };
                const auto source = [&](const DensitySource& d, const std::string& dp) {
                    if (const auto* p = std::get_if<DensityProfile>(&d)) cells_multiple(p->period, key(dp, "period"));
                    if (const auto* im = std::get_if<DensityImage>(&d)) cells_multiple(im->period, key(dp, "period"));
                };
                source(s->density, key(lp, "density"));
                source(s->kernel_select.density, key(key(lp, "kernel_select"), "density"));
                if (s->kernel_select.mode == KernelSelectMode::Cell)
                    cells_multiple(s->kernel_select.grid, key(key(lp, "kernel_select"), "grid"));
            } else {
                const LrpLayer& l = std::get<LrpLayer>(t_.layers[i]);
                for (size_t k = 0; k < l.strata.size(); ++k)
                    if (!multiple(tile, glm::ivec2(l.strata[k].cell_size)))
                        fail("tile_period", vec(tile) + " must be a multiple of " +
                                                key(idx(key(lp, "strata"), k), "cell_size") + " (" +
                                                num(l.strata[k].cell_size) + ")");
            }
        }
    }

    const Texture& t_;
    const std::string& file_;
};

// ---------------------------------------------------------------------------------------------
// Writer.

ojson dvec(glm::dvec2 v) { return ojson::array({v.x, v.y}); }
ojson ivec(glm::ivec2 v) { return ojson::array({v.x, v.y}); }

ojson density_json(const DensitySource& src) {
    ojson j;  // null for monostate
    if (const auto* c = std::get_if<DensityConstant>(&src)) {
        j["type"] = "constant";
        j["value"] = c->value;
    } else if (const auto* p = std::get_if<DensityProfile>(&src)) {
        j["type"] = "profile";
        j["period"] = ivec(p->period);
        j["base"] = p->base;
        j["shapes"] = ojson::array();
        for (const ProfileShape& s : p->shapes) {
            ojson sj;
            sj["shape"] = enum_name(kShapeNames, s.kind);
            sj["center"] = dvec(s.center);
            sj["size"] = dvec(s.size);
            sj["rotation"] = s.rotation;
            sj["amplitude"] = s.amplitude;
            sj["softness"] = s.softness;
            j["shapes"].push_back(std::move(sj));
        }
    } else if (const auto* im = std::get_if<DensityImage>(&src)) {
        j["type"] = "image";
        j["period"] = ivec(im->period);
        j["size"] = ivec(im->size);
        if (!im->file.empty()) {
            j["file"] = im->file;
        } else {
            j["values"] = ojson::array();
            for (double v : im->values) j["values"].push_back(v);
        }
    } else if (const auto* l = std::get_if<DensityLayer>(&src)) {
        j["type"] = "layer";
        j["layer"] = l->layer;
    }
    return j;
}

ojson param_json(const ImpulseParam& p) {
    ojson j;
    j["min"] = p.min;
    j["max"] = p.max;
    j["source"] = enum_name(kSourceNames, p.source);
    j["layer"] = p.layer;
    return j;
}

ojson density_map_json(const DensityMap& m) {
    ojson j;
    j["mid"] = m.mid;
    j["amplitude"] = m.amplitude;
    return j;
}

ojson layer_json(const Layer& layer) {
    ojson j;
    if (const auto* s = std::get_if<SpotLayer>(&layer)) {
        j["type"] = "spot";
        j["name"] = s->name;
        j["role"] = enum_name(kRoleNames, s->role);
        j["weight"] = s->weight;
        j["seed"] = s->seed;
        j["cell_size"] = s->cell_size;
        const auto& m = s->lattice;
        if (!(m[0] == 1 && m[1] == 0 && m[2] == 0 && m[3] == 1))  // written only when not the identity
            j["lattice"] = ojson::array({ojson::array({m[0], m[1]}), ojson::array({m[2], m[3]})});
        j["cutoff"] = s->cutoff;
        ojson d;
        d["type"] = enum_name(kDistributionNames, s->distribution.type);
        d["subdivisions"] = s->distribution.subdivisions;
        d["jitter"] = s->distribution.jitter;
        d["mean"] = s->distribution.mean;
        j["distribution"] = std::move(d);
        j["weights"] = enum_name(kWeightNames, s->weights);
        j["density"] = density_json(s->density);
        ojson ks;
        ks["mode"] = enum_name(kSelectNames, s->kernel_select.mode);
        ks["grid"] = ivec(s->kernel_select.grid);
        ks["density"] = density_json(s->kernel_select.density);
        j["kernel_select"] = std::move(ks);
        j["rotation"] = param_json(s->rotation);
        j["scale"] = param_json(s->scale);
        j["density_map"] = density_map_json(s->density_map);
        if (s->bake.enabled()) {  // written only when set
            ojson b;
            b["period"] = ivec(s->bake.period);
            b["texels_per_cell"] = s->bake.texels_per_cell;
            j["bake"] = std::move(b);
        }
        j["kernels"] = ojson::array();
        for (const Kernel& k : s->kernels) {
            ojson kj;
            kj["gaussians"] = ojson::array();
            for (const Gaussian& g : k.gaussians) {
                ojson gj;
                gj["amplitude"] = g.amplitude;
                gj["center"] = dvec(g.center);
                gj["sigma"] = dvec(g.sigma);
                gj["rotation"] = g.rotation;
                kj["gaussians"].push_back(std::move(gj));
            }
            j["kernels"].push_back(std::move(kj));
        }
        return j;
    }
    const LrpLayer& l = std::get<LrpLayer>(layer);
    j["type"] = "lrp";
    j["name"] = l.name;
    j["role"] = enum_name(kRoleNames, l.role);
    j["weight"] = l.weight;
    j["seed"] = l.seed;
    j["density_map"] = density_map_json(l.density_map);
    j["strata"] = ojson::array();
    for (const LrpStratum& st : l.strata) {
        ojson sj;
        sj["cell_size"] = st.cell_size;
        sj["cosines"] = st.cosines;
        sj["frequencies"] = ojson::array();
        for (const LrpFrequency& f : st.frequencies) {
            ojson fj;
            fj["f"] = dvec(f.f);
            fj["amplitude"] = f.amplitude;
            sj["frequencies"].push_back(std::move(fj));
        }
        j["strata"].push_back(std::move(sj));
    }
    return j;
}

// 2-space indented JSON; arrays of scalars stay on one line (wrapped when long, or every `row` items:
// one image row per line) so that vectors and images read naturally. Scalars are written by nlohmann
// (doubles in shortest round-trip form).
void pretty(std::string& out, const ojson& j, int indent, size_t row = 0) {
    const std::string pad(static_cast<size_t>(indent), ' '), inner(static_cast<size_t>(indent) + 2, ' ');
    if (j.is_object()) {
        if (j.empty()) {
            out += "{}";
            return;
        }
        out += "{\n";
        bool first = true;
        for (const auto& item : j.items()) {
            if (!first) out += ",\n";
            first = false;
            out += inner + ojson(item.key()).dump() + ": ";
            size_t values_row = 0;  // an image's values: one row per line
            if (item.key() == "values" && j.contains("size") && j["size"].is_array() && !j["size"].empty() &&
                j["size"][0].is_number_integer() && j["size"][0].get<int64_t>() > 0)
                values_row = static_cast<size_t>(j["size"][0].get<int64_t>());
            pretty(out, item.value(), indent + 2, values_row);
        }
        out += "\n" + pad + "}";
    } else if (j.is_array()) {
        if (j.empty()) {
            out += "[]";
            return;
        }
        bool scalars = true;
        for (const auto& e : j) scalars = scalars && !e.is_structured();
        if (scalars) {
            std::vector<std::string> items;
            size_t total = 0;
            for (const auto& e : j) {
                items.push_back(e.dump());
                total += items.back().size() + 2;
            }
            if (total <= 72 && (row == 0 || items.size() <= row)) {
                out += "[";
                for (size_t i = 0; i < items.size(); ++i) out += (i ? ", " : "") + items[i];
                out += "]";
                return;
            }
            out += "[\n" + inner;
            size_t column = inner.size();
            for (size_t i = 0; i < items.size(); ++i) {
                if (i > 0) {
                    if (row > 0 ? i % row == 0 : column + items[i].size() + 2 > 100) {
                        out += ",\n" + inner;
                        column = inner.size();
                    } else {
                        out += ", ";
                        column += 2;
                    }
                }
                out += items[i];
                column += items[i].size();
            }
            out += "\n" + pad + "]";
            return;
        }
        out += "[\n";
        for (size_t i = 0; i < j.size(); ++i) {
            if (i) out += ",\n";
            out += inner;
            pretty(out, j[i], indent + 2);
        }
        out += "\n" + pad + "]";
    } else {
        out += j.dump();
    }
}

std::string strip_nlohmann_prefix(const std::string& what) {
    // "[json.exception.parse_error.101] parse error at line 1, column 2: ..." -> "parse error at ..."
    if (!what.empty() && what[0] == '[') {
        const size_t close = what.find("] ");
        if (close != std::string::npos) return what.substr(close + 2);
    }
    return what;
}

// nlohmann 3.11 refuses numbers that overflow a double ("number overflow parsing '1e999'") without
// giving a position: find the number in the text to report its line and column.
std::string overflow_message(const std::string& text, const std::string& what) {
    const size_t open = what.find('\''), close = what.rfind('\'');
    if (open == std::string::npos || close <= open + 1) return strip_nlohmann_prefix(what);
    const std::string token = what.substr(open + 1, close - open - 1);
    const std::string tail = "number " + token + " overflows a double (numbers must be finite)";
    const auto is_number_char = [](char c) {
        return (c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.' || c == 'e' || c == 'E';
    };
    for (size_t at = text.find(token); at != std::string::npos; at = text.find(token, at + 1)) {
        const size_t end = at + token.size();
        if ((at > 0 && is_number_char(text[at - 1])) || (end < text.size() && is_number_char(text[end]))) continue;
        size_t line = 1, column = 1;
        for (size_t i = 0; i < at; ++i) {
            if (text[i] == '\n') {
                ++line;
                column = 1;
            } else {
                ++column;
            }
        }
        return "parse error at line " + std::to_string(line) + ", column " + std::to_string(column) + ": " + tail;
    }
    return "parse error: " + tail;
}

}  // namespace

Texture parse_asset(const std::string& json_text, const std::string& file) {
    if (json_text.size() > limits::kMaxAssetBytes)
        throw AssetError(file, "", std::to_string(json_text.size()) + " bytes; an asset must have at most " +
                                       std::to_string(limits::kMaxAssetBytes) + " (64 MiB)");
    json root;
    try {
        ParseCheck check(file);
        root = json::parse(json_text, std::ref(check), /*allow_exceptions=*/true, /*ignore_comments=*/false);
    } catch (const json::parse_error& e) {
        throw AssetError(file, "", "invalid JSON: " + strip_nlohmann_prefix(e.what()));
    } catch (const json::out_of_range& e) {
        // nlohmann 3.11 refuses numbers that overflow a double (1e999) without a position: find it.
        throw AssetError(file, "", "invalid JSON: " + overflow_message(json_text, e.what()));
    }
    const fs::path base = file.empty() ? fs::path() : fs::path(file).parent_path();
    Texture t = Reader(file, base).texture(root);
    validate(t, file);
    return t;
}

Texture load_asset(const std::string& path) {
    std::error_code ec;
    if (fs::is_directory(path, ec)) throw AssetError(path, "", "cannot read: is a directory");
    const uintmax_t bytes = fs::file_size(path, ec);
    if (!ec && bytes > limits::kMaxAssetBytes)
        throw AssetError(path, "", std::to_string(bytes) + " bytes; an asset must have at most " +
                                       std::to_string(limits::kMaxAssetBytes) + " (64 MiB)");
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        const int err = errno;
        throw AssetError(path, "", std::string("cannot read: ") + (err ? std::strerror(err) : "cannot open file"));
    }
    // Read at most one byte over the limit (a pipe or device has no size to check first).
    std::string text;
    char chunk[65536];
    while (in && text.size() <= limits::kMaxAssetBytes) {
        in.read(chunk, sizeof chunk);
        text.append(chunk, static_cast<size_t>(in.gcount()));
    }
    if (in.bad()) throw AssetError(path, "", "cannot read: I/O error");
    if (text.size() > limits::kMaxAssetBytes)
        throw AssetError(path, "", "more than " + std::to_string(limits::kMaxAssetBytes) +
                                       " bytes; an asset must have at most that (64 MiB)");
    return parse_asset(text, path);
}

void validate(const Texture& texture, const std::string& file) { Validator(texture, file).run(); }

std::string to_json(const Texture& t) {
    ojson j;
    j["format"] = "lcsn";
    j["version"] = t.version;
    j["name"] = t.name;
    j["description"] = t.description;
    j["seed"] = t.seed;
    j["tile_period"] = ivec(t.tile_period);
    if (t.render_scale) j["render_scale"] = *t.render_scale;
    ojson o;
    o["mid"] = t.output.mid;
    o["amplitude"] = t.output.amplitude;
    o["clamp"] = t.output.clamp;
    j["output"] = std::move(o);
    j["layers"] = ojson::array();
    for (const Layer& l : t.layers) j["layers"].push_back(layer_json(l));
    std::string out;
    pretty(out, j, 0);
    out += "\n";
    return out;
}

void save_asset(const Texture& texture, const std::string& path) {
    validate(texture, path);  // never write a file that load_asset() would refuse
    const std::string text = to_json(texture);
    const std::string tmp = path + ".tmp." + std::to_string(::getpid());
    const auto failure = [&](const std::string& what, int err) {
        ::unlink(tmp.c_str());
        untrack_temp_file(tmp);
        return std::runtime_error("cannot save " + path + ": " + what + ": " + std::strerror(err));
    };
    track_temp_file(tmp);  // before open(): a signal right after it must find the file
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (fd < 0) {
        const int err = errno;
        untrack_temp_file(tmp);
        throw std::runtime_error("cannot save " + path + ": cannot create " + tmp + ": " + std::strerror(err));
    }
    size_t done = 0;
    while (done < text.size()) {
        const ssize_t w = ::write(fd, text.data() + done, text.size() - done);
        if (w < 0) {
            if (errno == EINTR) continue;
            const int err = errno;
            ::close(fd);
            throw failure("writing " + tmp, err);
        }
        done += static_cast<size_t>(w);
    }
    if (::fsync(fd) != 0) {
        const int err = errno;
        ::close(fd);
        throw failure("flushing " + tmp, err);
    }
    if (::close(fd) != 0) throw failure("closing " + tmp, errno);
    if (std::rename(tmp.c_str(), path.c_str()) != 0) throw failure("renaming " + tmp, errno);
    untrack_temp_file(tmp);
}

}  // namespace lcsn
