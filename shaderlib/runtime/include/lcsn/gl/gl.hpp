// lcsn GL runtime, part 1: headless OpenGL through EGL, a tiny entry-point loader, shader programs
// with error reports that name the dialect, the file and the line, and float / integer render
// targets. Used by the parity tests (tests/gpu) and meant for `lcsn render --backend gl`, the
// viewer and the GPU benchmark. No GLAD/GLEW: every GL function is loaded with eglGetProcAddress
// (EGL_KHR_get_all_proc_addresses), so the same table serves desktop GL and GLES contexts.
//
// Display selection (environment LCSN_EGL_PLATFORM): "surfaceless" (Mesa's
// EGL_PLATFORM_SURFACELESS_MESA: llvmpipe or a Mesa GPU driver, no X needed), "device"
// (EGL_EXT_platform_device: the first device that initialises, e.g. NVIDIA's driver), "default"
// (eglGetDisplay(EGL_DEFAULT_DISPLAY)), or unset = try them in that order.
#pragma once

#include <GL/glcorearb.h>

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace lcsn::gl {

// Every failure of this runtime: a missing driver or function, a context that cannot be created,
// an incomplete framebuffer, a GL error.
class Error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// ---- Entry points -----------------------------------------------------------------------------
#define LCSN_GL_FUNCTIONS(X)                                                        \
    X(PFNGLGETSTRINGPROC, GetString)                                                \
    X(PFNGLGETSTRINGIPROC, GetStringi)                                              \
    X(PFNGLGETINTEGERVPROC, GetIntegerv)                                            \
    X(PFNGLGETERRORPROC, GetError)                                                  \
    X(PFNGLCREATESHADERPROC, CreateShader)                                          \
    X(PFNGLSHADERSOURCEPROC, ShaderSource)                                          \
    X(PFNGLCOMPILESHADERPROC, CompileShader)                                        \
    X(PFNGLGETSHADERIVPROC, GetShaderiv)                                            \
    X(PFNGLGETSHADERINFOLOGPROC, GetShaderInfoLog)                                  \
    X(PFNGLDELETESHADERPROC, DeleteShader)                                          \
    X(PFNGLCREATEPROGRAMPROC, CreateProgram)                                        \
    X(PFNGLATTACHSHADERPROC, AttachShader)                                          \
    X(PFNGLLINKPROGRAMPROC, LinkProgram)                                            \
    X(PFNGLGETPROGRAMIVPROC, GetProgramiv)                                          \
    X(PFNGLGETPROGRAMINFOLOGPROC, GetProgramInfoLog)                                \
    X(PFNGLDELETEPROGRAMPROC, DeleteProgram)                                        \
    X(PFNGLUSEPROGRAMPROC, UseProgram)                                              \
    X(PFNGLGETUNIFORMLOCATIONPROC, GetUniformLocation)                              \
    X(PFNGLGETACTIVEUNIFORMPROC, GetActiveUniform)                                  \
    X(PFNGLUNIFORM1IPROC, Uniform1i)                                                \
    X(PFNGLUNIFORM2IPROC, Uniform2i)                                                \
    X(PFNGLUNIFORM1FPROC, Uniform1f)                                                \
    X(PFNGLUNIFORM2FPROC, Uniform2f)                                                \
    X(PFNGLUNIFORM4IPROC, Uniform4i)                                                \
    X(PFNGLUNIFORM4FVPROC, Uniform4fv)                                              \
    X(PFNGLGETUNIFORMBLOCKINDEXPROC, GetUniformBlockIndex)                          \
    X(PFNGLUNIFORMBLOCKBINDINGPROC, UniformBlockBinding)                            \
    X(PFNGLGETACTIVEUNIFORMBLOCKIVPROC, GetActiveUniformBlockiv)                    \
    X(PFNGLGETACTIVEUNIFORMBLOCKNAMEPROC, GetActiveUniformBlockName)                \
    X(PFNGLGENBUFFERSPROC, GenBuffers)                                              \
    X(PFNGLBINDBUFFERPROC, BindBuffer)                                              \
    X(PFNGLBUFFERDATAPROC, BufferData)                                              \
    X(PFNGLBINDBUFFERBASEPROC, BindBufferBase)                                      \
    X(PFNGLDELETEBUFFERSPROC, DeleteBuffers)                                        \
    X(PFNGLGENTEXTURESPROC, GenTextures)                                            \
    X(PFNGLBINDTEXTUREPROC, BindTexture)                                            \
    X(PFNGLTEXIMAGE2DPROC, TexImage2D)                                              \
    X(PFNGLTEXPARAMETERIPROC, TexParameteri)                                        \
    X(PFNGLACTIVETEXTUREPROC, ActiveTexture)                                        \
    X(PFNGLDELETETEXTURESPROC, DeleteTextures)                                      \
    X(PFNGLPIXELSTOREIPROC, PixelStorei)                                            \
    X(PFNGLGENFRAMEBUFFERSPROC, GenFramebuffers)                                    \
    X(PFNGLBINDFRAMEBUFFERPROC, BindFramebuffer)                                    \
    X(PFNGLFRAMEBUFFERTEXTURE2DPROC, FramebufferTexture2D)                          \
    X(PFNGLCHECKFRAMEBUFFERSTATUSPROC, CheckFramebufferStatus)                      \
    X(PFNGLDELETEFRAMEBUFFERSPROC, DeleteFramebuffers)                              \
    X(PFNGLDRAWBUFFERSPROC, DrawBuffers)                                            \
    X(PFNGLGENVERTEXARRAYSPROC, GenVertexArrays)                                    \
    X(PFNGLBINDVERTEXARRAYPROC, BindVertexArray)                                    \
    X(PFNGLDELETEVERTEXARRAYSPROC, DeleteVertexArrays)                              \
    X(PFNGLDRAWARRAYSPROC, DrawArrays)                                              \
    X(PFNGLVIEWPORTPROC, Viewport)                                                  \
    X(PFNGLREADPIXELSPROC, ReadPixels)                                              \
    X(PFNGLFINISHPROC, Finish)

struct Functions {
#define LCSN_GL_DECLARE(type, name) type name = nullptr;
    LCSN_GL_FUNCTIONS(LCSN_GL_DECLARE)
#undef LCSN_GL_DECLARE
};

// The loaded entry points (valid once a Context exists; the same for every context).
const Functions& api();

// Throws Error naming `what` when glGetError reports an error.
void check_error(const std::string& what);

// ---- Context ------------------------------------------------------------------------------------
enum class Api { Desktop, ES };

struct ContextInfo {
    Api api = Api::Desktop;
    int major = 0, minor = 0;        // context version obtained
    std::string platform;            // "surfaceless", "device" or "default"
    std::string vendor, renderer, version, glsl_version;
    std::vector<std::string> extensions;
    bool has_extension(const std::string& name) const;
    std::string summary() const;     // "OpenGL 4.5 core | llvmpipe (...) | Mesa ..."
};

// A headless context (no surface: render into framebuffer objects). Desktop: the highest 4.x core
// profile the driver gives (4.6 down to 4.0), else 3.3 core; ES: 3.0 or later. Not thread-safe.
class Context {
public:
    // Throws Error (with the EGL error code) when no display or context can be created.
    static std::unique_ptr<Context> create(Api api, int min_major = 0, int min_minor = 0);
    ~Context();
    Context(const Context&) = delete;
    Context& operator=(const Context&) = delete;

    void make_current();
    const ContextInfo& info() const { return info_; }

private:
    Context() = default;
    void* display_ = nullptr;        // EGLDisplay
    void* context_ = nullptr;        // EGLContext
    ContextInfo info_;
};

// ---- Programs -----------------------------------------------------------------------------------
// One piece of a shader's source, named for error messages (a file name, "prelude", "test main").
struct ShaderPart {
    std::string name;
    std::string text;
    int first_line = 1;              // line number of the text's first line in that file
};

// A compile or link failure. what() reads:
//   "<dialect> fragment shader failed to compile:\n<file>:<line>:<col>: <message>\n    <source line>\n..."
// followed by the driver's log as received.
class ShaderError : public Error {
public:
    ShaderError(const std::string& what, std::string dialect, std::string stage, std::string log, std::string mapped)
        : Error(what), dialect_(std::move(dialect)), stage_(std::move(stage)), log_(std::move(log)),
          mapped_(std::move(mapped)) {}
    const std::string& dialect() const { return dialect_; }
    const std::string& stage() const { return stage_; }     // "vertex", "fragment" or "link"
    const std::string& log() const { return log_; }         // the driver's info log, unchanged
    const std::string& mapped() const { return mapped_; }   // the log with locations as file:line

private:
    std::string dialect_, stage_, log_, mapped_;
};

// Joins parts into one GLSL source: part 0 must start with #version; every later part i is preceded
// by `#line <i * 100000 + first_line> <i>`, so the driver's (source string, line) pairs map back to
// (part, line) even where a driver ignores source-string numbers (Mesa prints 0); map_log() does it.
std::string assemble(const std::vector<ShaderPart>& parts);

// Rewrites a driver info log's locations ("S:L(C):" from Mesa, "S(L) :" from NVIDIA, "ERROR: S:L:"
// from others) as "<part name>:<line>[:<col>]:" and quotes the source line. Unknown formats pass
// through unchanged.
std::string map_log(const std::string& log, const std::vector<ShaderPart>& parts);

// Compiles one fragment shader without linking (throws ShaderError); for compile-only checks.
void compile_fragment_check(const std::string& dialect, const std::vector<ShaderPart>& fragment);

class Program {
public:
    // Compiles and links; throws ShaderError. `dialect` names the dialect in messages.
    Program(const std::string& dialect, const std::vector<ShaderPart>& vertex, const std::vector<ShaderPart>& fragment);
    ~Program();
    Program(Program&& o) noexcept : id_(o.id_) { o.id_ = 0; }
    Program& operator=(Program&&) = delete;
    Program(const Program&) = delete;

    GLuint id() const { return id_; }
    void use() const;
    // Uniform location; -1 when absent (optimised out).
    GLint uniform(const std::string& name) const;
    // Active uniforms / blocks whose name contains `part` (SPIRV-Cross renames resources).
    std::vector<std::string> active_uniforms() const;
    std::vector<std::string> active_blocks() const;
    // Binds every sampler uniform whose name contains `part` to texture unit `unit`; returns how many.
    int bind_sampler(const std::string& part, int unit) const;
    // Binds every uniform block whose name contains `part` to binding point `binding`; returns the
    // block's data size in bytes (0 when none).
    int bind_block(const std::string& part, int binding) const;

private:
    GLuint id_ = 0;
};

// ---- GPU resources -------------------------------------------------------------------------------
enum class Format { RGBA32F, RGBA32UI, RGBA32I };

class Texture2D {
public:
    // Uploads w x h texels of 4 channels (float / uint32 / int32 as the format says); nearest
    // filtering, no mipmaps, clamp to edge.
    Texture2D(Format format, int w, int h, const void* texels);
    ~Texture2D();
    Texture2D(const Texture2D&) = delete;
    Texture2D& operator=(const Texture2D&) = delete;
    void bind(int unit) const;
    GLuint id() const { return id_; }
    int width() const { return w_; }
    int height() const { return h_; }

private:
    GLuint id_ = 0;
    int w_ = 0, h_ = 0;
};

class UniformBuffer {
public:
    UniformBuffer(const void* data, size_t bytes);
    ~UniformBuffer();
    UniformBuffer(const UniformBuffer&) = delete;
    UniformBuffer& operator=(const UniformBuffer&) = delete;
    void bind(int binding) const;

private:
    GLuint id_ = 0;
};

// A framebuffer with one color attachment. ES contexts need EXT_color_buffer_float for RGBA32F.
class Target {
public:
    Target(Format format, int w, int h);
    ~Target();
    Target(const Target&) = delete;
    Target& operator=(const Target&) = delete;
    void bind() const;               // binds the framebuffer and sets the viewport to the whole target
    // Draws one full-screen triangle with `program` (bound by the caller) into the target.
    void draw() const;
    std::vector<float> read_float() const;      // RGBA32F: w * h * 4, row 0 at the bottom (GL order)
    std::vector<uint32_t> read_uint() const;    // RGBA32UI
    int width() const { return w_; }
    int height() const { return h_; }
    Format format() const { return format_; }

private:
    GLuint fbo_ = 0, tex_ = 0, vao_ = 0;
    int w_ = 0, h_ = 0;
    Format format_;
};

// The full-screen-triangle vertex shader for a dialect's #version line ("330 core", "300 es", ...).
ShaderPart fullscreen_vertex_shader(const std::string& version_line);

}  // namespace lcsn::gl
