// The WebGL2 context of the page's worker, on an OffscreenCanvas (the passes draw into their
// own framebuffers; the page shows the frame on its 2-D canvas), what GPU it runs on, and its
// limits. Software rasterizers are told by the renderer's name.
export const SOFTWARE = /SwiftShader|llvmpipe|softpipe|Software Rasterizer|Basic Render Driver/i;

// {gl, renderer, software, limits, timer} or {error} saying why there is no WebGL2 here.
export function createContext(onLost) {
  if (typeof OffscreenCanvas === "undefined")
    return {error: "this browser has no OffscreenCanvas in workers"};
  const canvas = new OffscreenCanvas(1, 1);
  let gl = null;
  try {
    gl = canvas.getContext("webgl2", {alpha: false, depth: false, stencil: false,
                                      antialias: false, powerPreference: "high-performance"});
  } catch (e) {
    return {error: `creating a WebGL2 context failed (${e.message || e})`};
  }
  if (!gl) return {error: "the browser gives no WebGL2 context"};
  canvas.addEventListener("webglcontextlost", (e) => {
    e.preventDefault();
    onLost();
  });
  const debug = gl.getExtension("WEBGL_debug_renderer_info");
  const renderer = String(gl.getParameter(debug ? debug.UNMASKED_RENDERER_WEBGL : gl.RENDERER));
  const viewport = gl.getParameter(gl.MAX_VIEWPORT_DIMS);
  const limits = {
    texture3d: gl.getParameter(gl.MAX_3D_TEXTURE_SIZE),
    texture2d: gl.getParameter(gl.MAX_TEXTURE_SIZE),
    renderbuffer: gl.getParameter(gl.MAX_RENDERBUFFER_SIZE),
    viewport: Math.min(viewport[0], viewport[1]),
    drawBuffers: gl.getParameter(gl.MAX_DRAW_BUFFERS),
    uniformBlock: gl.getParameter(gl.MAX_UNIFORM_BLOCK_SIZE),
  };
  if (limits.drawBuffers < 4)
    return {error: `${renderer} has ${limits.drawBuffers} draw buffers; T needs 4`};
  return {gl, canvas, renderer, software: SOFTWARE.test(renderer), limits,
          timer: gl.getExtension("EXT_disjoint_timer_query_webgl2"),
          lose: gl.getExtension("WEBGL_lose_context")};
}
