// Errors: a shader that fails to compile is reported with the driver's log, the dialect, and the
// file and line (GLSL: through #line source-string numbers mapped back to file names; HLSL:
// glslang names the included file; SPIRV-Cross output: the generated line). A broken asset fails
// validation with the core's message before anything reaches the GPU.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "harness.hpp"
#include "lcsn/asset.hpp"
#include "textures.hpp"

using namespace lcsn;
using namespace lcsn::gputest;

namespace {

// Replaces line `n` (1-based) of `text`.
std::string replace_line(const std::string& text, int n, const std::string& with) {
    std::istringstream in(text);
    std::string line, out;
    for (int i = 1; std::getline(in, line); ++i) out += (i == n ? with : line) + "\n";
    return out;
}

int line_of(const std::string& text, const std::string& needle) {
    std::istringstream in(text);
    std::string line;
    for (int i = 1; std::getline(in, line); ++i)
        if (line.find(needle) != std::string::npos) return i;
    return -1;
}

TEST(ShaderErrors, GlslCompileErrorNamesDialectFileAndLine) {
    for (const char* key : {"glsl330", "es300", "godot"}) {
        const DialectSpec& d = dialect(key);
        context(d.api);
        gl::ShaderPart main_part{"tests/gpu test main", glsl_test_main(false), 0};
        std::vector<gl::ShaderPart> parts = gl::library_fragment(d.dialect, d.version, gl::data_defines(gl::DataPath::Texture, 64), main_part);
        const int n = line_of(parts[1].text, "uint lcsn_hash(uint x) {") + 1;
        ASSERT_GT(n, 1);
        parts[1].text = replace_line(parts[1].text, n, "    x = x ^ undeclared_thing;");
        try {
            gl::Program p(d.name, {gl::fullscreen_vertex_shader(d.api == gl::Api::ES ? "300 es" : "330 core")}, parts);
            FAIL() << d.name << ": a broken library compiled";
        } catch (const gl::ShaderError& e) {
            const std::string what = e.what();
            EXPECT_EQ(e.dialect(), d.name);
            EXPECT_EQ(e.stage(), "fragment");
            EXPECT_NE(what.find(d.name), std::string::npos) << what;
            EXPECT_NE(what.find(parts[1].name + ":" + std::to_string(n)), std::string::npos) << what;
            EXPECT_NE(what.find("undeclared_thing"), std::string::npos) << what;  // the quoted source line / driver log
            EXPECT_NE(what.find("--- driver log ---"), std::string::npos) << what;
            EXPECT_FALSE(e.log().empty());
            std::printf("%s error report:\n%s\n", d.key.c_str(), e.mapped().c_str());
        }
    }
}

TEST(ShaderErrors, ErrorInTheCallersMainIsLocatedThere) {
    const DialectSpec& d = dialect("glsl450");
    context(d.api);
    const std::string main = glsl_test_main(false);
    const int n = line_of(main, "ivec2 cell = q.xy;");
    gl::ShaderPart main_part{"tests/gpu test main", replace_line(main, n, "    ivec2 cell = q.xyz;"), 0};
    try {
        gl::Program p(d.name, {gl::fullscreen_vertex_shader("330 core")},
                      gl::library_fragment(d.dialect, d.version, gl::data_defines(gl::DataPath::Texture, 64), main_part));
        FAIL() << "a broken main compiled";
    } catch (const gl::ShaderError& e) {
        // The main part starts at line 0 (its first line is the LCSN_TEST_UINT define).
        EXPECT_NE(std::string(e.what()).find("tests/gpu test main:" + std::to_string(n - 1)), std::string::npos) << e.what();
    }
}

TEST(ShaderErrors, HlslErrorNamesTheFileAndLine) {
    // A broken copy of the HLSL dialect in a temporary shaderlib folder.
    const std::string dir = std::string(std::getenv("TMPDIR") ? std::getenv("TMPDIR") : "/tmp") + "/lcsn-errors-test";
    ASSERT_EQ(std::system(("mkdir -p '" + dir + "/hlsl'").c_str()), 0);
    std::string text = gl::read_text_file(gl::shaderlib_dir() + "/hlsl/lcsn.hlsl");
    const int n = line_of(text, "uint lcsn_hash(uint x) {") + 1;
    std::ofstream(dir + "/hlsl/lcsn.hlsl") << replace_line(text, n, "    x = x ^ undeclared_thing;");
    const char* old = std::getenv("LCSN_SHADERLIB_DIR");
    const std::string saved = old ? old : "";
    setenv("LCSN_SHADERLIB_DIR", dir.c_str(), 1);
    try {
        gl::hlsl_compile_check(hlsl_test_main(false), gl::data_defines(gl::DataPath::Texture, 64));
        ADD_FAILURE() << "a broken HLSL library compiled";
    } catch (const gl::ShaderError& e) {
        EXPECT_EQ(e.dialect(), "HLSL");
        EXPECT_NE(std::string(e.what()).find("lcsn.hlsl:" + std::to_string(n)), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("undeclared_thing"), std::string::npos) << e.what();
        std::printf("HLSL error report:\n%s\n", e.what());
    }
    if (old) setenv("LCSN_SHADERLIB_DIR", saved.c_str(), 1);
    else unsetenv("LCSN_SHADERLIB_DIR");
    // An error in the HLSL main is located in "hlsl main".
    try {
        gl::hlsl_compile_check("float4 main(float4 pos : SV_Position) : SV_Target {\n  return undeclared_thing;\n}\n",
                               gl::data_defines(gl::DataPath::Texture, 64));
        ADD_FAILURE() << "a broken HLSL main compiled";
    } catch (const gl::ShaderError& e) {
        EXPECT_NE(std::string(e.what()).find("hlsl main:2"), std::string::npos) << e.what();
    }
}

TEST(ShaderErrors, LogMappingUnderstandsMesaAndNvidiaFormats) {
    const std::vector<gl::ShaderPart> parts = {{"prelude", "#version 330 core\n", 1}, {"lib.glsl", "a\nb\nthe bad line\n", 1}};
    const std::string mesa = gl::map_log("1:3(7): error: `x' undeclared\n", parts);
    EXPECT_NE(mesa.find("lib.glsl:3:7: error: `x' undeclared"), std::string::npos) << mesa;
    EXPECT_NE(mesa.find("the bad line"), std::string::npos) << mesa;
    const std::string nv = gl::map_log("1(3) : error C1008: undefined variable \"x\"\n", parts);
    EXPECT_NE(nv.find("lib.glsl:3: error C1008"), std::string::npos) << nv;
    EXPECT_EQ(gl::map_log("something else\n", parts), "something else\n");
}

TEST(AssetErrors, BrokenAssetFailsValidationBeforeTheGpu) {
    context(gl::Api::Desktop);
    gl::GpuRenderer r(context(gl::Api::Desktop));
    Texture good = targeted_textures().front().model;
    r.set_model(good, "good.lcsn.json");
    const size_t uploaded = r.data().data.size();
    Texture bad = good;
    std::get<SpotLayer>(bad.layers[0]).kernels[0].gaussians[0].sigma.x = -2.0;
    try {
        r.set_model(bad, "bad.lcsn.json");
        FAIL() << "an invalid model reached the GPU";
    } catch (const AssetError& e) {
        EXPECT_NE(std::string(e.what()).find("bad.lcsn.json"), std::string::npos) << e.what();
        EXPECT_NE(e.path().find("sigma"), std::string::npos) << e.what();
    }
    EXPECT_EQ(r.data().data.size(), uploaded);  // the previous texture is still the one bound
    // A JSON asset with a bad field: the loader's message, nothing rendered.
    EXPECT_THROW(parse_asset(R"({"format": "lcsn", "version": 1, "layers": [{"type": "spot", "cell_size": 0}]})", "x.lcsn.json"), AssetError);
}

}  // namespace
