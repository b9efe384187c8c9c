// The HTTP side of `lcsn serve`: see serve_server.hpp and cmd_serve.cpp (the routes).
#include "serve_server.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <utility>

#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "lcsn/asset.hpp"
#include "lcsn/compiled.hpp"
#include "lcsn/gpu_pack.hpp"
#include "lcsn/pack.hpp"

namespace lcsn::cli {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

// Extra time the reply has to be written once the request is in (a client that does not read).
constexpr double kWriteSeconds = 5.0;
// Idle wait for the next request of a kept-alive connection, and requests per connection.
constexpr int kKeepAliveSeconds = 5;
constexpr int kKeepAliveRequests = 16;

constexpr const char* kAssetSuffix = ".lcsn.json";

// A value from the request, quoted for a message (invalid UTF-8 replaced by U+FFFD).
std::string json_quoted(const std::string& s) { return Json(s).dump(-1, ' ', false, Json::error_handler_t::replace); }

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
    // Invalid UTF-8 from the request (a Host, a path) is replaced, never an exception.
    res.set_content(body.dump(-1, ' ', false, Json::error_handler_t::replace), "application/json");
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
        send_error(res, 400, "file " + json_quoted(file) + ": expected a plain file name ending in .lcsn.json");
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

// Set by the pre-routing check on the thread that processes the request: the connection is closed
// after the refusal (an unread body must not be taken for the next request).
thread_local bool t_refused = false;

bool wait_for(int fd, short events, Clock::time_point deadline) {
    for (;;) {
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
        if (left <= 0) return false;
        pollfd p{fd, events, 0};
        const int r = ::poll(&p, 1, static_cast<int>(std::min<long long>(left, 1000)));
        if (r > 0) return (p.revents & (events | POLLHUP | POLLERR)) != 0;
        if (r < 0 && errno != EINTR) return false;
    }
}

// A socket whose reads all end at one deadline (the whole request), and whose writes end kWriteSeconds
// after it: a client sending one byte every few seconds cannot hold a worker.
class DeadlineStream : public httplib::Stream {
public:
    DeadlineStream(int fd, Clock::time_point read_deadline)
        : fd_(fd),
          read_deadline_(read_deadline),
          write_deadline_(read_deadline + std::chrono::milliseconds(static_cast<int>(kWriteSeconds * 1000))) {}
    bool is_readable() const override { return wait_for(fd_, POLLIN, read_deadline_); }
    bool is_writable() const override { return wait_for(fd_, POLLOUT, write_deadline_); }
    ssize_t read(char* ptr, size_t size) override {
        if (!is_readable()) return -1;
        ssize_t n;
        do n = ::recv(fd_, ptr, size, 0);
        while (n < 0 && errno == EINTR);
        return n;
    }
    ssize_t write(const char* ptr, size_t size) override {
        if (!is_writable()) return -1;
        ssize_t n;
        do n = ::send(fd_, ptr, size, MSG_NOSIGNAL);
        while (n < 0 && errno == EINTR);
        return n;
    }
    void get_remote_ip_and_port(std::string& ip, int& port) const override { address(true, ip, port); }
    void get_local_ip_and_port(std::string& ip, int& port) const override { address(false, ip, port); }
    socket_t socket() const override { return fd_; }

private:
    void address(bool peer, std::string& ip, int& port) const {
        sockaddr_storage a{};
        socklen_t len = sizeof a;
        const int r = peer ? ::getpeername(fd_, reinterpret_cast<sockaddr*>(&a), &len)
                           : ::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len);
        ip.clear();
        port = 0;
        if (r != 0 || a.ss_family != AF_INET) return;
        const auto* in = reinterpret_cast<const sockaddr_in*>(&a);
        char buf[INET_ADDRSTRLEN] = {};
        if (::inet_ntop(AF_INET, &in->sin_addr, buf, sizeof buf)) ip = buf;
        port = ntohs(in->sin_port);
    }
    int fd_;
    Clock::time_point read_deadline_, write_deadline_;
};

// The request bytes in memory, the reply appended to a string.
class MemoryStream : public httplib::Stream {
public:
    MemoryStream(const std::string& in, size_t& pos, std::string& out) : in_(in), pos_(pos), out_(out) {}
    bool is_readable() const override { return pos_ < in_.size(); }
    bool is_writable() const override { return true; }
    ssize_t read(char* ptr, size_t size) override {
        const size_t n = std::min(size, in_.size() - pos_);
        std::copy_n(in_.data() + pos_, n, ptr);
        pos_ += n;
        return static_cast<ssize_t>(n);
    }
    ssize_t write(const char* ptr, size_t size) override {
        out_.append(ptr, size);
        return static_cast<ssize_t>(size);
    }
    void get_remote_ip_and_port(std::string& ip, int& port) const override {
        ip = "127.0.0.1";
        port = 40000;
    }
    void get_local_ip_and_port(std::string& ip, int& port) const override {
        ip = "127.0.0.1";
        port = 8080;
    }
    socket_t socket() const override { return INVALID_SOCKET; }

private:
    const std::string& in_;
    size_t& pos_;
    std::string& out_;
};

// "http://HOST:PORT" -> "HOST:PORT" (empty when it is not an http origin).
std::string origin_host(const std::string& origin) {
    const std::string scheme = "http://";
    if (origin.compare(0, scheme.size(), scheme) != 0) return "";
    const std::string rest = origin.substr(scheme.size());
    return rest.find('/') == std::string::npos ? rest : "";
}

}  // namespace

