// The CPU backend: the reference every other backend is diffed against.
#include <chrono>

#include "cpu/methods.h"
#include "cpu/parallel_tiles.h"
#include "isocast/adaptive.h"
#include "isocast/error.h"

namespace isocast {
namespace {

class CpuRenderer final : public Renderer {
 public:
  std::string name() const override { return "cpu"; }

  Frame render(const Volume& volume, const Camera& camera,
               const RenderSettings& settings) override {
    check_render_inputs(volume, camera);
    const auto start = std::chrono::steady_clock::now();
    const cpu::FrameSetup setup = cpu::make_frame_setup(volume, camera, settings);
    const int threads = cpu::resolve_threads(settings.threads);

    Frame frame;
    frame.color = Image<Rgba8>(camera.width, camera.height);
    frame.depth = Image<float>(camera.width, camera.height, kMissDepth);
    frame.layer = Image<std::int8_t>(camera.width, camera.height, kMissLayer);
    frame.pixel_class = Image<std::uint8_t>(camera.width, camera.height);

    std::vector<cpu::Counters> counters(threads);
    cpu::PassTimes times;
    cpu::GrowthTotals growth;
    if (settings.method == Method::Baseline)
      cpu::render_baseline(volume, setup, threads, frame, counters, times);
    else
      cpu::render_twopass(volume, setup, settings.n, settings.cull_footprint, settings.growth,
                          threads, frame, counters, times, growth);

    FrameStats& s = frame.stats;
    s.backend = "cpu";
    s.method = method_name(settings.method);
    s.renderer = "cpu reference";
    s.width = camera.width;
    s.height = camera.height;
    s.n = settings.method == Method::Baseline ? 1 : settings.n;
    s.threads = threads;
    s.step = setup.h;
    for (const auto& c : counters) {
      s.samples_pass1 += c.samples_pass1;
      s.samples_pass2 += c.samples_pass2;
      s.samples_shading += c.shading;
      s.rescued_pixels += c.rescued;
      for (int i = 0; i < kPixelClassCount; ++i) {
        s.class_pixels[i] += c.class_pixels[i];
        s.class_samples[i] += c.class_samples[i];
      }
    }
    s.samples = s.samples_pass1 + s.samples_pass2;
    s.grown_pixels = growth.traced;
    s.grown_hits = growth.hits;
    s.growth_rounds = growth.rounds;
    for (auto l : frame.layer.pixels) s.hit_pixels += l != kMissLayer;
    if (settings.analyze_aux && settings.method == Method::TwoPass) {
      // No second processor here to hide it behind pass 2: the frame pays all of it.
      const auto t0 = std::chrono::steady_clock::now();
      s.aux = analyze_aux(frame.aux_layer);
      s.aux_analyzed = true;
      s.analysis_ms = s.analysis_wait_ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    }
    s.time_pass1_ms = times.pass1_ms;
    s.time_pass2_ms = times.pass2_ms;
    s.time_growth_ms = times.growth_ms;
    s.time_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return frame;
  }
};

}  // namespace

std::unique_ptr<Renderer> make_cpu_renderer() {
  return std::make_unique<CpuRenderer>();
}

}  // namespace isocast
