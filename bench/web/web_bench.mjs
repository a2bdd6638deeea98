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

import {choose, frames, launch, openFile, openPage} from "../../tests/web/page_driver.mjs";

const root = join(dirname(fileURLToPath(import.meta.url)), "..", "..");
const cli = process.env.ISOCAST_CLI || join(root, "build", "bin", "isocast");
const dir = mkdtempSync(join(tmpdir(), "isocast-web-bench-"));
const REPS = 7;  // rounds of one native frame and BURST web frames
const BURST = 3;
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

// One native frame: `isocast render --view-file`, a process's first frame, without the min-max
// pyramid's build (the page builds it once, when it opens the volume).
function nativeMs(file, volume, threads) {
  const stats = join(dir, "stats.json");
  execFileSync(cli, ["render", "--volume", volume, "--view-file", file, "--threads",
                     String(threads), "--stats", stats, "--out", join(dir, "n.png")]);
  const s = JSON.parse(readFileSync(stats, "utf8"));
  return s.time_ms - s.skip_build_ms;
}

// The page's frames: BURST of them asked for and awaited inside the page, one after another, as
// the page renders while the view moves; their median. One DevTools call for all of them: on
// this 2-core machine the browser's work for the calls and polls of a frame took a fifth of a
// core from the frame's threads.
async function browserMs(page) {
  const times = await page.evaluate(async (burst) => {
    const s = window.isocastPage, canvas = document.getElementById("canvas");
    const times = [];
    for (let r = 0; r < burst; ++r) {
      const before = Number(canvas.dataset.frames);
      await new Promise((resolve, reject) => {
        const timer = setTimeout(() => reject(new Error("no frame in 120 s")), 120000);
        const observer = new MutationObserver(() => {
          if (Number(canvas.dataset.frames) > before && !s.inFlight && !s.wanted &&
              s.lastFrame && !s.lastFrame.interactive) {
            observer.disconnect();
            clearTimeout(timer);
            resolve();
          }
        });
        observer.observe(canvas, {attributes: true, attributeFilter: ["data-frames"]});
        s.render(false);
      });
      times.push(s.lastFrame.stats.time_ms);
    }
    return times;
  }, BURST);
  return median(times);
}

// Native and web frames in alternating rounds, so that both see the shared machine at the same
// speed: the medians of the rounds' times and of their ratios.
async function compare(page, file, volume, threads) {
  await choose(page, "#threads", String(threads));
  const nat = [], web = [], ratio = [];
  for (let r = 0; r < REPS; ++r) {
    nat.push(nativeMs(file, volume, threads));
    web.push(await browserMs(page));
    ratio.push(web[r] / nat[r]);
  }
  return {nat: median(nat), web: median(web), ratio: median(ratio)};
}

const browser = await launch();
const rows = [];
for (const [volume, az, el] of models) {
  const view = viewOf(volume, az, el);
  const builtin = volume.startsWith("builtin:");
  const link = "#" + encodeURIComponent(JSON.stringify({view, pan: [0, 0], size: `${SIZE}x${SIZE}`}));
  const {page, server} = await openPage(browser, true, link);
  if (!builtin) await openFile(page, volume);
  const file = join(dir, "view.json");
  writeFileSync(file, JSON.stringify(view));
  const one = await compare(page, file, volume, 1), two = await compare(page, file, volume, 2);
  await page.close();
  server.close();
  rows.push(`| ${builtin ? volume : "CT head (cranium.nrrd)"} | ${one.nat.toFixed(1)} | ` +
            `${one.web.toFixed(1)} | ${one.ratio.toFixed(2)} | ${two.nat.toFixed(1)} | ` +
            `${two.web.toFixed(1)} | ${two.ratio.toFixed(2)} |`);
}
console.log(`Frames of ${SIZE}x${SIZE}, certified two-pass, exact, n 4; ${REPS} alternating ` +
            "rounds, the medians of their times and of their ratios; native: `isocast render " +
            "--view-file` (GCC -O3), a process's first frame, `time_ms` less the pyramid's build; " +
            `web: the page's worker in headless Chromium (emscripten -O3), the median of ${BURST} ` +
            "frames one after another.\n");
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
