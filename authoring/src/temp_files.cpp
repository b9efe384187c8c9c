// See temp_files.hpp. The table is fixed-size and lock-free so that the signal handler may read it.
#include "lcsn/temp_files.hpp"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cstring>

namespace lcsn {
namespace {

constexpr int kSlots = 64;
constexpr size_t kPathMax = 4096;
// 0 free, 1 being written or cleared, 2 holds a path.
std::atomic<int> g_state[kSlots];
char g_path[kSlots][kPathMax];

void on_signal(int sig) {
    for (int i = 0; i < kSlots; ++i)
        if (g_state[i].load() == 2) ::unlink(g_path[i]);
    ::signal(sig, SIG_DFL);
    ::raise(sig);
}

}  // namespace

void track_temp_file(const std::string& path) {
    if (path.size() >= kPathMax) return;
    for (int i = 0; i < kSlots; ++i) {
        int expected = 0;
        if (g_state[i].compare_exchange_strong(expected, 1)) {
            std::memcpy(g_path[i], path.c_str(), path.size() + 1);
            g_state[i].store(2);
            return;
        }
    }
}

void untrack_temp_file(const std::string& path) {
    for (int i = 0; i < kSlots; ++i) {
        if (g_state[i].load() != 2 || path != g_path[i]) continue;
        int expected = 2;
        if (g_state[i].compare_exchange_strong(expected, 1)) {
            g_path[i][0] = '\0';
            g_state[i].store(0);
            return;
        }
    }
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
