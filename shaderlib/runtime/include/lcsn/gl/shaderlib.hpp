// lcsn GL runtime, part 2: the shader library on a GL context. Loads the generated dialect files,
// builds fragment shaders from (options, library, your main) with file/line error reports, uploads
// a packed texture through each data path, cross-compiles the HLSL dialect to GLSL with glslang and
// SPIRV-Cross, and renders value / gradient / normal images (GpuRenderer) like lcsn::render().
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "lcsn/compiled.hpp"
#include "lcsn/gpu_pack.hpp"
#include "lcsn/render.hpp"
#include "lcsn/gl/gl.hpp"

namespace lcsn::gl {

// Where the shader library lives: $LCSN_SHADERLIB_DIR, else the source tree's shaderlib/ (compiled in).
std::string shaderlib_dir();

// Reads a file; throws Error naming it.
std::string read_text_file(const std::string& path);

// How the packed data reaches lcsn_fetch.
enum class DataPath {
    Array,     // uniform vec4 lcsn_data[LCSN_DATA_SIZE] (HLSL: the cbuffer lcsn_data_cb, a UBO after SPIRV-Cross)
    Block,     // GLSL only: layout(std140) uniform lcsn_data_block { vec4 lcsn_data[LCSN_DATA_SIZE]; }
    Texture,   // RGBA32F texture lcsn_data_tex, texelFetch, LCSN_DATA_WIDTH texels per row
};
const char* to_string(DataPath p);

// The library's option macros for a data path (LCSN_DATA_TEXTURE, LCSN_DATA_BLOCK, LCSN_DATA_SIZE).
using Defines = std::vector<std::pair<std::string, std::string>>;
Defines data_defines(DataPath path, int data_size);
// The feature options a packed texture does not need, switched off (LCSN_ENABLE_LRP,
// LCSN_ENABLE_DENSITY_LAYERS, LCSN_ENABLE_DENSITY_MAPS, LCSN_ENABLE_FILTER_PER_IMPULSE = 0 where the
// data's feature bits are clear):
// the same exact results with less code per impulse (a software rasteriser such as llvmpipe runs
// every branch of the generic shader, taken or not).
Defines feature_defines(const GpuData& data);

// Source languages the runtime can put on a GL context.
enum class Dialect {
    Glsl,      // shaderlib/glsl/lcsn.glsl with a desktop #version (330 core or later)
    Es,        // shaderlib/glsl/lcsn_es.glsl, #version 300 es
    Hlsl,      // shaderlib/hlsl/lcsn.hlsl + an HLSL main -> glslang -> SPIR-V -> SPIRV-Cross -> GLSL 4.50
    GodotShim, // shaderlib/godot/lcsn.gdshaderinc as GLSL ES 3.00 after godot_as_glsl_es()
};

// The library file of a dialect, relative to shaderlib_dir().
std::string library_file(Dialect d);

// Fragment shader parts: "#version <version_line>" + defines (part "prelude"), the library file
// (named by its path, so errors read shaderlib/glsl/lcsn.glsl:123), then `main_part`.
// Glsl / Es / GodotShim only (HLSL goes through hlsl_to_glsl).
std::vector<ShaderPart> library_fragment(Dialect d, const std::string& version_line, const Defines& defines,
                                         const ShaderPart& main_part);

// The Godot include rewritten as GLSL ES 3.00 code: uniform hints (`: filter_nearest, ...`) removed,
// nothing else. (Godot's own parser has further rules; see docs/shaderlib.md.)
std::string godot_as_glsl_es(const std::string& gdshaderinc);

// External tools (a missing tool is an Error, never a silent skip).
struct ToolPaths {
    std::string glslang = "glslangValidator";  // $LCSN_GLSLANG overrides
    std::string spirv_cross = "spirv-cross";    // $LCSN_SPIRV_CROSS overrides
};
ToolPaths tool_paths();
// Runs `tool --version` (or similar); returns its first output line; throws Error when it cannot run.
std::string tool_version(const std::string& tool);

// Compiles `defines` + #include "lcsn.hlsl" + `hlsl_main` (entry point `main`, fragment stage) with
// glslangValidator's HLSL front end to SPIR-V, then SPIRV-Cross to GLSL `glsl_version` (desktop).
// Throws ShaderError (dialect "HLSL") with glslang's log (it names lcsn.hlsl and the line), or Error
// when a tool is missing. Returns the GLSL source.
// `prefix` goes between the defines and the #include (e.g. your lcsn_fetch with LCSN_FETCH_CUSTOM 1).
std::string hlsl_to_glsl(const std::string& hlsl_main, const Defines& defines, int glsl_version = 450,
                         const std::string& prefix = "");
// Only the first step (HLSL -> SPIR-V); returns the SPIR-V size in bytes. For compile-only checks.
size_t hlsl_compile_check(const std::string& hlsl_main, const Defines& defines, const std::string& prefix = "");

// The packed data on the GPU through one data path.
class DataBinding {
public:
    // Throws Error when the data exceeds the path's capacity (data_size vec4 for Array / Block,
    // the texture size limit for Texture).
    DataBinding(const GpuData& data, DataPath path, int data_size);
    // Binds the data for `program` (which uses the same path): the uniform array, the block at
    // binding point 0, or the texture at `unit` (sampler names containing "lcsn_data_tex").
    void apply(const Program& program, int unit = 0) const;
    DataPath path() const { return path_; }

private:
    DataPath path_;
    int data_size_;
    std::vector<glm::vec4> data_;
    std::unique_ptr<Texture2D> texture_;
    std::unique_ptr<UniformBuffer> buffer_;
};

// Renders images with the shader library, pixel for pixel like lcsn::render(): pixel (i, j) is the
// point origin + (i + 0.5, j + 0.5) * scale, split on the CPU into cell + offset exactly as
// split_point() does (so results match the CPU point evaluator to float rounding), in tiles.
class GpuRenderer {
public:
    struct Options {
        DataPath path = DataPath::Texture;
        int data_size = 2048;        // LCSN_DATA_SIZE for Array / Block (plain arrays: within GL_MAX_FRAGMENT_UNIFORM_VECTORS)
        int tile = 256;              // pixels per tile side
        Defines extra_defines;       // more LCSN_* options
        // Compile out the features each texture does not use (feature_defines): set_texture rebuilds the
        // program when they change. Same results, less work per impulse (docs/shaderlib.md section 3).
        bool asset_features = true;
    };
    // Uses the current context (desktop: GLSL 3.30 core dialect; ES: GLSL ES 3.00).
    GpuRenderer(const Context& context, Options options);
    GpuRenderer(const Context& context) : GpuRenderer(context, Options()) {}
    ~GpuRenderer();

