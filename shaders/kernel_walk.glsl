// Empty-space skipping, shared by both backends (algorithm.md §6, docs/design.md): a walk of the
// ray's lattice through the min-max pyramid, cut into chunks of consecutive samples, each chunk
// the samples of one cell of some level and known active or not; and the marches that take
// samples only where they must. Every sample stays on the lattice t_in + k*h, and the result is
// the march over every sample's, bit for bit.
//
// Why it is exact. A cell is active when an isovalue lies in its range (min <= iso <= max over
// its voxels, widened by 8 ulps for the float rounding of the trilinear lerps); a trilinear
// sample lies in the range of the cell of its voxel cell, so a sample in an inactive cell is on
// the side of every isovalue that all of that cell's voxels are on. Float rounding is monotone,
// so along each axis the computed position of sample k, t_in + k*h and o + d*t in float exactly
// as the sampler computes them, moves monotonically with k: the samples of a chunk lie in the
// box of cells spanned by the cells of its first and last sample, computed from those samples'
// own positions (cell_of), and the walk checks that whole box. A run of inactive chunks is
// then connected (boxes that touch share voxels), so all its samples are on one side of every
// isovalue; the march takes the run's first sample (after the active samples before it) and its
// last one (before the active samples after it) and skips the rest: no crossing can lie
// between any two of them. The walk's cell stepping is plain float DDA; it only decides where
// chunks end, never what is skipped.
//
// Needs kernel_lattice.glsl and kernel_ray.glsl, and from the backend `uint pyr_word(uint w)`,
// the pyramid's word w (a storage buffer, an array or a texture), and `vec2 voxel_range(ivec3
// c)`, the least and largest of voxel cell c's 8 voxels as the sampler reads them.

// ISOCAST_NO_SKIP: the backend compiled a variant without skipping (as exact_mode()).
bool skipping() {
#ifdef ISOCAST_NO_SKIP
  return false;
#else
  return P.skip.x > 0 && (P.skip.w & ISOCAST_SKIP_MARCHES) != 0;
#endif
}

// floor and ceil where x >= 0 is all that matters: by truncation, one instruction on both
// backends (x86-64 before SSE4.1 calls libm for floor). Where rounding makes x slightly
// negative the result only moves a chunk's end by a sample, which the check covers.
int floor_pos(float x) {
  return int(x);
}
int ceil_pos(float x) {
  int i = int(x);
  return float(i) < x ? i + 1 : i;
}

// Componentwise min and max of cell indices, spelled out: GLM's vector forms go through
// function pointers the compiler does not always inline.
ivec3 min3(ivec3 a, ivec3 b) {
  return ivec3(min(a.x, b.x), min(a.y, b.y), min(a.z, b.z));
}
ivec3 max3(ivec3 a, ivec3 b) {
  return ivec3(max(a.x, b.x), max(a.y, b.y), max(a.z, b.z));
}

// The range of values of cell c of pyramid level l, in data units.
ISOCAST_INLINE vec2 cell_range(int l, ivec3 c) {
  ivec4 g = P.skip_grid[l];
  uint cell = (uint(c.z) * uint(g.y) + uint(c.y)) * uint(g.x) + uint(c.x);
  uint w = uint(P.skip_offset[l]) + cell * uint(P.skip.z);
  if (P.skip.y == ISOCAST_RANGE_F32)
    return vec2(uintBitsToFloat(pyr_word(w)), uintBitsToFloat(pyr_word(w + 1u)));
  uint v = pyr_word(w);
  if (P.skip.y == ISOCAST_RANGE_U16) return vec2(float(v & 0xFFFFu), float(v >> 16));
  return vec2(float(int(v << 16) >> 16), float(int(v) >> 16));
}

// How far every range is widened for the float rounding of the trilinear lerps: 2^-20 of its
// largest magnitude, 8 ulps.
ISOCAST_INLINE float range_pad(vec2 r) {
  return max(abs(r.x), abs(r.y)) * 9.5367431640625e-07f;
}

// Whether an isovalue lies in the range r; `data` says r is in data units (the pyramid's), else
// in the sampler's (a voxel cell's corners as the sampler reads them).
ISOCAST_INLINE bool range_active(vec2 r, bool data) {
  float pad = range_pad(r);
  float lo = r.x - pad;
  float hi = r.y + pad;
  bool any = false;
  for (int s = 0; s < P.dims.w; ++s) {
    float iso = data ? P.iso[s].y : P.iso[s].x;
    any = any || (iso >= lo && iso <= hi);
  }
  return any;
}

// ---------------------------------------------------------------- walk levels

