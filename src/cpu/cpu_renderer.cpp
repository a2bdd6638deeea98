// The CPU backend: the reference every other backend is diffed against.
#include <chrono>

#include "core/minmax_pyramid.h"
#include "cpu/methods.h"
#include "core/parallel_tiles.h"
#include "isocast/adaptive.h"

namespace isocast {
namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

class CpuRenderer final : public Renderer {
 public:
  explicit CpuRenderer(const CpuOptions& options) : options_(options) {}

  Backend backend() const override { return Backend::Cpu; }
  void set_options(const RendererOptions& options) override { options_ = options.cpu; }
  void prefetch(const Volume&) override {}  // the CPU reads the volume where it is

  Frame render(const Volume& volume, const Camera& camera,
               const RenderSettings& settings) override {
    const auto start = std::chrono::steady_clock::now();
    cpu::FrameSetup setup = cpu::make_frame_setup(volume, camera, settings);
    const int threads = resolve_threads(options_.threads);
    // The pyramid lives with the volume: a frame pays for it only when it builds it.
    std::shared_ptr<const MinMaxPyramid> pyramid;
    bool built = false;
    if (needs_pyramid(settings)) {
      pyramid = cached_minmax_pyramid(volume, settings.skip_cells, threads, &built);
      set_skip_params(setup.params, *pyramid, settings);
      setup.pyramid = pyramid->words.data();
    }

    Frame frame;
    frame.color = Image<Rgba8>(camera.width, camera.height);
    frame.depth = Image<float>(camera.width, camera.height, kMissDepth);
    frame.layer = Image<std::int8_t>(camera.width, camera.height, kMissLayer);
    frame.pixel_class = Image<std::uint8_t>(camera.width, camera.height);
    if (settings.part) frame.premultiplied = Image<Rgba>(camera.width, camera.height, {0, 0, 0, 0});

    std::vector<cpu::Counters> counters(threads);
    cpu::PassTimes times;
    cpu::GrowthTotals growth;
    const bool twopass = settings.method == Method::TwoPass;
    if (twopass)
      cpu::render_twopass(volume, setup, settings, threads, frame, counters, times, growth);
    else
      cpu::render_baseline(volume, setup, threads, frame, counters, times);

    FrameStats& s = frame.stats;
    s.backend = Backend::Cpu;
    s.renderer = "cpu reference";
    s.volume = volume.source;
    s.method = settings.method;
    s.intersect = settings.intersect;
    s.width = camera.width;
    s.height = camera.height;
    s.n = twopass ? settings.n : 1;
    s.threads = threads;
    s.step = setup.params.box_hi.w;
    for (const auto& c : counters) {
      s.pass1.samples += c.samples_pass1;
      s.pass2.samples += c.samples_pass2;
      s.pass1.reads += c.reads_pass1;
      s.pass2.reads += c.reads_pass2;
      s.pass1.cell_tests += c.tests_pass1;
      s.pass2.cell_tests += c.tests_pass2;
      s.samples_shading += c.shading;
      s.skip_cells_visited += c.cells;
      s.beam_steps += c.beam_steps;
      s.beam_cells += c.beam_cells;
      s.pass1.cells += c.cells_pass1;
      s.rescued_pixels += c.rescued;
      s.certified_pixels += c.certified;
      s.corrected_pixels += c.corrected;
      for (int i = 0; i < kPixelClassCount; ++i) {
        s.classes[i].pixels += c.class_pixels[i];
        s.classes[i].samples += c.class_samples[i];
        s.fallback_pixels[i] += c.fallback[i];
      }
    }
    s.growth = {growth.traced, growth.hits, growth.rounds, times.growth_ms};
    s.skip = settings.skip;
    s.certified = twopass && settings.certify;
    if (pyramid) {
      s.skip_build_ms = built ? pyramid->build_ms : 0;
      s.skip_bytes = pyramid->bytes();
    }
    for (auto l : frame.layer.pixels) s.hit_pixels += l != kMissLayer;
    if (settings.analyze_aux && twopass) {
      // No second processor here to hide it behind pass 2: the frame pays all of it.
      const auto t0 = std::chrono::steady_clock::now();
      AnalysisStats a;
      a.aux = analyze_aux(frame.aux_layer);
      a.cpu_ms = a.wait_ms = ms_since(t0);
      s.analysis = a;
    }
    s.pass1.time_ms = times.pass1_ms;
    s.pass2.time_ms = times.pass2_ms;
    s.time_ms = ms_since(start);
    return frame;
  }

 private:
  CpuOptions options_;
};

}  // namespace

std::unique_ptr<Renderer> make_cpu_renderer(const CpuOptions& options) {
  return std::make_unique<CpuRenderer>(options);
}

}  // namespace isocast
