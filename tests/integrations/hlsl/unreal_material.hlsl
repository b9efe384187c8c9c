// CI wrapper: the Custom-node wrappers of
// integrations/unreal/LcsnSpotNoise/Shaders/Private/LcsnMaterial.ush, compiled by glslang's HLSL
// front end. LCSN_UE_RELATIVE_INCLUDE replaces the /Plugin/... virtual path (an Unreal mapping)
// by the relative one. With LCSN_UE_TEST_NAMED_TEXTURE the data comes from a texture with the
// material-style name Material_Texture2D_0, as a Custom node's Additional Define would set it.
#ifdef LCSN_UE_TEST_NAMED_TEXTURE
Texture2D<float4> Material_Texture2D_0;
#define LCSN_UE_DATA_TEXTURE Material_Texture2D_0
#endif
#include "LcsnMaterial.ush"

// What the Custom node's generated function looks like (inputs UV, Scale, Bump, Data).
float4 CustomExpression0(float2 UV, float Scale, float Bump) {
    return LcsnUE_Normal(UV * Scale, Bump);
}

float4 main(float4 pos : SV_Position, float2 uv : TEXCOORD0) : SV_Target {
    float4 a = CustomExpression0(uv, 8.0, 0.02);
    float3 b = LcsnUE_Eval(uv * 8.0);
    float3 c = LcsnUE_EvalCell(floor(pos.xy), frac(uv));
    return a + float4(b + c, 0.0);
}