// The walks step through levels of cells: level 0 the voxel cells, whose ranges are those of
// their 8 voxels (voxel_range, from the backend), used when ISOCAST_SKIP_VOXELS is set; levels
// 1 .. P.skip.x the pyramid's, finest first.
int level_top() {
  return P.skip.x;
}
int level_bottom() {
  return (P.skip.w & ISOCAST_SKIP_VOXELS) != 0 ? 0 : 1;
}
// The window's first voxel in the whole volume (distributed: a brick's; else 0): the walks
// count their cells from it, the backends' reads from the whole volume's first.
ISOCAST_INLINE ivec3 window_first() {
  return ivec3(P.window.x, P.window.y, P.window.z);
}
// Cells per axis (xyz) and the cell side in voxel cells (w) of level wl.
// Level 0's is set once a kernel, with the shifts that every walk reads first (set_shifts).
ivec4 c_voxel_grid = ivec4(1);
ISOCAST_INLINE ivec4 level_grid(int wl) {
  if (wl > 0) return P.skip_grid[wl - 1];
  return c_voxel_grid;
}
ISOCAST_INLINE bool level_active(int wl, ivec3 c) {
  return wl > 0 ? range_active(cell_range(wl - 1, c), true) : range_active(voxel_range(c), false);
}

// What the range r of all the voxels of a box of voxel cells says of its cells: 1, one of them
// is active; 0, none is; -1, it cannot say. r is the union of the cells' ranges. An isovalue
// inside it lies between two voxels of the box, and so (the voxels being connected) between
// two neighbouring ones, which share a cell: that cell's range holds it. An isovalue outside
// r widened by r's pad is outside every cell's widened range (a cell's pad is at most r's, and
// float rounding is monotone). Only one in r's margin needs the cells one by one.
int box_range_active(vec2 r) {
  float pad = range_pad(r);
  float lo = r.x - pad;
  float hi = r.y + pad;
  int result = 0;
  for (int s = 0; s < P.dims.w; ++s) {
    float iso = P.iso[s].x;
    if (iso >= r.x && iso <= r.y)
      result = 1;
    else if (result == 0 && iso >= lo && iso <= hi)
      result = -1;
  }
  return result;
}

// Whether any cell of level wl in the box [a, b] of cells is active. Like range_active, without a
// return inside a loop (see beam_depth). A backend that defines ISOCAST_VOXEL_BOX_RANGE gives
// `vec2 voxel_box_range(ivec3 a, ivec3 b)`, the range of all the voxels of voxel cells a .. b,
// read once each (the CPU; a GPU's texture cache already serves the cells' shared voxels).
ISOCAST_INLINE bool box_active(int wl, ivec3 a, ivec3 b) {
  if (a.x == b.x && a.y == b.y && a.z == b.z) return level_active(wl, a);  // the common case
#if defined(ISOCAST_VOXEL_BOX_RANGE)
  if (wl == 0) {
    int decided = box_range_active(voxel_box_range(a, b));
    if (decided >= 0) return decided == 1;
  }
#endif
  bool any = false;
  for (int z = a.z; z <= b.z && !any; ++z)
    for (int y = a.y; y <= b.y && !any; ++y)
      for (int x = a.x; x <= b.x && !any; ++x)
        any = level_active(wl, ivec3(x, y, z));
  return any;
}

// ---------------------------------------------------------------- the walk

// The walk goes through samples c_k .. c_end (in steps of c_dir, +1 or -1), cell by cell of
// each level: a float DDA along the ray (forwards: u = t; backwards: u = -t along -d).
int c_dir = 1;
int c_k = 0;    // the next sample to put in a chunk
int c_end = 0;  // the last sample of the walk
int c_level = 0;
int c_limit[ISOCAST_MAX_LEVELS + 1];     // the last sample of the current cell of the level above
vec3 c_umax[ISOCAST_MAX_LEVELS + 1];     // where the ray reaches the cell's next face per axis
vec3 c_delta[ISOCAST_MAX_LEVELS + 1];    // u from one face to the next along each axis
float c_uentry[ISOCAST_MAX_LEVELS + 1];  // where the DDA entered its current cell
int c_begin = 0;      // the walk's first sample
bool c_gaps = false;  // consecutive samples may lie more than a voxel apart (a long step)
float c_inv_h = 1.0f;
vec3 c_o = vec3(0);  // the DDA's ray: c_o + c_dv * u
vec3 c_dv = vec3(0);
vec3 c_inv_d = vec3(0);                // 1 / c_dv (0 where it is 0)
int c_shift[ISOCAST_MAX_LEVELS + 1];   // log2 of each level's cell side

