// Pixel test: lcsn evaluated by the addon's shader library inside a real Godot 4.6 (the official
// web export, Compatibility renderer, WebGL 2 on SwiftShader) against the CPU reference
// (`lcsn render --reference`, the point evaluator), pixel for pixel.
//
//   node test_pixels.mjs LCSN_BINARY ASSET.lcsn.json[:BLOCK][@SEED_OFFSET][+node] [...] [--screenshots DIR]
//
// BLOCK (pixels): evaluate only a BLOCK x BLOCK square at the canvas centre, for assets whose
// per-pixel cost is too high for SwiftShader over the whole Plane (fig8's density layer is
// evaluated per impulse: ~50x the fabric's cost; ~10 s a frame for a 32 x 32 canvas here).
// SEED_OFFSET: the realisation the generic shaders offer (docs/model.md section 7), set the way
// they set it (a uniform int seed_offset bound to LCSN_SEED_OFFSET) and compared with
// `lcsn render --seed-offset`; its negative control is the offset-0 reference.
// +node: evaluate through the VisualShader node's function (lcsn_spot_noise_node.gdshaderinc,
// lcsn_node_spot_noise with uv_scale 1, so its gradient output is the texture-unit gradient).
//
// How the pixels correspond: the test shader evaluates lcsn at p = origin + FRAGCOORD.xy * scale,
// which is exactly where `lcsn render --origin --scale` puts pixel (i, j)'s centre:
// origin + (i + 0.5, j + 0.5) * scale. Two calibration shaders check that screenshot pixel (x, y)
// is FRAGCOORD (x + 0.5, y + 0.5) (y down; the other orientation is detected and handled) and find
// the pixels the Plane mesh covers (edge pixels, blended by MSAA, drop out).
// Colour: a ramp of known inputs measures the export's transfer curve (display.mjs) and fits its
// one free parameter, the environment's exposure.
// Verdict per asset: every covered pixel within TOLERANCE bytes in all three channels (value,
// d/dx, d/dy); and the same comparison against the asset with seed + 1 must fail (the test can
// tell a different texture apart).
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import { Godot, fail } from './godot.mjs';
import { inlineIncludes, constDataHook } from './shader_source.mjs';
import { readFloatTiff } from './tiff.mjs';
import { display, informativeRange } from './display.mjs';

const SIZE = 256;                 // canvas pixels; the Plane covers ~166 x 166 of them
const ORIGIN = [0.37, 1.21];      // texture units at the canvas's top-left corner
const SCALE = 0.04;               // texture units per pixel: 12.8 units across, 1.6 tiles of fig6
// Bytes: the bound the ramp check holds the transfer model to (8-bit rounding, 0.5, plus the
// model's own error); float differences (the GPU parity tests measure < 5e-7 in value) stay far
// below a byte. One byte is ~1/300 of the display window, ~0.005 in fig6's value.
const TOLERANCE = 1.0;

const argv = process.argv.slice(2);
const shotsAt = argv.indexOf('--screenshots');
const shotsDir = shotsAt >= 0 ? argv.splice(shotsAt, 2)[1] : null;   // keeps each asset's Godot picture
const [lcsnBin, ...assets] = argv;
if (!lcsnBin || !assets.length) fail('usage: node test_pixels.mjs LCSN_BINARY ASSET.lcsn.json[:BLOCK] [...] [--screenshots DIR]');
if (!fs.existsSync(lcsnBin)) fail(`lcsn binary ${lcsnBin} not found`);

// Runs the lcsn command line; its --json line. Throws with lcsn's message on failure.
function lcsn(...args) {
  try {
    return JSON.parse(execFileSync(lcsnBin, [...args, '--json'], { encoding: 'utf8' }).trim().split('\n').pop());
  } catch (e) {
    throw new Error(`lcsn ${args.join(' ')}: ${e.stderr || e.message}`);
  }
}

