#include "lcsn/gl/shaderlib.hpp"

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <regex>
#include <sstream>

#include "lcsn/asset.hpp"
#include "lcsn/evaluate.hpp"

#ifndef LCSN_SHADERLIB_SOURCE_DIR
#define LCSN_SHADERLIB_SOURCE_DIR "shaderlib"
#endif

namespace lcsn::gl {
namespace {

struct RunResult {
    int status = -1;
    std::string output;
};

std::string shell_quote(const std::string& s) {
    std::string q = "'";
    for (char c : s) {
        if (c == '\'') q += "'\\''";
        else q += c;
    }
    return q + "'";
}

RunResult run(const std::string& command) {
    RunResult r;
    FILE* p = popen((command + " 2>&1").c_str(), "r");
    if (!p) return r;
    char buf[4096];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.output.append(buf, n);
    const int st = pclose(p);
    r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    return r;
}

// A temporary folder removed on destruction.
struct TempDir {
    std::string path;
    TempDir() {
        const char* t = std::getenv("TMPDIR");
        std::string tmpl = std::string(t && *t ? t : "/tmp") + "/lcsn-hlsl-XXXXXX";
        std::vector<char> buf(tmpl.begin(), tmpl.end());
        buf.push_back('\0');
        if (!mkdtemp(buf.data())) throw Error("lcsn::gl: cannot create a temporary folder in " + tmpl);
        path = buf.data();
    }
    ~TempDir() {
        if (!path.empty()) run("rm -rf " + shell_quote(path));
    }
};

void write_text_file(const std::string& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary);
    out << text;
    if (!out) throw Error("lcsn::gl: cannot write " + path);
}

std::string defines_text(const Defines& defines) {
    std::string s;
    for (const auto& d : defines) s += "#define " + d.first + " " + d.second + "\n";
    return s;
}

// Checks that an external tool runs at all; the message says which Debian package provides it.
void require_tool(const std::string& tool, const std::string& package) {
    const RunResult r = run(shell_quote(tool) + " --version");
    if (r.status == 127 || r.status < 0 || r.output.find("not found") != std::string::npos)
        throw Error("lcsn::gl: " + tool + " is missing (Debian package " + package + "); output: " + r.output);
}

const char* kGodotHint = R"(^(\s*uniform\s+[^:;]*?)\s*:\s*[^;]*;)";

const char* kRenderMain = R"(// GpuRenderer's main: one exact point per pixel from lcsn_points.
#ifndef LCSN_RENDER_FILTERED
#define LCSN_RENDER_FILTERED 0          // 1: lcsn_eval_filtered with the pixel's derivatives from lcsn_derivs
#endif
uniform highp isampler2D lcsn_points;   // (cell.x, cell.y, float bits of offset.x, offset.y)
#if LCSN_RENDER_FILTERED
uniform highp sampler2D lcsn_derivs;    // (dpdx.x, dpdx.y, dpdy.x, dpdy.y), texture units per pixel
#endif
uniform int lcsn_channel;               // 0 value, 1 gradient, 2 normal
uniform float lcsn_bump;
out vec4 lcsn_color;
void main() {
    ivec4 q = texelFetch(lcsn_points, ivec2(gl_FragCoord.xy), 0);
#if LCSN_RENDER_FILTERED
    vec4 dv = texelFetch(lcsn_derivs, ivec2(gl_FragCoord.xy), 0);
    vec3 e = lcsn_eval_filtered(q.xy, vec2(intBitsToFloat(q.z), intBitsToFloat(q.w)), dv.xy, dv.zw);
#else
    vec3 e = lcsn_eval(q.xy, vec2(intBitsToFloat(q.z), intBitsToFloat(q.w)));
#endif
    if (lcsn_channel == 0) {
        lcsn_color = vec4(e.x, 0.0, 0.0, 1.0);
    } else if (lcsn_channel == 1) {
        lcsn_color = vec4(e.y, e.z, 0.0, 1.0);
    } else {
        vec3 n = lcsn_normal(e, lcsn_bump);
        lcsn_color = vec4(0.5 + 0.5 * n.x, 0.5 + 0.5 * n.y, 0.5 + 0.5 * n.z, 1.0);
    }
}
)";

}  // namespace

