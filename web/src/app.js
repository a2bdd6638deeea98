// The page: opens a volume (file, drop, ?url=, built-in), edits the surfaces and the method,
// orbits, pans and zooms, steps and plays a volume's time steps, and shows the worker's frames
// (worker.js renders them with the library's kernels: in WebAssembly on the CPU, or compiled
// for the GPU by the WebGL2 backend, as `backend` and ?backend= ask). Low resolution while the
// view moves, full when it rests; full while it moves too where the GPU keeps up.
import {drawHistogram, valueAt} from "./histogram.js";
import {readNifti} from "./nifti.js";
import {readLink, writeLink} from "./view_link.js";

const $ = (id) => document.getElementById(id);
const canvas = $("canvas");
const PRESETS = ["anterior", "posterior", "left", "right", "superior", "inferior"];
const REST_MS = 150;  // a view unchanged this long is rendered at full resolution
// A full-resolution WebGL2 frame this fast (its wall time in the worker) keeps the drag at full
// resolution: about 30 frames a second. ?keepup=MS sets another (tests; 0: never).
const KEEP_UP_MS = 33;
const query = new URLSearchParams(location.search);
const BACKENDS = ["auto", "webgl2", "wasm"];

const state = {
  ready: null,     // the worker's {threaded, threads, memoryLimit, builtins}
  info: null,      // the volume's info (session.h)
  view: null,      // SavedView JSON: camera, surfaces, method, n, certify, skip, intersect
  pan: [0, 0],
  size: "fit",
  selected: 0,     // the surface the histogram moves
  inFlight: false, // a render request is with the worker
  wanted: null,    // the next frame's {interactive}
  restTimer: 0,
  lastFrame: null, // {stats, fidelity, width, height, interactive, drag, ...}
  drag: null,      // the frame in flight's drag: {keepUp, factor, lastMs} (send)
  fullMs: null,    // the last full-resolution frame's wall time, if WebGL2 drew it
  stepping: false, // a time step request is with the worker
  wantedStep: null,// the next step to show, once it is answered
  playing: false,  // steps on, looping, after each step's full frame
  stepTimes: [],   // when the last steps were drawn while playing, for the steps per second
  backend: BACKENDS.includes(query.get("backend")) ? query.get("backend") : "auto",
  maxBrick: Number(query.get("brick")) || 0,  // forces the GPU's bricks smaller (tests)
  max3d: Number(query.get("max3d")) || 0,     // a smaller GPU's MAX_3D_TEXTURE_SIZE (tests)
  keepUpMs: Number.isFinite(parseFloat(query.get("keepup"))) ? parseFloat(query.get("keepup"))
                                                             : KEEP_UP_MS,
  log: query.has("log"),  // a JSON line per frame on the console (docs/benchmarks.md)
  wantLayers: false,      // the tests ask for each frame's layers
  gpuLine: "",            // said once: why WebGL2 does not draw
};
window.isocastPage = state;  // for the browser tests and the web benchmark

const worker = new Worker("src/worker.js");
worker.onmessage = (e) => onWorker(e.data);
worker.onerror = (e) => showError(`the worker failed: ${e.message || e}`);

function showError(text) {
  const box = $("message");
  box.textContent = text;
  box.hidden = false;
  if (!state.lastFrame) {  // nothing drawn yet: say it on the canvas too, never leave it blank
    const g = canvas.getContext("2d");
    g.fillStyle = "#000";
    g.fillRect(0, 0, canvas.width, canvas.height);
    g.fillStyle = "#f88";
    g.font = "14px system-ui";
    wrapText(g, text, 12, 24, canvas.width - 24, 18);
  }
  canvas.dataset.errors = String(Number(canvas.dataset.errors || 0) + 1);
}

function wrapText(g, text, x, y, width, line) {
  let row = "";
  for (const word of text.split(" ")) {
    if (g.measureText(row + word).width > width && row) {
      g.fillText(row, x, y);
      y += line;
      row = "";
    }
    row += word + " ";
  }
  g.fillText(row, x, y);
}

function clearError() {
  $("message").hidden = true;
}

// --- opening volumes --------------------------------------------------------------------------

