// The editor panel: layers and their weights, then the current spot layer's distribution, kernel
// choice, density profile and kernel (Gaussians). Rebuilt from the asset whenever the asset changes
// from elsewhere (load, drag, add / remove); edits from its own inputs do not rebuild it, so typing
// keeps the focus.
import * as edit from './asset-edit.js';
import { button, el, numberInput, row, select } from './dom.js';

const TAU = 2 * Math.PI;

// ctx: { asset, sel: {layer, kernel, gaussian}, commit(asset, {structural}), setSelection(patch) }, with
// asset and sel read live (callbacks use ctx.asset, never a copy taken when the panel was built)
export function buildPanel(root, ctx) {
  const { asset, sel } = ctx;
  root.replaceChildren(layersSection(ctx));
  const layer = asset.layers[sel.layer];
  if (layer?.type === 'spot') {
    root.append(distributionSection(ctx, layer), kernelChoiceSection(ctx, layer), densitySection(ctx, layer));
  }
}

function section(title, tip, ...children) {
  return el('fieldset', { class: 'section' }, el('legend', { title: tip }, title), ...children);
}

// Sets one field; `structural` rebuilds the panel (a control that shows or hides others).
const setter = (ctx, path, structural = false) => (v) => ctx.commit(edit.setIn(ctx.asset, path, v), { structural });

function layersSection(ctx) {
  const { asset, sel } = ctx;
  const rows = asset.layers.map((l, i) => {
    const isLrp = l.type === 'lrp';
    const label = `${i}: ${l.name || l.type}${l.role === 'density' ? ' (density)' : ''}`;
    const tip = isLrp
      ? 'LRP strength: the weight of this cosine Local Random Phase layer in the sum (Eq. 4; 0 removes it)'
      : 'Weight of this layer in the sum (Eq. 4; each layer is normalised to unit variance first)';
    const pick = l.type === 'spot'
      ? button('edit', 'Edit this layer\'s distribution, density and kernels below',
        () => ctx.setSelection({ layer: i, kernel: 0, gaussian: 0 }), { class: i === sel.layer ? 'active' : '' })
      : null;
    return el('div', { class: 'layer-row' },
      row(isLrp ? `${label} — LRP strength` : `${label} — weight`, tip,
        numberInput({ value: l.weight, min: 0, max: 2, step: 0.01, name: `layer-${i}-weight`,
          onChange: setter(ctx, ['layers', i, 'weight']) })),
      pick);
  });
  return section('Layers', 'The layers of the texture, summed with these weights', ...rows);
}

function distributionSection(ctx, layer) {
  const L = ctx.sel.layer, d = layer.distribution, base = ['layers', L, 'distribution'];
  const rows = [row('distribution', 'jittered: s x s impulses per cell, moved by the jitter; poisson: a random count per cell',
    select([['jittered', 'jittered grid'], ['poisson', 'Poisson']], d.type, setter(ctx, [...base, 'type'], true), 'distribution'))];
  if (d.type === 'jittered') {
    rows.push(
      row('subdivisions', 's: s x s impulses per cell (1..8)', numberInput({ value: d.subdivisions, min: 1, max: 8, step: 1,
        integer: true, name: 'subdivisions', onChange: setter(ctx, [...base, 'subdivisions']) })),
      row('jitter', '0: impulses at the sub-cell centres (regular); 1: anywhere in their sub-cell',
        numberInput({ value: d.jitter, min: 0, max: 1, step: 0.01, name: 'jitter', onChange: setter(ctx, [...base, 'jitter']) })));
  } else {
    rows.push(row('mean per cell', 'Mean number of impulses per cell (0..256]',
      numberInput({ value: d.mean, min: 0.25, max: 64, step: 0.25, name: 'mean', onChange: setter(ctx, [...base, 'mean']) })));
  }
  const m = edit.latticeOf(ctx.asset, L);
  const entry = (r, c) => numberInput({ value: m[r][c], min: -8, max: 8, step: 1, integer: true, name: `lattice-${r}${c}`,
    onChange: (v) => ctx.commit(edit.setLatticeEntry(ctx.asset, L, r, c, v), { structural: false }) });
  rows.push(
    row('lattice row 1', 'Affine lattice M (layer cell = M p / cell size): [[1, 0], [0, 1]] is the square lattice; other integer rows rotate, shear or stretch the cells (determinant must not be 0)',
      el('span', { class: 'pair' }, entry(0, 0), entry(0, 1))),
    row('lattice row 2', 'Second row of the affine lattice M', el('span', { class: 'pair' }, entry(1, 0), entry(1, 1))));
  return section('Distribution', 'Where the spots are (impulse distribution)', ...rows);
}

