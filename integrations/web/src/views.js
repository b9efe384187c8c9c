// The WebGL views: the plane view (exactly lcsn render's pixels) with the 3D mesh view in the same
// canvas, and the small kernel view of the Gaussian editor (its own context, so its own program).
// Both main views are drawn progressively (src/progressive.js): a coarse image sized to a time
// target, then full-resolution tiles, a few per animation frame, into an offscreen target shown every
// budget.presentMs, so no frame blocks the page for long; any change (data, view, mode, drag state)
// cancels the refinement in flight.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { BUDGET, CostModel, dragPreviewSize, previewSize, runFrame, squareMipLevels, tileGrid, tileSide } from './progressive.js';
import { createBlitMaterial, createMaterial, createMeshMaterial, makeDataTexture } from './shader.js';

// The mesh's texture: the region its UV square covers (8 x 4 texture units, v up), baked once per
// data change, by default at 128 texels per unit. Baking that region rather than one tile period
// needs no tiling (fig6's period, 8 x 8, would be twice the texels). With the filter on (the
// default), every mip level whose texels are square (0 to log2 of the height) is baked with
// lcsn_eval_filtered for its own texel, level 0 first.
const BAKE_UNITS = [8, 4];
const HISTORY = 20;  // jobs kept for the tests and the frame-time measurement

function makeRenderer(canvas) {
  // preserveDrawingBuffer: screenshots and readPixels see the last frame. No antialiasing: one
  // fragment per pixel centre, as in lcsn render.
  const renderer = new THREE.WebGLRenderer({ canvas, antialias: false, alpha: false, preserveDrawingBuffer: true });
  renderer.outputColorSpace = THREE.LinearSRGBColorSpace;  // bytes = value * 255, no sRGB encoding
  renderer.toneMapping = THREE.NoToneMapping;
  renderer.setPixelRatio(1);
  return renderer;
}

// Replaces the data texture of a material (a new one when the row count changes).
function uploadData(material, texels, rows) {
  const old = material.uniforms.lcsn_data_tex.value;
  if (old.image.height === rows) {
    old.image.data.set(texels);
    old.needsUpdate = true;
  } else {
    material.uniforms.lcsn_data_tex.value = makeDataTexture(texels, rows);
    old.dispose();
  }
}

export class MainView {
  constructor(canvas) {
    this.canvas = canvas;
    this.renderer = makeRenderer(canvas);
    this.renderer.autoClear = false;  // every draw covers its target (or its scissored tile) entirely
    this.gl = this.renderer.getContext();
    this.material = createMaterial();
    this.mode = 'plane';
    this.view = { width: 512, height: 512, originX: 0, originY: 0, scale: 1 / 64 };
    this.preview = false;          // dragging: coarse images only, refined once the drag ends
    this.budget = { ...BUDGET };
    this.cost = new CostModel();   // ms per pixel of the noise shader, from every measured draw
    this.dragSize = null;          // the last drag step's preview size (kept while it fits the budget)

    // Plane (and bake): a full-screen quad; its pixels come from gl_FragCoord, not from its UVs.
    this.quadCamera = new THREE.OrthographicCamera(-1, 1, 1, -1, 0, 1);
    this.planeScene = new THREE.Scene();
    this.planeScene.add(new THREE.Mesh(new THREE.PlaneGeometry(2, 2), this.material));
    this.blitMaterial = createBlitMaterial();
    this.blitScene = new THREE.Scene();
    this.blitScene.add(new THREE.Mesh(new THREE.PlaneGeometry(2, 2), this.blitMaterial));
    this.coarse = { byte: null, half: null };  // coarse targets, reused while their size holds
    // The plane's full-resolution image. Tiles go here, not to the canvas: every frame in which the
    // canvas changes costs a copy and a composite of the whole canvas, which on a software
    // rasteriser costs more than a tile; the canvas gets this target every budget.presentMs.
    this.planeTarget = new THREE.WebGLRenderTarget(1, 1, { minFilter: THREE.NearestFilter, magFilter: THREE.NearestFilter, depthBuffer: false });

    this.meshScene = new THREE.Scene();
    this.meshScene.background = new THREE.Color(0.08, 0.08, 0.09);
    this.meshCamera = new THREE.PerspectiveCamera(40, 1, 0.1, 100);
    this.meshCamera.position.set(0, 0.6, 3.4);
    this.bake = mipmappedHalfFloatTarget(1024, 512);
    this.meshMaterial = createMeshMaterial(this.bake.texture);
    this.meshFilter = true;        // bake filtered mip levels (lcsn_eval_filtered); off: level 0 of lcsn_eval
    // The filtered bake's own program and quad, sharing the main material's data texture.
    this.bakeMaterial = createMaterial({ filteredBake: true });
    this.bakeMaterial.uniforms.lcsn_data_tex.value.dispose();
    this.bakeMaterial.uniforms.lcsn_data_tex.value = this.material.uniforms.lcsn_data_tex.value;
    this.bakeScene = new THREE.Scene();
    this.bakeScene.add(new THREE.Mesh(new THREE.PlaneGeometry(2, 2), this.bakeMaterial));
    this.bakeCost = new CostModel(); // the bake's level 0 (the filtered program costs more than the plane's)
    this.meshScene.add(new THREE.Mesh(new THREE.TorusKnotGeometry(0.75, 0.28, 256, 48), this.meshMaterial));
    this.bakedVersion = -1;        // the data version the bake holds in full
    this.dataVersion = 0;
    this.meshDirty = false;
    this.controls = new OrbitControls(this.meshCamera, canvas);
    this.controls.addEventListener('change', () => this.mode === 'mesh' && this.redrawMesh());
    this.controls.enabled = false;

    this.job = null;               // the drawing in progress (latest wins)
    this.jobs = [];                // recent jobs, newest last
    this.nextGen = 0;
    this.frameQueued = false;
    this.idleWaiters = [];
    this.px8 = new Uint8Array(4);
    this.pxf = new Float32Array(4);
    this.setView(this.view);
  }

