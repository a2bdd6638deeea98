// The beams of certified two-pass, shared by both backends (docs/design.md): pass 1 walks, for
// each cell of T (the n x n pixels from texel (i, j)), the beam that holds all the rays of its
// pixels through the min-max pyramid, to the first distance where any of them may sample an
// active cell (beam_depth); pass 2 starts each pixel there (kernel_twopass.glsl
// search_certified) and marches to its end. Every sample a pixel skips then lies in an inactive
// cell, and consecutive ones in touching cells, so no crossing is lost and the image is the
// baseline's, bit for bit, at every n. A cell whose beam meets no active cell at all is culled:
// none of its rays can cross a surface. Needs kernel_walk.glsl.
//
// The beam. A pixel's direction is a convex combination of the cell's four corner pixels'
// unnormalised directions; normalised, its point at distance t is a convex combination of the
// corners' points at one distance in [t, kappa t], kappa = max |D_corner| / min |D_pixel| (1
// for orthographic rays, whose points are convex combinations at t). So over [t0, t1] the
// pixels' points lie in the box of the corners' points at t0 and kappa t1, grown by the float
// rounding of the rays both backends build (2^-16 of the coordinates' size: far more than a few
// ulps of the CPU's rays rounded from double or the GPU's built in float).

// The beam of cell (i, j): its corner rays, kappa, and the box of the pixels' points for t in
// [t0, t1], clipped to the region of the rays' samples (P.region_lo .. region_hi: the volume's
// box, or what holds a distributed part's samples), empty when lo > hi on an axis.
vec3 b_o[4];
vec3 b_d[4];
float b_kappa = 1.0f;
float b_eps = 0.0f;

void beam_box(float t0, float t1, ISOCAST_OUT(vec3) lo, ISOCAST_OUT(vec3) hi) {
  float t_far = t1 * b_kappa;
  lo = vec3(3.0e38f);
  hi = vec3(-3.0e38f);
  for (int c = 0; c < 4; ++c) {
    vec3 p0 = b_o[c] + b_d[c] * t0;
    vec3 p1 = b_o[c] + b_d[c] * t_far;
    lo = min(lo, min(p0, p1));
    hi = max(hi, max(p0, p1));
  }
  lo = max(lo - vec3(b_eps), vec3(P.region_lo.x, P.region_lo.y, P.region_lo.z));
  hi = min(hi + vec3(b_eps), vec3(P.region_hi.x, P.region_hi.y, P.region_hi.z));
}

// Whether a cell of walk level wl that the box touches is active; false for an empty box.
ISOCAST_CLONED bool beam_active(int wl, vec3 lo, vec3 hi) {
  if (lo.x > hi.x || lo.y > hi.y || lo.z > hi.z) return false;
  ivec4 g = level_grid(wl);
  int shift = c_shift[wl];
  ivec3 last = ivec3(g.x - 1, g.y - 1, g.z - 1);
  ivec3 w = window_first();
  ivec3 a = min3(max3(ivec3(lo) - w, ivec3(0)) >> shift, last);
  ivec3 b = min3(max3(ivec3(hi) - w, ivec3(0)) >> shift, last);
  g_box += uint((b.x - a.x + 1) * (b.y - a.y + 1) * (b.z - a.z + 1));
  return box_active(wl, a, b);
}

// The voxel cells a box spans, at most.
float box_voxel_cells(vec3 lo, vec3 hi) {
  vec3 e = floor(hi) - floor(lo) + vec3(1.0f);
  return e.x * e.y * e.z;
}

