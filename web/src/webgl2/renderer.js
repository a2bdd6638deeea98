// The WebGL2 backend's frame, as the native GL backend runs its passes (src/gl/gl_renderer.cpp),
// in fragment shaders over a full-screen triangle:
//   pass 1 draws T, one fragment a texel, into four RGBA32UI draw buffers (floats as bits);
//   T's header and count words are copied into a pixel-pack buffer behind a fence, at once;
//   pass 2 (or the baseline's one pass) draws the image into an RGBA32UI target from T;
//   while it draws, the worker reads T back and the module analyses it (the controller's input:
//   the next frame's n is chosen while this frame draws); then the image is read back the same
//   way, decoded and counted by the module, which answers the frame's stats.
// Times: GPU time per pass by EXT_disjoint_timer_query_webgl2 where the GPU has it, else the
// wall time from the pass's commands to its fence.
import {queryResult, signalled} from "./fences.js";
import {Programs, UNITS} from "./programs.js";
import {tableTexture, uploadVolume} from "./volume_texture.js";

function answer(text) {
  const value = JSON.parse(text);
  if (value && value.error) throw new Error(value.error);
  return value;
}

const SCRATCH_UNIT = 7;

// A target of integer words, `attachments` RGBA32UI textures of one size on one framebuffer.
class Target {
  constructor(gl, width, height, attachments) {
    this.width = width;
    this.height = height;
    this.textures = [];
    this.fbo = gl.createFramebuffer();
    gl.bindFramebuffer(gl.FRAMEBUFFER, this.fbo);
    gl.activeTexture(gl.TEXTURE0 + SCRATCH_UNIT);  // not one the kernels read
    for (let i = 0; i < attachments; ++i) {
      const t = gl.createTexture();
      gl.bindTexture(gl.TEXTURE_2D, t);
      gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
      gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
      gl.texStorage2D(gl.TEXTURE_2D, 1, gl.RGBA32UI, width, height);
      gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0 + i, gl.TEXTURE_2D, t, 0);
      this.textures.push(t);
    }
    this.buffers = this.textures.map((_, i) => gl.COLOR_ATTACHMENT0 + i);
    const status = gl.checkFramebufferStatus(gl.FRAMEBUFFER);
    if (status !== gl.FRAMEBUFFER_COMPLETE && !gl.isContextLost())
      throw new Error(`WebGL2: a ${width} x ${height} RGBA32UI target is incomplete ` +
                      `(0x${status.toString(16)})`);
  }
  matches(width, height) {
    return this.width === width && this.height === height;
  }
  release(gl) {
    gl.deleteFramebuffer(this.fbo);
    for (const t of this.textures) gl.deleteTexture(t);
  }
}

export class WebGL2Renderer {
  constructor(context, sources) {
    this.ctx = context;
    this.gl = context.gl;
    this.programs = new Programs(this.gl, sources);
    this.volume = null;      // the uploaded volume and its id (key and limits)
    this.refused = null;     // {id, message}: the volume the GPU refused, not tried again
    this.pyramid = null;     // {texture, key}
    this.aux = null;         // T
    this.image = null;
    const gl = this.gl;
    this.params = gl.createBuffer();
    this.tPack = gl.createBuffer();
    this.imagePack = gl.createBuffer();
    this.vao = gl.createVertexArray();
    this.queries = context.timer ? [gl.createQuery(), gl.createQuery()] : null;
  }

  // The session's volume as a texture, once per volume and `limits` (uploadVolume's); the
  // upload's ms. A volume refused (a limit it breaks) is refused again without a second try,
  // which could take the GPU's memory from the page again.
  ensureVolume(session, key, what, limits) {
    const id = `${key}/${limits.maxBrick}/${limits.max3d}`;
    if (this.volume && this.volume.id === id) return 0;
    if (this.refused && this.refused.id === id) throw new Error(this.refused.message);
    const gl = this.gl, t0 = performance.now();
    this.releaseVolume();
    const info = answer(session.gpuVolume());
    try {
      this.volume = {...uploadVolume(gl, info, session.gpuVoxels(), what, limits), id};
    } catch (e) {
      this.refused = {id, message: e.message};
      throw e;
    }
    return performance.now() - t0;
  }

  releaseVolume() {
    if (!this.volume) return;
    this.gl.deleteTexture(this.volume.texture);
    if (this.volume.bricks) this.gl.deleteTexture(this.volume.bricks);
    this.volume = null;
    this.releasePyramid();
  }

