// Asset format v1 (*.lcsn.json): loading with full validation, and writing. See docs/asset-format.md.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>

#include "lcsn/model.hpp"

namespace lcsn {

// ---- Limits of the file itself (docs/asset-format.md, "Size limits"), checked while parsing, before any
// value is read: they bound the memory and stack a hostile file can take. Each is far above what a
// valid asset needs (the largest legal array is an image profile's 256 x 256 values). ----
namespace limits {
constexpr size_t kMaxAssetBytes = size_t{64} << 20;  // bytes of one .lcsn.json file (64 MiB)
constexpr int kMaxNesting = 64;                      // arrays and objects inside each other
constexpr size_t kMaxStringBytes = 65536;            // bytes of one string (key or value), as decoded
constexpr size_t kMaxArrayLength = 65536;            // elements of one array, members of one object
}  // namespace limits

// A bad asset. what() reads "<file>: <field path>: <value> <what was expected>", for example
// "fabric.lcsn.json: layers[1].kernels[3].gaussians[0].sigma[0]: -2 must be > 0".
class AssetError : public std::runtime_error {
public:
    AssetError(const std::string& file, const std::string& path, const std::string& message)
        : std::runtime_error(format(file, path, message)), file_(file), path_(path), message_(message) {}
    const std::string& file() const { return file_; }
    const std::string& path() const { return path_; }  // e.g. "layers[1].cell_size"; empty for whole-file errors
    const std::string& message() const { return message_; }

private:
    static std::string format(const std::string& file, const std::string& path, const std::string& message) {
        std::string s = file.empty() ? std::string("<asset>") : file;
        if (!path.empty()) s += ": " + path;
        return s + ": " + message;
    }
    std::string file_, path_, message_;
};

// Parses and validates an asset from JSON text. `file` names it in errors and anchors relative paths
// (image density profiles). Throws AssetError on the first problem found.
Texture parse_asset(const std::string& json_text, const std::string& file = "");

// Reads, parses and validates a .lcsn.json file. Throws AssetError (unreadable file included).
Texture load_asset(const std::string& path);

// Checks every rule of docs/asset-format.md on an in-memory model (what parse_asset() checks after
// parsing). Throws AssetError naming the field.
void validate(const Texture& texture, const std::string& file = "");

// Serialises to JSON text (2-space indent, every field written, doubles round-trip exactly).
std::string to_json(const Texture& texture);

// Writes atomically: a temporary file in the same folder, then rename. Throws std::runtime_error.
void save_asset(const Texture& texture, const std::string& path);

}  // namespace lcsn