// log2 of a power of two (findLSB is not GLSL ES 3.00).
int log2_pow2(int side) {
  int s = 0;
  while (s < 30 && (1 << s) < side) ++s;
  return s;
}
bool c_shifts_set = false;  // they depend on P alone: once per kernel
void set_shifts() {
  if (c_shifts_set) return;
  c_shifts_set = true;
  c_voxel_grid = ivec4(max(P.window_dims.x - 1, 1), max(P.window_dims.y - 1, 1),
                       max(P.window_dims.z - 1, 1), 1);
  c_shift[0] = 0;
  for (int l = 1; l <= P.skip.x; ++l) c_shift[l] = log2_pow2(P.skip_grid[l - 1].w);
}

// The cell of level wl whose voxels sample k reads, from the sample's position as the sampler
// computes it (clamped to the box, truncated to its voxel cell, counted from the window's first
// voxel). The texture unit's filter
// (ISOCAST_HW_LINEAR, ISOCAST_SKIP_FILTERED) places samples to 1/256 voxel, so there the cell
// may be the neighbour's: lo and hi bound it.
int cell_along(float x, int a, int shift, int cells) {
  return min(max(int(clamp(x, 0.0f, P.box_hi[a])) - P.window[a], 0) >> shift, cells - 1);
}
void cell_of(int wl, int k, ISOCAST_OUT(ivec3) lo, ISOCAST_OUT(ivec3) hi) {
  vec3 p = ray_at(ray_t(k));
  ivec4 g = level_grid(wl);
  int shift = c_shift[wl];
  lo = ivec3(cell_along(p.x, 0, shift, g.x), cell_along(p.y, 1, shift, g.y),
             cell_along(p.z, 2, shift, g.z));
  hi = lo;
  if ((P.skip.w & ISOCAST_SKIP_FILTERED) == 0) return;
  float blur = 0.00390625f;
  lo = ivec3(cell_along(p.x - blur, 0, shift, g.x), cell_along(p.y - blur, 1, shift, g.y),
             cell_along(p.z - blur, 2, shift, g.z));
  hi = ivec3(cell_along(p.x + blur, 0, shift, g.x), cell_along(p.y + blur, 1, shift, g.y),
             cell_along(p.z + blur, 2, shift, g.z));
}

// Where the DDA along one axis next reaches a face of a cell of `side` from position x at u,
// and how far apart those faces are; 3e38 along an axis the ray does not move on.
vec2 dda_axis(float x, float d, float inv_d, float side, float u) {
  if (d == 0.0f) return vec2(3.0e38f);
  float c = float(int(max(x, 0.0f) * (1.0f / side)));  // the cell it starts in
  float bound = (d > 0.0f ? c + 1.0f : c) * side;
  return vec2(u + max((bound - x) * inv_d, 0.0f), side * abs(inv_d));
}

// The ray the DDA follows (it only guides the walks: what is skipped is checked elsewhere).
void dda_ray(vec3 o, vec3 d) {
  c_o = o;
  c_dv = d;
  c_inv_d = vec3(d.x != 0.0f ? 1.0f / d.x : 0.0f, d.y != 0.0f ? 1.0f / d.y : 0.0f,
                 d.z != 0.0f ? 1.0f / d.z : 0.0f);
}

// The DDA's next face at level wl: where it leaves its current cell (the smallest of c_umax),
// stepping it into the next one.
float dda_step(int wl) {
  vec3 um = c_umax[wl];
  float u_exit = 0.0f;
  if (um.x <= um.y && um.x <= um.z) {
    u_exit = um.x;
    um.x += c_delta[wl].x;
  } else if (um.y <= um.z) {
    u_exit = um.y;
    um.y += c_delta[wl].y;
  } else {
    u_exit = um.z;
    um.z += c_delta[wl].z;
  }
  c_umax[wl] = um;
  return u_exit;
}

// The DDA of level wl from u (a point the ray passes), in the window's cells.
void dda_begin(int wl, float u) {
  vec3 d = c_dv;
  vec3 p = c_o + d * u - vec3(float(P.window.x), float(P.window.y), float(P.window.z));
  float side = float(level_grid(wl).w);
  vec2 x = dda_axis(p.x, d.x, c_inv_d.x, side, u);
  vec2 y = dda_axis(p.y, d.y, c_inv_d.y, side, u);
  vec2 z = dda_axis(p.z, d.z, c_inv_d.z, side, u);
  c_umax[wl] = vec3(x.x, y.x, z.x);
  c_delta[wl] = vec3(x.y, y.y, z.y);
  c_uentry[wl] = u;
}

void walk_begin(int k_first, int k_last, int dir) {
  c_dir = dir;
  c_k = k_first;
  c_end = k_last;
  c_level = level_top();
  c_limit[c_level] = k_last;
  c_begin = k_first;
  vec3 ad = abs(r_d);
  c_gaps = max(max(ad.x, ad.y), ad.z) * r_h >= 1.0f;
  c_inv_h = 1.0f / r_h;
  dda_ray(r_o, dir > 0 ? r_d : -r_d);
  set_shifts();
  dda_begin(c_level, float(dir) * ray_t(k_first));
}

