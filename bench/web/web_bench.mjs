// The web benchmark behind docs/benchmarks.md ("In the browser"): the same frames timed by the
// native CLI and by the page in headless Chromium (the WebAssembly module, one thread and two),
// in one run, as ratios; frames per second while dragging at the page's drag resolution; and the
// largest volume the page opens. `node bench/web/web_bench.mjs` after scripts/build.sh and
// scripts/build_web.sh; prints Markdown. ISOCAST_CLI names the native CLI.
import {execFileSync} from "node:child_process";
import {closeSync, mkdtempSync, openSync, readFileSync, writeFileSync, writeSync} from "node:fs";
import {tmpdir} from "node:os";
import {dirname, join} from "node:path";
import {fileURLToPath} from "node:url";

import {choose, frames, launch, openFile, openPage, settled} from "../../tests/web/page_driver.mjs";

const root = join(dirname(fileURLToPath(import.meta.url)), "..", "..");
const cli = process.env.ISOCAST_CLI || join(root, "build", "bin", "isocast");
const dir = mkdtempSync(join(tmpdir(), "isocast-web-bench-"));
const REPS = 5;
const SIZE = 512;
// Built-ins at 128^3 and the CT head where fetched, with their default surfaces; certified
// two-pass, exact, n fixed at 4.
const models = [["builtin:torus", 30, 20], ["builtin:ribs", 30, 20], ["builtin:filaments", 30, 20]];
try {
  readFileSync(join(root, "data", "ct", "cranium.nrrd"), {flag: "r"});
  models.push([join(root, "data", "ct", "cranium.nrrd"), 0, 0]);
} catch {}

const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];

function viewOf(volume, azimuth, elevation) {
  return {format: "isocast-view", version: 1, volume, builtin_size: 128,
          camera: {azimuth, elevation, zoom: 1, fov: 30, orthographic: false, width: SIZE,
                   height: SIZE},
          method: "twopass", n: 4, growth: true, skip: "minmax", certify: true,
          intersect: "exact"};
}

function nativeMs(volume, view, threads) {
  const file = join(dir, "view.json"), stats = join(dir, "stats.json");
  writeFileSync(file, JSON.stringify(view));
  const times = [];
  for (let r = 0; r < REPS; ++r) {
    execFileSync(cli, ["render", "--volume", volume, "--view-file", file, "--threads",
                       String(threads), "--stats", stats, "--out", join(dir, "n.png")]);
    times.push(JSON.parse(readFileSync(stats, "utf8")).time_ms);
  }
  return median(times);
}

async function browserMs(page, threads) {
  await choose(page, "#threads", String(threads));
  const times = [];
  for (let r = 0; r < REPS; ++r) {
    const n = await frames(page);
    await page.evaluate(() => window.isocastPage.render(false));
    await settled(page, n);
    times.push(await page.evaluate(() => window.isocastPage.lastFrame.stats.time_ms));
  }
  return median(times);
}

const browser = await launch();
const rows = [];
for (const [volume, az, el] of models) {
  const view = viewOf(volume, az, el);
  const builtin = volume.startsWith("builtin:");
  const link = "#" + encodeURIComponent(JSON.stringify({view, pan: [0, 0], size: `${SIZE}x${SIZE}`}));
  const {page, server} = await openPage(browser, true, link);
  if (!builtin) await openFile(page, volume);
  const web1 = await browserMs(page, 1), web2 = await browserMs(page, 2);
  await page.close();
  server.close();
  const nat1 = nativeMs(volume, view, 1), nat2 = nativeMs(volume, view, 2);
  rows.push(`| ${builtin ? volume : "CT head (cranium.nrrd)"} | ${nat1.toFixed(1)} | ` +
            `${web1.toFixed(1)} | ${(web1 / nat1).toFixed(2)} | ${nat2.toFixed(1)} | ` +
            `${web2.toFixed(1)} | ${(web2 / nat2).toFixed(2)} |`);
}
console.log(`Frames of ${SIZE}x${SIZE}, certified two-pass, exact, n 4, the median of ${REPS}; ` +
            "native: `isocast render --view-file` (GCC -O3), web: the page's worker in headless " +
            "Chromium (emscripten -O3).\n");
