// `lcsn pack --format godot3` (authoring/include/lcsn/pack.hpp, docs/integrations/godot3.md): the
// flattened library embedded in the tool is the committed generated file; the shader it writes is
// legal for Godot 3.2 as far as text can tell (no # directive, no struct, no uniform array, no
// u-suffixed literal: the quirks the real-Godot test tests/integrations/godot3 found); the files are
// written all or nothing. Rendering in Godot itself is tests/integrations/godot3's job.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "lcsn/asset.hpp"
#include "lcsn/compiled.hpp"
#include "lcsn/gpu_pack.hpp"
#include "lcsn/pack.hpp"
#include "lcsn/specialize.hpp"
#include "../common/test_files.hpp"

using namespace lcsn;
namespace fs = std::filesystem;

namespace {



using lcsn::test::TempDir;
using lcsn::test::example_path;
using lcsn::test::read_file;

std::set<std::string> names_in(const fs::path& dir) {
    std::set<std::string> s;
    for (const auto& e : fs::directory_iterator(dir)) s.insert(e.path().filename().string());
    return s;
}

GpuData packed(const std::string& name) { return pack_gpu_data(compile(load_asset(example_path(name)))); }

// Code lines of a shader: comments removed.
std::vector<std::string> code_lines(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) out.push_back(line.substr(0, line.find("//")));
    return out;
}

struct CliRun {
    int rc = -1;
    std::string out;
};

// `lcsn ARGS` (stdout captured, stderr to stdout), run in `dir`.
CliRun run_cli(const std::string& args, const fs::path& dir) {
    const std::string cmd = "cd '" + dir.string() + "' && '" LCSN_CLI "' " + args + " 2>&1";
    CliRun r;
    FILE* p = ::popen(cmd.c_str(), "r");
    if (!p) return r;
    char buf[4096];
    for (size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) r.out.append(buf, n);
    const int status = ::pclose(p);
    r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
}

}  // namespace

TEST(PackGodot3, FormatNames) {
    EXPECT_EQ(parse_pack_formats("godot3"), std::vector<PackFormat>{PackFormat::Godot3});
    const std::vector<PackFormat> all = parse_pack_formats("all");
    EXPECT_NE(std::find(all.begin(), all.end(), PackFormat::Godot3), all.end());
    EXPECT_STREQ(to_string(PackFormat::Godot3), "godot3");
    try {
        parse_pack_formats("godot2");
        FAIL() << "no exception";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("godot2"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("godot3"), std::string::npos) << e.what();
    }
}

// One truth: the tool's library text is the committed file, which generate.py --check keeps equal
// to what the canonical source generates.
TEST(PackGodot3, EmbeddedLibraryIsTheGeneratedFile) {
    const std::string committed = read_file(std::string(LCSN_SOURCE_DIR) + "/shaderlib/godot3/lcsn.godot3.glsl");
    ASSERT_FALSE(committed.empty());
    EXPECT_EQ(godot3_library(), committed);
}

TEST(PackGodot3, ShaderIsFlatGodot3Code) {
    const GpuData gpu = packed("fig6-fabric-weave");
    const std::string s = godot3_shader(gpu, "fig6-fabric-weave");
    EXPECT_NE(s.find("\nshader_type spatial;\n"), std::string::npos);
    EXPECT_NE(s.find(godot3_library()), std::string::npos) << "the library, unchanged";
    EXPECT_NE(s.find("fig6-fabric-weave.tex.f32, 256 x " + std::to_string(gpu.height)), std::string::npos);
    EXPECT_NE(s.find("uniform sampler2D lcsn_data_tex : hint_black;"), std::string::npos);
    EXPECT_NE(s.find("void fragment()"), std::string::npos);
    const std::regex u_literal(R"(\b(0x[0-9a-fA-F]+|[0-9]+)u\b)");     // Godot 3.2 reads 16u as an int
    const std::regex number(R"(\b[0-9][0-9.]*(?:[eE][-+]?[0-9]+)?)");
    const std::regex uniform_array(R"(\buniform\b[^;]*\[)");
    int n = 0;
    for (const std::string& line : code_lines(s)) {
        ++n;
        EXPECT_EQ(line.find('#'), std::string::npos) << "line " << n << ": a preprocessor directive: " << line;
        EXPECT_FALSE(std::regex_search(line, std::regex(R"(\bstruct\b)"))) << "line " << n << ": " << line;
        EXPECT_FALSE(std::regex_search(line, u_literal)) << "line " << n << ": " << line;
        // Godot 3.2 reads an int literal above 2^31 - 1 as 0.
        for (std::sregex_iterator it(line.begin(), line.end(), number), end; it != end; ++it) {
            const std::string t = it->str();
            if (t.find_first_of(".eE") == std::string::npos)
                EXPECT_LE(std::stoll(t), 2147483647LL) << "line " << n << ": " << line;
        }
        EXPECT_FALSE(std::regex_search(line, uniform_array)) << "line " << n << ": " << line;
        EXPECT_EQ(line.find("LCSN_"), std::string::npos) << "line " << n << ": an unresolved macro: " << line;
    }
}

