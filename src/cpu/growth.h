// Growth, a pass of ours after the paper's two: a missed pixel next to a hit marches the front
// of its ray, the part pass 2 skipped, so that every silhouette T saw ends where the baseline's
// does.
//
// Pass 2 starts a pixel near the nearest crossing that T's texels around it saw, and culls a
// pixel whose texels all missed. A surface nearer than all of those texels' (the rim of a thin
// plate or an ear seen edge-on, in front of the head behind it), or one poking into a culled
// cell, lies between T's rays and is lost there: the hit/miss mismatches that grow with n.
// Such a surface is continuous on the screen, so it borders a pixel that hit. Growth runs
// rounds: in round r every missed pixel with a neighbour (of 8) that hit in round r-1 (round 0:
// pass 2) marches from the box entry up to the sample pass 2 began at (to the exit if culled);
// what it finds seeds round r+1. Pass 2 saw no crossing past that sample, so a pixel growth
// marched has its whole ray marched as the baseline marches it: its result is the baseline's,
// bit for bit. Only surfaces no pixel of which was hit can still be lost.
//
// Rounds are synchronous (a round reads only the hits of earlier rounds), so the result does
// not depend on the order or the threads its pixels run on, and the GL kernels
// (shaders/raycast.comp, ISOCAST_METHOD_GROW_LIST and _GROW) reach the same pixels in the same
// rounds.
#pragma once
#include <vector>

#include "cpu/methods.h"
#include "core/parallel_tiles.h"

namespace isocast::cpu {

template <class T>
class Growth {
 public:
  // k_first: per pixel, the lattice sample pass 2 began its search at (0: the whole ray was
  // searched; ISOCAST_NOT_SEARCHED: culled). Growth sets it to 0 for the pixels it marches.
  Growth(const Sampler<T>& sampler, const FrameSetup& setup, Frame& frame,
         std::vector<int>& k_first)
      : sampler_(sampler), setup_(setup), frame_(frame), k_first_(k_first) {}

  // Runs rounds until one finds nothing (at most ISOCAST_GROWTH_MAX_ROUNDS).
  void run(int threads, std::vector<Counters>& counters, GrowthTotals& totals) {
    const int w = frame_.color.width, h = frame_.color.height;
    // Round 1's candidates, in one parallel sweep: missed pixels not searched from the box
    // entry, next to a hit of pass 2.
    std::vector<std::vector<int>> found_by(threads);
    parallel_tiles(w, h, 64, threads, [&](int x0, int y0, int x1, int y1, int t) {
      for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) {
          const int q = y * w + x;
          if (!candidate(q)) continue;
          bool next_to_hit = false;
          for_neighbours(q, [&](int p) { next_to_hit |= hit(p); });
          if (next_to_hit) found_by[t].push_back(q);
        }
    });
    std::vector<int> candidates, seeds;
    for (const auto& v : found_by) candidates.insert(candidates.end(), v.begin(), v.end());
    std::vector<std::uint8_t> listed(std::size_t(w) * h, 0);  // the round a pixel was listed for
    for (int round = 1; round <= ISOCAST_GROWTH_MAX_ROUNDS && !candidates.empty(); ++round) {
      totals.rounds = round;
      totals.traced += candidates.size();
      // Each candidate writes only its own pixel, and no candidate reads another's.
      parallel_tiles(int(candidates.size()), 1, 64, threads, [&](int i0, int, int i1, int, int t) {
        RayKernel<T> k(setup_, sampler_);
        for (int i = i0; i < i1; ++i) march_front(k, candidates[i], counters[t]);
      });
      seeds.clear();
      for (int q : candidates) {
        k_first_[q] = 0;  // marched whole: never a candidate again
        if (hit(q)) seeds.push_back(q);
      }
      totals.hits += seeds.size();
      candidates.clear();
      for (int p : seeds)
        for_neighbours(p, [&](int q) {
          if (!candidate(q) || listed[q] == round + 1) return;
          listed[q] = std::uint8_t(round + 1);
          candidates.push_back(q);
        });
    }
  }

 private:
  bool hit(int p) const { return frame_.layer.pixels[p] != kMissLayer; }
  bool candidate(int q) const { return !hit(q) && k_first_[q] > 0; }

  template <class F>
  void for_neighbours(int p, F&& f) const {
    const int w = frame_.color.width, h = frame_.color.height, x = p % w, y = p / w;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int xx = x + dx, yy = y + dy;
        if ((dx || dy) && xx >= 0 && yy >= 0 && xx < w && yy < h) f(yy * w + xx);
      }
  }

  // Marches pixel q's ray from the box entry up to the sample pass 2 began at.
  void march_front(RayKernel<T>& k, int q, Counters& c) const {
    const int w = frame_.color.width;
    k.reset_result();
    k.make_ray(q % w, q / w);
    k.march_front(k_first_[q]);
    // A culled pixel marched is an outline pixel now (the classes say what was traced).
    auto cls = PixelClass(frame_.pixel_class.pixels[q]);
    if (cls == PixelClass::Culled) {
      cls = PixelClass::Outline;
      frame_.pixel_class.pixels[q] = std::uint8_t(cls);
      c.class_pixels[int(PixelClass::Culled)]--, c.class_pixels[int(cls)]++;
    }
    if (k.g_layer >= 0) store_result(frame_, q % w, q / w, k, cls);
    c.samples_pass2 += k.g_samples;
    c.shading += k.g_shading;
    c.cells += k.g_cells;
    c.class_samples[int(cls)] += k.g_samples;
  }

  const Sampler<T>& sampler_;
  const FrameSetup& setup_;
  Frame& frame_;
  std::vector<int>& k_first_;
};

}  // namespace isocast::cpu
