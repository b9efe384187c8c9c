// lcsn generic shader (Godot 4, spatial): any packed lcsn asset as a lit, bumped surface, tuned
// from the inspector. Data: drag an asset's NAME.image.tres (the addon ships one per example in
// examples/, or `lcsn pack --format godot-project`) onto lcsn_data_tex. Without data (or with data
// this build cannot evaluate) it draws magenta and black stripes, unlit (lcsn_supported() false).
// seed_offset gives another realisation of the same asset without packing again (docs/model.md
// section 7). Tested in Godot 4.6 (ctest -R godot4): compiles, draws the stripes with no data and
// the noise with data, and a seed offset changes the image.
shader_type spatial;

#define LCSN_DATA_TEXTURE 1
uniform int seed_offset : hint_range(0, 1000) = 0;          // 0: the asset as packed
#define LCSN_SEED_OFFSET seed_offset
#include "res://addons/lcsn/lcsn.gdshaderinc"

uniform bool anti_alias = true;                             // false: point-sampled (shimmers when minified)
uniform float uv_scale : hint_range(0.25, 64.0) = 8.0;     // texture units per UV unit (fig6: 8 = one tile)
uniform float contrast : hint_range(0.0, 8.0) = 1.5;       // value remap around `center` before colouring
uniform float center : hint_range(-1.0, 2.0) = 0.5;        // the value that maps to the middle of the ramp
uniform vec3 color_low : source_color = vec3(0.18, 0.14, 0.10);
uniform vec3 color_high : source_color = vec3(0.80, 0.72, 0.58);
uniform bool use_color_ramp = false;                        // true: colour from color_ramp instead
uniform sampler2D color_ramp : source_color, filter_linear, repeat_disable;   // a GradientTexture1D
uniform float bump_strength : hint_range(0.0, 0.5) = 0.02;  // height per value unit, texture units
uniform float roughness_low : hint_range(0.0, 1.0) = 0.95;
uniform float roughness_high : hint_range(0.0, 1.0) = 0.75;
uniform vec3 unsupported_color : source_color = vec3(1.0, 0.0, 1.0);

void fragment() {
    if (lcsn_supported()) {
        vec2 p = UV * uv_scale;                               // the texture point, y down like UV
        // anti_alias: filtered by the pixel's footprint (docs/model.md section 12); off: the zero
        // footprint, which is the point-sampled value (one inlined evaluator either way).
        vec2 dpdx = anti_alias ? dFdx(p) : vec2(0.0);
        vec2 dpdy = anti_alias ? dFdy(p) : vec2(0.0);
        vec3 e = lcsn_eval_uv_filtered(p, dpdx, dpdy);        // (value, d/dx, d/dy)
        float t = clamp((e.x - center) * contrast + 0.5, 0.0, 1.0);
        ALBEDO = use_color_ramp ? texture(color_ramp, vec2(t, 0.5)).rgb : mix(color_low, color_high, t);
        ROUGHNESS = mix(roughness_low, roughness_high, t);
        // lcsn_normal's gradient is per texture unit; UV * uv_scale is the texture point.
        vec3 n = lcsn_normal(e, bump_strength);
        NORMAL_MAP = vec3(n.x, -n.y, n.z) * 0.5 + 0.5;        // NORMAL_MAP is green-up (measured)
    } else {
        float stripe = step(0.5, fract((UV.x + UV.y) * 8.0));
        ALBEDO = vec3(0.0);
        EMISSION = unsupported_color * stripe;
    }
}
