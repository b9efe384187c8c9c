// The editor's ShaderMaterials. The main one: the generated GLSL ES library
// (shaderlib/glsl/lcsn_es.glsl, imported as it is at build time) with its data in an RGBA32F
// DataTexture (LCSN_DATA_TEXTURE 1). One program draws all the noise views, chosen by u_view, so
// SwiftShader compiles the large library once per WebGL context:
//   0 plane  - exactly `lcsn render`'s pixels: pixel (i, j) (row 0 at the top) is the texture point
//              origin + (i + 0.5, j + 0.5) * scale; the value is written unchanged, so the 8-bit
//              framebuffer holds round(clamp(value, 0, 1) * 255) like lcsn render's PNG.
//   3 bake   - the plane's pixels with the whole lcsn_eval result (value, analytic gradient), into
//              a half-float target: the mesh's texture (drawn by createMeshMaterial's small program,
//              so the mesh costs one filtered fetch per fragment, never a noise evaluation). In the
//              bake material (createMaterial({ filteredBake: true }), its own program so the plane
//              never compiles the filtered code) it is lcsn_eval_filtered with the texel as the
//              footprint: each mip level of the mesh's texture is the noise filtered for its texel.
//   2 kernel - one kernel of one spot layer (lcsn_kernel), for the Gaussian editor.
// Two small ones: the mesh (createMeshMaterial) and a copy of one texture onto a target (the blit).
import * as THREE from 'three';
import lcsnLibrary from '../../../shaderlib/glsl/lcsn_es.glsl?raw';

const vertexShader = /* glsl */ `
out vec2 v_uv;
out vec3 v_view_pos;
out vec3 v_normal;
void main() {
  v_uv = uv;
  vec4 view_pos = modelViewMatrix * vec4(position, 1.0);
  v_view_pos = view_pos.xyz;
  v_normal = normalMatrix * normal;
  gl_Position = projectionMatrix * view_pos;
}
`;

const fragmentMain = /* glsl */ `
uniform int u_view;
uniform ivec2 u_origin_cell;   // plane: integer part of the origin (texture units)
uniform vec2 u_origin_frac;    // plane: fractional part of the origin
uniform float u_pixel_scale;   // plane: texture units per framebuffer pixel (scale x preview factor)
uniform float u_height;        // plane: framebuffer height in pixels (gl_FragCoord.y is bottom-up)
uniform int u_kernel_layer;    // kernel view: layer index and kernel index
uniform int u_kernel_index;
uniform float u_kernel_extent; // kernel view: half width in layer cells
uniform float u_kernel_gain;   // kernel view: 1 / (largest |amplitude|)
in vec2 v_uv;
out vec4 frag_color;

void main() {
  if (u_view == 0 || u_view == 3) {
    // The pixel centre, in pixels from the top-left corner: exact half-integers.
    vec2 pixel = vec2(gl_FragCoord.x, u_height - gl_FragCoord.y);
    vec2 p = u_origin_frac + pixel * u_pixel_scale;
    vec2 f = floor(p);
#ifdef LCSN_WEB_FILTERED_BAKE
    // The texel's footprint, as lcsn render --filter gives each pixel: dpdx = (scale, 0),
    // dpdy = (0, scale).
    vec3 e = lcsn_eval_filtered(u_origin_cell + ivec2(f), p - f, vec2(u_pixel_scale, 0.0), vec2(0.0, u_pixel_scale));
#else
    vec3 e = lcsn_eval(u_origin_cell + ivec2(f), p - f);
#endif
    frag_color = u_view == 0 ? vec4(e.x, e.x, e.x, 1.0) : vec4(e, 1.0);
  } else {
    // Kernel coordinates: layer cells from the impulse, y down.
    vec2 q = vec2(v_uv.x * 2.0 - 1.0, 1.0 - v_uv.y * 2.0) * u_kernel_extent;
    float k = lcsn_kernel(u_kernel_layer, u_kernel_index, q).x * u_kernel_gain;
    // Positive lobes warm, negative lobes cool, zero mid grey.
    vec3 pos = vec3(1.0, 0.85, 0.55), neg = vec3(0.45, 0.7, 1.0);
    vec3 c = vec3(0.18) + (k >= 0.0 ? pos : neg) * min(abs(k), 1.0) * 0.82;
    frag_color = vec4(c, 1.0);
  }
}
`;

export const fragmentShader = lcsnLibrary + '\n' + fragmentMain;

// lcsn_normal as the library defines it (one implementation), for the mesh's small program.
const lcsnNormal = lcsnLibrary.match(/vec3 lcsn_normal\(vec3 e, float bump\) \{[^}]*\}/)?.[0];
if (!lcsnNormal) throw new Error('lcsn_es.glsl: lcsn_normal not found');

