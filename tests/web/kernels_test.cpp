// The kernels compiled to WebAssembly (the web module's library, "st"), run under Node: known
// answers and the invariants the native suite checks, on clang's wasm32 code instead of GCC's
// x86-64. The browser tests (browser_test.mjs) then compare whole frames with the native CLI's.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>

#include "frame_checks.h"
#include "isocast/builtin.h"
#include "isocast/error.h"
#include "isocast/fidelity.h"
#include "isocast/io.h"
#include "isocast/render.h"

namespace isocast {
namespace {

Camera view_of(const Volume& v, double azimuth, double elevation, int size) {
  CameraParams p;
  p.azimuth_deg = azimuth;
  p.elevation_deg = elevation;
  p.width = p.height = size;
  return make_orbit_camera(v, p);
}

RenderSettings baseline(const std::vector<Surface>& surfaces) {
  RenderSettings s;
  s.surfaces = surfaces;
  s.method = Method::Baseline;
  return s;
}

// The sphere's field is its signed distance: the exact intersection of its trilinear
// interpolation lies within a small fraction of a voxel of the true sphere, on every ray (its
// distance from the centre; along a grazing ray the depth differs more).
TEST(WebKernels, ExactIntersectionFindsTheAnalyticSphere) {
  const BuiltinVolume b = make_builtin("sphere", 48);
  const Camera camera = view_of(b.volume, 30, 20, 96);
  auto r = make_cpu_renderer({1});
  const Frame f = r->render(b.volume, camera, baseline({{0, {1, 1, 1, 1}}}));
  int hits = 0;
  for (int y = 0; y < camera.height; ++y)
    for (int x = 0; x < camera.width; ++x) {
      Vec3 o, d;
      camera.ray(x, y, o, d);
      const Vec3 oc = o - b.sphere_center;
      const double half_b = dot(oc, d), c = dot(oc, oc) - b.sphere_radius * b.sphere_radius;
      const double disc = half_b * half_b - c;
      const float depth = f.depth.at(x, y);
      if (disc > 1.0) {  // the ray passes well inside the rim
        ASSERT_TRUE(std::isfinite(depth)) << "pixel " << x << "," << y;
        EXPECT_NEAR(length(o + d * double(depth) - b.sphere_center), b.sphere_radius, 0.02)
            << "pixel " << x << "," << y;
        ++hits;
      } else if (disc < -4.0) {  // well outside
        EXPECT_EQ(depth, kMissDepth) << "pixel " << x << "," << y;
      }
    }
  EXPECT_GT(hits, 1000);
}

// Certified two-pass at any n, with skipping, draws the exact full traversal bit for bit.
TEST(WebKernels, CertifiedTwoPassEqualsTheBaselineBitForBit) {
  const BuiltinVolume b = make_builtin("ribs", 64);
  auto r = make_cpu_renderer({1});
  for (double azimuth : {0.0, 47.0}) {
    const Camera camera = view_of(b.volume, azimuth, 15, 128);
    RenderSettings plain = baseline(b.surfaces);
    plain.skip = SkipMode::None;
    const Frame ref = r->render(b.volume, camera, plain);
    for (int n : {3, 5, 8}) {
      RenderSettings s;
      s.surfaces = b.surfaces;
      s.n = n;
      test::expect_same_image(r->render(b.volume, camera, s), ref,
                              "ribs, azimuth " + std::to_string(azimuth) + ", n " +
                                  std::to_string(n));
    }
  }
}

// The sampled lattice steps over the ribs' thinnest parts, which the exact traversal draws:
// the fidelity compare (fidelity.h) counts those pixels, and none on an exact frame.
TEST(WebKernels, CompareWithExactCountsWhatSamplingMisses) {
  const BuiltinVolume b = make_builtin("ribs", 64);
  auto r = make_cpu_renderer({1});
  const Camera camera = view_of(b.volume, 20, 10, 128);
  RenderSettings sampled = baseline(b.surfaces);
  sampled.intersect = Intersect::Sampled;
  sampled.step = 1.5;
  const Frame fs = r->render(b.volume, camera, sampled);
  EXPECT_GT(compare_with_exact(*r, b.volume, camera, sampled, fs).wrong_pixels, 0u);
  const RenderSettings exact = baseline(b.surfaces);
  const Frame fe = r->render(b.volume, camera, exact);
  EXPECT_EQ(compare_with_exact(*r, b.volume, camera, exact, fe).wrong_pixels, 0u);
}

// The NRRD writer and reader through the web build's zlib (inflate_fflate.cpp over fflate):
// gzip out and in again, voxels and geometry unchanged; a cut stream is named as corrupt.
TEST(WebKernels, GzipNrrdRoundTripsThroughTheFflateZlib) {
  BuiltinVolume b = make_builtin("torus", 24);
  Geometry g = b.volume.geometry();
  g.spacing = {0.5, 0.75, 1.25};
  b.volume.set_geometry(g);
  write_nrrd(b.volume, "/torus.nrrd", true);
  const Volume back = read_nrrd("/torus.nrrd");
  ASSERT_EQ(back.dims(), b.volume.dims());
  EXPECT_EQ(0, std::memcmp(back.data(), b.volume.data(), b.volume.byte_size()));
  for (int a = 0; a < 3; ++a) EXPECT_EQ(back.geometry().spacing[a], g.spacing[a]);

  std::ifstream in("/torus.nrrd", std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), {});
  std::ofstream("/cut.nrrd", std::ios::binary) << bytes.substr(0, bytes.size() * 2 / 3);
  try {
    read_nrrd("/cut.nrrd");
    FAIL() << "a cut gzip stream was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/cut.nrrd: corrupt gzip/zlib data"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace isocast
