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
  std::uint64_t samples_pass1 = 0, samples_pass2 = 0, shading = 0, cells = 0,
                cells_pass1 = 0;
  std::uint64_t reads_pass1 = 0, reads_pass2 = 0, tests_pass1 = 0, tests_pass2 = 0;
  std::uint64_t beam_steps = 0, beam_cells = 0;  // pass 1's certified beams (FrameStats)
  std::array<std::uint64_t, kPixelClassCount> class_pixels{}, class_samples{};
  std::uint64_t rescued = 0;
  // Certified two-pass: pixels started past their entry (or culled) by the certificate, those
  // whose T prediction it refused, and those marched from their entry, by class.
  std::uint64_t certified = 0, corrected = 0;
  std::array<std::uint64_t, kPixelClassCount> fallback{};
};

inline Rgba8 to_rgba8(shader::uvec4 c) {
  return {std::uint8_t(c.r), std::uint8_t(c.g), std::uint8_t(c.b), std::uint8_t(c.a)};
}

// The kernel's current ray result as pixel (x, y).
template <class Kernel>
void store_result(Frame& frame, int x, int y, Kernel& k, PixelClass c) {
  frame.color.at(x, y) = to_rgba8(k.finalize_rgba8());
  if (!frame.premultiplied.empty())
    frame.premultiplied.at(x, y) = {k.g_acc.r, k.g_acc.g, k.g_acc.b, k.g_acc.a};
  frame.depth.at(x, y) = k.g_depth;
  frame.layer.at(x, y) = std::int8_t(k.g_layer);
  frame.pixel_class.at(x, y) = std::uint8_t(c);
}

struct PassTimes {
  double pass1_ms = 0, pass2_ms = 0, growth_ms = 0;
};

// What growth (cpu/growth.h) did: pixels it marched, those that then hit, rounds it ran.
struct GrowthTotals {
  std::uint64_t traced = 0, hits = 0;
  int rounds = 0;
};

// The baseline (algorithm.md §1): every pixel's ray marched whole, as pass 1 marches T's.
void render_baseline(const Volume& volume, const FrameSetup& setup, int threads, Frame& frame,
                     std::vector<Counters>& counters, PassTimes& times);

// T, pass 1's auxiliary image: texel (i, j) is the packed result of pixel (n*i, n*j)'s ray.
struct AuxImage {
  int width = 0, height = 0;
  std::vector<AuxTexel> texels;
  std::vector<Rgba> premultiplied;  // with a ray part: each texel's (Frame::premultiplied)
  AuxTexel& at(int i, int j) { return texels[std::size_t(j) * width + i]; }
  const AuxTexel& at(int i, int j) const { return texels[std::size_t(j) * width + i]; }
};

// Belyaev et al. 2018, two passes with reduction factor n (algorithm.md §2), then, if
// settings.growth, our growth pass (cpu/growth.h). `aux_out`, when given, receives T (the
// micro-benchmarks re-run single tiles of a frame from it).
void render_twopass(const Volume& volume, const FrameSetup& setup, const RenderSettings& settings,
                    int threads, Frame& frame, std::vector<Counters>& counters, PassTimes& times,
                    GrowthTotals& growth, AuxImage* aux_out = nullptr);

// The two passes tile by tile, as render_twopass runs them (and the micro-benchmarks time
// them). T for an image of width x height pixels, every texel empty:
AuxImage make_aux_image(int width, int height, int n);
// Pass 1: traces the texels [i0, i1) x [j0, j1) of T. Instantiated for every scalar type.
template <class T>
void trace_aux_tile(const Sampler<T>& sampler, const FrameSetup& setup, int i0, int j0, int i1,
                    int j1, AuxImage& aux, Counters& c);
// Pass 2: the pixels of cells [i0, i1) x [j0, j1), cell (i, j) being pixels n*i .. n*i + n - 1
// by n*j .. n*j + n - 1 (clipped to the frame). Culled pixels are not written: the frame must
// start out with the background colour and the Culled class. `k_first`, if not null, receives
// per pixel the first lattice sample its search began at; culled pixels are not written (they
// must start out as ISOCAST_NOT_SEARCHED).
template <class T>
void shade_cell_tile(const Sampler<T>& sampler, const FrameSetup& setup, const AuxImage& aux,
                     int i0, int j0, int i1, int j1, Frame& frame, Counters& c,
                     int* k_first = nullptr);

}  // namespace isocast::cpu
