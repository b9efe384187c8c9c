// `lcsn serve`: the local server of the web editor (integrations/web, docs/web-editor.md).
// It serves the built editor's static files and the two things the editor must not compute itself,
// so that the maths has one implementation: validation (the core's AssetError messages, verbatim)
// and packing (pack_gpu_data, the vec4 array the shader library reads).
//
//   GET  /api/examples          {"examples": [{"file": "fig6-fabric-weave.lcsn.json", "name": "..."}, ...]}
//   GET  /api/examples/FILE     the asset's JSON text, as stored
//   POST /api/pack?file=NAME    body: asset JSON text. 200 {"rows", "width", "vec4_count", "texels", "asset",
//                               "info"}: texels = base64 of the 256 x rows RGBA float32 texels, little-endian;
//                               asset = the canonical JSON (to_json) of the validated model; info = `lcsn info`.
//                               422 {"error", "path", "message"} when the asset is invalid.
//   GET  /...                   static files of --root (index.html for /)
//
// Binds 127.0.0.1 only. SIGINT / SIGTERM stop it cleanly (exit 0).
#include <pthread.h>
#include <signal.h>

#include <algorithm>
#include <csignal>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <httplib.h>
#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "lcsn/asset.hpp"
#include "lcsn/compiled.hpp"
#include "lcsn/gpu_pack.hpp"
#include "lcsn/pack.hpp"

// Defaults from the build (tools/CMakeLists.txt): the editor's build output and the repository's examples.
#ifndef LCSN_WEB_DIST_DIR
#define LCSN_WEB_DIST_DIR "integrations/web/dist"
#endif
#ifndef LCSN_EXAMPLES_DIR
#define LCSN_EXAMPLES_DIR "examples"
#endif

namespace lcsn::cli {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

constexpr const char* kAssetSuffix = ".lcsn.json";

// RFC 4648 base64 with padding.
std::string base64(const uint8_t* bytes, size_t n) {
    static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    out.reserve((n + 2) / 3 * 4);
    for (size_t i = 0; i < n; i += 3) {
        const uint32_t b0 = bytes[i], b1 = i + 1 < n ? bytes[i + 1] : 0u, b2 = i + 2 < n ? bytes[i + 2] : 0u;
        const uint32_t w = (b0 << 16) | (b1 << 8) | b2;
        out += kAlphabet[(w >> 18) & 63];
        out += kAlphabet[(w >> 12) & 63];
        out += i + 1 < n ? kAlphabet[(w >> 6) & 63] : '=';
        out += i + 2 < n ? kAlphabet[w & 63] : '=';
    }
    return out;
}

// An asset file name the examples folder may serve: a plain name ending in .lcsn.json (no folder part,
// so no path can leave the folder).
bool is_asset_name(const std::string& name) {
    const std::string suffix = kAssetSuffix;
    if (name.size() <= suffix.size() || name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0)
        return false;
    return std::all_of(name.begin(), name.end(), [](char c) {
        return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' || c == '_' ||
               c == '.';
    }) && name.front() != '.';
}

bool read_file(const fs::path& path, std::string& text) {
    std::ifstream f(path, std::ios::binary);
    if (!f) return false;
    std::ostringstream s;
    s << f.rdbuf();
    text = s.str();
    return static_cast<bool>(f) || f.eof();
}

void send_json(httplib::Response& res, int status, const Json& body) {
    res.status = status;
    res.set_content(body.dump(), "application/json");
}

void send_error(httplib::Response& res, int status, const std::string& message) {
    send_json(res, status, Json{{"error", message}});
}

Json list_examples(const fs::path& dir) {
    std::vector<std::string> files;
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(dir, ec))
        if (entry.is_regular_file() && is_asset_name(entry.path().filename().string()))
            files.push_back(entry.path().filename().string());
    std::sort(files.begin(), files.end());
    Json list = Json::array();
    for (const std::string& f : files) {
        // The display name is the asset's own "name" when the file parses as JSON; the list never fails
        // because of one broken file (loading it reports the error).
        std::string text, name;
        if (read_file(dir / f, text)) {
            const Json j = Json::parse(text, nullptr, false);
            if (j.is_object() && j.contains("name") && j["name"].is_string()) name = j["name"].get<std::string>();
        }
        list.push_back({{"file", f}, {"name", name}});
    }
    return Json{{"examples", list}};
}

