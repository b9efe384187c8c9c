// Fuzz target: the packed-data readers (read_ubo, read_texture in pack.hpp). The input is split into
// the JSON description and the binary at the first NUL byte; byte 0 picks the reader (even: ubo, odd:
// texture). The reader must either throw std::runtime_error or return data that writes back to the
// same binary (ubo_binary / texture_raw) and whose description reads back to the same data.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "lcsn/gpu_pack.hpp"
#include "lcsn/pack.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (size < 1) return 0;
    const bool texture = data[0] & 1;
    const std::string rest(reinterpret_cast<const char*>(data) + 1, size - 1);
    const size_t nul = rest.find('\0');
    const std::string json = rest.substr(0, nul);
    const std::string binary = nul == std::string::npos ? std::string() : rest.substr(nul + 1);
    lcsn::GpuData gpu;
    try {
        gpu = texture ? lcsn::read_texture(json, binary, "fuzz") : lcsn::read_ubo(json, binary, "fuzz");
    } catch (const std::runtime_error&) {
        return 0;
    }
    // Accepted: the bytes are exactly what the writer makes of the data read.
    const std::string written = texture ? lcsn::texture_raw(gpu) : lcsn::ubo_binary(gpu);
    if (written != binary) {
        std::fprintf(stderr, "fuzz_pack_read: accepted %zu bytes that the writer writes as %zu other bytes\n",
                     binary.size(), written.size());
        std::abort();
    }
    // And the writer's own description of that data reads back to it.
    const std::string desc = texture ? lcsn::texture_json(gpu, "fuzz") : lcsn::ubo_json(gpu, "fuzz");
    const lcsn::GpuData back = texture ? lcsn::read_texture(desc, written, "fuzz") : lcsn::read_ubo(desc, written, "fuzz");
    if (back.data != gpu.data || back.height != gpu.height || back.features != gpu.features) {
        std::fprintf(stderr, "fuzz_pack_read: the writer's description reads back different data\n");
        std::abort();
    }
    return 0;
}
