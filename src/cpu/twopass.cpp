// The two-pass algorithm of Belyaev, Smirnov, Shubnikov, Smirnova, "Adaptive Algorithm for
// Accelerating Direct Isosurface Rendering on GPU", J. Electronic Science and Technology 16(3),
// 2018, as algorithm.md §2 specifies it: the CPU's tiles and threads around the shared kernel's
// decisions (shaders/kernel_twopass.glsl).
//
// Pass 1 traces the rays of pixels (n*i, n*j) into T, keeping each ray's result and the
// lattice index of every crossing. Pass 2 copies those pixels and classifies the others from the
// texels that bracket them. Every start and step stays on the baseline's lattice, so a pixel
// whose crossings are the ones its neighbours saw gets exactly the baseline's result.
#include <chrono>

#include "core/parallel_tiles.h"
#include "cpu/growth.h"
#include "cpu/methods.h"

namespace isocast::cpu {
namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// Pass 2's parts of a cell of T (certified): cells of n >= 7 pixels a side split into 2 x 2
// parts, each with its own beam (kernel_beam.glsl beam_depth_over) from where the cell's ends:
// a pixel starts where its part's rays may first meet an active cell. A part's beam costs
// about what a few pixels' walks through the cells it skips cost, so smaller parts lose
// (measured on six models at n = 4..16: parts of 2 and 3 pixels cost up to 1.35x the two
// passes, of 4-8 pixels they save up to 21% and lose up to 1.6%; docs/design.md). A part's
// beam walks down to the voxel cells unless its box spans more than kPartVoxelBox of them a
// pixel (the cell's own beam stops at ISOCAST_BEAM_VOXEL_BOX): its start is the point of it.
// The GPUs keep one beam a cell: their pass 2 is a thread a pixel, with no cell's loop to share
// a part's beam in.
int part_side(int n) {
  const int half = (n + 1) / 2;
  return half >= 4 ? half : n;
}
constexpr float kPartVoxelBox = 8.0f;

// A texel of T as pixel (x, y): pass 2 copies the pixels whose rays T traced.
template <class Kernel>
void store_texel(Frame& frame, int x, int y, const AuxImage& aux, int i, int j, Kernel& k) {
  const AuxTexel& t = aux.at(i, j);
  frame.color.at(x, y) = to_rgba8(k.unpack_rgba8(t.color));
  if (!frame.premultiplied.empty())
    frame.premultiplied.at(x, y) = aux.premultiplied[std::size_t(j) * aux.width + i];
  frame.depth.at(x, y) = t.depth;
  frame.layer.at(x, y) = std::int8_t(int(t.header & ISOCAST_HEADER_LAYER_MASK) - 1);
  frame.pixel_class.at(x, y) = std::uint8_t(PixelClass::Traced);
}

}  // namespace

AuxImage make_aux_image(int width, int height, int n) {
  AuxImage aux;
  aux.width = aux_extent(width, n);
  aux.height = aux_extent(height, n);
  aux.texels.resize(std::size_t(aux.width) * aux.height);
  return aux;
}

namespace {

// Pass 1's beams come in blocks of kBeamBlock x kBeamBlock cells of T: a block walks its own beam,
// which holds all its cells' rays, and its quarters walk theirs from its depth, down to single
// cells; a block whose beam meets no active cell culls all its cells at once. A cell's beam
// walked from the top of the pyramid at the ray's entry spends most of its steps in the empty
// space in front of the surface, which its block's walk crosses once for 16 cells (measured on
// six models at n = 4..20: pass 1 0.36-0.9x the time; docs/design.md). A block's beam stops at
// the pyramid's finest level: its voxel cells cost more to test than its quarters' walks from
// the earlier start.
constexpr int kBeamBlock = 4;

// The beams of the cells of T that texels [i0, i1) x [j0, j1) start, all with pixels, none of
// whose rays samples an active cell before `from`.
template <class Kernel>
void block_beams(Kernel& k, AuxImage& aux, int n, int width, int height, int i0, int j0, int i1,
                 int j1, float from) {
  const int px1 = std::min(n * i1, width) - 1, py1 = std::min(n * j1, height) - 1;
  const bool cell = i1 - i0 == 1 && j1 - j0 == 1;
  const float voxel_box = cell ? ISOCAST_BEAM_VOXEL_BOX * float(n * n) : 0.0f;
  const float depth = k.beam_depth_over(n * i0, n * j0, px1, py1, from, voxel_box);
  if (cell || std::isinf(depth)) {
    for (int j = j0; j < j1; ++j)
      for (int i = i0; i < i1; ++i) aux.at(i, j).beam = depth;
    return;
  }
  const int im = i0 + (i1 - i0 + 1) / 2, jm = j0 + (j1 - j0 + 1) / 2;
  block_beams(k, aux, n, width, height, i0, j0, im, jm, depth);
  if (im < i1) block_beams(k, aux, n, width, height, im, j0, i1, jm, depth);
  if (jm < j1) block_beams(k, aux, n, width, height, i0, jm, im, j1, depth);
  if (im < i1 && jm < j1) block_beams(k, aux, n, width, height, im, jm, i1, j1, depth);
}

}  // namespace

