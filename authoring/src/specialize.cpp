// Specialised shaders (specialize.hpp; docs/shaderlib.md section 9).
#include "lcsn/specialize.hpp"

#include "lcsn/compiled.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <stdexcept>

namespace lcsn {
namespace {

namespace L = gpu_layout;

int as_int(float v) { return static_cast<int>(v); }

// The packed data read through the schema's offsets: layer records and their structural fields.
class Reader {
public:
    explicit Reader(const GpuData& gpu) : d_(gpu.data) {
        if (d_.size() < static_cast<size_t>(L::kHeaderSize)) throw std::invalid_argument("specialize: no packed header");
        const int n = layers();
        std::vector<int> density;
        for (int i = 0; i < n; ++i) {
            const int rec = as_int(at(L::kHeaderLayers + i / 4)[i % 4]);
            if (as_int(at(rec + L::kLayerKind).x) != L::kLayerSpot) continue;
            spots_.push_back(rec);
            (as_int(at(rec + L::kLayerKind).y) == L::kRoleDensity ? density : covered_).push_back(rec);
        }
        // No density layer evaluated at run time (every one baked): the pixels evaluate the output-role
        // layers only, and the density-role ones are read only by lcsn_layer_raw and lcsn_impulse. The
        // per-layer constants then describe the output-role layers (LCSN_SPEC_OUTPUT_ONLY), so that a
        // baked density layer's other structure does not leave them generic.
        output_only_ = !(gpu.features & L::kFeatureDensityLayers) && !density.empty();
        if (!output_only_) covered_ = spots_;
    }
    const glm::vec4& at(int i) const {
        if (i < 0 || static_cast<size_t>(i) >= d_.size())
            throw std::invalid_argument("specialize: vec4 " + std::to_string(i) + " outside the packed array");
        return d_[static_cast<size_t>(i)];
    }
    int layers() const { return std::min(as_int(at(L::kHeaderInfo).y), limits::kMaxLayers); }
    bool output_only() const { return output_only_; }
    // The value every spot layer the per-layer constants describe (every one, or the output-role ones
    // with output_only) has for component c of record vec4 `offset`, or -1.
    int uniform(int offset, int c) const {
        int v = -1;
        for (size_t i = 0; i < covered_.size(); ++i) {
            const int x = as_int(at(covered_[i] + offset)[c]);
            if (i == 0) v = x;
            else if (x != v) return -1;
        }
        return v;
    }
    // The Gaussian count every kernel of every spot layer has, or -1.
    int uniform_gaussians() const {
        int v = -2;
        for (int rec : spots_) {
            const int table = as_int(at(rec + L::kSpotRotation).x);
            const int kernels = as_int(at(rec + L::kSpotSelect).w);
            for (int k = 0; k < kernels; ++k) {
                const int count = as_int(at(table + k / 2)[(k % 2) * 2 + 1]);
                if (v == -2) v = count;
                else if (count != v) return -1;
            }
        }
        return v < 0 ? -1 : v;
    }

