// lcsn for Unity: Shader Graph Custom Function entry points (File mode) and the data declarations
// Unity can bind from C#. Part of com.lcsn.spotnoise; see docs/integrations/unity.md.
//
// Custom Function node, Type = File, Source = this file, Name = LcsnEval or LcsnNormal (Shader
// Graph appends _float / _half from the node's precision):
//   LcsnEval_float(float2 UV, float Scale, out float Value, out float2 Gradient)
//   LcsnNormal_float(float2 UV, float Scale, float Bump, out float Value, out float3 Normal)
//   LcsnEvalCell_float(float2 Cell, float2 Offset, out float Value, out float2 Gradient)
//   (and the same names with _half: the library always computes in 32-bit float; only the
//   inputs and outputs are half. LcsnEvalCell_half keeps Cell in float: half holds integers
//   exactly only up to 2048).
//
// Data (defined BEFORE this file, e.g. in the node's or the shader's #defines; defaults in []):
//   LCSN_DATA_TEXTURE [1]  1: Texture2D<float4> lcsn_data_tex (RGBA32F, point, clamp, no mips;
//                          LcsnMaterialLoader sets it); 0: float4 lcsn_data[LCSN_DATA_SIZE], a
//                          global vector array (Material.SetVectorArray("lcsn_data", ...)).
//   LCSN_DATA_SIZE [256]   vec4 of the array path (at least the asset's vec4_count). Unity caps
//                          a material vector array at 1023 entries; mobile GPUs often at 256 or less.
//   LCSN_ANTI_ALIAS [1]    1: the entry points filter the noise by the pixel's footprint
//                          (lcsn_eval_filtered with ddx/ddy of the texture point; docs/model.md
//                          section 12): fragment stage only. 0: point-sampled (vertex stage too).
//   every other option of lcsn.hlsl (LCSN_ENABLE_LRP, LCSN_MAX_*, ...) passes through.
// Both paths are declared here (LCSN_FETCH_CUSTOM 1) rather than by lcsn.hlsl, without explicit
// register(...) bindings: Unity assigns the registers and its own constant buffers stay intact.
#ifndef LCSN_SHADER_GRAPH_HLSL
#define LCSN_SHADER_GRAPH_HLSL

#ifndef LCSN_DATA_TEXTURE
#define LCSN_DATA_TEXTURE 1
#endif
#ifndef LCSN_DATA_SIZE
#define LCSN_DATA_SIZE 256
#endif
#ifndef LCSN_DATA_WIDTH
#define LCSN_DATA_WIDTH 256
#endif

#if LCSN_DATA_TEXTURE
Texture2D<float4> lcsn_data_tex;
float4 lcsn_fetch(int index) {
    return lcsn_data_tex.Load(int3(index % LCSN_DATA_WIDTH, index / LCSN_DATA_WIDTH, 0));
}
#else
float4 lcsn_data[LCSN_DATA_SIZE];
float4 lcsn_fetch(int index) {
    return lcsn_data[index];
}
#endif

#undef LCSN_FETCH_CUSTOM
#define LCSN_FETCH_CUSTOM 1         // lcsn_fetch is the one above
#include "lcsn.hlsl"

#ifndef LCSN_ANTI_ALIAS
#define LCSN_ANTI_ALIAS 1
#endif

// The entry points' evaluation at a float point and at cell + offset (filtered or not, above). The
// cell form's footprint comes from the derivatives of Cell and Offset taken apart (each exact).
float3 lcsn_sg_eval_uv(float2 p) {
#if LCSN_ANTI_ALIAS
    return lcsn_eval_uv_filtered(p, ddx(p), ddy(p));
#else
    return lcsn_eval_uv(p);
#endif
}
float3 lcsn_sg_eval_cell(float2 cell, float2 offset) {
#if LCSN_ANTI_ALIAS
    return lcsn_eval_filtered(int2(int(cell.x), int(cell.y)), offset, ddx(cell) + ddx(offset), ddy(cell) + ddy(offset));
#else
    return lcsn_eval(int2(int(cell.x), int(cell.y)), offset);
#endif
}

// UV * Scale in texture units; precision degrades far from the origin (use LcsnEvalCell there).
void LcsnEval_float(float2 UV, float Scale, out float Value, out float2 Gradient) {
    float3 e = lcsn_sg_eval_uv(UV * Scale);
    Value = e.x;
    Gradient = e.yz;
}

void LcsnEval_half(half2 UV, half Scale, out half Value, out half2 Gradient) {
    float3 e = lcsn_sg_eval_uv(float2(UV) * float(Scale));
    Value = half(e.x);
    Gradient = half2(e.y, e.z);
}

// Tangent-space normal for a Normal (Tangent Space) slot: normalize(-Bump dv/dx, -Bump dv/dy, 1),
// derivatives per texture unit (x right, y down in texture space; flip Normal.y if your UVs run up).
void LcsnNormal_float(float2 UV, float Scale, float Bump, out float Value, out float3 Normal) {
    float3 e = lcsn_sg_eval_uv(UV * Scale);
    Value = e.x;
    Normal = lcsn_normal(e, Bump);
}

void LcsnNormal_half(half2 UV, half Scale, half Bump, out half Value, out half3 Normal) {
    float3 e = lcsn_sg_eval_uv(float2(UV) * float(Scale));
    float3 n = lcsn_normal(e, float(Bump));
    Value = half(e.x);
    Normal = half3(n.x, n.y, n.z);
}

// Large worlds: Cell = the integer part (whole numbers held in floats, exact up to 2^24),
// Offset = the fraction in [0, 1). Split the world position on the CPU or in a double-precision
// script and pass both.
void LcsnEvalCell_float(float2 Cell, float2 Offset, out float Value, out float2 Gradient) {
    float3 e = lcsn_sg_eval_cell(Cell, Offset);
    Value = e.x;
    Gradient = e.yz;
}

void LcsnEvalCell_half(float2 Cell, half2 Offset, out half Value, out half2 Gradient) {
    float3 e = lcsn_sg_eval_cell(Cell, float2(Offset));
    Value = half(e.x);
    Gradient = half2(e.y, e.z);
}

#endif // LCSN_SHADER_GRAPH_HLSL