template <class T>
void trace_aux_tile(const Sampler<T>& sampler, const FrameSetup& setup, int i0, int j0, int i1,
                    int j1, AuxImage& aux, Counters& c) {
  const int n = setup.params.config.z;
  const bool certify = setup.params.beam.z != 0;
  const int width = setup.params.image.x, height = setup.params.image.y;
  RayKernel<T> k(setup, sampler);
  for (int j = j0; j < j1; ++j)
    for (int i = i0; i < i1; ++i) {
      k.reset_result();
      k.make_ray(double(n) * i, double(n) * j);
      k.trace_all();
      aux.at(i, j) = k.make_texel();
      if (!aux.premultiplied.empty())
        aux.premultiplied[std::size_t(j) * aux.width + i] = {k.g_acc.r, k.g_acc.g, k.g_acc.b,
                                                             k.g_acc.a};
      c.samples_pass1 += k.g_samples;
      c.reads_pass1 += k.g_reads;
      c.tests_pass1 += k.g_tests;
      c.shading += k.g_shading;
      c.cells += k.g_cells;
      c.cells_pass1 += k.g_cells;
    }
  // The beams of the cells these texels start, where they have pixels.
  const int ci1 = std::min(i1, (width + n - 1) / n), cj1 = std::min(j1, (height + n - 1) / n);
  if (!certify || i0 >= ci1 || j0 >= cj1) return;
  k.reset_result();
  for (int j = j0; j < cj1; j += kBeamBlock)
    for (int i = i0; i < ci1; i += kBeamBlock)
      block_beams(k, aux, n, width, height, i, j, std::min(i + kBeamBlock, ci1),
                  std::min(j + kBeamBlock, cj1), setup.params.beam.x);
  c.beam_steps += k.g_cells;
  c.beam_cells += k.g_box;
  c.cells += k.g_cells;
  c.cells_pass1 += k.g_cells;
}

