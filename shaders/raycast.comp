// The GL kernels' entry points, one per build (#defined in front by the host): the baseline
// (ISOCAST_METHOD_BASELINE), two-pass pass 1 into T (_PASS1), pass 2 from it (_PASS2), and one
// round of growth in two kernels (_GROW_LIST, then _GROW). What they decide comes from the
// shared kernel files (kernel_*.glsl), as on the CPU (src/cpu); here are only the GPU's rays,
// images, buffers and dispatch.

layout(local_size_x = ISOCAST_LOCAL_SIZE, local_size_y = ISOCAST_LOCAL_SIZE) in;

// The ray through the centre of pixel (px, py), built in float from the frame
// (kernel_lattice.glsl camera_ray); the CPU builds its rays in double and rounds once.
void make_ray(float px, float py) {
  camera_ray(px, py, r_o, r_d, r_dir_world);
  r_h = P.box_hi.w;
  clip_ray();
}

#if defined(ISOCAST_METHOD_BASELINE) || defined(ISOCAST_METHOD_PASS2)
layout(binding = ISOCAST_IMAGE_COLOR, rgba8) uniform writeonly image2D u_color;
layout(binding = ISOCAST_IMAGE_DEPTH, r32f) uniform writeonly image2D u_depth;
layout(binding = ISOCAST_IMAGE_LAYER, r8i) uniform writeonly iimage2D u_layer;
layout(binding = ISOCAST_IMAGE_CLASS, r8ui) uniform writeonly uimage2D u_class;
#elif defined(ISOCAST_METHOD_GROW)
layout(binding = ISOCAST_IMAGE_COLOR, rgba8) uniform writeonly image2D u_color;
layout(binding = ISOCAST_IMAGE_DEPTH, r32f) uniform writeonly image2D u_depth;
layout(binding = ISOCAST_IMAGE_LAYER, r8i) uniform writeonly iimage2D u_layer;
layout(binding = ISOCAST_IMAGE_CLASS, r8ui) uniform uimage2D u_class;
#endif
#if defined(ISOCAST_METHOD_BASELINE) || defined(ISOCAST_METHOD_PASS2)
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
layout(binding = ISOCAST_IMAGE_SEARCHED, r32i) uniform writeonly iimage2D u_searched;
layout(binding = ISOCAST_IMAGE_FOUND, r32i) uniform writeonly iimage2D u_found;
void store_growth_state(ivec2 p, int searched, bool hit) {
  imageStore(u_searched, p, ivec4(searched));
  imageStore(u_found, p, ivec4(hit ? 0 : -1));
}
#elif defined(ISOCAST_METHOD_PASS2)
void store_growth_state(ivec2 p, int searched, bool hit) {}
#elif defined(ISOCAST_METHOD_GROW)
layout(binding = ISOCAST_IMAGE_SEARCHED, r32i) uniform iimage2D u_searched;
layout(binding = ISOCAST_IMAGE_FOUND, r32i) uniform iimage2D u_found;
#elif defined(ISOCAST_METHOD_GROW_LIST)
layout(binding = ISOCAST_IMAGE_SEARCHED, r32i) uniform readonly iimage2D u_searched;
layout(binding = ISOCAST_IMAGE_FOUND, r32i) uniform readonly iimage2D u_found;
#endif

// ---------------------------------------------------------------- baseline

