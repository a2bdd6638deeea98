// The per-ray work shared by the baseline and the two-pass method (algorithm.md §1, §2):
// rays on the lattice t_in + k*h, crossings between consecutive samples, bisection refinement,
// headlight shading and front-to-back compositing of several isosurfaces.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "cpu/sampler.h"
#include "isocast/render.h"

namespace isocast::cpu {

inline constexpr int kMaxSurfaces = 8;
inline constexpr int kMaxCrossings = 8;       // crossings a ray remembers (T needs them)
inline constexpr float kOpaqueAlpha = 0.99f;  // early ray termination

// Per-frame constants, in float where the rays use them (as the GPU backend does).
struct FrameSetup {
  Camera camera;
  Mat3 world_to_index;
  Vec3 volume_origin;
  float normal_matrix[9];  // transpose(world_to_index): index-space gradient -> world normal
  float lo[3] = {0, 0, 0}, hi[3];  // index-space box of the voxel centres
  float h = 1;                     // step, world mm
  int surface_count = 0;
  float iso[kMaxSurfaces];
  Rgba color[kMaxSurfaces];
  Shading shading;
  int refine_iterations = 6;
  Rgba background;
};

FrameSetup make_frame_setup(const Volume& volume, const Camera& camera,
                            const RenderSettings& settings);

// One pixel's ray in index space. Sample k sits at world distance t(k) = t_in + k*h.
struct RayLattice {
  Vec3f o, d;       // index-space origin, and direction per world mm
  Vec3f dir_world;  // unit, for the headlight
  float t_in = 0, h = 1;
  int count = 0;  // samples k = 0 .. count-1; 0 when the ray misses the box
  float t(int k) const { return t_in + float(k) * h; }
  Vec3f at_t(float t) const { return o + d * t; }
};

RayLattice make_ray(const FrameSetup& f, double px, double py);

struct Crossing {
  std::int8_t surface = 0;
  bool rising = false;  // value goes from below the isovalue to at-or-above it
  int k = 0;            // first sample past the crossing
};

struct RayResult {
  float r = 0, g = 0, b = 0, a = 0;  // premultiplied colour, composited front to back
  float depth = kMissDepth;
  std::int8_t layer = kMissLayer;
  int crossing_count = 0;
  Crossing crossings[kMaxCrossings];
  bool overflow = false;  // more crossings than remembered
  // The ray's lattice origin t_in: a neighbour puts this ray's crossing k at distance
  // t_in + k*h and finds its own lattice index there (lattices differ where t_in does).
  float t_in = 0;
  bool done() const { return a >= kOpaqueAlpha; }
  bool hit() const { return layer != kMissLayer; }
};

Rgba8 finalize(const RayResult& r, const Rgba& background);

inline bool above(float f, float iso) {
  return f >= iso;
}

template <class T>
class RayKernel {
 public:
  RayKernel(const FrameSetup& f, const Sampler<T>& s) : f_(f), s_(s) {}

  float sample(const RayLattice& ray, int k, std::uint64_t& samples) const {
    ++samples;
    return s_.sample(ray.at_t(ray.t(k)));
  }

  // Marches from sample k (value fk, already taken) towards the exit, compositing every crossing.
  // Stops at the exit, when opaque, or (stop_surface >= 0) right after crossing that surface.
  // Returns the first sample index past the last crossing handled, or ray.count at the exit.
  int march(const RayLattice& ray, int k, float fk, int stop_surface, RayResult& res,
            std::uint64_t& samples, std::uint64_t& shading) const {
    float prev = fk;
    for (int kk = k + 1; kk < ray.count; ++kk) {
      const float cur = sample(ray, kk, samples);
      if (crossed_any(prev, cur)) {
        const bool stop =
            composite_segment(ray, kk, prev, cur, stop_surface, res, samples, shading);
        if (stop || res.done()) return kk;
      }
      prev = cur;
    }
    return ray.count;
  }

  // The paper's Fig. 3: from a predicted start k, if the sample there is already past `surface`
  // (on the side a `rising` crossing leads to), step back towards the eye to the last sample
  // before it. Returns that index and its value, or -1 if no such sample exists down to k_floor.
  int back_off(const RayLattice& ray, int k, int k_floor, int surface, bool rising, float& fk,
               std::uint64_t& samples) const {
    const float iso = f_.iso[surface];
    for (; k >= k_floor; --k) {
      fk = sample(ray, k, samples);
      if (above(fk, iso) != rising) return k;
    }
    return -1;
  }

