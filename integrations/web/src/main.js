// The editor: the asset JSON is the state (what Save writes). Every edit POSTs the asset to
// `lcsn serve` (validation and packing by the C++ core, latest-wins), and the packed texels go to the
// shader's data texture. The main view draws progressively (src/views.js); while a handle or slider
// is being dragged it draws only its coarse image, sized so that one drag step takes ~50 ms.
import './style.css';
import * as edit from './asset-edit.js';
import { AssetRejected, fetchExample, listExamples, packAsset } from './api.js';
import { KernelEditor } from './kernel-editor.js';
import { createLatestWins } from './latest.js';
import { buildGaussianFields, buildPanel } from './panel.js';
import { MainView } from './views.js';

const $ = (id) => document.getElementById(id);

const state = {
  asset: null,          // the edited asset (canonical JSON object)
  validText: null,      // the text of the last asset the core accepted: what Save writes
  file: '',             // the loaded file's name (names the asset in error messages)
  sel: { layer: 0, kernel: 0, gaussian: 0 },
  dragging: false,
  loads: 0,             // loads finished, accepted or not (tests wait on it)
};

const mainView = new MainView($('view'));
const kernelEditor = new KernelEditor($('kernel'), {
  onSelect: (i) => setSelection({ gaussian: i }),
  onEdit: (i, patch, dragging) => {
    if (patch) commit(edit.setGaussian(state.asset, state.sel.layer, state.sel.kernel, i, patch), { dragging });
    else endDrag();
  },
});

function showError(message) {
  $('error').textContent = message || '';
  $('error').hidden = !message;
}

function showInfo(info, vec4Count) {
  const layers = info.layers?.length ?? 0;
  $('info').textContent = `${info.name || '(unnamed)'}: ${layers} layer${layers === 1 ? '' : 's'}, ${vec4Count} vec4 of GPU data`;
}

function applyPacked(result, text) {
  state.validText = text;
  mainView.setData(result.texels, result.rows);
  kernelEditor.setData(result.texels, result.rows);
  showInfo(result.info, result.vec4Count);
  showError('');
}

const packer = createLatestWins((text) => packAsset(text, state.file), {
  onResult: (result, text) => applyPacked(result, text),
  onError: (err) => showError(err.message),
});

function currentGaussians() {
  return edit.getIn(state.asset, edit.gaussiansPath(state.sel.layer, state.sel.kernel)) ?? [];
}

function refreshEditors({ structural }) {
  // Live getters: the panel's callbacks must edit the asset as it is when they fire, not as it was
  // when the panel was built.
  const ctx = { get asset() { return state.asset; }, get sel() { return state.sel; }, commit, setSelection };
  if (structural) buildPanel($('panel'), ctx);
  buildGaussianFields($('gaussian-fields'), ctx);
  kernelEditor.setKernel(state.sel.layer, state.sel.kernel, currentGaussians(), state.sel.gaussian);
}

// Every edit comes through here.
function commit(asset, { structural = false, dragging = false } = {}) {
  state.asset = asset;
  if (dragging && !state.dragging) {
    state.dragging = true;
    mainView.setPreview(true);
  }
  packer.submit(edit.serialise(asset));
  refreshEditors({ structural });
}

function endDrag() {
  state.dragging = false;
  mainView.setPreview(false);
  refreshEditors({ structural: false });
}

function setSelection(patch) {
  state.sel = { ...state.sel, ...patch };
  const layer = state.asset.layers[state.sel.layer];
  if (layer?.type !== 'spot') state.sel.layer = edit.spotLayerIndices(state.asset)[0] ?? 0;
  refreshEditors({ structural: true });
}

// Loading replaces the state only when the core accepts the file; otherwise the error is shown and
// the current asset stays.
async function loadText(text, file) {
  try {
    const result = await packAsset(text, file);
    state.file = file;
    state.asset = result.asset;
    state.sel = { layer: edit.spotLayerIndices(result.asset)[0] ?? 0, kernel: 0, gaussian: 0 };
    applyPacked(result, edit.serialise(result.asset));
    refreshEditors({ structural: true });
    $('file-name').textContent = file;
    return true;
  } catch (err) {
    showError(err instanceof AssetRejected ? err.message : `${file}: ${err.message}`);
    return false;
  } finally {
    state.loads += 1;
  }
}

async function loadExample(file) {
  return loadText(await fetchExample(file), file);
}

