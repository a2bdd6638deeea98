// The page in Debian's headless Chromium (page_driver.mjs): open a NIfTI, a NRRD and a
// MetaImage file, and a float32 NIfTI with a NaN and infinities, and compare the canvas with the
// native CLI's PNG of the same view (the page's saved-view JSON through `isocast render
// --view-file`) bit for bit, on the threaded (cross-origin isolated) and the one-thread page;
// drag to orbit, see frames at the drag resolution, then a changed full frame, still the CLI's
// bit for bit; move the isovalue and see the image change; step through a 4-D NIfTI and NRRD,
// each step the CLI's `--time K` frame, ask for a step they lack, play them; open a corrupt, a
// truncated 4-D and an unknown file and see the message. `node --test
// tests/web/browser_test.mjs`; ISOCAST_CLI names the native CLI (default build/bin/isocast), and
// data/mri4d/example4d.nii.gz (scripts/fetch_data.sh) adds a real 4-D scan when it is there.
import assert from "node:assert/strict";
import {execFileSync} from "node:child_process";
import {existsSync, mkdtempSync} from "node:fs";
import {tmpdir} from "node:os";
import {dirname, join, resolve} from "node:path";
import {after, before, describe, test} from "node:test";
import {fileURLToPath} from "node:url";

import {choose, decodePng, frames, launch, nativePng, openFile, openPage, settled, showStep}
  from "./page_driver.mjs";

const root = join(dirname(fileURLToPath(import.meta.url)), "..", "..");
const cli = process.env.ISOCAST_CLI || join(root, "build", "bin", "isocast");
const SIZE = "256x256";
const example4d = join(root, "data", "mri4d", "example4d.nii.gz");
const dir = mkdtempSync(join(tmpdir(), "isocast-web-"));
execFileSync("/usr/bin/python3", [join(root, "tests", "web", "make_fixtures.py"), dir]);

let browser;
before(async () => (browser = await launch()));
after(async () => browser && browser.close());

const pixels = (page) => page.evaluate(() => {
  const c = document.getElementById("canvas");
  return Array.from(c.getContext("2d").getImageData(0, 0, c.width, c.height).data);
});
const share = (a, b) => a.filter((v, i) => v !== b[i]).length / a.length;

// The canvas against the CLI's frame of the page's view of `file` (a path, or a fixture's name)
// and the step the page shows: {pixels, worst} that differ, the PNG decoded by the browser
// without colour management.
async function againstNative(page, file) {
  const {view, info} = await page.evaluate(() => window.isocastPage);
  const png = nativePng(cli, resolve(dir, file), view, SIZE, dir,
                        ["--time", String(info.time_step)]);
  const ref = await decodePng(page, png);
  return page.evaluate((ref) => {
    const c = document.getElementById("canvas");
    if (c.width !== ref.width || c.height !== ref.height)
      return {size: `${c.width}x${c.height} against ${ref.width}x${ref.height}`};
    const a = c.getContext("2d").getImageData(0, 0, c.width, c.height).data;
    const b = ref.data;
    let count = 0, worst = 0;
    for (let i = 0; i < a.length; i += 4) {
      let d = 0;
      for (let k = 0; k < 4; ++k) d = Math.max(d, Math.abs(a[i + k] - b[i + k]));
      if (d) ++count;
      worst = Math.max(worst, d);
    }
    return {pixels: count, worst};
  }, ref);
}

