// The baseline renderer on analytic volumes with known answers (algorithm.md §1).
#include <gtest/gtest.h>

#include <cmath>

#include "isocast/builtin.h"
#include "isocast/fidelity.h"
#include "isocast/render.h"

namespace isocast {
namespace {

// Distance along the ray to the first intersection with the sphere, or NaN.
double ray_sphere(Vec3 o, Vec3 d, Vec3 c, double r) {
  const Vec3 oc = o - c;
  const double b = dot(oc, d), q = dot(oc, oc) - r * r, disc = b * b - q;
  if (disc < 0) return std::nan("");
  const double t = -b - std::sqrt(disc);
  return t >= 0 ? t : std::nan("");
}

// The plain ray caster, the subject of these tests (the library's default is two-pass).
RenderSettings baseline() {
  RenderSettings s;
  s.method = Method::Baseline;
  return s;
}

Frame render(const BuiltinVolume& b, const CameraParams& p, RenderSettings s = baseline(),
             int threads = 0) {
  if (s.surfaces.empty()) s.surfaces = b.surfaces;
  return make_cpu_renderer({threads})->render(b.volume, make_orbit_camera(b.volume, p), s);
}

struct SphereCase {
  bool orthographic;
  double azimuth, elevation;
};

class SphereTest : public testing::TestWithParam<SphereCase> {};

TEST_P(SphereTest, DepthsAndCoverageMatchTheAnalyticSphere) {
  const BuiltinVolume b = make_builtin("sphere", 64);
  CameraParams p;
  p.orthographic = GetParam().orthographic;
  p.azimuth_deg = GetParam().azimuth;
  p.elevation_deg = GetParam().elevation;
  p.width = p.height = 160;
  const Frame f = render(b, p);
  const Camera cam = make_orbit_camera(b.volume, p);

  long analytic_hits = 0, rendered_hits = 0;
  double worst_surface = 0, worst_depth = 0;
  for (int y = 0; y < p.height; ++y)
    for (int x = 0; x < p.width; ++x) {
      Vec3 o, d;
      cam.ray(x, y, o, d);
      const double t = ray_sphere(o, d, b.sphere_center, b.sphere_radius);
      const bool hit = f.layer.at(x, y) != kMissLayer;
      analytic_hits += !std::isnan(t);
      rendered_hits += hit;
      if (hit && !std::isnan(t)) {
        // The hit point's distance from the sphere, and its depth error along the ray. The two
        // differ by 1/cos(incidence), which grows without bound at the silhouette, so depth is
        // checked where the ray meets the surface at under ~72 degrees from its normal.
        const Vec3 on = o + d * double(f.depth.at(x, y));
        worst_surface =
            std::max(worst_surface, std::abs(length(on - b.sphere_center) - b.sphere_radius));
        const double cos_incidence = std::abs(dot(normalize(o + d * t - b.sphere_center), d));
        if (cos_incidence > 0.3)
          worst_depth = std::max(worst_depth, std::abs(f.depth.at(x, y) - t));
      }
    }
  // Voxels are 1 mm, so mm are voxels here.
  EXPECT_LT(worst_surface, 0.05) << "hit point's distance from the sphere, voxels";
  EXPECT_LT(worst_depth, 0.05) << "depth error along the ray, voxels";
  EXPECT_NEAR(double(rendered_hits), double(analytic_hits), 0.01 * analytic_hits);
  if (p.orthographic) {
    // The projected disc: pi r^2 over the pixel area.
    const double pixel = 2 * cam.half_height / p.height;
    const double disc = 3.14159265358979 * b.sphere_radius * b.sphere_radius / (pixel * pixel);
    EXPECT_NEAR(double(rendered_hits), disc, 0.01 * disc);
  }
}

INSTANTIATE_TEST_SUITE_P(Views, SphereTest,
                         testing::Values(SphereCase{true, 0, 0}, SphereCase{false, 0, 0},
                                         SphereCase{false, 37, 21}, SphereCase{true, 120, -60}));

TEST(Torus, HoleMissesAndRingDepthIsAnalytic) {
  const BuiltinVolume b = make_builtin("torus", 64);
  CameraParams p;
  p.orthographic = true;
  p.elevation_deg = 90;  // looking down the torus axis
  p.width = p.height = 129;
  const Frame top = render(b, p);
  EXPECT_EQ(top.layer.at(64, 64), kMissLayer) << "the hole in the middle";
  // Radii 0.28*64 and 0.1*64: a ray down through the ring's centre line meets its top at
  // distance (eye height - minor radius).
  const Camera cam = make_orbit_camera(b.volume, p);
  const double pixel = 2 * cam.half_height / p.height;
  const int ring_x = 64 + int(std::lround(0.28 * 64 / pixel));
  ASSERT_NE(top.layer.at(ring_x, 64), kMissLayer);
  Vec3 o, d;
  cam.ray(ring_x, 64, o, d);
  const double off = std::hypot(o.x, o.y) - 0.28 * 64, minor = 0.1 * 64;
  EXPECT_NEAR(top.depth.at(ring_x, 64), o.z - std::sqrt(minor * minor - off * off), 0.05);

  p.elevation_deg =
      0;  // from the side: the centre ray passes the near ring, the hole, the far ring
  const Frame side = render(b, p);
  const Camera cs = make_orbit_camera(b.volume, p);
  EXPECT_NEAR(side.depth.at(64, 64), cs.eye.y - (0.28 + 0.1) * 64, 0.05);
}

TEST(Shells, OuterTransparentShellComesFirstAndInnerLayersFollowInOrder) {
  const BuiltinVolume b = make_builtin("shells", 64);
  CameraParams p;
  p.orthographic = true;
  p.width = p.height = 65;
  const Camera cam = make_orbit_camera(b.volume, p);
  const double eye = cam.eye.y;
  // Each shell alone: its depth at the centre pixel is the eye distance minus its radius.
  const double radii[3] = {0.4 * 64, 0.28 * 64, 0.15 * 64};
  double previous = 0;
  for (int first = 0; first < 3; ++first) {
    RenderSettings s;
    s.surfaces.assign(b.surfaces.begin() + first, b.surfaces.end());
    const Frame f = render(b, p, s);
    EXPECT_EQ(f.layer.at(32, 32), 0) << "first surface given is hit first";
    EXPECT_NEAR(f.depth.at(32, 32), eye - radii[first], 0.05);
    EXPECT_GT(f.depth.at(32, 32), previous) << "inner shells lie deeper";
    previous = f.depth.at(32, 32);
  }
  // All three: transparent outer layers composite over the opaque core, so the centre colour
  // differs from the outer shell's alone and from the core's alone.
  const Frame all = render(b, p);
  RenderSettings core;
  core.surfaces = {b.surfaces[2]};
  const Frame core_only = render(b, p, core);
  EXPECT_NE(all.color.at(32, 32), core_only.color.at(32, 32));
  EXPECT_EQ(all.color.at(32, 32).a, 255);
}

TEST(Determinism, SameRenderTwiceIsBitIdentical) {
  const BuiltinVolume b = make_builtin("noise", 48);
  CameraParams p;
  p.azimuth_deg = 30;
  p.elevation_deg = 10;
  p.width = p.height = 96;
  const Frame a = render(b, p, baseline(), 2), c = render(b, p, baseline(), 2);
  EXPECT_EQ(a.color.pixels, c.color.pixels);
  EXPECT_EQ(a.depth.pixels, c.depth.pixels);
  EXPECT_EQ(a.stats.samples(), c.stats.samples());
}

TEST(Baseline, SamplesAreCountedPerPixelClassAndPass) {
  const BuiltinVolume b = make_builtin("sphere", 32);
  CameraParams p;
  p.width = p.height = 40;
  RenderSettings sampled = baseline();
  sampled.intersect = Intersect::Sampled;
  const Frame f = render(b, p, sampled);
  EXPECT_GT(f.stats.samples(), 0u);
  EXPECT_EQ(f.stats.reads(), 0u);
  EXPECT_EQ(f.stats.pass2.samples, 0u);  // the baseline's one pass is pass 1
  EXPECT_EQ(f.stats.classes[int(PixelClass::Traced)].pixels, 40u * 40u);
  EXPECT_EQ(f.stats.classes[int(PixelClass::Traced)].samples, f.stats.samples());
  EXPECT_EQ(f.stats.voxel_reads(), 8 * (f.stats.samples() + f.stats.samples_shading));
  // Exact: voxel reads and cell tests instead, by class and pass as well.
  const Frame e = render(b, p);
  EXPECT_EQ(e.stats.samples(), 0u);
  EXPECT_GT(e.stats.cell_tests(), 0u);
  EXPECT_EQ(e.stats.reads(), e.stats.voxel_reads());
  EXPECT_EQ(e.stats.pass2.reads, 0u);
  // 8 reads a cell tested and 24 more a hit (every hit pixel's first hit at least).
  EXPECT_GE(e.stats.reads(), 8 * e.stats.cell_tests() + 24 * e.stats.hit_pixels);
  EXPECT_EQ(e.stats.classes[int(PixelClass::Traced)].samples, e.stats.reads());
}

TEST(Baseline, BadSettingsAreInputErrors) {
  const BuiltinVolume b = make_builtin("sphere", 16);
  CameraParams p;
  RenderSettings none;
  EXPECT_ANY_THROW(make_cpu_renderer()->render(b.volume, make_orbit_camera(b.volume, p), none));
  RenderSettings bad_step;
  bad_step.surfaces = b.surfaces;
  bad_step.step = -1;
  EXPECT_ANY_THROW(make_cpu_renderer()->render(b.volume, make_orbit_camera(b.volume, p), bad_step));
}

// The frame that built the min-max pyramid compares with a baseline that found it built: both
// times leave the build out, as the bench's do.
TEST(Speedup, TimesLeaveOutThePyramidBuild) {
  Frame test, baseline;
  test.stats.time_ms = 30, test.stats.skip_build_ms = 10;
  baseline.stats.time_ms = 40;
  const Speedup s = speedup_over(test, baseline);
  EXPECT_DOUBLE_EQ(s.time, 2.0);
  EXPECT_DOUBLE_EQ(s.baseline_time_ms, 40.0);
  baseline.stats.skip_build_ms = 20;  // the other way round
  test.stats.skip_build_ms = 0;
  EXPECT_DOUBLE_EQ(speedup_over(test, baseline).time, 20.0 / 30.0);
}

}  // namespace
}  // namespace isocast
