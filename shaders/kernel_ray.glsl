// One ray's work, shared by both backends (algorithm.md §1): crossings between consecutive
// samples of the lattice (kernel_lattice.glsl), bisection refinement, headlight shading,
// front-to-back compositing of several isosurfaces, and T's packed texel. Written once in the
// subset of GLSL and C++ that shaders/shim.h describes; the backend provides, before this file
// in GLSL and as members in C++:
//   FrameParams P;                  the frame (shaders/contract.h)
//   float sample_volume(vec3 p);    trilinear sample at index-space p, clamped to the box

// ---------------------------------------------------------------- the result of one ray

vec4 g_acc = vec4(0);  // premultiplied colour, composited front to back
float g_depth = 0.0f;  // the first hit, world mm; +inf on a miss (reset_result)
int g_layer = -1;      // the surface of the first hit, -1 on a miss
int g_crossing_count = 0;
uint g_crossings[ISOCAST_MAX_CROSSINGS];  // packed as T's (ISOCAST_CROSSING_*)
bool g_overflow = false;                  // more crossings than remembered
uint g_samples = 0u;                      // marching and refinement samples of this ray
uint g_shading = 0u;                      // gradient samples of this ray
uint g_cells = 0u;                        // the skipping walk's steps (kernel_walk.glsl)
uint g_reads = 0u;  // exact intersection (kernel_exact.glsl): voxel values fetched
uint g_tests = 0u;  // ... and voxel cells tested
uint g_box = 0u;    // certified beams (kernel_beam.glsl): the cells their boxes covered

// A fresh result; the ray itself is set by the backend.
void reset_result() {
  g_acc = vec4(0);
  g_depth = inf_float();
  g_layer = -1;
  g_crossing_count = 0;
  g_overflow = false;
  g_samples = 0u;
  g_shading = 0u;
  g_cells = 0u;
  g_reads = 0u;
  g_tests = 0u;
  g_box = 0u;
}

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

// Central differences one voxel apart, in index space (6 samples).
vec3 gradient(vec3 p) {
  ISOCAST_PRECISE vec3 px = vec3(p.x + 1.0f, p.y, p.z);
  ISOCAST_PRECISE vec3 mx = vec3(p.x - 1.0f, p.y, p.z);
  ISOCAST_PRECISE vec3 py = vec3(p.x, p.y + 1.0f, p.z);
  ISOCAST_PRECISE vec3 my = vec3(p.x, p.y - 1.0f, p.z);
  ISOCAST_PRECISE vec3 pz = vec3(p.x, p.y, p.z + 1.0f);
  ISOCAST_PRECISE vec3 mz = vec3(p.x, p.y, p.z - 1.0f);
  ISOCAST_PRECISE vec3 g =
      vec3(sample_volume(px) - sample_volume(mx), sample_volume(py) - sample_volume(my),
           sample_volume(pz) - sample_volume(mz));
  return g;
}

bool crossed_any(float a, float b) {
  for (int s = 0; s < P.dims.w; ++s)
    if (above(a, P.iso[s].x) != above(b, P.iso[s].x)) return true;
  return false;
}

// Bisection inside [t(k-1), t(k)], then a linear step between the bracket's ends.
float refine(int k, float f_lo, float f_hi, float iso) {
  float t_lo = ray_t(k - 1);
  float t_hi = ray_t(k);
  bool side_lo = above(f_lo, iso);
  for (int i = 0; i < P.config.x; ++i) {
    ISOCAST_PRECISE float t_mid = 0.5f * (t_lo + t_hi);
    ISOCAST_COUNT(g_samples);
    float f_mid = sample_volume(ray_at(t_mid));
    if (above(f_mid, iso) == side_lo) {
      t_lo = t_mid;
      f_lo = f_mid;
    } else {
      t_hi = t_mid;
      f_hi = f_mid;
    }
  }
  ISOCAST_PRECISE float denom = f_hi - f_lo;
  ISOCAST_PRECISE float w = denom != 0.0f ? clamp((iso - f_lo) / denom, 0.0f, 1.0f) : 0.5f;
  ISOCAST_PRECISE float t = t_lo + w * (t_hi - t_lo);
  return t;
}

