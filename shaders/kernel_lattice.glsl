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
vec3 r_inv = vec3(0);        // 1 / r_d per axis (0 where r_d is 0), as clip_ray divides
float r_t_out = 0.0f;        // the ray's exit from the box (clip_ray; where r_count > 0)
int r_first = 0;  // the first sample the ray takes: 0, or the one before its part (clip_part)

float inf_float() {
  return uintBitsToFloat(0x7F800000u);
}

float ray_t(int k) {
  ISOCAST_PRECISE float t = r_t_in + float(k) * r_h;
  return t;
}
vec3 ray_at(float t) {
  ISOCAST_PRECISE vec3 p = r_o + r_d * t;
  return p;
}

// The ray through the centre of pixel (px, py) in float from the frame, per Camera::ray: origin
// and direction in index space, and the unit world direction. The GL backend's rays; both
// backends' beams of rays (kernel_beam.glsl).
void camera_ray(float px, float py, ISOCAST_OUT(vec3) o, ISOCAST_OUT(vec3) d,
                ISOCAST_OUT(vec3) dir_world) {
  ISOCAST_PRECISE float sx = (px + 0.5f) * P.screen.x + P.screen.y;
  ISOCAST_PRECISE float sy = (py + 0.5f) * P.screen.z + P.screen.w;
  vec3 eye = vec3(P.eye.x, P.eye.y, P.eye.z);
  vec3 forward = vec3(P.forward.x, P.forward.y, P.forward.z);
  vec3 right = vec3(P.right.x, P.right.y, P.right.z);
  vec3 up = vec3(P.up.x, P.up.y, P.up.z);
  vec3 world_forward = vec3(P.world_forward.x, P.world_forward.y, P.world_forward.z);
  if (P.config.y != 0) {
    ISOCAST_PRECISE vec3 origin = eye + right * sx + up * sy;
    o = origin;
    d = forward;
    dir_world = world_forward;
  } else {
    // |forward + right*sx + up*sy| = sqrt(1 + sx^2 + sy^2): the basis is orthonormal.
    ISOCAST_PRECISE float inv_len = 1.0f / sqrt(1.0f + sx * sx + sy * sy);
    vec3 world_right = vec3(P.world_right.x, P.world_right.y, P.world_right.z);
    vec3 world_up = vec3(P.world_up.x, P.world_up.y, P.world_up.z);
    ISOCAST_PRECISE vec3 dir = (forward + right * sx + up * sy) * inv_len;
    ISOCAST_PRECISE vec3 dw = (world_forward + world_right * sx + world_up * sy) * inv_len;
    o = eye;
    d = dir;
    dir_world = dw;
  }
}

// ---------------------------------------------------------------- the ray's part (distributed)

// One of the six tests of the part's box (P.own_lo <= p < P.own_hi) on sample k's position, as
// every sample's position is computed. Positions move monotonically with k along each axis
// (float rounding is monotone), so each test changes its answer at most once along the ray.
bool part_test(int k, int a, bool upper) {
  vec3 p = ray_at(ray_t(k));
  return upper ? p[a] < P.own_hi[a] : p[a] >= P.own_lo[a];
}

// The first sample k in 0 .. r_count from which the test answers `becomes` (r_count: none),
// searched from the estimate k_est: at most a few steps, as the estimate is off by rounding.
int part_boundary(int a, bool upper, bool becomes, float k_est) {
  int k = int(clamp(k_est, 0.0f, float(r_count)));
  while (k > 0 && part_test(k - 1, a, upper) == becomes) --k;
  while (k < r_count && part_test(k, a, upper) != becomes) ++k;
  return k;
}

// Where the ray along axis a reaches `bound`, in samples (an estimate).
float part_estimate(int a, float bound) {
  float t = (bound - r_o[a]) / r_d[a];
  return clamp((t - r_t_in) / r_h, -1.0f, float(r_count) + 1.0f);
}

// Keeps the samples of the ray's part, kb .. ke-1, and the one before them, whose segment to
// the first is the part's too: every lattice segment (k-1, k] belongs to the part holding
// sample k, so every crossing is found in exactly one part. r_count = 0 when the part has none.
void clip_part() {
  int kb = 0;
  int ke = r_count;
  for (int a = 0; a < 3; ++a) {
    float da = r_d[a];
    if (da == 0.0f) {  // the position along a is r_o[a] for every sample
      if (!(r_o[a] >= P.own_lo[a] && r_o[a] < P.own_hi[a])) ke = 0;
      continue;
    }
    float k_lo = part_estimate(a, P.own_lo[a]);
    float k_hi = part_estimate(a, P.own_hi[a]);
    if (da > 0.0f) {
      kb = max(kb, part_boundary(a, false, true, k_lo));
      ke = min(ke, part_boundary(a, true, false, k_hi));
    } else {
      kb = max(kb, part_boundary(a, true, true, k_hi));
      ke = min(ke, part_boundary(a, false, false, k_lo));
    }
  }
  r_first = ke > kb ? max(kb - 1, 0) : 0;
  r_count = ke > kb ? ke : 0;
}

// ---------------------------------------------------------------- the lattice

// The lattice of the ray (r_o, r_d, step r_h): the slab test against the box of voxel centres,
// in float on both backends. Leaves r_count = 0 when the ray misses the box (or its part).
void clip_ray() {
  r_t_in = 0.0f;
  r_count = 0;
  r_first = 0;
  r_inv = vec3(0);
  float t0 = 0.0f;
  float t1 = uintBitsToFloat(0x7F7FFFFFu);  // the largest float
  for (int a = 0; a < 3; ++a) {
    float oa = r_o[a];
    float da = r_d[a];
    float hi = P.box_hi[a];
    if (da == 0.0f) {
      if (oa < 0.0f || oa > hi) return;
      continue;
    }
    ISOCAST_PRECISE float inv = 1.0f / da;
    r_inv[a] = inv;
    ISOCAST_PRECISE float ta = (0.0f - oa) * inv;
    ISOCAST_PRECISE float tb = (hi - oa) * inv;
    if (ta > tb) {
      float tmp = ta;
      ta = tb;
      tb = tmp;
    }
    t0 = t0 < ta ? ta : t0;
    t1 = tb < t1 ? tb : t1;
  }
  if (!(t1 >= t0)) return;
  r_t_in = t0;
  r_t_out = t1;
  ISOCAST_PRECISE float span = (t1 - t0) / r_h;
  r_count = int(span) + 1;
  if (P.window.w != 0 && P.mode.x == 0) clip_part();  // the exact walk keeps its own part
}