  // New packed data. While dragging, the preview is drawn at once, in the reply's task, rather than
  // at the next animation frame, which on SwiftShader came 78 to 124 ms after the reply
  // (docs/benchmarks.md); the next frame shows it either way.
  setData(texels, rows) {
    uploadData(this.material, texels, rows);
    this.bakeMaterial.uniforms.lcsn_data_tex.value = this.material.uniforms.lcsn_data_tex.value;
    this.dataVersion += 1;
    this.restart({ now: this.preview && this.mode === 'plane' });
  }

  // The mesh view's filter switch: on, the filtered mip chain; off, level 0 of lcsn_eval (aliasing
  // as an unfiltered procedural texture does).
  setMeshFilter(on) {
    if (on === this.meshFilter) return;
    this.meshFilter = on;
    this.bakedVersion = -1;
    if (this.mode === 'mesh') this.restart();
  }

  setMode(mode) {
    this.mode = mode;
    this.controls.enabled = mode === 'mesh';
    this.restart();
  }

  setView(view) {
    const next = { ...this.view, ...view };
    if (this.canvas.style.width && Object.keys(next).every((k) => next[k] === this.view[k])) return;  // no redraw
    this.view = next;
    this.canvas.style.width = `${this.view.width}px`;
    this.canvas.style.height = `${this.view.height}px`;
    this.meshCamera.aspect = this.view.width / this.view.height;
    this.meshCamera.updateProjectionMatrix();
    this.restart();
  }

  // While dragging, each change draws one coarse image (sized to budget.previewMs) and stops there.
  setPreview(on) {
    if (on === this.preview) return;
    this.preview = on;
    this.dragSize = null;
    this.restart();
  }

  redrawMesh() {
    this.meshDirty = true;
    this.schedule();
  }

  // Cancels the job in flight and starts the one the current state needs (now: its first frame's
  // work at once, not at the next animation frame).
  restart({ now = false } = {}) {
    if (this.job && !this.job.doneAt) this.job.cancelledAt = performance.now();
    this.job = null;
    if (this.mode === 'plane') {
      const v = this.view;
      this.planeTarget.setSize(v.width, v.height);
      this.job = this.newJob('plane', this.planeTarget, v.width, v.height, v.originX, v.originY, v.scale);
    } else if (this.bakedVersion !== this.dataVersion) {
      const { width, height } = this.bake;
      this.job = this.newJob('bake', this.bake, width, height, 0, 0, BAKE_UNITS[0] / width);
      this.job.filtered = this.meshFilter;
      this.job.levels = this.meshFilter ? squareMipLevels(width, height) : 1;
    }
    this.meshDirty = this.mode === 'mesh';
    if (now) this.frame();
    else this.schedule();
  }