// Shades the crossing of surface s at distance t, whose index-space gradient is g, and
// composites it (Blinn-Phong headlight: light and viewer at the eye, both sides lit).
void composite_shaded(float t, int s, vec3 g) {
  if (g_layer < 0) {
    g_depth = t;
    g_layer = s;
  }
  ISOCAST_PRECISE vec3 n =
      vec3(P.normal_row0.x * g.x + P.normal_row0.y * g.y + P.normal_row0.z * g.z,
           P.normal_row1.x * g.x + P.normal_row1.y * g.y + P.normal_row1.z * g.z,
           P.normal_row2.x * g.x + P.normal_row2.y * g.y + P.normal_row2.z * g.z);
  ISOCAST_PRECISE float len = sqrt(n.x * n.x + n.y * n.y + n.z * n.z);
  ISOCAST_PRECISE float nd = n.x * r_dir_world.x + n.y * r_dir_world.y + n.z * r_dir_world.z;
  ISOCAST_PRECISE float ndotl = len > 0.0f ? abs(nd) / len : 1.0f;
  ISOCAST_PRECISE float light = P.shading.x + P.shading.y * ndotl;
  ISOCAST_PRECISE float spec = P.shading.z * pow(ndotl, P.shading.w);
  vec4 c = P.color[s];
  ISOCAST_PRECISE float w = (1.0f - g_acc.a) * c.a;
  ISOCAST_PRECISE vec3 lit = min(vec3(c.r, c.g, c.b) * light + spec, vec3(1.0f));
  ISOCAST_PRECISE vec4 acc = g_acc + vec4(w * lit, w);
  g_acc = acc;
}

// The sampled crossing: its gradient from 6 samples around it.
void composite(float t, int s) {
  g_shading += 6u;
  composite_shaded(t, s, gradient(ray_at(t)));
}

// Handles every surface crossed between samples k-1 and k, nearest first. Returns true when
// stop_surface was among them.
bool composite_segment(int k, float f_prev, float f_cur, int stop_surface) {
  float hit_t[ISOCAST_MAX_SURFACES];
  int hit_s[ISOCAST_MAX_SURFACES];
  bool hit_rising[ISOCAST_MAX_SURFACES];
  int n = 0;
  for (int s = 0; s < P.dims.w; ++s) {
    float iso = P.iso[s].x;
    bool a = above(f_prev, iso);
    bool b = above(f_cur, iso);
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
      float t = hit_t[j];
      hit_t[j] = hit_t[j - 1];
      hit_t[j - 1] = t;
      int s = hit_s[j];
      hit_s[j] = hit_s[j - 1];
      hit_s[j - 1] = s;
      bool r = hit_rising[j];
      hit_rising[j] = hit_rising[j - 1];
      hit_rising[j - 1] = r;
    }
  bool stop = false;
  for (int i = 0; i < n && !ray_done(); ++i) {
    composite(hit_t[i], hit_s[i]);
    if (ISOCAST_RECORD) {
      if (g_crossing_count < ISOCAST_MAX_CROSSINGS) {
        g_crossings[g_crossing_count] = uint(k) |
                                        (hit_rising[i] ? ISOCAST_CROSSING_RISING : 0u) |
                                        (uint(hit_s[i]) << ISOCAST_CROSSING_SURFACE_SHIFT);
        ++g_crossing_count;
      } else {
        g_overflow = true;
      }
    }
    stop = stop || hit_s[i] == stop_surface;
  }
  return stop;
}

// ---------------------------------------------------------------- the finished pixel

uvec4 finalize_rgba8() {
  return premultiplied_to_rgba8(g_acc);
}

// This ray's result as a texel of T.
AuxTexel make_texel() {
  AuxTexel t;
  t.depth = g_depth;
  t.color = pack_rgba8(finalize_rgba8());
  t.header = uint(g_layer + 1) | (uint(g_crossing_count) << ISOCAST_HEADER_COUNT_SHIFT) |
             (g_overflow ? ISOCAST_HEADER_OVERFLOW : 0u) | (ray_done() ? ISOCAST_HEADER_DONE : 0u);
  t.t_in = r_t_in;
  for (int c = 0; c < ISOCAST_MAX_CROSSINGS; ++c)
    t.crossings[c] = c < g_crossing_count ? g_crossings[c] : 0u;
  t.beam = inf_float();  // certified two-pass sets it (kernel_beam.glsl)
  return t;
}
