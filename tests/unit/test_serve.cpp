// `lcsn serve` (tools/lcsn/cmd_serve.cpp), run as a separate process (LCSN_CLI) on an ephemeral port and
// spoken to over plain sockets: static files, examples, packing (bit-exact against the core), the
// core's validation messages verbatim, limits and a clean stop on SIGINT.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "lcsn/asset.hpp"
#include "lcsn/compiled.hpp"
#include "lcsn/gpu_pack.hpp"

namespace fs = std::filesystem;

namespace {

const char* kAsset = R"({
  "format": "lcsn", "version": 1, "name": "serve-test", "seed": 7,
  "layers": [
    {"type": "spot", "distribution": {"type": "poisson", "mean": 4},
     "kernels": [{"gaussians": [{"sigma": [0.1, 0.2], "center": [0.1, 0.0], "rotation": 0.3},
                                {"amplitude": -0.5, "sigma": [0.05, 0.05]}]}]},
    {"type": "lrp", "weight": 0.5,
     "strata": [{"cell_size": 2, "cosines": 4, "frequencies": [{"f": [0.5, 0.25]}, {"f": [1.0, 0.0]}]}]}
  ]
})";

const char* kBadAsset = R"({"format": "lcsn", "version": 1,
  "layers": [{"type": "spot", "kernels": [{"gaussians": [{"sigma": [0.1, 0.2]}, {"center": [9, 0]}]}]}]})";

void write_text(const fs::path& p, const std::string& text) {
    std::ofstream f(p, std::ios::binary);
    f << text;
}

struct Reply {
    int status = 0;
    std::string headers, body;
    std::string header(const std::string& name) const {
        std::istringstream s(headers);
        std::string line;
        while (std::getline(s, line)) {
            if (line.size() > name.size() && strncasecmp(line.c_str(), (name + ":").c_str(), name.size() + 1) == 0) {
                std::string v = line.substr(name.size() + 1);
                while (!v.empty() && (v.front() == ' ')) v.erase(0, 1);
                while (!v.empty() && (v.back() == '\r' || v.back() == ' ')) v.pop_back();
                return v;
            }
        }
        return "";
    }
};

// Raw bytes to the server, then its reply read to the end (status 0: no reply). `half_close` shuts the
// sending side after the bytes (the server sees the end of the request).
Reply raw(int port, const std::string& bytes, bool half_close = true) {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<uint16_t>(port));
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    Reply r;
    if (::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
        ::close(fd);
        return r;
    }
    for (size_t sent = 0; sent < bytes.size();) {
        const ssize_t n = ::send(fd, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL);
        if (n <= 0) break;
        sent += static_cast<size_t>(n);
    }
    if (half_close) ::shutdown(fd, SHUT_WR);
    std::string all;
    char buf[65536];
    for (ssize_t n; (n = ::recv(fd, buf, sizeof buf, 0)) > 0;) all.append(buf, static_cast<size_t>(n));
    ::close(fd);
    const size_t split = all.find("\r\n\r\n");
    if (split == std::string::npos || all.compare(0, 9, "HTTP/1.1 ") != 0) return r;
    r.headers = all.substr(0, split);
    r.body = all.substr(split + 4);
    r.status = std::atoi(all.c_str() + 9);
    return r;
}

// One HTTP/1.1 request with Connection: close; the reply read to the end. Host names the server
// (127.0.0.1:PORT) unless `headers` gives one.
Reply http(int port, const std::string& method, const std::string& target, const std::string& body = "",
           const std::string& headers = "") {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<uint16_t>(port));
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    Reply r;
    if (::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
        ::close(fd);
        return r;
    }
    std::string req = method + " " + target + " HTTP/1.1\r\nConnection: close\r\n" + headers;
    if (headers.find("Host:") == std::string::npos) req += "Host: 127.0.0.1:" + std::to_string(port) + "\r\n";
    if (method == "POST") req += "Content-Type: application/json\r\nContent-Length: " + std::to_string(body.size()) + "\r\n";
    req += "\r\n" + body;
    for (size_t sent = 0; sent < req.size();) {
        const ssize_t n = ::send(fd, req.data() + sent, req.size() - sent, MSG_NOSIGNAL);
        if (n <= 0) break;  // the server may refuse a large body early
        sent += static_cast<size_t>(n);
    }
    std::string all;
    char buf[65536];
    for (ssize_t n; (n = ::recv(fd, buf, sizeof buf, 0)) > 0;) all.append(buf, static_cast<size_t>(n));
    ::close(fd);
    const size_t split = all.find("\r\n\r\n");
    if (split == std::string::npos) return r;
    r.headers = all.substr(0, split);
    r.body = all.substr(split + 4);
    r.status = std::atoi(all.c_str() + all.find(' ') + 1);
    return r;
}

