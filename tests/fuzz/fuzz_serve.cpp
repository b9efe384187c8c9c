// Fuzz target: `lcsn serve`'s request handling, in process. The input is the raw bytes a client sends
// (one or more pipelined HTTP/1.1 requests); EditorServer::handle_bytes runs them through the same
// server `lcsn serve` runs (httplib's parser, the Host / Origin checks, the routes, the core's
// loader and packer) without a socket. Findings: a crash, a sanitizer report, or a reply that is not
// "HTTP/1.1 NNN" with NNN in 200..499 (after an optional 100 Continue; a 5xx means an exception no
// handler turned into a reply).
// The server serves a temporary root (index.html) and examples folder (one asset), port 8080.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "serve_server.hpp"

namespace fs = std::filesystem;

namespace {

std::unique_ptr<lcsn::cli::EditorServer> g_server;

void write(const fs::path& p, const std::string& text) {
    std::ofstream f(p, std::ios::binary);
    f << text;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    const char* tmp = std::getenv("TMPDIR");
    const fs::path dir = fs::path(tmp && *tmp ? tmp : "/tmp") / ("lcsn_fuzz_serve_" + std::to_string(::getpid()));
    fs::create_directories(dir / "root");
    fs::create_directories(dir / "examples");
    write(dir / "root" / "index.html", "<!doctype html><title>lcsn</title>");
    write(dir / "examples" / "a.lcsn.json",
          R"({"format": "lcsn", "version": 1, "name": "a", "layers": [{"type": "spot", "kernels": [{"gaussians": [{}]}]}]})");
    lcsn::cli::ServeConfig config;
    config.root = dir / "root";
    config.examples = dir / "examples";
    config.max_body = 1 << 20;
    g_server = std::make_unique<lcsn::cli::EditorServer>(config);
    g_server->set_port(8080);
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const auto replies = g_server->handle_bytes(std::string(reinterpret_cast<const char*>(data), size));
    for (const std::string& reply : replies) {
        size_t at = 0;
        // An interim 100 Continue (Expect: 100-continue) precedes the final reply.
        if (reply.compare(0, 13, "HTTP/1.1 100 ") == 0) {
            const size_t end = reply.find("\r\n\r\n");
            at = end == std::string::npos ? reply.size() : end + 4;
        }
        if (reply.compare(at, 9, "HTTP/1.1 ") != 0 || reply.size() < at + 12 ||
            reply.find("\r\n\r\n", at) == std::string::npos) {
            std::fprintf(stderr, "fuzz_serve: not an HTTP/1.1 reply: %.80s\n", reply.c_str() + at);
            std::abort();
        }
        const int status = std::atoi(reply.c_str() + at + 9);
        if (status < 200 || status > 499) {
            std::fprintf(stderr, "fuzz_serve: status %d:\n%.400s\n", status, reply.c_str() + at);
            std::abort();
        }
    }
    return 0;
}
