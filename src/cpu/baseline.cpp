// The baseline (algorithm.md §1, the paper's reference [5]): every pixel marches its ray from
// the box entry on the lattice t_in + k*h. What every speed-up is measured against.
#include <chrono>

#include "cpu/methods.h"
#include "cpu/parallel_tiles.h"

namespace isocast::cpu {

void render_baseline(const Volume& volume, const FrameSetup& setup, int threads, Frame& frame,
                     std::vector<Counters>& counters, PassTimes& times) {
  const auto start = std::chrono::steady_clock::now();
  visit_scalar(volume, [&](const auto* data) {
    using T = std::remove_cv_t<std::remove_pointer_t<decltype(data)>>;
    const Sampler<T> sampler(volume);
    const RayKernel<T> kernel(setup, sampler);
    parallel_tiles(frame.color.width, frame.color.height, 16, threads,
                   [&](int x0, int y0, int x1, int y1, int thread) {
                     Counters& c = counters[thread];
                     for (int y = y0; y < y1; ++y)
                       for (int x = x0; x < x1; ++x) {
                         const RayLattice ray = make_ray(setup, x, y);
                         RayResult res;
                         const std::uint64_t before = c.samples_pass2;
                         if (ray.count > 0)
                           kernel.march(ray, 0, kernel.sample(ray, 0, c.samples_pass2), -1, res,
                                        c.samples_pass2, c.shading);
                         store_pixel(frame, x, y, res, setup.background, PixelClass::Traced);
                         c.class_pixels[int(PixelClass::Traced)]++;
                         c.class_samples[int(PixelClass::Traced)] += c.samples_pass2 - before;
                       }
                   });
  });
  times.pass2_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace isocast::cpu
