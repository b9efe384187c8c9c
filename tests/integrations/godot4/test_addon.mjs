// The addon's shaders in a real Godot 4.6 (the official web export, Compatibility renderer):
// each compiles without a SHADER ERROR and draws; a broken shader does produce one (the check
// works); and Godot's NORMAL_MAP convention, settled by rendering: the fabric shader's lit output
// through NORMAL_MAP must match the same normal given directly in view space.
//
//   node test_addon.mjs LCSN_BINARY FABRIC_ASSET.lcsn.json [--screenshots DIR]
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import { Godot, fail } from './godot.mjs';
import { ADDON_DIR, shaderFile, withConstData, inlineIncludes, constDataHook } from './shader_source.mjs';

// The Godot 4 example of docs/shaderlib.md section 2, read from the doc so the two cannot drift.
function docsGodotExample() {
  const doc = fs.readFileSync(path.join(ADDON_DIR, '../../../../docs/shaderlib.md'), 'utf8');
  const block = doc.split('```').find((part) => part.startsWith('glsl\nshader_type spatial;'));
  if (!block) fail('docs/shaderlib.md: no ```glsl block starting with shader_type spatial; (the Godot 4 example)');
  return block.slice('glsl\n'.length);
}

const args = process.argv.slice(2);
const shotsAt = args.indexOf('--screenshots');
const shotsDir = shotsAt >= 0 ? args.splice(shotsAt, 2)[1] : null;
// Small for the test (SwiftShader's cost is per pixel), larger for the documentation's pictures.
const SIZE = shotsDir ? 256 : 128;
const [lcsnBin, fabricAsset] = args;
if (!lcsnBin || !fabricAsset) fail('usage: node test_addon.mjs LCSN_BINARY FABRIC_ASSET.lcsn.json [--screenshots DIR]');

let failed = false;
const check = (ok, msg) => { console.log(`${ok ? 'ok  ' : 'FAIL'} ${msg}`); if (!ok) failed = true; return ok; };
const addon = (f) => path.join(ADDON_DIR, f);

// Pixels (RGB triples) of `img` differing from `base` by more than 8 in some channel.
const changed = (img, base) => {
  let n = 0;
  for (let i = 0; i < SIZE * SIZE; i++)
    if ([0, 1, 2].some((c) => Math.abs(img.data[3 * i + c] - base.data[3 * i + c]) > 8)) n++;
  return n;
};
const meanAbs = (a, b, mask) => {
  let s = 0, n = 0;
  for (let i = 0; i < SIZE * SIZE; i++) if (mask[i]) for (let c = 0; c < 3; c++) { s += Math.abs(a.data[3 * i + c] - b.data[3 * i + c]); n++; }
  return s / n;
};

// Mesh pixels that are clearly magenta (the generic shaders' debug colour, unsupported_color), on
// the mesh (where the white and black materials differ).
const magenta = (img, white, black) => {
  let n = 0;
  for (let i = 0; i < SIZE * SIZE; i++) {
    if (![0, 1, 2].some((c) => Math.abs(white.data[3 * i + c] - black.data[3 * i + c]) > 8)) continue;
    const [r, gr, b] = [img.data[3 * i], img.data[3 * i + 1], img.data[3 * i + 2]];
    if (r > gr + 80 && b > gr + 80) n++;
  }
  return n;
};

// A spatial shader calling the VisualShader node's function the way the node's _get_code does
// (CALL of lcsn_spot_noise_node.gd, read from the script), with the data as a const array.
function nodeShader(uboBin) {
  const script = fs.readFileSync(addon('lcsn_spot_noise_node.gd'), 'utf8');
  const m = script.match(/^const CALL := "(.*)"$/m);
  if (!m) throw new Error(`${addon('lcsn_spot_noise_node.gd')}: no 'const CALL := "..."' line`);
  const args = ['UV', '8.0', '0.02', 'n_value', 'n_gradient', 'n_normal'];
  let i = 0;
  const call = m[1].replace(/%s/g, () => args[i++]);
  const global = script.match(/_get_global_code[^]*?return '([^']*)\\n'/);
  if (!global) throw new Error(`${addon('lcsn_spot_noise_node.gd')}: no _get_global_code returning one line`);
  return inlineIncludes(`shader_type spatial;
${constDataHook(uboBin)}
${global[1]}
void fragment() {
    float n_value;
    vec2 n_gradient;
    vec3 n_normal;
    ${call}
    ALBEDO = vec3(n_value * 0.5);
    NORMAL_MAP = n_normal;
}
`, 'LCSN Spot Noise node shader');
}

