// The GL kernels: the baseline (algorithm.md §1) and the two passes of Belyaev, Smirnov,
// Shubnikov, Smirnova, "Adaptive Algorithm for Accelerating Direct Isosurface Rendering on GPU",
// J. Electronic Science and Technology 16(3), 2018 (algorithm.md §2), as src/cpu/baseline.cpp and
// src/cpu/twopass.cpp implement them. One method per build: ISOCAST_METHOD_BASELINE,
// ISOCAST_METHOD_PASS1, ISOCAST_METHOD_PASS2, or one round of the growth of src/cpu/growth.h in
// two kernels, ISOCAST_METHOD_GROW_LIST then ISOCAST_METHOD_GROW; #defined in front by the host.

layout(local_size_x = ISOCAST_LOCAL_SIZE, local_size_y = ISOCAST_LOCAL_SIZE) in;

#if defined(ISOCAST_METHOD_BASELINE) || defined(ISOCAST_METHOD_PASS2)
layout(binding = 0, rgba8) uniform writeonly image2D u_color;
layout(binding = 1, r32f) uniform writeonly image2D u_depth;
layout(binding = 2, r8i) uniform writeonly iimage2D u_layer;
layout(binding = 3, r8ui) uniform writeonly uimage2D u_class;
#elif defined(ISOCAST_METHOD_GROW)
layout(binding = 0, rgba8) uniform writeonly image2D u_color;
layout(binding = 1, r32f) uniform writeonly image2D u_depth;
layout(binding = 2, r8i) uniform writeonly iimage2D u_layer;
layout(binding = 3, r8ui) uniform uimage2D u_class;
#endif
#if defined(ISOCAST_METHOD_BASELINE) || defined(ISOCAST_METHOD_PASS2) || \
    defined(ISOCAST_METHOD_GROW)

void store_pixel(ivec2 p, uvec4 rgba8, float depth, int layer, int cls) {
  imageStore(u_color, p, vec4(rgba8) / 255.0);  // exact: GL rounds back to the same byte
  imageStore(u_depth, p, vec4(depth));
  imageStore(u_layer, p, ivec4(layer));
  imageStore(u_class, p, uvec4(uint(cls)));
}
#endif

// Growth's state per pixel: the first lattice sample searched from (ISOCAST_NOT_SEARCHED if
// never), and the round the pixel was found in (0: pass 2; -1: not found).
#if defined(ISOCAST_METHOD_PASS2) && defined(ISOCAST_GROWTH)
layout(binding = 4, r32i) uniform writeonly iimage2D u_searched;
layout(binding = 5, r32i) uniform writeonly iimage2D u_found;
#elif defined(ISOCAST_METHOD_GROW)
layout(binding = 4, r32i) uniform iimage2D u_searched;
layout(binding = 5, r32i) uniform iimage2D u_found;
#elif defined(ISOCAST_METHOD_GROW_LIST)
layout(binding = 4, r32i) uniform readonly iimage2D u_searched;
layout(binding = 5, r32i) uniform readonly iimage2D u_found;
#endif
#if defined(ISOCAST_METHOD_PASS2) && defined(ISOCAST_GROWTH)
void store_growth_state(ivec2 p, int searched, bool hit) {
  imageStore(u_searched, p, ivec4(searched));
  imageStore(u_found, p, ivec4(hit ? 0 : -1));
}
#else
void store_growth_state(ivec2 p, int searched, bool hit) {}
#endif

#if defined(ISOCAST_METHOD_PASS1)
layout(std430, binding = 1) writeonly buffer AuxBuffer {
  AuxTexel T[];
};
#elif defined(ISOCAST_METHOD_PASS2)
layout(std430, binding = 1) readonly buffer AuxBuffer {
  AuxTexel T[];
};
#endif

// ---------------------------------------------------------------- baseline

#if defined(ISOCAST_METHOD_BASELINE)
void main() {
  counters_begin();
  const ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (p.x < P.image.x && p.y < P.image.y) {
    make_ray(float(p.x), float(p.y));
    if (r_count > 0) march(0, sample_k(0), -1);
    store_pixel(p, finalize_rgba8(), g_depth, g_layer, ISOCAST_CLASS_TRACED);
    count_add(ISOCAST_COUNTER_PASS2, g_samples);
    count_add(ISOCAST_COUNTER_CLASS_SAMPLES + ISOCAST_CLASS_TRACED, g_samples);
    count_add(ISOCAST_COUNTER_SHADING, g_shading);
  }
  counters_end();
}
#endif

// ---------------------------------------------------------------- pass 1: T