console.log("| volume | native 1 thread ms | web 1 thread ms | web/native | native 2 threads ms | " +
            "web 2 threads ms | web/native |\n|---|---|---|---|---|---|---|");
console.log(rows.join("\n"));

// Dragging: the page at 768x768, orbiting for 4 s; frames drawn at 1/3 resolution a second.
{
  const view = viewOf("builtin:torus", 30, 20);
  const link = "#" + encodeURIComponent(JSON.stringify({view, pan: [0, 0], size: "768x768"}));
  const {page, server} = await openPage(browser, true, link);
  const box = await (await page.$("#canvas")).boundingBox();
  const x = box.x + box.width / 2, y = box.y + box.height / 2;
  const before = await page.$eval("#canvas", (c) => Number(c.dataset.dragFrames || 0));
  await page.mouse.move(x, y);
  await page.mouse.down();
  const start = Date.now();
  for (let i = 0; Date.now() - start < 4000; ++i) {
    await page.mouse.move(x + 60 * Math.sin(i / 10), y + 20 * Math.cos(i / 10));
    await new Promise((r) => setTimeout(r, 16));
  }
  const seconds = (Date.now() - start) / 1000;
  const drawn = (await page.$eval("#canvas", (c) => Number(c.dataset.dragFrames))) - before;
  await page.mouse.up();
  console.log(`\nDragging builtin:torus on a 768x768 canvas (frames at 256x256, 1/3), ` +
              `${(await page.evaluate(() => window.isocastPage.ready.threads))} threads: ` +
              `${(drawn / seconds).toFixed(1)} frames per second.`);
  await page.close();
  server.close();
}

// The largest volume: uint8 NRRDs of N^3 voxels (a blob in a zero background), opened by file.
{
  const {page, server} = await openPage(browser, true);
  for (const n of [1024, 1216, 1240, 1290]) {
    const file = join(dir, `big${n}.nrrd`);
    const fd = openSync(file, "w");
    writeSync(fd, `NRRD0004\ntype: uint8\ndimension: 3\nsizes: ${n} ${n} ${n}\nencoding: raw\n\n`);
    const slice = Buffer.alloc(n * n);
    for (let k = 0; k < n; ++k) {
      slice.fill(0);
      const a = Math.floor(n * 3 / 8), b = Math.floor(n * 5 / 8);
      if (k >= a && k < b)
        for (let j = a; j < b; ++j) slice.fill(200, j * n + a, j * n + b);
      writeSync(fd, slice);
    }
    closeSync(fd);
    await page.evaluate(() => (document.getElementById("message").hidden = true));
    const n0 = await frames(page);
    const start = Date.now();
    await (await page.$("#file")).uploadFile(file);
    const outcome = await page.waitForFunction((f) => {
      const m = document.getElementById("message");
      if (!m.hidden) return {error: m.textContent};
      const s = window.isocastPage;
      return Number(document.getElementById("canvas").dataset.frames) > f && !s.inFlight &&
             s.lastFrame && !s.lastFrame.interactive && {ms: s.lastFrame.stats.time_ms};
    }, {timeout: 600000, polling: 500}, n0).then((h) => h.jsonValue());
    console.log(`\n${n}^3 uint8 (${(n ** 3 / 2 ** 30).toFixed(2)} GiB): ` +
                (outcome.error ? `refused: "${outcome.error}"`
                               : `opened and drawn in ${((Date.now() - start) / 1000).toFixed(1)} s ` +
                                 `(the frame ${outcome.ms.toFixed(0)} ms)`));
    execFileSync("rm", ["-f", file]);
  }
  await page.close();
  server.close();
}
await browser.close();
