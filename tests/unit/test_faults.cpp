// Faults end to end (docs/reliability.md, "Faults"): a full disk, an unwritable output folder and an
// interruption during `lcsn render`, `lcsn fit` (with and without --report) and `lcsn pack` (run as
// separate processes, LCSN_CLI)
// leave no partial file and no temporary file; the failures exit 1 naming the path.
// The full disk is a 64 KiB tmpfs where this process may mount one (root), and always also a file
// size limit (RLIMIT_FSIZE, `ulimit -f`: writes fail with EFBIG, as on a full disk, anywhere).
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "../common/test_files.hpp"

namespace fs = std::filesystem;
using lcsn::test::TempDir;

namespace {

const std::string kExample = std::string(LCSN_SOURCE_DIR) + "/examples/fig6-fabric-weave.lcsn.json";

struct Result {
    int rc = -1;
    std::string err;
};

// `sh -c SCRIPT` in `dir`, stderr captured.
Result sh(const fs::path& dir, const std::string& script) {
    const fs::path err = dir.parent_path() / (dir.filename().string() + ".stderr");
    const std::string cmd = "cd '" + dir.string() + "' && (" + script + ") 2> '" + err.string() + "' > /dev/null";
    const int st = std::system(cmd.c_str());
    Result r;
    r.rc = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    std::ifstream in(err);
    std::ostringstream s;
    s << in.rdbuf();
    r.err = s.str();
    fs::remove(err);
    return r;
}

std::vector<std::string> listing(const fs::path& dir) {
    std::vector<std::string> names;
    for (const auto& e : fs::recursive_directory_iterator(dir)) names.push_back(fs::relative(e.path(), dir).string());
    std::sort(names.begin(), names.end());
    return names;
}

std::string joined(const std::vector<std::string>& v) {
    std::string s;
    for (const auto& x : v) s += x + " ";
    return s;
}

const std::string cli() { return std::string("'") + LCSN_CLI + "'"; }

// The writers (render, pack, fit, fit with a report), each told to write into `out` (a folder; the commands' inputs live elsewhere).
struct Writer {
    std::string name, command;
};
std::vector<Writer> writers(const fs::path& inputs, const fs::path& out) {
    const std::string o = "'" + out.string() + "'";
    return {
        {"render", cli() + " render '" + kExample + "' -o " + o + "/fabric.exr --size 256x256 --channel gradient"},
        {"pack", cli() + " pack '" + kExample + "' -o " + o + "/packed --format all"},
        {"fit", cli() + " fit '" + (inputs / "example.png").string() + "' -o " + o +
                    "/fitted.lcsn.json --blocks 2x2 --gaussians 2 --threads 1"},
        {"fit --report", cli() + " fit '" + (inputs / "example.png").string() + "' -o " + o +
                             "/fitted.lcsn.json --report " + o + "/report --blocks 2x2 --gaussians 2 --threads 1"},
    };
}

class Faults : public ::testing::Test {
protected:
    void SetUp() override {
        // A small example image for the fit (a render of the fabric).
        ASSERT_EQ(sh(dir_.path, cli() + " render '" + kExample + "' -o example.png --size 64x64").rc, 0);
    }
    TempDir dir_{"faults"};
};

TEST_F(Faults, FileSizeLimitLikeAFullDiskLeavesNothing) {
    const fs::path out = dir_.path / "out";
    fs::create_directories(out);
    for (const Writer& w : writers(dir_.path, out)) {
        SCOPED_TRACE(w.name);
        // 4 blocks of 1 KiB: every output is larger. SIGXFSZ ignored: the write fails with EFBIG.
        const Result r = sh(dir_.path, "trap '' XFSZ; ulimit -f 4; exec " + w.command);
        EXPECT_EQ(r.rc, 1) << r.err;
        EXPECT_NE(r.err.find(out.string()), std::string::npos) << r.err;
        EXPECT_TRUE(listing(out).empty()) << joined(listing(out));
    }
}

TEST_F(Faults, FullTmpfsLeavesNothing) {
    const fs::path out = dir_.path / "tmpfs";
    fs::create_directories(out);
    if (::geteuid() != 0 || ::mount("tmpfs", out.c_str(), "tmpfs", 0, "size=64k") != 0) {
        std::printf("[ faults ] cannot mount a tmpfs here (not root or no CAP_SYS_ADMIN): covered by the file size "
                    "limit test only\n");
        return;
    }
    for (const Writer& w : writers(dir_.path, out)) {
        SCOPED_TRACE(w.name);
        // Fill the tmpfs to its last 8 KiB so that every writer meets ENOSPC.
        sh(out, "head -c 57344 /dev/zero > filler");
        const Result r = sh(dir_.path, w.command);
        EXPECT_EQ(r.rc, 1) << r.err;
        EXPECT_NE(r.err.find(out.string()), std::string::npos) << r.err;
        EXPECT_EQ(joined(listing(out)), "filler ") << "left behind";
        fs::remove(out / "filler");
    }
    EXPECT_EQ(::umount(out.c_str()), 0);
}

TEST_F(Faults, UnwritableFolderLeavesNothing) {
    const fs::path out = dir_.path / "readonly";
    fs::create_directories(out);
    bool mounted = false;
    if (::geteuid() == 0) {
        // root ignores permission bits: a read-only tmpfs, else a folder below a plain file.
        mounted = ::mount("tmpfs", out.c_str(), "tmpfs", MS_RDONLY, "size=64k") == 0;
    } else {
        fs::permissions(out, fs::perms::owner_read | fs::perms::owner_exec);
    }
    const fs::path target = (::geteuid() == 0 && !mounted) ? dir_.path / "plain-file" : out;
    if (target != out) std::ofstream(target) << "a file, not a folder";
    for (const Writer& w : writers(dir_.path, target)) {
        SCOPED_TRACE(w.name);
        const Result r = sh(dir_.path, w.command);
        EXPECT_EQ(r.rc, 1) << r.err;
        EXPECT_NE(r.err.find(target.string()), std::string::npos) << r.err;
        if (target == out) EXPECT_TRUE(listing(out).empty()) << joined(listing(out));
    }
    if (mounted) EXPECT_EQ(::umount(out.c_str()), 0);
    fs::permissions(out, fs::perms::owner_all);
}

// Starts `lcsn ARGS` in `dir`; returns the pid.
pid_t spawn(const fs::path& dir, const std::vector<std::string>& args) {
    const pid_t pid = ::fork();
    if (pid == 0) {
        if (::chdir(dir.c_str()) != 0) ::_exit(127);
        std::freopen("/dev/null", "w", stdout);
        std::freopen("/dev/null", "w", stderr);
        std::vector<std::string> a = {LCSN_CLI};
        a.insert(a.end(), args.begin(), args.end());
        std::vector<char*> argv;
        for (auto& s : a) argv.push_back(s.data());
        argv.push_back(nullptr);
        ::execv(LCSN_CLI, argv.data());
        ::_exit(127);
    }
    return pid;
}

// Whether `dir` holds a temporary file now (names only: a file may vanish while it is listed).
bool has_temp(const fs::path& dir) {
    std::error_code ec;
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
        if (it->path().filename().string().find(".tmp") != std::string::npos) return true;
    return false;
}

TEST_F(Faults, SigintWhileWritingRemovesTheTemporaryFile) {
    const fs::path out = dir_.path / "sigint";
    fs::create_directories(out);
    // A large uncompressed float TIFF: writing it takes long enough to be caught in the act.
    const pid_t pid = spawn(out, {"render", kExample, "-o", "big.tif", "--size", "4096x4096", "--bits", "32",
                                  "--scale", "0.05"});
    bool caught = false;
    int status = 0;
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::minutes(4);
    while (std::chrono::steady_clock::now() < give_up) {  // polls every 0.2 ms
        if (has_temp(out)) {
            ::kill(pid, SIGINT);
            caught = true;
            break;
        }
        if (::waitpid(pid, &status, WNOHANG) == pid) break;
        std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    if (caught) ::waitpid(pid, &status, 0);
    ASSERT_TRUE(caught) << "the render ended before its temporary file was seen";
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGINT) << "status " << status;
    EXPECT_TRUE(listing(out).empty()) << joined(listing(out));
}

// `lcsn fit --report` stages its report in a hidden folder (.report.tmp-PID-N) and writes the assets
// before moving the report into place: SIGINT the moment the staging folder appears (the first name
// with ".tmp" in the output folder: nothing is written before) removes the folder and any asset
// already written. A fit that ends before the signal lands is run again (at most 5 times).
TEST_F(Faults, SigintWhileAFitReportIsStagedLeavesNothing) {
    const fs::path out = dir_.path / "sigint3";
    fs::create_directories(out);
    bool caught = false;
    for (int attempt = 0; attempt < 5 && !caught; ++attempt) {
        const pid_t pid = spawn(out, {"fit", (dir_.path / "example.png").string(), "-o", "fitted.lcsn.json", "--report",
                                      "report", "--blocks", "2x2", "--gaussians", "2", "--threads", "1"});
        bool seen = false;
        int status = 0;
        const auto give_up = std::chrono::steady_clock::now() + std::chrono::minutes(2);
        while (std::chrono::steady_clock::now() < give_up) {  // polls every 0.1 ms
            if (has_temp(out)) {
                ::kill(pid, SIGINT);
                seen = true;
                break;
            }
            if (::waitpid(pid, &status, WNOHANG) == pid) break;
            std::this_thread::sleep_for(std::chrono::microseconds(100));
        }
        if (seen) ::waitpid(pid, &status, 0);
        if (seen && WIFSIGNALED(status)) {
            caught = true;
            EXPECT_EQ(WTERMSIG(status), SIGINT);
            EXPECT_TRUE(listing(out).empty()) << joined(listing(out));
        } else {
            std::printf("[ faults ] attempt %d: the fit ended before the signal (status %d)\n", attempt, status);
            fs::remove_all(out);
            fs::create_directories(out);
        }
    }
    EXPECT_TRUE(caught) << "every fit ended before its staging folder was seen";
}

TEST_F(Faults, SigintDuringARenderOrFitLeavesNothing) {
    const fs::path out = dir_.path / "sigint2";
    fs::create_directories(out);
    ASSERT_EQ(sh(dir_.path, cli() + " render '" + kExample + "' -o large.png --size 512x512").rc, 0);
    const std::vector<std::vector<std::string>> runs = {
        {"render", kExample, "-o", "big.png", "--size", "4096x4096"},
        {"fit", (dir_.path / "large.png").string(), "-o", "fitted.lcsn.json", "--report", "report", "--blocks", "8x8",
         "--gaussians", "8", "--threads", "1"},
    };
    for (const auto& args : runs) {
        SCOPED_TRACE(args[0]);
        const pid_t pid = spawn(out, args);
        std::this_thread::sleep_for(std::chrono::milliseconds(300));
        ::kill(pid, SIGINT);
        int status = 0;
        ::waitpid(pid, &status, 0);
        EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGINT) << "status " << status << " (finished first?)";
        EXPECT_TRUE(listing(out).empty()) << joined(listing(out));
    }
}

}  // namespace
