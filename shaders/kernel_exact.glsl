// The exact isosurface of the trilinear field (algorithm.md §7; docs/design.md), shared by both
// backends: the ray walks the voxel cells it passes, and in each cell whose 8 voxels bracket an
// isovalue the field along the ray, a cubic, gives every crossing in closed form (Marmitt,
// Kleer, Wald, Friedrich, Slusallek 2004: the roots of its derivative split the cell into
// monotone pieces; a piece with a sign change holds exactly one root, refined in registers).
//
// Why every method finds the same roots, bit for bit. A cell's interval [ta, tb] comes from the
// ray (r_o, r_d, its box entry and exit) and the cell's planes alone, each plane's distance
// computed by one expression (plane_t); the cubic, its split and its roots come from that
// interval and the cell's voxels. The walk visits the cells in the order of the planes the ray
// crosses (on a tie, every tied axis steps: a cell touched in an edge or a corner holds no
// piece of the ray), and a coarse cell's planes are its voxel cells' planes, so the voxel cells
// inside an active cell of the pyramid are the ones the full walk visits there. What a cell
// passes on is the side of each isovalue the ray leaves it on: the side of the cell's range
// where the range excludes the isovalue, the cubic's value at the exit otherwise; both are
// functions of the cell alone, and a skipped cell of the pyramid, whose range excludes the
// isovalue, passes on the side of every voxel cell in it. A walk that begins later (certified
// two-pass) asks the cell before its first active one for that side.
//
// Needs kernel_ray.glsl and kernel_walk.glsl, and from the backend:
//   float e_v[8];              the current voxel cell's voxels (bit 0 x, bit 1 y, bit 2 z),
//   vec2 load_cell(ivec3 c);   the least and largest of voxel cell c's 8 voxels (the far ones
//                              clamped to the volume), in the sampler's units, -/+ infinity
//                              where one is NaN; a backend may fill e_v here already
//   void load_cell_voxels(ivec3 c); fills e_v from cell c (called after load_cell(c), only for
//                              a cell whose range holds an isovalue)
//   float e_o[24];             ... and the 24 voxels beside it that the gradient reads,
//   void load_neighbours(ivec3 c); read into e_o from voxel cell c: for its corner i (bits as
//                              e_v's), the neighbour outside the cell along x, y and z
//                              (e_o[3 i], e_o[3 i + 1], e_o[3 i + 2]), each index clamped to
//                              the volume

uint e_state = 0u;    // bit s: the ray is on the high side (f >= iso) of surface s
bool e_fresh = true;  // no cell visited yet: e_state is not known
ivec3 e_step = ivec3(0);
float e_t0 = 0.0f;  // the ray's entry into and exit from the box of voxel centres
float e_t1 = 0.0f;
float e_p0 = 0.0f;  // ... and into and from its part (distributed; else -/+ the largest float)
float e_p1 = 0.0f;
// The cubic of the current cell, f(s) = ((c3 s + c2) s + c1) s + c0 for s in [0, 1] over its
// interval, and where it is taken: the cell's first corner and its entry point and direction.
float e_c0 = 0.0f;
float e_c1 = 0.0f;
float e_c2 = 0.0f;
float e_c3 = 0.0f;
vec3 e_a = vec3(0);  // the entry, in the cell's local coordinates
vec3 e_b = vec3(0);  // the way to the exit, in the same
uint e_active = 0u;  // surfaces whose isovalue the cell's range holds
uint e_side = 0u;    // the high side of the others

// A backend may fix the intersection at compile time (WebGL2 does, so that a software
// rasterizer's compiler sees only one of the two; the CPU and native GL decide per frame).
bool exact_mode() {
#if defined(ISOCAST_EXACT_ONLY)
  return true;
#elif defined(ISOCAST_SAMPLED_ONLY)
  return false;
#else
  return P.mode.x != 0;
#endif
}

// ---------------------------------------------------------------- planes and cells

// Where the ray meets the plane x_a = x: the one expression every cell's interval, every walk's
// step and clip_ray's box use.
ISOCAST_INLINE float plane_t(int a, float x) {
  ISOCAST_PRECISE float t = (x - r_o[a]) * r_inv[a];
  return t;
}