std::vector<uint8_t> unbase64(const std::string& s) {
    auto val = [](char c) -> int {
        if (c >= 'A' && c <= 'Z') return c - 'A';
        if (c >= 'a' && c <= 'z') return c - 'a' + 26;
        if (c >= '0' && c <= '9') return c - '0' + 52;
        return c == '+' ? 62 : c == '/' ? 63 : -1;
    };
    std::vector<uint8_t> out;
    uint32_t acc = 0;
    int bits = 0;
    for (char c : s) {
        const int v = val(c);
        if (v < 0) continue;  // '=' padding
        acc = (acc << 6) | static_cast<uint32_t>(v);
        bits += 6;
        if (bits >= 8) {
            bits -= 8;
            out.push_back(static_cast<uint8_t>(acc >> bits));
        }
    }
    return out;
}

// A server on an ephemeral port over a temporary root and examples folder.
class Serve : public ::testing::Test {
protected:
    void SetUp() override {
        std::string tmpl = (fs::temp_directory_path() / "lcsn-serve-XXXXXX").string();
        ASSERT_NE(::mkdtemp(tmpl.data()), nullptr);
        dir_ = tmpl;
        fs::create_directories(dir_ / "root" / "assets");
        fs::create_directories(dir_ / "examples");
        write_text(dir_ / "root" / "index.html", "<!doctype html><title>t</title>");
        write_text(dir_ / "root" / "assets" / "app.js", "export const x = 1;\n");
        write_text(dir_ / "examples" / "a.lcsn.json", kAsset);
        write_text(dir_ / "examples" / "notes.txt", "not an asset");
        write_text(dir_ / "secret.lcsn.json", "SECRET");
    }
    void TearDown() override {
        stop();
        std::error_code ec;
        fs::remove_all(dir_, ec);
    }

    // Starts `lcsn serve --port 0 --json ...`; returns the port read from its JSON line.
    int start(const std::vector<std::string>& extra = {}) {
        int out[2];
        if (::pipe(out) != 0) return -1;
        pid_ = ::fork();
        if (pid_ == 0) {
            ::dup2(out[1], 1);
            ::close(out[0]);
            ::close(out[1]);
            std::vector<std::string> args = {LCSN_CLI, "serve", "--port", "0", "--json", "--root",
                                             (dir_ / "root").string(), "--examples", (dir_ / "examples").string()};
            args.insert(args.end(), extra.begin(), extra.end());
            std::vector<char*> argv;
            for (auto& a : args) argv.push_back(a.data());
            argv.push_back(nullptr);
            ::execv(LCSN_CLI, argv.data());
            ::_exit(127);
        }
        ::close(out[1]);
        std::string line;
        char c;
        while (::read(out[0], &c, 1) == 1 && c != '\n') line += c;
        ::close(out[0]);
        const auto j = nlohmann::json::parse(line, nullptr, false);
        if (!j.is_object()) return -1;
        EXPECT_EQ(j["url"], "http://127.0.0.1:" + std::to_string(j["port"].get<int>()) + "/");
        return j["port"].get<int>();
    }

    // SIGINT, then the exit status (-1: still running after 5 s, then killed).
    int stop() {
        if (pid_ <= 0) return -1;
        ::kill(pid_, SIGINT);
        int status = 0;
        for (int i = 0; i < 500; ++i) {
            if (::waitpid(pid_, &status, WNOHANG) == pid_) {
                pid_ = -1;
                return WIFEXITED(status) ? WEXITSTATUS(status) : -2;
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(10));
        }
        ::kill(pid_, SIGKILL);
        ::waitpid(pid_, &status, 0);
        pid_ = -1;
        return -1;
    }

    fs::path dir_;
    pid_t pid_ = -1;
};