  releasePyramid() {
    if (this.pyramid) this.gl.deleteTexture(this.pyramid.texture);
    this.pyramid = null;
  }

  checkSize(width, height) {
    const l = this.ctx.limits;
    const max = Math.min(l.texture2d, l.renderbuffer, l.viewport);
    if (width > max || height > max)
      throw new Error(`a ${width} x ${height} image is larger than this GPU draws in one ` +
                      `target (MAX_TEXTURE_SIZE ${l.texture2d}, MAX_RENDERBUFFER_SIZE ` +
                      `${l.renderbuffer}, MAX_VIEWPORT_DIMS ${l.viewport})`);
  }

  draw(program, target, width, height) {
    const gl = this.gl;
    gl.bindFramebuffer(gl.DRAW_FRAMEBUFFER, target.fbo);
    gl.drawBuffers(target.buffers);
    gl.viewport(0, 0, width, height);
    gl.useProgram(program);
    gl.bindVertexArray(this.vao);
    gl.drawArrays(gl.TRIANGLES, 0, 3);
  }

  // Copies attachments of `target` into `pack` (4 words a texel each, one after the other)
  // and fences the copy.
  pack(target, attachments, pack) {
    const gl = this.gl;
    const bytes = target.width * target.height * 16;
    gl.bindBuffer(gl.PIXEL_PACK_BUFFER, pack);
    gl.bufferData(gl.PIXEL_PACK_BUFFER, bytes * attachments.length, gl.STREAM_READ);
    gl.bindFramebuffer(gl.READ_FRAMEBUFFER, target.fbo);
    attachments.forEach((a, i) => {
      gl.readBuffer(gl.COLOR_ATTACHMENT0 + a);
      gl.readPixels(0, 0, target.width, target.height, gl.RGBA_INTEGER, gl.UNSIGNED_INT,
                    i * bytes);
    });
    gl.bindBuffer(gl.PIXEL_PACK_BUFFER, null);
    return gl.fenceSync(gl.SYNC_GPU_COMMANDS_COMPLETE, 0);
  }

  // Reads `pack` (after its fence) into the module's buffer of `words` words.
  unpack(session, pack, words) {
    const gl = this.gl;
    const copy = new Uint32Array(words);  // WebGL writes no shared memory
    gl.bindBuffer(gl.PIXEL_PACK_BUFFER, pack);
    gl.getBufferSubData(gl.PIXEL_PACK_BUFFER, 0, copy);
    gl.bindBuffer(gl.PIXEL_PACK_BUFFER, null);
    session.gpuWords(words).set(copy);
  }

  beginQuery(i) {
    if (this.queries) this.gl.beginQuery(this.ctx.timer.TIME_ELAPSED_EXT, this.queries[i]);
  }
  endQuery() {
    if (this.queries) this.gl.endQuery(this.ctx.timer.TIME_ELAPSED_EXT);
  }