// The voxel cell along axis a that the ray is in at distance t: the cell m whose entry plane
// it has reached and whose exit plane it has not (half-open), clamped to the volume's cells.
ISOCAST_INLINE int voxel_along(int a, float t) {
  int last = max(P.dims[a] - 2, 0);
  if (e_step[a] == 0) return clamp(int(r_o[a]), 0, last);
  ISOCAST_PRECISE float x = r_o[a] + r_d[a] * t;
  int m = clamp(int(max(x, 0.0f)), 0, last);
  if (e_step[a] > 0) {
    while (m < last && plane_t(a, float(m + 1)) <= t) ++m;
    while (m > 0 && plane_t(a, float(m)) > t) --m;
  } else {
    while (m > 0 && plane_t(a, float(m)) <= t) --m;
    while (m < last && plane_t(a, float(m + 1)) > t) ++m;
  }
  return m;
}
ISOCAST_INLINE ivec3 voxel_cell_at(float t) {
  return ivec3(voxel_along(0, t), voxel_along(1, t), voxel_along(2, t));
}

// Cell c of walk level wl (kernel_walk.glsl level_grid; 0: voxel cells): its entry (x) and exit
// (y) along the ray, clipped to the box; its next cell is across the axes whose exit is y.
vec2 cell_span(int wl, ivec3 c) {
  float side = float(level_grid(wl).w);
  float ta = e_t0;
  float tb = e_t1;
  for (int a = 0; a < 3; ++a) {
    if (e_step[a] == 0) continue;
    float lo = float(c[a]) * side + float(P.window[a]);
    float t_lo = plane_t(a, lo);
    float t_hi = plane_t(a, lo + side);
    ta = max(ta, e_step[a] > 0 ? t_lo : t_hi);
    tb = min(tb, e_step[a] > 0 ? t_hi : t_lo);
  }
  return vec2(ta, tb);
}

// The walk's current cell: its entry t_ent (the last of its entry planes along the axes the
// ray moves along) and its exit plane along each axis (the largest float where the ray does
// not move, which no exit before the box's can reach), the same expressions as cell_span's,
// kept from cell to cell: a step's new entry is the old exit plane, the same float. The walk
// keeps them in its own variables, and the level's cell side in `side`.
ISOCAST_INLINE void cell_planes(float side, ivec3 c, ISOCAST_OUT(float) t_ent,
                                ISOCAST_OUT(vec3) ext) {
  float far = uintBitsToFloat(0x7F7FFFFFu);
  t_ent = -far;
  for (int a = 0; a < 3; ++a) {
    ext[a] = far;
    if (e_step[a] == 0) continue;
    float lo = float(c[a]) * side + float(P.window[a]);
    float t_lo = plane_t(a, lo);
    float t_hi = plane_t(a, lo + side);
    t_ent = max(t_ent, e_step[a] > 0 ? t_lo : t_hi);
    ext[a] = e_step[a] > 0 ? t_hi : t_lo;
  }
}

// Steps cell c (cells of `side`) to the next along the ray, whose entry is c's exit tb, across
// every axis whose exit is tb. tb must be the least exit (below the box's): at least one axis
// steps, and none that the ray does not move along. The next cell's entry planes are tb along
// the axes stepped and at most tb along the others: its entry is tb.
ISOCAST_INLINE void cell_next(float side, ISOCAST_INOUT(ivec3) c, float tb,
                              ISOCAST_INOUT(float) t_ent, ISOCAST_INOUT(vec3) ext) {
  ISOCAST_UNROLL
  for (int a = 0; a < 3; ++a) {
    if (ext[a] > tb) continue;
    c[a] += e_step[a];
    float lo = float(c[a]) * side + float(P.window[a]);
    ext[a] = plane_t(a, e_step[a] > 0 ? lo + side : lo);
  }
  t_ent = tb;
}

// Whether lo <= c <= hi componentwise: one unsigned comparison an axis (below lo wraps above).
ISOCAST_INLINE bool in_box(ivec3 c, ivec3 lo, ivec3 hi) {
  return uint(c.x - lo.x) <= uint(hi.x - lo.x) && uint(c.y - lo.y) <= uint(hi.y - lo.y) &&
         uint(c.z - lo.z) <= uint(hi.z - lo.z);
}