  newJob(kind, target, width, height, originX, originY, scale) {
    const job = { gen: this.nextGen++, kind, target, width, height, originX, originY, scale,
      preview: this.preview, dataVersion: this.dataVersion, startedAt: performance.now(),
      filtered: false, levels: 1, level: 0, levelsDone: 0, levelCost: null,
      phase: 'coarse', coarse: null, coarseAt: null, queue: [], tile: 0, tilesTotal: 0, tilesDrawn: 0,
      tileMs: 0, maxFrameMs: 0, frames: 0, presentedAt: 0, doneAt: null, cancelledAt: null };
    this.jobs.push(job);
    if (this.jobs.length > HISTORY) this.jobs.shift();
    return job;
  }

  schedule() {
    if (this.frameQueued) return;
    this.frameQueued = true;
    requestAnimationFrame(() => {
      this.frameQueued = false;
      this.frame();
    });
  }

  // One animation frame's work: the coarse image, or the tiles that fit the frame budget; then the
  // mesh when it shows.
  frame() {
    const t0 = performance.now();
    const job = this.job;
    if (job?.phase === 'coarse') this.drawCoarse(job);
    else if (job?.phase === 'tiles') {
      const r = runFrame(job.queue, { budgetMs: this.budget.frameMs, cost: this.costOf(job), draw: (t) => this.drawTile(job, t) });
      job.tileMs += r.spentMs;
      job.tilesDrawn = job.tilesTotal - job.queue.length;
      if (!job.queue.length) this.levelDone(job);
      else if (performance.now() - job.presentedAt >= this.budget.presentMs) this.present(job);
    }
    if (this.mode === 'mesh' && this.meshDirty) this.drawMesh();
    if (job) {
      job.frames += 1;
      job.maxFrameMs = Math.max(job.maxFrameMs, performance.now() - t0);
    }
    if (job && job.phase !== 'done') this.schedule();
    else if (!this.frameQueued) this.idleWaiters.splice(0).forEach((r) => r());
  }

  // The coarse image: the whole region at the size predicted to draw within budget.previewMs, into
  // a small target, stretched onto the job's target. At full size it is the final image.
  drawCoarse(job) {
    const opts = { targetMs: this.budget.previewMs, minWidth: this.budget.minPreviewWidth };
    const dragStep = job.preview && job.kind === 'plane';
    const msPerPixel = this.costOf(job).msPerPixel;
    const size = dragStep ? dragPreviewSize(msPerPixel, job.width, job.height, this.dragSize, opts)
      : previewSize(msPerPixel, job.width, job.height, opts);
    job.coarse = size;
    if (size.width === job.width && size.height === job.height) {
      this.drawTile(job, { x: 0, y: 0, w: job.width, h: job.height });
      job.coarseAt = performance.now();
      if (job.preview) this.finish(job);
      else this.levelDone(job);
      return;
    }
    if (dragStep) {
      // A drag step: the coarse image straight into a canvas of its size, stretched by CSS (a
      // small canvas is cheap to show; the full-size one would cost more than the image).
      this.dragSize = { ...size, viewWidth: job.width, viewHeight: job.height };
      this.setRegion(job, size.width, size.height);
      this.setCanvasSize(size.width, size.height);
      const t = performance.now();
      this.renderer.setRenderTarget(null);
      this.renderer.render(this.planeScene, this.quadCamera);
      this.waitForGpu(null, 0, 0);
      this.cost.observe(performance.now() - t, size.width * size.height);
      job.coarseAt = performance.now();
      job.phase = 'done';
      job.doneAt = job.coarseAt;
      return;
    }
    const small = this.coarseTarget(job.kind === 'bake', size.width, size.height);
    this.setRegion(job, size.width, size.height);
    const t = performance.now();
    this.renderer.setRenderTarget(small);
    this.renderer.render(this.sceneOf(job), this.quadCamera);
    this.waitForGpu(small, 0, 0);
    this.costOf(job).observe(performance.now() - t, size.width * size.height);
    this.blitMaterial.uniforms.u_src.value = small.texture;
    this.renderer.setRenderTarget(job.target);
    this.renderer.render(this.blitScene, this.quadCamera);
    this.present(job);
    job.coarseAt = performance.now();
    if (job.preview) {
      this.finish(job);
      return;
    }
    job.tile = tileSide(this.costOf(job).msPerPixel, this.budget);
    job.queue = tileGrid(job.width, job.height, job.tile);
    job.tilesTotal = job.queue.length;
    job.phase = 'tiles';
  }