  // One frame of `request` (the worker's render request, with the volume's key, the forced
  // brick size and the choice's reason): the module's answer ({stats, fidelity}).
  async frame(session, request) {
    const gl = this.gl;
    const upload = this.ensureVolume(session, request.volumeKey, request.volumeName,
                                     {maxBrick: request.maxBrick || 0, max3d: request.max3d || 0});
    const v = this.volume;
    const plan = answer(session.gpuBegin(JSON.stringify({...request, bricks: v.grid,
                                                         stride: v.stride})));
    if (plan.growth)
      throw new Error("growth (two-pass, sampled, uncertified) needs atomics, which WebGL2 lacks");
    this.checkSize(plan.width, plan.height);
    const bricked = v.count > 1;
    const variant = {bricked, exact: plan.exact, skip: plan.skipping, certify: plan.certify};
    const first = this.programs.get(plan.twopass ? "PASS1" : "BASELINE", v.format, variant);
    const second = plan.twopass ? this.programs.get("PASS2", v.format, variant) : null;
    const params = session.gpuParams().slice();
    if (params.length !== first.blockBytes)
      throw new Error(`WebGL2: FrameParams is ${params.length} bytes, the kernels' block ` +
                      `${first.blockBytes}: the std140 layouts differ`);
    gl.bindBuffer(gl.UNIFORM_BUFFER, this.params);
    gl.bufferData(gl.UNIFORM_BUFFER, params, gl.DYNAMIC_DRAW);
    gl.bindBufferBase(gl.UNIFORM_BUFFER, 0, this.params);
    const pyramidKey = `${request.volumeKey}/${plan.pyramid_key}`;
    if (!this.pyramid || this.pyramid.key !== pyramidKey) {
      this.releasePyramid();
      this.pyramid = {key: pyramidKey,
                      texture: tableTexture(gl, UNITS.u_pyramid, session.gpuPyramid().slice(), 1,
                                            "R32UI", "RED_INTEGER", "UNSIGNED_INT",
                                            "the min-max pyramid")};
    }
    gl.activeTexture(gl.TEXTURE0 + UNITS.u_volume);
    gl.bindTexture(gl.TEXTURE_3D, v.texture);
    gl.activeTexture(gl.TEXTURE0 + UNITS.u_pyramid);
    gl.bindTexture(gl.TEXTURE_2D, this.pyramid.texture);
    if (bricked) {
      gl.activeTexture(gl.TEXTURE0 + UNITS.u_bricks);
      gl.bindTexture(gl.TEXTURE_2D, v.bricks);
    }
    if (!this.image || !this.image.matches(plan.width, plan.height)) {
      if (this.image) this.image.release(gl);
      this.image = new Target(gl, plan.width, plan.height, 1);
    }

    const t0 = performance.now();
    let tFence = null;
    if (plan.twopass) {
      if (!this.aux || !this.aux.matches(plan.aux_width, plan.aux_height)) {
        if (this.aux) this.aux.release(gl);
        this.aux = new Target(gl, plan.aux_width, plan.aux_height, 4);
      }
      for (let i = 0; i < 4; ++i) {  // T must not be bound for sampling while pass 1 draws it
        gl.activeTexture(gl.TEXTURE0 + UNITS.u_t0 + i);
        gl.bindTexture(gl.TEXTURE_2D, null);
      }
      this.beginQuery(0);
      this.draw(first.program, this.aux, plan.aux_width, plan.aux_height);
      this.endQuery();
      tFence = this.pack(this.aux, [0, 3], this.tPack);
      for (let i = 0; i < 4; ++i) {
        gl.activeTexture(gl.TEXTURE0 + UNITS.u_t0 + i);
        gl.bindTexture(gl.TEXTURE_2D, this.aux.textures[i]);
      }
    }
    this.beginQuery(plan.twopass ? 1 : 0);
    this.draw(plan.twopass ? second.program : first.program, this.image, plan.width, plan.height);
    this.endQuery();
    const imageFence = this.pack(this.image, [0], this.imagePack);
    gl.flush();

    let t1 = t0, analysisMs = 0;
    try {
      if (tFence) {
        t1 = await signalled(gl, tFence);
        const a0 = performance.now();
        this.unpack(session, this.tPack, 8 * plan.aux_width * plan.aux_height);
        answer(session.gpuAnalyze());  // while pass 2 draws
        analysisMs = performance.now() - a0;
      }
      const t2 = await signalled(gl, imageFence);
      if (gl.isContextLost()) throw new Error("the WebGL2 context was lost");
      const r0 = performance.now();
      this.unpack(session, this.imagePack, 4 * plan.width * plan.height);
      const readMs = performance.now() - r0;
      let pass1 = plan.twopass ? t1 - t0 : t2 - t0;
      let pass2 = plan.twopass ? Math.max(0, t2 - Math.max(t1 + analysisMs, t1)) : 0;
      let timing = "wall";
      if (this.queries) {
        const a = await queryResult(gl, this.ctx.timer, this.queries[0]);
        const b = plan.twopass ? await queryResult(gl, this.ctx.timer, this.queries[1]) : 0;
        if (a !== null && b !== null) {
          pass1 = a * 1e-6;
          pass2 = b * 1e-6;
          timing = "gpu";
        }
      }
      const out = answer(session.gpuEnd(JSON.stringify({
        renderer: `WebGL2: ${this.ctx.renderer}`, reason: request.reason, bricks: v.count,
        pass1_ms: pass1, pass2_ms: pass2,
        read_ms: readMs, analysis_wait_ms: 0, upload_ms: upload})));
      out.timing = timing;
      out.analysis_ms = analysisMs;
      out.wall_ms = performance.now() - t0;
      return out;
    } finally {
      if (tFence) gl.deleteSync(tFence);
      gl.deleteSync(imageFence);
    }
  }
}