// The cells of level wl that the walk may step through without a change of level: those inside
// the current cell of the level above (all of the grid at the top), clipped to the grid.
ISOCAST_INLINE void level_box(int wl, int top, ivec3 c, ISOCAST_OUT(ivec3) lo, ISOCAST_OUT(ivec3) hi) {
  ivec4 g = level_grid(wl);
  lo = ivec3(0);
  hi = ivec3(g.x - 1, g.y - 1, g.z - 1);
  if (wl >= top) return;
  int up = c_shift[wl + 1] - c_shift[wl];
  ivec3 first = (c >> up) << up;
  lo = max3(lo, first);
  hi = min3(hi, first + ivec3((1 << up) - 1));
}

// The walk's state on entering cell c of level wl: the level's cell side, the cell's planes, and
// the box of cells it steps through before it must look at the levels.
ISOCAST_INLINE void level_enter(int wl, int top, ivec3 c, ISOCAST_OUT(float) side,
                                ISOCAST_OUT(float) t_ent, ISOCAST_OUT(vec3) ext,
                                ISOCAST_OUT(ivec3) lo, ISOCAST_OUT(ivec3) hi) {
  side = float(level_grid(wl).w);
  cell_planes(side, c, t_ent, ext);
  level_box(wl, top, c, lo, hi);
}

// ---------------------------------------------------------------- one voxel cell

ISOCAST_INLINE float cubic_at(float s) {
  ISOCAST_PRECISE float f = ((e_c3 * s + e_c2) * s + e_c1) * s + e_c0;
  return f;
}

// What a voxel cell's range r (load_cell's) decides: the isovalues it holds (`holds`), and of
// the others those below it (`high`: the ray is on their high side throughout the cell). A NaN
// voxel's range holds every isovalue: lo - pad is -infinity there and hi + pad infinity.
ISOCAST_INLINE void range_sides(vec2 r, ISOCAST_OUT(uint) holds, ISOCAST_OUT(uint) high) {
  float pad = range_pad(r);
  holds = 0u;
  high = 0u;
  for (int s = 0; s < P.dims.w; ++s) {
    float iso = P.iso[s].x;
    if (iso >= r.x - pad && iso <= r.y + pad)
      holds |= 1u << uint(s);
    else if (iso < r.x)
      high |= 1u << uint(s);
  }
}

// Tests voxel cell c (counted from the window's first voxel): which isovalues its range holds
// (e_active), and the side of the others. A backend that defines ISOCAST_VOXEL_SIDE decides
// most cells first by `int voxel_side(ivec3 c)` (c counted so too): 0 or 1, the side of a cell
// that holds no isovalue (as range_sides would find), -1 where the range must say (the CPU:
// one isovalue, its voxels compared in their own type).
ISOCAST_INLINE void cell_test(ivec3 c) {
  ISOCAST_COUNT(g_tests);
  g_reads += 8u;
#if defined(ISOCAST_VOXEL_SIDE)
  int side = voxel_side(c);
  if (side >= 0) {
    e_active = 0u;
    e_side = uint(side);
    return;
  }
#endif
  range_sides(load_cell(c + window_first()), e_active, e_side);
}

