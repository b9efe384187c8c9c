// lcsn generic shader (Godot 4, canvas_item): any packed lcsn asset on a Sprite2D, TextureRect or
// ColorRect, tuned from the inspector. Data: drag an asset's NAME.image.tres onto lcsn_data_tex.
// Without data (or with data this build cannot evaluate) it draws magenta and black stripes
// (lcsn_supported() false). seed_offset gives another realisation without packing again
// (docs/model.md section 7). The node's texture alpha is kept (a Sprite2D keeps its shape).
// bump_shading lights the noise's own relief from light_direction (no 2D light needed).
// Tested in Godot 4.6 (ctest -R godot4): compiled (the web export's viewer shows 3D meshes only).
shader_type canvas_item;

#define LCSN_DATA_TEXTURE 1
uniform int seed_offset : hint_range(0, 1000) = 0;          // 0: the asset as packed
#define LCSN_SEED_OFFSET seed_offset
#include "res://addons/lcsn/lcsn.gdshaderinc"

uniform bool anti_alias = true;                             // false: point-sampled (shimmers when minified)
uniform float uv_scale : hint_range(0.25, 64.0) = 8.0;     // texture units per UV unit
uniform float contrast : hint_range(0.0, 8.0) = 1.5;
uniform float center : hint_range(-1.0, 2.0) = 0.5;
uniform vec4 color_low : source_color = vec4(0.05, 0.05, 0.10, 1.0);
uniform vec4 color_high : source_color = vec4(0.95, 0.90, 0.80, 1.0);
uniform bool use_color_ramp = false;                        // true: colour from color_ramp instead
uniform sampler2D color_ramp : source_color, filter_linear, repeat_disable;   // a GradientTexture1D
uniform float bump_strength : hint_range(0.0, 0.5) = 0.02;  // height per value unit, texture units
uniform float bump_shading : hint_range(0.0, 1.0) = 0.0;    // 0: flat colour; 1: fully lit relief
uniform vec3 light_direction = vec3(-0.5, -0.5, 0.7);       // x right, y down (like UV), z out
uniform vec4 unsupported_color : source_color = vec4(1.0, 0.0, 1.0, 1.0);

void fragment() {
    float alpha = texture(TEXTURE, UV).a;
    if (lcsn_supported()) {
        vec2 p = UV * uv_scale;                               // the texture point, y down like UV
        // anti_alias: filtered by the pixel's footprint (docs/model.md section 12); off: the zero
        // footprint, which is the point-sampled value (one inlined evaluator either way).
        vec2 dpdx = anti_alias ? dFdx(p) : vec2(0.0);
        vec2 dpdy = anti_alias ? dFdy(p) : vec2(0.0);
        vec3 e = lcsn_eval_uv_filtered(p, dpdx, dpdy);        // (value, d/dx, d/dy)
        float t = clamp((e.x - center) * contrast + 0.5, 0.0, 1.0);
        vec4 c = use_color_ramp ? texture(color_ramp, vec2(t, 0.5)) : mix(color_low, color_high, t);
        vec3 n = lcsn_normal(e, bump_strength);               // y down, like UV and light_direction
        float lit = max(dot(n, normalize(light_direction)), 0.0);
        c.rgb *= mix(1.0, lit, bump_shading);
        COLOR = vec4(c.rgb, c.a * alpha);
    } else {
        float stripe = step(0.5, fract((UV.x + UV.y) * 8.0));
        COLOR = vec4(unsupported_color.rgb * stripe, alpha);
    }
}
