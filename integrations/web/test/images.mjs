// Image helpers of the browser test: PNG decoding and 8-bit comparisons.
import { PNG } from 'pngjs';

// The first channel of a PNG (grey PNGs decode to RGBA with R = G = B), as a Uint8Array.
export function decodeGrey(buffer) {
  const png = PNG.sync.read(buffer);
  const out = new Uint8Array(png.width * png.height);
  for (let i = 0; i < out.length; ++i) out[i] = png.data[4 * i];
  return { width: png.width, height: png.height, data: out };
}

// Differences of b against a, with b sampled at (x - dx, y - dy) of a (dx = dy = 0: same pixels),
// over the pixels both cover.
export function compare(a, b, dx = 0, dy = 0) {
  if (a.width !== b.width || a.height !== b.height) throw new Error(`size ${a.width}x${a.height} vs ${b.width}x${b.height}`);
  let max = 0, sum = 0, n = 0, differing = 0;
  for (let y = Math.max(0, dy); y < Math.min(a.height, a.height + dy); ++y) {
    for (let x = Math.max(0, dx); x < Math.min(a.width, a.width + dx); ++x) {
      const d = Math.abs(b.data[y * b.width + x] - a.data[(y - dy) * a.width + (x - dx)]);
      max = Math.max(max, d);
      sum += d;
      if (d > 0) differing += 1;
      n += 1;
    }
  }
  return { max, mean: sum / n, pixels: n, differing };
}

// Mean and standard deviation of the pixels where pick(x, y) is true.
export function stats(img, pick) {
  let s = 0, s2 = 0, n = 0;
  for (let y = 0; y < img.height; ++y)
    for (let x = 0; x < img.width; ++x)
      if (pick(x, y)) {
        const v = img.data[y * img.width + x];
        s += v; s2 += v * v; n += 1;
      }
  const mean = s / n;
  return { mean, std: Math.sqrt(Math.max(0, s2 / n - mean * mean)), pixels: n };
}