// The cubic of the field over [ta, tb] in the tested, active voxel cell c.
ISOCAST_INLINE void cell_cubic(ivec3 c, float ta, float tb) {
  load_cell_voxels(c);
  vec3 corner = vec3(float(c.x), float(c.y), float(c.z));
  ISOCAST_PRECISE vec3 pa = ray_at(ta) - corner;
  ISOCAST_PRECISE vec3 pb = ray_at(tb) - corner;
  ISOCAST_PRECISE vec3 b = pb - pa;
  e_a = pa;
  e_b = b;
  // Along x: each of the 4 edges (y, z) is p + q s.
  ISOCAST_PRECISE float d00 = e_v[1] - e_v[0];
  ISOCAST_PRECISE float d10 = e_v[3] - e_v[2];
  ISOCAST_PRECISE float d01 = e_v[5] - e_v[4];
  ISOCAST_PRECISE float d11 = e_v[7] - e_v[6];
  ISOCAST_PRECISE float p00 = e_v[0] + d00 * pa.x;
  ISOCAST_PRECISE float p10 = e_v[2] + d10 * pa.x;
  ISOCAST_PRECISE float p01 = e_v[4] + d01 * pa.x;
  ISOCAST_PRECISE float p11 = e_v[6] + d11 * pa.x;
  ISOCAST_PRECISE float q00 = d00 * b.x;
  ISOCAST_PRECISE float q10 = d10 * b.x;
  ISOCAST_PRECISE float q01 = d01 * b.x;
  ISOCAST_PRECISE float q11 = d11 * b.x;
  // Along y: each face (z) is the quadratic m0 + m1 s + m2 s^2.
  ISOCAST_PRECISE float dp0 = p10 - p00;
  ISOCAST_PRECISE float dq0 = q10 - q00;
  ISOCAST_PRECISE float dp1 = p11 - p01;
  ISOCAST_PRECISE float dq1 = q11 - q01;
  ISOCAST_PRECISE float m00 = p00 + dp0 * pa.y;
  ISOCAST_PRECISE float m01 = q00 + dp0 * b.y + dq0 * pa.y;
  ISOCAST_PRECISE float m02 = dq0 * b.y;
  ISOCAST_PRECISE float m10 = p01 + dp1 * pa.y;
  ISOCAST_PRECISE float m11 = q01 + dp1 * b.y + dq1 * pa.y;
  ISOCAST_PRECISE float m12 = dq1 * b.y;
  // Along z: the cubic.
  ISOCAST_PRECISE float n0 = m10 - m00;
  ISOCAST_PRECISE float n1 = m11 - m01;
  ISOCAST_PRECISE float n2 = m12 - m02;
  ISOCAST_PRECISE float c0 = m00 + n0 * pa.z;
  ISOCAST_PRECISE float c1 = m01 + n0 * b.z + n1 * pa.z;
  ISOCAST_PRECISE float c2 = m02 + n1 * b.z + n2 * pa.z;
  ISOCAST_PRECISE float c3 = n2 * b.z;
  e_c0 = c0;
  e_c1 = c1;
  e_c2 = c2;
  e_c3 = c3;
}

// Whether the prepared cell (tested, active, its cubic built) holds no crossing of any active
// isovalue, known before the cubic's split and roots: on [0, 1] the cubic lies between the
// least and largest of its Bernstein coefficients, and where all of them are on the side the
// ray comes in on by more than the float error of evaluating the cubic (2^-16 of its
// coefficients' and the isovalue's size; the error is under 2^-20 of it), every value
// cell_crossings would compute is on that side too, and it would find nothing: its result is
// the cell's exit side alone.
ISOCAST_INLINE bool cell_no_crossing() {
  ISOCAST_PRECISE float b1 = e_c0 + e_c1 * 0.333333343f;
  ISOCAST_PRECISE float b2 = b1 + (e_c1 + e_c2) * 0.333333343f;
  ISOCAST_PRECISE float b3 = ((e_c0 + e_c1) + e_c2) + e_c3;
  float lo = min(min(e_c0, b1), min(b2, b3));
  float hi = max(max(e_c0, b1), max(b2, b3));
  ISOCAST_PRECISE float size = abs(e_c0) + abs(e_c1) + abs(e_c2) + abs(e_c3);
  bool none = true;
  for (int s = 0; s < P.dims.w; ++s) {
    if ((e_active & (1u << uint(s))) == 0u) continue;
    float iso = P.iso[s].x;
    ISOCAST_PRECISE float margin = (size + abs(iso)) * 1.52587890625e-05f;
    if ((e_state & (1u << uint(s))) != 0u)
      none = none && lo >= iso + margin;
    else
      none = none && hi <= iso - margin;
  }
  return none;
}

// The side of every isovalue the ray leaves the prepared cell on.
ISOCAST_INLINE uint cell_exit_side() {
  float f1 = cubic_at(1.0f);
  uint high = 0u;
  for (int s = 0; s < P.dims.w; ++s)
    if (f1 >= P.iso[s].x) high |= 1u << uint(s);
  return (e_side & ~e_active) | (high & e_active);
}

