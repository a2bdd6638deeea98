// The two-pass method against the baseline (algorithm.md §2): exact at n = 1, no lost pixels on
// smooth shapes, losses only on features narrower on screen than the T grid. These test the
// paper's two passes alone, growth off; growth_test.cpp tests what growth adds.
#include <gtest/gtest.h>

#include <cmath>

#include "isocast/builtin.h"
#include "isocast/fidelity.h"
#include "isocast/render.h"
#include "test_support.h"

namespace isocast {
namespace {

struct Pair {
  Frame base, two;
  Fidelity fid;
};

Pair render_pair(const BuiltinVolume& b, const CameraParams& p, int n,
                 std::vector<Surface> surfaces = {}) {
  RenderSettings s;  // the paper's method: T's predictions uncertified
  s.surfaces = surfaces.empty() ? b.surfaces : surfaces;
  s.method = Method::Baseline;
  s.certify = false;
  s.intersect = Intersect::Sampled;  // its lattice predictions, as the paper's
  const Camera cam = make_orbit_camera(b.volume, p);
  auto r = make_cpu_renderer();
  Pair out;
  out.base = r->render(b.volume, cam, s);
  s.method = Method::TwoPass;
  s.n = n;
  s.growth = false;
  out.two = r->render(b.volume, cam, s);
  out.fid = compare_frames(out.two, out.base, out.base.stats.step);
  return out;
}

using test::view;

class EveryBuiltin : public testing::TestWithParam<std::string> {};

TEST_P(EveryBuiltin, NEqualsOneIsTheBaselineBitForBit) {
  const BuiltinVolume b = make_builtin(GetParam(), 48);
  for (const CameraParams& p : {view(0, 0, 97), view(40, 25, 64, true)}) {
    const Pair r = render_pair(b, p, 1);
    EXPECT_EQ(r.two.color.pixels, r.base.color.pixels);
    EXPECT_EQ(r.two.depth.pixels, r.base.depth.pixels);
    EXPECT_EQ(r.two.layer.pixels, r.base.layer.pixels);
    EXPECT_TRUE(r.fid.identical());
  }
}

INSTANTIATE_TEST_SUITE_P(Builtins, EveryBuiltin, testing::ValuesIn(builtin_names()));

TEST(TwoPass, SmoothShapesLoseNoPixelForAnyN) {
  for (const char* name : {"sphere", "torus"}) {
    const BuiltinVolume b = make_builtin(name, 64);
    for (int n = 2; n <= 10; ++n) {
      for (const CameraParams& p : {view(0, 0, 160), view(30, 50, 151, true)}) {
        const Pair r = render_pair(b, p, n);
        EXPECT_EQ(r.fid.hit_miss_mismatch, 0u) << name << " n=" << n;
        EXPECT_EQ(r.fid.layer_mismatch, 0u) << name << " n=" << n;
        EXPECT_LT(r.two.stats.samples(), r.base.stats.samples()) << name << " n=" << n;
      }
    }
  }
}

TEST(TwoPass, PixelsWhoseNeighboursAgreeAreExact) {
  // An inner pixel starts on the baseline's lattice, so its colour and depth are the
  // baseline's, bit for bit.
  const BuiltinVolume b = make_builtin("sphere", 64);
  const Pair r = render_pair(b, view(20, 10, 128), 5);
  std::size_t inner = 0, inexact = 0;
  for (std::size_t p = 0; p < r.two.color.pixels.size(); ++p) {
    if (PixelClass(r.two.pixel_class.pixels[p]) != PixelClass::Inner) continue;
    ++inner;
    inexact += !(r.two.color.pixels[p] == r.base.color.pixels[p]) ||
               r.two.depth.pixels[p] != r.base.depth.pixels[p];
  }
  EXPECT_GT(inner, 1000u);
  EXPECT_EQ(inexact, 0u);
}

TEST(TwoPass, ClassCountsAddUpAndCulledPixelsCostNothing) {
  const BuiltinVolume b = make_builtin("torus", 48);
  const Pair r = render_pair(b, view(10, 30, 100), 4);
  const FrameStats& s = r.two.stats;
  std::uint64_t pixels = 0, samples = 0;
  for (int c = 0; c < kPixelClassCount; ++c)
    pixels += s.classes[c].pixels, samples += s.classes[c].samples;
  EXPECT_EQ(pixels, 100u * 100u);
  EXPECT_EQ(samples, s.samples());
  EXPECT_EQ(s.samples(), s.pass1.samples + s.pass2.samples);
  EXPECT_GT(s.classes[int(PixelClass::Culled)].pixels, 0u);
  EXPECT_EQ(s.classes[int(PixelClass::Culled)].samples, 0u);
  EXPECT_GT(s.classes[int(PixelClass::Outline)].pixels, 0u);
  EXPECT_EQ(r.two.aux_depth.width, 26);  // texels at pixels 0, 4, ..., 96 and one at 100
}

// Thin features. With an orthographic camera a capsule of world radius r projects to a band or
// disc of screen width w = 2r / pixel. A pixel is culled only when every texel of the 4x4
// footprint around it misses; a band at least n*sqrt(2) wide always covers a corner of the
// pixel's own cell, so only features narrower than about the grid spacing can be lost. We
// assert the looser w < 2n for every lost pixel (lattice steps and caps blur the edge), no loss
// at all where n*sqrt(2) < w_min, and that coarse grids do lose some of these features.
double line_to_segment(Vec3 o, Vec3 d, Vec3 a, Vec3 b) {
  double best = 1e300;
  for (int i = 0; i <= 256; ++i) {
    const Vec3 q = a + (b - a) * (i / 256.0);
    best = std::min(best, length(o + d * dot(q - o, d) - q));
  }
  return best;
}

class ThinFeatures : public testing::TestWithParam<std::string> {};

TEST_P(ThinFeatures, LossesOnlyOnFeaturesNarrowerThanTheGrid) {
  const BuiltinVolume b = make_builtin(GetParam(), 64);
  const CameraParams p = view(0, 0, 256, true, 1.5);
  const Camera cam = make_orbit_camera(b.volume, p);
  const double pixel = 2 * cam.half_height / p.height;
  const double w_min = 2 * b.min_feature_radius / pixel;
  std::uint64_t lost_coarse = 0;
  for (int n = 2; n <= 10; ++n) {
    const Pair r = render_pair(b, p, n);
    std::uint64_t lost = 0;
    for (int y = 0; y < p.height; ++y)
      for (int x = 0; x < p.width; ++x) {
        const bool hb = r.base.layer.at(x, y) != kMissLayer,
                   ht = r.two.layer.at(x, y) != kMissLayer;
        EXPECT_FALSE(ht && !hb) << "two-pass never hits where the baseline missed";
        if (!hb || ht) continue;
        ++lost;
        Vec3 o, d;
        cam.ray(x, y, o, d);
        double width = 1e300;  // the narrowest feature under this pixel, in pixels
        for (const auto& f : b.features)
          if (line_to_segment(o, d, f.a, f.b) <= f.radius + 0.5 * pixel)
            width = std::min(width, 2 * f.radius / pixel);
        EXPECT_LT(width, 2.0 * n) << "pixel " << x << "," << y << " lost at n=" << n;
      }
    if (n * std::sqrt(2.0) < w_min) {
      EXPECT_EQ(lost, 0u) << "n=" << n << ", w_min=" << w_min;
    }
    if (n >= 8) lost_coarse += lost;
  }
  EXPECT_GT(lost_coarse, 0u) << "n = 8..10 should be too coarse for some of these features";
  const Pair fine = render_pair(b, p, 2);
  EXPECT_EQ(fine.fid.hit_miss_mismatch, 0u) << "lowering n to 2 removes every loss";
}

INSTANTIATE_TEST_SUITE_P(Volumes, ThinFeatures, testing::Values("filaments", "blobs"));

TEST(TwoPass, TransparentLayersMatchTheBaseline) {
  // Nested shells: two transparent layers over an opaque core, every pixel composites several.
  const BuiltinVolume b = make_builtin("shells", 64);
  for (int n : {2, 3, 5, 8}) {
    const Pair r = render_pair(b, view(25, 15, 128), n);
    EXPECT_EQ(r.fid.hit_miss_mismatch, 0u) << "n=" << n;
    EXPECT_EQ(r.fid.layer_mismatch, 0u) << "n=" << n;
    EXPECT_EQ(r.fid.pixels_over_2, 0u) << "n=" << n;
    EXPECT_LT(r.two.stats.samples(), r.base.stats.samples()) << "n=" << n;
  }
}

}  // namespace
}  // namespace isocast
