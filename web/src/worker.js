// The page's worker: it holds the WebAssembly module (bindings/web), opens volumes and renders
// frames, so that the page never blocks. A classic worker, as emscripten's pthreads need.
// Messages in: {open: {kind: "file", name, bytes} | {kind: "nifti", header, voxels} | {kind:
// "builtin", name, size}}, {step: K}, {render: request}, {preset: name}. Out: {ready}, {opened:
// info, view}, {stepped: info}, {frame: stats, pixels, id}, {preset}, {error: message, id}.
importScripts("../node_modules/fflate/umd/index.js");  // gzip for the compiled readers

const threaded = self.crossOriginIsolated === true;  // SharedArrayBuffer: the -pthread module
const script = new URL(threaded ? "../wasm/isocast-mt.js" : "../wasm/isocast-st.js", location.href);
importScripts(script.href);

let wasm = null, session = null;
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

function handle(msg) {
  if (msg.open) {
    const o = msg.open;
    forget();
    const info = o.kind === "builtin" ? answer(session.openBuiltin(o.name, o.size))
               : o.kind === "nifti" ? openNifti(o.header, new Uint8Array(o.voxels))
                                    : openFile(o.name, new Uint8Array(o.bytes));
    if (info.time_steps < 2) forget();  // a 3-D volume's file is not needed again
    opened(info);
  } else if (msg.step !== undefined) {
    postMessage({stepped: step(msg.step)});
  } else if (msg.render) {
    const stats = answer(session.render(JSON.stringify(msg.render)));
    const pixels = new Uint8ClampedArray(session.pixels());  // a copy: the view is the heap's
    postMessage({frame: stats, pixels, id: msg.id, request: msg.render}, [pixels.buffer]);
  } else if (msg.preset) {
    postMessage({preset: answer(session.preset(msg.preset)), id: msg.id});
  }
}

onmessage = (e) => {
  try {
    handle(e.data);
  } catch (err) {
    postMessage({error: String(err && err.message || err), id: e.data.id});
  }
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