#if defined(ISOCAST_METHOD_PASS1)
// The rays of pixels (n*i, n*j), traced as the baseline traces them, kept whole in T.
void main() {
  counters_begin();
  const ivec2 t = ivec2(gl_GlobalInvocationID.xy);
  if (t.x < P.image.z && t.y < P.image.w) {
    const int n = P.config.z;
    make_ray(float(n * t.x), float(n * t.y));
    if (r_count > 0) march(0, sample_k(0), -1);
    const uint idx = uint(t.y) * uint(P.image.z) + uint(t.x);
    T[idx].depth = g_depth;
    T[idx].color = pack_rgba8(finalize_rgba8());
    T[idx].header = uint(g_layer + 1) | (uint(g_crossing_count) << ISOCAST_HEADER_COUNT_SHIFT) |
                    (g_overflow ? ISOCAST_HEADER_OVERFLOW : 0u) |
                    (ray_done() ? ISOCAST_HEADER_DONE : 0u);
    T[idx].t_in = r_t_in;
    for (int c = 0; c < ISOCAST_MAX_CROSSINGS; ++c)
      T[idx].crossings[c] = c < g_crossing_count ? g_crossings[c] : 0u;
    count_add(ISOCAST_COUNTER_PASS1, g_samples);
    count_add(ISOCAST_COUNTER_SHADING, g_shading);
  }
  counters_end();
}
#endif

// ---------------------------------------------------------------- pass 2

#if defined(ISOCAST_METHOD_PASS2)
uint texel_index(int i, int j) {
  return uint(j) * uint(P.image.z) + uint(i);
}
bool texel_hit(uint t) {
  return (T[t].header & 0xFu) != 0u;
}
int texel_count(uint t) {
  return int((T[t].header >> ISOCAST_HEADER_COUNT_SHIFT) & 0xFu);
}
int crossing_k(uint c) {
  return int(c & ISOCAST_CROSSING_K_MASK);
}
int crossing_surface(uint c) {
  return int(c >> ISOCAST_CROSSING_SURFACE_SHIFT);
}
bool crossing_rising(uint c) {
  return (c & ISOCAST_CROSSING_RISING) != 0u;
}
// cpu crossing_t(): the distance along texel t's ray of the sample past its crossing c.
float crossing_t(uint t, uint c) {
  precise const float at = T[t].t_in + float(crossing_k(c)) * P.box_hi.w;
  return at;
}
// cpu predicted_k(): texel t's crossing c on this ray's lattice (the rays' t_in differ).
int predicted_k(uint t, uint c) {
  precise const float k = ceil((crossing_t(t, c) - r_t_in) / r_h);
  return int(k);
}

// cpu same_sequence(): the same crossings (surface and direction), none forgotten, same end.
bool same_sequence(uint a, uint b) {
  const uint ha = T[a].header, hb = T[b].header;
  const uint mask = (0xFu << ISOCAST_HEADER_COUNT_SHIFT) | ISOCAST_HEADER_DONE;
  if ((ha & mask) != (hb & mask) || ((ha | hb) & ISOCAST_HEADER_OVERFLOW) != 0u) return false;
  const int count = texel_count(a);
  for (int i = 0; i < count; ++i)
    if ((T[a].crossings[i] & ~ISOCAST_CROSSING_K_MASK) !=
        (T[b].crossings[i] & ~ISOCAST_CROSSING_K_MASK))
      return false;
  return true;
}

void march_rest(int k) {
  if (k >= r_count || ray_done()) return;
  march(k, sample_k(k), -1);
}

int g_k_first = 0;  // the first sample this pixel's search began at (cpu k_first)

// All four texels saw the same crossings: find each one near its predicted lattice index.
void inner(uint q[4]) {
  const int count = texel_count(q[0]);
  const bool first_done = (T[q[0]].header & ISOCAST_HEADER_DONE) != 0u;
  int k_floor = 0;
  for (int j = 0; j < count; ++j) {
    const uint c0 = T[q[0]].crossings[j];
    int k_pred = predicted_k(q[0], c0);
    for (int t = 1; t < 4; ++t) k_pred = min(k_pred, predicted_k(q[t], T[q[t]].crossings[j]));
    const int s = crossing_surface(c0);
    const int start = clamp(k_pred - 1 - ISOCAST_MARGIN_SAMPLES, k_floor, r_count - 1);
    float fk;
    const int kb = back_off(start, k_floor, s, crossing_rising(c0), fk);
    if (j == 0) g_k_first = max(kb, 0);
    if (kb < 0) {  // not where T said: march on
      march_rest(k_floor);
      return;
    }
    k_floor = march(kb, fk, s);
    if (ray_done() || k_floor >= r_count) return;
  }
  // The texels' rays went on to an opaque end that this ray has not reached: march on.
  // Texels that left the volume after their last crossing predict nothing more here.
  if (first_done) march_rest(k_floor);
}

