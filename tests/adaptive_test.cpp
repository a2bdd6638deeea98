// The adaptive choice of n (algorithm.md §3): lone and tooth counts on hand-made T images, and
// the controller's behaviour on synthetic inputs and on the filament volume.
#include "isocast/adaptive.h"

#include <gtest/gtest.h>

#include <cmath>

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

// Stats as a two-pass frame at n would report them: pass-1 and outline work chosen so that the
// fastest n of the cost model is `best`.
FrameStats stats_at(int n, int best) {
  FrameStats s;
  s.n = n;
  s.intersect = Intersect::Sampled;  // its work in samples
  s.method = Method::TwoPass;
  // n* = n cbrt(2 P1 / O): with O = 2 P1 n^3 / best^3.
  s.pass1.samples = 1'000'000;
  s.classes[int(PixelClass::Outline)].samples =
      std::uint64_t(2.0 * 1e6 * n * n * n / (double(best) * best * best));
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

// Certified two-pass loses no pixel at any n: S does not hold n down, the cost model alone
// decides, from the pass times when there are any.
TEST(Controller, CertifiedFramesFollowTheCostModelAlone) {
  ControllerParams p;
  p.n_start = 8;
  p.choose_method = false;  // n alone here (the next test weighs the baseline)
  AdaptiveController c(p);
  FrameStats s = stats_at(8, 10);
  s.certified = true;
  s.pass2.samples = s.classes[int(PixelClass::Outline)].samples;
  EXPECT_EQ(c.update(with_s(2 * p.s_high), s), 9) << "S far above s_high, yet n rises";
  s = stats_at(9, 6);
  s.certified = true;
  s.pass2.samples = s.classes[int(PixelClass::Outline)].samples;
  EXPECT_EQ(c.update(with_s(0), s), 6) << "straight to the fastest n";
  s = stats_at(6, 6);
  s.certified = true;
  s.pass2.samples = s.classes[int(PixelClass::Outline)].samples;
  // Cell steps count as work: pass 1's beams (3x its samples) pull n up, pass 2's push it down.
  // P1 = (1e6 + 3 * 3e6) * 6^2, O = 2e6 * (1 + 1) / 6: n* = cbrt(2 * 360e6 / 0.67e6) = 10.3.
  s.pass1.cells = 3'000'000;
  s.skip_cells_visited = s.pass1.cells + s.pass2.samples;  // pass 2: one cell step a sample
  EXPECT_EQ(c.update(with_s(0), s), 7) << "n rises one step a frame towards the new optimum";
}

// Certified: the skipping baseline is taken where the model finds it cheaper than both this
// frame and the best two-pass it expects, held for baseline_frames frames, then two-pass is
// measured again.
TEST(Controller, CertifiedTakesTheSkippingBaselineWhereItIsCheaper) {
  // n = 3, 90000 texels whose rays take 10 samples each (R = 0.9e6); pass 2 1e6, half of it
  // the outline band; the beams' boxes cover `beam_cells` cells (Bc = beam_cells / 4).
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
    s.classes[int(PixelClass::Inner)].samples = 500'000;
    s.classes[int(PixelClass::Outline)].samples = 500'000;
    AnalysisStats a;
    a.aux.texels = 90'000;
    s.analysis = a;
    return s;
  };
  ControllerParams p;
  p.n_start = 3;
  AdaptiveController c(p);
  // No beams, 900x900 pixels: cost(m) = 0.9e6 (3/m)^2 + 0.5e6 + 0.5e6 (m/3), least at m = 5
  // (1.66e6), far under the baseline's 10 samples a pixel, 8.1e6.
  const FrameStats light = frame(900, 0);
  EXPECT_EQ(c.fastest_n(light), 5);
  EXPECT_NEAR(c.twopass_work(light, 5), 0.9e6 * 9 / 25 + 0.5e6 + 0.5e6 * 5 / 3, 1);
  EXPECT_NEAR(c.baseline_work(light), 8.1e6, 1);
  c.update(AuxAnalysis{}, light);
  EXPECT_EQ(c.method(), Method::TwoPass);
  // Beams that cover 8e6 cells on a 300x300 image (a large surface, a small image): cost(m)
  // gains 2e6 (3/m), least at m = 7 (2.69e6); this frame cost 3.9e6; the baseline 0.9e6.
  const FrameStats heavy = frame(300, 8'000'000);
  EXPECT_EQ(c.fastest_n(heavy), 7);
  EXPECT_NEAR(c.twopass_work(heavy, 3), 3.9e6, 1);
  EXPECT_NEAR(c.baseline_work(heavy), 0.9e6, 1);
  c.update(AuxAnalysis{}, heavy);
  EXPECT_EQ(c.method(), Method::Baseline);
  FrameStats base;
  base.method = Method::Baseline;
  for (int i = 1; i < p.baseline_frames; ++i) {
    c.update(AuxAnalysis{}, base);
    EXPECT_EQ(c.method(), Method::Baseline) << "frame " << i;
  }
  c.update(AuxAnalysis{}, base);
  EXPECT_EQ(c.method(), Method::TwoPass) << "two-pass measured again";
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
