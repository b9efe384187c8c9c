// Budget logic of the progressive renderer (pure: no WebGL, unit-tested in test/progressive.test.js).
// On a software rasteriser one full-resolution draw of the shader takes tens of seconds, so a view is
// drawn as a coarse image sized to a time target, then refined tile by tile, a few tiles per animation
// frame, with each tile's size and each frame's tile count chosen from the measured cost per pixel.

export const BUDGET = {
  frameMs: 33,          // refinement work per animation frame (about two 60 Hz frames)
  previewMs: 50,        // one coarse image (and one drag step)
  presentMs: 250,       // refinement shows its progress this often (each showing costs a frame)
  minPreviewWidth: 32,  // coarse images are never narrower (unless the view is)
  minTile: 32,          // tile sides, pixels: SwiftShader draws 16 x 16 scissored tiles at 3 to 5
  maxTile: 256,         //   times the cost per pixel of 32 x 32 and larger ones (measured on fig6)
};

// Milliseconds per pixel, a running average of measured draws (recent draws weigh more: the cost
// changes with the asset and the view).
export class CostModel {
  constructor() {
    this.msPerPixel = null;  // unknown until the first draw is measured
  }

  observe(ms, pixels) {
    if (!(pixels > 0) || !(ms >= 0)) return;
    const c = ms / pixels;
    this.msPerPixel = this.msPerPixel === null ? c : 0.7 * this.msPerPixel + 0.3 * c;
  }

  predict(pixels) {
    return this.msPerPixel === null ? 0 : this.msPerPixel * pixels;
  }
}

// The coarse image's size: the largest width (same aspect) predicted to draw within targetMs, clamped
// to [minWidth, width]. Unknown cost: the minimum, so the first image is cheap whatever the shader.
export function previewSize(msPerPixel, width, height, { targetMs = BUDGET.previewMs, minWidth = BUDGET.minPreviewWidth } = {}) {
  const lo = Math.min(width, minWidth);
  let w = lo;
  if (msPerPixel !== null && msPerPixel > 0) {
    w = Math.floor(Math.sqrt((targetMs / msPerPixel) * (width / height)));
  } else if (msPerPixel === 0) {
    w = width;
  }
  w = Math.max(lo, Math.min(width, w));
  const h = Math.max(1, Math.min(height, Math.round((w * height) / width)));
  return { width: w, height: h };
}

// A drag step's preview size: the previous step's (`current`, same view size) while its predicted
// cost stays within `band` of targetMs, else previewSize's. The preview is drawn into a canvas of its
// own size, and resizing a canvas costs about as much as the preview itself on SwiftShader (30 to
// 60 ms), so the size does not follow every small change of the measured cost.
export function dragPreviewSize(msPerPixel, width, height, current, { targetMs = BUDGET.previewMs, minWidth = BUDGET.minPreviewWidth, band = [0.75, 1.25] } = {}) {
  const fresh = previewSize(msPerPixel, width, height, { targetMs, minWidth });
  if (!current || current.viewWidth !== width || current.viewHeight !== height || msPerPixel === null) return fresh;
  const ms = msPerPixel * current.width * current.height;
  return ms >= band[0] * targetMs && ms <= band[1] * targetMs ? { width: current.width, height: current.height } : fresh;
}

// Tile side (a multiple of 8) whose predicted cost fits one frame's budget.
export function tileSide(msPerPixel, { frameMs = BUDGET.frameMs, minTile = BUDGET.minTile, maxTile = BUDGET.maxTile } = {}) {
  if (msPerPixel === null || !(msPerPixel > 0)) return minTile;
  const side = Math.floor(Math.sqrt(frameMs / msPerPixel) / 8) * 8;
  return Math.max(minTile, Math.min(maxTile, side));
}

// The tiles of a width x height image, row by row from the top (the order the user reads), each
// { x, y, w, h } with y counted from the top; edge tiles are cut to the image.
export function tileGrid(width, height, side) {
  const tiles = [];
  for (let y = 0; y < height; y += side) {
    for (let x = 0; x < width; x += side) {
      tiles.push({ x, y, w: Math.min(side, width - x), h: Math.min(side, height - y) });
    }
  }
  return tiles;
}

// Draws tiles off the front of `queue` for one animation frame: always at least one (so refinement
// always progresses), then more while the time spent plus the next tile's predicted cost stays within
// budgetMs. draw(tile) draws one tile and returns its measured milliseconds, which feed the cost
// model. Returns { drawn, spentMs }.
export function runFrame(queue, { budgetMs = BUDGET.frameMs, cost, draw }) {
  let drawn = 0, spentMs = 0;
  while (queue.length) {
    const tile = queue[0];
    const pixels = tile.w * tile.h;
    if (drawn > 0 && spentMs + cost.predict(pixels) > budgetMs) break;
    const ms = draw(tile);
    cost.observe(ms, pixels);
    queue.shift();
    spentMs += ms;
    drawn += 1;
  }
  return { drawn, spentMs };
}

// How many mip levels of a w x h texture keep square texels over the same region: level k while
// both sides halve exactly (GL's level sizes are floor(side / 2^k)). 1024 x 512: 10 (down to 2 x 1).
export function squareMipLevels(w, h) {
  let levels = 1;
  while (w % 2 === 0 && h % 2 === 0 && h > 1) {
    w /= 2;
    h /= 2;
    levels += 1;
  }
  return levels;
}
