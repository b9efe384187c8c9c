// CI stub of Unity's UnityCG.cginc: only what integrations/unity/Runtime/Shaders/LcsnUnlit.shader
// uses, so its HLSLPROGRAM block compiles with glslang outside Unity.
#ifndef UNITY_CG_INCLUDED
#define UNITY_CG_INCLUDED
float4x4 unity_ObjectToWorld;
float4x4 unity_MatrixVP;
float4 UnityObjectToClipPos(float4 v) {
    return mul(unity_MatrixVP, mul(unity_ObjectToWorld, float4(v.xyz, 1.0)));
}
#endif