    // The cells per axis every spot layer visits (cells_per_axis of its support + margin and its
    // impulse window, the larger axis, as pack_gpu's NEEDS.z), or -1: a layer with a smaller span
    // would visit the larger one's cells in vain.
    int uniform_span() const {
        int v = -2;
        for (int rec : spots_) {
            const float rr = at(rec + L::kLayerNorm).w + kSupportMargin;
            const glm::vec4& win = at(rec + L::kSpotWindow);
            const int span = std::max(cells_per_axis(rr, win.z), cells_per_axis(rr, win.w));
            if (v == -2) v = span;
            else if (span != v) return -1;
        }
        return v < 0 ? -1 : v;
    }

private:
    const std::vector<glm::vec4>& d_;
    std::vector<int> spots_;
    std::vector<int> covered_;   // the spot layers uniform() reads
    bool output_only_ = false;
};

// The value of LCSN_SPEC_<name> for the packed data (every name of the schema's specialization list).
int spec_value(const Reader& r, const std::string& name) {
    if (name == "LAYERS") return r.layers();
    if (name == "DISTRIBUTION") return r.uniform(L::kSpotTaperDist, 2);
    if (name == "SUBDIVISIONS") return r.uniform(L::kSpotTaperDist, 3);
    if (name == "WEIGHTS") return r.uniform(L::kSpotTaperDist, 1);
    if (name == "SELECT_MODE") return r.uniform(L::kSpotSelect, 0);
    if (name == "KERNELS") return r.uniform(L::kSpotSelect, 3);
    if (name == "KEEP") return r.uniform(L::kSpotDensity + L::kDensityType, 0);
    if (name == "SELECT_TYPE") return r.uniform(L::kSpotSelectDensity + L::kDensityType, 0);
    if (name == "GAUSSIANS") return r.uniform_gaussians();
    if (name == "CELL_SPAN") {   // only for light cells: a heavy cell visited in vain costs more than the loop
        const int impulses = as_int(r.at(L::kHeaderNeeds).x);
        return impulses <= 16 ? r.uniform_span() : -1;
    }
    if (name == "OUTPUT_ONLY") return r.output_only() ? 1 : -1;
    if (name == "POISSON_SCAN") {                                       // small tables: compile-time indices
        const int table = as_int(r.at(L::kHeaderNeeds2).w);
        return table >= 1 && table <= 16 ? table : -1;
    }
    throw std::logic_error("specialize: the schema's LCSN_SPEC_" + name + " has no rule in specialize.cpp");
}

// A float32 literal every dialect reads back as the same float (9 significant digits, always with a
// '.' or an exponent, so that it is a float literal and not an int).
std::string float_literal(float v) {
    char b[40];
    std::snprintf(b, sizeof b, "%.9g", static_cast<double>(v));
    std::string s = b;
    if (s.find_first_of(".eE") == std::string::npos) s += ".0";
    return s;
}

std::string data_array(const GpuData& gpu, ShaderDialect d, const std::string& indent) {
    const bool hlsl = d == ShaderDialect::Hlsl;
    const std::string vec = hlsl ? "float4" : "vec4";
    const std::string n = std::to_string(gpu.data.size());
    std::string o = indent + (hlsl ? "static const float4 lcsn_spec_data[" + n + "] = {\n"
                                   : (d == ShaderDialect::Godot3 ? "" : "const ") + std::string("vec4 lcsn_spec_data[") + n +
                                         "] = vec4[" + n + "](\n");
    for (size_t i = 0; i < gpu.data.size(); ++i) {
        const glm::vec4& v = gpu.data[i];
        o += indent + "    " + vec + "(" + float_literal(v.x) + ", " + float_literal(v.y) + ", " + float_literal(v.z) + ", " +
             float_literal(v.w) + ")" + (i + 1 < gpu.data.size() ? "," : "") + "\n";
    }
    o += indent + (hlsl ? "};\n" : ");\n");
    return o;
}

// ---- The directive evaluator (Godot 3) ----
class Expr {
public:
    Expr(const std::string& s, const std::map<std::string, std::string>& macros, const std::string& where)
        : s_(s), m_(macros), where_(where) {}
    long long parse() {
        const long long v = lor();
        skip();
        if (i_ != s_.size()) fail("unexpected '" + s_.substr(i_) + "'");
        return v;
    }

private:
    [[noreturn]] void fail(const std::string& what) const {
        throw std::invalid_argument(where_ + ": #if " + s_ + ": " + what);
    }
    void skip() {
        while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
    }
    bool eat(const char* op) {
        skip();
        const size_t n = std::char_traits<char>::length(op);
        if (s_.compare(i_, n, op) != 0) return false;
        // '<' must not eat the first half of "<=", '!' not of "!=", '=' needs "==".
        if (n == 1 && i_ + 1 < s_.size() && s_[i_ + 1] == '=' && (op[0] == '<' || op[0] == '>' || op[0] == '!')) return false;
        if (n == 1 && i_ + 1 < s_.size() && ((op[0] == '&' && s_[i_ + 1] == '&') || (op[0] == '|' && s_[i_ + 1] == '|'))) return false;
        i_ += n;
        return true;
    }
    long long lor() {
        long long v = land();
        while (eat("||")) v = (land() != 0) || v != 0;
        return v;
    }
    long long land() {
        long long v = eq();
        while (eat("&&")) {
            const long long r = eq();
            v = v != 0 && r != 0;
        }
        return v;
    }
    long long eq() {
        long long v = rel();
        for (;;) {
            if (eat("==")) v = v == rel();
            else if (eat("!=")) v = v != rel();
            else return v;
        }
    }
    long long rel() {
        long long v = add();
        for (;;) {
            if (eat("<=")) v = v <= add();
            else if (eat(">=")) v = v >= add();
            else if (eat("<")) v = v < add();
            else if (eat(">")) v = v > add();
            else return v;
        }
    }
    long long add() {
        long long v = mul();
        for (;;) {
            if (eat("+")) v = v + mul();
            else if (eat("-")) v = v - mul();
            else return v;
        }
    }
    long long mul() {
        long long v = unary();
        for (;;) {
            if (eat("*")) v = v * unary();
            else if (eat("/") || eat("%")) {
                const char op = s_[i_ - 1];
                const long long r = unary();
                if (r == 0) fail("division by zero");
                v = op == '/' ? v / r : v % r;
            } else {
                return v;
            }
        }
    }
    long long unary() {
        if (eat("!")) return unary() == 0;
        if (eat("-")) return -unary();
        if (eat("(")) {
            const long long v = lor();
            if (!eat(")")) fail("missing ')'");
            return v;
        }
        skip();
        if (i_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[i_]))) {
            size_t j = i_;
            while (j < s_.size() && std::isdigit(static_cast<unsigned char>(s_[j]))) ++j;
            const long long v = std::stoll(s_.substr(i_, j - i_));
            i_ = j;
            return v;
        }
        if (i_ < s_.size() && (std::isalpha(static_cast<unsigned char>(s_[i_])) || s_[i_] == '_')) {
            size_t j = i_;
            while (j < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[j])) || s_[j] == '_')) ++j;
            const std::string name = s_.substr(i_, j - i_);
            i_ = j;
            if (name == "defined") fail("defined() is not supported");
            const auto it = m_.find(name);
            if (it == m_.end()) return 0;  // an undefined name reads 0, as in C
            Expr inner(it->second, m_, where_ + " (macro " + name + ")");
            return inner.parse();
        }
        fail("expected a number, a macro or '('");
    }

    const std::string& s_;
    const std::map<std::string, std::string>& m_;
    std::string where_;
    size_t i_ = 0;
};