// The distance before which no ray of the pixels [px0, px1] x [py0, py1] can sample an active
// cell of the finest level, none doing so before t_from; +inf when none can at all.
ISOCAST_CLONED float beam_depth_over(int px0, int py0, int px1, int py1, float t_from, float box_limit) {
  float x0 = float(px0);
  float y0 = float(py0);
  float x1 = float(px1);
  float y1 = float(py1);
  vec3 unused;
  camera_ray(x0, y0, b_o[0], b_d[0], unused);
  camera_ray(x1, y0, b_o[1], b_d[1], unused);
  camera_ray(x0, y1, b_o[2], b_d[2], unused);
  camera_ray(x1, y1, b_o[3], b_d[3], unused);
  b_kappa = 1.0f;
  if (P.config.y == 0) {
    // |D|^2 = 1 + sx^2 + sy^2 over the cell's screen rectangle: its largest at a corner, its
    // smallest where the rectangle comes nearest the image centre.
    float sxa = (x0 + 0.5f) * P.screen.x + P.screen.y;
    float sxb = (x1 + 0.5f) * P.screen.x + P.screen.y;
    float sya = (y0 + 0.5f) * P.screen.z + P.screen.w;
    float syb = (y1 + 0.5f) * P.screen.z + P.screen.w;
    float mx = max(sxa * sxa, sxb * sxb), my = max(sya * sya, syb * syb);
    float nx = sxa * sxb <= 0.0f ? 0.0f : min(sxa * sxa, sxb * sxb);
    float ny = sya * syb <= 0.0f ? 0.0f : min(sya * sya, syb * syb);
    b_kappa = sqrt((1.0f + mx + my) / (1.0f + nx + ny)) * 1.0001f;
  }
  float t_lo = max(P.beam.x, t_from);
  float t_hi = P.beam.y;
  float size = 1.0f;
  for (int c = 0; c < 4; ++c) {
    vec3 ao = abs(b_o[c]);
    vec3 ad = abs(b_d[c]);
    size = max(size, max(max(ao.x, ao.y), ao.z) + max(max(ad.x, ad.y), ad.z) * t_hi * b_kappa);
  }
  b_eps = size * 1.52587890625e-05f;  // 2^-16
  // The walk: a DDA along the beam's middle ray guides the steps, level by level as the walk
  // of the marches (kernel_walk.glsl); each step checks the beam's whole box.
  set_shifts();
  dda_ray((b_o[0] + b_o[1] + b_o[2] + b_o[3]) * 0.25f, (b_d[0] + b_d[1] + b_d[2] + b_d[3]) * 0.25f);
  int top = level_top();
  int bottom = level_bottom();
  int l = top;
  float u = t_lo;
  float parent_exit[ISOCAST_MAX_LEVELS + 1];
  for (int k = 0; k <= ISOCAST_MAX_LEVELS; ++k) parent_exit[k] = t_hi;
  dda_begin(l, u);
  // No return inside the loop: Mesa's llvmpipe compiled one here as a plain break, ending the
  // walk with the cell's depth lost (seen as culled cells on builtin:filaments at n = 7).
  float depth = inf_float();
  while (u < t_hi) {
    float u1 = min(dda_step(l), l < top ? parent_exit[l + 1] : t_hi);
    u1 = max(u1, u);  // the DDA's float faces may lag a hair: the box still covers [u, u1]
    ISOCAST_COUNT(g_cells);
    vec3 lo, hi;
    beam_box(u, u1, lo, hi);
    if (beam_active(l, lo, hi)) {
      // A box over many voxel cells for its pixels stops at the pyramid's finest level: testing
      // each cell (8 reads apiece) costs more than the pixels' walks from the earlier start
      // (docs/design.md).
      if (l == bottom || (l == 1 && box_voxel_cells(lo, hi) > box_limit)) {
        depth = u;
        break;
      }
      parent_exit[l] = u1;
      l -= 1;
      dda_begin(l, u);
    } else {
      u = u1;
      while (l < top && u >= parent_exit[l + 1]) ++l;
    }
  }
  return depth;
}

// The beam of the pixels of cell (i, j) of T.
float beam_depth(int i, int j) {
  int n = P.config.z;
  return beam_depth_over(n * i, n * j, min(n * i + n - 1, P.image.x - 1),
                         min(n * j + n - 1, P.image.y - 1), P.beam.x,
                         ISOCAST_BEAM_VOXEL_BOX * float(n * n));
}