std::string shaderlib_dir() {
    const char* env = std::getenv("LCSN_SHADERLIB_DIR");
    return env && *env ? env : LCSN_SHADERLIB_SOURCE_DIR;
}

std::string read_text_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error("lcsn::gl: cannot read " + path);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

const char* to_string(DataPath p) {
    switch (p) {
        case DataPath::Array: return "array";
        case DataPath::Block: return "block";
        case DataPath::Texture: return "texture";
    }
    return "?";
}

Defines data_defines(DataPath path, int data_size) {
    Defines d;
    d.emplace_back("LCSN_DATA_TEXTURE", path == DataPath::Texture ? "1" : "0");
    if (path == DataPath::Block) d.emplace_back("LCSN_DATA_BLOCK", "1");
    d.emplace_back("LCSN_DATA_SIZE", std::to_string(data_size));
    return d;
}

Defines feature_defines(const GpuData& data) {
    namespace L = gpu_layout;
    Defines d;
    if (!(data.features & L::kFeatureLrp)) d.emplace_back("LCSN_ENABLE_LRP", "0");
    if (!(data.features & L::kFeatureDensityLayers)) d.emplace_back("LCSN_ENABLE_DENSITY_LAYERS", "0");
    if (!(data.features & L::kFeatureDensityMaps)) d.emplace_back("LCSN_ENABLE_DENSITY_MAPS", "0");
    // One kernel loop per impulse: per point where every output layer allows it (the local arrays of
    // LCSN_FILTER_HOIST / LCSN_KERNEL_HOIST, off in the library by default), else per impulse for all
    // (both loops compiled in cost llvmpipe the sum of the two).
    if (data.features & L::kFeatureFilterPerImpulse) {
        d.emplace_back("LCSN_FILTER_HOIST", "0");
    } else {
        d.emplace_back("LCSN_FILTER_HOIST", "1");
        d.emplace_back("LCSN_ENABLE_FILTER_PER_IMPULSE", "0");
    }
    if (data.features & L::kFeatureKernelPerImpulse) {
        d.emplace_back("LCSN_KERNEL_HOIST", "0");
    } else {
        d.emplace_back("LCSN_KERNEL_HOIST", "1");
        d.emplace_back("LCSN_ENABLE_KERNEL_PER_IMPULSE", "0");
    }
    return d;
}

std::string library_file(Dialect d) {
    switch (d) {
        case Dialect::Glsl: return "glsl/lcsn.glsl";
        case Dialect::Es: return "glsl/lcsn_es.glsl";
        case Dialect::Hlsl: return "hlsl/lcsn.hlsl";
        case Dialect::GodotShim: return "godot/lcsn.gdshaderinc";
    }
    return "";
}

std::string godot_as_glsl_es(const std::string& gdshaderinc) {
    static const std::regex hint(kGodotHint);
    std::istringstream in(gdshaderinc);
    std::string line, out;
    while (std::getline(in, line)) out += std::regex_replace(line, hint, "$1;") + "\n";
    return out;
}

std::vector<ShaderPart> library_fragment(Dialect d, const std::string& version_line, const Defines& defines,
                                         const ShaderPart& main_part) {
    if (d == Dialect::Hlsl) throw Error("lcsn::gl: library_fragment() takes GLSL dialects; use hlsl_to_glsl()");
    ShaderPart prelude;
    prelude.name = "prelude";
    prelude.text = "#version " + version_line + "\n";
    if (d == Dialect::GodotShim) prelude.text += "precision highp float;\nprecision highp int;\nprecision highp sampler2D;\n";
    prelude.text += defines_text(defines);
    ShaderPart lib;
    lib.name = "shaderlib/" + library_file(d);
    lib.text = read_text_file(shaderlib_dir() + "/" + library_file(d));
    if (d == Dialect::GodotShim) {
        lib.name += " (as GLSL ES)";
        lib.text = godot_as_glsl_es(lib.text);
    }
    return {prelude, lib, main_part};
}

ToolPaths tool_paths() {
    ToolPaths t;
    if (const char* g = std::getenv("LCSN_GLSLANG"); g && *g) t.glslang = g;
    if (const char* s = std::getenv("LCSN_SPIRV_CROSS"); s && *s) t.spirv_cross = s;
    return t;
}

