// The texels of POST /api/pack: base64 of little-endian float32 values.
export function decodeFloat32(b64) {
  const binary = atob(b64);
  if (binary.length % 4 !== 0) throw new Error(`texels: ${binary.length} bytes is not a whole number of float32`);
  const view = new DataView(new ArrayBuffer(binary.length));
  for (let i = 0; i < binary.length; ++i) view.setUint8(i, binary.charCodeAt(i));
  const out = new Float32Array(binary.length / 4);
  // DataView with littleEndian = true: correct on any host byte order.
  for (let i = 0; i < out.length; ++i) out[i] = view.getFloat32(4 * i, true);
  return out;
}
