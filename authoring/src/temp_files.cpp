// See temp_files.hpp. The table is fixed-size and lock-free so that the signal handler may read it.
#include "lcsn/temp_files.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstddef>
#include <cstring>
#include <stdexcept>
#include <string>

namespace lcsn {
namespace {

constexpr int kSlots = 64;
constexpr size_t kPathMax = 4096;
// 0 free, 1 being written or cleared, 2 holds a file's path, 3 a folder's.
std::atomic<int> g_state[kSlots];
char g_path[kSlots][kPathMax];

// The files directly in `dir`, then `dir` itself (async-signal-safe: raw getdents64).
void remove_folder(const char* dir) {
#ifdef SYS_getdents64
    const int fd = ::open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) return;
    alignas(8) char buf[4096];
    for (int pass = 0; pass < 16; ++pass) {  // again from the start: entries removed while listing
        bool removed = false;
        ::lseek(fd, 0, SEEK_SET);
        for (;;) {
            const long n = ::syscall(SYS_getdents64, fd, buf, sizeof buf);
            if (n <= 0) break;
            for (long off = 0; off < n;) {
                // struct linux_dirent64: ino (8), off (8), reclen (2), type (1), name
                unsigned short reclen;
                std::memcpy(&reclen, buf + off + 16, sizeof reclen);
                const char* name = buf + off + 19;
                if (std::strcmp(name, ".") != 0 && std::strcmp(name, "..") != 0 && ::unlinkat(fd, name, 0) == 0)
                    removed = true;
                off += reclen;
            }
        }
        if (!removed) break;
    }
    ::close(fd);
#endif
    ::rmdir(dir);
}

void on_signal(int sig) {
    for (int i = 0; i < kSlots; ++i)
        if (g_state[i].load() == 2) ::unlink(g_path[i]);
    for (int i = 0; i < kSlots; ++i)
        if (g_state[i].load() == 3) remove_folder(g_path[i]);
    ::signal(sig, SIG_DFL);
    ::raise(sig);
}

void track(const std::string& path, int kind) {
    if (path.size() >= kPathMax) return;
    for (int i = 0; i < kSlots; ++i) {
        int expected = 0;
        if (g_state[i].compare_exchange_strong(expected, 1)) {
            std::memcpy(g_path[i], path.c_str(), path.size() + 1);
            g_state[i].store(kind);
            return;
        }
    }
}

void untrack(const std::string& path, int kind) {
    for (int i = 0; i < kSlots; ++i) {
        if (g_state[i].load() != kind || path != g_path[i]) continue;
        int expected = kind;
        if (g_state[i].compare_exchange_strong(expected, 1)) {
            g_path[i][0] = '\0';
            g_state[i].store(0);
            return;
        }
    }
}

}  // namespace

void track_temp_file(const std::string& path) { track(path, 2); }
void untrack_temp_file(const std::string& path) { untrack(path, 2); }
void track_temp_dir(const std::string& path) { track(path, 3); }
void untrack_temp_dir(const std::string& path) { untrack(path, 3); }

std::string create_temp_file(const std::string& path, const std::string& stem, const std::string& ext) {
    static std::atomic<unsigned> counter{0};
    for (int attempt = 0; attempt < 100; ++attempt) {
        const std::string tmp = stem + ".tmp-" + std::to_string(static_cast<long>(::getpid())) + "-" +
                                std::to_string(counter.fetch_add(1)) + ext;
        track_temp_file(tmp);  // first: a signal right after open() must find it
        const int fd = ::open(tmp.c_str(), O_CREAT | O_EXCL | O_WRONLY | O_CLOEXEC, 0666);
        if (fd >= 0) {
            ::close(fd);
            return tmp;
        }
        const int err = errno;
        untrack_temp_file(tmp);
        if (err != EEXIST)
            throw std::runtime_error("cannot write " + path + ": cannot create a temporary file " + tmp + ": " +
                                     std::strerror(err));
    }
    throw std::runtime_error("cannot write " + path + ": cannot find a free temporary file name");
}

void remove_temp_files_on_interrupt() {
    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
        struct sigaction old {};
        // A signal the parent ignores (a background job's SIGINT) stays ignored.
        if (::sigaction(sig, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;
        ::sigaction(sig, &sa, nullptr);
    }
}

}  // namespace lcsn
