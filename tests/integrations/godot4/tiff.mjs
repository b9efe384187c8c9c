// A minimal reader for the float32 TIFFs `lcsn render --bits 32` writes (OpenImageIO: strips,
// deflate, floating-point predictor): the CPU reference, unclamped, without a dependency.
import fs from 'node:fs';
import zlib from 'node:zlib';

// Returns { width, height, channels, data: Float32Array } (row-major, channels interleaved).
export function readFloatTiff(file) {
  const b = fs.readFileSync(file);
  if (b.toString('ascii', 0, 2) !== 'II' || b.readUInt16LE(2) !== 42) throw new Error(`${file}: not a little-endian TIFF`);
  const ifd = b.readUInt32LE(4), tags = {};
  for (let i = 0, n = b.readUInt16LE(ifd); i < n; i++) {
    const e = ifd + 2 + 12 * i, tag = b.readUInt16LE(e), type = b.readUInt16LE(e + 2), count = b.readUInt32LE(e + 4);
    const size = { 3: 2, 4: 4 }[type];
    if (!size) continue;
    const at = count * size <= 4 ? e + 8 : b.readUInt32LE(e + 8);
    tags[tag] = Array.from({ length: count }, (_, k) => (size === 2 ? b.readUInt16LE(at + 2 * k) : b.readUInt32LE(at + 4 * k)));
  }
  const width = tags[256][0], height = tags[257][0], channels = tags[277]?.[0] ?? 1;
  const compression = tags[259]?.[0] ?? 1, predictor = tags[317]?.[0] ?? 1, rowsPerStrip = tags[278]?.[0] ?? height;
  if (tags[258].some((x) => x !== 32) || (tags[339] ?? [3]).some((x) => x !== 3)) throw new Error(`${file}: not float32 samples`);
  if (![1, 8].includes(compression) || ![1, 3].includes(predictor)) throw new Error(`${file}: compression ${compression} / predictor ${predictor} not supported`);
  const rowBytes = width * channels * 4, out = new Float32Array(width * height * channels);
  const view = new DataView(out.buffer);
  tags[273].forEach((offset, s) => {
    let strip = b.subarray(offset, offset + tags[279][s]);
    if (compression === 8) strip = zlib.inflateSync(strip);
    for (let r = 0; r < rowsPerStrip && s * rowsPerStrip + r < height; r++) {
      const row = Uint8Array.from(strip.subarray(r * rowBytes, (r + 1) * rowBytes)), y = s * rowsPerStrip + r;
      if (predictor === 3) {
        // floating-point predictor: bytes differenced along the row, then split into byte planes
        // (most significant first)
        for (let i = channels; i < rowBytes; i++) row[i] = (row[i] + row[i - channels]) & 255;
        const n = width * channels;
        for (let i = 0; i < n; i++)
          for (let k = 0; k < 4; k++) view.setUint8((y * n + i) * 4 + (3 - k), row[k * n + i]);
      } else {
        for (let i = 0; i < rowBytes; i++) view.setUint8(y * rowBytes + i, row[i]);
      }
    }
  });
  return { width, height, channels, data: out };
}