bool ident_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

// Macros substituted in the code part of a line (comments after // kept as written).
std::string substitute(const std::string& line, const std::map<std::string, std::string>& macros) {
    const size_t cpos = line.find("//");
    std::string code = line.substr(0, cpos);
    const std::string comment = cpos == std::string::npos ? "" : line.substr(cpos);
    for (int round = 0; round < 8; ++round) {  // a macro whose value names a macro (bounded)
        std::string out;
        bool changed = false;
        for (size_t i = 0; i < code.size();) {
            if (ident_char(code[i]) && (i == 0 || !ident_char(code[i - 1]))) {
                size_t j = i;
                while (j < code.size() && ident_char(code[j])) ++j;
                const std::string word = code.substr(i, j - i);
                const auto it = std::isdigit(static_cast<unsigned char>(word[0])) ? macros.end() : macros.find(word);
                if (it != macros.end()) {
                    out += it->second;
                    changed = true;
                } else {
                    out += word;
                }
                i = j;
            } else {
                out += code[i++];
            }
        }
        code = out;
        if (!changed) break;
    }
    std::string r = code + comment;
    while (!r.empty() && (r.back() == ' ' || r.back() == '\t')) r.pop_back();
    return r;
}

std::string trim(const std::string& s) {
    const size_t a = s.find_first_not_of(" \t");
    if (a == std::string::npos) return "";
    const size_t b = s.find_last_not_of(" \t");
    return s.substr(a, b - a + 1);
}

// The library text from its include guard on (the file banner and usage notes of the generic file
// are about its data paths; the specialised file has its own header).
std::string from_guard(const std::string& text) {
    const size_t at = text.find("\n#ifndef LCSN_");
    return at == std::string::npos ? text : text.substr(at + 1);
}

}  // namespace

const char* to_string(ShaderDialect d) {
    switch (d) {
        case ShaderDialect::Glsl: return "glsl";
        case ShaderDialect::GlslEs: return "glsl-es";
        case ShaderDialect::Hlsl: return "hlsl";
        case ShaderDialect::Godot: return "godot";
        case ShaderDialect::Godot3: return "godot3";
    }
    return "?";
}

const std::string& embedded_library(ShaderDialect d) {
    static const std::string glsl =
#include "lcsn/library_glsl.inc"
        ;
    static const std::string es =
#include "lcsn/library_es.inc"
        ;
    static const std::string hlsl =
#include "lcsn/library_hlsl.inc"
        ;
    static const std::string godot =
#include "lcsn/library_godot.inc"
        ;
    static const std::string godot3 =
#include "lcsn/library_godot3_template.inc"
        ;
    switch (d) {
        case ShaderDialect::Glsl: return glsl;
        case ShaderDialect::GlslEs: return es;
        case ShaderDialect::Hlsl: return hlsl;
        case ShaderDialect::Godot: return godot;
        case ShaderDialect::Godot3: break;
    }
    return godot3;
}

