#include "lcsn/gl/gl.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdlib>
#include <cstring>
#include <mutex>
#include <regex>
#include <sstream>

namespace lcsn::gl {
namespace {

Functions g_api;
bool g_loaded = false;
constexpr int kLineStride = 100000;  // see assemble()

std::string egl_error_name(EGLint e) {
    switch (e) {
        case EGL_SUCCESS: return "EGL_SUCCESS";
        case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
        case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
        case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
        case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
        case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
        case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
        case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
        case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
        case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
        default: break;
    }
    std::ostringstream o;
    o << "EGL error 0x" << std::hex << e;
    return o.str();
}

void load_functions() {
    if (g_loaded) return;
    std::string missing;
#define LCSN_GL_LOAD(type, name)                                                          \
    g_api.name = reinterpret_cast<type>(eglGetProcAddress("gl" #name));                   \
    if (!g_api.name) missing += std::string(missing.empty() ? "" : ", ") + "gl" #name;
    LCSN_GL_FUNCTIONS(LCSN_GL_LOAD)
#undef LCSN_GL_LOAD
    if (!missing.empty()) throw Error("lcsn::gl: eglGetProcAddress found no " + missing);
    g_loaded = true;
}

// One EGL display per process, chosen once.
struct Display {
    EGLDisplay dpy = EGL_NO_DISPLAY;
    std::string platform;
    std::string error;
};

Display open_display() {
    Display d;
    const char* env = std::getenv("LCSN_EGL_PLATFORM");
    const std::string want = env ? env : "";
    std::string tried;
    const auto get_platform = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
    const auto try_init = [&](EGLDisplay dpy, const std::string& name) {
        if (dpy == EGL_NO_DISPLAY) {
            tried += "  " + name + ": no display (" + egl_error_name(eglGetError()) + ")\n";
            return false;
        }
        EGLint major = 0, minor = 0;
        if (!eglInitialize(dpy, &major, &minor)) {
            tried += "  " + name + ": eglInitialize failed (" + egl_error_name(eglGetError()) + ")\n";
            return false;
        }
        d.dpy = dpy;
        d.platform = name;
        return true;
    };
    if ((want.empty() || want == "surfaceless") && get_platform) {
        if (try_init(get_platform(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr), "surfaceless")) return d;
    }
    if ((want.empty() || want == "device") && get_platform) {
        const auto query = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
        EGLDeviceEXT devices[16];
        EGLint n = 0;
        if (query && query(16, devices, &n)) {
            for (EGLint i = 0; i < n; ++i)
                if (try_init(get_platform(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr), "device")) return d;
        } else {
            tried += "  device: eglQueryDevicesEXT unavailable or failed\n";
        }
    }
    if (want.empty() || want == "default") {
        if (try_init(eglGetDisplay(EGL_DEFAULT_DISPLAY), "default")) return d;
    }
    d.error = "lcsn::gl: no EGL display could be initialised" +
              (want.empty() ? std::string() : " (LCSN_EGL_PLATFORM=" + want + ")") + ":\n" + tried +
              "Install Mesa's EGL (Debian: libegl1-mesa-dev libgl1-mesa-dri) or a GPU driver with EGL.";
    return d;
}

const Display& display() {
    static std::once_flag once;
    static Display d;
    std::call_once(once, [] { d = open_display(); });
    return d;
}

std::string gl_string(GLenum e) {
    const GLubyte* s = g_api.GetString(e);
    return s ? reinterpret_cast<const char*>(s) : "";
}

GLuint compile(GLenum stage, const std::vector<ShaderPart>& parts, const std::string& dialect) {
    const Functions& f = g_api;
    const std::string src = assemble(parts);
    const GLuint sh = f.CreateShader(stage);
    const char* p = src.c_str();
    f.ShaderSource(sh, 1, &p, nullptr);
    f.CompileShader(sh);
    GLint ok = 0, len = 0;
    f.GetShaderiv(sh, GL_COMPILE_STATUS, &ok);
    f.GetShaderiv(sh, GL_INFO_LOG_LENGTH, &len);
    std::string log(static_cast<size_t>(std::max(len, 1)), '\0');
    f.GetShaderInfoLog(sh, len, nullptr, log.data());
    log.resize(std::strlen(log.c_str()));
    if (!ok) {
        f.DeleteShader(sh);
        const std::string stage_name = stage == GL_VERTEX_SHADER ? "vertex" : "fragment";
        const std::string mapped = map_log(log, parts);
        throw ShaderError(dialect + " " + stage_name + " shader failed to compile:\n" + mapped +
                              "\n--- driver log ---\n" + log,
                          dialect, stage_name, log, mapped);
    }
    return sh;
}

GLenum internal_format(Format f) {
    switch (f) {
        case Format::RGBA32F: return GL_RGBA32F;
        case Format::RGBA32UI: return GL_RGBA32UI;
        case Format::RGBA32I: return GL_RGBA32I;
    }
    return GL_RGBA32F;
}
GLenum pixel_format(Format f) { return f == Format::RGBA32F ? GL_RGBA : GL_RGBA_INTEGER; }
GLenum pixel_type(Format f) {
    switch (f) {
        case Format::RGBA32F: return GL_FLOAT;
        case Format::RGBA32UI: return GL_UNSIGNED_INT;
        case Format::RGBA32I: return GL_INT;
    }
    return GL_FLOAT;
}

}  // namespace

const Functions& api() {
    if (!g_loaded) throw Error("lcsn::gl: no context created yet");
    return g_api;
}

void check_error(const std::string& what) {
    const GLenum e = g_api.GetError();
    if (e != GL_NO_ERROR) {
        std::ostringstream o;
        o << "lcsn::gl: GL error 0x" << std::hex << e << " in " << what;
        throw Error(o.str());
    }
}

// ---- ContextInfo ----
bool ContextInfo::has_extension(const std::string& name) const {
    for (const auto& e : extensions)
        if (e == name) return true;
    return false;
}

std::string ContextInfo::summary() const {
    std::ostringstream o;
    o << (api == Api::ES ? "OpenGL ES " : "OpenGL ") << major << "." << minor << (api == Api::ES ? "" : " core") << " | "
      << renderer << " | " << version << " | GLSL " << glsl_version << " | EGL " << platform;
    return o.str();
}

// ---- Context ----
std::unique_ptr<Context> Context::create(Api api, int min_major, int min_minor) {
    const Display& d = display();
    if (d.dpy == EGL_NO_DISPLAY) throw Error(d.error);
    const EGLDisplay dpy = d.dpy;
    if (!eglBindAPI(api == Api::ES ? EGL_OPENGL_ES_API : EGL_OPENGL_API))
        throw Error("lcsn::gl: eglBindAPI(" + std::string(api == Api::ES ? "EGL_OPENGL_ES_API" : "EGL_OPENGL_API") +
                    ") failed: " + egl_error_name(eglGetError()));
    // Surfaceless contexts need no config (EGL_KHR_no_config_context); fall back to a pbuffer-less config.
    EGLConfig config = EGL_NO_CONFIG_KHR;
    const char* exts = eglQueryString(dpy, EGL_EXTENSIONS);
    const bool no_config = exts && std::strstr(exts, "EGL_KHR_no_config_context");
    if (!no_config) {
        const EGLint attrs[] = {EGL_RENDERABLE_TYPE, api == Api::ES ? EGL_OPENGL_ES3_BIT : EGL_OPENGL_BIT,
                                EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_NONE};
        EGLint n = 0;
        if (!eglChooseConfig(dpy, attrs, &config, 1, &n) || n < 1)
            throw Error("lcsn::gl: no EGL config for " + std::string(api == Api::ES ? "OpenGL ES 3" : "OpenGL"));
    }
    std::vector<std::pair<int, int>> versions;
    if (api == Api::Desktop) versions = {{4, 6}, {4, 5}, {4, 4}, {4, 3}, {4, 2}, {4, 1}, {4, 0}, {3, 3}};
    else versions = {{3, 2}, {3, 1}, {3, 0}};
    EGLContext ctx = EGL_NO_CONTEXT;
    std::pair<int, int> got{0, 0};
    std::string last_error;
    for (const auto& v : versions) {
        if (v.first < min_major || (v.first == min_major && v.second < min_minor)) continue;
        std::vector<EGLint> attrs = {EGL_CONTEXT_MAJOR_VERSION, v.first, EGL_CONTEXT_MINOR_VERSION, v.second};
        if (api == Api::Desktop) {
            attrs.push_back(EGL_CONTEXT_OPENGL_PROFILE_MASK);
            attrs.push_back(EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT);
        }
        attrs.push_back(EGL_NONE);
        ctx = eglCreateContext(dpy, config, EGL_NO_CONTEXT, attrs.data());
        if (ctx != EGL_NO_CONTEXT) {
            got = v;
            break;
        }
        last_error = egl_error_name(eglGetError());
    }
    if (ctx == EGL_NO_CONTEXT)
        throw Error("lcsn::gl: cannot create an " + std::string(api == Api::ES ? "OpenGL ES 3.x" : "OpenGL core") +
                    " context (at least " + std::to_string(min_major) + "." + std::to_string(min_minor) +
                    ") on the EGL " + d.platform + " display: " + last_error);
    std::unique_ptr<Context> c(new Context());
    c->display_ = dpy;
    c->context_ = ctx;
    c->make_current();
    load_functions();
    ContextInfo& info = c->info_;
    info.api = api;
    info.platform = d.platform;
    info.vendor = gl_string(GL_VENDOR);
    info.renderer = gl_string(GL_RENDERER);
    info.version = gl_string(GL_VERSION);
    info.glsl_version = gl_string(GL_SHADING_LANGUAGE_VERSION);
    GLint major = 0, minor = 0, next = 0;
    g_api.GetIntegerv(GL_MAJOR_VERSION, &major);
    g_api.GetIntegerv(GL_MINOR_VERSION, &minor);
    info.major = major ? major : got.first;
    info.minor = major ? minor : got.second;
    g_api.GetIntegerv(GL_NUM_EXTENSIONS, &next);
    for (GLint i = 0; i < next; ++i) {
        const GLubyte* e = g_api.GetStringi(GL_EXTENSIONS, static_cast<GLuint>(i));
        if (e) info.extensions.emplace_back(reinterpret_cast<const char*>(e));
    }
    g_api.GetError();  // clear
    return c;
}

Context::~Context() {
    if (context_) {
        eglMakeCurrent(static_cast<EGLDisplay>(display_), EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        eglDestroyContext(static_cast<EGLDisplay>(display_), static_cast<EGLContext>(context_));
    }
}

void Context::make_current() {
    if (!eglBindAPI(info_.api == Api::ES ? EGL_OPENGL_ES_API : EGL_OPENGL_API) ||
        !eglMakeCurrent(static_cast<EGLDisplay>(display_), EGL_NO_SURFACE, EGL_NO_SURFACE, static_cast<EGLContext>(context_)))
        throw Error("lcsn::gl: eglMakeCurrent failed: " + egl_error_name(eglGetError()));
}

// ---- Programs ----
std::string assemble(const std::vector<ShaderPart>& parts) {
    std::string s;
    for (size_t i = 0; i < parts.size(); ++i) {
        // Part i's lines are numbered i * 100000 + its own line (Mesa prints source string 0 whatever
        // #line says; the number survives everywhere) and its source string is i.
        if (i > 0) s += "#line " + std::to_string(kLineStride * static_cast<int>(i) + parts[i].first_line) + " " + std::to_string(i) + "\n";
        s += parts[i].text;
        if (!s.empty() && s.back() != '\n') s += '\n';
    }
    return s;
}

std::string map_log(const std::string& log, const std::vector<ShaderPart>& parts) {
    // Mesa: "0:12(5): error: ...", NVIDIA: "0(12) : error C1008: ...", glslang-like: "ERROR: 0:12: ...".
    static const std::regex mesa(R"(^(\d+):(\d+)\((\d+)\):\s*(.*)$)");
    static const std::regex nvidia(R"(^(\d+)\((\d+)\)\s*:\s*(.*)$)");
    static const std::regex other(R"(^(ERROR|WARNING):\s*(\d+):(\d+):\s*(.*)$)");
    const auto source_line = [&](size_t part, int line) -> std::string {
        if (part >= parts.size()) return "";
        std::istringstream in(parts[part].text);
        std::string l;
        for (int n = parts[part].first_line; std::getline(in, l); ++n)
            if (n == line) return l;
        return "";
    };
    std::ostringstream out;
    std::istringstream in(log);
    std::string line;
    while (std::getline(in, line)) {
        std::smatch m;
        size_t part = 0;
        int ln = 0;
        std::string col, msg;
        if (std::regex_match(line, m, mesa)) {
            part = std::stoul(m[1]);
            ln = std::stoi(m[2]);
            col = m[3];
            msg = m[4];
        } else if (std::regex_match(line, m, nvidia)) {
            part = std::stoul(m[1]);
            ln = std::stoi(m[2]);
            msg = m[3];
        } else if (std::regex_match(line, m, other)) {
            part = std::stoul(m[2]);
            ln = std::stoi(m[3]);
            msg = std::string(m[1]) + ": " + std::string(m[4]);
        } else {
            out << line << "\n";
            continue;
        }
        if (ln >= kLineStride) {
            part = static_cast<size_t>(ln / kLineStride);
            ln %= kLineStride;
        }
        const std::string name = part < parts.size() ? parts[part].name : "<source " + std::to_string(part) + ">";
        out << name << ":" << ln << (col.empty() ? "" : ":" + col) << ": " << msg << "\n";
        const std::string src = source_line(part, ln);
        if (!src.empty()) out << "    " << src << "\n";
    }
    return out.str();
}

void compile_fragment_check(const std::string& dialect, const std::vector<ShaderPart>& fragment) {
    api().DeleteShader(compile(GL_FRAGMENT_SHADER, fragment, dialect));
}

Program::Program(const std::string& dialect, const std::vector<ShaderPart>& vertex, const std::vector<ShaderPart>& fragment) {
    const Functions& f = api();
    const GLuint vs = compile(GL_VERTEX_SHADER, vertex, dialect);
    GLuint fs = 0;
    try {
        fs = compile(GL_FRAGMENT_SHADER, fragment, dialect);
    } catch (...) {
        f.DeleteShader(vs);
        throw;
    }
    id_ = f.CreateProgram();
    f.AttachShader(id_, vs);
    f.AttachShader(id_, fs);
    f.LinkProgram(id_);
    f.DeleteShader(vs);
    f.DeleteShader(fs);
    GLint ok = 0, len = 0;
    f.GetProgramiv(id_, GL_LINK_STATUS, &ok);
    if (!ok) {
        f.GetProgramiv(id_, GL_INFO_LOG_LENGTH, &len);
        std::string log(static_cast<size_t>(std::max(len, 1)), '\0');
        f.GetProgramInfoLog(id_, len, nullptr, log.data());
        log.resize(std::strlen(log.c_str()));
        f.DeleteProgram(id_);
        id_ = 0;
        const std::string mapped = map_log(log, fragment);
        throw ShaderError(dialect + " program failed to link:\n" + mapped + "\n--- driver log ---\n" + log, dialect,
                          "link", log, mapped);
    }
}

Program::~Program() {
    if (id_ && g_loaded) g_api.DeleteProgram(id_);
}

void Program::use() const { api().UseProgram(id_); }

GLint Program::uniform(const std::string& name) const { return api().GetUniformLocation(id_, name.c_str()); }

std::vector<std::string> Program::active_uniforms() const {
    const Functions& f = api();
    GLint n = 0;
    f.GetProgramiv(id_, GL_ACTIVE_UNIFORMS, &n);
    std::vector<std::string> names;
    for (GLint i = 0; i < n; ++i) {
        char buf[512];
        GLsizei len = 0;
        GLint size = 0;
        GLenum type = 0;
        f.GetActiveUniform(id_, static_cast<GLuint>(i), sizeof buf, &len, &size, &type, buf);
        names.emplace_back(buf, static_cast<size_t>(len));
    }
    return names;
}

std::vector<std::string> Program::active_blocks() const {
    const Functions& f = api();
    GLint n = 0;
    f.GetProgramiv(id_, GL_ACTIVE_UNIFORM_BLOCKS, &n);
    std::vector<std::string> names;
    for (GLint i = 0; i < n; ++i) {
        char buf[512];
        GLsizei len = 0;
        f.GetActiveUniformBlockName(id_, static_cast<GLuint>(i), sizeof buf, &len, buf);
        names.emplace_back(buf, static_cast<size_t>(len));
    }
    return names;
}

int Program::bind_sampler(const std::string& part, int unit) const {
    const Functions& f = api();
    use();
    int count = 0;
    for (const std::string& name : active_uniforms()) {
        if (name.find(part) == std::string::npos) continue;
        const GLint loc = f.GetUniformLocation(id_, name.c_str());
        if (loc < 0) continue;
        f.Uniform1i(loc, unit);
        ++count;
    }
    check_error("bind_sampler(" + part + ")");
    return count;
}

int Program::bind_block(const std::string& part, int binding) const {
    const Functions& f = api();
    const auto names = active_blocks();
    for (size_t i = 0; i < names.size(); ++i) {
        if (names[i].find(part) == std::string::npos) continue;
        f.UniformBlockBinding(id_, static_cast<GLuint>(i), static_cast<GLuint>(binding));
        GLint size = 0;
        f.GetActiveUniformBlockiv(id_, static_cast<GLuint>(i), GL_UNIFORM_BLOCK_DATA_SIZE, &size);
        check_error("bind_block(" + part + ")");
        return size;
    }
    return 0;
}

// ---- Resources ----
Texture2D::Texture2D(Format format, int w, int h, const void* texels) : w_(w), h_(h) {
    const Functions& f = api();
    GLint max_size = 0;
    f.GetIntegerv(GL_MAX_TEXTURE_SIZE, &max_size);
    if (w > max_size || h > max_size)
        throw Error("lcsn::gl: texture " + std::to_string(w) + "x" + std::to_string(h) + " exceeds GL_MAX_TEXTURE_SIZE " +
                    std::to_string(max_size));
    f.GenTextures(1, &id_);
    f.BindTexture(GL_TEXTURE_2D, id_);
    f.PixelStorei(GL_UNPACK_ALIGNMENT, 4);
    f.TexImage2D(GL_TEXTURE_2D, 0, static_cast<GLint>(internal_format(format)), w, h, 0, pixel_format(format),
                 pixel_type(format), texels);
    f.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    f.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    f.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    f.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    f.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
    check_error("texture upload " + std::to_string(w) + "x" + std::to_string(h));
}

Texture2D::~Texture2D() {
    if (id_ && g_loaded) g_api.DeleteTextures(1, &id_);
}

void Texture2D::bind(int unit) const {
    const Functions& f = api();
    f.ActiveTexture(GL_TEXTURE0 + static_cast<GLenum>(unit));
    f.BindTexture(GL_TEXTURE_2D, id_);
}

UniformBuffer::UniformBuffer(const void* data, size_t bytes) {
    const Functions& f = api();
    f.GenBuffers(1, &id_);
    f.BindBuffer(GL_UNIFORM_BUFFER, id_);
    f.BufferData(GL_UNIFORM_BUFFER, static_cast<GLsizeiptr>(bytes), data, GL_STATIC_DRAW);
    check_error("uniform buffer upload");
}

UniformBuffer::~UniformBuffer() {
    if (id_ && g_loaded) g_api.DeleteBuffers(1, &id_);
}

void UniformBuffer::bind(int binding) const { api().BindBufferBase(GL_UNIFORM_BUFFER, static_cast<GLuint>(binding), id_); }

Target::Target(Format format, int w, int h) : w_(w), h_(h), format_(format) {
    const Functions& f = api();
    f.GenTextures(1, &tex_);
    f.BindTexture(GL_TEXTURE_2D, tex_);
    f.TexImage2D(GL_TEXTURE_2D, 0, static_cast<GLint>(internal_format(format)), w, h, 0, pixel_format(format),
                 pixel_type(format), nullptr);
    f.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    f.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    f.GenFramebuffers(1, &fbo_);
    f.BindFramebuffer(GL_FRAMEBUFFER, fbo_);
    f.FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, tex_, 0);
    const GLenum status = f.CheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
        std::ostringstream o;
        o << "lcsn::gl: framebuffer " << (format == Format::RGBA32F ? "RGBA32F" : "RGBA32UI/I") << " " << w << "x" << h
          << " incomplete (status 0x" << std::hex << status << ")";
        if (format == Format::RGBA32F) o << "; an OpenGL ES context needs EXT_color_buffer_float";
        throw Error(o.str());
    }
    const GLenum buf = GL_COLOR_ATTACHMENT0;
    f.DrawBuffers(1, &buf);
    f.GenVertexArrays(1, &vao_);
    check_error("render target");
}

Target::~Target() {
    if (!g_loaded) return;
    if (vao_) g_api.DeleteVertexArrays(1, &vao_);
    if (fbo_) g_api.DeleteFramebuffers(1, &fbo_);
    if (tex_) g_api.DeleteTextures(1, &tex_);
}

void Target::bind() const {
    const Functions& f = api();
    f.BindFramebuffer(GL_FRAMEBUFFER, fbo_);
    f.Viewport(0, 0, w_, h_);
}

void Target::draw() const {
    const Functions& f = api();
    bind();
    f.BindVertexArray(vao_);
    f.DrawArrays(GL_TRIANGLES, 0, 3);
    check_error("draw");
}

std::vector<float> Target::read_float() const {
    const Functions& f = api();
    bind();
    std::vector<float> px(static_cast<size_t>(w_) * static_cast<size_t>(h_) * 4u);
    f.PixelStorei(GL_PACK_ALIGNMENT, 4);
    f.ReadPixels(0, 0, w_, h_, GL_RGBA, GL_FLOAT, px.data());
    check_error("glReadPixels(GL_RGBA, GL_FLOAT)");
    return px;
}

std::vector<uint32_t> Target::read_uint() const {
    const Functions& f = api();
    bind();
    std::vector<uint32_t> px(static_cast<size_t>(w_) * static_cast<size_t>(h_) * 4u);
    f.PixelStorei(GL_PACK_ALIGNMENT, 4);
    f.ReadPixels(0, 0, w_, h_, GL_RGBA_INTEGER, GL_UNSIGNED_INT, px.data());
    check_error("glReadPixels(GL_RGBA_INTEGER, GL_UNSIGNED_INT)");
    return px;
}

ShaderPart fullscreen_vertex_shader(const std::string& version_line) {
    ShaderPart p;
    p.name = "fullscreen.vert";
    p.text = "#version " + version_line +
             "\n"
             "// One triangle covering the viewport: vertices (-1,-1), (3,-1), (-1,3).\n"
             "void main() {\n"
             "    vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));\n"
             "    gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);\n"
             "}\n";
    return p;
}

}  // namespace lcsn::gl
