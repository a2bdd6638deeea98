// The marches along one ray, shared by both backends: over every sample of the lattice, or,
// with the min-max pyramid (kernel_walk.glsl), over the spans that may meet an isovalue; both
// give the same result bit for bit. Needs kernel_ray.glsl and kernel_walk.glsl.

// Marches from sample k (value fk, already taken) towards the exit, compositing every crossing.
// Stops at the exit, when opaque, or (stop_surface >= 0) right after crossing that surface.
// Returns the first sample index past the last crossing handled, or r_count at the exit.
int march(int k, float fk, int stop_surface) {
  if (skipping()) return march_skipping(k, fk, stop_surface);
  float prev = fk;
  for (int kk = k + 1; kk < r_count; ++kk) {
    float cur = sample_k(kk);
    if (crossed_any(prev, cur)) {
      bool stop = composite_segment(kk, prev, cur, stop_surface);
      if (stop || ray_done()) return kk;
    }
    prev = cur;
  }
  return r_count;
}

// The whole ray (or its part), as the baseline marches it.
void march_all() {
  if (r_count > 0) march(r_first, sample_k(r_first), -1);
}

// The front of the ray, from the box entry (or its part's first sample) up to sample `last` (ISOCAST_NOT_SEARCHED: the
// whole ray): what growth marches of a missed pixel (src/cpu/growth.h).
void march_front(int last) {
  if (last != ISOCAST_NOT_SEARCHED) r_count = min(r_count, last + 1);
  march_all();
}

// The paper's Fig. 3: from a predicted start k, if the sample there is already past `surface`
// (on the side a `rising` crossing leads to), step back towards the eye to the last sample
// before it. Returns that index (its value in fk), or -1 if none exists down to k_floor. The
// first samples are taken one by one (the prediction is usually right); with the pyramid the
// rest of the way back skips what cannot hold the surface.
int back_off(int k, int k_floor, int surface, bool rising, ISOCAST_OUT(float) fk) {
  float iso = P.iso[surface].x;
  fk = 0.0f;
  int k_near = skipping() ? max(k_floor, k - 3) : k_floor;
  for (; k >= k_near; --k) {
    fk = sample_k(k);
    if (above(fk, iso) != rising) return k;
  }
  if (k < k_floor) return -1;
  return back_off_skipping(k + 1, k_floor, iso, rising, fk);
}
