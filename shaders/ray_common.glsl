// The per-ray work shared by the GL kernels: the same semantics, operation for operation, as the
// CPU reference in src/cpu/ray_kernel.h and src/cpu/sampler.h (algorithm.md §1): rays on the
// lattice t_in + k*h, crossings between consecutive samples, bisection refinement, headlight
// shading and front-to-back compositing. `precise` keeps the compiler from fusing a*b+c into
// an fma where the CPU rounds twice; the CPU build does not contract either.
//
// Variants (#define in front, src/gl/gl_renderer.cpp): ISOCAST_STATS (sample counters),
// ISOCAST_VOLUME_UINT / _INT / _FLOAT (how texelFetch reads the volume), ISOCAST_HW_LINEAR
// (hardware trilinear filtering instead of the 8 texelFetch), ISOCAST_RECORD_CROSSINGS (pass 1),
// ISOCAST_BRICKED (the volume in bricks in an atlas, src/gl/volume_texture.h).

layout(std140, binding = 0) uniform FrameBlock {
  FrameParams P;
};

// The volume; bricked, the atlas its bricks are packed into.
#if defined(ISOCAST_HW_LINEAR)
layout(binding = 0) uniform sampler3D u_volume;  // normalized view, GL_LINEAR
#elif defined(ISOCAST_VOLUME_UINT)
layout(binding = 0) uniform usampler3D u_volume;  // integer view of R8 / R16: exact values
#elif defined(ISOCAST_VOLUME_INT)
layout(binding = 0) uniform isampler3D u_volume;  // integer view of R8_SNORM / R16_SNORM
#else
layout(binding = 0) uniform sampler3D u_volume;  // R32F
#endif

#ifdef ISOCAST_BRICKED
layout(std430, binding = 2) readonly buffer BrickBuffer {
  ivec4 brick_offset[];  // per brick: atlas minus volume coordinates of its voxels
};
#endif

#ifdef ISOCAST_STATS
layout(std430, binding = 3) buffer CounterBuffer {
  uint counters[2 * ISOCAST_COUNTER_COUNT];
};
#endif

const float kInf = uintBitsToFloat(0x7F800000u);
const float kFloatMax = uintBitsToFloat(0x7F7FFFFFu);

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

// Voxel centres at integer coordinates; positions clamped to [0, n-1] per axis.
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

// Central differences one voxel apart, in index space (6 samples).
vec3 gradient(vec3 p) {
  precise const vec3 px = vec3(p.x + 1.0, p.y, p.z), mx = vec3(p.x - 1.0, p.y, p.z);
  precise const vec3 py = vec3(p.x, p.y + 1.0, p.z), my = vec3(p.x, p.y - 1.0, p.z);
  precise const vec3 pz = vec3(p.x, p.y, p.z + 1.0), mz = vec3(p.x, p.y, p.z - 1.0);
  precise const vec3 g = vec3(sample_volume(px) - sample_volume(mx),
                              sample_volume(py) - sample_volume(my),
                              sample_volume(pz) - sample_volume(mz));
  return g;
}

// ---------------------------------------------------------------- counters (stats variant)

uint g_samples = 0u;  // this invocation's marching and refinement samples
uint g_shading = 0u;  // this invocation's gradient samples

#ifdef ISOCAST_STATS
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
#define ISOCAST_COUNT(var) ++var
#else
void counters_begin() {}
void count_add(int counter, uint v) {}
void counters_end() {}
#define ISOCAST_COUNT(var)
#endif

// ---------------------------------------------------------------- the ray (cpu make_ray)

vec3 r_o, r_d, r_dir_world;
float r_t_in = 0.0, r_h = 1.0;
int r_count = 0;

float ray_t(int k) {
  precise const float t = r_t_in + float(k) * r_h;
  return t;
}
vec3 ray_at(float t) {
  precise const vec3 p = r_o + r_d * t;
  return p;
}