// The CPU reference of an asset over the block of canvas pixels [x0, x0 + w) x [y0, y0 + w)
// (shader pixel coordinates): value and gradient images, unclamped float32.
function reference(asset, tag, { x0, y0, w }, seedOffset = 0) {
  const origin = [ORIGIN[0] + x0 * SCALE, ORIGIN[1] + y0 * SCALE];
  const common = ['--size', `${w}x${w}`, `--origin=${origin.join(',')}`, '--scale', String(SCALE), '--reference', '--bits', '32',
                  '--seed-offset', String(seedOffset)];
  const v = lcsn('render', asset, '-o', path.join(work, `${tag}.value.tif`), ...common);
  const g = lcsn('render', asset, '-o', path.join(work, `${tag}.gradient.tif`), '--channel', 'gradient', ...common);
  return { value: readFloatTiff(v.output).data, gradient: readFloatTiff(g.output).data, stats: { v, g } };
}

const unshaded = (body) => `shader_type spatial;\nrender_mode unshaded;\nvoid fragment() {\n${body}\n}\n`;

const g = await Godot.start({ size: SIZE });
const work = fs.mkdtempSync(path.join(os.tmpdir(), 'lcsn-godot4-pixels-'));
let failed = false;
const check = (ok, msg) => { console.log(`${ok ? 'ok  ' : 'FAIL'} ${msg}`); if (!ok) failed = true; return ok; };
try {
  console.log(`Godot started in ${g.startSeconds.toFixed(1)} s`);
  await g.setDisplayMode('Plane');

  // 1. Pixel correspondence and the Plane's coverage. Outputs are 0 or 1 (bytes 0 / 255 whatever
  // the transfer curve). Blue: FRAGCOORD at the pixel centre and in the top half.
  const cal = (inv) => unshaded(`
    vec3 c = vec3(float(int(FRAGCOORD.x) % 2), float(int(FRAGCOORD.y) % 2),
                  (abs(fract(FRAGCOORD.x) - 0.5) < 0.01 && abs(fract(FRAGCOORD.y) - 0.5) < 0.01 && FRAGCOORD.y < ${SIZE / 2}.0) ? 1.0 : 0.0);
    ALBEDO = ${inv ? 'vec3(1.0) - c' : 'c'};`);
  const shots = [];
  for (const inv of [false, true]) {
    const errors = await g.loadShader(cal(inv));
    if (!check(errors.length === 0, `calibration shader compiles ${errors.join(' | ')}`)) throw new Error('calibration');
    shots.push((await g.pixels()).data);
  }
  const expect = (x, fy) => [255 * (x % 2), 255 * (fy % 2), fy < SIZE / 2 ? 255 : 0];
  let best = null;
  for (const flip of [false, true]) {
    const mask = new Uint8Array(SIZE * SIZE);
    let n = 0;
    for (let y = 0; y < SIZE; y++) for (let x = 0; x < SIZE; x++) {
      const e = expect(x, flip ? SIZE - 1 - y : y), i = y * SIZE + x;
      const ok = [0, 1, 2].every((c) => shots[0][3 * i + c] === e[c] && shots[1][3 * i + c] === 255 - e[c]);
      if (ok) { mask[i] = 1; n++; }
    }
    if (!best || n > best.n) best = { flip, mask, n };
  }
  const { flip, mask, n: covered } = best;
  check(covered > 0.3 * SIZE * SIZE, `screenshot pixel (x, y) is FRAGCOORD (x + 0.5, ${flip ? 'H - y - 0.5' : 'y + 0.5'}) on ${covered} pixels (${(100 * covered / SIZE / SIZE).toFixed(1)} % of the canvas, the Plane)`);
  const fy = (y) => (flip ? SIZE - 1 - y : y);
  const fragY = flip ? `(${SIZE}.0 - FRAGCOORD.y)` : 'FRAGCOORD.y';

  // 2. The transfer curve: inputs known per pixel, three periods so every channel sweeps [0, 1).
  const periods = [97, 89, 101];
  const rampInput = (x, y, c) => { const t = [x + 0.5, fy(y) + 0.5, x + fy(y) + 1][c] / periods[c]; return t - Math.floor(t); };
  {
    const errors = await g.loadShader(unshaded(`
    vec2 f = vec2(FRAGCOORD.x, ${fragY});
    ALBEDO = fract(vec3(f.x / ${periods[0]}.0, f.y / ${periods[1]}.0, (f.x + f.y) / ${periods[2]}.0));`));
    check(errors.length === 0, `ramp shader compiles ${errors.join(' | ')}`);
  }
  const ramp = (await g.pixels()).data;
  const samples = [];
  for (let i = 0; i < SIZE * SIZE; i++) if (mask[i])
    for (let c = 0; c < 3; c++) samples.push([rampInput(i % SIZE, Math.floor(i / SIZE), c), ramp[3 * i + c]]);
  const sse = (E) => samples.reduce((s, [c, b]) => { const d = display(c, E); return d > 1 && d < 254 ? s + (d - b) ** 2 : s; }, 0);
  let E = 1, bestErr = Infinity;
  for (let e = 0.25; e <= 4; e += 0.005) { const s = sse(e); if (s < bestErr) { bestErr = s; E = e; } }
  for (let step = 0.0025; step > 1e-5; step /= 2) for (const e of [E - step, E + step]) { const s = sse(e); if (s < bestErr) { bestErr = s; E = e; } }
  let rampMax = 0;
  for (const [c, b] of samples) rampMax = Math.max(rampMax, Math.abs(display(c, E) - b));
  check(rampMax <= TOLERANCE, `transfer curve: byte = display(c, exposure ${E.toFixed(4)}) within ${rampMax.toFixed(3)} bytes over ${samples.length} ramp samples (limit ${TOLERANCE})`);
  const [lo, hi] = informativeRange(E);

  // 3. The assets.
  for (const arg of assets) {
    const m = arg.match(/^(.*?)(?::(\d+))?(?:@(-?\d+))?(\+node)?$/);
    const [asset, blockArg, offsetArg, viaNode] = [m[1], m[2], m[3], Boolean(m[4])];
    const offset = offsetArg === undefined ? null : Number(offsetArg);
    const name = path.basename(asset, '.lcsn.json') + (offset === null ? '' : `.seed-offset-${offset}`) + (viaNode ? '.node' : '');
    const w = blockArg ? Number(blockArg) : SIZE;
    const block = { x0: (SIZE - w) / 2, y0: (SIZE - w) / 2, w };
    const pack = lcsn('pack', asset, '-o', work, '--format', 'ubo');
    const ref = reference(asset, name, block, offset ?? 0);
    // Windows mapping value and gradient into the unclamped part of the curve, with margins.
    const [vmin, vmax] = [ref.stats.v.min, ref.stats.v.max];
    const gmax = Math.max(Math.abs(ref.stats.g.min), Math.abs(ref.stats.g.max));
    const a = lo + 0.02, b = (hi - lo - 0.04) / (vmax - vmin), mid = (lo + hi) / 2, gs = (hi - lo - 0.04) / 2 / gmax;
    const shader = inlineIncludes(`shader_type spatial;
render_mode unshaded;
${constDataHook(path.join(work, `${pack.name}.ubo.bin`))}
${offset === null ? '' : `uniform int seed_offset = ${offset};\n#define LCSN_SEED_OFFSET seed_offset`}
#include "res://addons/lcsn/${viaNode ? 'lcsn_spot_noise_node.gdshaderinc' : 'lcsn.gdshaderinc'}"
void fragment() {
    vec2 f = vec2(FRAGCOORD.x, ${fragY});
    ALBEDO = vec3(0.0);
    if (f.x >= ${block.x0}.0 && f.x < ${block.x0 + w}.0 && f.y >= ${block.y0}.0 && f.y < ${block.y0 + w}.0) {
        vec2 p = vec2(${ORIGIN[0]}, ${ORIGIN[1]}) + f * ${SCALE};
${viaNode ? `        float nv;
        vec2 ng;
        vec3 nn;
        lcsn_node_spot_noise(p, 1.0, 0.02, nv, ng, nn);
        vec3 e = vec3(nv, ng);` : '        vec3 e = lcsn_eval_uv(p);'}
        ALBEDO = vec3(${a} + ${b} * (e.x - ${vmin}), ${mid} + ${gs} * e.y, ${mid} + ${gs} * e.z);
    }
}
`, `${name} pixel-test shader`);
    const t0 = Date.now();
    const errors = await g.loadShader(shader);
    const gpu = (await g.pixels(path.join(shotsDir || work, `godot4-pixels-${name}.png`))).data;
    console.log(`${name}: ${pack.vec4_count} vec4 of data, shader ${shader.length} chars, compiled and drawn in ${((Date.now() - t0) / 1000).toFixed(1)} s`);
    if (!check(errors.length === 0, `${name}: no SHADER ERROR ${errors.join(' | ')}`)) continue;

    // Per channel: max / mean absolute error in bytes, and the fraction beyond TOLERANCE.
    const compare = (r) => {
      const err = [[], [], []];
      for (let j = 0; j < w; j++) for (let i = 0; i < w; i++) {
        const x = block.x0 + i, y = fy(block.y0 + j), k = y * SIZE + x, q = j * w + i;
        if (!mask[k]) continue;
        const want = [a + b * (r.value[q] - vmin), mid + gs * r.gradient[2 * q], mid + gs * r.gradient[2 * q + 1]];
        for (let c = 0; c < 3; c++) err[c].push(Math.abs(display(want[c], E) - gpu[3 * k + c]));
      }
      return err.map((e) => ({ n: e.length, max: Math.max(...e), mean: e.reduce((s, x) => s + x, 0) / e.length, over: e.filter((x) => x > TOLERANCE).length / e.length }));
    };
    const fmt = (s) => s.map((c, k) => `${['value', 'd/dx', 'd/dy'][k]} max ${c.max.toFixed(2)} mean ${c.mean.toFixed(3)}`).join('; ');
    const stats = compare(ref);
    check(stats[0].n > 0.5 * Math.min(covered, w * w) && stats.every((c) => c.max <= TOLERANCE),
          `${name}: ${stats[0].n} pixels within ${TOLERANCE} bytes of the CPU reference (${fmt(stats)}; value window [${vmin.toFixed(3)}, ${vmax.toFixed(3)}] -> [${a.toFixed(3)}, ${(hi - 0.02).toFixed(3)}], gradient +-${gmax.toFixed(2)})`);

    // Negative control: the same asset with seed + 1 (with a seed offset: the offset-0 realisation)
    // must not pass.
    if (offset === null) {
      const other = JSON.parse(fs.readFileSync(asset, 'utf8'));
      other.seed = (other.seed ?? 0) + 1;
      const otherPath = path.join(work, `${name}.seed-plus-1.lcsn.json`);
      fs.writeFileSync(otherPath, JSON.stringify(other));
      const bad = compare(reference(otherPath, `${name}.seed-plus-1`, block));
      check(bad[0].over > 0.2, `${name}: against seed + 1 the comparison fails (${(100 * bad[0].over).toFixed(1)} % of value pixels beyond ${TOLERANCE} bytes; ${fmt(bad)})`);
    } else {
      const bad = compare(reference(asset, `${name}.offset-0`, block, 0));
      check(bad[0].over > 0.2, `${name}: against seed offset 0 the comparison fails (${(100 * bad[0].over).toFixed(1)} % of value pixels beyond ${TOLERANCE} bytes; ${fmt(bad)})`);
    }
  }
  // Leave a cheap shader behind: the heavy one would keep SwiftShader busy every frame.
  await g.loadShader(unshaded('ALBEDO = vec3(0.0);'));
} catch (e) {
  check(false, e.stack || String(e));
} finally {
  await g.close();
}
if (failed) {
  console.error(`FAIL (intermediate files kept in ${work})`);
  process.exit(1);
}
fs.rmSync(work, { recursive: true, force: true });
console.log('PASS');
