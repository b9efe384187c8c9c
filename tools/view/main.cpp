// `lcsn-view ASSET`: a window showing an asset rendered by the shader library (GpuRenderer).
//   drag: pan    wheel: zoom about the cursor    1 / 2 / 3: value / gradient / normal view
//   F: filtered (anti-aliased, lcsn_eval_filtered) / unfiltered    S: screenshot (lcsn-view-NNN.png)
//   R: reset the view    Esc / Q: quit
// The asset and the shader library files are polled every frame (mtime) and reloaded when they change;
// on an error the last good image stays and the error is printed on stderr.
// Test mode: --screenshot OUT.png --frames N renders N frames, saves the window's contents and exits;
// --keys KEYS (e.g. F) presses those keys, one per frame from the second frame on, through the same key
// callback as the keyboard (so a test drives the key handling without an X input event).
//
// Options: --size WxH (window, default 768x768), --origin X,Y and --scale S (as lcsn render: texture
// point at the top-left corner, texture units per pixel), --bump B (normal view), --filter (start filtered:
// each pixel's footprint is its pixel, docs/model.md section 12).
//
// The window's context is created through EGL (GLFW_EGL_CONTEXT_API), so lcsn::gl's entry points
// (loaded with eglGetProcAddress when the headless bootstrap context is created) serve it too.
// Display: the rendered image is mapped to 8-bit colour on the CPU exactly as `lcsn render -o X.png`
// maps it (value: clamp to [0, 1]; gradient: 0.5 + g * 0.5 / max |g|; normal: as rendered), uploaded as a
// float texture and drawn one texel per pixel.
#include "lcsn/gl/gl.hpp"  // GL/glcorearb.h, before GLFW (which then includes no GL header)
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "lcsn/asset.hpp"
#include "lcsn/compiled.hpp"
#include "lcsn/gl/gl.hpp"
#include "lcsn/gl/shaderlib.hpp"
#include "lcsn/image_io.hpp"
#include "lcsn/render.hpp"

namespace gl = lcsn::gl;

namespace {

const char* kUsage =
    "usage: lcsn-view ASSET [--size WxH] [--origin X,Y] [--scale S] [--bump B] [--channel value|gradient|normal]\n"
    "                 [--filter] [--screenshot OUT.png --frames N [--keys KEYS]]\n"
    "keys: drag pan, wheel zoom, 1/2/3 value/gradient/normal, F filtered on/off, S screenshot, R reset, Esc/Q quit\n";

const char* kDisplayMain = R"(#version 330 core
uniform sampler2D lcsn_view_image;
uniform int lcsn_view_height;
out vec4 lcsn_color;
void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    lcsn_color = vec4(texelFetch(lcsn_view_image, ivec2(p.x, lcsn_view_height - 1 - p.y), 0).rgb, 1.0);
}
)";

double mtime(const std::string& path) {
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) return -1.0;
    return double(st.st_mtim.tv_sec) + 1e-9 * double(st.st_mtim.tv_nsec);
}

struct View {
    lcsn::RenderParams rp;
    glm::dvec2 origin0;
    double scale0 = 0.0;
    bool dirty = true;
    bool dragging = false;
    double last_x = 0.0, last_y = 0.0;
    bool screenshot_key = false, quit = false;
};

void key_cb(GLFWwindow* w, int key, int, int action, int) {
    if (action != GLFW_PRESS) return;
    View& v = *static_cast<View*>(glfwGetWindowUserPointer(w));
    switch (key) {
        case GLFW_KEY_1: v.rp.channel = lcsn::Channel::Value; v.dirty = true; break;
        case GLFW_KEY_2: v.rp.channel = lcsn::Channel::Gradient; v.dirty = true; break;
        case GLFW_KEY_3: v.rp.channel = lcsn::Channel::Normal; v.dirty = true; break;
        case GLFW_KEY_F:
            v.rp.filter = !v.rp.filter;
            v.dirty = true;
            std::fprintf(stderr, "lcsn-view: %s\n", v.rp.filter ? "filtered (anti-aliased)" : "unfiltered");
            break;
        case GLFW_KEY_S: v.screenshot_key = true; break;
        case GLFW_KEY_R: v.rp.origin = v.origin0; v.rp.scale = v.scale0; v.dirty = true; break;
        case GLFW_KEY_ESCAPE:
        case GLFW_KEY_Q: v.quit = true; break;
        default: break;
    }
}