template <class T>
void shade_cell_tile(const Sampler<T>& sampler, const FrameSetup& setup, const AuxImage& aux,
                     int i0, int j0, int i1, int j1, Frame& frame, Counters& c, int* k_first) {
  const int width = frame.color.width, height = frame.color.height;
  const int n = setup.params.config.z;
  const bool certify = setup.params.beam.z != 0;
  RayKernel<T> k(setup, sampler, aux.texels.data());
  for (int j = j0; j < j1; ++j)
    for (int i = i0; i < i1; ++i) {
      const int x_end = std::min(n * i + n, width), y_end = std::min(n * j + n, height);
      // Culled: by the certificate (an empty beam), or, uncertified, by T alone. A certified
      // empty cell, the common case, needs no classification of its texels.
      const bool empty_beam = certify && std::isinf(aux.at(i, j).beam);
      if (!empty_beam) k.classify_cell(i, j);
      const bool culled =
          certify ? empty_beam : k.c_class == ISOCAST_CLASS_CULLED && k.c_sides == 0;
      if (culled) {
        if (certify) c.certified += (x_end - n * i) * (y_end - n * j) - 1;
        // The texel's own pixel missed too: it only changes class.
        frame.pixel_class.at(n * i, n * j) = std::uint8_t(PixelClass::Traced);
        if (k_first) k_first[std::size_t(n) * j * width + n * i] = 0;
        c.class_pixels[int(PixelClass::Traced)]++;
        c.class_pixels[int(PixelClass::Culled)] += (x_end - n * i) * (y_end - n * j) - 1;
        continue;
      }
      // The cell's four parts, each with its own beam from the cell's depth on: their pixels
      // start where their part's rays may first meet an active cell, not the whole cell's.
      const int part = part_side(n);
      float part_depth[4];
      if (certify && part < n) {
        k.reset_result();
        const float from = aux.at(i, j).beam;
        for (int q = 0; q < 4; ++q) {
          const int px = n * i + (q & 1) * part, py = n * j + (q >> 1) * part;
          part_depth[q] = px < x_end && py < y_end
                              ? k.beam_depth_over(px, py, std::min(px + part, x_end) - 1,
                                                  std::min(py + part, y_end) - 1, from,
                                                  kPartVoxelBox * float(part * part))
                              : INFINITY;
        }
        c.cells += k.g_cells;
      }
      for (int y = n * j; y < y_end; ++y)
        for (int x = n * i; x < x_end; ++x) {
          if (x == n * i && y == n * j) {  // this pixel's ray is a texel of T: reuse it
            if (k_first) k_first[std::size_t(y) * width + x] = 0;
            store_texel(frame, x, y, aux, i, j, k);
            c.class_pixels[int(PixelClass::Traced)]++;
            continue;
          }
          k.reset_result();
          int cls = 0;
          if (certify) {
            k.make_ray(x, y);
            const float start = part < n ? part_depth[(y - n * j >= part ? 2 : 0) +
                                                      (x - n * i >= part)]
                                         : aux.at(i, j).beam;
            cls = k.search_certified_from(i, j, x, y, start);
            c.certified += k.g_certified;
            c.corrected += k.g_corrected;
            if (!k.g_certified) c.fallback[cls]++;
          } else {
            cls = k.pixel_class(x, y, i, j);
            if (cls != ISOCAST_CLASS_CULLED) {
              k.make_ray(x, y);
              k.search_pixel(cls);
            }
          }
          c.class_pixels[cls]++;
          if (cls == ISOCAST_CLASS_CULLED) continue;  // the frame says so already
          if (k_first) k_first[std::size_t(y) * width + x] = k.g_k_first;
          store_result(frame, x, y, k, PixelClass(cls));
          // A hit no texel of its cell saw: the grid is coarser than this surface.
          c.rescued += k.c_class == ISOCAST_CLASS_CULLED && k.g_layer >= 0;
          c.samples_pass2 += k.g_samples;
          c.reads_pass2 += k.g_reads;
          c.tests_pass2 += k.g_tests;
          c.shading += k.g_shading;
          c.cells += k.g_cells;
          c.class_samples[cls] += k.g_samples + k.g_reads;  // one is 0 (ClassStats)
        }
    }
}

// Every scalar type's tile calls, for callers outside this file (the micro-benchmarks).
#define ISOCAST_TWOPASS_TILES(T)                                                                 \
  template void trace_aux_tile(const Sampler<T>&, const FrameSetup&, int, int, int, int,         \
                               AuxImage&, Counters&);                                            \
  template void shade_cell_tile(const Sampler<T>&, const FrameSetup&, const AuxImage&, int, int, \
                                int, int, Frame&, Counters&, int*);
ISOCAST_TWOPASS_TILES(std::uint8_t)
ISOCAST_TWOPASS_TILES(std::int8_t)
ISOCAST_TWOPASS_TILES(std::uint16_t)
ISOCAST_TWOPASS_TILES(std::int16_t)
ISOCAST_TWOPASS_TILES(std::uint32_t)
ISOCAST_TWOPASS_TILES(std::int32_t)
ISOCAST_TWOPASS_TILES(float)
ISOCAST_TWOPASS_TILES(double)
#undef ISOCAST_TWOPASS_TILES

namespace {

// The named steps of a two-pass frame, the same on the GL backend (src/gl/gl_renderer.cpp).
template <class T>
class TwoPassFrame {
 public:
  TwoPassFrame(const Volume& volume, const FrameSetup& setup, int threads, Frame& frame,
               std::vector<Counters>& counters)
      : sampler_(volume), setup_(setup), threads_(threads), frame_(frame), counters_(counters) {}