TEST_F(Serve, StaticFilesWithTheirTypes) {
    const int port = start();
    ASSERT_GT(port, 0);
    const Reply index = http(port, "GET", "/");
    EXPECT_EQ(index.status, 200);
    EXPECT_EQ(index.body, "<!doctype html><title>t</title>");
    EXPECT_EQ(index.header("Content-Type").rfind("text/html", 0), 0u) << index.headers;
    const Reply js = http(port, "GET", "/assets/app.js");
    EXPECT_EQ(js.status, 200);
    EXPECT_EQ(js.header("Content-Type"), "text/javascript");
    EXPECT_EQ(http(port, "GET", "/missing.js").status, 404);
    const Reply up = http(port, "GET", "/../secret.lcsn.json");
    EXPECT_TRUE(up.status >= 400 && up.body.find("SECRET") == std::string::npos) << up.status << " " << up.body;
    EXPECT_EQ(stop(), 0);
}

TEST_F(Serve, ListsAndServesExamplesOnly) {
    const int port = start();
    ASSERT_GT(port, 0);
    const Reply list = http(port, "GET", "/api/examples");
    ASSERT_EQ(list.status, 200);
    const auto j = nlohmann::json::parse(list.body);
    ASSERT_EQ(j["examples"].size(), 1u) << list.body;
    EXPECT_EQ(j["examples"][0]["file"], "a.lcsn.json");
    EXPECT_EQ(j["examples"][0]["name"], "serve-test");
    const Reply one = http(port, "GET", "/api/examples/a.lcsn.json");
    EXPECT_EQ(one.status, 200);
    EXPECT_EQ(one.body, kAsset);
    EXPECT_EQ(http(port, "GET", "/api/examples/notes.txt").status, 404);
    const Reply up = http(port, "GET", "/api/examples/..%2Fsecret.lcsn.json");
    EXPECT_TRUE(up.status == 404 && up.body.find("SECRET") == std::string::npos) << up.status << " " << up.body;
    const Reply missing = http(port, "GET", "/api/examples/none.lcsn.json");
    EXPECT_EQ(missing.status, 404);
    EXPECT_NE(nlohmann::json::parse(missing.body)["error"].get<std::string>().find("none.lcsn.json"), std::string::npos);
}

TEST_F(Serve, PacksBitExactlyLikeTheCore) {
    const int port = start();
    ASSERT_GT(port, 0);
    const Reply r = http(port, "POST", "/api/pack?file=a.lcsn.json", kAsset);
    ASSERT_EQ(r.status, 200) << r.body;
    EXPECT_EQ(r.header("Content-Type"), "application/json");
    const auto j = nlohmann::json::parse(r.body);
    const lcsn::Texture model = lcsn::parse_asset(kAsset, "a.lcsn.json");
    const lcsn::GpuData gpu = lcsn::pack_gpu_data(lcsn::compile(model));
    const std::vector<float> expected = lcsn::gpu_texture_texels(gpu);
    EXPECT_EQ(j["rows"], gpu.height);
    EXPECT_EQ(j["width"], 256);
    EXPECT_EQ(j["vec4_count"], gpu.data.size());
    const std::vector<uint8_t> bytes = unbase64(j["texels"].get<std::string>());
    ASSERT_EQ(bytes.size(), expected.size() * 4);
    for (size_t i = 0; i < expected.size(); ++i) {
        const uint32_t w = uint32_t(bytes[4 * i]) | uint32_t(bytes[4 * i + 1]) << 8 | uint32_t(bytes[4 * i + 2]) << 16 |
                           uint32_t(bytes[4 * i + 3]) << 24;
        uint32_t e;
        std::memcpy(&e, &expected[i], 4);
        ASSERT_EQ(w, e) << "texel float " << i;
    }
    // The canonical asset: what to_json writes, every field present.
    EXPECT_EQ(j["asset"], nlohmann::json::parse(lcsn::to_json(model)));
    EXPECT_EQ(j["info"]["name"], "serve-test");
}

