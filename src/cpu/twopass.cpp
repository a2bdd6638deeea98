// The two-pass algorithm of Belyaev, Smirnov, Shubnikov, Smirnova, "Adaptive Algorithm for
// Accelerating Direct Isosurface Rendering on GPU", J. Electronic Science and Technology 16(3),
// 2018, as algorithm.md §2 specifies it.
//
// Pass 1 traces the rays of pixels (n*i, n*j) into T, keeping each ray's whole result and the
// lattice index of every crossing. Pass 2 copies those pixels and classifies the others from the
// 2x2 texels that bracket them. Every start and step stays on the baseline's lattice, so a pixel
// whose crossings are the ones its neighbours saw gets exactly the baseline's result.
#include <chrono>

#include "cpu/growth.h"
#include "cpu/methods.h"
#include "cpu/parallel_tiles.h"
#include "isocast/error.h"

namespace isocast::cpu {
namespace {

// Start this many samples before the nearest predicted crossing (the "small margin").
constexpr int kMarginSamples = 1;

// Texels cover pixels 0..n*(width-1); one more column/row where the image does not end on one.
int aux_extent(int pixels, int n) {
  return (pixels - 1) / n + 1 + ((pixels - 1) % n != 0);
}

// The distance along its own ray of the sample past texel t's crossing c.
float crossing_t(const RayResult& t, const Crossing& c, float h) {
  return t.t_in + float(c.k) * h;
}

// The index on `ray`'s lattice of the first sample past where texel `t` saw crossing c: the
// texel's k, moved by the difference of the two rays' box entries. The same float operations
// as the GL kernel's predicted_k().
int predicted_k(const RayLattice& ray, const RayResult& t, const Crossing& c) {
  return int(std::ceil((crossing_t(t, c, ray.h) - ray.t_in) / ray.h));
}

bool same_sequence(const RayResult& a, const RayResult& b) {
  if (a.crossing_count != b.crossing_count || a.overflow || b.overflow || a.done() != b.done())
    return false;
  for (int i = 0; i < a.crossing_count; ++i)
    if (a.crossings[i].surface != b.crossings[i].surface ||
        a.crossings[i].rising != b.crossings[i].rising)
      return false;
  return true;
}

// How the pixels of cell (i, j), between texels i..i+1 and j..j+1, are handled.
struct CellPlan {
  PixelClass cls = PixelClass::Culled;
  const RayResult* q[4];               // the bracketing texels
  const RayResult* nearest = nullptr;  // the texel with the nearest first crossing
  // Culled cells: sides (1 top, 2 bottom, 4 left, 8 right) whose outer ring of texels hit.
  int poke_sides = 0;
};

// Decides how the pixels of cell (i, j), between texels i..i+1 and j..j+1, are handled.
CellPlan plan_cell(const AuxImage& aux, int i, int j, int cull_footprint, float h) {
  CellPlan p;
  const int i1 = std::min(i + 1, aux.width - 1), j1 = std::min(j + 1, aux.height - 1);
  p.q[0] = &aux.at(i, j), p.q[1] = &aux.at(i1, j), p.q[2] = &aux.at(i, j1),
  p.q[3] = &aux.at(i1, j1);
  auto consider = [&](const RayResult& t) {
    if (!t.hit()) return false;
    if (!p.nearest ||
        crossing_t(t, t.crossings[0], h) < crossing_t(*p.nearest, p.nearest->crossings[0], h))
      p.nearest = &t;
    return true;
  };
  int hits = 0;
  for (const RayResult* t : p.q) hits += consider(*t);
  if (hits == 4) {
    const bool same = same_sequence(*p.q[0], *p.q[1]) && same_sequence(*p.q[0], *p.q[2]) &&
                      same_sequence(*p.q[0], *p.q[3]);
    p.cls = same ? PixelClass::Inner : PixelClass::LayerChange;
  } else if (hits > 0) {
    p.cls = PixelClass::Outline;
  }
  if (p.cls == PixelClass::Inner || cull_footprint != 4) return p;
  // The ring of texels around the cell. A grazing ray can meet a surface in front of every
  // texel of its own cell, so outline pixels start at the ring's nearest crossing too. And a
  // convex surface whose body lies beyond one side can poke between that side's two missing
  // texels into a culled cell; poke_sides says which sides to watch.
  const int jlo = std::max(j - 1, 0), jhi = std::min(j + 2, aux.height - 1);
  const int ilo = std::max(i - 1, 0), ihi = std::min(i + 2, aux.width - 1);
  for (int jj = jlo; jj <= jhi; ++jj)
    for (int ii = ilo; ii <= ihi; ++ii) {
      if (!consider(aux.at(ii, jj))) continue;
      p.poke_sides |= (jj == j - 1 ? 1 : 0) | (jj == j + 2 ? 2 : 0) | (ii == i - 1 ? 4 : 0) |
                      (ii == i + 2 ? 8 : 0);
    }
  return p;
}

// A poke of a surface of screen radius r reaches n^2 / (8 r) pixels past the side it crosses;
// for every surface at least n pixels across (r >= n / 2) that is at most n / 4.
bool in_poke_band(const CellPlan& p, int x, int y, int x0, int y0, int n) {
  const int band = (n + 3) / 4;
  return ((p.poke_sides & 1) && y - y0 <= band) || ((p.poke_sides & 2) && y0 + n - y <= band) ||
         ((p.poke_sides & 4) && x - x0 <= band) || ((p.poke_sides & 8) && x0 + n - x <= band);
}

template <class T>
class SecondPass {
 public:
  SecondPass(const FrameSetup& f, const RayKernel<T>& k) : f_(f), kernel_(k) {}

