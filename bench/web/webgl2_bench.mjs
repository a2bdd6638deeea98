// The WebGL2 backend against WebAssembly on the same frames (docs/benchmarks.md, "WebGL2 in
// the browser"): the page in headless Chromium, each frame drawn with ?backend=webgl2 and with
// ?backend=wasm (one thread, so the CPU side is the module's single-thread build), the median
// of REPS frames' time_ms and, for WebGL2, its per-pass times. `node bench/web/webgl2_bench.mjs
// [--size N] [--gpu]` after scripts/build_web.sh; prints Markdown. Without --gpu the browser
// runs SwiftShader (a correctness platform: the figures say how slow software WebGL2 is, not how
// fast a GPU is); with --gpu it takes the machine's GPU (Chromium's default ANGLE backend).
import {existsSync} from "node:fs";
import {dirname, join} from "node:path";
import {fileURLToPath} from "node:url";

import {frames, launch, openFile, openPage, settled, SWIFTSHADER}
  from "../../tests/web/page_driver.mjs";

const root = join(dirname(fileURLToPath(import.meta.url)), "..", "..");
const args = process.argv.slice(2);
const SIZE = Number(args[args.indexOf("--size") + 1]) || 256;
const gpu = args.includes("--gpu");
const REPS = 3;
const head = join(root, "data", "ct", "cranium.nrrd");
const volumes = ["builtin:torus", "builtin:ribs", "builtin:filaments"];
if (existsSync(head)) volumes.push(head);
const methods = [
  ["certified two-pass, exact, n 4", {method: "twopass", certify: true, n: 4, intersect: "exact",
                                      skip: "minmax"}],
  ["skipping baseline, exact", {method: "baseline", intersect: "exact", skip: "minmax"}],
  ["two-pass, sampled, n 3", {method: "twopass", certify: false, n: 3, intersect: "sampled",
                              skip: "minmax", growth: false}],
];
const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];

async function timed(page, backend, change) {
  const out = [];
  for (let r = 0; r < REPS + 1; ++r) {  // the first frame compiles and uploads: not counted
    const n = await frames(page);
    await page.evaluate((backend, change, size) => {
      const s = window.isocastPage;
      s.backend = backend;
      s.size = `${size}x${size}`;
      Object.assign(s.view, change);
      s.render(false);
    }, backend, change, SIZE);
    await settled(page, n);
    const f = await page.evaluate(() => {
      const l = window.isocastPage.lastFrame;
      return {backend: l.backend, reason: l.reason, ms: l.stats.time_ms, wall: l.wall,
              p1: l.stats.time_pass1_ms, p2: l.stats.time_pass2_ms, timing: l.timing,
              renderer: l.stats.renderer};
    });
    if (f.backend !== backend) throw new Error(`${backend} asked, ${f.backend} drew: ${f.reason}`);
    if (r > 0) out.push(f);
  }
  const m = median(out.map((f) => f.ms));
  return {ms: m, frame: out.find((f) => f.ms === m)};
}

const browser = await launch(gpu ? [] : SWIFTSHADER);
const rows = [];
let renderer = "";
for (const volume of volumes) {
  const {page, server} = await openPage(browser, false, "?backend=wasm");
  if (volume === head) await openFile(page, head);
  else {
    const n = await frames(page);
    await page.select("#builtin", volume.slice(8));
    await settled(page, n);
  }
  for (const [name, change] of methods) {
    const g = await timed(page, "webgl2", change);
    const w = await timed(page, "wasm", change);
    renderer = g.frame.renderer;
    rows.push(`| ${volume === head ? "CT head" : volume} | ${name} | ${g.ms.toFixed(1)} | ` +
              `${g.frame.p1.toFixed(1)} / ${g.frame.p2.toFixed(1)} (${g.frame.timing}) | ` +
              `${w.ms.toFixed(1)} | ${(g.ms / w.ms).toFixed(2)} |`);
  }
  await page.close();
  server.close();
}
await browser.close();
console.log(`${SIZE}x${SIZE}, the median of ${REPS} frames after a first; ${renderer}; ` +
            "WebAssembly: one thread.\n");
console.log("| volume | method | WebGL2 ms | pass 1 / pass 2 ms | WebAssembly ms | WebGL2/wasm |");
console.log("|---|---|---|---|---|---|");
for (const r of rows) console.log(r);
