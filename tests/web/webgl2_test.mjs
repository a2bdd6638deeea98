// The page's WebGL2 backend (web/src/webgl2/) in Debian's headless Chromium on SwiftShader
// (ANGLE's software Vulkan: WebGL2, MAX_3D_TEXTURE_SIZE 2048, 8 draw buffers): its images
// against the native CPU's of the same view within the native GL parity tolerance (hit/miss
// under 0.05%, colour PSNR over 50 dB: tests/gl_parity_test.cpp) for every method on ribs,
// filaments, torus and the CT head; certified two-pass against its own exact full traversal,
// bricked against unbricked, bit for bit; the stats' backend and reason; on request, the wrong
// pixels against WebAssembly's exact full traversal; drags at full resolution where the GPU
// keeps up (?keepup), else at the drag resolution; a volume over MAX_3D_TEXTURE_SIZE (?max3d) or
// over the GPU's memory, refused with the limit and drawn in WebAssembly; auto's choice on a
// software rasterizer; a lost context, after which the page draws in WebAssembly; and the line
// a page without WebGL2 shows.
// `node --test tests/web/webgl2_test.mjs`; ISOCAST_CLI names the native CLI.
import assert from "node:assert/strict";
import {execFileSync} from "node:child_process";
import {existsSync, mkdtempSync, readFileSync, writeFileSync} from "node:fs";
import {tmpdir} from "node:os";
import {dirname, join} from "node:path";
import {after, before, describe, test} from "node:test";
import {fileURLToPath} from "node:url";

import {decodePng, frames, launch, openFile, openPage, settled, SWIFTSHADER}
    from "./page_driver.mjs";

const root = join(dirname(fileURLToPath(import.meta.url)), "..", "..");
const cli = process.env.ISOCAST_CLI || join(root, "build", "bin", "isocast");
const SIZE = 128;  // small images keep SwiftShader's frames short
const MAX_HIT_MISS = 0.0005, MIN_PSNR = 50;
const head = join(root, "data", "ct", "cranium.nrrd");
const dir = mkdtempSync(join(tmpdir(), "isocast-webgl2-"));
const KEEP_UP = 60000;  // ?keepup=MS of the page under test: any SwiftShader frame keeps up

// Every method the backend draws: certified two-pass, the paper's two-pass (growth off: it runs
// in WebAssembly only), the skipping and the plain baseline; exact and sampled.
const METHODS = [
  {name: "certified two-pass, exact", method: "twopass", certify: true, n: 4},
  {name: "two-pass, exact", method: "twopass", certify: false, n: 3},
  {name: "skipping baseline, exact", method: "baseline", skip: "minmax"},
  {name: "plain baseline, exact", method: "baseline", skip: "none"},
  {name: "certified two-pass, sampled", method: "twopass", certify: true, n: 4,
   intersect: "sampled"},
  {name: "two-pass, sampled", method: "twopass", certify: false, n: 3, intersect: "sampled"},
  {name: "plain baseline, sampled", method: "baseline", skip: "none", intersect: "sampled"},
];

// Draws the page's view with `change` applied at SIZE x SIZE, with "compare" as `compare`;
// the frame the page keeps.
async function draw(page, change = {}, compare = false) {
  const n = await frames(page);
  await page.evaluate((change, size, compare) => {
    const s = window.isocastPage;
    s.size = `${size}x${size}`;
    s.wantLayers = true;
    document.getElementById("compare").checked = compare;
    Object.assign(s.view, {growth: false, skip: "minmax", intersect: "exact"}, change);
    s.render(false);
  }, change, SIZE, compare);
  await settled(page, n);
  return page.evaluate(() => {
    const s = window.isocastPage, c = document.getElementById("canvas");
    return {backend: s.lastFrame.backend, reason: s.lastFrame.reason, view: s.view,
            stats: s.lastFrame.stats, fidelity: s.lastFrame.fidelity, wall: s.lastFrame.wall,
            layers: Array.from(s.lastFrame.layers),
            panel: document.getElementById("stats").textContent,
            pixels: Array.from(c.getContext("2d").getImageData(0, 0, c.width, c.height).data)};
  });
}

// Opens built-in `name` (the page's menu: 128 voxels per axis) and waits for its frame.
async function builtin(page, name) {
  const n = await frames(page);
  await page.select("#builtin", name);
  await settled(page, n);
}

