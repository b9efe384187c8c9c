// Sample: put on a GameObject with a Renderer whose material uses "LCSN/Unlit" (or a Shader Graph
// that calls LcsnShaderGraph.hlsl); point packedPath at NAME.tex.json (texture path) or NAME.ubo.bin
// (array path), e.g. under Assets/StreamingAssets/. Not yet tested inside Unity.
using System.IO;
using UnityEngine;

namespace Lcsn.Samples
{
    [RequireComponent(typeof(Renderer))]
    public class LcsnApplyPacked : MonoBehaviour
    {
        [Tooltip("NAME.tex.json or NAME.ubo.bin, relative to StreamingAssets or absolute")]
        public string packedPath = "fig6-fabric-weave.tex.json";
        [Tooltip("LCSN_DATA_SIZE of the shader (array path only)")]
        public int dataSize = 256;

        void Start()
        {
            string path = Path.IsPathRooted(packedPath) ? packedPath : Path.Combine(Application.streamingAssetsPath, packedPath);
            Material m = GetComponent<Renderer>().material;
            if (path.EndsWith(".ubo.bin"))
                LcsnMaterialLoader.ApplyArray(m, path, dataSize);
            else
                LcsnMaterialLoader.ApplyTexture(m, path);
        }
    }
}