// The root of f - iso in the monotone piece [s0, s1] whose ends have the values f0, f1: Newton's
// method from the secant's point, kept inside the bracket (a step that would leave it bisects
// it instead), until a step is under 2^-20: the root is simple inside a piece, so that takes 2
// or 3 steps, and the last step's error is far below it. Where rounding left the piece without
// a sign change (its start's side came from the cell before), the root is the piece's start.
float piece_root(float s0, float s1, float f0, float f1, float iso) {
  float a = s0;
  float b = s1;
  ISOCAST_PRECISE float ga = f0 - iso;
  ISOCAST_PRECISE float gb = f1 - iso;
  if ((ga >= 0.0f) == (gb >= 0.0f)) return s0;
  bool a_high = ga >= 0.0f;
  ISOCAST_PRECISE float s = clamp(a + ga * (a - b) / (gb - ga), a, b);
  for (int i = 0; i < 16; ++i) {
    ISOCAST_PRECISE float g = cubic_at(s) - iso;
    if ((g >= 0.0f) == a_high)
      a = s;
    else
      b = s;
    ISOCAST_PRECISE float slope = (3.0f * e_c3 * s + 2.0f * e_c2) * s + e_c1;
    ISOCAST_PRECISE float next = s - g / slope;
    bool newton = next >= a && next <= b;  // false out of the bracket, or without a slope
    if (!newton) next = 0.5f * (a + b);
    ISOCAST_PRECISE float step = abs(next - s);
    s = next;
    if (newton && step <= 9.5367431640625e-07f) break;
  }
  return s;
}

// The gradient at local position q of the prepared cell c: the trilinear interpolation of the
// voxels' central differences at its 8 corners (what central differences one voxel apart of the
// trilinear field give), from the cell's 8 voxels and the 24 around them.
ISOCAST_CLONED vec3 cell_gradient(ivec3 c, vec3 q) {
  g_reads += 24u;
  load_neighbours(c);
  vec3 g[8];
  ISOCAST_UNROLL
  for (int i = 0; i < 8; ++i) {
    int x = i & 1;
    int y = (i >> 1) & 1;
    int z = (i >> 2) & 1;
    // Each difference: the corner's neighbour inside the cell (e_v) and the one outside it.
    float ox = e_o[3 * i];
    float oy = e_o[3 * i + 1];
    float oz = e_o[3 * i + 2];
    ISOCAST_PRECISE float gx = x == 0 ? e_v[i + 1] - ox : ox - e_v[i - 1];
    ISOCAST_PRECISE float gy = y == 0 ? e_v[i + 2] - oy : oy - e_v[i - 2];
    ISOCAST_PRECISE float gz = z == 0 ? e_v[i + 4] - oz : oz - e_v[i - 4];
    g[i] = vec3(gx, gy, gz);
  }
  float fx = clamp(q.x, 0.0f, 1.0f);
  float fy = clamp(q.y, 0.0f, 1.0f);
  float fz = clamp(q.z, 0.0f, 1.0f);
  ISOCAST_PRECISE vec3 g00 = g[0] + (g[1] - g[0]) * fx;
  ISOCAST_PRECISE vec3 g10 = g[2] + (g[3] - g[2]) * fx;
  ISOCAST_PRECISE vec3 g01 = g[4] + (g[5] - g[4]) * fx;
  ISOCAST_PRECISE vec3 g11 = g[6] + (g[7] - g[6]) * fx;
  ISOCAST_PRECISE vec3 g0 = g00 + (g10 - g00) * fy;
  ISOCAST_PRECISE vec3 g1 = g01 + (g11 - g01) * fy;
  ISOCAST_PRECISE vec3 r = g0 + (g1 - g0) * fz;
  return r;
}

// The first lattice sample past distance t: what T keeps of a crossing (kernel_twopass.glsl
// reads its surface and direction, and its distance to pick the nearest).
int lattice_past(float t) {
  ISOCAST_PRECISE float k = ceil((t - r_t_in) / r_h);
  return int(clamp(k, 0.0f, float(ISOCAST_CROSSING_MAX_K)));
}

