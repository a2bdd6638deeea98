// The baseline (algorithm.md §1, the paper's reference [5]): every pixel traces its ray from
// the box entry: the exact walk of its voxel cells, or the march on the lattice t_in + k*h. What
// every speed-up is measured against.
#include <chrono>

#include "core/parallel_tiles.h"
#include "cpu/methods.h"

namespace isocast::cpu {
namespace {

template <class T>
void trace_pixel_tile(const Sampler<T>& sampler, const FrameSetup& setup, int x0, int y0, int x1,
                      int y1, Frame& frame, Counters& c) {
  RayKernel<T> k(setup, sampler);
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      k.reset_result();
      k.make_ray(x, y);
      k.trace_all();
      store_result(frame, x, y, k, PixelClass::Traced);
      c.samples_pass1 += k.g_samples;
      c.reads_pass1 += k.g_reads;
      c.tests_pass1 += k.g_tests;
      c.shading += k.g_shading;
      c.cells += k.g_cells;
      c.cells_pass1 += k.g_cells;
      c.class_pixels[int(PixelClass::Traced)]++;
      c.class_samples[int(PixelClass::Traced)] += k.g_samples + k.g_reads;
    }
}

}  // namespace

void render_baseline(const Volume& volume, const FrameSetup& setup, int threads, Frame& frame,
                     std::vector<Counters>& counters, PassTimes& times) {
  const auto start = std::chrono::steady_clock::now();
  visit_scalar(volume, [&](const auto* data) {
    using T = std::remove_cv_t<std::remove_pointer_t<decltype(data)>>;
    const Sampler<T> sampler(volume);
    parallel_tiles(frame.color.width, frame.color.height, 16, threads,
                   [&](int x0, int y0, int x1, int y1, int thread) {
                     trace_pixel_tile(sampler, setup, x0, y0, x1, y1, frame, counters[thread]);
                   });
  });
  times.pass1_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace isocast::cpu
