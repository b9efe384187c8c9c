// `lcsn pack` files (authoring/include/lcsn/pack.hpp, docs/asset-format.md "Packed layouts"),
// round-tripped: example assets are packed into a temporary folder, every file is read back
// independently of the writer (plain byte reads, OpenImageIO through lcsn::read_image, a small .tres
// parser), checked bit for bit against pack_gpu(), then uploaded through the shader library's data
// paths (uniform array and std140 block from NAME.ubo.bin, RGBA32F texture from NAME.tex.f32 and
// NAME.tex.exr, the Godot dialect from the .tres files), rendered and compared with the CPU reference
// with the parity tests' tolerances:
//   value     |gpu - cpu| <= 1e-4 * (6 * output.amplitude)
//   gradient  |gpu - cpu| <= 1e-4 * (max - min of the reference gradient over the case)
// Bad input (broken asset, unwritable folder): exit 1, a message, no files.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "harness.hpp"
#include "lcsn/asset.hpp"
#include "lcsn/image_io.hpp"
#include "lcsn/pack.hpp"
#include "textures.hpp"
#include "../common/test_files.hpp"

using namespace lcsn;
using namespace lcsn::gputest;
namespace fs = std::filesystem;

namespace {

const char* kAssets[] = {"fig6-fabric-weave", "fig8-two-kernels-density-field"};


using lcsn::test::TempDir;
using lcsn::test::example_path;
using lcsn::test::read_file;


// Little-endian float32 bytes to floats (independent of the writer's code).
std::vector<float> le_floats(const std::string& bytes) {
    std::vector<float> out(bytes.size() / 4);
    for (size_t i = 0; i < out.size(); ++i) {
        uint32_t w = 0;
        for (int b = 0; b < 4; ++b) w |= static_cast<uint32_t>(static_cast<unsigned char>(bytes[i * 4 + b])) << (8 * b);
        std::memcpy(&out[i], &w, 4);
    }
    return out;
}

// GpuData for an upload, from vec4 read back from a file (the texels past `count` must be zero).
GpuData gpu_from_floats(const std::vector<float>& f, size_t count) {
    GpuData g;
    EXPECT_GE(f.size(), count * 4);
    for (size_t i = 0; i < count && i * 4 + 3 < f.size(); ++i) g.data.emplace_back(f[i * 4], f[i * 4 + 1], f[i * 4 + 2], f[i * 4 + 3]);
    for (size_t i = count * 4; i < f.size(); ++i) EXPECT_EQ(f[i], 0.f) << "padding texel component " << i;
    g.width = gpu_layout::kTexelsPerRow;
    g.height = static_cast<int>((g.data.size() + g.width - 1) / g.width);
    g.features = g.data.empty() ? 0 : static_cast<int>(g.data[0].w);
    return g;
}

// Bit-exact comparison with pack_gpu().
void expect_bit_exact(const std::vector<glm::vec4>& got, const std::vector<glm::vec4>& want, const std::string& what) {
    ASSERT_EQ(got.size(), want.size()) << what << ": vec4 count";
    size_t differ = 0;
    for (size_t i = 0; i < want.size(); ++i) differ += std::memcmp(&got[i], &want[i], sizeof(glm::vec4)) != 0;
    EXPECT_EQ(differ, 0u) << what << ": " << differ << " vec4 differ from pack_gpu()";
}

double range_of(const std::vector<double>& v) {
    double lo = 1e300, hi = -1e300;
    for (double x : v) {
        lo = std::min(lo, x);
        hi = std::max(hi, x);
    }
    return v.empty() ? 0.0 : hi - lo;
}

// Renders `data` through a dialect / path and compares with the CPU reference at two locations.
void expect_renders_like_cpu(const TestTexture& t, const std::string& dialect_key, gl::DataPath path, const GpuData& data,
                             const std::string& what) {
    const DialectSpec& d = dialect(dialect_key);
    for (glm::dvec2 base : {glm::dvec2(0.0, 0.0), glm::dvec2(10000.0, -10000.0)}) {
        const std::vector<Point> pts = grid_points(base, t.step, kWidth * 8);
        std::vector<Sample> ref;
        std::vector<double> g;
        for (const Point& p : pts) {
            ref.push_back(evaluate(t.compiled, p));
            g.push_back(ref.back().gradient.x);
            g.push_back(ref.back().gradient.y);
        }
        const double vtol = 1e-4 * 6.0 * t.compiled.output.amplitude, gtol = 1e-4 * std::max(range_of(g), 1e-6);
        const std::vector<float> out = run_points(d, path, data, kEval, 0, pts);
        ErrorStat ev, eg;
        for (size_t i = 0; i < pts.size(); ++i) {
            ev.add(std::fabs(out[i * 4] - ref[i].value), i, 0);
            eg.add(std::fabs(out[i * 4 + 1] - ref[i].gradient.x), i, 1);
            eg.add(std::fabs(out[i * 4 + 2] - ref[i].gradient.y), i, 2);
        }
        char line[256];
        std::snprintf(line, sizeof line, "%s %s %s via %s @(%g, %g): value err %.2e (tol %.2e), gradient err %.2e (tol %.2e)",
                      d.key.c_str(), gl::to_string(path), t.name.c_str(), what.c_str(), base.x, base.y, ev.max_abs, vtol,
                      eg.max_abs, gtol);
        report(line);
        EXPECT_LE(ev.max_abs, vtol) << line;
        EXPECT_LE(eg.max_abs, gtol) << line;
    }
}

TestTexture load_test_texture(const std::string& name) { return make_test_texture(name, load_asset(example_path(name))); }

// ---- a minimal Godot .tres reader (what the tests need, nothing more) ----
std::string between(const std::string& s, const std::string& open, const std::string& close, size_t from = 0) {
    const size_t a = s.find(open, from);
    if (a == std::string::npos) return {};
    const size_t b = s.find(close, a + open.size());
    if (b == std::string::npos) return {};
    return s.substr(a + open.size(), b - a - open.size());
}

long long dict_int(const std::string& s, const std::string& key) {
    const std::string v = between(s, "\"" + key + "\": ", "\n");
    return std::atoll(v.c_str());
}

// PackedByteArray(0, 0, 128, 63, ...) -> bytes; every item an integer 0..255.
std::string packed_bytes(const std::string& tres) {
    const std::string list = between(tres, "PackedByteArray(", ")");
    std::string bytes;
    std::istringstream in(list);
    std::string item;
    while (std::getline(in, item, ',')) {
        char* end = nullptr;
        const long v = std::strtol(item.c_str(), &end, 10);
        EXPECT_TRUE(v >= 0 && v <= 255 && *end == '\0') << "PackedByteArray item \"" << item << "\"";
        bytes.push_back(static_cast<char>(static_cast<unsigned char>(v)));
    }
    return bytes;
}

// shader_parameter/lcsn_data = PackedFloat32Array(x0, y0, z0, w0, x1, ...): 4 floats per vec4.
std::vector<glm::vec4> vector4_array(const std::string& tres) {
    const std::string key = "shader_parameter/lcsn_data = PackedFloat32Array(";
    const size_t at = tres.find(key);
    EXPECT_NE(at, std::string::npos) << "no shader_parameter/lcsn_data PackedFloat32Array";
    std::vector<glm::vec4> out;
    if (at == std::string::npos) return out;
    const size_t end = tres.find(')', at);
    std::istringstream in(tres.substr(at + key.size(), end - at - key.size()));
    std::vector<float> f;
    for (std::string item; std::getline(in, item, ',');) f.push_back(std::strtof(item.c_str(), nullptr));
    EXPECT_EQ(f.size() % 4, 0u) << "4 floats per vec4";
    for (size_t i = 0; i + 3 < f.size(); i += 4) out.emplace_back(f[i], f[i + 1], f[i + 2], f[i + 3]);
    return out;
}

// ---- the CLI ----
std::string cli_path() {
    if (const char* env = std::getenv("LCSN_CLI")) return env;
    const fs::path exe = fs::read_symlink("/proc/self/exe");  // build/tests/gpu/lcsn_gpu_tests
    return (exe.parent_path().parent_path().parent_path() / "tools" / "lcsn").string();
}

struct CliResult {
    int rc = -1;
    std::string out, err;
};

CliResult run_cli(const std::string& args, const fs::path& scratch) {
    const std::string so = (scratch / "stdout.txt").string(), se = (scratch / "stderr.txt").string();
    const std::string cmd = "'" + cli_path() + "' " + args + " >'" + so + "' 2>'" + se + "'";
    const int st = std::system(cmd.c_str());
    CliResult r;
    r.rc = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    r.out = read_file(so);
    r.err = read_file(se);
    fs::remove(so);
    fs::remove(se);
    return r;
}

size_t files_in(const fs::path& dir) {
    std::error_code ec;
    if (!fs::exists(dir, ec)) return 0;
    size_t n = 0;
    for (auto it = fs::recursive_directory_iterator(dir, ec); it != fs::recursive_directory_iterator(); ++it)
        n += it->is_regular_file();
    return n;
}

// ---- tests ----

// NAME.ubo.bin through the uniform array and the std140 block; NAME.ubo.json describes it.
TEST(PackFormats, UboBinaryRendersThroughArrayAndBlock) {
    TempDir tmp("ubo");
    for (const char* name : kAssets) {
        SCOPED_TRACE(name);
        const TestTexture t = load_test_texture(name);
        const GpuData packed = pack_gpu_data(t.compiled);
        write_pack(packed, tmp.str(), name, {PackFormat::Ubo});
        const std::string bin = read_file(tmp.path / (std::string(name) + ".ubo.bin"));
        const nlohmann::json j = nlohmann::json::parse(read_file(tmp.path / (std::string(name) + ".ubo.json")));
        const size_t count = j.at("vec4_count").get<size_t>();
        EXPECT_EQ(count, packed.data.size());
        EXPECT_EQ(bin.size(), count * 16);
        EXPECT_EQ(j.at("size_bytes").get<size_t>(), bin.size());
        const auto& m = j.at("uniform_block").at("members").at(0);
        EXPECT_EQ(j.at("uniform_block").at("name"), "lcsn_data_block");
        EXPECT_EQ(j.at("uniform_block").at("layout"), "std140");
        EXPECT_EQ(m.at("name"), "lcsn_data");
        EXPECT_EQ(m.at("offset"), 0);
        EXPECT_EQ(m.at("array_stride"), 16);
        EXPECT_EQ(m.at("array_length").get<size_t>(), count);
        EXPECT_EQ(j.at("uniform_block").at("macros").at("LCSN_DATA_BLOCK"), 1);
        EXPECT_EQ(j.at("uniform_array").at("macros").at("LCSN_DATA_SIZE").get<size_t>(), count);
        const GpuData back = gpu_from_floats(le_floats(bin), count);
        expect_bit_exact(back.data, pack_gpu(t.compiled), "ubo.bin");
        expect_renders_like_cpu(t, "glsl450", gl::DataPath::Array, back, "ubo.bin");
        expect_renders_like_cpu(t, "glsl450", gl::DataPath::Block, back, "ubo.bin");
    }
    print_report("lcsn pack: ubo");
}

// NAME.tex.f32 and NAME.tex.exr (float32, not half: bit-exact) through the RGBA32F texture path.
TEST(PackFormats, TextureRawAndExrRenderThroughTexture) {
    TempDir tmp("tex");
    for (const char* name : kAssets) {
        SCOPED_TRACE(name);
        const TestTexture t = load_test_texture(name);
        const GpuData packed = pack_gpu_data(t.compiled);
        write_pack(packed, tmp.str(), name, {PackFormat::Texture});
        const nlohmann::json j = nlohmann::json::parse(read_file(tmp.path / (std::string(name) + ".tex.json")));
        const size_t count = j.at("vec4_count").get<size_t>();
        const int w = j.at("width"), h = j.at("height");
        EXPECT_EQ(w, 256);
        EXPECT_EQ(h, packed.height);
        EXPECT_EQ(j.at("texel_format"), "RGBA32F");
        EXPECT_EQ(j.at("macros").at("LCSN_DATA_TEXTURE"), 1);
        const std::string raw = read_file(tmp.path / (std::string(name) + ".tex.f32"));
        ASSERT_EQ(raw.size(), static_cast<size_t>(w) * h * 16);
        const GpuData from_raw = gpu_from_floats(le_floats(raw), count);
        expect_bit_exact(from_raw.data, pack_gpu(t.compiled), "tex.f32");

        const Image exr = read_image((tmp.path / (std::string(name) + ".tex.exr")).string());
        ASSERT_EQ(exr.width, w);
        ASSERT_EQ(exr.height, h);
        ASSERT_EQ(exr.channels, 4);
        const GpuData from_exr = gpu_from_floats(exr.pixels, count);
        expect_bit_exact(from_exr.data, pack_gpu(t.compiled), "tex.exr (float32, lossless)");

        expect_renders_like_cpu(t, "glsl450", gl::DataPath::Texture, from_raw, "tex.f32");
        expect_renders_like_cpu(t, "glsl450", gl::DataPath::Texture, from_exr, "tex.exr");
    }
    print_report("lcsn pack: texture");
}

// The Godot resources parse back to pack_gpu() exactly, and render through the Godot dialect.
TEST(PackFormats, GodotResourcesParseBackExactly) {
    TempDir tmp("godot");
    for (const char* name : kAssets) {
        SCOPED_TRACE(name);
        const TestTexture t = load_test_texture(name);
        const GpuData packed = pack_gpu_data(t.compiled);
        write_pack(packed, tmp.str(), name, {PackFormat::Godot});
        const std::string img = read_file(tmp.path / (std::string(name) + ".image.tres"));
        EXPECT_EQ(img.rfind("[gd_resource type=\"ImageTexture\"", 0), 0u);
        EXPECT_NE(img.find("format=3]"), std::string::npos);
        EXPECT_NE(img.find("[sub_resource type=\"Image\" id=\"Image_lcsn\"]"), std::string::npos);
        EXPECT_NE(img.find("\"format\": \"RGBAFloat\""), std::string::npos);
        EXPECT_NE(img.find("\"mipmaps\": false"), std::string::npos);
        EXPECT_NE(img.find("image = SubResource(\"Image_lcsn\")"), std::string::npos);
        const long long w = dict_int(img, "width"), h = dict_int(img, "height");
        EXPECT_EQ(w, 256);
        EXPECT_EQ(h, packed.height);
        const std::string bytes = packed_bytes(img);
        ASSERT_EQ(bytes.size(), static_cast<size_t>(w * h * 16)) << "FORMAT_RGBAF: 16 bytes per texel";
        const GpuData from_image = gpu_from_floats(le_floats(bytes), packed.data.size());
        expect_bit_exact(from_image.data, pack_gpu(t.compiled), "image.tres PackedByteArray");

        const std::string mat = read_file(tmp.path / (std::string(name) + ".material.tres"));
        EXPECT_EQ(mat.rfind("[gd_resource type=\"ShaderMaterial\"", 0), 0u);
        EXPECT_NE(mat.find("shader = SubResource(\"Shader_lcsn\")"), std::string::npos);
        EXPECT_NE(mat.find("#define LCSN_DATA_SIZE " + std::to_string(packed.data.size()) + "\n"), std::string::npos);
        EXPECT_NE(mat.find("#include \\\"res://addons/lcsn/lcsn.gdshaderinc\\\""), std::string::npos);
        const std::vector<glm::vec4> arr = vector4_array(mat);
        expect_bit_exact(arr, pack_gpu(t.compiled), "material.tres shader_parameter/lcsn_data");

        GpuData from_material = packed;
        from_material.data = arr;
        expect_renders_like_cpu(t, "godot", gl::DataPath::Array, from_material, "material.tres");
        expect_renders_like_cpu(t, "godot", gl::DataPath::Texture, from_image, "image.tres");
    }
    print_report("lcsn pack: godot");
}

// The CLI: --format all writes the 13 files (godot3 shares NAME.tex.f32; 5 are specialised shaders); --json
// lists them with their sizes.
TEST(PackFormats, CliWritesEveryFormatAndReportsJson) {
    TempDir tmp("cli");
    const fs::path out = tmp.path / "out" / "nested";
    const CliResult r = run_cli("pack '" + example_path("fig6-fabric-weave") + "' -o '" + out.string() + "' --format all --json", tmp.path);
    ASSERT_EQ(r.rc, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_EQ(r.out.find('\n'), r.out.size() - 1) << "one line";
    EXPECT_EQ(j.at("command"), "pack");
    EXPECT_EQ(j.at("name"), "fig6-fabric-weave");
    ASSERT_EQ(j.at("files").size(), 13u);
    uint64_t total = 0;
    for (const auto& f : j.at("files")) {
        const fs::path p = f.at("path").get<std::string>();
        ASSERT_TRUE(fs::exists(p)) << p;
        EXPECT_EQ(fs::file_size(p), f.at("bytes").get<uint64_t>()) << p;
        total += f.at("bytes").get<uint64_t>();
    }
    EXPECT_EQ(j.at("total_bytes").get<uint64_t>(), total);
    EXPECT_EQ(files_in(out), 13u) << "no temporary files left";
    // The CLI's files are the library's.
    const GpuData packed = pack_gpu_data(compile(load_asset(example_path("fig6-fabric-weave"))));
    EXPECT_EQ(read_file(out / "fig6-fabric-weave.ubo.bin"), ubo_binary(packed));
    EXPECT_EQ(read_file(out / "fig6-fabric-weave.tex.f32"), texture_raw(packed));
    // One format at a time.
    for (const char* f : {"ubo", "texture", "godot", "glsl", "glsl-es", "hlsl"}) {
        const fs::path o = tmp.path / f;
        const CliResult rf = run_cli(std::string("pack '") + example_path("fig6-fabric-weave") + "' -o '" + o.string() +
                                         "' --format " + f + " --name tex",
                                     tmp.path);
        ASSERT_EQ(rf.rc, 0) << rf.err;
        const std::string fs_ = f;
        EXPECT_EQ(files_in(o), fs_ == "texture" || fs_ == "godot" ? 3u : fs_ == "ubo" ? 2u : 1u) << f;
    }
    EXPECT_TRUE(fs::exists(tmp.path / "texture" / "tex.tex.exr"));
    // Bad usage: exit 2.
    EXPECT_EQ(run_cli("pack '" + example_path("fig6-fabric-weave") + "' -o '" + (tmp.path / "x").string() + "' --format png", tmp.path).rc, 2);
    EXPECT_FALSE(fs::exists(tmp.path / "x"));
}

// A broken asset: exit 1 with the validator's message, no files (and no folder created).
TEST(PackFormats, BrokenAssetExitsOneWithoutFiles) {
    TempDir tmp("broken");
    const fs::path asset = tmp.path / "broken.lcsn.json";
    std::ofstream(asset) << R"({"format": "lcsn", "version": 1, "layers": [{"type": "spot", "cell_size": -3, "kernels": [{"gaussians": [{}]}]}]})";
    const fs::path out = tmp.path / "out";
    const CliResult r = run_cli("pack '" + asset.string() + "' -o '" + out.string() + "' --format all", tmp.path);
    EXPECT_EQ(r.rc, 1) << r.err;
    std::string expected;
    try {
        load_asset(asset.string());
    } catch (const AssetError& e) {
        expected = e.what();
    }
    ASSERT_FALSE(expected.empty()) << "the test asset should be invalid";
    EXPECT_NE(r.err.find(expected), std::string::npos) << "stderr: " << r.err << "\nexpected the validator's: " << expected;
    EXPECT_FALSE(fs::exists(out));
    // Not JSON at all, and a missing file.
    std::ofstream(tmp.path / "garbage.lcsn.json") << "{ not json";
    EXPECT_EQ(run_cli("pack '" + (tmp.path / "garbage.lcsn.json").string() + "' -o '" + out.string() + "'", tmp.path).rc, 1);
    EXPECT_EQ(run_cli("pack '" + (tmp.path / "missing.lcsn.json").string() + "' -o '" + out.string() + "'", tmp.path).rc, 1);
    EXPECT_FALSE(fs::exists(out));
}

// An unwritable output folder: exit 1 naming it, no files; the library throws and leaves nothing.
TEST(PackFormats, UnwritableDirExitsOneWithoutFiles) {
    TempDir tmp("unwritable");
    const fs::path file = tmp.path / "a-file";
    std::ofstream(file) << "x";
    for (const fs::path& dir : {file, file / "sub"}) {
        const CliResult r = run_cli("pack '" + example_path("fig6-fabric-weave") + "' -o '" + dir.string() + "' --format all", tmp.path);
        EXPECT_EQ(r.rc, 1) << dir;
        EXPECT_NE(r.err.find(dir.string()), std::string::npos) << r.err;
    }
    EXPECT_EQ(files_in(tmp.path), 1u) << "only the blocking file";
    const GpuData packed = pack_gpu_data(compile(load_asset(example_path("fig6-fabric-weave"))));
    EXPECT_THROW(write_pack(packed, (file / "sub").string(), "x", {PackFormat::Ubo}), std::runtime_error);
    // A read-only folder (effective only when not running as root).
    const fs::path ro = tmp.path / "ro";
    fs::create_directories(ro);
    fs::permissions(ro, fs::perms::owner_read | fs::perms::owner_exec);
    if (::geteuid() != 0) {
        const CliResult r = run_cli("pack '" + example_path("fig6-fabric-weave") + "' -o '" + ro.string() + "' --format all", tmp.path);
        EXPECT_EQ(r.rc, 1) << r.err;
        EXPECT_EQ(files_in(ro), 0u);
    }
    fs::permissions(ro, fs::perms::owner_all);
}

}  // namespace
