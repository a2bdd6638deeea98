// The page's frames per second while orbiting a volume, as a user drags it: headless Chromium
// without a GPU (the WebAssembly backend), the CT head's skin by default, a scripted drag that
// sweeps the azimuth back and forth (0.4 degrees a pixel, a pointer event every 16 ms) for
// --seconds. The page draws at 1/3 of its size while the view moves (its "While dragging"
// setting) and at full size once it rests. Prints the frames drawn while dragging per second,
// their size and the median of their frame times (the worker's time_ms).
// Usage: node bench/web/orbit_fps.mjs [--volume FILE] [--iso VALUE] [--size WxH] [--threads N]
//        [--seconds S] [--runs R]   (after scripts/build_web.sh; defaults: data/ct/cranium.nrrd,
//        -400, 768x768, the page's default threads, 6, 3)
import {dirname, join} from "node:path";
import {fileURLToPath} from "node:url";

import {choose, launch, openFile, openPage, settled} from "../../tests/web/page_driver.mjs";

const root = join(dirname(fileURLToPath(import.meta.url)), "..", "..");
const arg = (name, fallback) => {
  const i = process.argv.indexOf(`--${name}`);
  return i > 0 ? process.argv[i + 1] : fallback;
};
const volume = arg("volume", join(root, "data", "ct", "cranium.nrrd"));
const iso = Number(arg("iso", "-400"));
const size = arg("size", "768x768");
const threads = arg("threads", null);
const seconds = Number(arg("seconds", "6"));
const runs = Number(arg("runs", "3"));

const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];

const browser = await launch();
// ?backend=wasm: the WebAssembly backend on pages that have others (ignored by those without).
const {page, server} = await openPage(browser, true, "?backend=wasm");
await openFile(page, volume);
await choose(page, "#size", size);
if (threads) await choose(page, "#threads", threads);
{
  const n = await page.evaluate(() => Number(document.getElementById("canvas").dataset.frames));
  await page.evaluate((iso) => {
    const s = window.isocastPage;
    s.view.surfaces = [{value: iso, color: [0.91, 0.77, 0.66], opacity: 1}];
    s.render(false);
  }, iso);
  await settled(page, n);
}
const box = await (await page.$("#canvas")).boundingBox();
const x = box.x + box.width / 2, y = box.y + box.height / 2;
const results = [];
for (let run = 0; run < runs; ++run) {
  const before = await page.$eval("#canvas", (c) => Number(c.dataset.dragFrames || 0));
  const times = [];
  let seen = before, drawn = null;
  await page.mouse.move(x, y);
  await page.mouse.down();
  const start = Date.now();
  for (let t = 0; (t = Date.now() - start) < seconds * 1000;) {
    // +-300 px: the azimuth sweeps +-120 degrees every 4 s
    await page.mouse.move(x + 300 * Math.sin((2 * Math.PI * t) / 4000), y);
    const f = await page.evaluate(() => {
      const s = window.isocastPage, c = document.getElementById("canvas");
      return {count: Number(c.dataset.dragFrames || 0), frame: s.lastFrame &&
              {interactive: s.lastFrame.interactive, width: s.lastFrame.width,
               height: s.lastFrame.height, ms: s.lastFrame.stats.time_ms,
               method: s.lastFrame.stats.method, n: s.lastFrame.stats.n}};
    });
    if (f.count > seen && f.frame && f.frame.interactive) {
      times.push(f.frame.ms);
      drawn = f.frame;
    }
    seen = f.count;
    await new Promise((r) => setTimeout(r, 16));
  }
  const elapsed = (Date.now() - start) / 1000;
  const frames = (await page.$eval("#canvas", (c) => Number(c.dataset.dragFrames))) - before;
  await page.mouse.up();
  await settled(page);
  results.push({fps: frames / elapsed, frames, elapsed, ms: median(times), drawn});
}
const used = await page.evaluate(() => Number(document.getElementById("threads").value));
const last = results[results.length - 1].drawn;
console.log(`Orbiting ${volume.split("/").pop()} (iso ${iso}) on a ${size} canvas, WebAssembly, ` +
            `${used} thread${used > 1 ? "s" : ""}; frames while dragging at ` +
            `${last.width}x${last.height} (${last.method}, n ${last.n} the last):`);
for (const r of results)
  console.log(`  ${r.fps.toFixed(1)} frames per second (${r.frames} in ${r.elapsed.toFixed(1)} s), ` +
              `median frame ${r.ms.toFixed(1)} ms`);
console.log(`median of ${runs}: ${median(results.map((r) => r.fps)).toFixed(1)} frames per second`);
await page.close();
server.close();
await browser.close();
