// lcsn example (Godot 4, canvas_item): the noise as a 2D colour ramp on a Sprite2D / ColorRect.
// Data: the uniform-array path (the N vec4 of NAME.ubo.bin or of NAME.material.tres's
// shader_parameter/lcsn_data), e.g. LcsnLoader.apply_array(material, "res://.../NAME.ubo.bin").
// LCSN_DATA_SIZE must be >= the asset's vec4_count (the examples: 35 to 84) and stays small for
// mobile GPUs (docs/integrations/godot.md, "Known limits").
// Compiled by Godot 4.6 in the tests (ctest -R godot4); not drawn there (the test shows 3D meshes).
shader_type canvas_item;

#define LCSN_DATA_TEXTURE 0
#define LCSN_DATA_SIZE 128
#include "res://addons/lcsn/lcsn.gdshaderinc"

uniform float lcsn_uv_scale = 8.0;
uniform vec4 color_low : source_color = vec4(0.05, 0.05, 0.10, 1.0);
uniform vec4 color_high : source_color = vec4(0.95, 0.90, 0.80, 1.0);
uniform bool show_gradient = false;         // debug: (0.5 + 0.1 d/dx, 0.5 + 0.1 d/dy, 0.5)

void fragment() {
    vec3 e = lcsn_eval_uv(UV * lcsn_uv_scale);
    if (show_gradient) {
        COLOR = vec4(0.5 + 0.1 * e.y, 0.5 + 0.1 * e.z, 0.5, 1.0);
    } else {
        COLOR = mix(color_low, color_high, clamp(e.x, 0.0, 1.0)) * texture(TEXTURE, UV).a;
    }
}
