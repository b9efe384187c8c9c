// lcsn VisualShader node code (Godot 4): what the "LCSN Spot Noise" node (lcsn_spot_noise_node.gd)
// puts into a VisualShader. The node's global code includes this file once; each node calls
// lcsn_node_spot_noise. Data: the texture path (the node's shader gets the uniform lcsn_data_tex:
// drag an asset's NAME.image.tres onto it in the material); no data draws 0 (lcsn_supported()
// false: value 0, gradient 0, normal straight up). Compiled and drawn by Godot 4.6 in the tests
// (ctest -R godot4), with the call the node writes.
#ifndef LCSN_DATA_TEXTURE
#define LCSN_DATA_TEXTURE 1
#endif
#include "res://addons/lcsn/lcsn.gdshaderinc"

// lcsn_node_spot_noise -- the node's outputs at a UV point.
//   uv        the UV (or any 2D point); uv_scale texture units per UV unit (8: one tile of fig6)
//   bump      height per value unit (texture units) for the normal
//   value     the texture's value (unclamped; the examples' range is about 0..1.6)
//   gradient  d value / d uv (per UV unit: the texture-unit gradient times uv_scale), y down like UV
//   normal    tangent-space normal for NORMAL_MAP, encoded * 0.5 + 0.5, green up (Godot's
//             convention, measured in Godot 4.6; lcsn's y runs down, so y flips)
//   cost      one lcsn_eval_uv (docs/shaderlib.md: cost per pixel from `lcsn info`)
void lcsn_node_spot_noise(vec2 uv, float uv_scale, float bump, out float value, out vec2 gradient, out vec3 normal) {
    value = 0.0;
    gradient = vec2(0.0, 0.0);
    normal = vec3(0.5, 0.5, 1.0);
    if (lcsn_supported()) {
        vec3 e = lcsn_eval_uv(uv * uv_scale);
        vec3 n = lcsn_normal(e, bump);
        value = e.x;
        gradient = e.yz * uv_scale;
        normal = vec3(n.x, -n.y, n.z) * 0.5 + 0.5;
    }
}