function kernelChoiceSection(ctx, layer) {
  const L = ctx.sel.layer, ks = layer.kernel_select;
  const mode = row('mode', 'cell: kernel by lattice cell (a bank grid); random: a random kernel per impulse; density: kernel 0 where a density field is high, kernel 1 elsewhere',
    select([['cell', 'by cell (grid)'], ['random', 'random'], ['density', 'by density field']], ks.mode,
      (m) => ctx.commit(edit.setKernelSelectMode(ctx.asset, L, m), { structural: true }), 'kernel-mode'));
  const kernels = layer.kernels.map((_, k) => button(`kernel ${k}`, 'Edit this kernel', () => ctx.setSelection({ kernel: k, gaussian: 0 }),
    { class: k === ctx.sel.kernel ? 'active' : '' }));
  const addKernel = button('+ kernel', 'Add a copy of the current kernel to the bank', () => {
    const a = edit.clone(ctx.asset);
    a.layers[L].kernels.push(edit.clone(a.layers[L].kernels[ctx.sel.kernel]));
    if (a.layers[L].kernel_select.mode === 'cell') a.layers[L].kernel_select.grid = [a.layers[L].kernels.length, 1];
    ctx.commit(a, { structural: true });
  });
  return section('Kernel choice', 'Which kernel of the bank each impulse uses', mode, el('div', { class: 'buttons' }, ...kernels, addKernel));
}

function densitySection(ctx, layer) {
  const L = ctx.sel.layer, d = layer.density, base = ['layers', L, 'density'];
  const type = d == null ? 'none' : d.type;
  const rows = [row('source', 'none: keep every impulse; constant: keep a fraction; profile: a periodic pattern of shapes (Fig. 3)',
    select([['none', 'none'], ['constant', 'constant'], ['profile', 'profile (shapes)'],
      ...(type === 'image' || type === 'layer' ? [[type, `${type} (not editable here)`]] : [])], type,
    (t) => ctx.commit(edit.setDensityType(ctx.asset, L, t), { structural: true }), 'density-type'))];
  if (type === 'constant') {
    rows.push(row('value', 'Probability of keeping an impulse', numberInput({ value: d.value, min: 0, max: 1, step: 0.01,
      name: 'density-value', onChange: setter(ctx, [...base, 'value']) })));
  }
  if (type === 'profile') {
    rows.push(
      row('period x', 'Period of the profile along x, in cells (1..4096)', numberInput({ value: d.period[0], min: 1, max: 16,
        step: 1, integer: true, name: 'period-x', onChange: setter(ctx, [...base, 'period', 0]) })),
      row('period y', 'Period of the profile along y, in cells (1..4096)', numberInput({ value: d.period[1], min: 1, max: 16,
        step: 1, integer: true, name: 'period-y', onChange: setter(ctx, [...base, 'period', 1]) })),
      row('base', 'Density outside every shape', numberInput({ value: d.base, min: 0, max: 1, step: 0.01, name: 'density-base',
        onChange: setter(ctx, [...base, 'base']) })));
    d.shapes.forEach((s, i) => rows.push(shapeBlock(ctx, L, s, i)));
    rows.push(button('+ shape', 'Add a soft disc at the centre of the period', () => ctx.commit(edit.addShape(ctx.asset, L), { structural: true })));
  }
  return section('Density profile', 'Keep probability of the impulses (Eq. 5): the pattern that makes the texture regular', ...rows);
}