for (const isolated of [true, false]) {
  describe(isolated ? "the threaded page (cross-origin isolated)" : "the one-thread page", () => {
    let ctx;
    before(async () => {
      ctx = await openPage(browser, isolated);
      await choose(ctx.page, "#size", SIZE);
    });
    after(async () => {
      await ctx.page.close();
      ctx.server.close();
    });

    test("runs the module it should", async () => {
      const ready = await ctx.page.evaluate(() => window.isocastPage.ready);
      assert.equal(ready.threaded, isolated);
      assert.equal(ready.threads > 1, isolated);
    });

    for (const file of ["nonfinite.nii.gz", "blobs.nii.gz", "blobs.nrrd", "blobs.mha"]) {
      test(`${file}: the canvas is the native CLI's frame bit for bit`, async () => {
        await openFile(ctx.page, join(dir, file));
        const info = await ctx.page.evaluate(() => window.isocastPage.info);
        assert.equal(info.source, file);
        assert.deepEqual(info.dims, [40, 36, 30]);
        assert.equal(info.time_steps, 1);
        assert.ok(await ctx.page.$eval("#time", (t) => t.hidden), "a time slider for one step");
        // Suggested isovalues to the data's precision: whole for int16, 6 digits for float32.
        const shown = await ctx.page.$$eval("#suggested button",
                                            (bs) => bs.map((b) => b.textContent));
        assert.ok(shown.length > 0, "no suggested isovalue");
        for (const text of shown)
          assert.ok(info.type.startsWith("float") ? String(+Number(text).toPrecision(6)) === text
                                                  : /^-?\d+$/.test(text), `suggested ${text}`);
        assert.ok(await ctx.page.evaluate(() => window.isocastPage.lastFrame.stats.hit_pixels) >
                  2000, "the surface covers too little of the frame to compare");
        assert.deepEqual(await againstNative(ctx.page, file), {pixels: 0, worst: 0});
      });
    }

    test("dragging orbits: drag-resolution frames, then the CLI's new frame", async () => {
      const {page} = ctx;
      const before = await pixels(page), n = await frames(page);
      const box = await (await page.$("#canvas")).boundingBox();
      const x = box.x + box.width / 2, y = box.y + box.height / 2;
      await page.mouse.move(x, y);
      await page.mouse.down();
      for (let i = 1; i <= 10; ++i) await page.mouse.move(x + 8 * i, y + 3 * i);
      await page.mouse.up();
      await settled(page, n);
      assert.ok(await page.$eval("#canvas", (c) => Number(c.dataset.dragFrames)) > 0,
                "no frame at the drag resolution");
      const camera = await page.evaluate(() => window.isocastPage.view.camera);
      assert.notEqual(camera.azimuth, 0);
      assert.notEqual(camera.elevation, 0);
      assert.ok(share(before, await pixels(page)) > 0.01);
      assert.deepEqual(await againstNative(page, "blobs.mha"), {pixels: 0, worst: 0});
    });

    test("moving the isovalue changes the image", async () => {
      const {page} = ctx;
      const before = await pixels(page), n = await frames(page);
      await page.evaluate(() => {
        const field = document.querySelector("#surfaces input[type=number]");
        field.value = String(Number(field.value) * 0.5);
        field.dispatchEvent(new Event("change"));
      });
      await settled(page, n);
      assert.ok(share(before, await pixels(page)) > 0.01);
    });

    test("the URL's fragment reopens the view", async () => {
      const {page} = ctx;
      let n = await frames(page);
      await page.select("#builtin", "ribs");
      await settled(page, n);
      n = await frames(page);
      await page.evaluate(() => {
        const c = document.getElementById("canvas");
        c.dispatchEvent(new WheelEvent("wheel", {deltaY: -200, cancelable: true}));
      });
      await settled(page, n);
      const link = await page.evaluate(() => location.pathname + location.hash);
      const view = await page.evaluate(() => window.isocastPage.view);
      const again = await openPage(browser, isolated, link.slice(1));
      try {
        await settled(again.page);
        assert.deepEqual(await again.page.evaluate(() => window.isocastPage.view), view);
        assert.deepEqual(await pixels(again.page), await pixels(page));
      } finally {
        await again.page.close();
        again.server.close();
      }
    });

    for (const file of ["ball4d.nii.gz", "ball4d.nrrd"]) {
      test(`${file}: each time step is the native CLI's --time frame bit for bit`, async () => {
        const {page} = ctx;
        await openFile(page, join(dir, file));
        const info = await page.evaluate(() => window.isocastPage.info);
        assert.equal(info.time_steps, 3);
        assert.equal(info.time_step, 0);
        assert.equal(await page.$eval("#time", (t) => t.hidden), false);
        const first = await pixels(page);
        const view = await page.evaluate(() => window.isocastPage.view);
        for (const k of [2, 1]) {
          await showStep(page, k, true);
          assert.equal(await page.$eval("#step-text", (t) => t.textContent), `step ${k} of 3`);
          assert.deepEqual(await page.evaluate(() => window.isocastPage.view), view,
                           "a step changed the camera or the surfaces");
          assert.ok(share(first, await pixels(page)) > 0.01, `step ${k} looks like step 0`);
          assert.deepEqual(await againstNative(page, file), {pixels: 0, worst: 0});
        }
        const link = await page.evaluate(() => decodeURIComponent(location.hash.slice(1)));
        assert.equal(JSON.parse(link).step, 1, "the link does not carry the step");
      });
    }

    test("a time step the file lacks: the readers' message, the step shown stays", async () => {
      const {page} = ctx;
      await page.evaluate(() => (document.getElementById("message").hidden = true));
      await page.evaluate(() => window.isocastPage.showStep(3));
      await page.waitForFunction(() => !document.getElementById("message").hidden,
                                 {timeout: 30000});
      assert.equal(await page.$eval("#message", (m) => m.textContent),
                   "ball4d.nrrd: has no time step 3: it holds 3 steps, 0..2");
      assert.equal(await page.evaluate(() => window.isocastPage.info.time_step), 1);
      await showStep(page, 2);
      assert.deepEqual(await againstNative(page, "ball4d.nrrd"), {pixels: 0, worst: 0});
    });

    test("play steps on, looping, and shows the steps per second", async () => {
      const {page} = ctx;
      await openFile(page, join(dir, "ball4d.nii.gz"));
      await page.click("#play");
      // Four steps drawn while playing: 1, 2, then 0 again.
      await page.waitForFunction(() => window.isocastPage.stepTimes.length >= 4,
                                 {timeout: 60000});
      assert.match(await page.$eval("#play-rate", (r) => r.textContent), /^\(\d+\.\d steps\/s\)$/);
      await page.click("#play");
      assert.equal(await page.$eval("#play", (b) => b.textContent), "play");
      await page.waitForFunction(() => !window.isocastPage.stepping, {timeout: 30000});
      await settled(page);
      assert.deepEqual(await againstNative(page, "ball4d.nii.gz"), {pixels: 0, worst: 0});
    });

    test("a real 4-D scan (example4d.nii.gz): step 1 is the CLI's", {skip: !existsSync(example4d) &&
         "data/mri4d/example4d.nii.gz is missing (scripts/fetch_data.sh)"}, async () => {
      const {page} = ctx;
      await openFile(page, example4d);
      assert.ok(await page.evaluate(() => window.isocastPage.info.time_steps) > 1);
      await showStep(page, 1, true);
      assert.deepEqual(await againstNative(page, example4d), {pixels: 0, worst: 0});
    });

    const messages = [
      ["corrupt.nii.gz", /^corrupt\.nii\.gz: corrupt gzip data/],
      ["short4d.nii", /^short4d\.nii: truncated: expected 129024 bytes of voxel data \(3 time/],
      ["notes.txt", /^notes\.txt: unknown format/]];
    for (const [file, words] of messages) {
      test(`${file}: a message on the page`, async () => {
        const {page} = ctx;
        await page.evaluate(() => (document.getElementById("message").hidden = true));
        await (await page.$("#file")).uploadFile(join(dir, file));
        await page.waitForFunction(() => !document.getElementById("message").hidden,
                                   {timeout: 30000});
        assert.match(await page.$eval("#message", (m) => m.textContent), words);
      });
    }

    test("no uncaught error on the page", () => assert.deepEqual(ctx.errors, []));
  });
}
