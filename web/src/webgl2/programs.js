// The WebGL2 kernels' programs, assembled from the same shader files the native GL backend
// compiles (shaders/, which the web build copies beside the module: /wasm/shaders/), one per
// variant, compiled on first use and kept. A compile error names the file and line.
const COMMON = ["shim.h", "contract.h", "webgl_volume.glsl", "gpu_sampling.glsl",
                "kernel_lattice.glsl", "kernel_pixel.glsl", "kernel_ray.glsl", "kernel_walk.glsl",
                "kernel_march.glsl", "kernel_exact.glsl", "kernel_beam.glsl"];
const FILES = [...COMMON, "kernel_twopass.glsl", "webgl_passes.frag"];

// The full-screen triangle: three vertices from gl_VertexID, no buffers.
const VERTEX = `#version 300 es
void main() {
  gl_Position = vec4(float((gl_VertexID & 1) << 2) - 1.0, float((gl_VertexID & 2) << 1) - 1.0,
                     0.0, 1.0);
}
`;

// The texture units of the programs' samplers (webgl_volume.glsl).
export const UNITS = {u_volume: 0, u_pyramid: 1, u_bricks: 2, u_t0: 3, u_t1: 4, u_t2: 5, u_t3: 6};

export async function loadSources(base) {
  const texts = await Promise.all(FILES.map(async (f) => {
    const r = await fetch(new URL(f, base));
    if (!r.ok) throw new Error(`the page's shader ${f}: HTTP ${r.status}`);
    return r.text();
  }));
  return Object.fromEntries(FILES.map((f, i) => [f, texts[i]]));
}

export class Programs {
  constructor(gl, sources) {
    this.gl = gl;
    this.sources = sources;
    this.cache = new Map();
    this.vertex = null;
  }

  // method: "BASELINE" | "PASS1" | "PASS2"; format: the volume texture's ("u8", "i16", ...);
  // v: {bricked, exact, skip, certify}, what the variant fixes (webgl_passes.frag).
  get(method, format, v) {
    const key = `${method}/${format}/${v.bricked}/${v.exact}/${v.skip}/${v.certify}`;
    let p = this.cache.get(key);
    if (!p) {
      p = this.build(method, format, v);
      this.cache.set(key, p);
    }
    return p;
  }

  build(method, format, v) {
    const gl = this.gl;
    const defines = [`ISOCAST_METHOD_${method}`, "ISOCAST_STATS",
                     v.exact ? "ISOCAST_EXACT_ONLY" : "ISOCAST_SAMPLED_ONLY"];
    if (!v.skip) defines.push("ISOCAST_NO_SKIP");
    if (v.certify) defines.push("ISOCAST_CERTIFIED");
    if (method === "PASS1") defines.push("ISOCAST_RECORD_CROSSINGS");
    if (format === "u8" || format === "u16") defines.push("ISOCAST_VOLUME_UINT");
    if (format === "i8" || format === "i16") defines.push("ISOCAST_VOLUME_INT");
    if (v.bricked) defines.push("ISOCAST_BRICKED");
    let source = "#version 300 es\n" + defines.map((d) => `#define ${d} 1\n`).join("");
    const spans = [];
    let line = source.split("\n").length;
    const files = [...COMMON, ...(method === "PASS2" ? ["kernel_twopass.glsl"] : []),
                   "webgl_passes.frag"];
    for (const f of files) {
      const text = this.sources[f].endsWith("\n") ? this.sources[f] : this.sources[f] + "\n";
      spans.push({f, first: line, lines: text.split("\n").length - 1});
      line += text.split("\n").length - 1;
      source += text;
    }
    if (!this.vertex) this.vertex = compile(gl, gl.VERTEX_SHADER, VERTEX, []);
    const fragment = compile(gl, gl.FRAGMENT_SHADER, source, spans, defines.join(" "));
    const program = gl.createProgram();
    gl.attachShader(program, this.vertex);
    gl.attachShader(program, fragment);
    gl.linkProgram(program);
    gl.deleteShader(fragment);
    if (!gl.getProgramParameter(program, gl.LINK_STATUS))
      throw new Error(`WebGL2: the ${method} program failed to link: ` +
                      gl.getProgramInfoLog(program));
    gl.useProgram(program);
    for (const [name, unit] of Object.entries(UNITS)) {
      const at = gl.getUniformLocation(program, name);
      if (at) gl.uniform1i(at, unit);
    }
    const block = gl.getUniformBlockIndex(program, "FrameBlock");
    gl.uniformBlockBinding(program, block, 0);
    const blockBytes = gl.getActiveUniformBlockParameter(program, block,
                                                         gl.UNIFORM_BLOCK_DATA_SIZE);
    return {program, blockBytes};
  }
}

function compile(gl, type, source, spans, what = "vertex") {
  const shader = gl.createShader(type);
  gl.shaderSource(shader, source);
  gl.compileShader(shader);
  if (!gl.getShaderParameter(shader, gl.COMPILE_STATUS) && !gl.isContextLost()) {
    // ANGLE's log says "ERROR: 0:LINE: ..."; LINE is of the whole source.
    const log = gl.getShaderInfoLog(shader).replace(/0:(\d+):/g, (m, n) => {
      const s = spans.find((s) => n >= s.first && n < s.first + s.lines);
      return s ? `shaders/${s.f}:${n - s.first + 1}:` : m;
    });
    throw new Error(`WebGL2: the ${what} shader failed to compile: ${log}`);
  }
  return shader;
}