  // The plane's cost model, the bake's for its level 0, and per finer level of the mip chain one of
  // its own (the filtered cost per texel grows with the footprint until the mean switch).
  costOf(job) {
    if (job.kind !== 'bake') return this.cost;
    return job.level === 0 ? this.bakeCost : job.levelCost;
  }

  sceneOf(job) {
    return job.kind === 'bake' && job.filtered ? this.bakeScene : this.planeScene;
  }

  // The job's current level is complete: the next mip level's tiles, or the end. A level starts
  // from the previous level's cost per texel times 4 (a guess on the safe side, corrected by the
  // level's own draws).
  levelDone(job) {
    job.levelsDone = job.level + 1;
    if (job.level + 1 >= job.levels) {
      this.finish(job);
      return;
    }
    const previous = this.costOf(job).msPerPixel;
    job.level += 1;
    job.levelCost = new CostModel();
    if (previous !== null) job.levelCost.msPerPixel = 4 * previous;
    const { w, h } = levelSize(job);
    job.tile = tileSide(job.levelCost.msPerPixel, this.budget);
    job.queue = tileGrid(w, h, job.tile);
    job.tilesTotal += job.queue.length;
    job.phase = 'tiles';
    this.present(job);
  }

  // One full-resolution tile (y from the top) into the job's target, scissored: every pixel is drawn
  // exactly as in a single full-size draw (same viewport, same gl_FragCoord). Returns its
  // milliseconds, GPU included.
  // Bake jobs draw into their current mip level (its own viewport; tiles in its texels).
  drawTile(job, tile) {
    const t = performance.now();
    const { w, h } = levelSize(job);
    const gy = h - tile.y - tile.h;  // GL rows count from the bottom
    this.setRegion(job, w, h);
    const target = job.target;
    target.viewport.set(0, 0, w, h);
    target.scissor.set(tile.x, gy, tile.w, tile.h);
    target.scissorTest = true;
    this.renderer.setRenderTarget(target, 0, job.level);
    this.renderer.render(this.sceneOf(job), this.quadCamera);
    this.waitForGpu(target, tile.x, gy);
    target.scissorTest = false;
    target.viewport.set(0, 0, target.width, target.height);
    return performance.now() - t;
  }

  finish(job) {
    this.present(job);
    job.phase = 'done';
    job.doneAt = performance.now();
    if (job.kind === 'bake' && !job.preview) this.bakedVersion = job.dataVersion;
  }

  // Shows the job's target as it is: the plane's image onto the canvas (1:1, nearest: the bytes
  // unchanged), the bake through the mesh.
  present(job) {
    job.presentedAt = performance.now();
    if (job.kind === 'bake') {
      // The mesh samples the levels complete so far (level 0 while it is being refined).
      this.meshMaterial.uniforms.u_lod_max.value = Math.max(0, job.levelsDone - 1);
      this.meshDirty = true;
      return;
    }
    this.setCanvasSize(job.width, job.height);
    this.blitMaterial.uniforms.u_src.value = job.target.texture;
    this.renderer.setRenderTarget(null);
    this.renderer.render(this.blitScene, this.quadCamera);
  }

  setCanvasSize(w, h) {
    if (this.canvas.width !== w || this.canvas.height !== h) this.renderer.setSize(w, h, false);
  }

  drawMesh() {
    this.meshDirty = false;
    this.setCanvasSize(this.view.width, this.view.height);
    this.renderer.setRenderTarget(null);
    this.renderer.autoClear = true;  // the scene's background colour and a fresh depth buffer
    this.renderer.render(this.meshScene, this.meshCamera);
    this.renderer.autoClear = false;
  }

  // The plane mapping for a w x h drawing of the job's region: the pixel scale grows with the
  // reduction, so the same region is drawn.
  setRegion(job, w, h) {
    const u = (job.kind === 'bake' && job.filtered ? this.bakeMaterial : this.material).uniforms;
    u.u_view.value = job.kind === 'bake' ? 3 : 0;
    const ox = Math.floor(job.originX), oy = Math.floor(job.originY);
    u.u_origin_cell.value.set(ox, oy);
    u.u_origin_frac.value.set(job.originX - ox, job.originY - oy);
    u.u_pixel_scale.value = job.scale * (job.width / w);
    u.u_height.value = h;
  }