    // Packs and uploads a compiled texture (throws std::invalid_argument from pack_gpu_data).
    void set_texture(const CompiledTexture& tex);
    // Validates a model first (lcsn::validate: throws lcsn::AssetError with the core's message,
    // "<file>: <field path>: <what was expected>"), then compiles, packs and uploads it: a broken
    // asset never reaches the GPU (the previous texture stays bound).
    void set_model(const Texture& model, const std::string& file = "");
    // Channels as lcsn::render: Value 1, Gradient 2, Normal 3 (N * 0.5 + 0.5). Honours width,
    // height, origin, scale, channel, bump, tilt_degrees (pixel_point's perspective) and filter /
    // filter_sigma (lcsn_eval_filtered with each pixel's derivatives; LCSN_FILTER_SIGMA = filter_sigma,
    // one more program per sigma); supersample and the splatting options are ignored.
    Image render(const RenderParams& params);
    const GpuData& data() const { return gpu_; }

private:
    void build_program(const Defines& features);
    std::unique_ptr<Program> make_program(const Defines& features, const Defines& more) const;
    Options options_;
    Defines features_;                  // the feature options of program_
    std::unique_ptr<Program> filtered_; // LCSN_RENDER_FILTERED 1, built on first use
    std::string filtered_key_;          // its LCSN_FILTER_SIGMA
    Api api_;
    std::string program_features_;   // the feature options program_ was built with ("" = all on)
    std::unique_ptr<Program> program_;
    std::unique_ptr<DataBinding> binding_;
    GpuData gpu_;
};

}  // namespace lcsn::gl
