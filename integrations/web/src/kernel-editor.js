// The Gaussian editor: the current kernel drawn by the shader (lcsn_kernel) with one draggable set of
// handles per Gaussian on a 2D overlay. Centre dot: move. Square at the end of axis 1 (the Gaussian's
// own x axis): rotate and stretch sigma[0]. Diamond at the end of axis 2: sigma[1]. Ellipses are the
// 2-sigma contours. Coordinates are layer cells from the impulse, y down (as in renders).
import { axisHandleEdit, snap } from './asset-edit.js';
import { KernelView } from './views.js';

const HANDLE_SIGMAS = 2;   // handles and ellipses at 2 sigma: easy to grab, inside the visible spot
const HIT_RADIUS = 9;      // pixels

export class KernelEditor {
  // onEdit(index, patch, dragging): a Gaussian changed (patch null: the drag ended).
  // onSelect(index): a Gaussian was picked.
  constructor(container, { size = 288, onEdit, onSelect }) {
    this.size = size;
    this.onEdit = onEdit;
    this.onSelect = onSelect;
    this.extent = 1;          // half width of the view, cells
    this.snapStep = 1 / 64;   // centre snapping, cells (0 = off)
    this.gaussians = [];
    this.selected = 0;
    this.drag = null;
    this.drawnKey = null;     // kernelKey() of the shader's image on the canvas

    container.classList.add('kernel-editor');
    container.style.width = container.style.height = `${size}px`;
    this.glCanvas = document.createElement('canvas');
    this.overlay = document.createElement('canvas');
    this.overlay.width = this.overlay.height = size;
    this.overlay.title = 'Drag a centre dot to move a Gaussian, the square (first axis) or the diamond (second axis) to rotate it and set the sigma along that axis';
    container.append(this.glCanvas, this.overlay);
    this.view = new KernelView(this.glCanvas, size);
    this.target = { layer: 0, kernel: 0 };

    this.overlay.addEventListener('pointerdown', (e) => this.pointerDown(e));
    this.overlay.addEventListener('pointermove', (e) => this.pointerMove(e));
    this.overlay.addEventListener('pointerup', (e) => this.pointerUp(e));
    this.overlay.addEventListener('pointercancel', (e) => this.pointerUp(e));
  }

  toPixels([x, y]) {
    return [(x / this.extent * 0.5 + 0.5) * this.size, (y / this.extent * 0.5 + 0.5) * this.size];
  }

  toCells(px, py) {
    return [(px / this.size - 0.5) * 2 * this.extent, (py / this.size - 0.5) * 2 * this.extent];
  }

  handles(g) {
    const c = g.center, r = g.rotation, k = HANDLE_SIGMAS;
    const a0 = [c[0] + Math.cos(r) * g.sigma[0] * k, c[1] + Math.sin(r) * g.sigma[0] * k];
    const a1 = [c[0] - Math.sin(r) * g.sigma[1] * k, c[1] + Math.cos(r) * g.sigma[1] * k];
    return { center: this.toPixels(c), axis0: this.toPixels(a0), axis1: this.toPixels(a1) };
  }

  // Client (page) coordinates of Gaussian i's centre handle: for tests and tooltips.
  clientPosition(i, which = 'center') {
    const rect = this.overlay.getBoundingClientRect();
    const [x, y] = this.handles(this.gaussians[i])[which];
    return { x: rect.left + x * (rect.width / this.size), y: rect.top + y * (rect.height / this.size) };
  }

  // The handles follow the asset at once; the shader's image of the kernel is redrawn only when its
  // inputs change: new packed data (setData), another kernel, zoom or gain. A drag step edits the
  // asset before its packed data arrives; redrawing the shader image then (a 288 x 288 lcsn_kernel
  // draw, ~100 ms on SwiftShader) would draw the old data again, in the GPU's queue ahead of the
  // main view's preview.
  setKernel(layer, kernel, gaussians, selected) {
    this.target = { layer, kernel };
    this.gaussians = gaussians;
    this.selected = Math.min(selected, gaussians.length - 1);
    if (this.kernelKey() !== this.drawnKey) this.draw();
    else this.drawOverlay();
  }

  setData(texels, rows) {
    this.view.setData(texels, rows);
    this.draw();
  }

  // The kernel (shader) and the handles.
  draw() {
    this.view.render({ ...this.target, extent: this.extent, gain: this.gain() });
    this.drawnKey = this.kernelKey();
    this.drawOverlay();
  }

  gain() {
    return 1 / Math.max(1e-6, ...this.gaussians.map((g) => Math.abs(g.amplitude)));
  }

