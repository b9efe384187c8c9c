// Specialised shaders (authoring/include/lcsn/specialize.hpp, docs/shaderlib.md section 9): the
// prelude's values, the Godot 3 directive evaluator, and lcsn pack's refusal of an asset the
// specialised path cannot hold. (Compiling and running the output in every dialect: tests/gpu,
// SpecializedParity.*; the seam bit-exact: ShaderOnCpu.Specialized*.)
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>

#include "lcsn/asset.hpp"
#include "lcsn/compiled.hpp"
#include "lcsn/gpu_pack.hpp"
#include "lcsn/pack.hpp"
#include "lcsn/specialize.hpp"
#include "../common/test_files.hpp"

using namespace lcsn;
namespace fs = std::filesystem;
using lcsn::test::TempDir;
using lcsn::test::example_path;
using lcsn::test::read_file;

namespace {

const char* const kExamples[] = {"fig1a-gaussian-noise", "fig1b-gabor-like", "fig1c-grid-kernel", "fig2a-two-gaussian-spot",
                                 "fig2b-three-gaussian-spot", "fig3a-irregular", "fig3b-semi-regular", "fig3c-regular",
                                 "fig6-fabric-weave", "fig8-two-kernels-density-field"};

GpuData packed(const std::string& name) { return pack_gpu_data(compile(load_asset(example_path(name)))); }

std::map<std::string, std::string> as_map(const ShaderDefines& d) { return {d.begin(), d.end()}; }

TEST(Specialize, DefinesFollowTheAsset) {
    int examples = 0, scanned = 0, searched = 0;
    for (const char* name : kExamples) {
        SCOPED_TRACE(name);
        ++examples;
        const GpuData g = packed(name);
        const auto m = as_map(specialization_defines(g));
        EXPECT_EQ(m.at("LCSN_FETCH_CUSTOM"), "1");
        EXPECT_EQ(m.at("LCSN_ENABLE_LRP"), (g.features & gpu_layout::kFeatureLrp) ? "1" : "0");
        EXPECT_EQ(m.at("LCSN_ENABLE_DENSITY_LAYERS"), (g.features & gpu_layout::kFeatureDensityLayers) ? "1" : "0");
        EXPECT_EQ(m.at("LCSN_ENABLE_DENSITY_MAPS"), (g.features & gpu_layout::kFeatureDensityMaps) ? "1" : "0");
        EXPECT_EQ(m.at("LCSN_ENABLE_FILTER_PER_IMPULSE"), (g.features & gpu_layout::kFeatureFilterPerImpulse) ? "1" : "0");
        EXPECT_EQ(m.at("LCSN_FILTER_HOIST"), (g.features & gpu_layout::kFeatureFilterPerImpulse) ? "0" : "1");
        EXPECT_EQ(m.at("LCSN_KERNEL_HOIST"), "0");
        EXPECT_EQ(m.at("LCSN_MAX_IMPULSES"), std::to_string(std::max(g.max_impulses, 1)));
        EXPECT_EQ(m.at("LCSN_MAX_CELL_SPAN"), std::to_string(std::max(g.max_cell_span, 1)));
        EXPECT_EQ(m.at("LCSN_SPEC_LAYERS"), std::to_string(static_cast<int>(g.data[gpu_layout::kHeaderInfo].y)));
        for (const gpu_layout::SpecField& f : gpu_layout::kSpecFields)
            EXPECT_EQ(m.count(std::string("LCSN_SPEC_") + f.name), 1u) << f.name;
        // Compile-time trip counts: the asset's span; the linear Poisson scan only for small tables.
        // fig8's density layer and output layer have different supports: no common span; cells of
        // more than 16 impulses keep the point's own span.
        const bool span = std::string(name).rfind("fig8", 0) != 0 && g.max_impulses <= 16;
        EXPECT_EQ(m.at("LCSN_SPEC_CELL_SPAN"), span ? std::to_string(g.max_cell_span) : "-1");
        const int table = static_cast<int>(g.data[gpu_layout::kHeaderNeeds2].w);
        EXPECT_EQ(m.at("LCSN_SPEC_POISSON_SCAN"), table >= 1 && table <= 16 ? std::to_string(table) : "-1");
        (table >= 1 && table <= 16 ? scanned : searched) += table >= 1 ? 1 : 0;
    }
    EXPECT_EQ(examples, 10);
    EXPECT_GT(scanned, 0) << "an example whose Poisson table is scanned (so the parity tests run the scan)";
    EXPECT_GT(searched, 0) << "an example whose Poisson table is searched";
    // A one-layer asset: its structure is compile-time, the values its spot record holds.
    const GpuData g = packed("fig2a-two-gaussian-spot");
    const auto m = as_map(specialization_defines(g));
    const int rec = static_cast<int>(g.data[gpu_layout::kHeaderLayers].x);
    const glm::vec4 td = g.data[static_cast<size_t>(rec + gpu_layout::kSpotTaperDist)];
    EXPECT_EQ(m.at("LCSN_SPEC_DISTRIBUTION"), std::to_string(static_cast<int>(td.z)));
    EXPECT_EQ(m.at("LCSN_SPEC_WEIGHTS"), std::to_string(static_cast<int>(td.y)));
    EXPECT_EQ(m.at("LCSN_SPEC_GAUSSIANS"), "2");
    EXPECT_EQ(m.at("LCSN_SPEC_KERNELS"), "1");
}

// Every density layer baked (docs/model.md section 5): the pixels evaluate the output layers only, so the
// per-layer constants describe them (LCSN_SPEC_OUTPUT_ONLY 1) and the density layer's other structure does
// not leave them generic. fig8 baked: its kernel choice (by the baked image) becomes compile-time. fig8
// exact evaluates its density layer per impulse: every spot layer, as before. (That lcsn_layer_raw of the
// baked layer keeps its own values: ShaderOnCpu.SpecializedStructureIsBitExactOnEveryTexture.)
TEST(Specialize, BakedDensityLayersLeaveTheOutputLayersSpecialised) {
    Texture t = load_asset(example_path("fig8-two-kernels-density-field"));
    const auto exact = as_map(specialization_defines(pack_gpu_data(compile(t))));
    EXPECT_EQ(exact.at("LCSN_ENABLE_DENSITY_LAYERS"), "1");
    EXPECT_EQ(exact.at("LCSN_SPEC_OUTPUT_ONLY"), "-1");
    EXPECT_EQ(exact.at("LCSN_SPEC_SELECT_MODE"), "-1") << "the density layer chooses by cell";
    EXPECT_EQ(exact.at("LCSN_SPEC_KERNELS"), "-1");
    auto& density = std::get<SpotLayer>(t.layers.at(1));
    ASSERT_EQ(density.role, LayerRole::Density);
    density.bake.period = {16, 16};
    density.bake.texels_per_cell = 4;
    const auto baked = as_map(specialization_defines(pack_gpu_data(compile(t))));
    EXPECT_EQ(baked.at("LCSN_ENABLE_DENSITY_LAYERS"), "0");
    EXPECT_EQ(baked.at("LCSN_SPEC_OUTPUT_ONLY"), "1");
    EXPECT_EQ(baked.at("LCSN_SPEC_SELECT_MODE"), std::to_string(gpu_layout::kSelectDensity));
    EXPECT_EQ(baked.at("LCSN_SPEC_SELECT_TYPE"), std::to_string(gpu_layout::kDensityImage));
    EXPECT_EQ(baked.at("LCSN_SPEC_KERNELS"), "2");
    EXPECT_EQ(baked.at("LCSN_SPEC_WEIGHTS"), std::to_string(gpu_layout::kWeightsAbsoluteUniform));
    // The fields the shader reads outside lcsn_impl_load_spot still hold for every spot layer.
    EXPECT_EQ(baked.at("LCSN_SPEC_GAUSSIANS"), exact.at("LCSN_SPEC_GAUSSIANS"));
    EXPECT_EQ(baked.at("LCSN_SPEC_CELL_SPAN"), exact.at("LCSN_SPEC_CELL_SPAN"));
}

TEST(Specialize, EveryDialectHoldsTheDataAndTheLibrary) {
    for (const char* name : kExamples) {
        const GpuData g = packed(name);
        for (ShaderDialect d : {ShaderDialect::Glsl, ShaderDialect::GlslEs, ShaderDialect::Hlsl, ShaderDialect::Godot, ShaderDialect::Godot3}) {
            SCOPED_TRACE(std::string(name) + " " + to_string(d));
            const std::string s = specialized_library(g, d, name);
            // The data as a constant array; Godot 3 (no global constant arrays): the data texture.
            EXPECT_EQ(s.find("lcsn_spec_data[" + std::to_string(g.data.size()) + "]") != std::string::npos, d != ShaderDialect::Godot3);
            EXPECT_NE(s.find("vec3 lcsn_eval(") == std::string::npos ? s.find("float3 lcsn_eval(") : 0, std::string::npos);
            if (d == ShaderDialect::Godot3) {
                EXPECT_NE(s.find("uniform sampler2D lcsn_data_tex : hint_black;"), std::string::npos) << "the data texture";
                EXPECT_EQ(s.find('#'), std::string::npos) << "Godot 3 has no preprocessor";
                EXPECT_EQ(s.find("struct "), std::string::npos);
            } else {
                EXPECT_NE(s.find("#define LCSN_SPEC_LAYERS "), std::string::npos);
            }
        }
    }
}

// The directive evaluator: what the library uses, and clear errors for what it does not.
TEST(Specialize, ResolveDirectives) {
    const std::string text = "#define A 2\n#ifndef B\n#define B 5\n#endif\n#if A * 2 == 4 && !(B < 3) || 0\nint x = A + B; // A\n"
                             "#elif 1\nint y;\n#else\nint z;\n#endif\n#if C\nint c;\n#else\nint nc = -B % 3;\n#endif\n";
    EXPECT_EQ(resolve_directives(text, {}), "int x = 2 + 5; // A\nint nc = -5 % 3;\n");
    EXPECT_EQ(resolve_directives(text, {{"B", "1"}}), "int y;\nint nc = -1 % 3;\n") << "a given value wins over the #define";
    EXPECT_EQ(resolve_directives("#ifdef A\na\n#else\nb\n#endif\n", {{"A", "0"}}), "a\n");
    EXPECT_EQ(resolve_directives("#if 3 >= 3 && 2 <= 1\nno\n#elif 7 / 2 != 3\nno2\n#else\nyes\n#endif\n", {}), "yes\n");
    for (const char* bad : {"#include \"x\"\n", "#if 1\nx\n", "#endif\n", "#define F(x) x\n", "#if (1\n#endif\n", "#if 1 / 0\n#endif\n"})
        EXPECT_THROW(resolve_directives(bad, {}), std::invalid_argument) << bad;
}

// Godot 3: the C++ evaluator on the specialisation template, with the generic defaults, gives exactly the
// code of the generic flattened file that generate.py wrote (two implementations, one result).
TEST(Specialize, Godot3TemplateResolvesToTheGenericFile) {
    const std::string generic = read_file(std::string(LCSN_SOURCE_DIR) + "/shaderlib/godot3/lcsn.godot3.glsl");
    const std::string resolved = resolve_directives(embedded_library(ShaderDialect::Godot3), {{"LCSN_DATA_TEXTURE", "1"}, {"LCSN_FETCH_CUSTOM", "0"}});
    const auto code = [](const std::string& s) {
        const size_t at = s.find("// ---- The data hook");
        return at == std::string::npos ? std::string() : s.substr(at);
    };
    ASSERT_FALSE(code(generic).empty());
    EXPECT_EQ(code(resolved), code(generic));
    EXPECT_EQ(embedded_library(ShaderDialect::Glsl), read_file(std::string(LCSN_SOURCE_DIR) + "/shaderlib/glsl/lcsn.glsl"))
        << "the embedded library is the committed file";
}

struct CliRun {
    int rc = -1;
    std::string out;
};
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

// An asset the specialised path cannot hold (a 256 x 256 image density: 16 384 + vec4, above
// kMaxSpecializedVec4): a clear error, exit 1, no output; the data formats still pack it.
TEST(Specialize, TooLargeAssetIsRefusedWithoutOutput) {
    TempDir tmp("spec-large");
    std::string values;
    for (int i = 0; i < 256 * 256; ++i) values += (i ? "," : "") + std::string(i % 2 ? "0.25" : "0.75");
    std::ofstream(tmp.path / "big.lcsn.json")
        << R"({"format": "lcsn", "version": 1, "layers": [{"type": "spot", "kernels": [{"gaussians": [{}]}], )"
        << R"("density": {"type": "image", "period": [4, 4], "size": [256, 256], "values": [)" << values << "]}}]}";
    for (const char* f : {"hlsl", "godot3", "all"}) {
        const CliRun r = run_cli(std::string("pack big.lcsn.json -o out --format ") + f, tmp.path);
        EXPECT_EQ(r.rc, 1) << f << ": " << r.out;
        EXPECT_NE(r.out.find("more than the 4096"), std::string::npos) << r.out;
        EXPECT_NE(r.out.find("big."), std::string::npos) << "names the file: " << r.out;
        EXPECT_FALSE(fs::exists(tmp.path / "out")) << f << ": no output";
    }
    const CliRun ok = run_cli("pack big.lcsn.json -o out --format texture", tmp.path);
    EXPECT_EQ(ok.rc, 0) << ok.out;
}

}  // namespace
