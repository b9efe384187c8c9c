// Edits of the asset JSON, the editor's state and what it saves. Pure functions: each returns a new
// asset and leaves its argument untouched. The editor edits the canonical form the server returns
// (every field present, as `to_json` writes it); validation is the server's (the C++ core).

export const clone = (asset) => structuredClone(asset);

// Reads asset[path[0]][path[1]]...
export function getIn(obj, path) {
  return path.reduce((o, k) => (o == null ? undefined : o[k]), obj);
}

// A copy of asset with the value at `path` replaced.
export function setIn(asset, path, value) {
  const out = clone(asset);
  let o = out;
  for (const k of path.slice(0, -1)) {
    if (o[k] == null || typeof o[k] !== 'object') throw new Error(`no field ${path.join('.')}`);
    o = o[k];
  }
  o[path[path.length - 1]] = value;
  return out;
}

// The affine lattice of spot layer `layer` (docs/model.md section 1: g = M p / cell_size, M integer,
// row-major [[m00, m01], [m10, m11]]); the identity when the asset leaves it out (to_json writes it only
// when it is not the identity).
export function latticeOf(asset, layer) {
  const m = asset.layers[layer].lattice;
  return m ? [[m[0][0], m[0][1]], [m[1][0], m[1][1]]] : [[1, 0], [0, 1]];
}

// A copy with entry (r, c) of the layer's lattice set to the integer v; the field is dropped when the
// result is the identity, as the server writes it. Validity (det != 0, |entry| <= 64, no tiling) is the
// server's check.
export function setLatticeEntry(asset, layer, r, c, v) {
  const out = clone(asset);
  const m = latticeOf(asset, layer);
  m[r][c] = v;
  if (m[0][0] === 1 && m[0][1] === 0 && m[1][0] === 0 && m[1][1] === 1) delete out.layers[layer].lattice;
  else out.layers[layer].lattice = m;
  return out;
}

export function spotLayerIndices(asset) {
  return asset.layers.map((l, i) => (l.type === 'spot' ? i : -1)).filter((i) => i >= 0);
}

export const gaussiansPath = (layer, kernel) => ['layers', layer, 'kernels', kernel, 'gaussians'];

export function defaultGaussian() {
  return { amplitude: 1, center: [0, 0], sigma: [0.1, 0.1], rotation: 0 };
}

export function addGaussian(asset, layer, kernel) {
  const path = gaussiansPath(layer, kernel);
  const list = getIn(asset, path);
  // Next to the last one, so that it is visible and does not hide it.
  const last = list[list.length - 1] ?? defaultGaussian();
  const g = { ...defaultGaussian(), sigma: [...last.sigma], center: [last.center[0] + 0.25, last.center[1]] };
  return setIn(asset, path, [...list, g]);
}

export function removeGaussian(asset, layer, kernel, index) {
  const path = gaussiansPath(layer, kernel);
  const list = getIn(asset, path);
  if (list.length <= 1) throw new Error('a kernel needs at least one Gaussian');
  return setIn(asset, path, list.filter((_, i) => i !== index));
}

export function setGaussian(asset, layer, kernel, index, patch) {
  const path = [...gaussiansPath(layer, kernel), index];
  return setIn(asset, path, { ...getIn(asset, path), ...patch });
}

export const snap = (v, step) => (step > 0 ? Math.round(v / step) * step : v);

// Rotation and sigma from an axis handle dragged to (dx, dy) cells from the centre, the handle sitting
// at `sigmas` standard deviations: axis 0 is (cos r, sin r) (docs/asset-format.md: from +x towards +y,
// y down), axis 1 is perpendicular.
export function axisHandleEdit(g, axis, dx, dy, sigmas = 1) {
  const sigma = [...g.sigma];
  sigma[axis] = Math.max(Math.hypot(dx, dy) / sigmas, 1e-4);
  const angle = Math.atan2(dy, dx) - (axis === 1 ? Math.PI / 2 : 0);
  return { sigma, rotation: angle };
}

// The density source a new profile starts from: one soft disc per period.
export function defaultProfile() {
  return {
    type: 'profile', period: [2, 2], base: 0,
    shapes: [{ shape: 'ellipse', center: [0.5, 0.5], size: [0.25, 0.25], rotation: 0, amplitude: 1, softness: 0.5 }],
  };
}

// Kernel-choice mode, with the fields each mode requires (docs/asset-format.md §8): cell mode lays the
// bank out as grid[0] x grid[1] = count; density mode needs 2 kernels and a density source.
export function setKernelSelectMode(asset, layer, mode) {
  const out = clone(asset);
  const l = out.layers[layer];
  const ks = l.kernel_select;
  ks.mode = mode;
  if (mode === 'cell') ks.grid = [l.kernels.length, 1];
  if (mode === 'density') {
    while (l.kernels.length < 2) l.kernels.push(clone(l.kernels[0]));
    if (l.kernels.length > 2) l.kernels = l.kernels.slice(0, 2);
    if (ks.density == null) ks.density = defaultProfile();
  } else {
    ks.density = null;
  }
  return out;
}

export function setDensityType(asset, layer, type) {
  if (type === 'none') return setIn(asset, ['layers', layer, 'density'], null);
  if (type === 'profile') return setIn(asset, ['layers', layer, 'density'], defaultProfile());
  if (type === 'constant') return setIn(asset, ['layers', layer, 'density'], { type: 'constant', value: 0.5 });
  throw new Error(`density type ${type}: the editor offers none, constant and profile`);
}

export function addShape(asset, layer) {
  const d = asset.layers[layer].density;
  const shape = { ...defaultProfile().shapes[0], center: [d.period[0] / 2, d.period[1] / 2] };
  return setIn(asset, ['layers', layer, 'density', 'shapes'], [...d.shapes, shape]);
}

export function removeShape(asset, layer, index) {
  const shapes = asset.layers[layer].density.shapes.filter((_, i) => i !== index);
  return setIn(asset, ['layers', layer, 'density', 'shapes'], shapes);
}

// The saved text: the asset as JSON, 2-space indent, as `lcsn render` reads it.
export function serialise(asset) {
  return JSON.stringify(asset, null, 2) + '\n';
}

// A file name for saving: the asset's name, else the loaded file's.
export function saveName(asset, loadedFile) {
  const base = (asset.name || '').replace(/[^A-Za-z0-9_.-]+/g, '-').replace(/^[-.]+|-+$/g, '');
  if (base) return `${base}.lcsn.json`;
  return loadedFile || 'untitled.lcsn.json';
}