// Outline (some texels missed) and layer change (texels disagree): start before the nearest
// predicted crossing and march to the exit as the baseline does.
void march_from(uint texel) {
  const uint nearest = T[texel].crossings[0];
  const int start = clamp(predicted_k(texel, nearest) - 1 - ISOCAST_MARGIN_SAMPLES, 0, r_count - 1);
  float fk;
  const int kb = back_off(start, 0, crossing_surface(nearest), crossing_rising(nearest), fk);
  g_k_first = max(kb, 0);
  if (kb < 0) {
    march_rest(0);
    return;
  }
  march(kb, fk, -1);
}

bool g_has_nearest = false;
uint g_nearest = 0u;  // the texel with the nearest first crossing

bool consider(uint t) {
  if (!texel_hit(t)) return false;
  if (!g_has_nearest ||
      crossing_t(t, T[t].crossings[0]) < crossing_t(g_nearest, T[g_nearest].crossings[0])) {
    g_has_nearest = true;
    g_nearest = t;
  }
  return true;
}

// cpu plan_cell() and in_poke_band(), per pixel: the class of pixel p of cell (i, j).
int classify(ivec2 p, int i, int j, out uint q[4]) {
  const int n = P.config.z;
  const int aw = P.image.z, ah = P.image.w;
  const int i1 = min(i + 1, aw - 1), j1 = min(j + 1, ah - 1);
  q = uint[4](texel_index(i, j), texel_index(i1, j), texel_index(i, j1), texel_index(i1, j1));
  int hits = 0;
  for (int t = 0; t < 4; ++t) hits += int(consider(q[t]));
  int cls = ISOCAST_CLASS_CULLED;
  if (hits == 4) {
    cls = same_sequence(q[0], q[1]) && same_sequence(q[0], q[2]) && same_sequence(q[0], q[3])
              ? ISOCAST_CLASS_INNER
              : ISOCAST_CLASS_LAYER_CHANGE;
  } else if (hits > 0) {
    cls = ISOCAST_CLASS_OUTLINE;
  }
  if (cls == ISOCAST_CLASS_INNER || P.config.w != 4) return cls;
  // The ring of texels around the cell. A grazing ray can meet a surface in front of every
  // texel of its own cell, so outline pixels start at the ring's nearest crossing too. And a
  // convex surface whose body lies beyond one side can poke between that side's two missing
  // texels into a culled cell: pixels within n/4 of a side whose ring hit are outline.
  int sides = 0;  // 1 top, 2 bottom, 4 left, 8 right
  for (int jj = max(j - 1, 0); jj <= min(j + 2, ah - 1); ++jj)
    for (int ii = max(i - 1, 0); ii <= min(i + 2, aw - 1); ++ii) {
      if (!consider(texel_index(ii, jj))) continue;
      sides |= (jj == j - 1 ? 1 : 0) | (jj == j + 2 ? 2 : 0) | (ii == i - 1 ? 4 : 0) |
               (ii == i + 2 ? 8 : 0);
    }
  if (cls == ISOCAST_CLASS_CULLED && sides != 0) {
    const int band = (n + 3) / 4, x0 = n * i, y0 = n * j;
    if (((sides & 1) != 0 && p.y - y0 <= band) || ((sides & 2) != 0 && y0 + n - p.y <= band) ||
        ((sides & 4) != 0 && p.x - x0 <= band) || ((sides & 8) != 0 && x0 + n - p.x <= band))
      cls = ISOCAST_CLASS_OUTLINE;
  }
  return cls;
}

// Returns the pixel's class; leaves its result in g_acc, g_depth, g_layer.
int shade_pixel(ivec2 p) {
  const int n = P.config.z;
  uint q[4];
  const int cls = classify(p, p.x / n, p.y / n, q);
  g_k_first = cls == ISOCAST_CLASS_CULLED ? ISOCAST_NOT_SEARCHED : 0;
  if (cls != ISOCAST_CLASS_CULLED) {
    make_ray(float(p.x), float(p.y));
    if (r_count > 0) {
      if (cls == ISOCAST_CLASS_INNER)
        inner(q);
      else
        march_from(g_nearest);
    }
  }
  return cls;
}

void main() {
  counters_begin();
  const ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (p.x < P.image.x && p.y < P.image.y) {
    const int n = P.config.z;
    if (p.x % n == 0 && p.y % n == 0) {  // this pixel's ray is a texel of T: reuse it
      const uint t = texel_index(p.x / n, p.y / n);
      store_pixel(p, unpack_rgba8(T[t].color), T[t].depth, int(T[t].header & 0xFu) - 1,
                  ISOCAST_CLASS_TRACED);
      store_growth_state(p, 0, texel_hit(t));
    } else {
      const int cls = shade_pixel(p);
      store_pixel(p, finalize_rgba8(), g_depth, g_layer, cls);
      store_growth_state(p, g_k_first, g_layer >= 0);
      count_add(ISOCAST_COUNTER_PASS2, g_samples);
      count_add(ISOCAST_COUNTER_CLASS_SAMPLES + cls, g_samples);
      count_add(ISOCAST_COUNTER_SHADING, g_shading);
    }
  }
  counters_end();
}
#endif