TEST_F(Serve, RejectsInvalidAssetsWithTheCoresMessage) {
    const int port = start();
    ASSERT_GT(port, 0);
    std::string expected;
    try {
        lcsn::parse_asset(kBadAsset, "bad.lcsn.json");
    } catch (const lcsn::AssetError& e) {
        expected = e.what();
    }
    ASSERT_FALSE(expected.empty());
    const Reply r = http(port, "POST", "/api/pack?file=bad.lcsn.json", kBadAsset);
    EXPECT_EQ(r.status, 422);
    const auto j = nlohmann::json::parse(r.body);
    EXPECT_EQ(j["error"], expected);
    EXPECT_EQ(j["path"], "layers[0].kernels[0].gaussians[1].center[0]");
    // No file name given: named <asset>, as the core does.
    const Reply anon = http(port, "POST", "/api/pack", "{\"format\": \"lcsn\"}");
    EXPECT_EQ(anon.status, 422);
    EXPECT_EQ(nlohmann::json::parse(anon.body)["error"].get<std::string>().rfind("<asset>: ", 0), 0u) << anon.body;
    // A file name with a folder part is refused (it would anchor image paths elsewhere).
    EXPECT_EQ(http(port, "POST", "/api/pack?file=../x.lcsn.json", kAsset).status, 400);
    // The server still works.
    EXPECT_EQ(http(port, "POST", "/api/pack?file=a.lcsn.json", kAsset).status, 200);
}

TEST_F(Serve, RefusesBodiesOverTheLimit) {
    const int port = start({"--max-body", "4096"});
    ASSERT_GT(port, 0);
    const Reply big = http(port, "POST", "/api/pack", std::string(8192, ' '));
    EXPECT_EQ(big.status, 413);
    EXPECT_EQ(http(port, "POST", "/api/pack?file=a.lcsn.json", kAsset).status, 200);
}

TEST_F(Serve, StopsCleanlyOnSigint) {
    const int port = start();
    ASSERT_GT(port, 0);
    EXPECT_EQ(http(port, "GET", "/api/examples").status, 200);
    EXPECT_EQ(stop(), 0);
    EXPECT_EQ(http(port, "GET", "/api/examples").status, 0);  // nothing listens any more
}

