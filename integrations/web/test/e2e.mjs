// Browser test of the web editor: `lcsn serve` + Debian's chromium (SwiftShader) via playwright-core.
//   node test/e2e.mjs --lcsn BUILD/tools/lcsn --dist BUILD/web/dist --out DIR [--perf] [--screenshot FILE]
// 1. every example asset of examples/gallery.txt: the plane view's screenshot equals `lcsn render` of
//    the same region, to 1 step of 8 bits;
// 2. dragging a Gaussian's centre translates the image by exactly the centre's shift (a one-Gaussian
//    kernel without per-impulse rotation), and the view draws only a coarse preview, sized by the
//    preview time target, while dragging;
// 3. changing the density period from 2 to 4 cells empties the cells the profile's shapes no longer
//    cover (the texture is flat there) and keeps spots where they are;
// 4. Save writes a file that `lcsn render` renders like the view, and loading it gives the same image;
// 5. a malformed .lcsn.json dropped on the page shows the core's validation error; the page still works;
// 6. progressive drawing: the coarse image comes before the full-resolution tiles, and an edit made
//    during refinement cancels it; the final image is the latest asset's `lcsn render`;
// 7. the mesh view's baked texture (value, gradient): with the filter on (the default) every mip
//    level holds `lcsn render --filter`'s values of the mesh region at that level's texel; with it
//    off, level 0 holds `lcsn render`'s;
// 8. --perf: fig6 at 1200 x 1200: time to the coarse and to the full image, longest frame, drag steps;
//    --screenshot FILE: the editor with fig6 at a 1200 x 800 page, for docs/web-editor.png.
// Exit status 0 when every check passes; every check prints its numbers.
import { spawn, execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';
import { compare, decodeGrey, stats } from './images.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const repo = path.resolve(here, '../../..');
const args = process.argv.slice(2);
const opt = (name, fallback) => {
  const i = args.indexOf(name);
  return i >= 0 ? args[i + 1] : fallback;
};
const LCSN = opt('--lcsn');
const DIST = opt('--dist');
const OUT = opt('--out', fs.mkdtempSync(path.join(os.tmpdir(), 'lcsn-e2e-')));
const PERF = args.includes('--perf');
const SHOT = opt('--screenshot');
const CHROMIUM = opt('--chromium', '/usr/bin/chromium');
const EXAMPLES = path.join(repo, 'examples');
const TOLERANCE = { max: 1, differingFraction: 0.01 };  // 8-bit rounding of values equal to ~1e-6
// SwiftShader evaluates this shader at roughly 10^4 pixels per second on 2 cores, so the checks use
// 64 x 64 regions (the gallery's scale, from the origin) rather than the gallery's 384 x 384.
const SIDE = Number(opt('--side', 64));

const t0 = Date.now();
let failures = 0;
function check(ok, what, numbers) {
  console.log(`${ok ? 'PASS' : 'FAIL'} [${((Date.now() - t0) / 1000).toFixed(1)} s] ${what}${numbers ? ' ' + JSON.stringify(numbers) : ''}`);
  if (!ok) failures += 1;
}
function fatal(message) {
  console.error(`e2e: ${message}`);
  process.exit(1);
}

if (!LCSN || !fs.existsSync(LCSN)) fatal(`--lcsn ${LCSN}: the lcsn executable is missing`);
if (!DIST || !fs.existsSync(path.join(DIST, 'index.html'))) fatal(`--dist ${DIST}: no built editor (npm run build)`);
if (!fs.existsSync(CHROMIUM)) fatal(`${CHROMIUM} is missing: install Debian's chromium (scripts/setup.sh)`);
fs.mkdirSync(OUT, { recursive: true });

// The value-channel examples of the gallery, with their lcsn render arguments.
function galleryCases() {
  const seen = new Set();
  const cases = [];
  for (const line of fs.readFileSync(path.join(EXAMPLES, 'gallery.txt'), 'utf8').split('\n')) {
    if (!line.trim() || line.startsWith('#')) continue;
    const [name, renderArgs] = line.split('|').map((s) => s.trim());
    if (renderArgs.includes('--channel') || seen.has(name)) continue;
    seen.add(name);
    const size = renderArgs.match(/--size (\d+)x(\d+)/), scale = renderArgs.match(/--scale ([0-9.e-]+)/);
    if (!size || !scale) throw new Error(`gallery.txt: ${name}: no --size or --scale`);
    cases.push({ name, file: `${name}.lcsn.json`, w: SIDE, h: SIDE, scale: Number(scale[1]) });
  }
  return cases;
}

function cpuRender(assetPath, { w, h, scale, ox = 0, oy = 0, filter = false }, tag) {
  const out = path.join(OUT, `${tag}.cpu.png`);
  execFileSync(LCSN, ['render', assetPath, '-o', out, '--size', `${w}x${h}`, '--scale', String(scale), `--origin=${ox},${oy}`,
    ...(filter ? ['--filter'] : [])]);
  return decodeGrey(fs.readFileSync(out));
}

function startServer() {
  return new Promise((resolve, reject) => {
    const proc = spawn(LCSN, ['serve', '--port', '0', '--json', '--root', DIST, '--examples', EXAMPLES],
      { stdio: ['ignore', 'pipe', 'inherit'] });
    let buf = '';
    proc.stdout.on('data', (d) => {
      buf += d;
      const nl = buf.indexOf('\n');
      if (nl >= 0) resolve({ proc, url: JSON.parse(buf.slice(0, nl)).url });
    });
    proc.on('exit', (code) => reject(new Error(`lcsn serve exited with ${code} before listening`)));
  });
}

// Test setup, not a UI check: all five view fields at once, so the (slow, software) GPU draws one frame.
async function setView(page, { w, h, scale, ox = 0, oy = 0 }) {
  await page.evaluate((v) => {
    for (const [id, x] of Object.entries(v)) document.getElementById(id).value = String(x);
    document.getElementById('view-scale').dispatchEvent(new Event('input'));
  }, { 'view-w': w, 'view-h': h, 'view-ox': ox, 'view-oy': oy, 'view-scale': scale });
  await page.evaluate(() => window.lcsnEditor.idle());
}

async function loadExampleViaUi(page, file) {
  await page.selectOption('#examples', file);
  await page.click('#load-example');
  await page.waitForFunction((f) => window.lcsnEditor.state().file === f, file);
  await page.evaluate(() => window.lcsnEditor.idle());
}

async function screenshot(page, tag) {
  await page.evaluate(() => window.lcsnEditor.idle());
  // 1:1 pixels: the canvas must sit on whole pixels at its own size (else the screenshot resamples it).
  const box = await page.locator('#view').boundingBox();
  const size = await page.evaluate(() => [document.getElementById('view').width, document.getElementById('view').height]);
  if (![box.x, box.y].every(Number.isInteger) || box.width !== size[0] || box.height !== size[1]) {
    throw new Error(`plane view not at 1:1 pixels: box ${JSON.stringify(box)}, framebuffer ${size}`);
  }
  const buf = await page.screenshot({ clip: box });
  fs.writeFileSync(path.join(OUT, `${tag}.web.png`), buf);
  return decodeGrey(buf);
}

function withinTolerance(d) {
  return d.max <= TOLERANCE.max && d.differing <= TOLERANCE.differingFraction * d.pixels;
}

const { proc: server, url } = await startServer();
const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'lcsn-chromium-'));
const context = await chromium.launchPersistentContext(profile, {
  executablePath: CHROMIUM,
  headless: true,
  args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--disable-background-networking',
    '--disable-component-update', '--disable-sync', '--disable-quic', '--no-first-run', '--force-color-profile=srgb'],
  viewport: { width: 1700, height: 1400 },
  deviceScaleFactor: 1,
  acceptDownloads: true,
});
const page = context.pages()[0] ?? await context.newPage();
const pageErrors = [];
page.on('pageerror', (e) => pageErrors.push(String(e)));
// The 422 replies to the malformed drops below are expected; Chromium logs every 4xx reply.
page.on('console', (m) => m.type() === 'error' && !m.text().includes('status of 422') && pageErrors.push(m.text()));

