// The decisions of the two-pass method (algorithm.md §2; docs/design.md), shared by both
// backends: T's packed texels, the predicted start, the crossing-sequence comparison, the cell
// classification with the 4x4 footprint's poke band, the search of an inner or outline pixel
// (the paper's method), and the certified search that starts at the cell's beam depth
// (kernel_beam.glsl). Needs kernel_march.glsl, and from the backend T's texels through
// accessors (aux_depth, aux_color, aux_header, aux_t_in, aux_crossing, aux_beam: a storage
// buffer, an array or textures), with P.image.zw its size.

// ---------------------------------------------------------------- T

uint texel_index(int i, int j) {
  return uint(j) * uint(P.image.z) + uint(i);
}
int texel_layer(uint t) {
  return int(aux_header(t) & ISOCAST_HEADER_LAYER_MASK) - 1;
}
bool texel_hit(uint t) {
  return (aux_header(t) & ISOCAST_HEADER_LAYER_MASK) != 0u;
}
int texel_count(uint t) {
  return int((aux_header(t) >> ISOCAST_HEADER_COUNT_SHIFT) & 0xFu);
}
bool texel_done(uint t) {
  return (aux_header(t) & ISOCAST_HEADER_DONE) != 0u;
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

// The distance along texel t's ray of the sample past its crossing c.
float crossing_t(uint t, uint c) {
  ISOCAST_PRECISE float at = aux_t_in(t) + float(crossing_k(c)) * P.box_hi.w;
  return at;
}

// Texel t's crossing c on this ray's lattice: the texel's k, moved by the difference of the
// two rays' box entries (each ray's lattice starts at its own t_in).
int predicted_k(uint t, uint c) {
  ISOCAST_PRECISE float k = ceil((crossing_t(t, c) - r_t_in) / r_h);
  return int(k);
}

// The same crossings (surface and direction), none forgotten, the same end.
bool same_sequence(uint a, uint b) {
  uint ha = aux_header(a);
  uint hb = aux_header(b);
  uint mask = (0xFu << ISOCAST_HEADER_COUNT_SHIFT) | ISOCAST_HEADER_DONE;
  if ((ha & mask) != (hb & mask) || ((ha | hb) & ISOCAST_HEADER_OVERFLOW) != 0u) return false;
  int count = texel_count(a);
  for (int i = 0; i < count; ++i)
    if ((aux_crossing(a, i) & ~ISOCAST_CROSSING_K_MASK) !=
        (aux_crossing(b, i) & ~ISOCAST_CROSSING_K_MASK))
      return false;
  return true;
}

// ---------------------------------------------------------------- the cell

// Cell (i, j) is the n x n pixels between texels i..i+1 and j..j+1. classify_cell() sets:
uint c_q[4];                // the bracketing texels
int c_class = ISOCAST_CLASS_CULLED;
bool c_has_nearest = false;
uint c_nearest = 0u;        // the texel with the nearest first crossing
int c_sides = 0;            // culled cells: sides (1 top, 2 bottom, 4 left, 8 right) whose ring hit

bool consider(uint t) {
  if (!texel_hit(t)) return false;
  if (!c_has_nearest ||
      crossing_t(t, aux_crossing(t, 0)) <
          crossing_t(c_nearest, aux_crossing(c_nearest, 0))) {
    c_has_nearest = true;
    c_nearest = t;
  }
  return true;
}

void classify_cell(int i, int j) {
  int aw = P.image.z;
  int ah = P.image.w;
  int i1 = min(i + 1, aw - 1);
  int j1 = min(j + 1, ah - 1);
  c_q[0] = texel_index(i, j);
  c_q[1] = texel_index(i1, j);
  c_q[2] = texel_index(i, j1);
  c_q[3] = texel_index(i1, j1);
  c_has_nearest = false;
  c_sides = 0;
  int hits = 0;
  for (int t = 0; t < 4; ++t) hits += consider(c_q[t]) ? 1 : 0;
  c_class = ISOCAST_CLASS_CULLED;
  if (hits == 4) {
    c_class = same_sequence(c_q[0], c_q[1]) && same_sequence(c_q[0], c_q[2]) &&
                      same_sequence(c_q[0], c_q[3])
                  ? ISOCAST_CLASS_INNER
                  : ISOCAST_CLASS_LAYER_CHANGE;
  } else if (hits > 0) {
    c_class = ISOCAST_CLASS_OUTLINE;
  }
  if (c_class == ISOCAST_CLASS_INNER || P.config.w != 4) return;
  // The ring of texels around the cell. A grazing ray can meet a surface in front of every
  // texel of its own cell, so outline pixels start at the ring's nearest crossing too. And a
  // convex surface whose body lies beyond one side can poke between that side's two missing
  // texels into a culled cell; c_sides says which sides to watch.
  for (int jj = max(j - 1, 0); jj <= min(j + 2, ah - 1); ++jj)
    for (int ii = max(i - 1, 0); ii <= min(i + 2, aw - 1); ++ii) {
      if (!consider(texel_index(ii, jj))) continue;
      c_sides |= (jj == j - 1 ? 1 : 0) | (jj == j + 2 ? 2 : 0) | (ii == i - 1 ? 4 : 0) |
                 (ii == i + 2 ? 8 : 0);
    }
}

// The class of pixel (x, y) of cell (i, j), after classify_cell(i, j). A poke of a surface of
// screen radius r reaches n^2 / (8 r) pixels past the side it crosses; for every surface at
// least n pixels across (r >= n / 2) that is at most n / 4: such pixels of a culled cell are
// traced as outline.
int pixel_class(int x, int y, int i, int j) {
  if (c_class != ISOCAST_CLASS_CULLED || c_sides == 0) return c_class;
  int n = P.config.z;
  int band = (n + 3) / 4;
  int x0 = n * i;
  int y0 = n * j;
  if (((c_sides & 1) != 0 && y - y0 <= band) || ((c_sides & 2) != 0 && y0 + n - y <= band) ||
      ((c_sides & 4) != 0 && x - x0 <= band) || ((c_sides & 8) != 0 && x0 + n - x <= band))
    return ISOCAST_CLASS_OUTLINE;
  return ISOCAST_CLASS_CULLED;
}

// ---------------------------------------------------------------- the pixel's search

int g_k_first = 0;  // the first lattice sample this pixel's search began at (growth reads it)

void march_rest(int k) {
  if (k >= r_count || ray_done()) return;
  march(k, sample_k(k), -1);
}

// All four texels saw the same crossings: find each one near its predicted lattice index.
void search_inner() {
  uint q0 = c_q[0];
  int count = texel_count(q0);
  int k_floor = r_first;
  for (int j = 0; j < count; ++j) {
    uint c0 = aux_crossing(q0, j);
    int k_pred = predicted_k(q0, c0);
    for (int t = 1; t < 4; ++t) k_pred = min(k_pred, predicted_k(c_q[t], aux_crossing(c_q[t], j)));
    int s = crossing_surface(c0);
    int start = clamp(k_pred - 1 - ISOCAST_MARGIN_SAMPLES, k_floor, r_count - 1);
    float fk = 0.0f;
    int kb = back_off(start, k_floor, s, crossing_rising(c0), fk);
    if (j == 0) g_k_first = max(kb, r_first);
    if (kb < 0) {  // not where T said: march on
      march_rest(k_floor);
      return;
    }
    k_floor = march(kb, fk, s);
    if (ray_done() || k_floor >= r_count) return;
  }
  // The texels' rays went on to an opaque end that this ray has not reached: march on.
  // Texels that left the volume after their last crossing predict nothing more here.
  if (texel_done(q0)) march_rest(k_floor);
}

// Outline (some texels missed) and layer change (texels disagree): start before the nearest
// predicted crossing and march to the exit as the baseline does.
void search_from_nearest() {
  uint nearest = aux_crossing(c_nearest, 0);
  int start =
      clamp(predicted_k(c_nearest, nearest) - 1 - ISOCAST_MARGIN_SAMPLES, r_first, r_count - 1);
  float fk = 0.0f;
  int kb = back_off(start, r_first, crossing_surface(nearest), crossing_rising(nearest), fk);
  g_k_first = max(kb, r_first);
  if (kb < 0) {
    march_rest(r_first);
    return;
  }
  march(kb, fk, -1);
}

// The paper's search with the exact intersection: the walk starts a margin before the nearest
// first hit its texels saw (lossy, as the paper's: what lies between T's rays may be missed).
void search_exact_from_nearest() {
  float margin = float(1 + ISOCAST_MARGIN_SAMPLES) * r_h;
  exact_from(crossing_t(c_nearest, aux_crossing(c_nearest, 0)) - 2.0f * r_h - margin);
}

// Pass 2's search of a pixel of class cls (not culled), on the ray the backend has set.
void search_pixel(int cls) {
  g_k_first = r_first;
  if (r_count <= 0) return;
  if (exact_mode())
    search_exact_from_nearest();
  else if (cls == ISOCAST_CLASS_INNER)
    search_inner();
  else
    search_from_nearest();
}

// ---------------------------------------------------------------- the pixel's search, certified

uint g_certified = 0u;  // this pixel started past its entry, or was culled, by the certificate
uint g_corrected = 0u;  // T's prediction for this pixel was refused by the certificate

// Pass 2 of pixel (x, y) in cell (i, j), on the ray the backend has set, after
// classify_cell(i, j): starts at `start`, where the beam of a part of the cell's pixels that
// holds this one is certified (at or past the cell's own, aux_beam; +inf where that beam is
// empty), and marches with skipping to the end. Returns the pixel's class
// (ISOCAST_CLASS_CULLED when the cell's beam is empty).
int search_certified_from(int i, int j, int x, int y, float start) {
  float depth = aux_beam(texel_index(i, j));
  int t_class = pixel_class(x, y, i, j);
  g_certified = 0u;
  g_corrected = 0u;
  if (isinf(depth)) {
    g_certified = 1u;
    return ISOCAST_CLASS_CULLED;
  }
  // T's own start for this pixel, which it would have taken uncertified: the refused ones are
  // the surfaces T did not see (a culled cell, or a surface in front of its prediction).
  if (t_class == ISOCAST_CLASS_CULLED)
    g_corrected = 1u;
  else if (crossing_t(c_nearest, aux_crossing(c_nearest, 0)) - 2.0f * r_h > depth)
    g_corrected = 1u;
  int cls = t_class == ISOCAST_CLASS_CULLED ? ISOCAST_CLASS_OUTLINE : t_class;
  if (r_count <= 0) return cls;
  if (isinf(start)) {  // this pixel's part of the cell meets no active cell
    g_certified = 1u;
    return cls;
  }
  if (exact_mode()) {  // the walk's cells before the start are empty: the same roots
    if (start > r_t_in) g_certified = 1u;
    exact_walk(start, true);
    return cls;
  }
  int k0 = floor_pos((start - r_t_in) / r_h) - 1;
  if (k0 >= r_count) {  // the whole ray before the certified depth: it meets nothing
    g_certified = 1u;
    return cls;
  }
  if (k0 <= r_first) {
    march_all();
    return cls;
  }
  g_certified = 1u;
  march(k0, sample_k(k0), -1);
  return cls;
}

// ... starting where the cell's beam is certified.
int search_certified(int i, int j, int x, int y) {
  return search_certified_from(i, j, x, y, aux_beam(texel_index(i, j)));
}
