// CI wrapper: every Shader Graph Custom Function entry point of
// integrations/unity/Runtime/Shaders/LcsnShaderGraph.hlsl, compiled by glslang's HLSL front end
// with LCSN_DATA_TEXTURE 1 (texture) and 0 (vector array) (tests/integrations/CMakeLists.txt).
#include "LcsnShaderGraph.hlsl"

float4 main(float4 pos : SV_Position, float2 uv : TEXCOORD0) : SV_Target {
    float v0; float2 g0;
    LcsnEval_float(uv, 8.0, v0, g0);
    half v1; half2 g1;
    LcsnEval_half(half2(uv), half(8.0), v1, g1);
    float v2; float3 n2;
    LcsnNormal_float(uv, 8.0, 0.02, v2, n2);
    half v3; half3 n3;
    LcsnNormal_half(half2(uv), half(8.0), half(0.02), v3, n3);
    float v4; float2 g4;
    LcsnEvalCell_float(floor(pos.xy), frac(uv), v4, g4);
    half v5; half2 g5;
    LcsnEvalCell_half(floor(pos.xy), half2(frac(uv)), v5, g5);
    return float4(v0 + float(v1) + v2 + float(v3) + v4 + float(v5),
                  g0.x + float(g1.x) + n2.x + float(n3.x) + g4.x + float(g5.x),
                  g0.y + float(g1.y) + n2.y + float(n3.y) + g4.y + float(g5.y),
                  n2.z + float(n3.z));
}