ShaderDefines specialization_defines(const GpuData& gpu) {
    const Reader r(gpu);
    ShaderDefines d;
    d.emplace_back("LCSN_FETCH_CUSTOM", "1");
    d.emplace_back("LCSN_ENABLE_LRP", (gpu.features & L::kFeatureLrp) ? "1" : "0");
    d.emplace_back("LCSN_ENABLE_DENSITY_LAYERS", (gpu.features & L::kFeatureDensityLayers) ? "1" : "0");
    d.emplace_back("LCSN_ENABLE_DENSITY_MAPS", (gpu.features & L::kFeatureDensityMaps) ? "1" : "0");
    d.emplace_back("LCSN_ENABLE_FILTER_PER_IMPULSE", (gpu.features & L::kFeatureFilterPerImpulse) ? "1" : "0");
    d.emplace_back("LCSN_FILTER_HOIST", (gpu.features & L::kFeatureFilterPerImpulse) ? "0" : "1");   // as gl::feature_defines
    // The data are constants here, so the kernel read per impulse folds away: no per-point copy.
    d.emplace_back("LCSN_ENABLE_KERNEL_PER_IMPULSE", "1");
    d.emplace_back("LCSN_KERNEL_HOIST", "0");
    const auto bound = [&](const char* name, int need) { d.emplace_back(name, std::to_string(std::max(need, 1))); };
    bound("LCSN_MAX_LAYERS", r.layers());
    bound("LCSN_MAX_GAUSSIANS", gpu.max_gaussians);
    bound("LCSN_MAX_IMPULSES", gpu.max_impulses);
    bound("LCSN_MAX_CELL_SPAN", gpu.max_cell_span);
    bound("LCSN_MAX_SHAPES", gpu.max_shapes);
    bound("LCSN_MAX_STRATA", gpu.max_strata);
    bound("LCSN_MAX_COSINES", gpu.max_cosines);
    for (const L::SpecField& f : L::kSpecFields) d.emplace_back(std::string("LCSN_SPEC_") + f.name, std::to_string(spec_value(r, f.name)));
    return d;
}

std::string specialized_library(const GpuData& gpu, ShaderDialect d, const std::string& name) {
    if (gpu.data.size() > static_cast<size_t>(kMaxSpecializedVec4))
        throw std::invalid_argument("specialized shader: the packed data is " + std::to_string(gpu.data.size()) +
                                    " vec4, more than the " + std::to_string(kMaxSpecializedVec4) +
                                    " a constant array holds (D3D11's immediate constant buffer); use the generic "
                                    "library with the data texture (lcsn pack --format texture)");
    ShaderDefines defs = specialization_defines(gpu);
    if (d == ShaderDialect::Godot3) {
        // Godot 3.2 has no global constant arrays ("Expected initialization of constant"), and a local
        // array in lcsn_fetch is rebuilt at every call (Godot 3.2 under llvmpipe: minutes to compile Fig. 8).
        // Its specialised file keeps the structure compile-time but reads the numbers from the data
        // texture lcsn_data_tex (NAME.tex.f32, written beside it by lcsn pack --format godot3).
        for (auto& [k, v] : defs)
            if (k == "LCSN_FETCH_CUSTOM") v = "0";
        defs.emplace_back("LCSN_DATA_TEXTURE", "1");
    }
    std::ostringstream o;
    o << "// lcsn pack: " << name << ", a SPECIALISED lcsn shader library (" << to_string(d) << "): the texture's structure\n"
      << (d == ShaderDialect::Godot3
              ? "// is compile-time; its " + std::to_string(gpu.data.size()) + " vec4 of packed data are read from the data texture lcsn_data_tex\n"
                "// (" + name + ".tex.f32; Godot 3.2 has no global constant arrays).\n"
              : "// is compile-time and its " + std::to_string(gpu.data.size()) + " vec4 of packed data a constant array; no data file to bind.\n")
      << "// Generated by `lcsn pack --format " << to_string(d) << "` from the generated library of shaderlib/ (one source:\n"
      << "// shaderlib/src/lcsn.lcsl); docs/shaderlib.md section 9. Call lcsn_eval / lcsn_eval_uv as with the generic file.\n";
    if (d == ShaderDialect::Godot3) {
        o << "// Godot 3 (3.2+, GLES3): paste after your shader_type line. Options resolved here (no preprocessor):\n";
        for (const auto& [k, v] : defs) o << "//   " << k << " " << v << "\n";
        o << "\n";
        o << resolve_directives(from_guard(embedded_library(d)), defs);
        return o.str();
    }
    o << "// Usage: " << (d == ShaderDialect::Hlsl ? "#include this file, then your entry point."
                          : d == ShaderDialect::Godot ? "#include this file after shader_type (res:// path), then fragment()."
                                                      : "your #version line, this file, then your main().")
      << "\n\n";
    o << specialized_prelude(gpu, d) << "\n";
    o << from_guard(embedded_library(d));
    return o.str();
}