// POST /api/pack: validate, compile and pack with the core, exactly as `lcsn pack` / `lcsn render` do.
// `file` names the asset in error messages; relative image paths (density `file`) resolve against the
// examples folder, where the editor's assets come from.
void handle_pack(const httplib::Request& req, httplib::Response& res, const fs::path& examples) {
    std::string file = req.has_param("file") ? req.get_param_value("file") : "";
    if (!file.empty() && !is_asset_name(file)) {
        send_error(res, 400, "file " + Json(file).dump() + ": expected a plain file name ending in .lcsn.json");
        return;
    }
    const std::string display = file.empty() ? std::string("<asset>") : file;
    Texture model;
    try {
        model = parse_asset(req.body, (examples / (file.empty() ? std::string("asset.lcsn.json") : file)).string());
    } catch (const AssetError& e) {
        // The core's own message, with the file named as the editor knows it rather than the server's path.
        const AssetError shown(display, e.path(), e.message());
        send_json(res, 422, Json{{"error", shown.what()}, {"path", e.path()}, {"message", e.message()}});
        return;
    }
    CompiledTexture tex;
    GpuData gpu;
    try {
        tex = compile(model);
        gpu = pack_gpu_data(tex);
    } catch (const std::exception& e) {
        send_json(res, 422, Json{{"error", display + ": " + e.what()}, {"path", ""}, {"message", e.what()}});
        return;
    }
    // The bytes of `lcsn pack`'s NAME.tex.f32: little-endian float32 texels (a browser's Float32Array
    // view is little-endian on every platform WebGL runs on).
    const std::string bytes = texture_raw(gpu);
    Json body;
    body["rows"] = gpu.height;
    body["width"] = gpu.width;
    body["vec4_count"] = gpu.data.size();
    body["texels"] = base64(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
    body["asset"] = Json::parse(to_json(model));
    body["info"] = texture_info(tex);
    send_json(res, 200, body);
}

}  // namespace

