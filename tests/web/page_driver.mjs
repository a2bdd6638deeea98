// Drives the page (web/) in Debian's headless Chromium for the browser tests and the web
// benchmark: puppeteer-core pointed at /usr/bin/chromium (it downloads no browser of its own).
import {execFileSync} from "node:child_process";
import {readFileSync, writeFileSync} from "node:fs";
import {join} from "node:path";

import puppeteer from "../../web/node_modules/puppeteer-core/lib/esm/puppeteer/puppeteer-core.js";
import {serve} from "../../web/serve.mjs";

// `args` replace the GPU flags: the default has no GPU (the page draws in WebAssembly);
// SWIFTSHADER gives WebGL2 on ANGLE's software Vulkan (webgl2_test.mjs).
export const SWIFTSHADER = ["--use-angle=swiftshader", "--enable-unsafe-swiftshader"];
export function launch(args = ["--disable-gpu"]) {
  return puppeteer.launch({executablePath: "/usr/bin/chromium", headless: true,
                           args: ["--no-sandbox", ...args]});
}

// The page on a server of its own, cross-origin isolated (the -pthread module) or not (one
// thread), once its first frame is drawn; `path` may carry ?url= and a #view link.
export async function openPage(browser, isolated, path = "") {
  const server = await serve(0, isolated);
  const page = await browser.newPage();
  const errors = [];
  page.on("pageerror", (e) => errors.push(String(e)));
  await page.setViewport({width: 1280, height: 900});
  await page.goto(`http://127.0.0.1:${server.address().port}/${path}`);
  await page.waitForFunction(() => Number(document.getElementById("canvas").dataset.frames) > 0,
                             {timeout: 120000});
  return {page, server, errors};
}

export const frames = (page) =>
  page.evaluate(() => Number(document.getElementById("canvas").dataset.frames));

// Waits for a full-resolution frame after `before` of them (any, when null) with no request
// pending.
export async function settled(page, before = null) {
  await page.waitForFunction((n) => {
    const s = window.isocastPage, c = document.getElementById("canvas");
    return (n === null || Number(c.dataset.frames) > n) && !s.inFlight && !s.wanted &&
           s.lastFrame && !s.lastFrame.interactive;
  }, {timeout: 120000}, before);
}

// Picks a <select> value and waits for the frame it asks for.
export async function choose(page, id, value) {
  const n = await frames(page);
  await page.select(id, value);
  await settled(page, n);
}

export async function openFile(page, path) {
  const n = await frames(page);
  await (await page.$("#file")).uploadFile(path);
  await settled(page, n);
}

// Shows time step k, by the page's slider (`slider`) or asking the page, and waits for its frame.
export async function showStep(page, k, slider = false) {
  const n = await frames(page);
  if (slider) {
    await page.$eval("#step", (s, k) => {
      s.value = String(k);
      s.dispatchEvent(new Event("input"));
    }, k);
  } else {
    await page.evaluate((k) => window.isocastPage.showStep(k), k);
  }
  await page.waitForFunction((k) => window.isocastPage.info.time_step === k &&
                                    !window.isocastPage.stepping, {timeout: 60000}, k);
  await settled(page, n);
}

// The native CLI's PNG of the page's current view (its SavedView JSON) of `volume`, base64.
export function nativePng(cli, volume, view, size, dir, extra = []) {
  const file = join(dir, "view.json"), png = join(dir, "native.png");
  writeFileSync(file, JSON.stringify(view));
  execFileSync(cli, ["render", "--volume", volume, "--view-file", file, "--size", size,
                     "--out", png, ...extra], {stdio: ["ignore", "ignore", "inherit"]});
  return readFileSync(png).toString("base64");
}

// A PNG (base64) decoded by the browser without colour management: {width, height, data} with
// data its RGBA bytes.
export async function decodePng(page, b64) {
  return page.evaluate(async (b64) => {
    const bytes = Uint8Array.from(atob(b64), (ch) => ch.charCodeAt(0));
    const bitmap = await createImageBitmap(new Blob([bytes], {type: "image/png"}),
                                           {colorSpaceConversion: "none", premultiplyAlpha: "none"});
    const g = new OffscreenCanvas(bitmap.width, bitmap.height).getContext("2d");
    g.drawImage(bitmap, 0, 0);
    const data = Array.from(g.getImageData(0, 0, bitmap.width, bitmap.height).data);
    return {width: bitmap.width, height: bitmap.height, data};
  }, b64);
}