async function openBytes(name, bytes) {
  clearError();
  $("volume-info").textContent = `reading ${name}...`;
  const lower = name.toLowerCase();
  if (lower.endsWith(".nii") || lower.endsWith(".nii.gz")) {
    const {header, voxels} = await readNifti(name, bytes);
    const copy = voxels.slice();  // its own buffer, handed over to the worker
    worker.postMessage({open: {kind: "nifti", header, voxels: copy.buffer}}, [copy.buffer]);
  } else {
    const copy = bytes.byteOffset === 0 && bytes.byteLength === bytes.buffer.byteLength
      ? bytes : bytes.slice();
    worker.postMessage({open: {kind: "file", name, bytes: copy.buffer}}, [copy.buffer]);
  }
}

const gib = (bytes) => `${(bytes / 2 ** 30).toFixed(2)} GiB`;
// A value of the data as it holds them: whole numbers for integer data (a suggested isovalue is
// a histogram bin's centre, 253.0000055 for 253), else 6 significant digits, as `isocast info`.
function integerData() {
  return Boolean(state.info) && !state.info.type.startsWith("float");
}
function valueText(v) {
  const integer = integerData();
  if (integer && Math.abs(v - Math.round(v)) < 0.005) return String(Math.round(v));
  return String(integer ? +v.toFixed(2) : +v.toPrecision(6));
}

async function openFile(file) {
  try {
    // Its voxels take at least as many bytes as the file (compressed or not).
    const limit = state.ready.memoryLimit;
    if (file.size > limit)
      throw new Error(`${file.name}: ${gib(file.size)}, more than the ${gib(limit)} the page ` +
                      "holds for a volume (the 2 GiB WebAssembly heap less room for the frames)");
    let bytes;
    try {
      bytes = new Uint8Array(await file.arrayBuffer());
    } catch (e) {
      throw new Error(`${file.name}: the browser could not read its ${gib(file.size)} into the ` +
                      `page's memory (${e.message})`);
    }
    await openBytes(file.name, bytes);
  } catch (e) {
    showError(e.message || String(e));
  }
}

async function openUrl(url) {
  try {
    let response;
    try {
      response = await fetch(url);
    } catch (e) {
      throw new Error(`${url}: could not be fetched (${e.message}); a server other than this ` +
                      "one must allow cross-origin requests (CORS)");
    }
    if (!response.ok) throw new Error(`${url}: HTTP ${response.status} ${response.statusText}`);
    const name = decodeURIComponent(new URL(url, location.href).pathname.split("/").pop());
    await openBytes(name || "download", new Uint8Array(await response.arrayBuffer()));
  } catch (e) {
    showError(e.message || String(e));
  }
}

function openBuiltin(name, size) {
  clearError();
  worker.postMessage({open: {kind: "builtin", name, size}});
}

// --- the worker's answers ---------------------------------------------------------------------

let linked = readLink();  // a view from the fragment, applied to the first volume opened

function onWorker(msg) {
  if (msg.ready) {
    state.ready = msg.ready;
    setupControls();
    const url = new URLSearchParams(location.search).get("url");
    if (url) openUrl(url);
    else {
      const v = linked && linked.view.volume.startsWith("builtin:") ? linked.view : null;
      openBuiltin(v ? v.volume.slice(8) : "torus", v ? v.builtin_size : 128);
    }
  } else if (msg.opened) {
    state.info = msg.opened;
    state.view = msg.view;
    state.pan = [0, 0];
    state.lastFrame = null;
    setPlaying(false);
    let step = 0;
    if (linked) {
      // The link's view on this volume; without surfaces, the volume's own.
      state.view = {...linked.view, volume: msg.view.volume, builtin_size: msg.view.builtin_size,
                    surfaces: linked.view.surfaces?.length ? linked.view.surfaces
                                                            : msg.view.surfaces};
      state.pan = linked.pan || [0, 0];
      state.size = linked.size || "fit";
      step = linked.step || 0;
      linked = null;
    }
    state.selected = 0;
    const i = state.info;
    $("volume-info").textContent = `${i.source}: ${i.dims.join(" x ")} ${i.type}, ` +
      `${i.spacing.map((s) => +s.toPrecision(3)).join(" x ")} mm, values ` +
      `${+i.range[0].toPrecision(6)} .. ${+i.range[1].toPrecision(6)}` +
      (i.time_steps > 1 ? `, ${i.time_steps} time steps` : "");
    $("suggested").innerHTML = "Suggested: ";
    for (const v of i.suggested) {
      const b = document.createElement("button");
      // A suggestion is offered at the data's precision: a whole value for integer data.
      b.textContent = valueText(integerData() ? Math.round(v) : v);
      b.onclick = () => setSurfaceValue(state.selected, Number(b.textContent));  // as shown
      $("suggested").append(b);
    }
    syncControls();
    syncTime();
    if (step) showStep(step);  // the link's step; its frame follows the step's answer
    else render(false);
  } else if (msg.stepped) {
    state.stepping = false;
    state.info = msg.stepped;
    syncTime();
    if (state.wantedStep !== null) {
      const k = state.wantedStep;
      state.wantedStep = null;
      showStep(k);
    } else {
      render(false);
    }
  } else if (msg.frame) {
    state.inFlight = false;
    drawFrame(msg);
    backendLine(msg.frame);
    if (state.wanted) {
      const w = state.wanted;
      state.wanted = null;
      send(w.interactive);
    } else if (state.playing && !state.stepping && !state.lastFrame.interactive) {
      playedStep();
    }
  } else if (msg.preset) {
    state.view.camera.azimuth = msg.preset.azimuth;
    state.view.camera.elevation = msg.preset.elevation;
    state.pan = [0, 0];
    render(false);
  } else if (msg.error) {
    state.inFlight = false;
    showError(msg.error);
    setPlaying(false);
    if (msg.id === "step") {  // the step shown stays, and is drawn if nothing is yet
      state.stepping = false;
      state.wantedStep = null;
      syncTime();
      if (!state.lastFrame) render(false);
    } else {
      $("volume-info").textContent = state.info ? state.info.source : "";
    }
  }
}

