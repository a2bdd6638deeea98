// The lattice of one ray, shared by both backends (algorithm.md §1): sample k sits at world
// distance t_in + k*h along the ray, from the ray's entry into the box of voxel centres. The
// backend sets the ray (r_o, r_d, r_dir_world, r_h) in index space and calls clip_ray(); it
// provides P, the frame (shaders/contract.h).

vec3 r_o = vec3(0);          // index-space origin
vec3 r_d = vec3(0);          // index-space direction per world mm
vec3 r_dir_world = vec3(0);  // unit world direction, for the headlight
float r_t_in = 0.0f;         // the lattice origin: sample k sits at t_in + k*h
float r_h = 1.0f;
int r_count = 0;             // samples k = 0 .. count-1; 0 when the ray misses the box

float inf_float() {
  return uintBitsToFloat(0x7F800000u);
}

float ray_t(int k) {
  ISOCAST_PRECISE const float t = r_t_in + float(k) * r_h;
  return t;
}
vec3 ray_at(float t) {
  ISOCAST_PRECISE const vec3 p = r_o + r_d * t;
  return p;
}

// The lattice of the ray (r_o, r_d, step r_h): the slab test against the box of voxel centres,
// in float on both backends. Leaves r_count = 0 when the ray misses the box.
void clip_ray() {
  r_t_in = 0.0f;
  r_count = 0;
  float t0 = 0.0f;
  float t1 = uintBitsToFloat(0x7F7FFFFFu);  // the largest float
  for (int a = 0; a < 3; ++a) {
    const float oa = r_o[a];
    const float da = r_d[a];
    const float hi = P.box_hi[a];
    if (da == 0.0f) {
      if (oa < 0.0f || oa > hi) return;
      continue;
    }
    ISOCAST_PRECISE const float inv = 1.0f / da;
    ISOCAST_PRECISE float ta = (0.0f - oa) * inv;
    ISOCAST_PRECISE float tb = (hi - oa) * inv;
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
  ISOCAST_PRECISE const float span = (t1 - t0) / r_h;
  r_count = int(span) + 1;
}

