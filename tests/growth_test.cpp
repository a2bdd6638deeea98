// Growth (src/cpu/growth.h): after pass 2, a missed pixel next to a hit marches the front of its
// ray. It may only turn misses into the baseline's pixels, bit for bit; afterwards no lost pixel
// borders a hit; and it must not depend on the order or the threads its pixels run on.
#include <gtest/gtest.h>

#include <filesystem>

#include "isocast/builtin.h"
#include "isocast/fidelity.h"
#include "isocast/io.h"
#include "isocast/render.h"
#include "test_support.h"

namespace isocast {
namespace {

using test::view;

struct Renders {
  Frame base, grown, plain;  // baseline; two-pass with growth; two-pass without
};

Renders render_three(const Volume& v, const std::vector<Surface>& surfaces, const CameraParams& p,
                     int n, int threads = 0) {
  const Camera cam = make_orbit_camera(v, p);
  auto r = make_cpu_renderer({threads});
  RenderSettings s;  // growth serves the paper's method: certified two-pass needs none
  s.surfaces = surfaces;
  s.method = Method::Baseline;
  s.certify = false;
  s.intersect = Intersect::Sampled;  // growth marches the sampled lattice
  Renders out;
  out.base = r->render(v, cam, s);
  s.method = Method::TwoPass;
  s.n = n;
  out.grown = r->render(v, cam, s);
  s.growth = false;
  out.plain = r->render(v, cam, s);
  return out;
}

std::uint64_t hit_miss(const Frame& f, const Frame& base) {
  return compare_frames(f, base, base.stats.step).hit_miss_mismatch;
}

// Every pixel growth changed was a miss and is now the baseline's pixel, bit for bit; every
// other pixel is as pass 2 left it; and no pixel the baseline hits is lost next to a hit.
void expect_only_misses_turned_into_hits(const Renders& r, const std::string& where) {
  std::uint64_t changed = 0;
  const Image<std::int8_t>& grown = r.grown.layer;
  for (int y = 0; y < grown.height; ++y)
    for (int x = 0; x < grown.width; ++x) {
      const std::size_t p = std::size_t(y) * grown.width + x;
      const bool was = r.plain.layer.pixels[p] != kMissLayer;
      const bool now = grown.pixels[p] != kMissLayer;
      const bool base = r.base.layer.pixels[p] != kMissLayer;
      if (was) {
        ASSERT_TRUE(now) << where << ": growth lost pixel " << x << "," << y;
        ASSERT_EQ(r.grown.depth.pixels[p], r.plain.depth.pixels[p])
            << where << " " << x << "," << y;
        continue;
      }
      if (base && !now)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int xx = x + dx, yy = y + dy;
            if (xx >= 0 && yy >= 0 && xx < grown.width && yy < grown.height) {
              ASSERT_EQ(grown.at(xx, yy), kMissLayer)
                  << where << ": pixel " << x << "," << y << " is lost next to a hit";
            }
          }
      if (!now) continue;
      ++changed;
      ASSERT_TRUE(base) << where << ": growth hit pixel " << x << "," << y << ", the baseline not";
      ASSERT_EQ(r.grown.depth.pixels[p], r.base.depth.pixels[p]) << where << " " << x << "," << y;
      ASSERT_EQ(r.grown.layer.pixels[p], r.base.layer.pixels[p]) << where << " " << x << "," << y;
      ASSERT_EQ(r.grown.color.pixels[p], r.base.color.pixels[p]) << where << " " << x << "," << y;
    }
  EXPECT_EQ(changed, r.grown.stats.growth.hits) << where;
  EXPECT_LE(r.grown.stats.growth.hits, r.grown.stats.growth.pixels) << where;
  EXPECT_LT(r.grown.stats.growth.rounds, 64) << where << ": growth ran out of rounds";
}

TEST(Growth, FindsMostOfTheThinFeaturesPassTwoLoses) {
  // Filaments narrower than T's grid: at n = 4 and 8 pass 2 loses 94 and 285 pixels of this
  // view and growth finds them all (measured); ask for at least a 3x cut, so that a change of
  // T's grid that leaves one filament unseen does not fail it.
  const BuiltinVolume b = make_builtin("filaments", 128);
  for (int n : {4, 8}) {
    const Renders r = render_three(b.volume, b.surfaces, view(0, 0, 256), n);
    const std::string where = "filaments n=" + std::to_string(n);
    expect_only_misses_turned_into_hits(r, where);
    const std::uint64_t plain = hit_miss(r.plain, r.base), grown = hit_miss(r.grown, r.base);
    EXPECT_GT(plain, 20u) << where << ": the view should lose pixels without growth";
    EXPECT_LE(3 * grown, plain) << where;
    EXPECT_GT(r.grown.stats.growth.rounds, 1) << where << ": growth goes on from what it found";
  }
}

TEST(Growth, ConnectedFilamentsAreFoundWholeAtCoarseN) {
  // The view where pass 2 alone loses filaments at n = 8..10 (twopass_test's ThinFeatures):
  // each filament is one connected line on the screen, hit somewhere by T, so growth finds
  // all of it.
  const BuiltinVolume b = make_builtin("filaments", 64);
  std::uint64_t plain = 0, grown = 0;
  for (int n = 8; n <= 10; ++n) {
    const Renders r = render_three(b.volume, b.surfaces, view(0, 0, 256, true, 1.5), n);
    expect_only_misses_turned_into_hits(r, "filaments ortho n=" + std::to_string(n));
    plain += hit_miss(r.plain, r.base);
    grown += hit_miss(r.grown, r.base);
  }
  EXPECT_GT(plain, 0u);
  EXPECT_EQ(grown, 0u);
}

TEST(Growth, NeverAddsAMismatchOnAnyBuiltin) {
  for (const std::string& name : builtin_names()) {
    const BuiltinVolume b = make_builtin(name, 48);
    for (int n : {2, 5, 9}) {
      const Renders r = render_three(b.volume, b.surfaces, view(30, 20, 96), n);
      const std::string where = name + " n=" + std::to_string(n);
      expect_only_misses_turned_into_hits(r, where);
      EXPECT_LE(hit_miss(r.grown, r.base), hit_miss(r.plain, r.base)) << where;
    }
  }
}

TEST(Growth, StatsAddUpAndItCostsLittle) {
  const BuiltinVolume b = make_builtin("filaments", 96);
  const Renders r = render_three(b.volume, b.surfaces, view(15, 10, 160), 6);
  const FrameStats& g = r.grown.stats;
  std::uint64_t pixels = 0, samples = 0;
  for (int c = 0; c < kPixelClassCount; ++c)
    pixels += g.classes[c].pixels, samples += g.classes[c].samples;
  EXPECT_EQ(pixels, 160u * 160u);
  EXPECT_EQ(samples, g.samples());  // growth's samples are pass 2's, in the classes they served
  EXPECT_EQ(g.samples(), g.pass1.samples + g.pass2.samples);
  EXPECT_GT(g.growth.pixels, 0u);
  EXPECT_GE(g.samples(), r.plain.stats.samples());
  // Thin filaments everywhere are its worst case (measured +8%); the CT head costs 4-5%.
  EXPECT_LT(double(g.samples()), 1.15 * double(r.plain.stats.samples()));
  // Culled pixels growth marched count as outline.
  EXPECT_LE(g.classes[int(PixelClass::Culled)].pixels,
            r.plain.stats.classes[int(PixelClass::Culled)].pixels);
  EXPECT_EQ(r.plain.stats.growth.pixels, 0u);
  EXPECT_EQ(r.plain.stats.growth.rounds, 0);
  EXPECT_EQ(r.base.stats.growth.rounds, 0);
}

TEST(Growth, TheSameOnOneThreadAsOnSeveral) {
  const BuiltinVolume b = make_builtin("filaments", 96);
  const Renders one = render_three(b.volume, b.surfaces, view(40, 25, 128), 7, 1);
  const Renders four = render_three(b.volume, b.surfaces, view(40, 25, 128), 7, 4);
  EXPECT_GT(one.grown.stats.growth.hits, 0u);
  EXPECT_EQ(one.grown.color.pixels, four.grown.color.pixels);
  EXPECT_EQ(one.grown.depth.pixels, four.grown.depth.pixels);
  EXPECT_EQ(one.grown.pixel_class.pixels, four.grown.pixel_class.pixels);
  EXPECT_EQ(one.grown.stats.samples(), four.grown.stats.samples());
  EXPECT_EQ(one.grown.stats.growth.pixels, four.grown.stats.growth.pixels);
  EXPECT_EQ(one.grown.stats.growth.rounds, four.grown.stats.growth.rounds);
}

// The CT head's bone, whose thin plates seen edge-on pass 2 loses at large n: growth takes n = 7
// to fewer mismatches than n = 3 has without it (this view, measured: 661 -> 0 at n = 7; n = 3
// has 156 without growth, 0 with).
TEST(Growth, CtBoneAtNSevenBeatsNThreeWithoutGrowth) {
  const std::string path = test::data_dir() + "/ct/cranium.nrrd";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is absent (scripts/fetch_data.sh)";
  const Volume v = load_volume(path);
  const std::vector<Surface> bone{{400, {0.95f, 0.94f, 0.9f, 1}}};
  const CameraParams p = view(0, 15, 512);
  const Renders r7 = render_three(v, bone, p, 7);
  const Renders r3 = render_three(v, bone, p, 3);
  expect_only_misses_turned_into_hits(r7, "bone n=7");
  EXPECT_GT(hit_miss(r7.plain, r7.base), 0u);
  EXPECT_LE(hit_miss(r7.grown, r7.base), hit_miss(r3.plain, r3.base));
  EXPECT_LT(hit_miss(r7.grown, r7.base), hit_miss(r7.plain, r7.base));
}

}  // namespace
}  // namespace isocast