// --- time steps -------------------------------------------------------------------------------

// Asks the worker for time step k of the volume (the view stays); one request at a time, the
// latest wish waits its turn.
function showStep(k) {
  if (state.stepping) {
    state.wantedStep = k;
    return;
  }
  state.stepping = true;
  worker.postMessage({step: k, id: "step"});
}

state.showStep = showStep;

// A step's full frame is drawn while playing: the rate over the last steps, and the next step.
function playedStep() {
  const times = state.stepTimes;
  times.push(performance.now());
  if (times.length > 11) times.shift();
  if (times.length > 1)
    $("play-rate").textContent = `(${((times.length - 1) * 1000 / (times.at(-1) - times[0]))
      .toFixed(1)} steps/s)`;
  showStep((state.info.time_step + 1) % state.info.time_steps);
}

function setPlaying(on) {
  state.playing = on;
  state.stepTimes = [];
  $("play").textContent = on ? "pause" : "play";
  if (on) $("play-rate").textContent = "";
}

function syncTime() {
  const i = state.info;
  $("time").hidden = !(i && i.time_steps > 1);
  if (!i) return;
  $("step").max = String(i.time_steps - 1);
  $("step").value = String(i.time_step);
  $("step-text").textContent = `step ${i.time_step} of ${i.time_steps}`;
  writeLink(state);
}

function drawFrame(msg) {
  const {width, height} = msg.request;
  const image = new ImageData(msg.pixels, width, height);
  const scaled = width !== canvas.width || height !== canvas.height;
  const drag = state.drag;  // null: a frame of the view at rest
  const interactive = scaled || Boolean(drag);
  if (scaled) {  // a low-resolution frame, scaled up
    const small = new OffscreenCanvas(width, height);
    small.getContext("2d").putImageData(image, 0, 0);
    const g = canvas.getContext("2d");
    g.imageSmoothingEnabled = true;
    g.drawImage(small, 0, 0, canvas.width, canvas.height);
  } else {
    canvas.getContext("2d").putImageData(image, 0, 0);
  }
  const fr = msg.frame;
  if (!scaled) state.fullMs = fr.backend === "webgl2" ? fr.wall_ms : null;
  state.lastFrame = {stats: fr.stats, fidelity: fr.fidelity, width, height, interactive,
                     backend: fr.backend, reason: fr.reason, timing: fr.timing,
                     wall: fr.wall_ms, layers: msg.layers, drag};
  if (state.log)
    console.log("isocast-frame " + JSON.stringify({
      backend: fr.backend, width, height, method: fr.stats.method, n: fr.stats.n,
      intersect: fr.stats.intersect, time_ms: fr.stats.time_ms,
      pass1_ms: fr.stats.time_pass1_ms, pass2_ms: fr.stats.time_pass2_ms,
      timing: fr.timing || "wasm", wall_ms: fr.wall_ms, renderer: fr.renderer}));
  const count = interactive ? "dragFrames" : "frames";
  canvas.dataset[count] = String(Number(canvas.dataset[count] || 0) + 1);
  showStats();
}