const meshFragment = /* glsl */ `
uniform sampler2D u_baked;     // (value, d/dx, d/dy) over the texture region of the UV square
uniform float u_lod_max;       // the last mip level baked (0: level 0 only, the unfiltered switch)
uniform float u_bump;          // bump strength (lcsn_normal)
uniform vec3 u_light_dir;      // towards the light, view space
in vec2 v_uv;
in vec3 v_view_pos;
in vec3 v_normal;
out vec4 frag_color;
${lcsnNormal}

// Tangent frame from screen-space derivatives (no tangent attribute needed on any mesh).
mat3 uv_frame(vec3 n) {
  vec3 q0 = dFdx(v_view_pos), q1 = dFdy(v_view_pos);
  vec2 st0 = dFdx(v_uv), st1 = dFdy(v_uv);
  vec3 q1perp = cross(q1, n), q0perp = cross(n, q0);
  vec3 t = q1perp * st0.x + q0perp * st1.x;
  vec3 b = q1perp * st0.y + q0perp * st1.y;
  float det = max(dot(t, t), dot(b, b));
  float s = det == 0.0 ? 0.0 : inversesqrt(det);
  return mat3(t * s, b * s, n);
}

void main() {
  // The bake's row 0 (bottom, v = 0) is the region's last row: texture y grows downwards (as in
  // renders) while v grows upwards, so the UVs sample it directly.
  // The mip level as GL chooses it (the longer screen axis of the footprint, in level-0 texels),
  // clamped to the levels baked so far: trilinear between filtered levels, level 0 alone when the
  // filter is off or while the chain is being baked.
  vec2 texels = vec2(textureSize(u_baked, 0));
  vec2 du = dFdx(v_uv) * texels, dv = dFdy(v_uv) * texels;
  float lod = 0.5 * log2(max(max(dot(du, du), dot(dv, dv)), 1e-12));
  vec3 e = textureLod(u_baked, v_uv, clamp(lod, 0.0, u_lod_max)).xyz;
  vec3 nt = lcsn_normal(e, u_bump);
  vec3 n = normalize(v_normal);
  if (!gl_FrontFacing) n = -n;
  vec3 nv = normalize(uv_frame(n) * vec3(nt.x, -nt.y, nt.z));
  float diffuse = max(dot(nv, normalize(u_light_dir)), 0.0);
  float albedo = clamp(e.x, 0.0, 1.0);
  frag_color = vec4(vec3(albedo * (0.25 + 0.75 * diffuse)), 1.0);
}
`;

// The mesh view: the baked texture (value and analytic gradient, src/views.js) on the mesh's UVs,
// lit with the gradient's normal as bump map. Its own small program: the noise is never evaluated
// per fragment here (SwiftShader would pay for the big program's every branch). With the filter on,
// the texture's mip levels hold lcsn_eval_filtered for their texels, so a receding or minified
// surface samples the noise convolved with (about) its footprint instead of aliasing.
export function createMeshMaterial(baked) {
  return new THREE.ShaderMaterial({
    glslVersion: THREE.GLSL3,
    vertexShader,
    fragmentShader: meshFragment,
    uniforms: {
      u_baked: { value: baked },
      u_lod_max: { value: 0 },
      u_bump: { value: 0.05 },
      u_light_dir: { value: new THREE.Vector3(0.4, 0.6, 1.0) },
    },
    toneMapped: false,
  });
}

// A 1 x 1 texture of zeros until the first pack arrives: lcsn_supported() is false and the value 0.
export function emptyDataTexture() {
  return makeDataTexture(new Float32Array(256 * 4), 1);
}

export function makeDataTexture(texels, rows) {
  const tex = new THREE.DataTexture(texels, 256, rows, THREE.RGBAFormat, THREE.FloatType);
  tex.minFilter = THREE.NearestFilter;
  tex.magFilter = THREE.NearestFilter;
  tex.generateMipmaps = false;
  tex.flipY = false;
  tex.colorSpace = THREE.NoColorSpace;
  tex.needsUpdate = true;
  return tex;
}

// filteredBake: the bake view evaluates lcsn_eval_filtered (the mesh's mip levels), in a program
// of its own.
export function createMaterial({ filteredBake = false } = {}) {
  return new THREE.ShaderMaterial({
    glslVersion: THREE.GLSL3,
    defines: filteredBake ? { LCSN_DATA_TEXTURE: 1, LCSN_WEB_FILTERED_BAKE: 1 } : { LCSN_DATA_TEXTURE: 1 },
    vertexShader,
    fragmentShader,
    uniforms: {
      lcsn_data_tex: { value: emptyDataTexture() },
      u_view: { value: 0 },
      u_origin_cell: { value: new THREE.Vector2(0, 0) },
      u_origin_frac: { value: new THREE.Vector2(0, 0) },
      u_pixel_scale: { value: 1 / 64 },
      u_height: { value: 512 },
      u_kernel_layer: { value: 0 },
      u_kernel_index: { value: 0 },
      u_kernel_extent: { value: 1 },
      u_kernel_gain: { value: 1 },
    },
    // Raw output: no tone mapping and no colour-space conversion touch the value.
    toneMapped: false,
  });
}

// Copies a texture onto the whole target, stretched (nearest texel): the coarse image onto the canvas
// or the bake. Values are copied unchanged (no colour-space conversion).
export function createBlitMaterial() {
  return new THREE.ShaderMaterial({
    glslVersion: THREE.GLSL3,
    vertexShader: /* glsl */ `
out vec2 v_uv;
void main() {
  v_uv = uv;
  gl_Position = vec4(position.xy, 0.0, 1.0);
}
`,
    fragmentShader: /* glsl */ `
uniform sampler2D u_src;
in vec2 v_uv;
out vec4 frag_color;
void main() { frag_color = texture(u_src, v_uv); }
`,
    uniforms: { u_src: { value: null } },
    depthTest: false,
    depthWrite: false,
    toneMapped: false,
  });
}