TEST_F(Serve, BadSetupIsAnInputError) {
    const std::string cli = LCSN_CLI;
    const std::string no_root = "'" + cli + "' serve --port 0 --root '" + (dir_ / "none").string() + "' 2>&1";
    FILE* p = ::popen(no_root.c_str(), "r");
    ASSERT_NE(p, nullptr);
    std::string out;
    char buf[512];
    while (size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
    const int status = ::pclose(p);
    EXPECT_EQ(WEXITSTATUS(status), 1);
    EXPECT_NE(out.find("no index.html"), std::string::npos) << out;
    EXPECT_EQ(WEXITSTATUS(std::system(("'" + cli + "' serve --port 70000 >/dev/null 2>&1").c_str())), 2);
}

// ---- Hardening (issue 12; serve_server.hpp lists the checks) ----

TEST_F(Serve, AnswersOnlyItsOwnHost) {
    const int port = start();
    ASSERT_GT(port, 0);
    const std::string p = std::to_string(port);
    EXPECT_EQ(http(port, "GET", "/api/examples", "", "Host: localhost:" + p + "\r\n").status, 200);
    EXPECT_EQ(http(port, "GET", "/api/examples", "", "Host: 127.0.0.1:" + p + "\r\n").status, 200);
    // DNS rebinding: evil.example resolving to 127.0.0.1 sends its own name.
    for (const std::string& host : std::vector<std::string>{"evil.example:" + p, "evil.example", "127.0.0.1", "127.0.0.1:1", "localhost",
                                   "127.0.0.1:" + p + ".evil.example", ""}) {
        SCOPED_TRACE("Host: " + host);
        const Reply r = http(port, "GET", "/api/examples/a.lcsn.json", "", "Host: " + host + "\r\n");
        EXPECT_EQ(r.status, 421);
        EXPECT_EQ(r.body.find("\"format\""), std::string::npos) << r.body;  // no example leaks
        EXPECT_NE(nlohmann::json::parse(r.body)["error"].get<std::string>().find("is not this server"),
                  std::string::npos) << r.body;
        EXPECT_EQ(http(port, "POST", "/api/pack", kAsset, "Host: " + host + "\r\n").status, 421);
    }
    // No Host at all (HTTP/1.1 requires one).
    EXPECT_EQ(raw(port, "GET /api/examples HTTP/1.1\r\nConnection: close\r\n\r\n").status, 421);
}

TEST_F(Serve, RefusesCrossOriginPosts) {
    const int port = start();
    ASSERT_GT(port, 0);
    const std::string p = std::to_string(port);
    const Reply evil = http(port, "POST", "/api/pack?file=a.lcsn.json", kAsset, "Origin: http://evil.example\r\n");
    EXPECT_EQ(evil.status, 403);
    EXPECT_EQ(evil.body.find("texels"), std::string::npos);
    EXPECT_NE(evil.body.find("cross-origin request from"), std::string::npos) << evil.body;
    for (const std::string& origin : std::vector<std::string>{"http://127.0.0.1:1", "https://127.0.0.1:" + p, "null", "http://localhost"})
        EXPECT_EQ(http(port, "POST", "/api/pack", kAsset, "Origin: " + origin + "\r\n").status, 403) << origin;
    EXPECT_EQ(http(port, "POST", "/api/pack", kAsset, "Sec-Fetch-Site: cross-site\r\n").status, 403);
    // The editor's own page: same origin, by either name.
    EXPECT_EQ(http(port, "POST", "/api/pack", kAsset, "Origin: http://127.0.0.1:" + p + "\r\n").status, 200);
    EXPECT_EQ(http(port, "POST", "/api/pack", kAsset,
                   "Origin: http://localhost:" + p + "\r\nSec-Fetch-Site: same-origin\r\n").status, 200);
    // A refused POST with a body does not poison the connection: the server still answers.
    EXPECT_EQ(http(port, "GET", "/api/examples").status, 200);
}

TEST_F(Serve, AllowOriginAddsADevServer) {
    const int port = start({"--allow-origin", "http://localhost:5173"});
    ASSERT_GT(port, 0);
    EXPECT_EQ(http(port, "POST", "/api/pack", kAsset, "Host: localhost:5173\r\nOrigin: http://localhost:5173\r\n").status,
              200);
    EXPECT_EQ(http(port, "POST", "/api/pack", kAsset, "Origin: http://localhost:5174\r\n").status, 403);
}

TEST_F(Serve, LoaderLimitsAre422AndOnlyABigBodyIs413) {
    const int port = start({"--max-body", "65536"});
    ASSERT_GT(port, 0);
    // 20 KB of nesting: the loader's depth limit, with its message (it used to read 413).
    const std::string deep = std::string(10000, '[') + std::string(10000, ']');
    std::string expected;
    try {
        lcsn::parse_asset(deep, "deep.lcsn.json");
    } catch (const lcsn::AssetError& e) {
        expected = e.what();
    }
    ASSERT_NE(expected.find("nested deeper than 64 levels"), std::string::npos) << expected;
    const Reply r = http(port, "POST", "/api/pack?file=deep.lcsn.json", deep);
    EXPECT_EQ(r.status, 422) << r.body;
    EXPECT_EQ(nlohmann::json::parse(r.body)["error"], expected);
    // A long string: 422 with the limit's message.
    const std::string long_name = R"({"format":"lcsn","version":1,"name":")" + std::string(65537, 'n') + "\"}";
    const Reply s = http(port, "POST", "/api/pack", long_name);
    EXPECT_EQ(s.status, 413);  // over --max-body: 413, before the loader sees it
    const Reply big = http(port, "POST", "/api/pack", std::string(65537, ' '));
    EXPECT_EQ(big.status, 413);
    EXPECT_NE(big.body.find("request body too large"), std::string::npos);
}

TEST_F(Serve, LongStringIs422) {
    const int port = start();
    ASSERT_GT(port, 0);
    const std::string long_name = R"({"format":"lcsn","version":1,"name":")" + std::string(65537, 'n') + "\"}";
    const Reply s = http(port, "POST", "/api/pack", long_name);
    EXPECT_EQ(s.status, 422);
    EXPECT_EQ(nlohmann::json::parse(s.body)["message"], "string of 65537 bytes; strings must have at most 65536");
}