void button_cb(GLFWwindow* w, int button, int action, int) {
    View& v = *static_cast<View*>(glfwGetWindowUserPointer(w));
    if (button != GLFW_MOUSE_BUTTON_LEFT) return;
    v.dragging = action == GLFW_PRESS;
    glfwGetCursorPos(w, &v.last_x, &v.last_y);
}

// Window coordinates -> framebuffer pixels.
double fb_ratio(GLFWwindow* w) {
    int ww = 0, wh = 0, fw = 0, fh = 0;
    glfwGetWindowSize(w, &ww, &wh);
    glfwGetFramebufferSize(w, &fw, &fh);
    return ww > 0 ? double(fw) / ww : 1.0;
}

void cursor_cb(GLFWwindow* w, double x, double y) {
    View& v = *static_cast<View*>(glfwGetWindowUserPointer(w));
    if (!v.dragging) return;
    const double k = fb_ratio(w) * v.rp.scale;
    v.rp.origin -= glm::dvec2(x - v.last_x, y - v.last_y) * k;
    v.last_x = x;
    v.last_y = y;
    v.dirty = true;
}

void scroll_cb(GLFWwindow* w, double, double dy) {
    View& v = *static_cast<View*>(glfwGetWindowUserPointer(w));
    double x = 0, y = 0;
    glfwGetCursorPos(w, &x, &y);
    const glm::dvec2 px = glm::dvec2(x, y) * fb_ratio(w);
    const glm::dvec2 p = v.rp.origin + px * v.rp.scale;  // the texture point under the cursor stays put
    v.rp.scale *= std::pow(0.85, dy);
    v.rp.origin = p - px * v.rp.scale;
    v.dirty = true;
}

// The rendered image as RGB in [0, 1], mapped like `lcsn render -o X.png`.
std::vector<float> display_rgb(const lcsn::Image& img) {
    const size_t n = size_t(img.width) * img.height;
    std::vector<float> rgb(n * 4, 1.f);
    const auto c01 = [](float v) { return std::min(std::max(v, 0.f), 1.f); };
    if (img.channels == 2) {
        const double s = lcsn::default_gradient_scale(img);
        for (size_t i = 0; i < n; ++i) {
            rgb[4 * i + 0] = c01(float(0.5 + s * img.pixels[2 * i]));
            rgb[4 * i + 1] = c01(float(0.5 + s * img.pixels[2 * i + 1]));
            rgb[4 * i + 2] = 0.f;
        }
    } else {
        for (size_t i = 0; i < n; ++i)
            for (int c = 0; c < 3; ++c)
                rgb[4 * i + c] = c01(img.pixels[i * img.channels + (img.channels == 1 ? 0 : c)]);
    }
    return rgb;
}

// Reads the window's back buffer (after drawing, before swapping) and writes an 8-bit RGB PNG.
void save_screenshot(const std::string& path, int w, int h) {
    const gl::Functions& f = gl::api();
    std::vector<unsigned char> px(size_t(w) * h * 3);
    f.BindFramebuffer(GL_FRAMEBUFFER, 0);
    f.PixelStorei(GL_PACK_ALIGNMENT, 1);
    f.ReadPixels(0, 0, w, h, GL_RGB, GL_UNSIGNED_BYTE, px.data());
    gl::check_error("screenshot");
    lcsn::Image img;
    img.width = w;
    img.height = h;
    img.channels = 3;
    img.pixels.resize(px.size());
    for (int y = 0; y < h; ++y)  // GL rows bottom-up -> image rows top-down
        for (int i = 0; i < w * 3; ++i) img.pixels[size_t(h - 1 - y) * w * 3 + i] = px[size_t(y) * w * 3 + i] / 255.f;
    lcsn::WriteOptions wo;
    wo.bits = 8;
    lcsn::write_image(img, path, wo);
    std::printf("lcsn-view: wrote %s (%dx%d)\n", path.c_str(), w, h);
    std::fflush(stdout);
}