// Every crossing of voxel cell c over [ta, tb], nearest first, shaded and composited; the state
// goes on to the cell's exit. The cell must be tested and active, its cubic built (cell_cubic).
ISOCAST_CLONED void cell_crossings(ivec3 c, float ta, float tb) {
  // The monotone pieces: [0, 1] split at the roots of f' = 3 c3 s^2 + 2 c2 s + c1 inside it,
  // by the stable quadratic formula (which also serves c3 = 0).
  // Where f' keeps one sign over [0, 1] by a margin (its Bernstein coefficients c1, c1 + c2 and
  // c1 + 2 c2 + 3 c3 all on one side of it), its roots lie well outside [0, 1], where the
  // formula's rounding cannot bring one in: the cubic is one piece, as the formula would find,
  // without its square root and divisions (most cells the rays cross the surface in).
  ISOCAST_PRECISE float qa = 3.0f * e_c3;
  ISOCAST_PRECISE float qb = 2.0f * e_c2;
  ISOCAST_PRECISE float d1 = e_c1 + e_c2;
  ISOCAST_PRECISE float d2 = d1 + e_c2 + qa;
  ISOCAST_PRECISE float d_margin = (abs(e_c1) + abs(qb) + abs(qa)) * 2.44140625e-04f;
  bool monotone = min(e_c1, min(d1, d2)) > d_margin || max(e_c1, max(d1, d2)) < -d_margin;
  ISOCAST_PRECISE float disc = qb * qb - 4.0f * qa * e_c1;
  float split[4];
  split[0] = 0.0f;
  int pieces = 1;
  if (!monotone && disc >= 0.0f) {
    ISOCAST_PRECISE float q = -0.5f * (qb + (qb >= 0.0f ? sqrt(disc) : -sqrt(disc)));
    float r1 = qa != 0.0f ? q / qa : 2.0f;
    float r2 = q != 0.0f ? e_c1 / q : 2.0f;
    if (r2 < r1) {
      float r = r1;
      r1 = r2;
      r2 = r;
    }
    if (r1 > 0.0f && r1 < 1.0f) split[pieces++] = r1;
    if (r2 > 0.0f && r2 < 1.0f && r2 > split[pieces - 1]) split[pieces++] = r2;
  }
  split[pieces] = 1.0f;
  float value[4];
  for (int i = 0; i <= pieces; ++i) value[i] = cubic_at(split[i]);
  // The crossings of every surface, then nearest first.
  float hit_s[3 * ISOCAST_MAX_SURFACES];
  int hit_surface[3 * ISOCAST_MAX_SURFACES];
  bool hit_rising[3 * ISOCAST_MAX_SURFACES];
  int n = 0;
  for (int s = 0; s < P.dims.w; ++s) {
    uint bit = 1u << uint(s);
    if ((e_active & bit) == 0u) continue;
    float iso = P.iso[s].x;
    bool high = (e_state & bit) != 0u;
    for (int i = 0; i < pieces; ++i) {
      bool next = value[i + 1] >= iso;
      if (next != high) {
        hit_s[n] = piece_root(split[i], split[i + 1], value[i], value[i + 1], iso);
        hit_surface[n] = s;
        hit_rising[n] = next;
        ++n;
      }
      high = next;
    }
  }
  e_state = cell_exit_side();
  for (int i = 1; i < n; ++i)
    for (int j = i; j > 0 && hit_s[j] < hit_s[j - 1]; --j) {
      float t = hit_s[j];
      hit_s[j] = hit_s[j - 1];
      hit_s[j - 1] = t;
      int s = hit_surface[j];
      hit_surface[j] = hit_surface[j - 1];
      hit_surface[j - 1] = s;
      bool r = hit_rising[j];
      hit_rising[j] = hit_rising[j - 1];
      hit_rising[j - 1] = r;
    }
  for (int i = 0; i < n && !ray_done(); ++i) {
    ISOCAST_PRECISE float t = ta + hit_s[i] * (tb - ta);
    ISOCAST_PRECISE vec3 q = e_a + e_b * hit_s[i];
    composite_shaded(t, hit_surface[i], cell_gradient(c, q));
    if (ISOCAST_RECORD) {
      if (g_crossing_count < ISOCAST_MAX_CROSSINGS) {
        g_crossings[g_crossing_count] = uint(lattice_past(t)) |
                                        (hit_rising[i] ? ISOCAST_CROSSING_RISING : 0u) |
                                        (uint(hit_surface[i]) << ISOCAST_CROSSING_SURFACE_SHIFT);
        ++g_crossing_count;
      } else {
        g_overflow = true;
      }
    }
  }
}

