import { describe, expect, it } from 'vitest';
import * as edit from '../src/asset-edit.js';

// A canonical-looking asset (the server returns every field; these tests need only a few).
const asset = () => ({
  format: 'lcsn', version: 1, name: 'test asset',
  layers: [
    { type: 'spot', weight: 1, distribution: { type: 'jittered', subdivisions: 1, jitter: 1, mean: 8 },
      kernel_select: { mode: 'cell', grid: [1, 1], density: null }, density: null,
      kernels: [{ gaussians: [{ amplitude: 1, center: [0, 0], sigma: [0.1, 0.2], rotation: 0 }] }] },
    { type: 'lrp', weight: 0.5, strata: [] },
  ],
});

describe('asset edits', () => {
  it('setIn copies and leaves the original untouched', () => {
    const a = asset();
    const b = edit.setIn(a, ['layers', 0, 'distribution', 'jitter'], 0.25);
    expect(b.layers[0].distribution.jitter).toBe(0.25);
    expect(a.layers[0].distribution.jitter).toBe(1);
    expect(() => edit.setIn(a, ['layers', 5, 'weight'], 1)).toThrow(/no field layers.5.weight/);
  });

  it('edits the affine lattice: identity when absent, dropped again when set back to the identity', () => {
    const a = asset();
    expect(edit.latticeOf(a, 0)).toEqual([[1, 0], [0, 1]]);
    const b = edit.setLatticeEntry(a, 0, 0, 1, -2);
    expect(b.layers[0].lattice).toEqual([[1, -2], [0, 1]]);
    expect(a.layers[0].lattice).toBeUndefined();
    const c = edit.setLatticeEntry(edit.setLatticeEntry(b, 0, 1, 0, 3), 0, 1, 1, 4);
    expect(edit.latticeOf(c, 0)).toEqual([[1, -2], [3, 4]]);
    const d = edit.setLatticeEntry(edit.setLatticeEntry(edit.setLatticeEntry(c, 0, 0, 1, 0), 0, 1, 0, 0), 0, 1, 1, 1);
    expect(d.layers[0].lattice).toBeUndefined();
  });

  it('adds, edits and removes Gaussians; a kernel keeps at least one', () => {
    let a = edit.addGaussian(asset(), 0, 0);
    expect(a.layers[0].kernels[0].gaussians).toHaveLength(2);
    expect(a.layers[0].kernels[0].gaussians[1].center).toEqual([0.25, 0]);
    expect(a.layers[0].kernels[0].gaussians[1].sigma).toEqual([0.1, 0.2]);
    a = edit.setGaussian(a, 0, 0, 1, { amplitude: -0.5 });
    expect(a.layers[0].kernels[0].gaussians[1]).toMatchObject({ amplitude: -0.5, center: [0.25, 0] });
    a = edit.removeGaussian(a, 0, 0, 0);
    expect(a.layers[0].kernels[0].gaussians).toEqual([{ amplitude: -0.5, center: [0.25, 0], sigma: [0.1, 0.2], rotation: 0 }]);
    expect(() => edit.removeGaussian(a, 0, 0, 0)).toThrow(/at least one/);
  });

  it('axis handles set sigma and rotation (y down; axis 1 perpendicular)', () => {
    const g = { sigma: [0.1, 0.2], rotation: 0 };
    const e0 = edit.axisHandleEdit(g, 0, 0, 0.6, 2);  // straight down: +90 degrees
    expect(e0.sigma[0]).toBeCloseTo(0.3);
    expect(e0.sigma[1]).toBe(0.2);
    expect(e0.rotation).toBeCloseTo(Math.PI / 2);
    const e1 = edit.axisHandleEdit(g, 1, -0.4, 0, 1);  // axis 1 pointing to -x: rotation 90 degrees
    expect(e1.sigma).toEqual([0.1, 0.4]);
    expect(e1.rotation).toBeCloseTo(Math.PI / 2);
  });

  it('snaps to a step, or not at all', () => {
    expect(edit.snap(0.2501, 1 / 64)).toBe(0.25);
    expect(edit.snap(0.2501, 0)).toBe(0.2501);
  });

  it('kernel-choice modes get the fields their rules need', () => {
    const d = edit.setKernelSelectMode(asset(), 0, 'density');
    expect(d.layers[0].kernels).toHaveLength(2);
    expect(d.layers[0].kernel_select.density.type).toBe('profile');
    const r = edit.setKernelSelectMode(d, 0, 'random');
    expect(r.layers[0].kernel_select.density).toBeNull();
    const c = edit.setKernelSelectMode(r, 0, 'cell');
    expect(c.layers[0].kernel_select.grid).toEqual([2, 1]);
  });

  it('density sources and shapes', () => {
    let a = edit.setDensityType(asset(), 0, 'profile');
    expect(a.layers[0].density.period).toEqual([2, 2]);
    a = edit.addShape(a, 0);
    expect(a.layers[0].density.shapes).toHaveLength(2);
    expect(a.layers[0].density.shapes[1].center).toEqual([1, 1]);
    a = edit.removeShape(a, 0, 0);
    expect(a.layers[0].density.shapes).toHaveLength(1);
    expect(edit.setDensityType(a, 0, 'none').layers[0].density).toBeNull();
    expect(() => edit.setDensityType(a, 0, 'image')).toThrow(/none, constant and profile/);
  });

  it('lists the spot layers', () => {
    expect(edit.spotLayerIndices(asset())).toEqual([0]);
  });
});

describe('saving', () => {
  it('serialises to JSON that reads back to the same asset, doubles exactly', () => {
    const a = edit.setGaussian(asset(), 0, 0, 0, { center: [0.1 + 0.2, 1 / 3], rotation: -1e-300 });
    const text = edit.serialise(a);
    expect(text.endsWith('\n')).toBe(true);
    const back = JSON.parse(text);
    expect(back).toEqual(a);
    expect(back.layers[0].kernels[0].gaussians[0].center[0]).toBe(0.30000000000000004);
    expect(edit.serialise(back)).toBe(text);
  });

  it('writes -0 as 0 (JSON.stringify); the value renders the same', () => {
    const a = edit.setGaussian(asset(), 0, 0, 0, { rotation: -0 });
    expect(JSON.parse(edit.serialise(a)).layers[0].kernels[0].gaussians[0].rotation).toBe(0);
  });

  it('names the file after the asset', () => {
    expect(edit.saveName(asset(), 'x.lcsn.json')).toBe('test-asset.lcsn.json');
    expect(edit.saveName({ name: '' }, 'loaded.lcsn.json')).toBe('loaded.lcsn.json');
    expect(edit.saveName({ name: '../..' }, '')).toBe('untitled.lcsn.json');
  });
});