std::string tool_version(const std::string& tool) {
    const RunResult r = run(shell_quote(tool) + " --version");
    if (r.status != 0 && r.status != 1)
        throw Error("lcsn::gl: cannot run " + tool + " (exit " + std::to_string(r.status) + "): " + r.output);
    if (r.output.find("not found") != std::string::npos) throw Error("lcsn::gl: " + tool + " not found: " + r.output);
    return r.output.substr(0, r.output.find('\n'));
}

namespace {
// HLSL -> SPIR-V in `dir`; returns the .spv path. Throws ShaderError / Error.
std::string hlsl_to_spirv(const TempDir& dir, const std::string& hlsl_main, const Defines& defines, const std::string& prefix) {
    const ToolPaths tools = tool_paths();
    require_tool(tools.glslang, "glslang-tools");
    const std::string inc = shaderlib_dir() + "/hlsl";
    const std::string src = dir.path + "/main.hlsl";
    const std::string spv = dir.path + "/main.spv";
    write_text_file(src, defines_text(defines) + prefix + "#include \"lcsn.hlsl\"\n#line 1 \"hlsl main\"\n" + hlsl_main);
    const RunResult r = run(shell_quote(tools.glslang) + " -D -V -S frag -e main -I" + shell_quote(inc) + " " +
                            shell_quote(src) + " -o " + shell_quote(spv));
    if (r.status != 0) {
        // glslang names the file: ".../shaderlib/hlsl/lcsn.hlsl:123: ..." or "hlsl main:4: ...".
        std::string mapped = r.output;
        for (size_t at; (at = mapped.find(dir.path + "/")) != std::string::npos;) mapped.erase(at, dir.path.size() + 1);
        throw ShaderError("HLSL (glslangValidator -D -V -S frag) failed to compile:\n" + mapped, "HLSL", "fragment",
                          r.output, mapped);
    }
    return spv;
}
}  // namespace

size_t hlsl_compile_check(const std::string& hlsl_main, const Defines& defines, const std::string& prefix) {
    TempDir dir;
    const std::string spv = hlsl_to_spirv(dir, hlsl_main, defines, prefix);
    struct stat st {};
    if (stat(spv.c_str(), &st) != 0) throw Error("lcsn::gl: glslangValidator wrote no " + spv);
    return static_cast<size_t>(st.st_size);
}

std::string hlsl_to_glsl(const std::string& hlsl_main, const Defines& defines, int glsl_version, const std::string& prefix) {
    TempDir dir;
    const std::string spv = hlsl_to_spirv(dir, hlsl_main, defines, prefix);
    const ToolPaths tools = tool_paths();
    require_tool(tools.spirv_cross, "spirv-cross");
    const std::string out = dir.path + "/main.glsl";
    const RunResult r = run(shell_quote(tools.spirv_cross) + " " + shell_quote(spv) + " --version " +
                            std::to_string(glsl_version) + " --output " + shell_quote(out));
    if (r.status != 0) throw Error("lcsn::gl: spirv-cross failed on the HLSL dialect's SPIR-V: " + r.output);
    return read_text_file(out);
}

// ---- DataBinding ----
DataBinding::DataBinding(const GpuData& data, DataPath path, int data_size)
    : path_(path), data_size_(data_size), data_(data.data) {
    const int n = static_cast<int>(data.data.size());
    if (path == DataPath::Texture) {
        const std::vector<float> texels = gpu_texture_texels(data);
        texture_ = std::make_unique<Texture2D>(Format::RGBA32F, data.width, data.height, texels.data());
        return;
    }
    if (n > data_size)
        throw Error("lcsn::gl: the packed texture has " + std::to_string(n) + " vec4, more than LCSN_DATA_SIZE " +
                    std::to_string(data_size) + " of the " + to_string(path) + " data path");
    std::vector<glm::vec4> padded(static_cast<size_t>(data_size), glm::vec4(0.f));
    std::copy(data.data.begin(), data.data.end(), padded.begin());
    buffer_ = std::make_unique<UniformBuffer>(padded.data(), padded.size() * sizeof(glm::vec4));
}