std::string specialized_prelude(const GpuData& gpu, ShaderDialect d) {
    if (d == ShaderDialect::Godot3) throw std::invalid_argument("specialized_prelude: Godot 3 has no preprocessor");
    if (gpu.data.size() > static_cast<size_t>(kMaxSpecializedVec4))
        throw std::invalid_argument("specialized shader: the packed data is " + std::to_string(gpu.data.size()) +
                                    " vec4, more than the " + std::to_string(kMaxSpecializedVec4) +
                                    " a constant array holds; use the generic library with the data texture");
    std::ostringstream o;
    for (const auto& [k, v] : specialization_defines(gpu)) o << "#define " << k << " " << v << "\n";
    if (d == ShaderDialect::GlslEs) o << "precision highp float;\nprecision highp int;\n";
    o << "\n" << data_array(gpu, d, "");
    o << (d == ShaderDialect::Hlsl ? "float4" : "vec4") << " lcsn_fetch(int index) {\n    return lcsn_spec_data[index];\n}\n";
    return o.str();
}

std::string resolve_directives(const std::string& text, const ShaderDefines& defines) {
    std::map<std::string, std::string> macros;
    std::map<std::string, bool> forced;
    for (const auto& [k, v] : defines) {
        macros[k] = v;
        forced[k] = true;
    }
    struct Branch {
        bool active;   // this branch is being kept
        bool taken;    // some branch of this #if was kept
        bool parent;   // the enclosing block is being kept
    };
    std::vector<Branch> stack;
    bool active = true;
    std::istringstream in(text);
    std::string out, line;
    int n = 0;
    while (std::getline(in, line)) {
        ++n;
        const std::string where = "line " + std::to_string(n);
        const std::string code = trim(line.substr(0, line.find("//")));
        if (!code.empty() && code[0] == '#') {
            std::string directive, rest;
            {
                size_t i = 1;
                while (i < code.size() && std::isspace(static_cast<unsigned char>(code[i]))) ++i;
                size_t j = i;
                while (j < code.size() && ident_char(code[j])) ++j;
                directive = code.substr(i, j - i);
                rest = trim(code.substr(j));
            }
            if (directive == "if" || directive == "ifdef" || directive == "ifndef") {
                bool cond = false;
                if (directive == "if") cond = active && Expr(rest, macros, where).parse() != 0;
                else cond = (macros.count(rest) != 0) == (directive == "ifdef");
                stack.push_back({active && cond, active && cond, active});
            } else if (directive == "elif" || directive == "else" || directive == "endif") {
                if (stack.empty()) throw std::invalid_argument(where + ": #" + directive + " without #if");
                Branch& top = stack.back();
                if (directive == "elif") {
                    top.active = top.parent && !top.taken && Expr(rest, macros, where).parse() != 0;
                    top.taken = top.taken || top.active;
                } else if (directive == "else") {
                    top.active = top.parent && !top.taken;
                    top.taken = true;
                } else {
                    stack.pop_back();
                }
            } else if (directive == "define") {
                if (active) {
                    size_t j = 0;
                    while (j < rest.size() && ident_char(rest[j])) ++j;
                    const std::string name = rest.substr(0, j);
                    if (name.empty() || (j < rest.size() && rest[j] == '('))
                        throw std::invalid_argument(where + ": #define " + rest + ": only object-like macros");
                    if (!forced.count(name)) macros[name] = trim(rest.substr(j));
                }
            } else {
                throw std::invalid_argument(where + ": #" + directive + " cannot be resolved");
            }
            active = stack.empty() ? true : stack.back().active;
            continue;
        }
        if (active) out += substitute(line, macros) + "\n";
    }
    if (!stack.empty()) throw std::invalid_argument("resolve_directives: unterminated #if");
    // Collapse runs of blank lines left by removed blocks (as generate.py does).
    std::string collapsed;
    int blank = 0;
    std::istringstream lines(out);
    while (std::getline(lines, line)) {
        blank = line.empty() ? blank + 1 : 0;
        if (blank <= 1) collapsed += line + "\n";
    }
    return collapsed;
}

}  // namespace lcsn