try {
  page.setDefaultTimeout(180000);  // one software-rendered frame can take many seconds
  const first = galleryCases()[0];
  await page.goto(`${url}?example=${first.file}&w=${first.w}&h=${first.h}&scale=${first.scale}`);
  await page.evaluate(() => window.lcsnEditor.ready);
  console.log(`editor ready in ${((Date.now() - t0) / 1000).toFixed(1)} s (${url})`);

  // 1. Every example against lcsn render.
  for (const c of galleryCases()) {
    await setView(page, c);
    await loadExampleViaUi(page, c.file);
    const web = await screenshot(page, c.name);
    const cpu = cpuRender(path.join(EXAMPLES, c.file), c, c.name);
    const d = compare(cpu, web);
    check(withinTolerance(d) && web.width === c.w && web.height === c.h, `parity ${c.name} ${c.w}x${c.h} scale ${c.scale}`, d);
  }

  // 2. Drag the Gaussian of fig1a: the image moves with it.
  const view1 = { w: SIDE, h: SIDE, scale: 1 / 64 };
  await loadExampleViaUi(page, 'fig1a-gaussian-noise.lcsn.json');  // first: fig8 at a new view is slow
  await setView(page, view1);
  const before = await screenshot(page, 'drag-before');
  const c0 = await page.evaluate(() => window.lcsnEditor.state().asset.layers[0].kernels[0].gaussians[0].center);
  const start = await page.evaluate(() => window.lcsnEditor.handle(0, 'center'));
  // A tiny preview target: whatever this machine's speed, the drag preview is the narrowest allowed.
  await page.evaluate(() => window.lcsnEditor.setBudget({ previewMs: 0.01 }));
  await page.mouse.move(start.x, start.y);
  await page.mouse.down();
  for (let k = 1; k <= 6; ++k) await page.mouse.move(start.x + 6 * k, start.y + 3 * k);
  await page.evaluate(() => window.lcsnEditor.idle());
  const dragJob = await page.evaluate(() => ({ ...window.lcsnEditor.jobs().at(-1), dragging: window.lcsnEditor.state().dragging }));
  const preview = { dragging: dragJob.dragging, preview: dragJob.preview, coarse: dragJob.coarse, tiles: dragJob.tilesTotal, done: dragJob.doneAt !== null };
  check(preview.dragging && preview.preview && preview.coarse.width === 32 && preview.coarse.height === 32 && preview.tiles === 0 && preview.done,
    'while dragging: only a coarse preview, at the minimum width for a tiny time target', preview);
  await page.evaluate(() => window.lcsnEditor.setBudget({ previewMs: 50 }));
  await page.mouse.up();
  const after = await screenshot(page, 'drag-after');
  const c1 = await page.evaluate(() => window.lcsnEditor.state().asset.layers[0].kernels[0].gaussians[0].center);
  const shift = [0, 1].map((a) => (c1[a] - c0[a]) / view1.scale);  // cell_size 1: pixels
  const integral = shift.every((s) => Math.abs(s - Math.round(s)) < 1e-9);
  check(shift[0] > 0 && shift[1] > 0 && integral, 'drag moved the centre right and down by whole pixels', { c0, c1, shift });
  const [sx, sy] = shift.map(Math.round);
  const moved = compare(before, after, sx, sy), unmoved = compare(before, after);
  check(withinTolerance(moved), `image translated by (${sx}, ${sy}) px`, moved);
  check(unmoved.mean > 5, 'and differs from the unmoved image', unmoved);
  const fig1aAfter = cpuRender(await saveAndRead(page, 'fig1a-moved'), view1, 'drag-saved');
  check(withinTolerance(compare(fig1aAfter, after)), 'saved drag result renders like the view (lcsn render)', compare(fig1aAfter, after));

  // 3. Density period 2 -> 4 on fig3c (shapes stay in [0, 2] cells of each period).
  const view3 = { w: SIDE, h: SIDE, scale: 4 / SIDE };  // 4 cells across
  await setView(page, view3);
  await loadExampleViaUi(page, 'fig3c-regular.lcsn.json');
  const p2 = await screenshot(page, 'period-2');
  await page.fill('input[name="period-x"]', '4');
  await page.fill('input[name="period-y"]', '4');
  const p4 = await screenshot(page, 'period-4');
  const cellOf = (px) => ((px + 0.5) * view3.scale) % 4;
  // Cells in [2.1, 3.9] of a 4-cell period are beyond every shape plus the spots' reach (0.26 cells).
  const empty = (x, y) => { const cx = cellOf(x), cy = cellOf(y); return (cx > 2.1 && cx < 3.9) || (cy > 2.1 && cy < 3.9); };
  const full = (x, y) => cellOf(x) < 2 && cellOf(y) < 2;
  const s2 = stats(p2, empty), s4 = stats(p4, empty), s4full = stats(p4, full);
  check(s2.std > 5, 'period 2: spots everywhere (region later emptied)', s2);
  check(s4.std <= 0.5, 'period 4: flat where no shape lies', s4);
  check(s4full.std > 5, 'period 4: spots where the shapes are', s4full);

  // 4. Save, render the saved file on the CPU, load it again.
  const saved = await saveAndRead(page, 'fig3c-period4');
  const savedAsset = JSON.parse(fs.readFileSync(saved, 'utf8'));
  check(JSON.stringify(savedAsset.layers[0].density.period) === '[4,4]', 'saved file has the new period', savedAsset.layers[0].density.period);
  const cpu4 = cpuRender(saved, view3, 'period-4-saved');
  check(withinTolerance(compare(cpu4, p4)), 'lcsn render of the saved file equals the view', compare(cpu4, p4));
  await loadExampleViaUi(page, 'fig1a-gaussian-noise.lcsn.json');
  await page.setInputFiles('#open', saved);
  await page.waitForFunction((f) => window.lcsnEditor.state().file === f, path.basename(saved));
  const reloaded = await screenshot(page, 'period-4-reloaded');
  check(compare(p4, reloaded).max === 0, 'reloaded file gives the same image, byte for byte', compare(p4, reloaded));

  // 5. Malformed files dropped on the page.
  const bad = '{"format": "lcsn", "version": 1, "layers": [{"type": "spot", "kernels": [{"gaussians": [{"sigma": [-2, 0.2]}]}]}]}';
  await drop(page, 'bad.lcsn.json', bad);
  const err1 = await page.evaluate(() => window.lcsnEditor.error());
  check(err1 === 'bad.lcsn.json: layers[0].kernels[0].gaussians[0].sigma[0]: -2 must be > 0', 'validation error shown', err1);
  await drop(page, 'broken.lcsn.json', '{"format": "lcsn",\n "version": 1,\n "layers": [,]}');
  const err2 = await page.evaluate(() => window.lcsnEditor.error());
  check(err2.startsWith('broken.lcsn.json: invalid JSON: parse error at line 3'), 'JSON syntax error shown with its line', err2);
  const still = await screenshot(page, 'after-bad-drop');
  check(compare(p4, still).max === 0 && (await page.evaluate(() => window.lcsnEditor.state().file)) === path.basename(saved),
    'the asset and image stay after a bad drop', compare(p4, still));
  await loadExampleViaUi(page, 'fig2b-three-gaussian-spot.lcsn.json');
  const fig2b = await screenshot(page, 'after-bad-drop-load');
  const cpu2b = cpuRender(path.join(EXAMPLES, 'fig2b-three-gaussian-spot.lcsn.json'), view3, 'after-bad-drop-load');
  check(withinTolerance(compare(cpu2b, fig2b)) && (await page.evaluate(() => window.lcsnEditor.error())) === '',
    'the page keeps working: next load renders and clears the error', compare(cpu2b, fig2b));

  // 6. Progressive drawing, and an edit cancelling the refinement in flight (fig6 at 256 x 256, a
  //    full image dearer than the coarse image's target). Budget 0 ms per frame and 32 x 32 tiles:
  //    one tile per frame, 64 frames (> 1 s) of refinement, so that the second edit's pack request
  //    arrives while the first edit's refinement is under way, however fast this machine is.
  const view6 = { w: 256, h: 256, scale: 1 / 48 };
  const budget = await page.evaluate(() => ({ ...window.lcsnEditor.setBudget({}) }));
  await setView(page, view6);
  await loadExampleViaUi(page, 'fig6-fabric-weave.lcsn.json');
  await page.evaluate(() => window.lcsnEditor.setBudget({ frameMs: 0, maxTile: 32 }));
  const gen0 = await page.evaluate(() => window.lcsnEditor.jobs().at(-1).gen);
  await page.fill('input[name="layer-0-weight"]', '0.5');
  const cancelledGen = await (await page.waitForFunction((g) => {
    const j = window.lcsnEditor.jobs().at(-1);
    return j.gen > g && j.tilesDrawn >= 1 && j.doneAt === null && j.gen;
  }, gen0)).jsonValue();
  await page.fill('input[name="layer-0-weight"]', '0.8');
  const final = await screenshot(page, 'progressive-final');
  await page.evaluate((b) => window.lcsnEditor.setBudget(b), budget);
  const jobs6 = await page.evaluate(() => window.lcsnEditor.jobs());
  const a = jobs6.find((j) => j.gen === cancelledGen), b = jobs6.at(-1);
  const summary = (j) => ({ gen: j.gen, coarse: j.coarse, tiles: `${j.tilesDrawn}/${j.tilesTotal}`, coarseMs: j.coarseAt - j.startedAt,
    doneMs: j.doneAt && j.doneAt - j.startedAt, cancelled: j.cancelledAt !== null });
  check(a.cancelledAt !== null && a.doneAt === null && a.tilesDrawn < a.tilesTotal && b.gen > a.gen,
    'an edit during refinement cancels it', summary(a));
  check(b.coarse.width < view6.w && b.coarseAt < b.doneAt && b.tilesTotal > 1 && b.tilesDrawn === b.tilesTotal && b.cancelledAt === null,
    'the latest edit: coarse image first, then every full-resolution tile', summary(b));
  const saved6 = await saveAndRead(page, 'fig6-weight');
  const weight = JSON.parse(fs.readFileSync(saved6, 'utf8')).layers[0].weight;
  const cpu6 = cpuRender(saved6, view6, 'progressive-final');
  check(weight === 0.8 && withinTolerance(compare(cpu6, final)), 'the final image is the latest asset\'s lcsn render', { weight, ...compare(cpu6, final) });

  // 7. The mesh view's baked texture (16 texels per unit here, to keep the bake short), to half-float
  //    precision. Filter on (the default): each mip level with square texels (128 x 64 down to
  //    2 x 1) is lcsn render --filter of the mesh's 8 x 4 units at that level's texel. Filter off:
  //    level 0 alone, lcsn render's values. The mesh is drawn both ways.
  //    Each level: every pixel within one 8-bit step of the CPU's (a half-float value rounds to the
  //    other side of an 8-bit step now and then: about 2% of pixels). The share of such pixels, at most
  //    5%, is checked over all the levels pooled: a level of 8 or 2 pixels cannot hold 5% of one pixel,
  //    and one flip there is the same rounding (seen on level 5 when the cell stream changed).
  const bakeMatches = (baked, view, tag) => {
    const bytes = { width: view.w, height: view.h, data: Uint8Array.from(baked, (v) => Math.round(Math.min(1, Math.max(0, v)) * 255)) };
    const d = compare(cpuRender(saved6, view, tag), bytes);
    return { ok: d.max <= 1, d };
  };
  await page.evaluate(() => window.lcsnEditor.setBakeResolution(16));
  await page.click('input[name="mode"][value="mesh"]');
  await page.evaluate(() => window.lcsnEditor.idle());
  const filteredJob = await page.evaluate(() => window.lcsnEditor.jobs().at(-1));
  const levels = [];
  for (let level = 0; level < filteredJob.levels; ++level) {
    const view = { w: 128 >> level, h: 64 >> level, scale: (1 / 16) * 2 ** level, filter: true };
    const m = bakeMatches(await page.evaluate((k) => window.lcsnEditor.readBake(k), level), view, `bake-filtered-${level}`);
    levels.push({ level, size: `${view.w}x${view.h}`, ok: m.ok, max: m.d.max, differing: m.d.differing, pixels: m.d.pixels });
  }
  const differingAll = levels.reduce((n, l) => n + l.differing, 0), pixelsAll = levels.reduce((n, l) => n + l.pixels, 0);
  check(filteredJob.kind === 'bake' && filteredJob.filtered && filteredJob.doneAt !== null && filteredJob.levels === 7
    && filteredJob.levelsDone === 7 && levels.every((l) => l.ok) && differingAll <= 0.05 * pixelsAll,
    'mesh view, filter on: every mip level is lcsn render --filter of the mesh region at its texel',
    { tiles: filteredJob.tilesTotal, differing: `${differingAll}/${pixelsAll}`, levels });
  const filteredShot = decodeGrey(await page.screenshot({ clip: await page.locator('#view').boundingBox() }));
  const filteredStats = stats(filteredShot, () => true);
  check(filteredStats.std > 5, 'mesh view, filter on: the textured mesh is drawn', filteredStats);

  await page.click('#view-filter');
  await page.evaluate(() => window.lcsnEditor.idle());
  const bakeJob = await page.evaluate(() => window.lcsnEditor.jobs().at(-1));
  const unfiltered = bakeMatches(await page.evaluate(() => window.lcsnEditor.readBake(0)), { w: 128, h: 64, scale: 1 / 16 }, 'bake');
  check(bakeJob.kind === 'bake' && !bakeJob.filtered && bakeJob.levels === 1 && bakeJob.doneAt !== null && unfiltered.ok
    && unfiltered.d.differing <= 0.05 * unfiltered.d.pixels,
    'mesh view, filter off: the baked texture is lcsn render of the mesh region', { tiles: bakeJob.tilesTotal, ...unfiltered.d });
  const meshShot = decodeGrey(await page.screenshot({ clip: await page.locator('#view').boundingBox() }));
  const meshStats = stats(meshShot, () => true);
  const modes = compare(filteredShot, meshShot);
  check(meshStats.std > 5 && modes.differing > 0, 'mesh view, filter off: the mesh is drawn, differently from the filtered one',
    { ...meshStats, differingFromFiltered: modes.differing });
  await page.click('#view-filter');
  await page.click('input[name="mode"][value="plane"]');

  check(pageErrors.length === 0, 'no errors in the page console', pageErrors);

  // 7. Time to the coarse and to the full image, the longest frame, drag steps (fig6, 1200 x 1200).
  if (PERF) await perf(page);
  if (SHOT) await docScreenshot(page, SHOT);
} catch (e) {
  check(false, `exception: ${e.stack || e}`);
} finally {
  await context.close();
  server.kill('SIGINT');
  fs.rmSync(profile, { recursive: true, force: true });
}
const serverExit = await new Promise((r) => (server.exitCode !== null ? r(server.exitCode) : server.on('exit', (code) => r(code))));
check(serverExit === 0, 'lcsn serve stopped cleanly on SIGINT', { exit: serverExit });
console.log(`${failures ? 'FAILED' : 'OK'}: ${failures} failure(s) in ${((Date.now() - t0) / 1000).toFixed(1)} s; images in ${OUT}`);
process.exit(failures ? 1 : 0);