const g = await Godot.start({ size: SIZE });
const work = fs.mkdtempSync(path.join(os.tmpdir(), 'lcsn-godot4-addon-'));
const fabricUbo = path.join(work, 'fabric.ubo.bin');
try {
  try {
    execFileSync(lcsnBin, ['pack', fabricAsset, '-o', work, '--format', 'ubo', '--name', 'fabric'], { encoding: 'utf8' });
  } catch (e) {
    throw new Error(`lcsn pack ${fabricAsset}: ${e.stderr || e.message}`);
  }
  console.log(`Godot started in ${g.startSeconds.toFixed(1)} s`);
  for (const mode of shotsDir ? ['Circle', 'Plane'] : ['Circle']) {
    await g.setDisplayMode(mode);
    // The mesh's pixels: where an unshaded black and an unshaded white material differ.
    await g.loadShader('shader_type spatial;\nrender_mode unshaded;\nvoid fragment() { ALBEDO = vec3(1.0); }\n');
    const white = await g.pixels();
    await g.loadShader('shader_type spatial;\nrender_mode unshaded;\nvoid fragment() { ALBEDO = vec3(0.0); }\n');
    const black = await g.pixels();
    const mesh = changed(white, black);
    check(mesh > 0.2 * SIZE * SIZE, `${mode}: the mesh covers ${mesh} pixels`);

    const cases = [
      ['fabric_spatial.gdshader as shipped (texture path, no texture bound)', shaderFile(addon('fabric_spatial.gdshader'))],
      // with data (the const-array hook in place of its #define LCSN_DATA_TEXTURE line): drawn
      // on the Plane by the normal-map probe below; on the sphere only for the screenshots
      ...(shotsDir ? [['fabric_spatial.gdshader with the fig6 data', withConstData(addon('fabric_spatial.gdshader'), fabricUbo)]] : []),
      ['baked.gdshader as shipped', shaderFile(addon('baked.gdshader'))],
      // canvas_item: compiled by the engine; a 3D mesh does not draw a 2D material
      ['canvas_item.gdshader as shipped (array path)', shaderFile(addon('canvas_item.gdshader')), { draws: false }],
      ['canvas_item.gdshader with the fig6 data', withConstData(addon('canvas_item.gdshader'), fabricUbo), { draws: false }],
      ['the docs/shaderlib.md example (spatial, texture path)', inlineIncludes(docsGodotExample(), 'shaderlib.md example')],
      ['the library with LRP and density layers compiled out, small loop bounds', inlineIncludes(`shader_type spatial;
#define LCSN_ENABLE_LRP 0
#define LCSN_ENABLE_DENSITY_LAYERS 0
#define LCSN_DATA_SIZE 64
#define LCSN_MAX_IMPULSES 16
#define LCSN_MAX_GAUSSIANS 4
#include "res://addons/lcsn/lcsn.gdshaderinc"
void fragment() { ALBEDO = vec3(lcsn_eval_uv(UV * 8.0).x); }
`, 'options')],
    ];
    if (mode === 'Plane') cases.length = 2;   // the Plane (screenshots only) repeats the fabrics
    else cases.push(
      // the generic shaders: with no data the debug stripes (checked below), with data the noise
      ['lcsn_spatial.gdshader as shipped (no data: debug stripes)', shaderFile(addon('lcsn_spatial.gdshader'))],
      ['lcsn_spatial.gdshader with the fig6 data', withConstData(addon('lcsn_spatial.gdshader'), fabricUbo)],
      ['lcsn_canvas.gdshader as shipped', shaderFile(addon('lcsn_canvas.gdshader')), { draws: false }],
      ['lcsn_canvas.gdshader with the fig6 data', withConstData(addon('lcsn_canvas.gdshader'), fabricUbo), { draws: false }],
      // the VisualShader node's code, called as the node writes it (lcsn_spot_noise_node.gd's CALL)
      ['the LCSN Spot Noise node code with the fig6 data', nodeShader(fabricUbo)],
      // every shipped specialised shader (examples/NAME.gdshader: the data inside, no data file),
      // but fig8's: its density layer is evaluated per impulse (~50x the fabric), and one frame of
      // the whole mesh took over 5 minutes on SwiftShader here (the pixel test draws fig8 in a
      // 16 x 16 block; its specialised Godot code is held to the CPU reference by the GPU test
      // Dialects/SpecializedParity/godot)
      ...fs.readdirSync(addon('examples')).filter((f) => f.endsWith('.gdshader') && !f.startsWith('fig8-')).sort()
        .map((f) => [`examples/${f} (specialised, as shipped)`, shaderFile(addon(`examples/${f}`))]),
    );
    const drawn = {};
    for (const [what, code, opts = {}] of cases) {
      const t0 = Date.now();
      const errors = await g.loadShader(code);
      const img = await g.pixels(shotsDir && what.startsWith('fabric_spatial.gdshader with')
        ? path.join(shotsDir, `godot4-fabric-${mode.toLowerCase()}.png`) : undefined);
      drawn[what] = img;
      const secs = ((Date.now() - t0) / 1000).toFixed(1);
      check(errors.length === 0, `${mode}: ${what}: no SHADER ERROR (${secs} s)${errors.length ? '\n    ' + errors.join('\n    ') : ''}`);
      if (opts.draws !== false && !what.includes('debug stripes')) {
        const n = changed(img, black);
        check(n > 0.5 * mesh, `${mode}: ${what}: draws (${n} of the mesh's ${mesh} pixels differ from black)`);
      }
    }
    if (mode === 'Circle') {
      // lcsn_data_tex is hint_default_black: with no texture, lcsn_supported() is false and the
      // generic shader draws its magenta stripes (a white default would read layout version 1).
      const stripes = magenta(drawn['lcsn_spatial.gdshader as shipped (no data: debug stripes)'], white, black);
      check(stripes > 0.25 * mesh, `${mode}: lcsn_spatial.gdshader with no data shows the debug colour (${stripes} magenta pixels of the mesh's ${mesh})`);
      const noise = magenta(drawn['lcsn_spatial.gdshader with the fig6 data'], white, black);
      check(noise < 0.02 * mesh, `${mode}: lcsn_spatial.gdshader with data does not (${noise} magenta pixels)`);
      // The shipped specialised fabric draws what the generic shader draws with the same data
      // (both lit alike; the generic path is held to lcsn render by the pixel test).
      const spec = drawn['examples/fig6-fabric-weave.gdshader (specialised, as shipped)'];
      const generic = drawn['lcsn_spatial.gdshader with the fig6 data'];
      if (!spec) throw new Error('examples/fig6-fabric-weave.gdshader was not drawn');
      let worst = 0;
      const meshMask = (i) => [0, 1, 2].some((c) => Math.abs(white.data[3 * i + c] - black.data[3 * i + c]) > 8);
      for (let i = 0; i < SIZE * SIZE; i++) if (meshMask(i))
        for (let c = 0; c < 3; c++) worst = Math.max(worst, Math.abs(spec.data[3 * i + c] - generic.data[3 * i + c]));
      check(worst <= 1, `${mode}: the specialised fig6 shader draws the generic shader's pixels (largest difference ${worst} bytes over the mesh, limit 1)`);
      check(magenta(spec, white, black) === 0, `${mode}: the specialised fig6 shader needs no data (no debug stripes)`);
      // seed_offset: another realisation, same shader, no new data.
      const genericText = fs.readFileSync(addon('lcsn_spatial.gdshader'), 'utf8');
      const offsetLine = 'uniform int seed_offset : hint_range(0, 1000) = 0;';
      if (!genericText.includes(offsetLine)) throw new Error(`${addon('lcsn_spatial.gdshader')}: expected the line '${offsetLine}'`);
      const moved = path.join(work, 'lcsn_spatial_offset5.gdshader');
      fs.writeFileSync(moved, genericText.replace(offsetLine, offsetLine.replace('= 0;', '= 5;')));
      const errors = await g.loadShader(withConstData(moved, fabricUbo));
      check(errors.length === 0, `${mode}: lcsn_spatial.gdshader with seed_offset 5 compiles ${errors.join(' | ')}`);
      const n = changed(await g.pixels(), drawn['lcsn_spatial.gdshader with the fig6 data']);
      check(n > 0.3 * mesh, `${mode}: seed_offset 5 draws another realisation (${n} of the mesh's ${mesh} pixels differ from offset 0)`);
    }
  }

  // The check can fail: a type error, and a call to a library function that does not exist.
  for (const [what, code] of [
    ['a type error (float assigned to vec3)', 'shader_type spatial;\nvoid fragment() { ALBEDO = 1.0; }\n'],
    ['a call to a library function that does not exist', inlineIncludes('shader_type spatial;\n#include "res://addons/lcsn/lcsn.gdshaderinc"\nvoid fragment() { ALBEDO = lcsn_eval_nonexistent(UV); }\n', 'broken')],
  ]) {
    const errors = await g.loadShader(code);
    check(errors.some((l) => l.startsWith('SHADER ERROR:')), `a broken shader (${what}) produces a SHADER ERROR: ${errors.find((l) => l.startsWith('SHADER ERROR:'))}`);
  }

  // NORMAL_MAP convention on the face-on Plane (UV.y runs down the screen), lit by the scene's
  // DirectionalLight3D and sky. Reference: the fabric's normal given as NORMAL in view space
  // (x right, y up: texture y runs down, so the view-space y of the height-field normal is
  // +bump * d/dy). The shipped fabric shader (NORMAL_MAP with y flipped) must match it, and the
  // unflipped variant must not.
  await g.setDisplayMode('Plane');
  const fabric = fs.readFileSync(addon('fabric_spatial.gdshader'), 'utf8');
  const flipLine = 'NORMAL_MAP = vec3(n.x, -n.y, n.z) * 0.5 + 0.5;';
  if (!fabric.includes(flipLine)) throw new Error(`${addon('fabric_spatial.gdshader')}: expected the line '${flipLine}'`);
  // Point-sampled (anti_alias off): the probe is about the normal's convention, and the footprint
  // filter (on by default) smooths the bump at this distance to under 1 byte.
  const aaLine = 'uniform bool anti_alias = true;';
  if (!fabric.includes(aaLine)) throw new Error(`${addon('fabric_spatial.gdshader')}: expected the line '${aaLine}'`);
  const variant = (replacement) => {
    const f = path.join(work, 'fabric_variant.gdshader');
    fs.writeFileSync(f, fabric.replace(flipLine, replacement).replace(aaLine, 'uniform bool anti_alias = false;'));
    return withConstData(f, fabricUbo);
  };
  const renders = {};
  for (const [key, line] of [
    ['view', 'NORMAL = normalize(vec3(-lcsn_bump * e.y, lcsn_bump * e.z, 1.0));'],
    ['shipped', flipLine],
    ['unflipped', 'NORMAL_MAP = n * 0.5 + 0.5;'],
    ['flat', 'NORMAL_MAP = vec3(0.5, 0.5, 1.0);'],
  ]) {
    const errors = await g.loadShader(variant(line));
    check(errors.length === 0, `normal-map probe '${key}' compiles ${errors.join(' | ')}`);
    renders[key] = await g.pixels();
  }
  await g.loadShader('shader_type spatial;\nrender_mode unshaded;\nvoid fragment() { ALBEDO = vec3(1.0); }\n');
  const white = await g.pixels();
  const mask = Uint8Array.from({ length: SIZE * SIZE }, (_, i) => (white.data[3 * i] === 255 && white.data[3 * i + 1] === 255 && white.data[3 * i + 2] === 255 ? 1 : 0));
  const d = Object.fromEntries(['shipped', 'unflipped', 'flat'].map((k) => [k, meanAbs(renders[k], renders.view, mask)]));
  check(d.flat > 2, `normal-map probe: the bump changes the lit image (flat vs view-space normal: mean ${d.flat.toFixed(2)} bytes)`);
  check(d.shipped < 0.25 * d.unflipped && d.shipped < 0.25 * d.flat,
        `NORMAL_MAP is OpenGL-style (green = -UV.y, up the Plane): the shipped y-flip matches the view-space normal to ${d.shipped.toFixed(2)} bytes mean, the unflipped map is off by ${d.unflipped.toFixed(2)}`);
  await g.loadShader('shader_type spatial;\nrender_mode unshaded;\nvoid fragment() { ALBEDO = vec3(0.0); }\n');
} catch (e) {
  check(false, e.stack || String(e));
} finally {
  await g.close();
  fs.rmSync(work, { recursive: true, force: true });
}
if (failed) fail('see above');
console.log('PASS');
