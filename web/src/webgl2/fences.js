// Waiting for the GPU without blocking: a fence is polled once per task (WebGL updates a sync
// object's status only between tasks), each poll a message to ourselves, which runs sooner than
// a timer.
const channel = new MessageChannel();
const waiting = [];
channel.port1.onmessage = () => waiting.shift()();
const nextTask = () => new Promise((resolve) => {
  waiting.push(resolve);
  channel.port2.postMessage(0);
});

// Resolves with performance.now() once `sync` is signalled; throws when the context is lost.
export async function signalled(gl, sync) {
  gl.flush();
  for (;;) {
    if (gl.isContextLost()) throw new Error("the WebGL2 context was lost");
    const s = gl.clientWaitSync(sync, 0, 0);
    if (s === gl.ALREADY_SIGNALED || s === gl.CONDITION_SATISFIED) return performance.now();
    if (s === gl.WAIT_FAILED) throw new Error("WebGL2: waiting for a fence failed");
    await nextTask();
  }
}

// A query's result once available (GPU time in ns), or null if the GPU was disjoint.
export async function queryResult(gl, timer, query) {
  while (!gl.getQueryParameter(query, gl.QUERY_RESULT_AVAILABLE)) {
    if (gl.isContextLost()) throw new Error("the WebGL2 context was lost");
    await nextTask();
  }
  const ns = gl.getQueryParameter(query, gl.QUERY_RESULT);
  return gl.getParameter(timer.GPU_DISJOINT_EXT) ? null : ns;
}
