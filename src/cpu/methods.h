// The CPU backend's render methods, each in its own file, writing into a prepared Frame.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "cpu/ray_kernel.h"
#include "isocast/render.h"

namespace isocast::cpu {

// Per-thread counters, summed after the frame, so the hot loop never shares a cache line.
struct alignas(64) Counters {
  std::uint64_t samples_pass1 = 0, samples_pass2 = 0, shading = 0;
  std::array<std::uint64_t, kPixelClassCount> class_pixels{}, class_samples{};
  std::uint64_t rescued = 0;
};

inline void store_pixel(Frame& frame, int x, int y, const RayResult& r, const Rgba& bg,
                        PixelClass c) {
  frame.color.at(x, y) = finalize(r, bg);
  frame.depth.at(x, y) = r.depth;
  frame.layer.at(x, y) = r.layer;
  frame.pixel_class.at(x, y) = std::uint8_t(c);
}

struct PassTimes {
  double pass1_ms = 0, pass2_ms = 0;
};

void render_baseline(const Volume& volume, const FrameSetup& setup, int threads, Frame& frame,
                     std::vector<Counters>& counters, PassTimes& times);

// Belyaev et al. 2018, two passes with reduction factor n (algorithm.md §2).
void render_twopass(const Volume& volume, const FrameSetup& setup, int n, int cull_footprint,
                    int threads, Frame& frame, std::vector<Counters>& counters, PassTimes& times);

}  // namespace isocast::cpu
