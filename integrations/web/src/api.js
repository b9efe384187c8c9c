// The `lcsn serve` API (tools/lcsn/cmd_serve.cpp): examples, and validation + packing by the C++ core.
import { decodeFloat32 } from './base64.js';

export async function listExamples() {
  const res = await fetch('api/examples');
  if (!res.ok) throw new Error(`GET api/examples: HTTP ${res.status}`);
  return (await res.json()).examples;
}

export async function fetchExample(file) {
  const res = await fetch(`api/examples/${encodeURIComponent(file)}`);
  if (!res.ok) throw new Error((await res.json().catch(() => ({}))).error || `HTTP ${res.status}`);
  return res.text();
}

// A rejected asset: `message` is the core's AssetError text ("<file>: <field>: <value> <expectation>").
export class AssetRejected extends Error {
  constructor(body) {
    super(body.error);
    this.path = body.path || '';
  }
}

// POST the asset's JSON text; resolves to { texels: Float32Array, rows, vec4Count, asset, info }.
export async function packAsset(text, file) {
  const query = file ? `?file=${encodeURIComponent(file)}` : '';
  const res = await fetch(`api/pack${query}`, { method: 'POST', body: text, headers: { 'Content-Type': 'application/json' } });
  const body = await res.json().catch(() => ({ error: `HTTP ${res.status} (no JSON body)` }));
  if (res.status === 422 || res.status === 400 || res.status === 413) throw new AssetRejected(body);
  if (!res.ok) throw new Error(body.error || `HTTP ${res.status}`);
  const texels = decodeFloat32(body.texels);
  if (texels.length !== 256 * 4 * body.rows) throw new Error(`api/pack: ${texels.length} floats for ${body.rows} rows`);
  return { texels, rows: body.rows, vec4Count: body.vec4_count, asset: body.asset, info: body.info };
}
