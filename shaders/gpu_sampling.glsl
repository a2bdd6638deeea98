// The GPU backends' trilinear sampler (cpu/sampler.h on the CPU), shared by native GL
// (gl_volume.glsl) and WebGL2 (webgl_volume.glsl): voxels by texelFetch through the backend's
// `float fetch(ivec3 v)`, from the volume's texture or, bricked (ISOCAST_BRICKED), its atlas,
// whose per-brick offsets the backend gives as `ivec3 brick_offset_at(int b)`. The CPU's lerps
// in the CPU's order; ISOCAST_PRECISE keeps them from being fused where GLSL can say so.

#ifdef ISOCAST_BRICKED
// Where cell c's voxels are in the atlas, minus c: the brick that holds the cell whole (bricks
// overlap by one voxel) is the one it starts in, the last brick for the volume's far faces.
ivec3 atlas_offset(ivec3 c) {
  ivec3 b = min(c / P.brick_stride.xyz, P.bricks.xyz - 1);
  return brick_offset_at(b.x + P.bricks.x * (b.y + P.bricks.y * b.z));
}
#endif

// Voxel centres at integer coordinates; positions clamped to [0, n-1] per axis. The CPU's
// lerps in the CPU's order (cpu/sampler.h).
float sample_volume(vec3 p) {
#ifdef ISOCAST_HW_LINEAR
  // The texture's own filter (8-bit fractions on most GPUs): fast, not bit-exact.
  vec3 hi = P.box_hi.xyz;
  vec3 q = clamp(p, vec3(0), hi);
#ifdef ISOCAST_BRICKED
  vec3 a = q + vec3(atlas_offset(ivec3(q)));
  return texture(u_volume, (a + 0.5) / vec3(textureSize(u_volume, 0))).r;
#else
  return texture(u_volume, (q + 0.5) / (hi + 1.0)).r;
#endif
#else
  float x = clamp(p.x, 0.0, P.box_hi.x);
  float y = clamp(p.y, 0.0, P.box_hi.y);
  float z = clamp(p.z, 0.0, P.box_hi.z);
  int i = int(x), j = int(y), k = int(z);
  ISOCAST_PRECISE float fx = x - float(i), fy = y - float(j), fz = z - float(k);
  int i1 = i + 1 < P.dims.x ? i + 1 : i;
  int j1 = j + 1 < P.dims.y ? j + 1 : j;
  int k1 = k + 1 < P.dims.z ? k + 1 : k;
#ifdef ISOCAST_BRICKED
  ivec3 o = atlas_offset(ivec3(i, j, k));  // the same voxels, where the atlas holds them
#else
  ivec3 o = ivec3(0);
#endif
  float a000 = fetch(ivec3(i, j, k) + o), a100 = fetch(ivec3(i1, j, k) + o);
  float a010 = fetch(ivec3(i, j1, k) + o), a110 = fetch(ivec3(i1, j1, k) + o);
  float a001 = fetch(ivec3(i, j, k1) + o), a101 = fetch(ivec3(i1, j, k1) + o);
  float a011 = fetch(ivec3(i, j1, k1) + o), a111 = fetch(ivec3(i1, j1, k1) + o);
  ISOCAST_PRECISE float c00 = a000 + (a100 - a000) * fx;
  ISOCAST_PRECISE float c10 = a010 + (a110 - a010) * fx;
  ISOCAST_PRECISE float c01 = a001 + (a101 - a001) * fx;
  ISOCAST_PRECISE float c11 = a011 + (a111 - a011) * fx;
  ISOCAST_PRECISE float c0 = c00 + (c10 - c00) * fy;
  ISOCAST_PRECISE float c1 = c01 + (c11 - c01) * fy;
  ISOCAST_PRECISE float c = c0 + (c1 - c0) * fz;
  return c;
#endif
}

// The least and largest of voxel cell c's 8 voxels, as sample_volume reads them there (the far
// neighbours clamped; through the atlas when bricked; normalized on the filtered path).
// Voxel v (bit 0 x, bit 1 y, bit 2 z) of cell c, the far ones clamped to the volume, where
// the texture holds it (the atlas holds a cell's 8 voxels in the one brick of atlas_offset).
ivec3 cell_voxel(ivec3 c, int v) {
  ivec3 q = ivec3((v & 1) != 0 && c.x + 1 < P.dims.x ? c.x + 1 : c.x,
                        (v & 2) != 0 && c.y + 1 < P.dims.y ? c.y + 1 : c.y,
                        (v & 4) != 0 && c.z + 1 < P.dims.z ? c.z + 1 : c.z);
#ifdef ISOCAST_BRICKED
  return q + atlas_offset(c);
#else
  return q;
#endif
}

// The least and largest of a cell's 8 voxels; -/+ infinity where one is NaN.
vec2 range8(float v[8]) {
  float lo = v[0];
  float hi = v[0];
  bool nan_voxel = false;
  for (int i = 0; i < 8; ++i) {
    nan_voxel = nan_voxel || isnan(v[i]);
    lo = min(lo, v[i]);
    hi = max(hi, v[i]);
  }
  return nan_voxel ? vec2(-uintBitsToFloat(0x7F800000u), uintBitsToFloat(0x7F800000u)) : vec2(lo, hi);
}

vec2 voxel_range(ivec3 c) {
  float v[8];
  for (int i = 0; i < 8; ++i) v[i] = fetch(cell_voxel(c, i));
  return range8(v);
}

// The exact intersection's reads (kernel_exact.glsl): a voxel cell's 8 voxels by texelFetch,
// from the one brick that holds the cell, with their range (a GPU reads them once, so it keeps
// them: load_cell_voxels has nothing left to do), and single voxels, their index clamped.
float e_v[8];
vec2 load_cell(ivec3 c) {
  for (int v = 0; v < 8; ++v) e_v[v] = fetch(cell_voxel(c, v));
  return range8(e_v);
}
void load_cell_voxels(ivec3 c) {}
float voxel(ivec3 v) {
  ivec3 q = clamp(v, ivec3(0), ivec3(P.dims.x - 1, P.dims.y - 1, P.dims.z - 1));
#ifdef ISOCAST_BRICKED
  return fetch(q + atlas_offset(q));
#else
  return fetch(q);
#endif
}
float e_o[24];
void load_neighbours(ivec3 c) {
  for (int i = 0; i < 8; ++i) {
    ivec3 v = ivec3(c.x + (i & 1), c.y + ((i >> 1) & 1), c.z + ((i >> 2) & 1));
    e_o[3 * i] = voxel(ivec3((i & 1) == 0 ? v.x - 1 : v.x + 1, v.y, v.z));
    e_o[3 * i + 1] = voxel(ivec3(v.x, (i & 2) == 0 ? v.y - 1 : v.y + 1, v.z));
    e_o[3 * i + 2] = voxel(ivec3(v.x, v.y, (i & 4) == 0 ? v.z - 1 : v.z + 1));
  }
}

