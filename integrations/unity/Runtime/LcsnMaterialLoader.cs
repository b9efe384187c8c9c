// Loads the files written by `lcsn pack` (docs/asset-format.md, "Packed layouts") into a Material
// whose shader includes LcsnShaderGraph.hlsl (or lcsn.hlsl):
//
//   texture path (default): NAME.tex.json + NAME.tex.f32 -> Texture2D RGBAFloat, 256 x H, linear,
//       point filter, clamp, no mipmaps, set as "lcsn_data_tex". Shader macro LCSN_DATA_TEXTURE 1.
//   array path: NAME.ubo.bin (N vec4, little-endian float32) -> Material.SetVectorArray("lcsn_data"),
//       zero-padded to the shader's LCSN_DATA_SIZE; the keyword LCSN_USE_ARRAY is enabled (the
//       sample shader LCSN/Unlit maps it to LCSN_DATA_TEXTURE 0, LCSN_DATA_SIZE 256).
//
// The floats are used as they are: never import the data as an image asset (Unity's importer may
// compress, convert to half or apply sRGB, which destroys the packed integers).
// Part of com.lcsn.spotnoise; see docs/integrations/unity.md. Not yet tested inside Unity.
using System;
using System.IO;
using UnityEngine;

namespace Lcsn
{
    public static class LcsnMaterialLoader
    {
        public const string TextureProperty = "lcsn_data_tex";
        public const string ArrayProperty = "lcsn_data";
        public const string ArrayKeyword = "LCSN_USE_ARRAY";
        public const int TexelsPerRow = 256;   // LCSN_DATA_WIDTH
        public const int LayoutVersion = 2;    // header vec4 0 .x (gpu_layout::kVersion)

        [Serializable]
        private class TexJson
        {
            public string format;
            public int layout_version;
            public int vec4_count;
            public int feature_bits;
            public string raw;
            public int width;
            public int height;
        }

        /// Reads NAME.tex.json and the raw texels it names (NAME.tex.f32, same folder).
        public static Texture2D LoadTexture(string texJsonPath)
        {
            var meta = JsonUtility.FromJson<TexJson>(File.ReadAllText(texJsonPath));
            if (meta == null || meta.format != "lcsn-texture")
                throw new InvalidDataException(texJsonPath + ": format is not \"lcsn-texture\"");
            if (meta.layout_version != LayoutVersion)
                throw new InvalidDataException(texJsonPath + ": layout_version " + meta.layout_version +
                                               " (this loader reads " + LayoutVersion + ")");
            if (meta.width != TexelsPerRow || meta.height <= 0)
                throw new InvalidDataException(texJsonPath + ": expected width 256 and height > 0");
            string dir = Path.GetDirectoryName(texJsonPath) ?? "";
            byte[] bytes = File.ReadAllBytes(Path.Combine(dir, meta.raw));
            return CreateTexture(bytes, meta.height);
        }

        /// Builds the data texture from the bytes of NAME.tex.f32 (256 x height x 16 bytes).
        public static Texture2D CreateTexture(byte[] texels, int height)
        {
            int expected = TexelsPerRow * height * 16;
            if (texels.Length != expected)
                throw new InvalidDataException("lcsn texture: " + texels.Length + " bytes, expected " + expected);
            if (!BitConverter.IsLittleEndian)
                throw new PlatformNotSupportedException("lcsn texture: big-endian platform");
            if (!SystemInfo.SupportsTextureFormat(TextureFormat.RGBAFloat))
                throw new NotSupportedException("lcsn texture: RGBAFloat textures are not supported here; use the array path");
            // linear = true: no sRGB conversion; mipChain = false.
            var tex = new Texture2D(TexelsPerRow, height, TextureFormat.RGBAFloat, false, true);
            tex.name = "lcsn_data_tex";
            tex.filterMode = FilterMode.Point;
            tex.wrapMode = TextureWrapMode.Clamp;
            tex.anisoLevel = 0;
            tex.LoadRawTextureData(texels);
            tex.Apply(false, true);   // upload, then free the CPU copy
            return tex;
        }

        /// Reads NAME.ubo.bin as N vec4 (16 N bytes, little-endian float32).
        public static Vector4[] LoadVectors(string uboBinPath)
        {
            byte[] bytes = File.ReadAllBytes(uboBinPath);
            if (bytes.Length == 0 || bytes.Length % 16 != 0)
                throw new InvalidDataException(uboBinPath + ": size " + bytes.Length + " is not a positive multiple of 16");
            if (!BitConverter.IsLittleEndian)
                throw new PlatformNotSupportedException("lcsn ubo: big-endian platform");
            var v = new Vector4[bytes.Length / 16];
            for (int i = 0; i < v.Length; ++i)
                v[i] = new Vector4(BitConverter.ToSingle(bytes, 16 * i), BitConverter.ToSingle(bytes, 16 * i + 4),
                                   BitConverter.ToSingle(bytes, 16 * i + 8), BitConverter.ToSingle(bytes, 16 * i + 12));
            if ((int)v[0].x != LayoutVersion)
                throw new InvalidDataException(uboBinPath + ": layout version " + v[0].x + " (this loader reads " + LayoutVersion + ")");
            return v;
        }

        /// Texture path: sets lcsn_data_tex and disables LCSN_USE_ARRAY.
        public static Texture2D ApplyTexture(Material material, string texJsonPath)
        {
            var tex = LoadTexture(texJsonPath);
            material.SetTexture(TextureProperty, tex);
            material.DisableKeyword(ArrayKeyword);
            return tex;
        }

        /// Array path: sets lcsn_data (zero-padded to dataSize = the shader's LCSN_DATA_SIZE) and
        /// enables LCSN_USE_ARRAY. Unity fixes a material array's size at its first Set call, so
        /// always pass the same dataSize for one material.
        public static void ApplyArray(Material material, string uboBinPath, int dataSize = 256)
        {
            var v = LoadVectors(uboBinPath);
            if (v.Length > dataSize)
                throw new InvalidDataException(uboBinPath + ": " + v.Length + " vec4 exceed LCSN_DATA_SIZE " + dataSize +
                                               "; use the texture path or raise LCSN_DATA_SIZE (Unity's limit: 1023)");
            var padded = new Vector4[dataSize];
            Array.Copy(v, padded, v.Length);
            material.SetVectorArray(ArrayProperty, padded);
            material.EnableKeyword(ArrayKeyword);
        }
    }
}