function save() {
  if (!state.validText) return;
  const name = edit.saveName(state.asset, state.file);
  const url = URL.createObjectURL(new Blob([state.validText], { type: 'application/json' }));
  const a = Object.assign(document.createElement('a'), { href: url, download: name });
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 1000);
}

async function loadFile(file) {
  return loadText(await file.text(), file.name);
}

// ---- view controls ----
function readView() {
  const v = (id) => Number.parseFloat($(id).value);
  const view = { width: Math.round(v('view-w')), height: Math.round(v('view-h')), originX: v('view-ox'),
    originY: v('view-oy'), scale: v('view-scale') };
  if (Object.values(view).every(Number.isFinite) && view.width >= 1 && view.height >= 1 && view.scale > 0) {
    mainView.setView(view);
  }
}
for (const id of ['view-w', 'view-h', 'view-ox', 'view-oy', 'view-scale']) $(id).addEventListener('input', readView);
$('view-bump').addEventListener('input', () => {
  mainView.meshMaterial.uniforms.u_bump.value = Number.parseFloat($('view-bump').value) || 0;
  mainView.redrawMesh();
});
$('view-filter').addEventListener('change', () => mainView.setMeshFilter($('view-filter').checked));
$('kernel-zoom').addEventListener('input', () => {
  kernelEditor.extent = Number.parseFloat($('kernel-zoom').value);
  kernelEditor.draw();
});
$('kernel-snap').addEventListener('change', () => { kernelEditor.snapStep = Number.parseFloat($('kernel-snap').value); });
for (const input of document.querySelectorAll('input[name="mode"]')) {
  input.addEventListener('change', () => mainView.setMode(input.value));
}
$('save').addEventListener('click', save);
$('open').addEventListener('change', () => $('open').files[0] && loadFile($('open').files[0]));
$('load-example').addEventListener('click', () => loadExample($('examples').value));

// Sliders count as drags: a pointer held on any range input of the panel gives the preview.
document.addEventListener('pointerdown', (e) => {
  if (e.target.matches?.('input[type=range]')) {
    state.dragging = true;
    mainView.setPreview(true);
  }
});
document.addEventListener('pointerup', () => {
  if (state.dragging && !kernelEditor.drag) endDrag();
});

// Drop a .lcsn.json anywhere on the page.
document.addEventListener('dragover', (e) => {
  e.preventDefault();
  document.body.classList.add('dropping');
});
document.addEventListener('dragleave', () => document.body.classList.remove('dropping'));
document.addEventListener('drop', (e) => {
  e.preventDefault();
  document.body.classList.remove('dropping');
  const file = e.dataTransfer?.files?.[0];
  if (file) loadFile(file);
});

// ---- start ----
// Hooks for the browser tests (test/e2e.mjs) and the frame-time measurement.
window.lcsnEditor = {
  loadExample,
  loadText,
  state: () => state,
  error: () => ($('error').hidden ? '' : $('error').textContent),
  handle: (i, which) => kernelEditor.clientPosition(i, which),
  // Resolves when no pack is pending and the main view has drawn its final image (its coarse image
  // while dragging), refinement included; then one more frame, so the image is on screen.
  async idle() {
    await packer.idle();
    await mainView.idle();
    await new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));
  },
  // The main view's recent drawing jobs (coarse size and time, tiles, frame times; newest last).
  jobs: () => mainView.history(),
  // Overrides the time budgets of src/progressive.js (tests and measurements).
  setBudget: (patch) => Object.assign(mainView.budget, patch),
  setBakeResolution: (perUnit) => mainView.setBakeResolution(perUnit),
  // The mesh texture's values at one mip level (default 0), rows from the top.
  readBake: (level = 0) => Array.from(mainView.readBake(level)),
};

window.lcsnEditor.ready = (async () => {
  const examples = await listExamples();
  $('examples').replaceChildren(...examples.map((e) => Object.assign(document.createElement('option'),
    { value: e.file, textContent: e.name || e.file })));
  const params = new URLSearchParams(location.search);
  for (const [id, key] of [['view-w', 'w'], ['view-h', 'h'], ['view-ox', 'ox'], ['view-oy', 'oy'], ['view-scale', 'scale']]) {
    if (params.has(key)) $(id).value = params.get(key);
  }
  readView();
  const first = params.get('example') || examples.find((e) => e.file.startsWith('fig6'))?.file || examples[0]?.file;
  if (first) {
    $('examples').value = first;
    await loadExample(first);
  }
})();
