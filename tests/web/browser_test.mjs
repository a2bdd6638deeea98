// The page in Debian's headless Chromium (page_driver.mjs): open a NIfTI, a NRRD and a
// MetaImage file and compare the canvas with the native CLI's PNG of the same view (the page's
// saved-view JSON through `isocast render --view-file`) bit for bit, on the threaded (cross-origin
// isolated) and the one-thread page; drag to orbit, see frames at the drag resolution, then a
// changed full frame, still the CLI's bit for bit; move the isovalue and see the image change;
// open a corrupt and an unknown file and see the message. `node --test tests/web/browser_test.mjs`;
// ISOCAST_CLI names the native CLI (default build/bin/isocast).
import assert from "node:assert/strict";
import {execFileSync} from "node:child_process";
import {mkdtempSync} from "node:fs";
import {tmpdir} from "node:os";
import {dirname, join} from "node:path";
import {after, before, describe, test} from "node:test";
import {fileURLToPath} from "node:url";

import {choose, frames, launch, nativePng, openFile, openPage, settled} from "./page_driver.mjs";

const root = join(dirname(fileURLToPath(import.meta.url)), "..", "..");
const cli = process.env.ISOCAST_CLI || join(root, "build", "bin", "isocast");
const SIZE = "256x256";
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

// The canvas against the CLI's frame of the page's view of `file`: {pixels, worst} that differ,
// the PNG decoded by the browser without colour management.
async function againstNative(page, file) {
  const view = await page.evaluate(() => window.isocastPage.view);
  const png = nativePng(cli, join(dir, file), view, SIZE, dir);
  return page.evaluate(async (b64) => {
    const bytes = Uint8Array.from(atob(b64), (ch) => ch.charCodeAt(0));
    const bitmap = await createImageBitmap(new Blob([bytes], {type: "image/png"}),
                                           {colorSpaceConversion: "none", premultiplyAlpha: "none"});
    const ref = new OffscreenCanvas(bitmap.width, bitmap.height).getContext("2d");
    ref.drawImage(bitmap, 0, 0);
    const c = document.getElementById("canvas");
    if (c.width !== bitmap.width || c.height !== bitmap.height)
      return {size: `${c.width}x${c.height} against ${bitmap.width}x${bitmap.height}`};
    const a = c.getContext("2d").getImageData(0, 0, c.width, c.height).data;
    const b = ref.getImageData(0, 0, c.width, c.height).data;
    let count = 0, worst = 0;
    for (let i = 0; i < a.length; i += 4) {
      let d = 0;
      for (let k = 0; k < 4; ++k) d = Math.max(d, Math.abs(a[i + k] - b[i + k]));
      if (d) ++count;
      worst = Math.max(worst, d);
    }
    return {pixels: count, worst};
  }, png);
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

    for (const file of ["blobs.nii.gz", "blobs.nrrd", "blobs.mha"]) {
      test(`${file}: the canvas is the native CLI's frame bit for bit`, async () => {
        await openFile(ctx.page, join(dir, file));
        const info = await ctx.page.evaluate(() => window.isocastPage.info);
        assert.equal(info.source, file);
        assert.deepEqual(info.dims, [40, 36, 30]);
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

    for (const [file, words] of [["corrupt.nii.gz", /^corrupt\.nii\.gz: corrupt gzip data/],
                                 ["notes.txt", /^notes\.txt: unknown format/]]) {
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