// Voxel cell c (counted from the window's first voxel), whose planes are entered at t_ent and
// left at tb: tested, and where active, its crossings; true where it composited some. The
// first cell of a walk that begins past the ray's entry takes its incoming side from the cell
// before it.
ISOCAST_INLINE bool visit_voxel_cell(ivec3 c, float t_ent, float tb) {
  if (e_fresh && t_ent > e_t0) {
    float ta = t_ent;
    ivec3 prev = c;
    for (int a = 0; a < 3; ++a) {
      if (e_step[a] == 0) continue;
      float lo = float(c[a] + P.window[a]);
      if (plane_t(a, e_step[a] > 0 ? lo : lo + 1.0f) == ta) prev[a] -= e_step[a];
    }
    // Its interval and cubic only where its range holds an isovalue (else its range alone
    // gives the side the ray leaves it on, as cell_exit_side would).
    cell_test(prev);
    e_state = e_side;
    if (e_active != 0u) {
      vec2 span = cell_span(0, prev);
      cell_cubic(prev + window_first(), span.x, span.y);
      e_state = cell_exit_side();
    }
    e_fresh = false;
  }
  cell_test(c);
  if (e_active == 0u && !e_fresh) {  // the common case
    e_state = e_side;
    return false;
  }
  ivec3 cw = c + window_first();  // in the whole volume
  float ta = 0.0f;  // found only for an active cell (for every first cell too: 15 M more in pass 2)
  if (e_active != 0u) {
    ta = max(e_t0, t_ent);
    cell_cubic(cw, ta, tb);
  }
  if (e_fresh) {  // the ray's first cell: its side at the entry
    e_fresh = false;
    e_state = 0u;
    for (int s = 0; s < P.dims.w; ++s)
      if (e_c0 >= P.iso[s].x) e_state |= 1u << uint(s);
    e_state = (e_side & ~e_active) | (e_state & e_active);
  }
  if (e_active == 0u) {
    e_state = e_side;
    return false;
  }
  if (cell_no_crossing()) {
    e_state = cell_exit_side();
    return false;
  }
  cell_crossings(cw, ta, tb);
  return true;
}

// ---------------------------------------------------------------- the walk

// The ray's part (P.window.w; isocast/distributed.h): the voxel cells m with own_lo <= m <
// own_hi along every axis, so every cell has one owner. Its interval [e_p0, e_p1) comes from
// the part's planes by plane_t, the same floats as the cells' planes: the cell a walk is in at
// any t inside it is a cell of the part, and no cell of the part lies outside it.
void part_span() {
  e_p0 = -uintBitsToFloat(0x7F7FFFFFu);
  e_p1 = uintBitsToFloat(0x7F7FFFFFu);
  if (P.window.w == 0) return;
  for (int a = 0; a < 3; ++a) {
    if (e_step[a] == 0) {  // the ray stays in one cell along a
      float m = float(voxel_along(a, 0.0f));
      if (!(m >= P.own_lo[a] && m < P.own_hi[a])) e_p1 = e_p0;
      continue;
    }
    float t_lo = plane_t(a, P.own_lo[a]);
    float t_hi = plane_t(a, P.own_hi[a]);
    e_p0 = max(e_p0, e_step[a] > 0 ? t_lo : t_hi);
    e_p1 = min(e_p1, e_step[a] > 0 ? t_hi : t_lo);
  }
}

// The ray's planes and box interval, once per ray (after clip_ray).
void exact_begin() {
  e_step = ivec3(r_d.x > 0.0f ? 1 : (r_d.x < 0.0f ? -1 : 0), r_d.y > 0.0f ? 1 : (r_d.y < 0.0f ? -1 : 0),
                 r_d.z > 0.0f ? 1 : (r_d.z < 0.0f ? -1 : 0));
  // clip_ray's slab test: the box's planes by plane_t's expression, so its exit is the least
  // of the exits plane_t gives.
  e_t0 = r_t_in;
  e_t1 = r_t_out;
  e_fresh = true;
  e_state = 0u;
  part_span();
}

