// A minimal PNG decoder (non-interlaced, 8 / 16 bit, grey / grey+alpha / RGB / RGBA): enough for
// Chromium's screenshots and `lcsn render --bits 16` output, without a dependency.
import fs from 'node:fs';
import zlib from 'node:zlib';

// Returns { width, height, channels, depth, data } with data[(y * width + x) * channels + c] as
// integers (0..255 or 0..65535).
export function decodePng(bufOrPath) {
  const buf = typeof bufOrPath === 'string' ? fs.readFileSync(bufOrPath) : bufOrPath;
  if (buf.readUInt32BE(0) !== 0x89504e47) throw new Error('not a PNG');
  let off = 8, width, height, depth, type, idat = [];
  while (off < buf.length) {
    const len = buf.readUInt32BE(off), kind = buf.toString('ascii', off + 4, off + 8);
    const body = buf.subarray(off + 8, off + 8 + len);
    if (kind === 'IHDR') {
      width = body.readUInt32BE(0); height = body.readUInt32BE(4); depth = body[8]; type = body[9];
      if (body[12] !== 0) throw new Error('interlaced PNG not supported');
    } else if (kind === 'IDAT') idat.push(body);
    off += 12 + len;
  }
  const channels = { 0: 1, 4: 2, 2: 3, 6: 4 }[type];
  if (!channels || (depth !== 8 && depth !== 16)) throw new Error(`PNG type ${type} depth ${depth} not supported`);
  const raw = zlib.inflateSync(Buffer.concat(idat));
  const bpp = channels * depth / 8, stride = width * bpp;
  const out = Buffer.alloc(height * stride);
  for (let y = 0; y < height; y++) {           // undo the per-row filters
    const f = raw[y * (stride + 1)], src = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
    const row = out.subarray(y * stride, (y + 1) * stride), up = y ? out.subarray((y - 1) * stride, y * stride) : null;
    for (let i = 0; i < stride; i++) {
      const a = i >= bpp ? row[i - bpp] : 0, b = up ? up[i] : 0, c = up && i >= bpp ? up[i - bpp] : 0;
      let p = a;
      if (f === 0) p = 0;
      else if (f === 2) p = b;
      else if (f === 3) p = (a + b) >> 1;
      else if (f === 4) {
        const pa = Math.abs(b - c), pb = Math.abs(a - c), pc = Math.abs(a + b - 2 * c);
        p = pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
      }
      row[i] = (src[i] + p) & 255;
    }
  }
  const data = depth === 8 ? Uint8Array.from(out) : Uint16Array.from({ length: out.length / 2 }, (_, i) => out.readUInt16BE(2 * i));
  return { width, height, channels, depth, data };
}