bool parse_pair(const char* s, double& a, double& b, char sep) {
    char* end = nullptr;
    a = std::strtod(s, &end);
    if (!end || (*end != sep && !(sep == 'x' && *end == 'X'))) return false;
    b = std::strtod(end + 1, &end);
    return end && *end == '\0';
}

// The command line (see kUsage). `help`: -h / --help was given (usage printed, exit 0).
struct Options {
    std::string asset, screenshot;
    std::vector<int> keys;              // --keys: GLFW key codes, pressed one per frame from frame 1
    int frames = 0, width = 768, height = 768;
    bool help = false;
};

Options parse_options(int argc, char** argv, View& v) {
    Options o;
    v.rp.scale = 1.0 / 64.0;
    for (int i = 1; i < argc; ++i) {
        std::string a = argv[i], inline_value;
        bool has_inline = false;
        if (a.rfind("--", 0) == 0 && a.find('=') != std::string::npos) {  // --option=value
            inline_value = a.substr(a.find('=') + 1);
            a = a.substr(0, a.find('='));
            has_inline = true;
        }
        const auto next = [&]() -> const char* {
            if (has_inline) return inline_value.c_str();
            if (i + 1 >= argc) throw std::invalid_argument(a + ": missing value");
            return argv[++i];
        };
        double x = 0, y = 0;
        if (a == "--size") {
            if (!parse_pair(next(), x, y, 'x') || x < 1 || y < 1) throw std::invalid_argument("--size: WxH expected");
            o.width = int(x), o.height = int(y);
        } else if (a == "--origin") {
            if (!parse_pair(next(), x, y, ',')) throw std::invalid_argument("--origin: X,Y expected");
            v.rp.origin = {x, y};
        } else if (a == "--scale") {
            v.rp.scale = std::strtod(next(), nullptr);
            if (!(v.rp.scale > 0.0)) throw std::invalid_argument("--scale: must be > 0");
        } else if (a == "--bump") {
            v.rp.bump = float(std::strtod(next(), nullptr));
        } else if (a == "--channel") {
            const std::string c = next();
            v.rp.channel = c == "gradient" ? lcsn::Channel::Gradient : c == "normal" ? lcsn::Channel::Normal : lcsn::Channel::Value;
        } else if (a == "--filter") {
            v.rp.filter = true;
        } else if (a == "--screenshot") {
            o.screenshot = next();
        } else if (a == "--frames") {
            o.frames = std::atoi(next());
            if (o.frames < 1) throw std::invalid_argument("--frames: must be >= 1");
        } else if (a == "--keys") {
            for (const char* k = next(); *k; ++k) {
                const char c = char(std::toupper(static_cast<unsigned char>(*k)));
                if (c == '1' || c == '2' || c == '3') o.keys.push_back(GLFW_KEY_1 + (c - '1'));
                else if (c == 'F') o.keys.push_back(GLFW_KEY_F);
                else if (c == 'R') o.keys.push_back(GLFW_KEY_R);
                else throw std::invalid_argument(std::string("--keys: unknown key '") + *k + "' (expected 1, 2, 3, F or R)");
            }
        } else if (a == "-h" || a == "--help") {
            o.help = true;
            return o;
        } else if (!a.empty() && a[0] == '-') {
            throw std::invalid_argument("unknown option " + a);
        } else if (o.asset.empty()) {
            o.asset = a;
        } else {
            throw std::invalid_argument("one asset expected");
        }
    }
    if (o.asset.empty()) throw std::invalid_argument("an asset is required");
    if (!o.screenshot.empty() && o.frames == 0) o.frames = 1;
    if (!o.keys.empty() && o.screenshot.empty()) throw std::invalid_argument("--keys: only with --screenshot (test mode)");
    v.origin0 = v.rp.origin;
    v.scale0 = v.rp.scale;
    return o;
}