  // What the shader's image depends on besides the data.
  kernelKey() {
    return `${this.target.layer} ${this.target.kernel} ${this.extent} ${this.gain()}`;
  }

  drawOverlay() {
    const ctx = this.overlay.getContext('2d');
    ctx.clearRect(0, 0, this.size, this.size);
    // The impulse position and the cell grid.
    ctx.strokeStyle = 'rgba(255,255,255,0.15)';
    ctx.beginPath();
    for (let c = Math.ceil(-this.extent); c <= this.extent; ++c) {
      const [p] = this.toPixels([c, 0]);
      ctx.moveTo(p, 0); ctx.lineTo(p, this.size); ctx.moveTo(0, p); ctx.lineTo(this.size, p);
    }
    ctx.stroke();
    this.gaussians.forEach((g, i) => {
      const h = this.handles(g);
      const sel = i === this.selected;
      ctx.strokeStyle = sel ? '#ffd24a' : 'rgba(255,255,255,0.6)';
      ctx.lineWidth = sel ? 2 : 1;
      const px = this.size / (2 * this.extent);  // pixels per cell
      ctx.beginPath();
      ctx.ellipse(h.center[0], h.center[1], Math.max(1, g.sigma[0] * HANDLE_SIGMAS * px),
        Math.max(1, g.sigma[1] * HANDLE_SIGMAS * px), g.rotation, 0, 2 * Math.PI);
      ctx.stroke();
      ctx.beginPath();
      ctx.moveTo(...h.center); ctx.lineTo(...h.axis0);
      ctx.moveTo(...h.center); ctx.lineTo(...h.axis1);
      ctx.stroke();
      ctx.fillStyle = ctx.strokeStyle;
      ctx.beginPath(); ctx.arc(h.center[0], h.center[1], 5, 0, 2 * Math.PI); ctx.fill();
      ctx.fillRect(h.axis0[0] - 4, h.axis0[1] - 4, 8, 8);
      ctx.beginPath();
      ctx.moveTo(h.axis1[0], h.axis1[1] - 5); ctx.lineTo(h.axis1[0] + 5, h.axis1[1]);
      ctx.lineTo(h.axis1[0], h.axis1[1] + 5); ctx.lineTo(h.axis1[0] - 5, h.axis1[1]);
      ctx.fill();
      ctx.fillText(String(i + 1), h.center[0] + 7, h.center[1] - 7);
    });
  }

  localPoint(e) {
    const rect = this.overlay.getBoundingClientRect();
    return [(e.clientX - rect.left) * (this.size / rect.width), (e.clientY - rect.top) * (this.size / rect.height)];
  }

  // The handle under the pointer; the selected Gaussian's handles win ties.
  hit(px, py) {
    const order = [this.selected, ...this.gaussians.keys()].filter((i, k, a) => a.indexOf(i) === k);
    for (const i of order) {
      const h = this.handles(this.gaussians[i]);
      for (const which of ['axis0', 'axis1', 'center'])
        if (Math.hypot(h[which][0] - px, h[which][1] - py) <= HIT_RADIUS) return { index: i, which };
    }
    return null;
  }

  pointerDown(e) {
    const [px, py] = this.localPoint(e);
    const h = this.hit(px, py);
    if (!h) return;
    this.overlay.setPointerCapture(e.pointerId);
    const g = this.gaussians[h.index];
    this.drag = { ...h, start: [px, py], center0: [...g.center] };
    this.selected = h.index;
    this.onSelect?.(h.index);
    this.drawOverlay();
  }

  pointerMove(e) {
    const [px, py] = this.localPoint(e);
    if (!this.drag) {
      this.overlay.style.cursor = this.hit(px, py) ? 'grab' : 'default';
      return;
    }
    const d = this.drag, g = this.gaussians[d.index];
    let patch;
    if (d.which === 'center') {
      const scale = (2 * this.extent) / this.size;
      patch = { center: [0, 1].map((a) => snap(d.center0[a] + ([px, py][a] - d.start[a]) * scale, this.snapStep)) };
    } else {
      const [cx, cy] = this.toCells(px, py);
      patch = axisHandleEdit(g, d.which === 'axis0' ? 0 : 1, cx - g.center[0], cy - g.center[1], HANDLE_SIGMAS);
    }
    this.onEdit?.(d.index, patch, true);
  }

  pointerUp(e) {
    if (!this.drag) return;
    this.overlay.releasePointerCapture?.(e.pointerId);
    const index = this.drag.index;
    this.drag = null;
    this.onEdit?.(index, null, false);
  }
}
