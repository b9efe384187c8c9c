// Fuzz target: `lcsn serve`'s request handling, in process. The input is the raw bytes a client sends
// (one or more pipelined HTTP/1.1 requests); EditorServer::handle_bytes runs them through the same
// server `lcsn serve` runs (httplib's parser, the Host / Origin checks, the routes, the core's
// loader and packer) without a socket. Findings: a crash, a sanitizer report, or a reply that is not
// "HTTP/1.1 NNN" with NNN in 200..499 (a 5xx means an exception no handler turned into a reply).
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
    const std::string reply = g_server->handle_bytes(std::string(reinterpret_cast<const char*>(data), size));
    // Every reply in the output: status line, headers, Content-Length bytes of body.
    size_t at = 0;
    while (at < reply.size()) {
        if (reply.compare(at, 9, "HTTP/1.1 ") != 0 || reply.size() < at + 12) {
            std::fprintf(stderr, "fuzz_serve: not a status line at byte %zu: %.60s\n", at, reply.c_str() + at);
            std::abort();
        }
        const int status = std::atoi(reply.c_str() + at + 9);
        if (status < 200 || status > 499) {
            std::fprintf(stderr, "fuzz_serve: status %d:\n%.400s\n", status, reply.c_str() + at);
            std::abort();
        }
        const size_t end = reply.find("\r\n\r\n", at);
        if (end == std::string::npos) {
            std::fprintf(stderr, "fuzz_serve: reply headers without an end\n");
            std::abort();
        }
        size_t length = 0;
        const std::string head = reply.substr(at, end - at);
        const size_t cl = head.find("Content-Length: ");
        if (cl != std::string::npos) length = std::strtoul(head.c_str() + cl + 16, nullptr, 10);
        at = end + 4 + length;
    }
    return 0;
}
