// The page's frames per second while orbiting a volume, as a user drags it: headless Chromium
// without a GPU (the WebAssembly backend), the CT head's skin by default, a scripted drag that
// sweeps the azimuth back and forth (0.4 degrees a pixel, a pointer move every 8 ms) for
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
// Each frame drawn while dragging, as the page counts it (canvas.dataset.dragFrames), with its
// size and time, collected in the page so that the drag loop only moves the mouse.
await page.evaluate(() => {
  const c = document.getElementById("canvas");
  window.orbitFrames = [];
  new MutationObserver(() => {
    const f = window.isocastPage.lastFrame;
    if (f && f.interactive)
      window.orbitFrames.push({width: f.width, height: f.height, ms: f.stats.time_ms,
                               method: f.stats.method, n: f.stats.n});
  }).observe(c, {attributes: true, attributeFilter: ["data-drag-frames"]});
});
for (let run = 0; run < runs; ++run) {
  await page.evaluate(() => (window.orbitFrames = []));
  await page.mouse.move(x, y);
  await page.mouse.down();
  // The moves are dispatched in the page, as fast as a pointer sends them (every 8 ms), with the
  // pressed mouse's pointer id: the page's handlers take them as the drag's.
  const start = Date.now();
  const events = await page.evaluate((x, y, ms) => new Promise((done) => {
    const c = document.getElementById("canvas"), t0 = performance.now();
    let n = 0;
    const timer = setInterval(() => {
      const t = performance.now() - t0;
      if (t >= ms) {
        clearInterval(timer);
        done(n);
        return;
      }
      // +-300 px: the azimuth sweeps +-120 degrees every 4 s
      c.dispatchEvent(new PointerEvent("pointermove", {
        pointerId: 1, pointerType: "mouse", isPrimary: true, buttons: 1, bubbles: true,
        clientX: x + 300 * Math.sin((2 * Math.PI * t) / 4000), clientY: y}));
      ++n;
    }, 8);
  }), x, y, seconds * 1000);
  const elapsed = (Date.now() - start) / 1000;
  const drawn = await page.evaluate(() => window.orbitFrames);
  await page.mouse.up();
  await settled(page);
  results.push({fps: drawn.length / elapsed, frames: drawn.length, elapsed, events,
                ms: median(drawn.map((f) => f.ms)), drawn: drawn[drawn.length - 1]});
}
const used = await page.evaluate(() => Number(document.getElementById("threads").value));
const last = results[results.length - 1].drawn;
console.log(`Orbiting ${volume.split("/").pop()} (iso ${iso}) on a ${size} canvas, WebAssembly, ` +
            `${used} thread${used > 1 ? "s" : ""}; frames while dragging at ` +
            `${last.width}x${last.height} (${last.method}, n ${last.n} the last):`);
for (const r of results)
  console.log(`  ${r.fps.toFixed(1)} frames per second (${r.frames} in ` +
              `${r.elapsed.toFixed(1)} s, ${(r.events / r.elapsed).toFixed(0)} pointer moves a ` +
              `second), median frame ${r.ms.toFixed(1)} ms`);
console.log(`median of ${runs}: ${median(results.map((r) => r.fps)).toFixed(1)} frames per second`);
await page.close();
server.close();
await browser.close();
