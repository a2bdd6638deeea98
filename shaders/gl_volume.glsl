// The GL kernels' resources and what only the GPU does: the frame's uniform block, the volume
// texture (or its bricked atlas) and its trilinear sampling by texelFetch, T's storage buffer,
// and the stats variant's sample counters. Pasted after shim.h and contract.h, before the shared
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

#if defined(ISOCAST_METHOD_PASS1)
layout(std430, binding = ISOCAST_BIND_AUX) writeonly buffer AuxBuffer {
  AuxTexel aux[];
};
#elif defined(ISOCAST_METHOD_PASS2)
layout(std430, binding = ISOCAST_BIND_AUX) readonly buffer AuxBuffer {
  AuxTexel aux[];
};
#endif

// ---------------------------------------------------------------- sampling (cpu/sampler.h)

float fetch(ivec3 v) {
  return float(texelFetch(u_volume, v, 0).r);
}

#ifdef ISOCAST_BRICKED
// Where cell c's voxels are in the atlas, minus c: the brick that holds the cell whole (bricks
// overlap by one voxel) is the one it starts in, the last brick for the volume's far faces.
ivec3 atlas_offset(ivec3 c) {
  const ivec3 b = min(c / P.brick_stride.xyz, P.bricks.xyz - 1);
  return brick_offset[b.x + P.bricks.x * (b.y + P.bricks.y * b.z)].xyz;
}
#endif

// Voxel centres at integer coordinates; positions clamped to [0, n-1] per axis. The CPU's
// lerps in the CPU's order (cpu/sampler.h); `precise` keeps them from being fused.
float sample_volume(vec3 p) {
#ifdef ISOCAST_HW_LINEAR
  // The texture's own filter (8-bit fractions on most GPUs): fast, not bit-exact.
  const vec3 hi = P.box_hi.xyz;
  const vec3 q = clamp(p, vec3(0), hi);
#ifdef ISOCAST_BRICKED
  const vec3 a = q + vec3(atlas_offset(ivec3(q)));
  return texture(u_volume, (a + 0.5) / vec3(textureSize(u_volume, 0))).r;
#else
  return texture(u_volume, (q + 0.5) / (hi + 1.0)).r;
#endif
#else
  const float x = clamp(p.x, 0.0, P.box_hi.x);
  const float y = clamp(p.y, 0.0, P.box_hi.y);
  const float z = clamp(p.z, 0.0, P.box_hi.z);
  const int i = int(x), j = int(y), k = int(z);
  precise const float fx = x - float(i), fy = y - float(j), fz = z - float(k);
  const int i1 = i + 1 < P.dims.x ? i + 1 : i;
  const int j1 = j + 1 < P.dims.y ? j + 1 : j;
  const int k1 = k + 1 < P.dims.z ? k + 1 : k;
#ifdef ISOCAST_BRICKED
  const ivec3 o = atlas_offset(ivec3(i, j, k));  // the same voxels, where the atlas holds them
#else
  const ivec3 o = ivec3(0);
#endif
  const float a000 = fetch(ivec3(i, j, k) + o), a100 = fetch(ivec3(i1, j, k) + o);
  const float a010 = fetch(ivec3(i, j1, k) + o), a110 = fetch(ivec3(i1, j1, k) + o);
  const float a001 = fetch(ivec3(i, j, k1) + o), a101 = fetch(ivec3(i1, j, k1) + o);
  const float a011 = fetch(ivec3(i, j1, k1) + o), a111 = fetch(ivec3(i1, j1, k1) + o);
  precise const float c00 = a000 + (a100 - a000) * fx;
  precise const float c10 = a010 + (a110 - a010) * fx;
  precise const float c01 = a001 + (a101 - a001) * fx;
  precise const float c11 = a011 + (a111 - a011) * fx;
  precise const float c0 = c00 + (c10 - c00) * fy;
  precise const float c1 = c01 + (c11 - c01) * fy;
  precise const float c = c0 + (c1 - c0) * fz;
  return c;
#endif
}

// The least and largest of voxel cell c's 8 voxels, as sample_volume reads them there (the far
// neighbours clamped; through the atlas when bricked; normalized on the filtered path).
// Voxel v (bit 0 x, bit 1 y, bit 2 z) of cell c, the far ones clamped to the volume, where
// the texture holds it (the atlas holds a cell's 8 voxels in the one brick of atlas_offset).
ivec3 cell_voxel(ivec3 c, int v) {
  const ivec3 q = ivec3((v & 1) != 0 && c.x + 1 < P.dims.x ? c.x + 1 : c.x,
                        (v & 2) != 0 && c.y + 1 < P.dims.y ? c.y + 1 : c.y,
                        (v & 4) != 0 && c.z + 1 < P.dims.z ? c.z + 1 : c.z);
#ifdef ISOCAST_BRICKED
  return q + atlas_offset(c);
#else
  return q;
#endif
}

vec2 voxel_range(ivec3 c) {
  float lo = uintBitsToFloat(0x7F800000u);
  float hi = -lo;
  for (int v = 0; v < 8; ++v) {
    const float f = fetch(cell_voxel(c, v));
    if (isnan(f)) return vec2(-uintBitsToFloat(0x7F800000u), uintBitsToFloat(0x7F800000u));
    lo = min(lo, f);
    hi = max(hi, f);
  }
  return vec2(lo, hi);
}

// The exact intersection's reads (kernel_exact.glsl): a voxel cell's 8 voxels by texelFetch,
// from the one brick that holds the cell, and single voxels, their index clamped.
float e_v[8];
void load_cell(ivec3 c) {
  for (int v = 0; v < 8; ++v) e_v[v] = fetch(cell_voxel(c, v));
}
float voxel(ivec3 v) {
  const ivec3 q = clamp(v, ivec3(0), ivec3(P.dims.x - 1, P.dims.y - 1, P.dims.z - 1));
#ifdef ISOCAST_BRICKED
  return fetch(q + atlas_offset(q));
#else
  return fetch(q);
#endif
}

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