function shapeBlock(ctx, L, s, i) {
  const p = ['layers', L, 'density', 'shapes', i];
  const n = (label, tip, path, opts) => row(label, tip, numberInput({ ...opts, value: edit.getIn(s, path),
    name: `shape-${i}-${path.join('-')}`, onChange: setter(ctx, [...p, ...path]) }));
  return el('div', { class: 'shape' },
    el('div', { class: 'shape-head' }, `shape ${i + 1}`,
      select([['ellipse', 'ellipse'], ['box', 'box'], ['stripe', 'stripe']], s.shape, setter(ctx, [...p, 'shape']), `shape-${i}-kind`),
      button('remove', 'Remove this shape', () => ctx.commit(edit.removeShape(ctx.asset, L, i), { structural: true }))),
    n('center x', 'Cells, in [0, period x]', ['center', 0], { min: 0, max: 4, step: 0.01 }),
    n('center y', 'Cells, in [0, period y]', ['center', 1], { min: 0, max: 4, step: 0.01 }),
    n('size x', 'Ellipse radius / box half extent / stripe half width, cells', ['size', 0], { min: 0.01, max: 2, step: 0.01 }),
    n('size y', 'Ellipse radius / box half extent, cells', ['size', 1], { min: 0.01, max: 2, step: 0.01 }),
    n('rotation', 'Radians', ['rotation'], { min: -Math.PI, max: Math.PI, step: 0.01 }),
    n('amplitude', 'Density added inside the shape (-1..1)', ['amplitude'], { min: -1, max: 1, step: 0.01 }),
    n('softness', '0: hard edge; 1: smooth from the centre', ['softness'], { min: 0, max: 1, step: 0.01 }));
}

// The fields of the selected Gaussian (the kernel editor drags the same values).
export function buildGaussianFields(root, ctx) {
  const { asset, sel } = ctx;
  const gs = edit.getIn(asset, edit.gaussiansPath(sel.layer, sel.kernel));
  if (!gs) {
    root.replaceChildren();
    return;
  }
  const i = Math.min(sel.gaussian, gs.length - 1), g = gs[i];
  const p = [...edit.gaussiansPath(sel.layer, sel.kernel), i];
  const n = (label, tip, path, opts) => row(label, tip, numberInput({ ...opts, value: Number(edit.getIn(g, path).toFixed(6)),
    name: `gaussian-${path.join('-')}`, onChange: setter(ctx, [...p, ...path]) }));
  const list = gs.map((_, k) => button(String(k + 1), `Select Gaussian ${k + 1}`, () => ctx.setSelection({ gaussian: k }),
    { class: k === i ? 'active' : '' }));
  root.replaceChildren(
    el('div', { class: 'buttons' }, 'Gaussian ', ...list,
      button('+', 'Add a Gaussian to this kernel', () => {
        ctx.commit(edit.addGaussian(ctx.asset, sel.layer, sel.kernel), { structural: true });
        ctx.setSelection({ gaussian: gs.length });
      }, { name: 'add-gaussian' }),
      button('−', 'Remove the selected Gaussian (a kernel keeps at least one)', () => {
        if (gs.length > 1) ctx.commit(edit.removeGaussian(ctx.asset, sel.layer, sel.kernel, i), { structural: true });
      }, { name: 'remove-gaussian', disabled: gs.length <= 1 })),
    n('amplitude', 'Peak value; negative for a dark spot', ['amplitude'], { min: -2, max: 2, step: 0.01 }),
    n('center x', 'Offset from the impulse, cells', ['center', 0], { min: -2, max: 2, step: 1 / 64 }),
    n('center y', 'Offset from the impulse, cells (y down)', ['center', 1], { min: -2, max: 2, step: 1 / 64 }),
    n('sigma 1', 'Standard deviation along the first axis, cells', ['sigma', 0], { min: 0.005, max: 1, step: 0.005 }),
    n('sigma 2', 'Standard deviation along the second axis, cells', ['sigma', 1], { min: 0.005, max: 1, step: 0.005 }),
    n('rotation', 'Angle of the first axis from +x towards +y, radians', ['rotation'], { min: -TAU / 2, max: TAU / 2, step: 0.01 }));
}