  // Pass 1: the rays of pixels (n*i, n*j), traced as the baseline traces them.
  void run_pass1(AuxImage& aux) {
    // T is small at large n (26x26 texels at 512x512, n = 20), and its rays' cost uneven.
    parallel_tiles(aux.width, aux.height, balanced_tile(aux.width, aux.height, threads_, 16),
                   threads_,
                   [&](int i0, int j0, int i1, int j1, int thread) {
                     trace_aux_tile(sampler_, setup_, i0, j0, i1, j1, aux, counters_[thread]);
                   });
  }

  // Pass 2: every full-resolution pixel from the texels around it. Pixels of one cell share
  // their bracketing texels, so each cell is classified once. `k_first` (growth) receives where
  // each pixel's search began.
  void run_pass2(const AuxImage& aux, std::vector<int>* k_first) {
    const int width = frame_.color.width, height = frame_.color.height;
    const int n = setup_.params.config.z;
    // Culled is the common case: the frame starts out culled, so those pixels cost no write.
    RayKernel<T> empty(setup_, sampler_);
    empty.reset_result();
    std::fill(frame_.color.pixels.begin(), frame_.color.pixels.end(),
              to_rgba8(empty.finalize_rgba8()));
    std::fill(frame_.pixel_class.pixels.begin(), frame_.pixel_class.pixels.end(),
              std::uint8_t(PixelClass::Culled));
    const int cells_x = (width + n - 1) / n, cells_y = (height + n - 1) / n;
    parallel_tiles(cells_x, cells_y, std::max(1, 32 / n), threads_,
                   [&](int i0, int j0, int i1, int j1, int thread) {
                     shade_cell_tile(sampler_, setup_, aux, i0, j0, i1, j1, frame_,
                                     counters_[thread], k_first ? k_first->data() : nullptr);
                   });
  }

  void run_growth(std::vector<int>& k_first, GrowthTotals& growth) {
    Growth<T>(sampler_, setup_, frame_, k_first).run(threads_, counters_, growth);
  }

 private:
  const Sampler<T> sampler_;
  const FrameSetup& setup_;
  const int threads_;
  Frame& frame_;
  std::vector<Counters>& counters_;
};

// T's depth and layer images, for the frame and the adaptive n's analysis.
void read_back_aux(const AuxImage& aux, Frame& frame) {
  frame.aux_depth = Image<float>(aux.width, aux.height);
  frame.aux_layer = Image<std::int8_t>(aux.width, aux.height);
  for (std::size_t t = 0; t < aux.texels.size(); ++t) {
    frame.aux_depth.pixels[t] = aux.texels[t].depth;
    frame.aux_layer.pixels[t] =
        std::int8_t(int(aux.texels[t].header & ISOCAST_HEADER_LAYER_MASK) - 1);
  }
}

}  // namespace

void render_twopass(const Volume& volume, const FrameSetup& setup, const RenderSettings& settings,
                    int threads, Frame& frame, std::vector<Counters>& counters, PassTimes& times,
                    GrowthTotals& growth, AuxImage* aux_out) {
  const int width = frame.color.width, height = frame.color.height;
  AuxImage aux = make_aux_image(width, height, settings.n);
  if (settings.part) aux.premultiplied.resize(aux.texels.size());
  visit_scalar(volume, [&](const auto* data) {
    using T = std::remove_cv_t<std::remove_pointer_t<decltype(data)>>;
    TwoPassFrame<T> steps(volume, setup, threads, frame, counters);
    auto t0 = std::chrono::steady_clock::now();
    steps.run_pass1(aux);
    times.pass1_ms = ms_since(t0);

    t0 = std::chrono::steady_clock::now();
    const bool grow = runs_growth(settings);
    std::vector<int> k_first(grow ? std::size_t(width) * height : 0, ISOCAST_NOT_SEARCHED);
    steps.run_pass2(aux, grow ? &k_first : nullptr);
    times.pass2_ms = ms_since(t0);

    if (grow) {
      t0 = std::chrono::steady_clock::now();
      steps.run_growth(k_first, growth);
      times.growth_ms = ms_since(t0);
    }
  });
  read_back_aux(aux, frame);
  // Pass-1 rays are the Traced class's samples.
  for (auto& c : counters)
    c.class_samples[int(PixelClass::Traced)] += c.samples_pass1 + c.reads_pass1;
  if (aux_out) *aux_out = std::move(aux);
}

}  // namespace isocast::cpu
