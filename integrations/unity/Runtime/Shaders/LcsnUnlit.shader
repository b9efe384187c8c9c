// Sample: unlit lcsn noise (value as colour, optional lighting-free bump shading from the analytic
// normal). Built-in render pipeline; also renders in URP (not SRP-Batcher compatible).
// Data: LcsnMaterialLoader sets lcsn_data_tex (texture path, default) or, with the keyword
// LCSN_USE_ARRAY enabled, the vector array lcsn_data (at most LCSN_DATA_SIZE = 256 vec4 here).
Shader "LCSN/Unlit"
{
    Properties
    {
        _LcsnScale ("Texture units per UV", Float) = 8
        _LcsnBump ("Bump", Float) = 0.02
        _LcsnLightDir ("Shading light direction (tangent space)", Vector) = (0.4, -0.4, 0.8, 0)
        _LcsnShade ("Shade with normal (0..1)", Range(0, 1)) = 0
        _ColorA ("Colour at 0", Color) = (0, 0, 0, 1)
        _ColorB ("Colour at 1", Color) = (1, 1, 1, 1)
    }
    SubShader
    {
        Tags { "RenderType" = "Opaque" }
        Pass
        {
            HLSLPROGRAM
            #pragma target 4.5
            #pragma vertex vert
            #pragma fragment frag
            #pragma multi_compile_local __ LCSN_USE_ARRAY
            #include "UnityCG.cginc"
            #if defined(LCSN_USE_ARRAY)
            #define LCSN_DATA_TEXTURE 0
            #define LCSN_DATA_SIZE 256
            #else
            #define LCSN_DATA_TEXTURE 1
            #endif
            #include "Packages/com.lcsn.spotnoise/Runtime/Shaders/LcsnShaderGraph.hlsl"

            float _LcsnScale;
            float _LcsnBump;
            float4 _LcsnLightDir;
            float _LcsnShade;
            float4 _ColorA;
            float4 _ColorB;

            struct appdata { float4 vertex : POSITION; float2 uv : TEXCOORD0; };
            struct v2f { float4 pos : SV_POSITION; float2 uv : TEXCOORD0; };

            v2f vert(appdata v)
            {
                v2f o;
                o.pos = UnityObjectToClipPos(v.vertex);
                o.uv = v.uv;
                return o;
            }

            float4 frag(v2f i) : SV_Target
            {
                float value;
                float3 normal;
                LcsnNormal_float(i.uv, _LcsnScale, _LcsnBump, value, normal);
                float3 colour = lerp(_ColorA.rgb, _ColorB.rgb, saturate(value));
                float shade = saturate(dot(normal, normalize(_LcsnLightDir.xyz)));
                colour *= lerp(1.0, shade, _LcsnShade);
                return float4(colour, 1.0);
            }
            ENDHLSL
        }
    }
}