// Clicks Save and returns the path of the downloaded file.
async function saveAndRead(pg, tag) {
  const [download] = await Promise.all([pg.waitForEvent('download'), pg.click('#save')]);
  const file = path.join(OUT, `${tag}.lcsn.json`);
  await download.saveAs(file);
  return file;
}

// Drops a file with this text on the page, as a file manager would.
async function drop(pg, name, text) {
  const loads = await pg.evaluate(() => window.lcsnEditor.state().loads);
  await pg.evaluate(([n, t]) => {
    const dt = new DataTransfer();
    dt.items.add(new File([t], n, { type: 'application/json' }));
    document.getElementById('view').dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true, cancelable: true }));
  }, [name, text]);
  await pg.waitForFunction((n) => window.lcsnEditor.state().loads > n, loads);
  await pg.evaluate(() => window.lcsnEditor.idle());
}

async function perf(pg) {
  await loadExampleViaUi(pg, 'fig6-fabric-weave.lcsn.json');
  // The page's own view of blocking: gaps between animation frames, and long tasks (> 50 ms).
  await pg.evaluate(() => {
    const m = window.lcsnPerf = { gaps: [], longTasks: [] };
    new PerformanceObserver((l) => l.getEntries().forEach((e) => m.longTasks.push(e.duration))).observe({ type: 'longtask' });
    let last = performance.now();
    const tick = (t) => { m.gaps.push(t - last); last = t; requestAnimationFrame(tick); };
    requestAnimationFrame(tick);
  });
  const tView = Date.now();
  await setView(pg, { w: 1200, h: 1200, scale: 1 / 48 });
  const wall = (Date.now() - tView) / 1000;
  const job = await pg.evaluate(() => window.lcsnEditor.jobs().at(-1));
  const blocking = await pg.evaluate(() => {
    const m = window.lcsnPerf, g = [...m.gaps].sort((x, y) => x - y);
    const r = { frames: g.length, median_gap_ms: g[g.length >> 1], max_gap_ms: g.at(-1), long_tasks: m.longTasks.length,
      longest_task_ms: Math.max(0, ...m.longTasks) };
    m.gaps.length = 0; m.longTasks.length = 0;
    return r;
  });
  const full = { coarse: job.coarse, first_image_ms: job.coarseAt - job.startedAt, full_image_ms: job.doneAt - job.startedAt,
    wall_s: wall, tile: job.tile, tiles: job.tilesTotal, frames: job.frames, tile_ms_total: job.tileMs, longest_frame_work_ms: job.maxFrameMs, ...blocking };
  // Drag steps: mouse move on the kernel handle to the coarse preview on screen (pack request included).
  const start = await pg.evaluate(() => window.lcsnEditor.handle(0, 'center'));
  await pg.mouse.move(start.x, start.y);
  await pg.mouse.down();
  const steps = [];
  for (let k = 1; k <= 8; ++k) {
    const t = Date.now();
    await pg.mouse.move(start.x + 3 * k, start.y + 2 * k);
    await pg.evaluate(() => window.lcsnEditor.idle());
    const j = await pg.evaluate(() => window.lcsnEditor.jobs().at(-1));
    steps.push({ step_ms: Date.now() - t, coarse: `${j.coarse.width}x${j.coarse.height}`, draw_ms: +(j.coarseAt - j.startedAt).toFixed(1) });
  }
  await pg.mouse.up();  // starts a full refinement, which the test does not wait for
  const renderer = await pg.evaluate(() => {
    const gl = document.createElement('canvas').getContext('webgl2');
    const ext = gl.getExtension('WEBGL_debug_renderer_info');
    return ext ? gl.getParameter(ext.UNMASKED_RENDERER_WEBGL) : gl.getParameter(gl.RENDERER);
  });
  console.log(`PERF ${JSON.stringify({ asset: 'fig6-fabric-weave', size: '1200x1200', full, drag_steps: steps, renderer })}`);
  await pg.evaluate(() => window.lcsnEditor.idle());
  console.log(`PERF ${JSON.stringify({ asset: 'fig6-fabric-weave', mesh_bake: await bakeTimes(pg), renderer })}`);
}