  // All four texels saw the same crossings: find each one near its predicted lattice index.
  // k_first: the first sample searched from.
  void inner(const RayLattice& ray, const RayResult* const q[4], RayResult& res, int& k_first,
             Counters& c) const {
    const RayResult& first = *q[0];
    int k_floor = 0;
    for (int j = 0; j < first.crossing_count; ++j) {
      int k_pred = predicted_k(ray, *q[0], q[0]->crossings[j]);
      for (int t = 1; t < 4; ++t)
        k_pred = std::min(k_pred, predicted_k(ray, *q[t], q[t]->crossings[j]));
      const int s = first.crossings[j].surface;
      const int start = std::clamp(k_pred - 1 - kMarginSamples, k_floor, ray.count - 1);
      float fk = 0;
      const int kb =
          kernel_.back_off(ray, start, k_floor, s, first.crossings[j].rising, fk, c.samples_pass2);
      if (j == 0) k_first = std::max(kb, 0);
      if (kb < 0) return march_rest(ray, k_floor, res, c);  // not where T said: march on
      k_floor = kernel_.march(ray, kb, fk, s, res, c.samples_pass2, c.shading);
      if (res.done() || k_floor >= ray.count) return;
    }
    // The texels' rays went on to an opaque end that this ray has not reached: march on.
    // Texels that left the volume after their last crossing predict nothing more here.
    if (first.done()) march_rest(ray, k_floor, res, c);
  }

  // Outline (some texels missed) and layer change (texels disagree): start before the nearest
  // predicted crossing and march to the exit as the baseline does.
  void march_from(const RayLattice& ray, const RayResult& nearest, RayResult& res, int& k_first,
                  Counters& c) const {
    const Crossing& first = nearest.crossings[0];
    const int start =
        std::clamp(predicted_k(ray, nearest, first) - 1 - kMarginSamples, 0, ray.count - 1);
    float fk = 0;
    const int kb =
        kernel_.back_off(ray, start, 0, first.surface, first.rising, fk, c.samples_pass2);
    k_first = std::max(kb, 0);
    if (kb < 0) return march_rest(ray, 0, res, c);
    kernel_.march(ray, kb, fk, -1, res, c.samples_pass2, c.shading);
  }

 private:
  void march_rest(const RayLattice& ray, int k, RayResult& res, Counters& c) const {
    if (k >= ray.count || res.done()) return;
    kernel_.march(ray, k, kernel_.sample(ray, k, c.samples_pass2), -1, res, c.samples_pass2,
                  c.shading);
  }

