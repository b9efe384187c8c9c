import { describe, expect, it } from 'vitest';
import { BUDGET, CostModel, dragPreviewSize, previewSize, runFrame, squareMipLevels, tileGrid, tileSide } from '../src/progressive.js';

describe('dragPreviewSize', () => {
  const opts = { targetMs: 50, minWidth: 32 };
  const current = { width: 46, height: 46, viewWidth: 1200, viewHeight: 1200 };
  it('keeps the previous step\'s size while its predicted cost is within 25% of the target', () => {
    // 46 x 46 at 0.02 ms per pixel: 42 ms (fresh size 50 x 50); at 0.028: 59 ms.
    expect(dragPreviewSize(0.02, 1200, 1200, current, opts)).toEqual({ width: 46, height: 46 });
    expect(dragPreviewSize(0.028, 1200, 1200, current, opts)).toEqual({ width: 46, height: 46 });
  });
  it('takes previewSize outside the band, for another view size, or with no previous step', () => {
    expect(dragPreviewSize(0.01, 1200, 1200, current, opts)).toEqual(previewSize(0.01, 1200, 1200, opts));  // 21 ms
    expect(dragPreviewSize(0.04, 1200, 1200, current, opts)).toEqual(previewSize(0.04, 1200, 1200, opts));  // 85 ms
    expect(dragPreviewSize(0.02, 600, 600, current, opts)).toEqual(previewSize(0.02, 600, 600, opts));
    expect(dragPreviewSize(0.02, 1200, 1200, null, opts)).toEqual({ width: 50, height: 50 });
    expect(dragPreviewSize(null, 1200, 1200, current, opts)).toEqual({ width: 32, height: 32 });
  });
});

describe('previewSize', () => {
  it('targets the time budget at the view aspect', () => {
    // 0.02 ms per pixel, 50 ms: 2500 pixels, square view: 50 x 50.
    expect(previewSize(0.02, 1200, 1200, { targetMs: 50, minWidth: 32 })).toEqual({ width: 50, height: 50 });
    const wide = previewSize(0.02, 1200, 600, { targetMs: 50, minWidth: 32 });
    expect(wide.width / wide.height).toBeCloseTo(2, 1);
    expect(wide.width * wide.height * 0.02).toBeLessThanOrEqual(50);
  });

  it('clamps to the minimum width and to the full size', () => {
    expect(previewSize(10, 1200, 1200, { targetMs: 50, minWidth: 32 }).width).toBe(32);
    expect(previewSize(1e-9, 1200, 800, { targetMs: 50, minWidth: 32 })).toEqual({ width: 1200, height: 800 });
    expect(previewSize(10, 20, 10, { targetMs: 50, minWidth: 32 })).toEqual({ width: 20, height: 10 });
  });

  it('starts at the minimum while the cost is unknown', () => {
    expect(previewSize(null, 1200, 1200).width).toBe(BUDGET.minPreviewWidth);
  });

  it('gets smaller as the shader gets dearer', () => {
    const widths = [0.001, 0.01, 0.1].map((c) => previewSize(c, 4096, 4096, { targetMs: 50, minWidth: 1 }).width);
    expect(widths[0]).toBeGreaterThan(widths[1]);
    expect(widths[1]).toBeGreaterThan(widths[2]);
  });
});

describe('tileSide', () => {
  it('fits the frame budget, in multiples of 8, within the clamps', () => {
    const side = tileSide(0.001, { frameMs: 33, minTile: 32, maxTile: 256 });  // sqrt(33000) = 181
    expect(side).toBe(176);
    expect(side * side * 0.001).toBeLessThanOrEqual(33);
    expect(tileSide(1, { frameMs: 33, minTile: 32, maxTile: 256 })).toBe(32);
    expect(tileSide(1e-9, { frameMs: 33, minTile: 32, maxTile: 256 })).toBe(256);
    expect(tileSide(null)).toBe(BUDGET.minTile);
  });
});

describe('tileGrid', () => {
  it('covers every pixel exactly once, top rows first', () => {
    const tiles = tileGrid(100, 70, 32);
    const hits = new Uint8Array(100 * 70);
    for (const t of tiles) for (let y = t.y; y < t.y + t.h; ++y) for (let x = t.x; x < t.x + t.w; ++x) hits[y * 100 + x] += 1;
    expect(hits.every((h) => h === 1)).toBe(true);
    expect(tiles.length).toBe(4 * 3);
    expect(tiles.map((t) => t.y)).toEqual([...tiles.map((t) => t.y)].sort((a, b) => a - b));
  });
});

describe('runFrame', () => {
  const tiles = (n, side = 32) => Array.from({ length: n }, (_, i) => ({ x: i * side, y: 0, w: side, h: side }));

  it('stops before the tile that would exceed the budget', () => {
    const cost = new CostModel();
    cost.observe(10, 1024);  // 10 ms per 32 x 32 tile
    const queue = tiles(10);
    const drawn = [];
    const r = runFrame(queue, { budgetMs: 33, cost, draw: (t) => { drawn.push(t); return 10; } });
    expect(r.drawn).toBe(3);          // 30 ms; a fourth would be 40 > 33
    expect(r.spentMs).toBe(30);
    expect(queue.length).toBe(7);
    expect(drawn[0].x).toBe(0);
  });

  it('always draws one tile, even over budget, so refinement progresses', () => {
    const cost = new CostModel();
    cost.observe(100, 1024);
    const queue = tiles(3);
    expect(runFrame(queue, { budgetMs: 33, cost, draw: () => 100 }).drawn).toBe(1);
    expect(queue.length).toBe(2);
  });

  it('learns from the tiles it draws: a dearer tile than predicted ends the frame', () => {
    const cost = new CostModel();
    cost.observe(1, 1024);           // predicted 1 ms per tile, but each takes 30
    const queue = tiles(10);
    const r = runFrame(queue, { budgetMs: 33, cost, draw: () => 30 });
    expect(r.drawn).toBe(1);
    expect(cost.predict(1024)).toBeGreaterThan(1);
  });
});

describe('CostModel', () => {
  it('averages recent draws, ignores empty ones', () => {
    const c = new CostModel();
    expect(c.predict(100)).toBe(0);
    c.observe(10, 100);
    expect(c.msPerPixel).toBeCloseTo(0.1);
    c.observe(5, 0);
    expect(c.msPerPixel).toBeCloseTo(0.1);
    c.observe(20, 100);
    expect(c.msPerPixel).toBeCloseTo(0.7 * 0.1 + 0.3 * 0.2);
  });
});

describe('squareMipLevels', () => {
  it('counts the levels down to a side of 1 for powers of two', () => {
    expect(squareMipLevels(1024, 512)).toBe(10);  // 1024 x 512 ... 2 x 1
    expect(squareMipLevels(128, 64)).toBe(7);
    expect(squareMipLevels(8, 8)).toBe(4);
    expect(squareMipLevels(1, 1)).toBe(1);
  });
  it('stops where a side no longer halves exactly (the level would cover another region)', () => {
    expect(squareMipLevels(800, 400)).toBe(5);    // 50 x 25 is the last
    expect(squareMipLevels(24, 12)).toBe(3);      // 6 x 3
    expect(squareMipLevels(7, 3)).toBe(1);
  });
});
