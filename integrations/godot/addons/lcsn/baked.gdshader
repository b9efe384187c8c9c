// lcsn example (Godot 4, spatial): a BAKED lcsn texture, no per-pixel evaluation (the cheap path
// for mobile, or for assets beyond the uniform / texture limits). Bake with the CLI, over one
// tile period for a seamless repeat, e.g. for fig6 (tile_period 8):
//   lcsn render fig6-fabric-weave.lcsn.json -o fabric_value.png --size 1024x1024 --scale 0.0078125
//   lcsn render fig6-fabric-weave.lcsn.json -o fabric_normal.png --size 1024x1024 --scale 0.0078125 --channel normal --bump 0.02
// Import fabric_value.png as a normal 2D texture, fabric_normal.png with "Normal Map" enabled.
// The baked normal uses lcsn's convention (y down, n * 0.5 + 0.5); the shader flips green to
// Godot's OpenGL-style NORMAL_MAP (measured in Godot 4.6, docs/integrations/godot.md section 4).
// Compiled and drawn (without textures) by Godot 4.6 in the tests.
shader_type spatial;

uniform sampler2D baked_value : filter_linear_mipmap, repeat_enable;   // linear values, as lcsn_eval gives them: no source_color
uniform sampler2D baked_normal : hint_normal, filter_linear_mipmap, repeat_enable;
uniform bool has_normal = true;
uniform vec2 uv_repeat = vec2(1.0, 1.0);    // tiles per UV unit
uniform vec3 color_low : source_color = vec3(0.18, 0.14, 0.10);
uniform vec3 color_high : source_color = vec3(0.80, 0.72, 0.58);

void fragment() {
    vec2 uv = UV * uv_repeat;
    float v = texture(baked_value, uv).r;
    ALBEDO = mix(color_low, color_high, v);
    if (has_normal) {
        vec3 n = texture(baked_normal, uv).rgb;
        NORMAL_MAP = vec3(n.r, 1.0 - n.g, n.b);
    }
}