// Says once on the page why WebGL2 does not draw when it was asked to, or when it was lost.
function backendLine(frame) {
  const said = frame.backend === "wasm" && (state.backend === "webgl2" ||
               /lost|refused/.test(frame.reason)) ? frame.reason : "";
  if (said && said !== state.gpuLine) {
    const box = $("message");
    box.textContent = said;
    box.hidden = false;
  }
  state.gpuLine = said;
}

function showStats() {
  const f = state.lastFrame, s = f.stats;
  const work = s.intersect === "exact" ? `${s.voxel_reads ?? s.reads} voxel reads`
                                       : `${s.samples} samples`;
  const gpu = f.backend === "webgl2";
  const d = f.drag, last = d && d.lastMs !== null ? `${d.lastMs.toFixed(1)} ms` : "";
  const dragging = !d ? ""
    : d.keepUp ? ` (dragging at full resolution: the GPU keeps up, its last full-resolution ` +
                 `frame ${last}, within ${state.keepUpMs} ms)`
    : ` (dragging at 1/${d.factor} resolution` +
      (last ? `: the GPU's last full-resolution frame took ${last}, over ${state.keepUpMs} ms)`
            : ")");
  let text = `${s.time_ms.toFixed(1)} ms at ${f.width} x ${f.height}${dragging}\n` +
             `backend ${f.backend}: ${f.reason}\n${s.method}, n ${s.n}` +
             (gpu ? `\npass 1 ${s.time_pass1_ms.toFixed(1)} ms, pass 2 ` +
                    `${s.time_pass2_ms.toFixed(1)} ms (${f.timing === "gpu" ? "GPU timer" :
                    "wall time: no EXT_disjoint_timer_query_webgl2"})`
                 : `, ${s.threads} thread${s.threads > 1 ? "s" : ""}`) +
             `\n${work}${gpu ? " (each pixel's, summed)" : ""}`;
  if (f.fidelity)
    text += `\nwrong pixels ${f.fidelity.wrong_pixels} of ${f.fidelity.pixels} against the exact ` +
            "surface (the exact full traversal, in WebAssembly)";
  $("stats").textContent = text;
}

// --- rendering --------------------------------------------------------------------------------

function imageSize() {
  if (state.size !== "fit") return state.size.split("x").map(Number);
  const box = $("viewport").getBoundingClientRect();
  return [Math.max(64, Math.floor(box.width) - 16), Math.max(64, Math.floor(box.height) - 16)];
}

// Asks for a frame: interactive (while the view moves) at 1/drag-factor resolution, then, once
// the view rests, at full resolution. One request at a time; the latest wish waits its turn.
function render(interactive) {
  if (!state.view) return;
  clearTimeout(state.restTimer);
  if (interactive) state.restTimer = setTimeout(() => render(false), REST_MS);
  writeLink(state);
  if (state.inFlight) {
    state.wanted = {interactive};
    return;
  }
  send(interactive);
}

state.render = render;

function send(interactive) {
  const [w, h] = imageSize();
  if (canvas.width !== w || canvas.height !== h) {
    canvas.width = w;
    canvas.height = h;
  }
  // Full resolution while the view moves when the last full-resolution frame (at rest, or a
  // drag's that kept up) was WebGL2's and kept up.
  const lastMs = state.fullMs;
  const keepUp = interactive && lastMs !== null && lastMs <= state.keepUpMs;
  const f = interactive && !keepUp ? Number($("drag-factor").value) : 1;
  state.drag = interactive ? {keepUp, factor: f, lastMs} : null;
  state.inFlight = true;
  worker.postMessage({render: {view: state.view, width: Math.max(1, Math.round(w / f)),
                               height: Math.max(1, Math.round(h / f)), pan: state.pan,
                               threads: Number($("threads").value),
                               compare: !interactive && $("compare").checked,
                               backend: state.backend, maxBrick: state.maxBrick,
                               max3d: state.max3d, layers: state.wantLayers}});
}

// --- controls ---------------------------------------------------------------------------------

state.loseContext = () => worker.postMessage({loseContext: true});