  const FrameSetup& f_;
  const RayKernel<T>& kernel_;
};

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

AuxImage make_aux_image(int width, int height, int n) {
  AuxImage aux;
  aux.width = aux_extent(width, n);
  aux.height = aux_extent(height, n);
  aux.texels.resize(std::size_t(aux.width) * aux.height);
  return aux;
}

// The tile loops are flattened: GCC otherwise leaves the sampler out of line in them (12% more
// instructions in pass 1 on the CT head than when the loops sat inside render_twopass); flat,
// both passes run 7-9% fewer.
template <class T>
[[gnu::flatten]] void trace_aux_tile(const RayKernel<T>& kernel, const FrameSetup& setup, int n,
                                     int i0, int j0, int i1, int j1, AuxImage& aux, Counters& c) {
  for (int j = j0; j < j1; ++j)
    for (int i = i0; i < i1; ++i) {
      const RayLattice ray = make_ray(setup, double(n) * i, double(n) * j);
      RayResult& res = aux.at(i, j);
      res.t_in = ray.t_in;
      if (ray.count > 0)
        kernel.march(ray, 0, kernel.sample(ray, 0, c.samples_pass1), -1, res, c.samples_pass1,
                     c.shading);
    }
}

template <class T>
[[gnu::flatten]] void shade_cell_tile(const RayKernel<T>& kernel, const FrameSetup& setup,
                                      const AuxImage& aux, int n, int cull_footprint, int i0,
                                      int j0, int i1, int j1, Frame& frame, Counters& c,
                                      int* k_first) {
  const int width = frame.color.width, height = frame.color.height;
  const SecondPass<T> second(setup, kernel);
  for (int j = j0; j < j1; ++j)
    for (int i = i0; i < i1; ++i) {
      const CellPlan plan = plan_cell(aux, i, j, cull_footprint, setup.h);
      const int x_end = std::min(n * i + n, width), y_end = std::min(n * j + n, height);
      if (plan.cls == PixelClass::Culled && !plan.poke_sides) {
        // The texel's own pixel missed too: it only changes class.
        frame.pixel_class.at(n * i, n * j) = std::uint8_t(PixelClass::Traced);
        if (k_first) k_first[std::size_t(n) * j * width + n * i] = 0;
        c.class_pixels[int(PixelClass::Traced)]++;
        c.class_pixels[int(PixelClass::Culled)] += (x_end - n * i) * (y_end - n * j) - 1;
        continue;
      }
      for (int y = n * j; y < y_end; ++y)
        for (int x = n * i; x < x_end; ++x) {
          if (x == n * i && y == n * j) {  // this pixel's ray is a texel of T: reuse it
            if (k_first) k_first[std::size_t(y) * width + x] = 0;
            store_pixel(frame, x, y, aux.at(i, j), setup.background, PixelClass::Traced);
            c.class_pixels[int(PixelClass::Traced)]++;
            continue;
          }
          const PixelClass cls = plan.cls == PixelClass::Culled && plan.poke_sides &&
                                         in_poke_band(plan, x, y, n * i, n * j, n)
                                     ? PixelClass::Outline
                                     : plan.cls;
          c.class_pixels[int(cls)]++;
          if (cls == PixelClass::Culled) continue;  // the frame says so already
          RayResult res;
          const std::uint64_t before = c.samples_pass2;
          const RayLattice ray = make_ray(setup, x, y);
          int searched = 0;
          if (ray.count > 0) {
            if (cls == PixelClass::Inner)
              second.inner(ray, plan.q, res, searched, c);
            else
              second.march_from(ray, *plan.nearest, res, searched, c);
          }
          if (k_first) k_first[std::size_t(y) * width + x] = searched;
          store_pixel(frame, x, y, res, setup.background, cls);
          // A hit no texel of its cell saw: the grid is coarser than this surface.
          c.rescued += plan.cls == PixelClass::Culled && res.hit();
          c.class_samples[int(cls)] += c.samples_pass2 - before;
        }
    }
}

// Every scalar type's tile calls, for callers outside this file (the micro-benchmarks).
#define ISOCAST_TWOPASS_TILES(T)                                                                   \
  template void trace_aux_tile(const RayKernel<T>&, const FrameSetup&, int, int, int, int, int,    \
                               AuxImage&, Counters&);                                              \
  template void shade_cell_tile(const RayKernel<T>&, const FrameSetup&, const AuxImage&, int, int, \
                                int, int, int, int, Frame&, Counters&, int*);
ISOCAST_TWOPASS_TILES(std::uint8_t)
ISOCAST_TWOPASS_TILES(std::int8_t)
ISOCAST_TWOPASS_TILES(std::uint16_t)
ISOCAST_TWOPASS_TILES(std::int16_t)
ISOCAST_TWOPASS_TILES(std::uint32_t)
ISOCAST_TWOPASS_TILES(std::int32_t)
ISOCAST_TWOPASS_TILES(float)
ISOCAST_TWOPASS_TILES(double)
#undef ISOCAST_TWOPASS_TILES

void render_twopass(const Volume& volume, const FrameSetup& setup, int n, int cull_footprint,
                    bool grow, int threads, Frame& frame, std::vector<Counters>& counters,
                    PassTimes& times, GrowthTotals& growth, AuxImage* aux_out) {
  if (n < 1 || n > 64)
    throw InputError("two-pass n must be within 1..64, got " + std::to_string(n));
  if (cull_footprint != 2 && cull_footprint != 4)
    throw InputError("the culling footprint must be 2 or 4 texels, got " +
                     std::to_string(cull_footprint));
  const int width = frame.color.width, height = frame.color.height;
  AuxImage aux = make_aux_image(width, height, n);

  visit_scalar(volume, [&](const auto* data) {
    using T = std::remove_cv_t<std::remove_pointer_t<decltype(data)>>;
    const Sampler<T> sampler(volume);
    const RayKernel<T> kernel(setup, sampler);

    // Pass 1: the rays of pixels (n*i, n*j), traced as the baseline traces them.
    auto t0 = std::chrono::steady_clock::now();
    parallel_tiles(aux.width, aux.height, 16, threads,
                   [&](int i0, int j0, int i1, int j1, int thread) {
                     trace_aux_tile(kernel, setup, n, i0, j0, i1, j1, aux, counters[thread]);
                   });
    times.pass1_ms = ms_since(t0);

    // Pass 2: every full-resolution pixel from the texels around it. Pixels of one cell share
    // their bracketing texels, so each cell is classified once.
    t0 = std::chrono::steady_clock::now();
    // Culled is the common case: the frame starts out culled, so those pixels cost no write.
    std::fill(frame.color.pixels.begin(), frame.color.pixels.end(),
              finalize(RayResult{}, setup.background));
    std::fill(frame.pixel_class.pixels.begin(), frame.pixel_class.pixels.end(),
              std::uint8_t(PixelClass::Culled));
    const int cells_x = (width + n - 1) / n, cells_y = (height + n - 1) / n;
    std::vector<int> k_first(grow ? std::size_t(width) * height : 0, kNotSearched);
    parallel_tiles(cells_x, cells_y, std::max(1, 32 / n), threads,
                   [&](int i0, int j0, int i1, int j1, int thread) {
                     shade_cell_tile(kernel, setup, aux, n, cull_footprint, i0, j0, i1, j1, frame,
                                     counters[thread], grow ? k_first.data() : nullptr);
                   });
    times.pass2_ms = ms_since(t0);

    if (grow) {
      t0 = std::chrono::steady_clock::now();
      Growth<T>(kernel, setup, frame, k_first).run(threads, counters, growth);
      times.growth_ms = ms_since(t0);
    }
  });
  frame.aux_depth = Image<float>(aux.width, aux.height);
  frame.aux_layer = Image<std::int8_t>(aux.width, aux.height);
  for (std::size_t t = 0; t < aux.texels.size(); ++t) {
    frame.aux_depth.pixels[t] = aux.texels[t].depth;
    frame.aux_layer.pixels[t] = aux.texels[t].layer;
  }
  // Pass-1 rays are the Traced class's samples.
  for (auto& c : counters) c.class_samples[int(PixelClass::Traced)] += c.samples_pass1;
  if (aux_out) *aux_out = std::move(aux);
}

}  // namespace isocast::cpu