#if defined(ISOCAST_METHOD_BASELINE)
void main() {
  counters_begin();
  const ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (p.x < P.image.x && p.y < P.image.y) {
    reset_result();
    make_ray(float(p.x), float(p.y));
    trace_all();
    store_pixel(p, finalize_rgba8(), g_depth, g_layer, ISOCAST_CLASS_TRACED);
    count_add(ISOCAST_COUNTER_PASS1, g_samples);
    count_add(ISOCAST_COUNTER_CLASS_SAMPLES + ISOCAST_CLASS_TRACED, g_samples + g_reads);
    count_add(ISOCAST_COUNTER_SHADING, g_shading);
    count_add(ISOCAST_COUNTER_CELLS, g_cells);
    count_add(ISOCAST_COUNTER_CELLS_PASS1, g_cells);
    count_add(ISOCAST_COUNTER_READS, g_reads);
    count_add(ISOCAST_COUNTER_READS_PASS1, g_reads);
    count_add(ISOCAST_COUNTER_TESTS, g_tests);
    count_add(ISOCAST_COUNTER_TESTS_PASS1, g_tests);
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
    reset_result();
    make_ray(float(n * t.x), float(n * t.y));
    trace_all();
    AuxTexel texel = make_texel();
    // Certified: the beam of the cell this texel starts, when it has pixels.
    if (P.beam.z != 0.0 && n * t.x < P.image.x && n * t.y < P.image.y) {
      const uint walked = g_cells;
      texel.beam = beam_depth(t.x, t.y);
      count_add(ISOCAST_COUNTER_BEAM_STEPS, g_cells - walked);
      count_add(ISOCAST_COUNTER_BEAM_CELLS, g_box);
    }
    aux[uint(t.y) * uint(P.image.z) + uint(t.x)] = texel;
    count_add(ISOCAST_COUNTER_PASS1, g_samples);
    count_add(ISOCAST_COUNTER_SHADING, g_shading);
    count_add(ISOCAST_COUNTER_CELLS, g_cells);
    count_add(ISOCAST_COUNTER_CELLS_PASS1, g_cells);
    count_add(ISOCAST_COUNTER_READS, g_reads);
    count_add(ISOCAST_COUNTER_READS_PASS1, g_reads);
    count_add(ISOCAST_COUNTER_TESTS, g_tests);
    count_add(ISOCAST_COUNTER_TESTS_PASS1, g_tests);
  }
  counters_end();
}
#endif

// ---------------------------------------------------------------- pass 2

#if defined(ISOCAST_METHOD_PASS2)
void main() {
  counters_begin();
  const ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (p.x < P.image.x && p.y < P.image.y) {
    const int n = P.config.z;
    const int i = p.x / n, j = p.y / n;
    if (p.x % n == 0 && p.y % n == 0) {  // this pixel's ray is a texel of T: reuse it
      const uint t = texel_index(i, j);
      store_pixel(p, unpack_rgba8(aux_color(t)), aux_depth(t), texel_layer(t),
                  ISOCAST_CLASS_TRACED);
      store_growth_state(p, 0, texel_hit(t));
    } else {
      classify_cell(i, j);
      reset_result();
      int searched = ISOCAST_NOT_SEARCHED;
      int cls = ISOCAST_CLASS_CULLED;
      if (P.beam.z != 0.0) {
        make_ray(float(p.x), float(p.y));
        cls = search_certified(i, j, p.x, p.y);
        count_add(ISOCAST_COUNTER_CERTIFIED, g_certified);
        count_add(ISOCAST_COUNTER_CORRECTED, g_corrected);
        if (g_certified == 0u) count_add(ISOCAST_COUNTER_FALLBACK + cls, 1u);
      } else {
        cls = pixel_class(p.x, p.y, i, j);
        if (cls != ISOCAST_CLASS_CULLED) {
          make_ray(float(p.x), float(p.y));
          search_pixel(cls);
          searched = g_k_first;
        }
      }
      store_pixel(p, finalize_rgba8(), g_depth, g_layer, cls);
      store_growth_state(p, searched, g_layer >= 0);
      count_add(ISOCAST_COUNTER_PASS2, g_samples);
      count_add(ISOCAST_COUNTER_CLASS_SAMPLES + cls, g_samples + g_reads);
      count_add(ISOCAST_COUNTER_SHADING, g_shading);
      count_add(ISOCAST_COUNTER_CELLS, g_cells);
      count_add(ISOCAST_COUNTER_READS, g_reads);
      count_add(ISOCAST_COUNTER_TESTS, g_tests);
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
layout(std430, binding = ISOCAST_BIND_GROWTH) buffer GrowthBuffer {
  uint round_hits;        // pixels this round found; the host stops at a round that finds none
  uint round_candidates;  // pixels this round marches
  uint march_groups[3];   // the march's indirect dispatch, (0, 1, 1) before the list is made
  uint list_pad[ISOCAST_GROWTH_HEADER_WORDS - 5];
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
  reset_result();  // an invocation may march several candidates (main())
  const int searched = imageLoad(u_searched, p).x;
  imageStore(u_searched, p, ivec4(0));  // marched whole: never a candidate again
  make_ray(float(p.x), float(p.y));
  march_front(searched);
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
  count_add(ISOCAST_COUNTER_CELLS, g_cells);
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