// Walks the ray's cells from distance t_start to its exit, or until it is opaque: with the
// pyramid, coarse cells first, down to the voxel cells of the active ones; without it, every
// voxel cell. Every cell before t_start must hold no crossing (certified two-pass). `near`: the
// surface is expected right there (a certified start): begin with the voxel cells, and go up
// to coarser cells as the walk leaves them, rather than down from the top.
ISOCAST_CLONED void exact_walk(float t_start, bool near) {
  if (r_count <= 0) return;
  exact_begin();
  float t_walk = max(max(t_start, e_t0), e_p0);
  float t_end = min(e_t1, e_p1);
  if (!(t_walk < t_end)) return;
  set_shifts();
  int top = skipping() ? level_top() : 0;
  ivec3 w = window_first();
  ivec3 v0 = voxel_cell_at(t_walk) - w;
  int l = near ? 0 : top;
  ivec3 c = v0 >> c_shift[l];
  // The level's state, set again at each change of level (level_enter).
  float side = 1.0f;
  float t_ent = 0.0f;
  vec3 ext = vec3(0);
  ivec3 box_lo = ivec3(0);
  ivec3 box_hi = ivec3(0);
  level_enter(l, top, c, side, t_ent, ext, box_lo, box_hi);
  float t_cur = t_walk;
  // The voxel cell at t_v: descents through several levels at one t_cur search it once.
  float t_v = t_walk;
  for (int guard = 0; guard < 1 << 26; ++guard) {
    float tb = min(e_t1, min(min(ext.x, ext.y), ext.z));
    if (l > 0) {
      ISOCAST_COUNT(g_cells);
      vec2 r = cell_range(l - 1, c);
      if (range_active(r, true)) {  // look closer: its cells of the level below
        l -= 1;
        if (t_cur != t_v) {
          v0 = voxel_cell_at(t_cur) - w;
          t_v = t_cur;
        }
        c = v0 >> c_shift[l];
        level_enter(l, top, c, side, t_ent, ext, box_lo, box_hi);
        continue;
      }
      // every isovalue is on one side of the whole cell
      e_state = 0u;
      for (int s = 0; s < P.dims.w; ++s)
        if (P.iso[s].y < r.x) e_state |= 1u << uint(s);
      e_fresh = false;
    } else {
      if (visit_voxel_cell(c, t_ent, tb) && ray_done()) return;
    }
    if (!(tb < t_end)) return;
    ivec3 was = c;
    cell_next(side, c, tb, t_ent, ext);
    t_cur = tb;
    if (in_box(c, box_lo, box_hi)) continue;  // the common case: the same level, in the grid
    ivec4 g = level_grid(l);
    if (!in_box(c, ivec3(0), ivec3(g.x - 1, g.y - 1, g.z - 1))) return;
    // From voxel cells into the next pyramid cell of the finest level, inside the same cell of
    // the level above it: where that cell is active, the walk would go up to it, test it and
    // come down again to this voxel cell; it stays instead (the same test and count), its
    // planes already stepped, as the full walk steps them.
    if (l == 0 && top > 0) {
      ivec3 pc = c >> c_shift[1];
      bool same_above = top == 1;
      if (!same_above) {
        int up2 = c_shift[2];
        ivec3 aw = was >> up2;
        ivec3 ac = c >> up2;
        same_above = aw.x == ac.x && aw.y == ac.y && aw.z == ac.z;
      }
      if (same_above && range_active(cell_range(0, pc), true)) {
        ISOCAST_COUNT(g_cells);
        level_box(0, top, c, box_lo, box_hi);
        continue;
      }
    }
    // Up while the step left the cell of the level above.
    while (l < top) {
      int up = c_shift[l + 1] - c_shift[l];
      ivec3 pw = was >> up;
      ivec3 pc = c >> up;
      if (pw.x == pc.x && pw.y == pc.y && pw.z == pc.z) break;
      l += 1;
      c = pc;
      was = pw;
    }
    level_enter(l, top, c, side, t_ent, ext, box_lo, box_hi);
  }
}

void exact_from(float t_start) {
  exact_walk(t_start, false);
}
void exact_all() {
  exact_walk(r_t_in, false);
}

// The whole ray of the baseline and of T's texels, as the frame intersects it.
void trace_all() {
  if (exact_mode())
    exact_all();
  else
    march_all();
}