// The last sample (in the walk's direction) at or before u.
int last_sample_at(float u) {
  return c_dir > 0 ? floor_pos((u - r_t_in) * c_inv_h) : ceil_pos((-u - r_t_in) * c_inv_h);
}

// The next chunk: samples ka .. kb (kb in the walk's direction from ka), all inside one cell
// of the finest level that is active, or inside an inactive box of cells of some level.
// False when the walk is through.
bool walk_next(ISOCAST_OUT(int) ka, ISOCAST_OUT(int) kb, ISOCAST_OUT(bool) is_active) {
  int bottom = level_bottom();
  while ((c_end - c_k) * c_dir >= 0) {
    int l = c_level;
    // The DDA moves on to the next cell of this level; a descent starts where this one began.
    float u_exit = dda_step(l);
    float u_entry = c_uentry[l];
    c_uentry[l] = u_exit;
    ISOCAST_COUNT(g_cells);
    ka = c_k;
    kb = last_sample_at(u_exit);
    kb = c_dir > 0 ? min(kb, c_limit[l]) : max(kb, c_limit[l]);
    if ((kb - ka) * c_dir < 0) continue;  // no sample in this cell
    ivec3 alo, ahi, blo, bhi;
    cell_of(l, ka, alo, ahi);
    cell_of(l, kb, blo, bhi);
    ivec3 lo = min3(alo, blo);
    ivec3 hi = max3(ahi, bhi);
    // Samples a voxel or more apart may read cells that do not touch: the box then reaches
    // back to the sample before the chunk, so that a run of inactive chunks stays connected.
    if (c_gaps && ka != c_begin) {
      ivec3 plo, phi;
      cell_of(l, ka - c_dir, plo, phi);
      lo = min3(lo, plo);
      hi = max3(hi, phi);
    }
    bool act = box_active(l, lo, hi);
    if (act && l > bottom) {  // look closer: this cell's samples, at the next finer level
      c_limit[l - 1] = kb;
      c_level = l - 1;
      dda_begin(l - 1, u_entry);
      continue;
    }
    is_active = act;
    c_k = kb + c_dir;
    while (c_level < level_top() && (c_k - c_limit[c_level]) * c_dir > 0) ++c_level;
    return true;
  }
  return false;
}

// ---------------------------------------------------------------- marches over the chunks

// march() with skipping, from sample k (value fk, taken). An active chunk's samples are all
// taken; of a run of inactive chunks only the first sample (compared with the one before, as
// the full march compares it) and the last (taken afresh, for the samples after it).
int march_skipping(int k, float fk, int stop_surface) {
  if (k + 1 > r_count - 1) return r_count;
  float prev = fk;
  int taken = k;  // the last sample taken
  bool in_run = false;
  int run_last = k;
  walk_begin(k + 1, r_count - 1, 1);
  int ka = 0;
  int kb = 0;
  bool is_active = false;
  while (walk_next(ka, kb, is_active)) {
    if (!is_active && in_run) {
      run_last = kb;
      continue;
    }
    int from = ka;
    int to = kb;
    if (!is_active) {  // a run begins: its first sample
      to = ka;
      in_run = true;
      run_last = kb;
    } else if (in_run) {  // a run ends: its last sample, afresh
      in_run = false;
      if (run_last > taken) {
        prev = sample_k(run_last);
        taken = run_last;
      }
    }
    for (int k2 = max(from, taken + 1); k2 <= to; ++k2) {
      float cur = sample_k(k2);
      if (crossed_any(prev, cur)) {
        bool stop = composite_segment(k2, prev, cur, stop_surface);
        if (stop || ray_done()) return k2;
      }
      prev = cur;
      taken = k2;
    }
  }
  return r_count;
}

// back_off() further back than its first samples, towards the eye from sample `from` (taken,
// past the surface): of a run of inactive chunks only its first sample; the rest are on its
// side, so none of them is the sample before the surface.
int back_off_skipping(int from, int k_floor, float iso, bool rising, ISOCAST_OUT(float) fk) {
  if (from - 1 < k_floor) return -1;
  bool in_run = false;
  walk_begin(from - 1, k_floor, -1);
  int ka = 0;
  int kb = 0;
  bool is_active = false;
  while (walk_next(ka, kb, is_active)) {
    if (!is_active && in_run) continue;
    in_run = !is_active;
    int to = is_active ? kb : ka;
    for (int k2 = ka; k2 >= to; --k2) {
      fk = sample_k(k2);
      if (above(fk, iso) != rising) return k2;
    }
  }
  return -1;
}
