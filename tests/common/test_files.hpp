// Files in tests, shared by the unit and GPU test binaries: scratch folders, reading a file whole,
// the example assets (both binaries define LCSN_SOURCE_DIR).
#pragma once

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include <gtest/gtest.h>
#include <unistd.h>

namespace lcsn::test {

// examples/NAME.lcsn.json of the source tree.
inline std::string example_path(const std::string& name) {
    return std::string(LCSN_SOURCE_DIR) + "/examples/" + name + ".lcsn.json";
}

// The whole file as bytes; a failed expectation (and "") when it cannot be read.
inline std::string read_file(const std::filesystem::path& p) {
    std::ifstream f(p, std::ios::binary);
    EXPECT_TRUE(f.good()) << "cannot read " << p;
    std::ostringstream s;
    s << f.rdbuf();
    return s.str();
}

// A scratch folder for one test, empty at the start and removed at the end. The process id keeps
// parallel ctest processes apart.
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
