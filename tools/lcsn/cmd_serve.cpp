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
// Binds 127.0.0.1 only, answers only Host 127.0.0.1:PORT / localhost:PORT and same-origin POSTs, with a
// time limit per request (serve_server.hpp lists the checks). SIGINT / SIGTERM stop it cleanly (exit 0).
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
#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "serve_server.hpp"

// Defaults from the build (tools/CMakeLists.txt): the editor's build output and the repository's examples.
#ifndef LCSN_WEB_DIST_DIR
#define LCSN_WEB_DIST_DIR "integrations/web/dist"
#endif
#ifndef LCSN_EXAMPLES_DIR
#define LCSN_EXAMPLES_DIR "examples"
#endif

namespace lcsn::cli {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

int cmd_serve(int argc, char** argv) {
    CLI::App app{"Serve the web editor (integrations/web) on 127.0.0.1: its static files, the example assets, and "
                 "validation + GPU packing of edited assets by this build's core (docs/web-editor.md).",
                 "lcsn serve"};
    int port = 8080;
    std::string root = LCSN_WEB_DIST_DIR, examples = LCSN_EXAMPLES_DIR;
    size_t max_body = 8u << 20;
    bool json = false;
    double request_timeout = 10.0;
    std::vector<std::string> allow_origins;
    app.add_option("--port", port, "TCP port on 127.0.0.1 (default 8080; 0 = any free port, printed)")
        ->check(CLI::Range(0, 65535));
    app.add_option("--root", root, "Folder of the built editor (default: this build's " LCSN_WEB_DIST_DIR ")");
    app.add_option("--examples", examples, "Folder of example assets (default " LCSN_EXAMPLES_DIR ")");
    app.add_option("--max-body", max_body, "Largest accepted request body in bytes (default 8 MiB)")
        ->check(CLI::Range(size_t{1024}, size_t{1} << 30));
    app.add_option("--request-timeout", request_timeout,
                   "Seconds a whole request (headers and body) may take to arrive (default 10)")
        ->check(CLI::Range(0.1, 3600.0));
    app.add_option("--allow-origin", allow_origins,
                   "Also accept requests from this origin, e.g. http://localhost:5173 (a dev server's proxy); "
                   "repeatable")
        ->each([](const std::string& o) {
            if (o.rfind("http://", 0) != 0 || o.find('/', 7) != std::string::npos)
                throw CLI::ValidationError("--allow-origin", o + ": expected http://HOST:PORT");
        });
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

    EditorServer svr(ServeConfig{root, examples, max_body, request_timeout, allow_origins});
    if (!svr.root_ok()) {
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
    svr.set_port(bound);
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