 private:
  bool crossed_any(float a, float b) const {
    for (int s = 0; s < f_.surface_count; ++s)
      if (above(a, f_.iso[s]) != above(b, f_.iso[s])) return true;
    return false;
  }

  // Bisection inside [t(k-1), t(k)], then a linear step between the bracket's ends.
  float refine(const RayLattice& ray, int k, float f_lo, float f_hi, float iso,
               std::uint64_t& samples) const {
    float t_lo = ray.t(k - 1), t_hi = ray.t(k);
    const bool side_lo = above(f_lo, iso);
    for (int i = 0; i < f_.refine_iterations; ++i) {
      const float t_mid = 0.5f * (t_lo + t_hi);
      ++samples;
      const float f_mid = s_.sample(ray.at_t(t_mid));
      if (above(f_mid, iso) == side_lo) {
        t_lo = t_mid, f_lo = f_mid;
      } else {
        t_hi = t_mid, f_hi = f_mid;
      }
    }
    const float denom = f_hi - f_lo;
    const float w = denom != 0 ? std::clamp((iso - f_lo) / denom, 0.0f, 1.0f) : 0.5f;
    return t_lo + w * (t_hi - t_lo);
  }

  // Handles every surface crossed between samples k-1 and k, nearest first. Returns true when
  // stop_surface was among them.
  bool composite_segment(const RayLattice& ray, int k, float f_prev, float f_cur, int stop_surface,
                         RayResult& res, std::uint64_t& samples, std::uint64_t& shading) const {
    struct Hit {
      float t;
      int s;
      bool rising;
    };
    Hit hits[kMaxSurfaces];
    int n = 0;
    for (int s = 0; s < f_.surface_count; ++s) {
      const bool a = above(f_prev, f_.iso[s]), b = above(f_cur, f_.iso[s]);
      if (a != b) hits[n++] = {refine(ray, k, f_prev, f_cur, f_.iso[s], samples), s, b};
    }
    // Nearest first; insertion sort, as n is almost always 1.
    for (int i = 1; i < n; ++i)
      for (int j = i; j > 0 && hits[j].t < hits[j - 1].t; --j) std::swap(hits[j], hits[j - 1]);
    bool stop = false;
    for (int i = 0; i < n && !res.done(); ++i) {
      composite(ray, hits[i].t, hits[i].s, res, shading);
      if (res.crossing_count < kMaxCrossings) {
        res.crossings[res.crossing_count++] = {std::int8_t(hits[i].s), hits[i].rising, k};
      } else {
        res.overflow = true;
      }
      stop |= hits[i].s == stop_surface;
    }
    return stop;
  }

  void composite(const RayLattice& ray, float t, int s, RayResult& res,
                 std::uint64_t& shading) const {
    if (!res.hit()) {
      res.depth = t;
      res.layer = std::int8_t(s);
    }
    const Vec3f g = s_.gradient(ray.at_t(t));
    shading += 6;
    const float* m = f_.normal_matrix;
    Vec3f n{m[0] * g.x + m[1] * g.y + m[2] * g.z, m[3] * g.x + m[4] * g.y + m[5] * g.z,
            m[6] * g.x + m[7] * g.y + m[8] * g.z};
    const float len = std::sqrt(dot(n, n));
    // Headlight: light and viewer at the eye, both sides of the surface lit.
    const float ndotl = len > 0 ? std::abs(dot(n, ray.dir_world)) / len : 1.0f;
    const Shading& sh = f_.shading;
    const float light = sh.ambient + sh.diffuse * ndotl;
    const float spec = sh.specular * std::pow(ndotl, sh.shininess);
    const Rgba& c = f_.color[s];
    const float w = (1 - res.a) * c.a;
    res.r += w * std::min(c.r * light + spec, 1.0f);
    res.g += w * std::min(c.g * light + spec, 1.0f);
    res.b += w * std::min(c.b * light + spec, 1.0f);
    res.a += w;
  }

  const FrameSetup& f_;
  const Sampler<T>& s_;
};

}  // namespace isocast::cpu
