// Which backend draws the next frame, and why (the frame panel shows both): auto takes WebGL2
// on a hardware GPU, WebAssembly on a software rasterizer (slower there than the CPU kernels)
// or without WebGL2; webgl2 and wasm are taken as asked while they can be.
export function chooseBackend(wanted, gpu) {
  if (wanted === "wasm") return {backend: "wasm", reason: "backend=wasm asked"};
  if (gpu.lost)
    return {backend: "wasm", reason: "the WebGL2 context was lost: drawn in WebAssembly"};
  if (gpu.error)
    return {backend: "wasm", reason: `no WebGL2 (${gpu.error}): drawn in WebAssembly`};
  if (wanted === "webgl2")
    return {backend: "webgl2", reason: `backend=webgl2 asked, on ${gpu.renderer}`};
  if (gpu.software)
    return {backend: "wasm", reason: `auto: WebGL2 here is a software rasterizer ` +
                                     `(${gpu.renderer}): drawn in WebAssembly`};
  return {backend: "webgl2", reason: `auto: a hardware GPU (${gpu.renderer})`};
}