TEST_F(Serve, ConcurrentPacksMatchSequentialOnes) {
    const int port = start();
    ASSERT_GT(port, 0);
    // Three bodies: two valid assets and an invalid one; each reply is fixed by its body alone.
    nlohmann::json other = nlohmann::json::parse(kAsset);
    other["seed"] = 8;
    const std::vector<std::string> bodies = {kAsset, other.dump(), kBadAsset};
    std::vector<Reply> sequential;
    for (const std::string& b : bodies) sequential.push_back(http(port, "POST", "/api/pack?file=a.lcsn.json", b));
    ASSERT_EQ(sequential[0].status, 200);
    ASSERT_EQ(sequential[1].status, 200);
    ASSERT_EQ(sequential[2].status, 422);
    ASSERT_NE(sequential[0].body, sequential[1].body);
    constexpr int kClients = 32;
    std::vector<Reply> replies(kClients);
    std::vector<std::thread> clients;
    for (int i = 0; i < kClients; ++i)
        clients.emplace_back([&, i] { replies[i] = http(port, "POST", "/api/pack?file=a.lcsn.json", bodies[i % 3]); });
    for (std::thread& t : clients) t.join();
    for (int i = 0; i < kClients; ++i) {
        SCOPED_TRACE("client " + std::to_string(i));
        EXPECT_EQ(replies[i].status, sequential[i % 3].status);
        EXPECT_EQ(replies[i].body, sequential[i % 3].body);
    }
    EXPECT_EQ(http(port, "GET", "/api/examples").status, 200);  // still serving
}

TEST_F(Serve, MalformedHttpGets4xx) {
    const int port = start();
    ASSERT_GT(port, 0);
    const std::string host = "Host: 127.0.0.1:" + std::to_string(port) + "\r\n";
    const std::vector<std::string> requests = {
        "GARBAGE\r\n\r\n",
        "GET\r\n\r\n",
        "GET / HTTP/9.9\r\n" + host + "\r\n",
        "GET / HTTP/1.1\r\nno colon here\r\n\r\n",
        "GET /" + std::string(9000, 'a') + " HTTP/1.1\r\n" + host + "\r\n",
        "POST /api/pack HTTP/1.1\r\n" + host + "Content-Length: abc\r\n\r\n{}",
        "POST /api/pack HTTP/1.1\r\n" + host + "Content-Length: 100\r\n\r\n{\"short\": 1}",
        "POST /api/pack HTTP/1.1\r\n" + host + "Transfer-Encoding: chunked\r\n\r\nzz\r\nxx\r\n",
        std::string("\0\0\0\0\xff\xfe\r\n\r\n", 10),
        "GET /%zz%00 HTTP/1.1\r\n" + host + "\r\n",
        // Found by fuzz_serve: invalid UTF-8 in the Host made the refusal's JSON throw (500).
        "GET / HTTP/1.1\r\nHost: 127.0.0.1:80\xc8\xc8\r\n\r\n",
        "GET /\xc8\xc8 HTTP/1.1\r\n" + host + "\r\n",
    };
    for (const std::string& req : requests) {
        SCOPED_TRACE(req.substr(0, 60));
        const Reply r = raw(port, req);
        EXPECT_GE(r.status, 400) << r.headers;
        EXPECT_LT(r.status, 500) << r.headers;
    }
    EXPECT_EQ(http(port, "POST", "/api/pack?file=a.lcsn.json", kAsset).status, 200);  // still serving
    EXPECT_EQ(stop(), 0);
}

TEST_F(Serve, SlowRequestsAreCutOffAtTheTimeLimit) {
    const int port = start({"--request-timeout", "1"});
    ASSERT_GT(port, 0);
    // One byte every 200 ms: each read is quick, the whole request is not (httplib's own 5 s read
    // timeout alone would wait forever).
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<uint16_t>(port));
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ASSERT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
    const std::string req = "GET /api/examples HTTP/1.1\r\nX-Padding: " + std::string(200, 'p') + "\r\n\r\n";
    const auto t0 = std::chrono::steady_clock::now();
    bool cut = false;
    for (char c : req) {
        if (::send(fd, &c, 1, MSG_NOSIGNAL) != 1) {
            cut = true;
            break;
        }
        pollfd p{fd, POLLIN, 0};
        if (::poll(&p, 1, 200) > 0) {  // the server answered (and closes): the request was cut off
            cut = true;
            break;
        }
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::string all;
    char buf[4096];
    for (ssize_t n; (n = ::recv(fd, buf, sizeof buf, 0)) > 0;) all.append(buf, static_cast<size_t>(n));
    ::close(fd);
    EXPECT_TRUE(cut) << "the whole slow request went through in " << seconds << " s";
    EXPECT_LT(seconds, 10.0);  // 1 s limit; the full request would take 46 s
    EXPECT_TRUE(all.empty() || all.compare(0, 12, "HTTP/1.1 400") == 0 || all.compare(0, 12, "HTTP/1.1 408") == 0)
        << all.substr(0, 200);
    EXPECT_EQ(http(port, "GET", "/api/examples").status, 200);
}

}  // namespace
