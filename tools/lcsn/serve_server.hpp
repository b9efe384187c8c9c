// The HTTP side of `lcsn serve` (cmd_serve.cpp parses the command line and runs it): routes, the checks
// every request passes, and the per-request time limit. Kept apart so that the fuzz target
// (tests/fuzz/fuzz_serve.cpp) drives exactly the server `lcsn serve` runs, in process.
//
// Every request is checked before it is routed (docs/reliability.md, "The local server"):
//   - Host must be 127.0.0.1:PORT or localhost:PORT (or an --allow-origin's host): else 421, so that a
//     DNS-rebinding page (evil.example resolving to 127.0.0.1) cannot talk to the server;
//   - a POST whose Origin is not the server's own (or an --allow-origin) gets 403, and so does one
//     that a browser marks Sec-Fetch-Site: cross-site / same-site; requests without Origin (curl, the
//     tests) pass: browsers always send it on a cross-origin POST;
//   - a body over --max-body gets 413 (the only 413); an invalid asset 422 with the loader's message;
//   - a request must arrive whole within the time limit (--request-timeout, default 10 s, headers and
//     body together), else 408; the reply then has 5 s more to be written.
// Malformed HTTP gets httplib's 400 (414 for a request line over 8 KiB, 431-like 400 for headers).
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include <httplib.h>

namespace lcsn::cli {

struct ServeConfig {
    std::filesystem::path root;       // the built editor (index.html)
    std::filesystem::path examples;   // example assets
    size_t max_body = size_t{8} << 20;
    double request_seconds = 10.0;    // a whole request (line, headers, body) must arrive within this
    std::vector<std::string> allowed_origins;  // extra origins besides http://127.0.0.1:PORT, http://localhost:PORT
};

class EditorServer : public httplib::Server {
public:
    explicit EditorServer(ServeConfig config);

    // Whether --root could be mounted (a folder).
    bool root_ok() const { return root_ok_; }

    // The port clients reach the server on: Host and Origin must name it. Set after binding.
    void set_port(int port) { port_ = port; }

    // Exchanges without a socket: the raw bytes a client sends (pipelined requests) in, the raw bytes
    // of each reply out, one string per request processed (what a client would read; a 100 Continue
    // comes first in its request's string). Same checks and routes as over TCP. For the fuzz target.
    std::vector<std::string> handle_bytes(const std::string& request);

    // The checks made before routing; an empty string when the request may go on, else the reason
    // (status in *status).
    std::string refusal(const httplib::Request& req, int* status) const;

private:
    bool process_and_close_socket(socket_t sock) override;

    ServeConfig config_;
    std::atomic<int> port_{0};
    bool root_ok_ = false;
};

}  // namespace lcsn::cli