function setupControls() {
  $("backend").value = state.backend;
  $("backend").onchange = () => {
    state.backend = $("backend").value;
    const q = new URLSearchParams(location.search);
    q.set("backend", state.backend);
    history.replaceState(null, "", `${location.pathname}?${q}${location.hash}`);
    render(false);
  };
  for (const name of state.ready.builtins) $("builtin").add(new Option(`builtin:${name}`, name));
  $("builtin").add(new Option("built-in volume...", ""), 0);
  $("builtin").value = "";
  $("builtin").onchange = () => $("builtin").value && openBuiltin($("builtin").value, 128);
  for (let n = 1; n <= 16; ++n) $("n").add(new Option(String(n), String(n)));
  for (let t = 1; t <= state.ready.threads; ++t) $("threads").add(new Option(String(t)));
  $("threads").value = String(state.ready.threads);
  $("threads").title = state.ready.threaded ? "render threads (the page is cross-origin isolated)"
                                             : "one thread: the page is not cross-origin isolated";
  for (const p of PRESETS) {
    const b = document.createElement("button");
    b.textContent = p;
    b.onclick = () => worker.postMessage({preset: p});
    $("presets").append(b);
  }
  const method = () => {
    const v = state.view;
    v.method = $("method").value;
    v.n = $("n").value === "auto" ? "auto" : Number($("n").value);
    v.intersect = $("intersect").value;
    v.certify = $("certify").checked;
    v.skip = $("skip").value;
    render(false);
  };
  for (const id of ["method", "n", "intersect", "certify", "skip"]) $(id).onchange = method;
  $("threads").onchange = () => render(false);
  $("compare").onchange = () => render(false);
  $("step").oninput = () => {
    setPlaying(false);
    showStep(Number($("step").value));
  };
  $("play").onclick = () => {
    setPlaying(!state.playing);
    if (state.playing && !state.stepping)
      showStep((state.info.time_step + 1) % state.info.time_steps);
  };
  $("size").onchange = () => {
    state.size = $("size").value;
    render(false);
  };
  $("add-surface").onclick = () => {
    const s = state.view.surfaces;
    if (s.length >= 8) return showError("at most 8 surfaces");
    const mid = state.info ? (state.info.range[0] + state.info.range[1]) / 2 : 0;
    s.push({value: s.length ? s[s.length - 1].value : mid, color: [0.5, 0.7, 1], opacity: 0.4});
    state.selected = s.length - 1;
    syncControls();
    render(false);
  };
  $("save").onclick = () => canvas.toBlob((blob) => {
    const a = document.createElement("a");
    a.href = URL.createObjectURL(blob);
    a.download = "isocast.png";
    a.click();
    URL.revokeObjectURL(a.href);
  }, "image/png");
  $("file").onchange = () => $("file").files[0] && openFile($("file").files[0]);
  $("url-form").onsubmit = (e) => {
    e.preventDefault();
    openUrl($("url").value);
  };
  setupHistogram();
  setupDrop();
  setupPointer();
  addEventListener("resize", () => state.size === "fit" && render(false));
}

function syncControls() {
  const v = state.view;
  $("method").value = v.method;
  $("n").value = String(v.n);
  $("intersect").value = v.intersect;
  $("certify").checked = v.certify;
  $("skip").value = v.skip;
  $("size").value = state.size;
  const list = $("surfaces");
  list.innerHTML = "";
  v.surfaces.forEach((s, i) => {
    const row = document.createElement("div");
    row.className = "surface";
    const value = Object.assign(document.createElement("input"), {type: "number", step: "any",
                                                                   value: valueText(s.value)});
    value.onchange = () => setSurfaceValue(i, Number(value.value));
    value.onfocus = () => (state.selected = i);
    const color = Object.assign(document.createElement("input"), {type: "color",
      value: "#" + s.color.map((c) => Math.round(c * 255).toString(16).padStart(2, "0"))
                          .join("")});
    color.oninput = () => {
      const hex = color.value;
      for (let c = 0; c < 3; ++c) s.color[c] = parseInt(hex.slice(1 + 2 * c, 3 + 2 * c), 16) / 255;
      drawHistogram($("histogram"), state.info.histogram, v.surfaces, state.selected);
      render(false);
    };
    const remove = Object.assign(document.createElement("button"), {textContent: "x",
                                                                    title: "remove"});
    remove.onclick = () => {
      if (v.surfaces.length === 1) return showError("a view needs at least one surface");
      v.surfaces.splice(i, 1);
      state.selected = 0;
      syncControls();
      render(false);
    };
    const opacity = Object.assign(document.createElement("input"), {type: "range", min: 0,
      max: 1, step: 0.01, value: s.opacity, title: "opacity"});
    opacity.oninput = () => {
      s.opacity = Math.max(0.01, Number(opacity.value));
      render(true);
    };
    row.append(value, color, remove, opacity);
    list.append(row);
  });
  drawHistogram($("histogram"), state.info && state.info.histogram, v.surfaces, state.selected);
}