TEST(PackGodot3, WritesTexelsAndShader) {
    TempDir tmp("files");
    const GpuData gpu = packed("fig8-two-kernels-density-field");
    const std::vector<PackedFile> files = write_pack(gpu, tmp.path.string(), "dens", {PackFormat::Godot3});
    ASSERT_EQ(files.size(), 3u);
    EXPECT_EQ(files[0].kind, "tex.f32");
    EXPECT_EQ(files[1].kind, "godot3.shader");
    EXPECT_EQ(files[2].kind, "godot3.glsl");
    EXPECT_EQ(names_in(tmp.path), (std::set<std::string>{"dens.tex.f32", "dens.godot3.shader", "dens.godot3.glsl"}))
        << "no temporary files";
    EXPECT_EQ(read_file(tmp.path / "dens.godot3.glsl"), specialized_library(gpu, ShaderDialect::Godot3, "dens"));
    EXPECT_EQ(read_file(tmp.path / "dens.tex.f32"), texture_raw(gpu));
    EXPECT_EQ(read_file(tmp.path / "dens.tex.f32").size(), static_cast<size_t>(gpu.width) * gpu.height * 16);
    EXPECT_EQ(read_file(tmp.path / "dens.godot3.shader"), godot3_shader(gpu, "dens"));
    for (const PackedFile& f : files) EXPECT_EQ(f.bytes, fs::file_size(f.path)) << f.path;
}

// A file two formats share is written once: --format all, texture + godot3.
TEST(PackGodot3, SharedTexelFileWrittenOnce) {
    TempDir tmp("all");
    const GpuData gpu = packed("fig6-fabric-weave");
    const std::vector<PackedFile> files = write_pack(gpu, tmp.path.string(), "f", parse_pack_formats("all"));
    std::set<std::string> paths;
    for (const PackedFile& f : files) EXPECT_TRUE(paths.insert(f.path).second) << "twice: " << f.path;
    EXPECT_EQ(files.size(), 13u);  // 8 data and generic files + 5 specialised shaders
    EXPECT_EQ(names_in(tmp.path).size(), 13u);
}

// All or nothing: the shader cannot be renamed into place (a folder of that name), so the texel
// file already renamed is removed again and no temporary file is left.
TEST(PackGodot3, NoPartialOutputOnError) {
    TempDir tmp("partial");
    fs::create_directories(tmp.path / "x.godot3.shader" / "occupied");
    const GpuData gpu = packed("fig6-fabric-weave");
    try {
        write_pack(gpu, tmp.path.string(), "x", {PackFormat::Godot3});
        FAIL() << "no exception";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("x.godot3.shader"), std::string::npos) << e.what();
    }
    EXPECT_EQ(names_in(tmp.path), std::set<std::string>{"x.godot3.shader"});
}

TEST(PackGodot3, Cli) {
    TempDir tmp("cli");
    const CliRun ok = run_cli("pack '" + example_path("fig3a-irregular") + "' -o out/g3 --format godot3 --json", tmp.path);
    ASSERT_EQ(ok.rc, 0) << ok.out;
    const nlohmann::json j = nlohmann::json::parse(ok.out);
    EXPECT_EQ(j.at("format"), "godot3");
    ASSERT_EQ(j.at("files").size(), 3u);
    EXPECT_EQ(names_in(tmp.path / "out" / "g3"),
              (std::set<std::string>{"fig3a-irregular.tex.f32", "fig3a-irregular.godot3.shader", "fig3a-irregular.godot3.glsl"}));

    // A broken asset: exit 1, the validator's message naming file and field, no folder created.
    std::ofstream(tmp.path / "bad.lcsn.json")
        << R"({"format": "lcsn", "version": 1, "layers": [{"type": "spot", "kernels": [{"gaussians": [{"sigma": [-2, 0.2]}]}]}]})";
    const CliRun bad = run_cli("pack bad.lcsn.json -o out/bad --format godot3", tmp.path);
    EXPECT_EQ(bad.rc, 1) << bad.out;
    EXPECT_NE(bad.out.find("bad.lcsn.json: layers[0].kernels[0].gaussians[0].sigma[0]: -2"), std::string::npos) << bad.out;
    EXPECT_FALSE(fs::exists(tmp.path / "out" / "bad"));

    const CliRun usage = run_cli("pack '" + example_path("fig3a-irregular") + "' -o out/u --format godot4", tmp.path);
    EXPECT_EQ(usage.rc, 2) << usage.out;
    EXPECT_FALSE(fs::exists(tmp.path / "out" / "u"));
}
