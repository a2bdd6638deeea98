// The page's worker: it holds the WebAssembly module (bindings/web), opens volumes and renders
// frames, so that the page never blocks, in WebAssembly or with the WebGL2 backend (webgl2/),
// as the request's backend (auto | webgl2 | wasm) and webgl2/choice.js decide. A classic worker,
// as emscripten's pthreads need. Messages in: {open: {kind: "file", name, bytes} | {kind:
// "nifti", header, voxels} | {kind: "builtin", name, size}}, {step: K}, {render: request},
// {preset: name}, {loseContext} (tests: WEBGL_lose_context). Out: {ready}, {opened: info, view},
// {stepped: info}, {frame: stats, pixels, id, backend, reason}, {preset}, {error: message, id}.
// Messages are handled one at a time, a WebGL2 frame's waits for the GPU included.
importScripts("../node_modules/fflate/umd/index.js");  // gzip for the compiled readers

const threaded = self.crossOriginIsolated === true;  // SharedArrayBuffer: the -pthread module
const script = new URL(threaded ? "../wasm/isocast-mt.js" : "../wasm/isocast-st.js", location.href);
importScripts(script.href);

let wasm = null, session = null;
let volumeKey = 0;  // a new volume or step: the GPU's texture is made again
// The WebGL2 backend, made on the first frame that may use it: {context, renderer} or {error}.
let gpu = null;
// A 4-D volume's file, for its other time steps: the NIfTI's voxels (all steps), or the path of
// the NRRD copy in the module's file system. The module holds one step.
let kept = null;

// The module's JSON answer, or an Error with the library's message.
function answer(text) {
  const value = JSON.parse(text);
  if (value && value.error) throw new Error(value.error);
  return value;
}

function opened(info) {
  postMessage({opened: info, view: answer(session.defaultView())});
}

function forget() {
  if (kept && kept.path) wasm.FS.unlink(kept.path);
  kept = null;
}

// A NIfTI step that the module allocated (its begin_nifti answer): its voxels from the file's.
function copyStep(target, voxels) {
  wasm.HEAPU8.set(voxels.subarray(target.offset, target.offset + target.bytes), target.address);
  return answer(session.finishNifti());
}

// NIfTI, parsed by the page (nifti.js): its voxels into the volume the module allocates.
function openNifti(header, voxels) {
  const info = copyStep(answer(session.beginNifti(JSON.stringify(header))), voxels);
  kept = {voxels};
  return info;
}

// NRRD, MetaImage: the library's readers, on a copy in the module's file system.
function openFile(name, bytes) {
  const path = name.replace(/[^A-Za-z0-9._-]/g, "_");  // in the file system's cwd, "/"
  wasm.FS.writeFile(path, bytes);
  kept = {path};
  return answer(session.openFile(path));
}

function step(k) {
  const target = answer(session.step(k));
  return target.address === undefined ? target : copyStep(target, kept.voxels);
}

// The WebGL2 context and renderer, or why there are none (a lost context stays lost: the
// page goes on in WebAssembly).
async function webgl2() {
  if (gpu) return gpu;
  const {createContext} = await import("./webgl2/context.js");
  const context = createContext(() => {
    gpu.lost = true;
  });
  gpu = context.error ? {error: context.error} : {...context, renderer: context.renderer};
  if (!gpu.error) {
    try {
      const [{loadSources}, {WebGL2Renderer}] = await Promise.all(
        [import("./webgl2/programs.js"), import("./webgl2/renderer.js")]);
      gpu.drawer = new WebGL2Renderer(context, await loadSources(new URL("../wasm/shaders/",
                                                                         location.href)));
    } catch (e) {
      gpu = {error: String(e.message || e)};
    }
  }
  return gpu;
}

// A frame by the backend the request asks for: {stats, fidelity, backend, reason}.
async function renderFrame(request) {
  const {chooseBackend} = await import("./webgl2/choice.js");
  const wanted = request.backend || "auto";
  const g = wanted === "wasm" ? {} : await webgl2();
  let {backend, reason} = chooseBackend(wanted, g);
  if (backend === "webgl2") {
    try {
      const out = await g.drawer.frame(session, {...request, reason, volumeKey,
                                                 volumeName: state.name});
      return {...out, backend, reason, renderer: g.renderer};
    } catch (e) {
      if (g.lost || g.gl.isContextLost()) {
        g.lost = true;
        reason = "the WebGL2 context was lost: drawn in WebAssembly";
      } else {
        reason = `WebGL2 refused the frame: ${e.message || e}; drawn in WebAssembly`;
      }
      backend = "wasm";
    }
  }
  const out = answer(session.render(JSON.stringify(request)));
  return {...out, backend, reason, renderer: g.renderer, unavailable: Boolean(g.error)};
}

const state = {name: ""};

async function handle(msg) {
  if (msg.open) {
    const o = msg.open;
    forget();
    const info = o.kind === "builtin" ? answer(session.openBuiltin(o.name, o.size))
               : o.kind === "nifti" ? openNifti(o.header, new Uint8Array(o.voxels))
                                    : openFile(o.name, new Uint8Array(o.bytes));
    if (info.time_steps < 2) forget();  // a 3-D volume's file is not needed again
    ++volumeKey;
    state.name = info.source;
    opened(info);
  } else if (msg.step !== undefined) {
    const info = step(msg.step);
    ++volumeKey;
    postMessage({stepped: info});
  } else if (msg.render) {
    const frame = await renderFrame(msg.render);
    const pixels = new Uint8ClampedArray(session.pixels());  // a copy: the view is the heap's
    const layers = msg.render.layers ? new Int8Array(session.layers()) : undefined;
    postMessage({frame, pixels, layers, id: msg.id, request: msg.render}, [pixels.buffer]);
  } else if (msg.loseContext) {
    const g = await webgl2();
    if (!g.lose) throw new Error("no WEBGL_lose_context here");
    g.lose.loseContext();
    postMessage({contextLost: true});
  } else if (msg.preset) {
    postMessage({preset: answer(session.preset(msg.preset)), id: msg.id});
  }
}

let queue = Promise.resolve();
onmessage = (e) => {
  queue = queue.then(() => handle(e.data)).catch((err) => {
    postMessage({error: String(err && err.message || err), id: e.data.id});
  });
};

createIsocast({
  locateFile: (file) => new URL(file, script).href,
  mainScriptUrlOrBlob: script.href,  // for the -pthread module's workers
}).then((m) => {
  wasm = m;
  session = new m.Session();
  postMessage({ready: {threaded, threads: threaded ? navigator.hardwareConcurrency : 1,
                       memoryLimit: m.memoryLimit(), builtins: JSON.parse(m.builtinNames())}});
}, (err) => postMessage({error: "the WebAssembly module did not start: " + err}));
