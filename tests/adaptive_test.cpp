// The adaptive choice of n (algorithm.md §3): lone and tooth counts on hand-made T images, and
// the controller's behaviour on synthetic inputs and on the filament volume.
#include "isocast/adaptive.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <tuple>

#include "isocast/builtin.h"
#include "isocast/fidelity.h"

namespace isocast {
namespace {

// '#' a texel that hit, '.' a miss; rows top to bottom.
Image<std::int8_t> texels(const std::vector<std::string>& rows) {
  Image<std::int8_t> t(int(rows[0].size()), int(rows.size()), kMissLayer);
  for (int y = 0; y < t.height; ++y)
    for (int x = 0; x < t.width; ++x) t.at(x, y) = rows[y][x] == '#' ? 0 : kMissLayer;
  return t;
}

TEST(AuxAnalysis, CountsLoneAndToothTexels) {
  const AuxAnalysis a = analyze_aux(texels({"#....",     // lone (corner: outside is empty)
                                            "...#.",     // tooth (its neighbour below)
                                            "...#.",     // 2 neighbours: neither
                                            "...#.",     // tooth (its neighbour above)
                                            "#.#.#"}));  // three lone
  EXPECT_EQ(a.texels, 25u);
  EXPECT_EQ(a.hits, 7u);
  EXPECT_EQ(a.lone, 4u);
  EXPECT_EQ(a.tooth, 2u);
  EXPECT_DOUBLE_EQ(a.s, 6.0 / 25.0);
}

TEST(AuxAnalysis, SolidAndDiagonalShapes) {
  const AuxAnalysis solid = analyze_aux(texels({"###", "###", "###"}));
  EXPECT_EQ(solid.lone + solid.tooth, 0u);
  const AuxAnalysis diagonal = analyze_aux(texels({"#...", ".#..", "..#.", "...#"}));
  EXPECT_EQ(diagonal.lone, 4u) << "a diagonal line one texel wide is all lone texels";
  const AuxAnalysis bar = analyze_aux(texels({"....", "####", "...."}));
  EXPECT_EQ(bar.tooth, 2u) << "a horizontal bar's two ends";
  EXPECT_EQ(bar.lone, 0u);
}

// Pass 2's growth in the cost model: its work at m is P g(m) / g(n) (adaptive.h).
double g(double m) {
  return 1 + 0.12 * std::log(m);
}

// Stats as a two-pass frame at n would report them: pass-1 and pass-2 work chosen so that the
// fastest n of the cost model is `best`.
FrameStats stats_at(int n, int best) {
  FrameStats s;
  s.n = n;
  s.intersect = Intersect::Sampled;  // its work in samples, 8 reads' worth each
  s.method = Method::TwoPass;
  // cost(m) = P1 (n/m)^2 + P2 g(m) / g(n) is least where m^2 = 2 P1 n^2 g(n) / (0.12 P2).
  s.pass1.samples = 1'000'000;
  s.pass2.samples = std::uint64_t(2.0 * 1e6 * n * n * g(n) / (0.12 * best * best));
  return s;
}

// T of 10^6 texels with S = s, all of them lone texels.
AuxAnalysis with_s(double s) {
  AuxAnalysis a;
  a.texels = 1'000'000;
  a.lone = std::uint64_t(std::llround(s * 1e6));
  a.s = s;
  return a;
}

TEST(Controller, LowersNWhenSRisesAndRaisesItWhenSFalls) {
  ControllerParams p;
  p.n_start = 8;
  AdaptiveController c(p);
  // S at twice s_high: straight to the n where S, falling as n, meets s_high.
  EXPECT_EQ(c.update(with_s(2 * p.s_high), stats_at(8, 10)), 4);
  EXPECT_EQ(c.update(with_s(1.2 * p.s_high), stats_at(4, 10)), 3);
  EXPECT_EQ(c.update(with_s(0), stats_at(3, 10)), 4) << "rises one step a frame";
  EXPECT_EQ(c.update(with_s(0), stats_at(4, 10)), 5);
  // Inside the band (S predicted at n + 1 above s_low, S below s_high) n holds.
  EXPECT_EQ(c.update(with_s(0.9 * p.s_low), stats_at(5, 10)), 5);
}

FrameStats certified_at(int n, int best) {
  FrameStats s = stats_at(n, best);
  s.certified = true;
  return s;
}

// Certified two-pass loses no pixel at any n: S does not hold n down, the cost model alone
// decides, and n goes to its optimum in one frame (beyond 10 where the model asks for it).
TEST(Controller, CertifiedFramesGoStraightToTheFastestN) {
  ControllerParams p;
  p.n_start = 8;
  p.choose_method = false;  // n alone here (the next test weighs the baseline)
  AdaptiveController c(p);
  EXPECT_EQ(c.update(with_s(2 * p.s_high), certified_at(8, 16)), 16)
      << "S far above s_high, yet n rises, straight to the fastest n";
  EXPECT_EQ(c.update(with_s(0), certified_at(16, 40)), 40) << "up to n_max = 64";
  EXPECT_EQ(c.update(with_s(0), certified_at(40, 6)), 6) << "and straight down";
  // The model expects n = 7 only 0.2% cheaper than 6: within hold_tolerance, n holds.
  EXPECT_EQ(c.update(with_s(0), certified_at(6, 7)), 6);
  FrameStats s = certified_at(6, 6);
  // Cell steps count as work (4.2 reads' worth each): pass 1's pull n up (to 15, 12.9% under
  // cost(6)), pass 2's push it down (to 12, 7% under).
  s.pass1.cells = 10'000'000;
  s.skip_cells_visited = s.pass1.cells;
  EXPECT_EQ(c.fastest_n(s), 15);
  s.skip_cells_visited += 20'000'000;
  EXPECT_EQ(c.fastest_n(s), 12);
  EXPECT_EQ(c.update(with_s(0), s), 12);
}

// Certified: the skipping baseline is taken where the model finds it cheaper than both this
// frame and the best two-pass it expects, held for baseline_frames frames, then two-pass is
// measured again.
TEST(Controller, CertifiedTakesTheSkippingBaselineWhereItIsCheaper) {
  // n = 3, 90000 texels whose rays take 10 samples each (R = 7.2e6 reads' worth, and 0.35 a
  // ray's setup); pass 2 8e6; the beams' boxes cover `beam_cells` cells (Bc = 0.8 beam_cells).
  auto frame = [](int side, std::uint64_t beam_cells) {
    FrameStats s;
    s.intersect = Intersect::Sampled;
    s.method = Method::TwoPass;
    s.certified = true;
    s.n = 3;
    s.width = s.height = side;
    s.pass1.samples = 900'000;
    s.beam_cells = beam_cells;
    s.pass2.samples = 1'000'000;
    AnalysisStats a;
    a.aux.texels = 90'000;
    s.analysis = a;
    return s;
  };
  const double r = 7.2e6 + 0.35 * 90'000;
  ControllerParams p;
  p.n_start = 3;
  AdaptiveController c(p);
  // No beams, 900x900 pixels: cost(m) = R (3/m)^2 + 8e6 g(m) / g(3), least at m = 12 (9.6e6),
  // far under the baseline's R / 90000 a pixel, 65.1e6.
  const FrameStats light = frame(900, 0);
  EXPECT_EQ(c.fastest_n(light), 12);
  EXPECT_NEAR(c.twopass_work(light, 12), r * 9 / 144 + 8e6 * g(12) / g(3), 1);
  EXPECT_NEAR(c.baseline_work(light), r * 9, 1);
  c.update(AuxAnalysis{}, light);
  EXPECT_EQ(c.method(), Method::TwoPass);
  // Beams that cover 8e6 cells on a 300x300 image (a large surface, a small image): cost(m)
  // gains 6.4e6 (3/m), least at m = 28; this frame cost 21.6e6; the baseline R.
  const FrameStats heavy = frame(300, 8'000'000);
  EXPECT_EQ(c.fastest_n(heavy), 28);
  EXPECT_NEAR(c.twopass_work(heavy, 3), r + 6.4e6 + 8e6, 1);
  EXPECT_NEAR(c.baseline_work(heavy), r, 1);
  c.update(AuxAnalysis{}, heavy);
  EXPECT_EQ(c.method(), Method::Baseline);
  FrameStats base;
  base.method = Method::Baseline;
  base.width = base.height = 300;
  for (int i = 1; i < p.baseline_frames; ++i) {
    c.update(AuxAnalysis{}, base);
    EXPECT_EQ(c.method(), Method::Baseline) << "frame " << i;
  }
  EXPECT_FALSE(c.wants_probe(300, 300));
  c.update(AuxAnalysis{}, base);
  EXPECT_EQ(c.method(), Method::TwoPass) << "two-pass predicted again";
  EXPECT_TRUE(c.wants_probe(300, 300));
  // The paper's uncertified two-pass is never replaced, nor is two-pass without choose_method.
  FrameStats paper = heavy;
  paper.certified = false;
  AdaptiveController d(p);
  d.update(AuxAnalysis{}, paper);
  EXPECT_EQ(d.method(), Method::TwoPass);
  p.choose_method = false;
  AdaptiveController e(p);
  e.update(AuxAnalysis{}, heavy);
  EXPECT_EQ(e.method(), Method::TwoPass);
}

TEST(Controller, StaysWithinItsBounds) {
  ControllerParams p;
  p.n_min = 2;
  p.n_max = 7;
  p.n_start = 3;
  AdaptiveController c(p);
  for (int i = 0; i < 20; ++i) c.update(with_s(1.0), stats_at(c.n(), 10));
  EXPECT_EQ(c.n(), 2);
  for (int i = 0; i < 20; ++i) c.update(with_s(0), stats_at(c.n(), 20));
  EXPECT_EQ(c.n(), 7);
  for (int i = 0; i < 3; ++i) c.update(with_s(0), certified_at(c.n(), 100));
  EXPECT_EQ(c.n(), 7) << "certified too";
  AdaptiveController d{ControllerParams{}};
  d.update(with_s(0), certified_at(d.n(), 100));
  EXPECT_EQ(d.n(), kMaxN) << "by default up to the contract's largest n";
  AdaptiveController e{ControllerParams{}};
  for (int i = 0; i < 20; ++i) e.update(with_s(0), stats_at(e.n(), 100));
  EXPECT_EQ(e.n(), ControllerParams{}.n_max_paper) << "uncertified: the paper's range";
}

TEST(Controller, DoesNotOscillateOnAConstantInput) {
  // A constant scene: S grows linearly with n, crossing s_high between n = 4 and n = 5.
  ControllerParams p;
  p.n_start = 9;
  AdaptiveController c(p);
  std::vector<int> ns;
  for (int i = 0; i < 30; ++i) {
    const int n = c.n();
    ns.push_back(c.update(with_s(p.s_high * n / 4.5), stats_at(n, 8)));
  }
  for (int i = 15; i < 30; ++i) EXPECT_EQ(ns[i], ns[14]) << "frame " << i;
  EXPECT_EQ(ns.back(), 4);
  // And the speed term alone settles where the cost model has its minimum.
  AdaptiveController fast(p);
  for (int i = 0; i < 30; ++i) fast.update(with_s(0), stats_at(fast.n(), 6));
  EXPECT_EQ(fast.n(), 6);
}

// Certified, a model that errs either way: read at n = 5 it expects n = 15 20% cheaper, read
// at 15 it expects 5 6% cheaper. Both beyond hold_tolerance, so the model alone would hop
// between them for ever; the work measured at each n settles it on the cheaper, 5.
TEST(Controller, CertifiedDoesNotOscillateWhereTheModelErrs) {
  ControllerParams p;
  p.n_start = 5;
  p.choose_method = false;
  AdaptiveController c(p);
  std::vector<int> ns;
  for (int i = 0; i < 12; ++i) {
    const int n = c.n();
    ns.push_back(c.update(with_s(0), certified_at(n, n == 5 ? 15 : 5)));
  }
  EXPECT_EQ(ns[0], 15) << "the model's first word is taken";
  for (int i = 1; i < 12; ++i) EXPECT_EQ(ns[i], 5) << "frame " << i;
}

// The prediction reads a probe, two-pass at n = 3 on an image 6x smaller per side, as the full
// image at n = 18: pass 1 as it is, pass 2's work times the pixel ratio (36) and as at n = 10.
TEST(Controller, PredictsFromAProbe) {
  FrameStats probe;
  probe.n = 3;
  probe.width = probe.height = 100;
  probe.intersect = Intersect::Sampled;
  probe.method = Method::TwoPass;
  probe.certified = true;
  // Full image: cost(m) = R (18/m)^2 + 36 P g(m) / g(10), least where
  // m^2 = 2 R 18^2 g(10) / (0.12 * 36 P) = 12^2.
  probe.pass1.samples = 1'000'000;
  AnalysisStats a;
  a.aux.texels = 34 * 34;
  probe.analysis = a;
  const double r = 8e6 + 0.35 * 34 * 34;
  probe.pass2.samples = std::uint64_t(2 * r * 18 * 18 * g(10) / (0.12 * 36 * 144) / 8);
  ControllerParams p;
  p.choose_method = false;
  AdaptiveController c(p);
  EXPECT_TRUE(c.wants_probe(600, 600));
  EXPECT_EQ(c.predict(probe, 600, 600), 12);
  EXPECT_FALSE(c.wants_probe(600, 600)) << "the same size: the frames take it from here";
  EXPECT_TRUE(c.wants_probe(300, 600)) << "another size is predicted again";
  // The paper's method: also no larger than where S, linear in n, reaches s_low (here 5).
  probe.certified = false;
  probe.analysis->aux.s = 18 * p.s_low / 5.5;
  EXPECT_EQ(c.predict(probe, 600, 600), 5);
  probe.analysis->aux.s = 0;  // a T too coarse to show thin features: the paper's range
  EXPECT_EQ(c.predict(probe, 600, 600), p.n_max_paper);
  // The baseline, where it costs less than the best two-pass: every pixel's ray as T's.
  probe.certified = true;
  p.choose_method = true;
  AdaptiveController m(p);
  m.predict(probe, 600, 600);
  EXPECT_EQ(m.method(), Method::TwoPass);  // 2.5e9 (R / 1156 * 360000) vs 0.41e9 at n = 12
  probe.pass1.samples = 1'000;  // rays that skip almost everything: the baseline is cheaper
  probe.pass2.samples = 5'000'000;
  m.predict(probe, 600, 600);
  EXPECT_EQ(m.method(), Method::Baseline);
}

// A renderer that counts its frames, around the CPU's.
class CountingRenderer : public Renderer {
 public:
  Backend backend() const override { return cpu_->backend(); }
  Frame render(const Volume& v, const Camera& c, const RenderSettings& s) override {
    sizes.push_back(c.width);
    return cpu_->render(v, c, s);
  }
  void set_options(const RendererOptions& o) override { cpu_->set_options(o); }
  void prefetch(const Volume& next) override { cpu_->prefetch(next); }
  std::vector<int> sizes;  // the width of each frame rendered