void DataBinding::apply(const Program& program, int unit) const {
    const Functions& f = api();
    program.use();
    if (path_ == DataPath::Texture) {
        if (program.bind_sampler("lcsn_data_tex", unit) < 1)
            throw Error("lcsn::gl: the program has no sampler lcsn_data_tex (built for another data path?)");
        texture_->bind(unit);
        return;
    }
    // A plain uniform array, or a block (LCSN_DATA_BLOCK, or HLSL's cbuffer after SPIRV-Cross).
    GLint loc = program.uniform("lcsn_data");
    if (loc < 0) loc = program.uniform("lcsn_data[0]");
    if (loc >= 0 && path_ == DataPath::Array) {
        f.Uniform4fv(loc, static_cast<GLsizei>(data_.size()), &data_[0].x);
        check_error("glUniform4fv(lcsn_data)");
        return;
    }
    const int size = program.bind_block("lcsn_data", 0);
    if (size <= 0)
        throw Error("lcsn::gl: the program has neither the uniform array lcsn_data nor a block lcsn_data_* "
                    "(built for another data path?)");
    if (static_cast<size_t>(size) > static_cast<size_t>(data_size_) * sizeof(glm::vec4))
        throw Error("lcsn::gl: the program's data block is " + std::to_string(size) + " bytes, larger than the buffer");
    buffer_->bind(0);
}

// ---- GpuRenderer ----
GpuRenderer::GpuRenderer(const Context& context, Options options) : options_(std::move(options)), api_(context.info().api) {
    build_program({});
}

std::unique_ptr<Program> GpuRenderer::make_program(const Defines& features, const Defines& more) const {
    const bool es = api_ == Api::ES;
    Defines defines = data_defines(options_.path, options_.data_size);
    defines.insert(defines.end(), features.begin(), features.end());
    defines.insert(defines.end(), options_.extra_defines.begin(), options_.extra_defines.end());
    defines.insert(defines.end(), more.begin(), more.end());
    ShaderPart main_part{"GpuRenderer main", kRenderMain, 1};
    const std::string version = es ? "300 es" : "330 core";
    return std::make_unique<Program>(es ? "GLSL ES 3.00" : "GLSL 3.30", std::vector<ShaderPart>{fullscreen_vertex_shader(version)},
                                     library_fragment(es ? Dialect::Es : Dialect::Glsl, version, defines, main_part));
}

void GpuRenderer::build_program(const Defines& features) {
    program_ = make_program(features, {});
    program_features_.clear();
    for (const auto& [n, v] : features) program_features_ += n + "=" + v + ";";
    features_ = features;
    filtered_.reset();
    filtered_key_.clear();
}

GpuRenderer::~GpuRenderer() = default;

void GpuRenderer::set_texture(const CompiledTexture& tex) {
    GpuData gpu = pack_gpu_data(tex);
    auto binding = std::make_unique<DataBinding>(gpu, options_.path, options_.data_size);
    if (options_.asset_features) {
        Defines features = feature_defines(gpu);
        std::string key;
        for (const auto& [n, v] : features) key += n + "=" + v + ";";
        if (key != program_features_) build_program(features);  // throws before anything changes
    }
    gpu_ = std::move(gpu);
    binding_ = std::move(binding);
}

void GpuRenderer::set_model(const Texture& model, const std::string& file) {
    validate(model, file);
    set_texture(compile(model));
}