// The ray through the centre of pixel (px, py), in index space, per Camera::ray + make_ray.
// The CPU builds it in double and rounds once; here it is float throughout (a few ulps apart).
void make_ray(float px, float py) {
  precise const float sx = (px + 0.5) * P.screen.x + P.screen.y;
  precise const float sy = (py + 0.5) * P.screen.z + P.screen.w;
  if (P.config.y != 0) {
    r_o = P.eye.xyz + P.right.xyz * sx + P.up.xyz * sy;
    r_d = P.forward.xyz;
    r_dir_world = P.world_forward.xyz;
  } else {
    // |forward + right*sx + up*sy| = sqrt(1 + sx^2 + sy^2): the basis is orthonormal.
    precise const float inv_len = 1.0 / sqrt(1.0 + sx * sx + sy * sy);
    r_o = P.eye.xyz;
    r_d = (P.forward.xyz + P.right.xyz * sx + P.up.xyz * sy) * inv_len;
    r_dir_world = (P.world_forward.xyz + P.world_right.xyz * sx + P.world_up.xyz * sy) * inv_len;
  }
  r_h = P.box_hi.w;
  r_t_in = 0.0;
  r_count = 0;
  // Slab test against the box of voxel centres, in float as the CPU does it.
  float t0 = 0.0, t1 = kFloatMax;
  for (int a = 0; a < 3; ++a) {
    const float oa = r_o[a], da = r_d[a], hi = P.box_hi[a];
    if (da == 0.0) {
      if (oa < 0.0 || oa > hi) return;
      continue;
    }
    precise const float inv = 1.0 / da;
    precise float ta = (0.0 - oa) * inv;
    precise float tb = (hi - oa) * inv;
    if (ta > tb) {
      const float tmp = ta;
      ta = tb;
      tb = tmp;
    }
    t0 = t0 < ta ? ta : t0;
    t1 = tb < t1 ? tb : t1;
  }
  if (!(t1 >= t0)) return;
  r_t_in = t0;
  precise const float span = (t1 - t0) / r_h;
  r_count = int(span) + 1;
}

// ---------------------------------------------------------------- the result (cpu RayResult)

vec4 g_acc = vec4(0);  // premultiplied colour, composited front to back
float g_depth = kInf;
int g_layer = -1;
#ifdef ISOCAST_RECORD_CROSSINGS
int g_crossing_count = 0;
uint g_crossings[ISOCAST_MAX_CROSSINGS];
bool g_overflow = false;
#endif

bool ray_done() {
  return g_acc.a >= ISOCAST_OPAQUE_ALPHA;
}
bool above(float f, float iso) {
  return f >= iso;
}

float sample_k(int k) {
  ISOCAST_COUNT(g_samples);
  return sample_volume(ray_at(ray_t(k)));
}

bool crossed_any(float a, float b) {
  for (int s = 0; s < P.dims.w; ++s)
    if (above(a, P.iso[s].x) != above(b, P.iso[s].x)) return true;
  return false;
}

// Bisection inside [t(k-1), t(k)], then a linear step between the bracket's ends.
float refine(int k, float f_lo, float f_hi, float iso) {
  float t_lo = ray_t(k - 1), t_hi = ray_t(k);
  const bool side_lo = above(f_lo, iso);
  for (int i = 0; i < P.config.x; ++i) {
    precise const float t_mid = 0.5 * (t_lo + t_hi);
    ISOCAST_COUNT(g_samples);
    const float f_mid = sample_volume(ray_at(t_mid));
    if (above(f_mid, iso) == side_lo) {
      t_lo = t_mid;
      f_lo = f_mid;
    } else {
      t_hi = t_mid;
      f_hi = f_mid;
    }
  }
  precise const float denom = f_hi - f_lo;
  precise const float w = denom != 0.0 ? clamp((iso - f_lo) / denom, 0.0, 1.0) : 0.5;
  precise const float t = t_lo + w * (t_hi - t_lo);
  return t;
}

void composite(float t, int s) {
  if (g_layer < 0) {
    g_depth = t;
    g_layer = s;
  }
  const vec3 g = gradient(ray_at(t));
  g_shading += 6u;
  precise const vec3 n = vec3(
      P.normal_row0.x * g.x + P.normal_row0.y * g.y + P.normal_row0.z * g.z,
      P.normal_row1.x * g.x + P.normal_row1.y * g.y + P.normal_row1.z * g.z,
      P.normal_row2.x * g.x + P.normal_row2.y * g.y + P.normal_row2.z * g.z);
  precise const float len = sqrt(n.x * n.x + n.y * n.y + n.z * n.z);
  // Headlight: light and viewer at the eye, both sides of the surface lit.
  precise const float nd = n.x * r_dir_world.x + n.y * r_dir_world.y + n.z * r_dir_world.z;
  precise const float ndotl = len > 0.0 ? abs(nd) / len : 1.0;
  precise const float light = P.shading.x + P.shading.y * ndotl;
  precise const float spec = P.shading.z * pow(ndotl, P.shading.w);
  const vec4 c = P.color[s];
  precise const float w = (1.0 - g_acc.a) * c.a;
  precise const vec3 lit = min(c.rgb * light + spec, vec3(1.0));
  precise const vec4 acc = g_acc + vec4(w * lit, w);
  g_acc = acc;
}