EditorServer::EditorServer(ServeConfig config) : config_(std::move(config)) {
    set_payload_max_length(config_.max_body);  // larger bodies: 413
    set_keep_alive_max_count(kKeepAliveRequests);
    set_keep_alive_timeout(kKeepAliveSeconds);
    set_file_extension_and_mimetype_mapping("js", "text/javascript");
    set_file_extension_and_mimetype_mapping("mjs", "text/javascript");
    set_file_extension_and_mimetype_mapping("glsl", "text/plain");
    set_file_extension_and_mimetype_mapping("json", "application/json");
    set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
        int status = 0;
        const std::string why = refusal(req, &status);
        if (why.empty()) return HandlerResponse::Unhandled;
        t_refused = true;
        res.set_header("Connection", "close");
        send_error(res, status, why);
        return HandlerResponse::Handled;
    });
    Get("/api/examples", [this](const httplib::Request&, httplib::Response& res) {
        send_json(res, 200, list_examples(config_.examples));
    });
    Get(R"(/api/examples/([^/]+))", [this](const httplib::Request& req, httplib::Response& res) {
        const std::string name = req.matches[1];
        std::string text;
        if (!is_asset_name(name) || !read_file(config_.examples / name, text)) {
            send_error(res, 404, "no example " + json_quoted(name) + " in " + config_.examples.string());
            return;
        }
        res.set_content(text, "application/json");
    });
    Post("/api/pack", [this](const httplib::Request& req, httplib::Response& res) {
        handle_pack(req, res, config_.examples);
    });
    set_error_handler([](const httplib::Request& req, httplib::Response& res) {
        if (!res.body.empty()) return;  // a handler already wrote its JSON error
        const std::string what = res.status == 413   ? "request body too large"
                                 : res.status == 404 ? "not found: " + req.path
                                 : res.status == 400 ? "malformed or incomplete HTTP request"
                                                     : "HTTP " + std::to_string(res.status);
        send_error(res, res.status, what);
    });
    // An exception a handler did not turn into a reply: 500 with its text, never httplib's header dump.
    set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr ep) {
        std::string what = "internal error";
        try {
            std::rethrow_exception(ep);
        } catch (const std::exception& e) {
            what += std::string(": ") + e.what();
        } catch (...) {
        }
        res.status = 500;
        send_error(res, 500, what);
    });
    root_ok_ = set_mount_point("/", config_.root.string());
}

std::string EditorServer::refusal(const httplib::Request& req, int* status) const {
    const std::string port = std::to_string(port_.load());
    const std::string host = req.get_header_value("Host");
    std::vector<std::string> hosts = {"127.0.0.1:" + port, "localhost:" + port};
    if (port == "80") hosts.insert(hosts.end(), {"127.0.0.1", "localhost"});
    for (const std::string& o : config_.allowed_origins) hosts.push_back(origin_host(o));
    if (std::find(hosts.begin(), hosts.end(), host) == hosts.end()) {
        *status = 421;
        return "Host " + json_quoted(host) + " is not this server (expected 127.0.0.1:" + port + " or localhost:" +
               port + ")";
    }
    if (req.method == "POST") {
        const std::string origin = req.get_header_value("Origin");
        std::vector<std::string> origins = {"http://127.0.0.1:" + port, "http://localhost:" + port};
        origins.insert(origins.end(), config_.allowed_origins.begin(), config_.allowed_origins.end());
        if (req.has_header("Origin") && std::find(origins.begin(), origins.end(), origin) == origins.end()) {
            *status = 403;
            return "cross-origin request from " + json_quoted(origin) + " refused (this server answers its own page, " +
                   origins[0] + ")";
        }
        const std::string site = req.get_header_value("Sec-Fetch-Site");
        if (!req.has_header("Origin") && (site == "cross-site" || site == "same-site")) {
            *status = 403;
            return "cross-origin request (Sec-Fetch-Site: " + site + ") refused";
        }
    }
    return "";
}

std::vector<std::string> EditorServer::handle_bytes(const std::string& request) {
    std::vector<std::string> replies;
    size_t pos = 0;
    for (int n = 0; n < kKeepAliveRequests && pos < request.size(); ++n) {
        std::string out;
        MemoryStream strm(request, pos, out);
        bool closed = false;
        t_refused = false;
        const bool ok = process_request(strm, n + 1 == kKeepAliveRequests, closed, nullptr);
        if (!out.empty()) replies.push_back(std::move(out));
        if (!ok || closed || t_refused) break;
    }
    return replies;
}

bool EditorServer::process_and_close_socket(socket_t sock) {
    bool ok = true;
    for (int n = 0; n < kKeepAliveRequests && is_running(); ++n) {
        // The first request may take the whole limit to start; a kept-alive connection idles kKeepAliveSeconds.
        const auto now = Clock::now();
        const auto limit = std::chrono::milliseconds(static_cast<long long>(config_.request_seconds * 1000));
        if (n > 0 && !wait_for(sock, POLLIN, now + std::chrono::seconds(kKeepAliveSeconds))) break;
        DeadlineStream strm(sock, Clock::now() + limit);
        bool closed = false;
        t_refused = false;
        ok = process_request(strm, n + 1 == kKeepAliveRequests, closed, nullptr);
        if (!ok || closed || t_refused) break;
    }
    ::shutdown(sock, SHUT_RDWR);
    ::close(sock);
    return ok;
}

}  // namespace lcsn::cli