function setSurfaceValue(i, value, interactive = false) {
  const s = state.view.surfaces[i];
  if (!s || !Number.isFinite(value)) return;
  s.value = value;
  state.selected = i;
  if (interactive) {
    drawHistogram($("histogram"), state.info.histogram, state.view.surfaces, i);
    const field = $("surfaces").children[i]?.querySelector("input[type=number]");
    if (field) field.value = valueText(value);
  } else {
    syncControls();
  }
  render(interactive);
}

function setupHistogram() {
  const h = $("histogram");
  let down = false;
  const move = (e) => {
    const box = h.getBoundingClientRect();
    const x = (e.clientX - box.left) * (h.width / box.width);
    setSurfaceValue(state.selected, valueAt(state.info.histogram, x, h.width), true);
  };
  h.onpointerdown = (e) => {
    down = true;
    h.setPointerCapture(e.pointerId);
    move(e);
  };
  h.onpointermove = (e) => down && move(e);
  h.onpointerup = () => {
    down = false;
    syncControls();
    render(false);
  };
}

function setupDrop() {
  const area = $("viewport");
  area.ondragover = (e) => {
    e.preventDefault();
    area.classList.add("dragover");
  };
  area.ondragleave = () => area.classList.remove("dragover");
  area.ondrop = (e) => {
    e.preventDefault();
    area.classList.remove("dragover");
    const file = e.dataTransfer.files[0];
    if (file) openFile(file);
  };
}

// Orbit with the left button or one finger, pan with the right or middle button, shift, or two
// fingers, zoom with the wheel or a pinch.
function setupPointer() {
  const pointers = new Map();
  let last = null;
  const cam = () => state.view.camera;
  const center = () => {
    const ps = [...pointers.values()];
    return {x: ps.reduce((a, p) => a + p.x, 0) / ps.length,
            y: ps.reduce((a, p) => a + p.y, 0) / ps.length,
            d: ps.length > 1 ? Math.hypot(ps[0].x - ps[1].x, ps[0].y - ps[1].y) : 0};
  };
  canvas.oncontextmenu = (e) => e.preventDefault();
  canvas.onpointerdown = (e) => {
    canvas.setPointerCapture(e.pointerId);
    pointers.set(e.pointerId, {x: e.clientX, y: e.clientY, button: e.button, shift: e.shiftKey});
    last = center();
  };
  canvas.onpointermove = (e) => {
    if (!pointers.has(e.pointerId) || !state.view) return;
    pointers.set(e.pointerId, {...pointers.get(e.pointerId), x: e.clientX, y: e.clientY});
    const now = center(), dx = now.x - last.x, dy = now.y - last.y;
    const p = pointers.get(e.pointerId);
    const box = canvas.getBoundingClientRect();
    if (pointers.size > 1 || p.button !== 0 || p.shift) {
      state.pan[0] -= (2 * dx) / box.height;
      state.pan[1] += (2 * dy) / box.height;
      if (pointers.size > 1 && last.d > 0 && now.d > 0) zoomBy(now.d / last.d);
    } else {
      cam().azimuth = (((cam().azimuth - dx * 0.4) % 360) + 540) % 360 - 180;
      cam().elevation = Math.max(-90, Math.min(90, cam().elevation + dy * 0.4));
    }
    last = now;
    render(true);
  };
  const up = (e) => {
    pointers.delete(e.pointerId);
    last = pointers.size ? center() : null;
  };
  canvas.onpointerup = up;
  canvas.onpointercancel = up;
  canvas.onwheel = (e) => {
    e.preventDefault();
    if (!state.view) return;
    zoomBy(Math.exp(-e.deltaY * 0.0015));
    render(true);
  };
}

function zoomBy(factor) {
  const c = state.view.camera;
  c.zoom = Math.max(0.05, Math.min(100, c.zoom * factor));
}
