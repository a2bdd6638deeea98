// The WebGL2 (GLSL ES 3.00) kernels' resources, as gl_volume.glsl is native GL's: the frame's
// uniform block, the volume (or its bricked atlas) as an integer or float 3-D texture read by
// texelFetch, T as four RGBA32UI textures, the pyramid's words and the bricks' offsets as 2-D
// integer textures. Pasted after shim.h and contract.h, before gpu_sampling.glsl and the shared
// kernels (web/src/webgl2/programs.js lists them); ES has no binding qualifiers, so the page
// binds units and the block by name.
//
// Variants (#define in front): ISOCAST_VOLUME_UINT / _INT (R8UI, R16UI / R8I, R16I; R32F
// otherwise), ISOCAST_BRICKED, ISOCAST_METHOD_* (webgl_passes.frag). ISOCAST_STATS is always on:
// each pixel's counts go out beside it, so the GPU keeps them without atomics.

layout(std140) uniform FrameBlock {
  FrameParams P;
};

#if defined(ISOCAST_VOLUME_UINT)
uniform highp usampler3D u_volume;
#elif defined(ISOCAST_VOLUME_INT)
uniform highp isampler3D u_volume;
#else
uniform highp sampler3D u_volume;
#endif
uniform highp usampler2D u_pyramid;  // word w at (w % width, w / width)
uniform highp isampler2D u_bricks;   // brick b's atlas offset at (b % width, b / width)

float fetch(ivec3 v) {
  return float(texelFetch(u_volume, v, 0).r);
}

ivec2 word_at(uint w, ivec2 size) {
  return ivec2(int(w % uint(size.x)), int(w / uint(size.x)));
}

uint pyr_word(uint w) {
  return texelFetch(u_pyramid, word_at(w, textureSize(u_pyramid, 0)), 0).r;
}

#ifdef ISOCAST_BRICKED
ivec3 brick_offset_at(int b) {
  return texelFetch(u_bricks, word_at(uint(b), textureSize(u_bricks, 0)), 0).xyz;
}
#endif

// T's texel: t0 (depth, color, header, t_in), t1 and t2 the crossings, t3 (beam, and pass 1's
// counts: samples + voxel reads, cell steps | beam steps << 16, beam cells).
#if defined(ISOCAST_METHOD_PASS2)
uniform highp usampler2D u_t0;
uniform highp usampler2D u_t1;
uniform highp usampler2D u_t2;
uniform highp usampler2D u_t3;
ivec2 texel_at(uint t) {
  return ivec2(int(t % uint(P.image.z)), int(t / uint(P.image.z)));
}
float aux_depth(uint t) { return uintBitsToFloat(texelFetch(u_t0, texel_at(t), 0).x); }
uint aux_color(uint t) { return texelFetch(u_t0, texel_at(t), 0).y; }
uint aux_header(uint t) { return texelFetch(u_t0, texel_at(t), 0).z; }
float aux_t_in(uint t) { return uintBitsToFloat(texelFetch(u_t0, texel_at(t), 0).w); }
uint aux_crossing(uint t, int c) {
  uvec4 q = c < 4 ? texelFetch(u_t1, texel_at(t), 0) : texelFetch(u_t2, texel_at(t), 0);
  int i = c < 4 ? c : c - 4;
  return q[i];
}
float aux_beam(uint t) { return uintBitsToFloat(texelFetch(u_t3, texel_at(t), 0).x); }
#endif

// The native kernels' counters are storage-buffer atomics, which ES lacks; here every pixel
// writes its own (webgl_passes.frag), and the page sums them.
void counters_begin() {}
void count_add(int counter, uint v) {}
void counters_end() {}
