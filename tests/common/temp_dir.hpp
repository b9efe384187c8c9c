// A scratch folder for one test, empty at the start and removed at the end (shared by the unit and
// GPU test binaries). The process id keeps parallel ctest processes apart.
#pragma once

#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include <unistd.h>

namespace lcsn::test {

struct TempDir {
    std::filesystem::path path;

    // tag: unique within the test binary (names the folder, for debugging a failed run).
    explicit TempDir(const std::string& tag) {
        path = std::filesystem::temp_directory_path() / ("lcsn-test-" + tag + "-" + std::to_string(::getpid()));
        std::filesystem::remove_all(path);
        std::filesystem::create_directories(path);
    }
    ~TempDir() {
        std::error_code ec;
        std::filesystem::remove_all(path, ec);
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;

    std::string str() const { return path.string(); }

    // The file names directly inside, in directory order.
    std::vector<std::string> names() const {
        std::vector<std::string> n;
        for (const auto& e : std::filesystem::directory_iterator(path)) n.push_back(e.path().filename().string());
        return n;
    }
};

}  // namespace lcsn::test
