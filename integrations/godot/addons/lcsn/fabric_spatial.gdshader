// lcsn example (Godot 4, spatial): the fabric pattern as albedo, bump from the analytic gradient
// (the paper's Fig. 9: shading from the exact derivative, no finite differences, no normal map).
// Data: texture path; LcsnLoader.apply_texture(material, "res://.../fig6-fabric-weave.tex.json")
// or material.set_shader_parameter("lcsn_data_tex", load("res://.../fig6-fabric-weave.image.tres")).
// Tested in Godot 4.6 (ctest -R godot4): compiles, draws, and its NORMAL_MAP y flip is measured
// to match the same normal given in view space (docs/integrations/godot.md, section 4).
shader_type spatial;

#define LCSN_DATA_TEXTURE 1
#include "res://addons/lcsn/lcsn.gdshaderinc"

uniform bool anti_alias = true;             // false: point-sampled (shimmers at a distance)
uniform float lcsn_uv_scale = 8.0;          // texture units per UV unit (fig6: tile period 8)
uniform float lcsn_bump = 0.02;             // normal = normalize(-bump dv/dx, -bump dv/dy, 1)
uniform float lcsn_normal_depth = 1.0;      // NORMAL_MAP_DEPTH
uniform vec3 thread_color : source_color = vec3(0.80, 0.72, 0.58);
uniform vec3 gap_color : source_color = vec3(0.18, 0.14, 0.10);
uniform float contrast = 1.5;               // value remap around 0.5 before colouring
uniform float thread_roughness = 0.75;
uniform float gap_roughness = 0.95;

void fragment() {
    vec2 p = UV * lcsn_uv_scale;                   // the texture point, x right, y down
    // anti_alias: filtered by the pixel's footprint (lcsn_eval_filtered, docs/model.md section 12);
    // off: the zero footprint, the point-sampled value.
    vec2 dpdx = anti_alias ? dFdx(p) : vec2(0.0);
    vec2 dpdy = anti_alias ? dFdy(p) : vec2(0.0);
    vec3 e = lcsn_eval_uv_filtered(p, dpdx, dpdy);  // (value, d/dx, d/dy)
    float t = clamp((e.x - 0.5) * contrast + 0.5, 0.0, 1.0);
    ALBEDO = mix(gap_color, thread_color, t);
    ROUGHNESS = mix(gap_roughness, thread_roughness, t);
    vec3 n = lcsn_normal(e, lcsn_bump);
    // lcsn's y runs down the texture like Godot's UV.y; Godot's NORMAL_MAP is OpenGL-style
    // (green = up), so the y component flips.
    NORMAL_MAP = vec3(n.x, -n.y, n.z) * 0.5 + 0.5;
    NORMAL_MAP_DEPTH = lcsn_normal_depth;
}
