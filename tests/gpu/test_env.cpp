// The toolchain the GPU tests need. Each of these FAILS (never skips) when something is missing:
// a compiler, a tool or a driver that cannot give the contexts is a broken setup, not a pass.
#include <gtest/gtest.h>

#include <cstdio>

#include "harness.hpp"

using namespace lcsn;
using namespace lcsn::gputest;

TEST(GpuEnvironment, GlslangValidatorRuns) {
    const std::string v = gl::tool_version(gl::tool_paths().glslang);  // throws when missing
    EXPECT_NE(v.find("Glslang"), std::string::npos) << "unexpected glslangValidator --version: " << v;
    std::printf("glslangValidator: %s\n", v.c_str());
}

TEST(GpuEnvironment, SpirvCrossRuns) {
    const std::string v = gl::tool_version(gl::tool_paths().spirv_cross);
    std::printf("spirv-cross: %s\n", v.c_str());
    // The real proof: cross-compile a trivial SPIR-V module (the HLSL path of the parity tests).
    const std::string glsl = gl::hlsl_to_glsl("float4 main(float4 pos : SV_Position) : SV_Target { return float4(lcsn_u01(lcsn_hash(7u)), 0.0, 0.0, 1.0); }",
                                              gl::data_defines(gl::DataPath::Texture, 16), 450);
    EXPECT_NE(glsl.find("#version 450"), std::string::npos);
}

TEST(GpuEnvironment, EglGivesOpenGl4CoreContext) {
    gl::Context& c = context(gl::Api::Desktop);  // throws with the EGL error when it cannot
    EXPECT_GE(c.info().major, 4) << c.info().summary();
    EXPECT_NE(c.info().version.find("Core"), std::string::npos) << c.info().summary();
    std::printf("desktop: %s\n", c.info().summary().c_str());
}

TEST(GpuEnvironment, EglGivesOpenGlEs3ContextWithFloatTargets) {
    gl::Context& c = context(gl::Api::ES);
    EXPECT_GE(c.info().major, 3) << c.info().summary();
    EXPECT_NE(c.info().version.find("OpenGL ES"), std::string::npos) << c.info().summary();
    // RGBA32F render targets in ES need EXT_color_buffer_float.
    EXPECT_TRUE(c.info().has_extension("GL_EXT_color_buffer_float")) << c.info().summary();
    std::printf("es: %s\n", c.info().summary().c_str());
}

TEST(GpuEnvironment, GeneratedDialectsArePresent) {
    for (gl::Dialect d : {gl::Dialect::Glsl, gl::Dialect::Es, gl::Dialect::Hlsl, gl::Dialect::GodotShim}) {
        const std::string text = gl::read_text_file(gl::shaderlib_dir() + "/" + gl::library_file(d));
        EXPECT_NE(text.find("GENERATED FILE"), std::string::npos) << gl::library_file(d);
        EXPECT_NE(text.find("lcsn_eval"), std::string::npos) << gl::library_file(d);
    }
}