// ---- setup: the window (an EGL context through GLFW) and its input callbacks ----
GLFWwindow* open_window(const Options& o, View& v) {
    glfwSetErrorCallback([](int code, const char* msg) { std::fprintf(stderr, "lcsn-view: GLFW error %d: %s\n", code, msg); });
    if (!glfwInit()) throw std::runtime_error("glfwInit failed (no display? run under xvfb-run -a)");
    glfwWindowHint(GLFW_CONTEXT_CREATION_API, GLFW_EGL_CONTEXT_API);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    glfwWindowHint(GLFW_RESIZABLE, o.screenshot.empty() ? GLFW_TRUE : GLFW_FALSE);
    GLFWwindow* win = glfwCreateWindow(o.width, o.height, ("lcsn-view " + o.asset).c_str(), nullptr, nullptr);
    if (!win) {
        glfwTerminate();
        throw std::runtime_error("glfwCreateWindow failed (an OpenGL 3.3 core context through EGL is needed)");
    }
    glfwMakeContextCurrent(win);
    glfwSwapInterval(o.screenshot.empty() ? 1 : 0);
    glfwSetWindowUserPointer(win, &v);
    glfwSetKeyCallback(win, key_cb);
    glfwSetMouseButtonCallback(win, button_cb);
    glfwSetCursorPosCallback(win, cursor_cb);
    glfwSetScrollCallback(win, scroll_cb);
    const gl::Functions& f = gl::api();
    std::printf("lcsn-view: %s | %s\n", reinterpret_cast<const char*>(f.GetString(GL_RENDERER)),
                reinterpret_cast<const char*>(f.GetString(GL_VERSION)));
    std::fflush(stdout);
    return win;
}

// A renderer compiled on the current (the window's) context, holding `tex`.
std::unique_ptr<gl::GpuRenderer> make_renderer(gl::Context& boot, const lcsn::CompiledTexture& tex) {
    auto r = std::make_unique<gl::GpuRenderer>(boot);
    r->set_texture(tex);
    return r;
}

// What the frame loop draws with: the renderer (the shader library on the window's context), the
// watched files, the display program and the last good image.
struct Scene {
    gl::Context& boot;
    std::string asset, lib;
    lcsn::CompiledTexture tex;
    double asset_t = 0.0, lib_t = 0.0;  // mtimes of the last load
    std::unique_ptr<gl::GpuRenderer> renderer;
    gl::Program display;
    GLuint vao = 0;
    std::unique_ptr<gl::Texture2D> shown;
    int shot = 0;                       // next S-key screenshot number

    Scene(gl::Context& b, const std::string& asset_path, lcsn::CompiledTexture t)
        : boot(b), asset(asset_path), lib(gl::shaderlib_dir() + "/" + gl::library_file(gl::Dialect::Glsl)),
          tex(std::move(t)), asset_t(mtime(asset)), lib_t(mtime(lib)),
          renderer(make_renderer(boot, tex)),
          display("GLSL 3.30 (viewer)", {gl::fullscreen_vertex_shader("330 core")},
                  {gl::ShaderPart{"lcsn-view display", kDisplayMain, 1}}) {
        gl::api().GenVertexArrays(1, &vao);
    }
    ~Scene() { gl::api().DeleteVertexArrays(1, &vao); }
};

// ---- reload: the shader library, then the asset, when their mtimes change; errors keep the last good image ----
void reload_changed(Scene& sc, View& v) {
    const double lt = mtime(sc.lib), at = mtime(sc.asset);
    if (lt != sc.lib_t) {
        sc.lib_t = lt;
        try {
            sc.renderer = make_renderer(sc.boot, sc.tex);
            v.dirty = true;
            std::fprintf(stderr, "lcsn-view: reloaded %s\n", sc.lib.c_str());
        } catch (const std::exception& e) {
            std::fprintf(stderr, "lcsn-view: %s\n", e.what());
        }
    }
    if (at != sc.asset_t) {
        sc.asset_t = at;
        try {
            lcsn::CompiledTexture t = lcsn::compile(lcsn::load_asset(sc.asset));
            sc.renderer->set_texture(t);
            sc.tex = std::move(t);
            v.dirty = true;
            std::fprintf(stderr, "lcsn-view: reloaded %s\n", sc.asset.c_str());
        } catch (const std::exception& e) {
            std::fprintf(stderr, "lcsn-view: %s\n", e.what());
        }
    }
}