// A drag's first frame after the view at rest (the page's pointer path: render(true)), and the
// frame at rest after it: {drag: {width, backend, drag, panel}, rest}.
async function dragFrame(page) {
  const n = await frames(page);
  await page.evaluate(() => {
    const s = window.isocastPage, panel = document.getElementById("stats");
    window.dragSeen = [];  // each frame as the panel shows it
    if (window.dragWatch) window.dragWatch.disconnect();
    window.dragWatch = new MutationObserver(() => window.dragSeen.push({
      width: s.lastFrame.width, backend: s.lastFrame.backend, drag: s.lastFrame.drag,
      panel: panel.textContent}));
    window.dragWatch.observe(panel, {childList: true, characterData: true});
    s.view.camera.azimuth += 7;
    s.render(true);
  });
  await settled(page, n);
  const seen = await page.evaluate(() => window.dragSeen);
  return {drag: seen.find((f) => f.drag), rest: seen.at(-1)};
}

// The native CLI's frame of the same view on the CPU: RGBA and hit per pixel, row 0 at the top.
function native(volume, view) {
  const file = join(dir, "view.json"), png = join(dir, "native.png"), pfm = join(dir, "d.pfm");
  writeFileSync(file, JSON.stringify(view));
  execFileSync(cli, ["render", "--volume", volume, "--view-file", file, "--size",
                     `${SIZE}x${SIZE}`, "--backend", "cpu", "--out", png, "--depth", pfm],
               {stdio: ["ignore", "ignore", "inherit"]});
  const bytes = readFileSync(pfm);
  let at = 0;
  for (let lines = 0; lines < 3; ++at) if (bytes[at] === 10) ++lines;
  const depth = new Float32Array(bytes.buffer.slice(bytes.byteOffset + at,
                                                    bytes.byteOffset + bytes.length));
  const hits = new Uint8Array(SIZE * SIZE);
  for (let y = 0; y < SIZE; ++y)  // PFM rows go bottom to top
    for (let x = 0; x < SIZE; ++x) hits[y * SIZE + x] = Number.isFinite(depth[(SIZE - 1 - y) *
                                                                               SIZE + x]);
  return {png: readFileSync(png).toString("base64"), hits};
}

// Hit/miss share and colour PSNR (RGB, as compare_frames) of a frame against the CPU's.
async function parity(page, frame, volume) {
  const ref = native(volume, frame.view);
  const rgba = (await decodePng(page, ref.png)).data;
  let hitMiss = 0, sq = 0;
  for (let p = 0; p < SIZE * SIZE; ++p) {
    if ((frame.layers[p] >= 0) !== Boolean(ref.hits[p])) ++hitMiss;
    for (let c = 0; c < 3; ++c) sq += (frame.pixels[4 * p + c] - rgba[4 * p + c]) ** 2;
  }
  const mse = sq / (3 * SIZE * SIZE);
  return {hitMiss: hitMiss / (SIZE * SIZE), psnr: mse > 0 ? 10 * Math.log10(255 * 255 / mse)
                                                           : Infinity,
          hits: frame.layers.filter((l) => l >= 0).length};
}

const differing = (a, b) => a.pixels.filter((v, i) => v !== b.pixels[i]).length;
const figures = [];