// Handles every surface crossed between samples k-1 and k, nearest first. Returns true when
// stop_surface was among them.
bool composite_segment(int k, float f_prev, float f_cur, int stop_surface) {
  float hit_t[ISOCAST_MAX_SURFACES];
  int hit_s[ISOCAST_MAX_SURFACES];
  bool hit_rising[ISOCAST_MAX_SURFACES];
  int n = 0;
  for (int s = 0; s < P.dims.w; ++s) {
    const float iso = P.iso[s].x;
    const bool a = above(f_prev, iso), b = above(f_cur, iso);
    if (a != b) {
      hit_t[n] = refine(k, f_prev, f_cur, iso);
      hit_s[n] = s;
      hit_rising[n] = b;
      ++n;
    }
  }
  // Nearest first; insertion sort, as n is almost always 1.
  for (int i = 1; i < n; ++i)
    for (int j = i; j > 0 && hit_t[j] < hit_t[j - 1]; --j) {
      const float t = hit_t[j];
      hit_t[j] = hit_t[j - 1];
      hit_t[j - 1] = t;
      const int s = hit_s[j];
      hit_s[j] = hit_s[j - 1];
      hit_s[j - 1] = s;
      const bool r = hit_rising[j];
      hit_rising[j] = hit_rising[j - 1];
      hit_rising[j - 1] = r;
    }
  bool stop = false;
  for (int i = 0; i < n && !ray_done(); ++i) {
    composite(hit_t[i], hit_s[i]);
#ifdef ISOCAST_RECORD_CROSSINGS
    if (g_crossing_count < ISOCAST_MAX_CROSSINGS) {
      g_crossings[g_crossing_count++] = uint(k) | (hit_rising[i] ? ISOCAST_CROSSING_RISING : 0u) |
                                        (uint(hit_s[i]) << ISOCAST_CROSSING_SURFACE_SHIFT);
    } else {
      g_overflow = true;
    }
#endif
    stop = stop || hit_s[i] == stop_surface;
  }
  return stop;
}

// Marches from sample k (value fk, already taken) towards the exit, compositing every crossing.
// Stops at the exit, when opaque, or (stop_surface >= 0) right after crossing that surface.
// Returns the first sample index past the last crossing handled, or r_count at the exit.
int march(int k, float fk, int stop_surface) {
  float prev = fk;
  for (int kk = k + 1; kk < r_count; ++kk) {
    const float cur = sample_k(kk);
    if (crossed_any(prev, cur)) {
      const bool stop = composite_segment(kk, prev, cur, stop_surface);
      if (stop || ray_done()) return kk;
    }
    prev = cur;
  }
  return r_count;
}

// The paper's Fig. 3: from a predicted start k, if the sample there is already past `surface`
// (on the side a `rising` crossing leads to), step back towards the eye to the last sample
// before it. Returns that index (its value in fk), or -1 if none exists down to k_floor.
int back_off(int k, int k_floor, int surface, bool rising, out float fk) {
  const float iso = P.iso[surface].x;
  fk = 0.0;
  for (; k >= k_floor; --k) {
    fk = sample_k(k);
    if (above(fk, iso) != rising) return k;
  }
  return -1;
}

// cpu finalize(): un-premultiply over the background, round to 8 bits as the CPU does.
uvec4 finalize_rgba8() {
  const vec4 bg = P.background;
  precise const float rest = (1.0 - g_acc.a) * bg.a;
  precise const float a = g_acc.a + rest;
  precise const vec3 premul = g_acc.rgb + rest * bg.rgb;
  precise const vec3 v = a > 0.0 ? premul / a : vec3(0);
  precise const vec3 rgb = clamp(v, 0.0, 1.0) * 255.0 + 0.5;
  precise const float a8 = clamp(a, 0.0, 1.0) * 255.0 + 0.5;
  return uvec4(uvec3(rgb), uint(a8));
}

uint pack_rgba8(uvec4 c) {
  return c.r | (c.g << 8) | (c.b << 16) | (c.a << 24);
}
uvec4 unpack_rgba8(uint p) {
  return uvec4(p & 0xFFu, (p >> 8) & 0xFFu, (p >> 16) & 0xFFu, p >> 24);
}
