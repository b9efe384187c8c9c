// CI wrapper: integrations/unreal/LcsnSpotNoise/Shaders/Private/lcsn.ush included as it is (a global
// shader's use), both data paths (LCSN_DATA_TEXTURE 1 / 0), every public entry point.
#include "lcsn.ush"

float4 main(float4 pos : SV_Position, float2 uv : TEXCOORD0) : SV_Target {
    int2 cell = int2(floor(pos.xy));
    float3 e = lcsn_eval(cell, frac(uv));
    float3 u = lcsn_eval_uv(uv * 8.0);
    float3 n = lcsn_normal(e, 0.02);
    float3 l = lcsn_layer_raw(0, cell, frac(uv));
    float d = lcsn_density_layer(0, cell, frac(uv));
    float3 k = lcsn_kernel(0, 0, uv);
    float3 t;
    float4 imp = lcsn_impulse(0, cell, 0, t);
    int cnt = lcsn_impulse_count(0, cell);
    uint s = 5u;
    uint w = lcsn_rng_next(s);
    float r = lcsn_u01(lcsn_hash(lcsn_cell_seed(cell, lcsn_layer_seed(1u, 2u, 3u)))) + float(lcsn_rand_index(w, 7u));
    float ok = float(lcsn_supported()) + float(lcsn_layer_count()) + float(cnt);
    return float4(e + u + n + l + k + t, d + r + ok) + imp + lcsn_fetch(0);
}