describe("the WebGL2 backend on SwiftShader", () => {
  let browser, ctx;
  before(async () => {
    browser = await launch(SWIFTSHADER);
    ctx = await openPage(browser, false, `?backend=webgl2&keepup=${KEEP_UP}`);
  });
  after(async () => {
    if (ctx) {
      await ctx.page.close();
      ctx.server.close();
    }
    if (browser) await browser.close();
    for (const f of figures) console.log(`# ${f}`);
  });

  test("webgl2 draws, and says on what", async () => {
    const f = await draw(ctx.page);
    assert.equal(f.backend, "webgl2", f.reason);
    assert.match(f.reason, /backend=webgl2 asked, on .*SwiftShader/);
    assert.match(f.stats.renderer, /^WebGL2: /);
    assert.equal(f.stats.backend, "webgl2");
    assert.equal(f.stats.backend_reason, f.reason);
    assert.match(await ctx.page.$eval("#stats", (s) => s.textContent), /backend webgl2/);
  });

  const volumes = [["ribs", "builtin:ribs"], ["filaments", "builtin:filaments"],
                   ["torus", "builtin:torus"], ["the CT head", head]];
  for (const [name, volume] of volumes) {
    test(`${name}: every method within the native GL parity tolerance of the CPU`,
         {skip: volume === head && !existsSync(head) && "data/ct/cranium.nrrd is missing"},
         async () => {
      const {page} = ctx;
      if (volume === head) {
        await openFile(page, head);
      } else {
        const n = await frames(page);
        await page.select("#builtin", volume.slice(8));
        await settled(page, n);
      }
      for (const m of METHODS) {
        const {name: what, ...change} = m;
        const f = await draw(page, change);
        assert.equal(f.backend, "webgl2", `${what}: ${f.reason}`);
        const p = await parity(page, f, volume);
        figures.push(`${name}, ${what}: hit/miss ${(100 * p.hitMiss).toFixed(3)}%, PSNR ` +
                     `${p.psnr === Infinity ? "inf" : p.psnr.toFixed(1)} dB, ${p.hits} hits, ` +
                     `${f.stats.time_ms.toFixed(1)} ms`);
        assert.ok(p.hits > 200, `${what}: the surface covers ${p.hits} pixels`);
        assert.ok(p.hitMiss <= MAX_HIT_MISS, `${what}: hit/miss ${p.hitMiss}`);
        assert.ok(p.psnr >= MIN_PSNR, `${what}: PSNR ${p.psnr} dB`);
      }
    });
  }

  test("certified two-pass is WebGL2's own exact full traversal bit for bit", async () => {
    const {page} = ctx;
    const n = await frames(page);
    await page.select("#builtin", "filaments");
    await settled(page, n);
    const full = await draw(page, {method: "baseline", skip: "minmax", intersect: "exact"});
    for (const k of [2, 5, 9]) {
      const f = await draw(page, {method: "twopass", certify: true, n: k});
      assert.equal(f.backend, "webgl2");
      assert.equal(differing(f, full), 0, `n = ${k}`);
    }
  });

  test("bricked equals unbricked, bit for bit", async () => {
    const {page} = ctx;
    const n = await frames(page);
    await page.select("#builtin", "torus");
    await settled(page, n);
    const whole = await draw(page, {method: "twopass", certify: true, n: 3});
    assert.equal(whole.stats.bricks, 1);
    await page.evaluate(() => (window.isocastPage.maxBrick = 40));
    try {
      for (const change of [{method: "twopass", certify: true, n: 3},
                            {method: "baseline", skip: "none", intersect: "sampled"}]) {
        const unbricked = change.intersect ? await (async () => {
          await page.evaluate(() => (window.isocastPage.maxBrick = 0));
          const f = await draw(page, change);
          await page.evaluate(() => (window.isocastPage.maxBrick = 40));
          return f;
        })() : whole;
        const f = await draw(page, change);
        // ceil((128 - 1) / (40 - 1)) = 4 bricks per axis, as native GL splits it
        assert.equal(f.stats.bricks, 64);
        assert.equal(differing(f, unbricked), 0, JSON.stringify(change));
      }
    } finally {
      await page.evaluate(() => (window.isocastPage.maxBrick = 0));
    }
  });

  test("on request, a frame's wrong pixels against WebAssembly's exact full traversal",
       async () => {
    const {page} = ctx;
    await builtin(page, "filaments");
    const certified = {method: "twopass", certify: true, n: 4};
    assert.equal((await draw(page, certified)).fidelity, undefined, "compared unasked");
    const exact = await draw(page, certified, true);
    assert.equal(exact.backend, "webgl2", exact.reason);
    const sampled = await draw(page, {method: "baseline", skip: "none", intersect: "sampled"},
                               true);
    assert.equal(sampled.backend, "webgl2", sampled.reason);
    for (const [what, f] of [["certified two-pass, exact", exact], ["baseline, sampled", sampled]])
      figures.push(`filaments, ${what}, against the exact full traversal: ` +
                   `${f.fidelity.wrong_pixels} wrong pixels (hit/miss ` +
                   `${f.fidelity.hit_miss_mismatch}, depth ${f.fidelity.depth_mismatch}, colour ` +
                   `over 2: ${f.fidelity.pixels_over_2})`);
    assert.equal(exact.fidelity.pixels, SIZE * SIZE);
    // WebGL2's exact frames are the CPU's up to float rounding (the parity tolerance)
    assert.ok(exact.fidelity.wrong_pixels <= MAX_HIT_MISS * SIZE * SIZE,
              `${exact.fidelity.wrong_pixels} wrong pixels`);
    assert.match(exact.panel, new RegExp(`\\nwrong pixels ${exact.fidelity.wrong_pixels} of ` +
                                         `${SIZE * SIZE} against the exact surface`));
    // The count is the GPU frame's: its hits against the native CPU's exact full traversal
    // (WebAssembly's, bit for bit), where sampling steps over the filaments' thin ends.
    const ref = native("builtin:filaments", {...sampled.view, method: "baseline",
                                             intersect: "exact"});
    const hitMiss = sampled.layers.filter((l, p) => (l >= 0) !== Boolean(ref.hits[p])).length;
    assert.ok(hitMiss > 0, "sampling misses none of the exact surface's pixels here");
    assert.equal(sampled.fidelity.hit_miss_mismatch, hitMiss);
    assert.ok(sampled.fidelity.wrong_pixels >= hitMiss);
  });

  test("while the view moves, the GPU draws at full resolution if it keeps up (the panel " +
       "says with which frame time), else at the drag resolution", async () => {
    const {page} = ctx;
    const view = {method: "twopass", certify: true, n: 4};
    const rest = await draw(page, view);
    assert.equal(rest.backend, "webgl2", rest.reason);
    const kept = await dragFrame(page);
    assert.deepEqual([kept.drag.backend, kept.drag.width], ["webgl2", SIZE]);
    assert.ok(kept.drag.panel.includes(
        `${SIZE} x ${SIZE} (dragging at full resolution: the GPU keeps up, its last ` +
        `full-resolution frame ${rest.wall.toFixed(1)} ms, within ${KEEP_UP} ms)`),
              kept.drag.panel);
    assert.equal(kept.rest.drag, null);
    await page.evaluate(() => (window.isocastPage.keepUpMs = 0));  // no frame keeps up
    try {
      const slowRest = await draw(page, view);
      const slow = await dragFrame(page);
      const factor = await page.$eval("#drag-factor", (s) => Number(s.value));
      assert.equal(factor, 3);
      const low = Math.round(SIZE / factor);
      assert.deepEqual([slow.drag.backend, slow.drag.width], ["webgl2", low]);
      assert.ok(slow.drag.panel.includes(
          `${low} x ${low} (dragging at 1/3 resolution: the GPU's last full-resolution frame ` +
          `took ${slowRest.wall.toFixed(1)} ms, over 0 ms)`), slow.drag.panel);
      assert.equal(slow.rest.width, SIZE);
    } finally {
      await page.evaluate((ms) => (window.isocastPage.keepUpMs = ms), KEEP_UP);
    }
  });

  test("a volume over MAX_3D_TEXTURE_SIZE (?max3d) is refused with the limit, and drawn in " +
       "WebAssembly", async () => {
    const small = await openPage(browser, false, "?backend=webgl2&max3d=64");
    try {
      const f = await draw(small.page);  // the torus the page opens, 128 voxels per axis
      assert.equal(f.backend, "wasm");
      // ceil((128 - 1) / (64 - 1)) = 3 bricks per axis of 43 + 1: a 64-voxel atlas holds one
      assert.match(f.reason, new RegExp(
          "^WebGL2 refused the frame: builtin:torus \\(128 x 128 x 128 R\\w+\\) needs 27 " +
          "bricks of 44 x 44 x 44, more than one 3-D texture holds \\(MAX_3D_TEXTURE_SIZE is " +
          "64, lowered by \\?max3d from the GPU's \\d+\\); drawn in WebAssembly$"));
      assert.equal(await small.page.$eval("#message", (m) => m.textContent), f.reason);
      assert.equal(await small.page.$eval("#message", (m) => m.hidden), false);
      assert.equal(f.stats.backend, "cpu");
      const p = await parity(small.page, f, "builtin:torus");
      assert.equal(p.hitMiss, 0);
      assert.equal(p.psnr, Infinity, "WebAssembly draws the CPU's image bit for bit");
      assert.deepEqual(small.errors, []);
    } finally {
      await small.page.close();
      small.server.close();
    }
  });

  test("a volume over the GPU's memory is refused with the limit, once, and drawn in " +
       "WebAssembly", async () => {
    const {page} = ctx;
    const [worker] = page.workers();
    // As a GPU without the memory answers (SwiftShader has the machine's): texStorage3D
    // allocates nothing, and the next getError is GL_OUT_OF_MEMORY.
    await worker.evaluate(() => {
      const proto = WebGL2RenderingContext.prototype;
      self.realGl = {texStorage3D: proto.texStorage3D, getError: proto.getError};
      self.oom = {calls: 0, pending: false};
      proto.texStorage3D = function () {
        ++self.oom.calls;
        self.oom.pending = true;
      };
      proto.getError = function () {
        if (!self.oom.pending) return self.realGl.getError.call(this);
        self.oom.pending = false;
        return this.OUT_OF_MEMORY;
      };
    });
    try {
      await builtin(page, "ribs");
      const f = await draw(page, {method: "twopass", certify: true, n: 3});
      assert.equal(f.backend, "wasm");
      assert.match(f.reason, new RegExp(
          "^WebGL2 refused the frame: builtin:ribs \\(128 x 128 x 128 R\\w+\\) needs " +
          "[\\d.]+ MiB of texture memory, more than the GPU has free \\(GL_OUT_OF_MEMORY\\); " +
          "drawn in WebAssembly$"));
      assert.equal(await page.$eval("#message", (m) => m.textContent), f.reason);
      assert.equal(await page.$eval("#message", (m) => m.hidden), false);
      const again = await draw(page, {method: "baseline", skip: "minmax"});
      assert.deepEqual([again.backend, again.reason], ["wasm", f.reason]);
      assert.equal(await worker.evaluate(() => self.oom.calls), 1,
                   "the refused volume was uploaded again");
      const p = await parity(page, again, "builtin:ribs");
      assert.equal(p.hitMiss, 0);
      assert.equal(p.psnr, Infinity, "WebAssembly draws the CPU's image bit for bit");
    } finally {
      await worker.evaluate(() => {
        Object.assign(WebGL2RenderingContext.prototype, self.realGl);
      });
    }
    await builtin(page, "torus");  // another volume: tried again
    const back = await draw(page);
    assert.equal(back.backend, "webgl2", back.reason);
    assert.equal(await page.$eval("#message", (m) => m.hidden), true);
  });

  test("a lost context is said, and the page goes on in WebAssembly", async () => {
    const {page} = ctx;
    await draw(page, {method: "twopass", certify: true, n: 3});
    await page.evaluate(() => window.isocastPage.loseContext());
    const f = await draw(page, {method: "twopass", certify: true, n: 4});
    assert.equal(f.backend, "wasm");
    assert.match(f.reason, /context was lost/);
    assert.match(await page.$eval("#message", (m) => m.textContent), /context was lost/);
    assert.equal(await page.$eval("#message", (m) => m.hidden), false);
    const again = await draw(page, {method: "baseline", skip: "minmax"});
    assert.equal(again.backend, "wasm");
    const p = await parity(page, again, "builtin:torus");
    assert.equal(p.hitMiss, 0);
    assert.equal(p.psnr, Infinity, "WebAssembly draws the CPU's image bit for bit");
  });

  test("auto takes WebAssembly on a software rasterizer, and says why", async () => {
    const auto = await openPage(browser, false, "?backend=auto");
    try {
      const f = await draw(auto.page);
      assert.equal(f.backend, "wasm");
      assert.match(f.reason, /^auto: WebGL2 here is a software rasterizer \(.*SwiftShader/);
      assert.equal(await auto.page.$eval("#backend", (b) => b.value), "auto");
    } finally {
      await auto.page.close();
      auto.server.close();
    }
  });

  test("no uncaught error on the page", () => assert.deepEqual(ctx.errors, []));
});

// Chromium's switches leave a worker's OffscreenCanvas its WebGL2 (SwiftShader), so the browser
// is made to answer as one without WebGL does: getContext gives null in the worker.
describe("a browser without WebGL2", () => {
  let browser, ctx;
  before(async () => {
    browser = await launch();
    ctx = await openPage(browser, false, "?backend=wasm");
    const [worker] = ctx.page.workers();
    await worker.evaluate(() => (OffscreenCanvas.prototype.getContext = () => null));
    await ctx.page.evaluate(() => (window.isocastPage.backend = "webgl2"));
  });
  after(async () => {
    if (ctx) {
      await ctx.page.close();
      ctx.server.close();
    }
    if (browser) await browser.close();
  });

  test("backend=webgl2: a line says so, and WebAssembly draws the frame", async () => {
    const f = await draw(ctx.page);
    assert.equal(f.backend, "wasm");
    assert.match(f.reason, /^no WebGL2 \(the browser gives no WebGL2 context\): drawn in WebAssembly$/);
    assert.match(await ctx.page.$eval("#message", (m) => m.textContent), /^no WebGL2/);
    assert.equal(await ctx.page.$eval("#message", (m) => m.hidden), false);
    assert.ok(f.layers.filter((l) => l >= 0).length > 200, "the canvas shows no surface");
  });
});
