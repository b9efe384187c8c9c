// The WebGL views: the plane view (exactly lcsn render's pixels) with the 3D mesh view in the same
// canvas, and the small kernel view of the Gaussian editor (its own context, so its own program).
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { createMaterial, makeDataTexture } from './shader.js';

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
    this.material = createMaterial();
    this.mode = 'plane';
    this.view = { width: 512, height: 512, originX: 0, originY: 0, scale: 1 / 64 };
    this.previewFactor = 1;        // > 1 while dragging: 1 / factor of the resolution

    // Plane: a full-screen quad; its pixels come from gl_FragCoord, not from its UVs.
    this.planeScene = new THREE.Scene();
    this.planeCamera = new THREE.OrthographicCamera(-1, 1, 1, -1, 0, 1);
    this.planeScene.add(new THREE.Mesh(new THREE.PlaneGeometry(2, 2), this.material));

    this.meshScene = new THREE.Scene();
    this.meshScene.background = new THREE.Color(0.08, 0.08, 0.09);
    this.meshCamera = new THREE.PerspectiveCamera(40, 1, 0.1, 100);
    this.meshCamera.position.set(0, 0.6, 3.4);
    this.meshScene.add(new THREE.Mesh(new THREE.TorusKnotGeometry(0.75, 0.28, 256, 48), this.material));
    this.controls = new OrbitControls(this.meshCamera, canvas);
    this.controls.addEventListener('change', () => this.mode === 'mesh' && this.requestRender());
    this.controls.enabled = false;
    this.frameQueued = false;
    this.onFrame = null;
    this.setView(this.view);
  }

  setData(texels, rows) {
    uploadData(this.material, texels, rows);
    this.requestRender();
  }

  setMode(mode) {
    this.mode = mode;
    this.controls.enabled = mode === 'mesh';
    this.requestRender();
  }

  setView(view) {
    const next = { ...this.view, ...view };
    if (this.canvas.style.width && Object.keys(next).every((k) => next[k] === this.view[k])) return;  // no redraw
    this.view = next;
    this.canvas.style.width = `${this.view.width}px`;
    this.canvas.style.height = `${this.view.height}px`;
    this.applySize();
    this.requestRender();
  }

  setPreview(factor) {
    if (factor === this.previewFactor) return;
    this.previewFactor = factor;
    this.applySize();
    this.requestRender();
  }

  // The framebuffer is width / f x height / f pixels, stretched to the CSS size; the pixel scale grows
  // by f, so the same texture region is shown.
  applySize() {
    const f = this.previewFactor;
    const w = Math.max(1, Math.round(this.view.width / f)), h = Math.max(1, Math.round(this.view.height / f));
    this.renderer.setSize(w, h, false);
    const u = this.material.uniforms;
    const ox = Math.floor(this.view.originX), oy = Math.floor(this.view.originY);
    u.u_origin_cell.value.set(ox, oy);
    u.u_origin_frac.value.set(this.view.originX - ox, this.view.originY - oy);
    u.u_pixel_scale.value = this.view.scale * (this.view.width / w);
    u.u_height.value = h;
    this.meshCamera.aspect = w / h;
    this.meshCamera.updateProjectionMatrix();
  }

  requestRender() {
    if (this.frameQueued) return;
    this.frameQueued = true;
    requestAnimationFrame(() => {
      this.frameQueued = false;
      this.renderNow();
      this.onFrame?.();
    });
  }

  renderNow() {
    const plane = this.mode === 'plane';
    this.material.uniforms.u_view.value = plane ? 0 : 1;
    this.renderer.render(plane ? this.planeScene : this.meshScene, plane ? this.planeCamera : this.meshCamera);
  }

  // Milliseconds per frame, GPU work included: each frame ends with a 1-pixel readPixels, which waits
  // for the frame to finish.
  measure(frames) {
    const gl = this.renderer.getContext();
    const px = new Uint8Array(4);
    gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, px);  // wait for frames already queued
    const times = [];
    for (let i = 0; i < frames; ++i) {
      const t0 = performance.now();
      this.renderNow();
      gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, px);
      times.push(performance.now() - t0);
    }
    times.sort((a, b) => a - b);
    return { median: times[Math.floor(times.length / 2)], min: times[0], max: times[times.length - 1], frames };
  }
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