// The mesh view's bake at 32 texels per unit (256 x 128; the default, 128, has 16 times the texels
// of level 0: on SwiftShader its filtered chain takes many minutes), filter on (every mip level,
// lcsn_eval_filtered) and off (level 0, lcsn_eval): time from the switch to the mesh view (or the
// switch of the filter) to the whole bake, tiles and frames.
async function bakeTimes(pg) {
  const times = {};
  const oneBake = async (what) => {
    await pg.evaluate(() => window.lcsnEditor.idle());
    const j = await pg.evaluate(() => window.lcsnEditor.jobs().at(-1));
    times[what] = { levels: j.levels, full_bake_ms: j.doneAt - j.startedAt, first_image_ms: j.coarseAt - j.startedAt,
      tiles: j.tilesTotal, frames: j.frames, longest_frame_work_ms: j.maxFrameMs };
  };
  await pg.evaluate(() => window.lcsnEditor.setBakeResolution(32));
  if (!(await pg.isChecked('#view-filter'))) await pg.click('#view-filter');
  await pg.click('input[name="mode"][value="mesh"]');
  await oneBake('filtered');
  await pg.click('#view-filter');
  await oneBake('unfiltered');
  await pg.click('#view-filter');
  await pg.click('input[name="mode"][value="plane"]');
  return times;
}

// The editor as a user first sees it (fig6, the default 512 x 512 view) on a 1200 x 800 page.
async function docScreenshot(pg, file) {
  await pg.setViewportSize({ width: 1200, height: 800 });
  await pg.goto(`${url}?example=fig6-fabric-weave.lcsn.json`);  // a fresh page: the asset as stored
  await pg.evaluate(() => window.lcsnEditor.ready);
  await pg.evaluate(() => window.lcsnEditor.idle());
  await pg.screenshot({ path: file });
  console.log(`screenshot ${file}`);
}