Image GpuRenderer::render(const RenderParams& rp) {
    if (!binding_) throw Error("lcsn::gl: GpuRenderer::render before set_texture");
    check_render_size(rp.width, rp.height);
    const Functions& f = api();
    Image img;
    img.width = rp.width;
    img.height = rp.height;
    img.channels = rp.channel == Channel::Value ? 1 : rp.channel == Channel::Gradient ? 2 : 3;
    img.pixels.assign(static_cast<size_t>(img.width) * img.height * img.channels, 0.f);
    const int tile = std::max(1, options_.tile);
    Target target(Format::RGBA32F, tile, tile);
    // Perspective or filtered: each pixel's point and derivatives from pixel_point (the CPU renderer's
    // mapping); filtered: the program with LCSN_RENDER_FILTERED 1 and LCSN_FILTER_SIGMA = filter_sigma.
    const bool per_pixel = rp.filter || rp.tilt_degrees != 0.0;
    if (rp.filter && !(rp.filter_sigma >= 0.f && std::isfinite(rp.filter_sigma)))
        throw std::invalid_argument("filter sigma must be finite and >= 0 (pixels)");
    if (!(rp.tilt_degrees >= 0.0 && rp.tilt_degrees <= kMaxTiltDegrees))
        throw std::invalid_argument("perspective tilt must be in [0, 63] degrees");
    Program* program = program_.get();
    if (rp.filter) {
        char sigma[64];
        std::snprintf(sigma, sizeof sigma, "%.9g", static_cast<double>(rp.filter_sigma));
        std::string lit = sigma;
        if (lit.find_first_of(".e") == std::string::npos) lit += ".0";
        if (!filtered_ || filtered_key_ != lit) {
            filtered_ = make_program(features_, {{"LCSN_RENDER_FILTERED", "1"}, {"LCSN_FILTER_SIGMA", lit}});
            filtered_key_ = lit;
        }
        program = filtered_.get();
    }
    binding_->apply(*program, 0);
    program->use();
    f.Uniform1i(program->uniform("lcsn_channel"), rp.channel == Channel::Value ? 0 : rp.channel == Channel::Gradient ? 1 : 2);
    f.Uniform1f(program->uniform("lcsn_bump"), rp.bump);
    program->bind_sampler("lcsn_points", 1);
    if (rp.filter) program->bind_sampler("lcsn_derivs", 2);
    std::vector<int32_t> pts(static_cast<size_t>(tile) * tile * 4u, 0);
    std::vector<float> derivs(rp.filter ? static_cast<size_t>(tile) * tile * 4u : 0u, 0.f);
    for (int j0 = 0; j0 < rp.height; j0 += tile) {
        for (int i0 = 0; i0 < rp.width; i0 += tile) {
            const int tw = std::min(tile, rp.width - i0), th = std::min(tile, rp.height - j0);
            for (int b = 0; b < th; ++b)
                for (int a = 0; a < tw; ++a) {
                    glm::dvec2 p = rp.origin + glm::dvec2(i0 + a + 0.5, j0 + b + 0.5) * rp.scale;
                    if (per_pixel) {
                        const PixelPoint pp = pixel_point(rp, i0 + a + 0.5, j0 + b + 0.5);
                        p = pp.p;
                        if (rp.filter) {
                            float* d = derivs.data() + (static_cast<size_t>(b) * tile + a) * 4u;
                            d[0] = static_cast<float>(pp.dpdx.x);
                            d[1] = static_cast<float>(pp.dpdx.y);
                            d[2] = static_cast<float>(pp.dpdy.x);
                            d[3] = static_cast<float>(pp.dpdy.y);
                        }
                    }
                    const Point q = split_point(p);
                    int32_t* t = pts.data() + (static_cast<size_t>(b) * tile + a) * 4u;
                    t[0] = q.cell.x;
                    t[1] = q.cell.y;
                    std::memcpy(&t[2], &q.offset.x, 4);
                    std::memcpy(&t[3], &q.offset.y, 4);
                }
            // Both textures created before either is bound (creating one binds it to the active unit).
            Texture2D points(Format::RGBA32I, tile, tile, pts.data());
            std::unique_ptr<Texture2D> dtex;
            if (rp.filter) dtex = std::make_unique<Texture2D>(Format::RGBA32F, tile, tile, derivs.data());
            points.bind(1);
            if (dtex) dtex->bind(2);
            binding_->apply(*program, 0);
            target.draw();
            const std::vector<float> px = target.read_float();
            for (int b = 0; b < th; ++b)
                for (int a = 0; a < tw; ++a)
                    for (int c = 0; c < img.channels; ++c)
                        img.pixels[(static_cast<size_t>(j0 + b) * img.width + (i0 + a)) * img.channels + c] =
                            px[(static_cast<size_t>(b) * tile + a) * 4u + c];
        }
    }
    return img;
}

}  // namespace lcsn::gl