// Renders the view again if it changed, then draws the last good image one texel per pixel.
void draw(Scene& sc, View& v, int fw, int fh) {
    const gl::Functions& f = gl::api();
    if (!sc.shown || sc.shown->width() != fw || sc.shown->height() != fh) v.dirty = true;
    if (v.dirty) {
        v.rp.width = fw;
        v.rp.height = fh;
        try {
            const lcsn::Image img = sc.renderer->render(v.rp);
            const std::vector<float> rgb = display_rgb(img);
            sc.shown = std::make_unique<gl::Texture2D>(gl::Format::RGBA32F, fw, fh, rgb.data());
        } catch (const std::exception& e) {
            std::fprintf(stderr, "lcsn-view: %s\n", e.what());
        }
        v.dirty = false;
    }
    f.BindFramebuffer(GL_FRAMEBUFFER, 0);
    f.Viewport(0, 0, fw, fh);
    if (sc.shown) {
        sc.display.use();
        sc.shown->bind(0);
        f.Uniform1i(sc.display.uniform("lcsn_view_image"), 0);
        f.Uniform1i(sc.display.uniform("lcsn_view_height"), fh);
        f.BindVertexArray(sc.vao);
        f.DrawArrays(GL_TRIANGLES, 0, 3);
        gl::check_error("display");
    }
}

// ---- frame loop: events, reload, draw, screenshots; until the window closes, Q / Esc, or the test frames ----
void frame_loop(GLFWwindow* win, Scene& sc, View& v, const Options& o) {
    for (int frame = 0; !glfwWindowShouldClose(win) && !v.quit; ++frame) {
        glfwPollEvents();
        if (frame >= 1 && size_t(frame - 1) < o.keys.size()) key_cb(win, o.keys[size_t(frame - 1)], 0, GLFW_PRESS, 0);
        reload_changed(sc, v);
        int fw = 0, fh = 0;
        glfwGetFramebufferSize(win, &fw, &fh);
        if (fw < 1 || fh < 1) continue;
        draw(sc, v, fw, fh);
        if (!o.screenshot.empty() && frame + 1 >= o.frames) {
            save_screenshot(o.screenshot, fw, fh);
            break;
        }
        if (v.screenshot_key) {
            v.screenshot_key = false;
            char name[64];
            std::snprintf(name, sizeof name, "lcsn-view-%03d.png", sc.shot++);
            try {
                save_screenshot(name, fw, fh);
            } catch (const std::exception& e) {
                std::fprintf(stderr, "lcsn-view: %s\n", e.what());
            }
        }
        glfwSwapBuffers(win);
        if (o.screenshot.empty() && !v.dirty) glfwWaitEventsTimeout(0.25);  // keeps polling the files
    }
}

int run(int argc, char** argv) {
    View v;
    const Options o = parse_options(argc, argv, v);
    if (o.help) {
        std::fputs(kUsage, stdout);
        return 0;
    }
    // Validate the asset before any window or GPU work.
    lcsn::CompiledTexture tex = lcsn::compile(lcsn::load_asset(o.asset));
    // Bootstrap context: loads the GL entry points (eglGetProcAddress) that the window's EGL context uses.
    std::unique_ptr<gl::Context> boot = gl::Context::create(gl::Api::Desktop);
    GLFWwindow* win = open_window(o, v);
    {
        Scene sc(*boot, o.asset, std::move(tex));
        frame_loop(win, sc, v, o);
    }
    glfwDestroyWindow(win);
    glfwTerminate();
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    try {
        return run(argc, argv);
    } catch (const std::invalid_argument& e) {
        std::fprintf(stderr, "lcsn-view: error: %s\n%s", e.what(), kUsage);
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "lcsn-view: error: %s\n", e.what());
        return 1;
    }
}