int cmd_serve(int argc, char** argv) {
    CLI::App app{"Serve the web editor (integrations/web) on 127.0.0.1: its static files, the example assets, and "
                 "validation + GPU packing of edited assets by this build's core (docs/web-editor.md).",
                 "lcsn serve"};
    int port = 8080;
    std::string root = LCSN_WEB_DIST_DIR, examples = LCSN_EXAMPLES_DIR;
    size_t max_body = 8u << 20;
    bool json = false;
    app.add_option("--port", port, "TCP port on 127.0.0.1 (default 8080; 0 = any free port, printed)")
        ->check(CLI::Range(0, 65535));
    app.add_option("--root", root, "Folder of the built editor (default: this build's " LCSN_WEB_DIST_DIR ")");
    app.add_option("--examples", examples, "Folder of example assets (default " LCSN_EXAMPLES_DIR ")");
    app.add_option("--max-body", max_body, "Largest accepted request body in bytes (default 8 MiB)")
        ->check(CLI::Range(size_t{1024}, size_t{1} << 30));
    app.add_flag("--json", json, "Print one JSON line on stdout once listening: {\"url\", \"port\", ...}");
    app.footer("Stops on Ctrl-C (SIGINT) or SIGTERM.\n"
               "Exit status: 0 stopped by a signal, 1 bad input (missing folder, port in use), 2 bad usage.");
    if (const int exit_code = parse_command_line(app, argc, argv, "serve"); exit_code >= 0) return exit_code;
    std::error_code ec;
    if (!fs::is_regular_file(fs::path(root) / "index.html", ec)) {
        std::cerr << "lcsn serve: error: --root " << root << ": no index.html there; build the editor with "
                  << "`npm ci && npm run build -- --outDir " << root << "` in integrations/web "
                  << "(or `cmake --build BUILD --target lcsn_web`), or pass --root\n";
        return kExitInput;
    }
    if (!fs::is_directory(examples, ec)) {
        std::cerr << "lcsn serve: error: --examples " << examples << ": not a folder\n";
        return kExitInput;
    }

    // Signals go to a waiting thread (sigwait), not to an asynchronous handler: Server::stop() is not
    // async-signal-safe. Blocked before any thread starts, so every server thread inherits the mask.
    // The default action first: a shell starts background jobs with SIGINT ignored, and an ignored
    // signal is discarded even while blocked, so sigwait would never see it.
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
    sigset_t stop_signals;
    sigemptyset(&stop_signals);
    sigaddset(&stop_signals, SIGINT);
    sigaddset(&stop_signals, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

    httplib::Server svr;
    svr.set_payload_max_length(max_body);  // larger bodies: 413
    svr.set_file_extension_and_mimetype_mapping("js", "text/javascript");
    svr.set_file_extension_and_mimetype_mapping("mjs", "text/javascript");
    svr.set_file_extension_and_mimetype_mapping("glsl", "text/plain");
    svr.set_file_extension_and_mimetype_mapping("json", "application/json");
    const fs::path examples_dir = examples;
    svr.Get("/api/examples", [&](const httplib::Request&, httplib::Response& res) {
        send_json(res, 200, list_examples(examples_dir));
    });
    svr.Get(R"(/api/examples/([^/]+))", [&](const httplib::Request& req, httplib::Response& res) {
        const std::string name = req.matches[1];
        std::string text;
        if (!is_asset_name(name) || !read_file(examples_dir / name, text)) {
            send_error(res, 404, "no example " + Json(name).dump() + " in " + examples_dir.string());
            return;
        }
        res.set_content(text, "application/json");
    });
    svr.Post("/api/pack", [&](const httplib::Request& req, httplib::Response& res) {
        handle_pack(req, res, examples_dir);
    });
    svr.set_error_handler([](const httplib::Request& req, httplib::Response& res) {
        if (!res.body.empty()) return;  // a handler already wrote its JSON error
        const std::string what = res.status == 413   ? "request body too large"
                                 : res.status == 404 ? "not found: " + req.path
                                                     : "HTTP " + std::to_string(res.status);
        send_error(res, res.status, what);
    });
    if (!svr.set_mount_point("/", root)) {
        std::cerr << "lcsn serve: error: --root " << root << ": cannot serve this folder\n";
        return kExitInput;
    }

    const char* host = "127.0.0.1";
    int bound = -1;
    if (port == 0) {
        bound = svr.bind_to_any_port(host);
    } else if (svr.bind_to_port(host, port)) {
        bound = port;
    }
    if (bound <= 0) {
        std::cerr << "lcsn serve: error: cannot listen on " << host << ":" << port << " (port in use?)\n";
        return kExitInput;
    }
    const std::string url = "http://" + std::string(host) + ":" + std::to_string(bound) + "/";
    if (json) {
        std::cout << Json{{"command", "serve"}, {"url", url}, {"port", bound},
                          {"root", fs::absolute(root).lexically_normal().string()},
                          {"examples", fs::absolute(examples).lexically_normal().string()}}.dump()
                  << std::endl;
    } else {
        std::cout << "lcsn serve: editor at " << url << " (Ctrl-C stops)" << std::endl;
    }

    std::thread listener([&svr] { svr.listen_after_bind(); });
    int received = 0;
    sigwait(&stop_signals, &received);
    svr.stop();
    listener.join();
    if (!json) std::cout << "lcsn serve: stopped" << std::endl;
    return kExitOk;
}

}  // namespace lcsn::cli