  coarseTarget(half, w, h) {
    const key = half ? 'half' : 'byte';
    const old = this.coarse[key];
    if (old && old.width === w && old.height === h) return old;
    old?.dispose();
    this.coarse[key] = half ? halfFloatTarget(w, h, THREE.NearestFilter)
      : new THREE.WebGLRenderTarget(w, h, { minFilter: THREE.NearestFilter, magFilter: THREE.NearestFilter, depthBuffer: false });
    return this.coarse[key];
  }

  // A 1-pixel readback from the target just drawn: it returns once the GPU has finished the draw, so
  // the time measured is the draw's, on any WebGL2 (no fences, no timer query extension).
  waitForGpu(target, x, y) {
    const gl = this.gl;
    if (target?.texture.type === THREE.HalfFloatType) gl.readPixels(x, y, 1, 1, gl.RGBA, gl.FLOAT, this.pxf);
    else gl.readPixels(x, y, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, this.px8);
  }

  // Bake resolution, texels per texture unit (the tests use a small one: baking is one noise
  // evaluation per texel).
  setBakeResolution(perUnit) {
    this.bake.setSize(BAKE_UNITS[0] * perUnit, BAKE_UNITS[1] * perUnit);
    this.bakedVersion = -1;
    this.restart();
  }

  // The baked values (channel 0) of one mip level (default 0), rows from the top as in lcsn render:
  // a Float32Array of (width >> level) x (height >> level).
  readBake(level = 0) {
    const gl = this.gl, w = Math.max(1, this.bake.width >> level), h = Math.max(1, this.bake.height >> level);
    const rgba = new Float32Array(w * h * 4), out = new Float32Array(w * h);
    this.renderer.setRenderTarget(this.bake, 0, level);
    gl.readPixels(0, 0, w, h, gl.RGBA, gl.FLOAT, rgba);
    for (let y = 0; y < h; ++y) for (let x = 0; x < w; ++x) out[(h - 1 - y) * w + x] = rgba[4 * (y * w + x)];
    return out;
  }

  // Resolves once the current job has drawn its final image (or its preview) and no frame is queued.
  idle() {
    if ((!this.job || this.job.phase === 'done') && !this.frameQueued) return Promise.resolve();
    return new Promise((r) => this.idleWaiters.push(r));
  }

  // The recent jobs, newest last, as plain data (timestamps are performance.now() milliseconds).
  history() {
    return this.jobs.map(({ target, queue, ...j }) => ({ ...j, coarse: j.coarse && { ...j.coarse } }));
  }
}

// A half-float RGBA target (filterable in WebGL2; renderable with EXT_color_buffer_float, which
// three.js enables): value and gradient of the noise.
function halfFloatTarget(w, h, filter) {
  return new THREE.WebGLRenderTarget(w, h, { type: THREE.HalfFloatType, format: THREE.RGBAFormat,
    minFilter: filter, magFilter: filter, depthBuffer: false, generateMipmaps: false, colorSpace: THREE.NoColorSpace });
}

// The mesh's texture: a half-float target with storage for every mip level (three.js allocates them
// with generateMipmaps) that are never box-filtered from level 0 (mipmapsAutoUpdate false): the bake
// draws each level itself.
function mipmappedHalfFloatTarget(w, h) {
  return new THREE.WebGLRenderTarget(w, h, { type: THREE.HalfFloatType, format: THREE.RGBAFormat,
    minFilter: THREE.LinearMipmapLinearFilter, magFilter: THREE.LinearFilter, depthBuffer: false,
    generateMipmaps: true, mipmapsAutoUpdate: false, colorSpace: THREE.NoColorSpace });
}

// The size of a job's current level.
function levelSize(job) {
  return { w: Math.max(1, job.width >> job.level), h: Math.max(1, job.height >> job.level) };
}

export class KernelView {
  constructor(canvas, size) {
    this.renderer = makeRenderer(canvas);
    this.renderer.setSize(size, size, false);
    this.material = createMaterial();
    this.material.uniforms.u_view.value = 2;
    this.scene = new THREE.Scene();
    this.scene.add(new THREE.Mesh(new THREE.PlaneGeometry(2, 2), this.material));
    this.camera = new THREE.OrthographicCamera(-1, 1, 1, -1, 0, 1);
  }

  setData(texels, rows) {
    uploadData(this.material, texels, rows);
  }

  render({ layer, kernel, extent, gain }) {
    const u = this.material.uniforms;
    u.u_kernel_layer.value = layer;
    u.u_kernel_index.value = kernel;
    u.u_kernel_extent.value = extent;
    u.u_kernel_gain.value = gain;
    this.renderer.render(this.scene, this.camera);
  }
}
