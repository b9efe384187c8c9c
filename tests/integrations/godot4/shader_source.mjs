// Shader text for the web export, which cannot read our res:// files: #include lines are inlined
// (res://addons/lcsn/X -> integrations/godot/addons/lcsn/X), and packed data becomes a const
// array behind LCSN_FETCH_CUSTOM (the viewer's setParameter takes no float textures; Godot
// rejects default values on uniform arrays).
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
export const ADDON_DIR = path.resolve(here, '../../../integrations/godot/addons/lcsn');
const ADDON_RES = 'res://addons/lcsn/';

// Inlines every `#include "res://addons/lcsn/..."` of `text` (from `name`, for messages),
// recursively; any other include is an error naming the file and line.
export function inlineIncludes(text, name, seen = new Set()) {
  return text.split('\n').map((line, i) => {
    const m = line.match(/^\s*#include\s+"([^"]+)"/);
    if (!m) return line;
    if (!m[1].startsWith(ADDON_RES)) throw new Error(`${name}:${i + 1}: include ${m[1]} is outside ${ADDON_RES}`);
    const target = path.join(ADDON_DIR, m[1].slice(ADDON_RES.length));
    if (!fs.existsSync(target)) throw new Error(`${name}:${i + 1}: include ${m[1]}: ${target} not found`);
    if (seen.has(target)) throw new Error(`${name}:${i + 1}: include cycle through ${target}`);
    return inlineIncludes(fs.readFileSync(target, 'utf8'), target, new Set([...seen, target]));
  }).join('\n');
}

// An addon shader file, includes inlined.
export const shaderFile = (file) => inlineIncludes(fs.readFileSync(file, 'utf8'), file);

// A float32 as a shading-language literal that parses back to the same float32 (9 significant
// digits round-trip every float32).
function floatLiteral(x) {
  const s = Number.isInteger(x) ? x.toFixed(1) : x.toPrecision(9);
  return s.includes('.') || s.includes('e') ? s : s + '.0';
}

// The data hook over NAME.ubo.bin (N little-endian float32 vec4): to be placed before the
// library include, with LCSN_FETCH_CUSTOM 1.
export function constDataHook(uboBin) {
  const bytes = fs.readFileSync(uboBin);
  if (bytes.length === 0 || bytes.length % 16) throw new Error(`${uboBin}: ${bytes.length} bytes is not a positive multiple of 16`);
  const f = new Float32Array(bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.length));
  const n = f.length / 4;
  const vecs = [];
  for (let i = 0; i < n; i++) vecs.push(`vec4(${Array.from(f.subarray(4 * i, 4 * i + 4), floatLiteral).join(', ')})`);
  return [
    '#define LCSN_FETCH_CUSTOM 1',
    `const vec4 lcsn_packed[${n}] = vec4[](\n    ${vecs.join(',\n    ')});`,
    `vec4 lcsn_fetch(int index) { return lcsn_packed[clamp(index, 0, ${n - 1})]; }`,
  ].join('\n');
}

// An addon shader with its data path replaced by the const-array hook: the `#define
// LCSN_DATA_TEXTURE ...` line becomes the hook, everything else stays as shipped.
export function withConstData(file, uboBin) {
  const src = fs.readFileSync(file, 'utf8');
  const re = /^#define LCSN_DATA_TEXTURE .*$/m;
  if (!re.test(src)) throw new Error(`${file}: no '#define LCSN_DATA_TEXTURE' line to replace`);
  return inlineIncludes(src.replace(re, () => constDataHook(uboBin)), file);
}