// ---------------------------------------------------------------- growth, one round

// Each round lists its candidates first, so that the march runs over a dense list: marching
// pixels are a thin line along the silhouettes, and a work group over the image would mostly
// idle beside them.
#if defined(ISOCAST_METHOD_GROW_LIST) || defined(ISOCAST_METHOD_GROW)
layout(std430, binding = 4) buffer GrowthBuffer {
  uint round_hits;        // pixels this round found; the host stops at a round that finds none
  uint round_candidates;  // pixels this round marches
  uint march_groups[3];   // the march's indirect dispatch, (0, 1, 1) before the list is made
  uint list_pad[3];
  uint candidate_list[];  // x | y << 16 of each candidate
};
uniform int u_round;
#endif

#if defined(ISOCAST_METHOD_GROW_LIST)
// cpu Growth::run(): the missed pixels, not searched from the box entry, next to a pixel found
// in the previous round (round 0: pass 2).
void main() {
  const ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (p.x >= P.image.x || p.y >= P.image.y || imageLoad(u_found, p).x >= 0 ||
      imageLoad(u_searched, p).x <= 0)
    return;
  bool seeded = false;
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      const ivec2 o = p + ivec2(dx, dy);
      if ((dx != 0 || dy != 0) && all(greaterThanEqual(o, ivec2(0))) &&
          all(lessThan(o, P.image.xy)) && imageLoad(u_found, o).x == u_round - 1)
        seeded = true;
    }
  if (!seeded) return;
  const uint i = atomicAdd(round_candidates, 1u);
  candidate_list[i] = uint(p.x) | (uint(p.y) << 16);
  // At most ISOCAST_GROWTH_MAX_GROUPS groups; the march strides over the rest.
  atomicMax(march_groups[0], min(i / uint(ISOCAST_LOCAL_SIZE * ISOCAST_LOCAL_SIZE) + 1u,
                                 uint(ISOCAST_GROWTH_MAX_GROUPS)));
}
#endif

#if defined(ISOCAST_METHOD_GROW)
// cpu Growth::march_front(): march from the box entry up to the sample pass 2 began at.
void grow_pixel(ivec2 p) {
  // A fresh result: an invocation may march several candidates (main()).
  g_acc = vec4(0);
  g_depth = kInf;
  g_layer = -1;
  g_samples = 0u;
  g_shading = 0u;
  const int searched = imageLoad(u_searched, p).x;
  imageStore(u_searched, p, ivec4(0));  // marched whole: never a candidate again
  make_ray(float(p.x), float(p.y));
  if (searched != ISOCAST_NOT_SEARCHED) r_count = min(r_count, searched + 1);
  if (r_count > 0) march(0, sample_k(0), -1);
  int cls = int(imageLoad(u_class, p).x);
  if (cls == ISOCAST_CLASS_CULLED) {  // a culled pixel marched is an outline pixel now
    cls = ISOCAST_CLASS_OUTLINE;
    imageStore(u_class, p, uvec4(uint(cls)));
  }
  if (g_layer >= 0) {
    imageStore(u_color, p, vec4(finalize_rgba8()) / 255.0);
    imageStore(u_depth, p, vec4(g_depth));
    imageStore(u_layer, p, ivec4(g_layer));
    imageStore(u_found, p, ivec4(u_round));
    atomicAdd(round_hits, 1u);
  }
  count_add(ISOCAST_COUNTER_GROWN, 1u);
  count_add(ISOCAST_COUNTER_PASS2, g_samples);
  count_add(ISOCAST_COUNTER_CLASS_SAMPLES + cls, g_samples);
  count_add(ISOCAST_COUNTER_SHADING, g_shading);
}

// One invocation per listed candidate: work group w takes candidates 64 w .. 64 w + 63, and
// the same again one dispatch-width further while there are more.
void main() {
  counters_begin();
  const uint group = uint(ISOCAST_LOCAL_SIZE * ISOCAST_LOCAL_SIZE);
  for (uint i = gl_WorkGroupID.x * group + gl_LocalInvocationIndex; i < round_candidates;
       i += gl_NumWorkGroups.x * group) {
    const uint xy = candidate_list[i];
    grow_pixel(ivec2(int(xy & 0xFFFFu), int(xy >> 16)));
  }
  counters_end();
}
#endif
