// CI negative control: must NOT compile (LcsnEval_float takes 4 arguments), proving that the
// integrations.hlsl.* tests detect a broken wrapper (the test is registered with WILL_FAIL).
#include "LcsnShaderGraph.hlsl"
float4 main(float4 pos : SV_Position, float2 uv : TEXCOORD0) : SV_Target {
    float v;
    LcsnEval_float(uv, v);
    return float4(v, v, v, 1.0);
}