 private:
  std::unique_ptr<Renderer> cpu_ = make_cpu_renderer();
};

// Certified, every n draws the same image: the first frame of an image size is two-pass at
// n_start_certified, with no probe before it, and the frames after it take the model's n; with
// probe_certified, a probe comes first. The paper's uncertified frames are probed.
TEST(Controller, CertifiedFramesStartWithoutAProbe) {
  const BuiltinVolume b = make_builtin("torus", 64);
  CameraParams cp;
  cp.width = cp.height = 240;
  const Camera cam = make_orbit_camera(b.volume, cp);
  RenderSettings s;
  s.surfaces = b.surfaces;
  {
    CountingRenderer r;
    AdaptiveRenderer adaptive(r);
    const Frame f = adaptive.render(b.volume, cam, s);
    EXPECT_EQ(r.sizes, std::vector<int>{240}) << "one frame, no probe";
    EXPECT_EQ(f.stats.method, Method::TwoPass);
    EXPECT_EQ(f.stats.n, ControllerParams{}.n_start_certified);
    adaptive.render(b.volume, cam, s);
    EXPECT_EQ(r.sizes.size(), 2u) << "the next frame of the size: no probe either";
  }
  {
    ControllerParams p;
    p.probe_certified = true;
    CountingRenderer r;
    AdaptiveRenderer adaptive(r, p);
    adaptive.render(b.volume, cam, s);
    EXPECT_EQ(r.sizes, (std::vector<int>{(240 + p.probe_scale - 1) / p.probe_scale, 240}));
  }
  {
    RenderSettings paper = s;
    paper.certify = false;
    CountingRenderer r;
    AdaptiveRenderer adaptive(r);
    adaptive.render(b.volume, cam, paper);
    EXPECT_EQ(r.sizes.size(), 2u) << "the paper's frames start from a probe";
  }
}

// On real renders: the predicted n's measured work (the frame's counts in the model's units)
// is within 15% of the least over n = 3..24, and a certified settle renders one frame.
TEST(Controller, ThePredictionIsNearTheCheapestMeasuredN) {
  auto cpu = make_cpu_renderer();
  for (const auto& [name, size, side] :
       {std::tuple{"ribs", 96, 320}, std::tuple{"torus", 96, 480}}) {
    const BuiltinVolume b = make_builtin(name, size);
    CameraParams cp;
    cp.azimuth_deg = 30;
    cp.elevation_deg = 15;
    cp.width = cp.height = side;
    const Camera cam = make_orbit_camera(b.volume, cp);
    RenderSettings s;
    s.surfaces = b.surfaces;
    ControllerParams p;
    p.choose_method = false;
    p.probe_certified = true;  // the probe's prediction is what this measures
    const AdaptiveController model(p);
    double least = 0;
    int cheapest = 0;
    std::vector<double> work(25, 0);
    for (int n = 3; n <= 24; ++n) {
      s.n = n;
      work[n] = model.twopass_work(cpu->render(b.volume, cam, s).stats, n);
      if (cheapest == 0 || work[n] < least) least = work[n], cheapest = n;
    }
    AdaptiveRenderer adaptive(*cpu, p);
    std::vector<int> history;
    const Frame f = adaptive.settle(b.volume, cam, s, 8, &history);
    ASSERT_EQ(history.size(), 1u) << name;
    ASSERT_GE(f.stats.n, 3);
    ASSERT_LE(f.stats.n, 24) << name;
    EXPECT_LE(work[f.stats.n], 1.15 * least)
        << name << ": predicted n = " << f.stats.n << ", cheapest " << cheapest;
    std::printf("%s %dx%d: predicted n = %d (work %.3g), cheapest n = %d (%.3g)\n", name, side,
                side, f.stats.n, work[f.stats.n], cheapest, least);
  }
}

TEST(Controller, SettlesOnTheFilamentsWhereN2IsAsExact) {
  const BuiltinVolume b = make_builtin("filaments", 64);
  CameraParams cp;
  cp.orthographic = true;
  cp.zoom = 1.5;
  cp.width = cp.height = 256;
  const Camera cam = make_orbit_camera(b.volume, cp);
  auto cpu = make_cpu_renderer();
  RenderSettings s;  // the quality band serves the paper's method (certified: no n loses a pixel)
  s.surfaces = b.surfaces;
  s.method = Method::Baseline;
  s.certify = false;
  s.intersect = Intersect::Sampled;  // calibrated on the paper's sampled method
  const Frame base = cpu->render(b.volume, cam, s);
  s.method = Method::TwoPass;
  s.n = 2;
  const std::uint64_t at_n2 =
      compare_frames(cpu->render(b.volume, cam, s), base, base.stats.step).hit_miss_mismatch;
  ControllerParams p;
  p.n_start = 10;
  AdaptiveRenderer adaptive(*cpu, p);
  Frame f;
  int previous = 0, stable = 0;
  for (int i = 0; i < 20 && stable < 3; ++i) {
    f = adaptive.render(b.volume, cam, s);
    stable = f.stats.n == previous ? stable + 1 : 0;
    previous = f.stats.n;
  }
  EXPECT_EQ(stable, 3) << "settled";
  EXPECT_LE(f.stats.n, 3);
  EXPECT_LE(compare_frames(f, base, base.stats.step).hit_miss_mismatch, at_n2)
      << "settled at n=" << f.stats.n;
}

}  // namespace
}  // namespace isocast
