// The GL kernels' resources and what only the GPU does: the frame's uniform block, the volume
// texture (or its bricked atlas) read by texelFetch, T's storage buffer, and the stats variant's
// sample counters. Pasted after shim.h and contract.h, before gpu_sampling.glsl and the shared
// kernel files (src/gl/gl_renderer.cpp lists them).
//
// Variants (#define in front): ISOCAST_STATS (sample counters), ISOCAST_VOLUME_UINT / _INT (how
// texelFetch reads the volume; float otherwise), ISOCAST_HW_LINEAR (the texture unit's
// trilinear filter instead of 8 texelFetch), ISOCAST_BRICKED (the volume in bricks in an atlas,
// src/gl/volume_texture.h), ISOCAST_METHOD_* (the kernel, shaders/raycast.comp).

layout(std140, binding = ISOCAST_BIND_FRAME) uniform FrameBlock {
  FrameParams P;
};

#if defined(ISOCAST_HW_LINEAR)
layout(binding = ISOCAST_UNIT_VOLUME) uniform sampler3D u_volume;  // normalized, GL_LINEAR
#elif defined(ISOCAST_VOLUME_UINT)
layout(binding = ISOCAST_UNIT_VOLUME) uniform usampler3D u_volume;  // R8UI / R16UI view: exact
#elif defined(ISOCAST_VOLUME_INT)
layout(binding = ISOCAST_UNIT_VOLUME) uniform isampler3D u_volume;  // R8I / R16I view: exact
#else
layout(binding = ISOCAST_UNIT_VOLUME) uniform sampler3D u_volume;  // R32F
#endif

#ifdef ISOCAST_BRICKED
layout(std430, binding = ISOCAST_BIND_BRICKS) readonly buffer BrickBuffer {
  ivec4 brick_offset[];  // per brick: atlas minus volume coordinates of its voxels
};
#endif

// The min-max pyramid's words (kernel_walk.glsl); a one-word stand-in when skipping is off.
layout(std430, binding = ISOCAST_BIND_PYRAMID) readonly buffer PyramidBuffer {
  uint pyr[];
};
uint pyr_word(uint w) {
  return pyr[w];
}

#if defined(ISOCAST_METHOD_PASS1)
layout(std430, binding = ISOCAST_BIND_AUX) writeonly buffer AuxBuffer {
  AuxTexel aux[];
};
#elif defined(ISOCAST_METHOD_PASS2)
layout(std430, binding = ISOCAST_BIND_AUX) readonly buffer AuxBuffer {
  AuxTexel aux[];
};
// T as the shared kernels read it (kernel_twopass.glsl).
float aux_depth(uint t) { return aux[t].depth; }
uint aux_color(uint t) { return aux[t].color; }
uint aux_header(uint t) { return aux[t].header; }
float aux_t_in(uint t) { return aux[t].t_in; }
uint aux_crossing(uint t, int c) { return aux[t].crossings[c]; }
float aux_beam(uint t) { return aux[t].beam; }
#endif

// ---------------------------------------------------------------- sampling (cpu/sampler.h)

float fetch(ivec3 v) {
  return float(texelFetch(u_volume, v, 0).r);
}
#ifdef ISOCAST_BRICKED
ivec3 brick_offset_at(int b) {
  return brick_offset[b].xyz;
}
#endif

// The sampler itself (sample_volume, voxel_range, load_cell, voxel) is shaders/gpu_sampling.glsl,
// which the WebGL2 backend compiles too.

// ---------------------------------------------------------------- counters (stats variant)

#ifdef ISOCAST_STATS
layout(std430, binding = ISOCAST_BIND_COUNTERS) buffer CounterBuffer {
  uint counters[2 * ISOCAST_COUNTER_COUNT];
};
shared uint s_counts[ISOCAST_COUNTER_COUNT];

void counters_begin() {
  if (gl_LocalInvocationIndex < uint(ISOCAST_COUNTER_COUNT)) s_counts[gl_LocalInvocationIndex] = 0u;
  barrier();
}
void count_add(int counter, uint v) {
  if (v != 0u) atomicAdd(s_counts[counter], v);
}
// Per work group: one 64-bit add per counter, the carry detected on the low word.
void counters_end() {
  barrier();
  if (gl_LocalInvocationIndex < uint(ISOCAST_COUNTER_COUNT)) {
    const uint c = gl_LocalInvocationIndex;
    const uint v = s_counts[c];
    if (v != 0u) {
      const uint old = atomicAdd(counters[2u * c], v);
      if (old + v < old) atomicAdd(counters[2u * c + 1u], 1u);
    }
  }
}
#else
void counters_begin() {}
void count_add(int counter, uint v) {}
void counters_end() {}
#endif
