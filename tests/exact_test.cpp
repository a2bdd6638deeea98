// The exact intersection (algorithm.md §7, kernel_exact.glsl) against an independent reference:
// every voxel cell along the ray found from all of the ray's plane crossings, the field along
// it in double (the trilinear formula itself, not the kernel's cubic), and its roots by a dense
// scan and bisection to 1e-12. On the cells that break root finders (double crossings inside
// one cell, tangent touches, voxels at the isovalue, saddles, rays along faces and through edges
// and corners, NaN voxels, 2x2x2 volumes, int16 and float ranges, several surfaces in one cell)
// and on the built-ins and the real scans at small sizes. And every method equals the exact full
// traversal bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>

#include "cpu/ray_kernel.h"
#include "frame_checks.h"
#include "isocast/builtin.h"
#include "isocast/io.h"
#include "isocast/render.h"
#include "test_support.h"

namespace isocast {
namespace {

using test::view;

struct RefHit {
  bool hit = false;
  double t = 0;  // world mm along the ray
  int layer = -1;
};

// The trilinear field in double at index-space point p inside voxel cell c (clamped voxels).
double field(const Volume& v, const std::array<std::int64_t, 3>& c, const double p[3]) {
  const Dims& d = v.dims();
  double f = 0;
  for (int corner = 0; corner < 8; ++corner) {
    std::int64_t q[3];
    double w = 1;
    for (int a = 0; a < 3; ++a) {
      const int bit = (corner >> a) & 1;
      q[a] = std::min<std::int64_t>(c[a] + bit, d[a] - 1);
      const double u = p[a] - double(c[a]);
      w *= bit ? u : 1 - u;
    }
    f += w * double(float(v.value(q[0], q[1], q[2])));
  }
  return f;
}

// The first crossing of any isovalue along the ray o + t d (index space, t in mm) from t0, as
// the convention of both intersections has it: the side f >= iso changes.
RefHit reference_first_hit(const Volume& v, const double o[3], const double d[3],
                           const std::vector<double>& isos) {
  const Dims& dims = v.dims();
  double t0 = -std::numeric_limits<double>::infinity(), t1 = -t0;
  for (int a = 0; a < 3; ++a) {
    const double hi = double(dims[a] - 1);
    if (d[a] == 0) {
      if (o[a] < 0 || o[a] > hi) return {};
      continue;
    }
    double ta = (0 - o[a]) / d[a], tb = (hi - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta), t1 = std::min(t1, tb);
  }
  t0 = std::max(t0, 0.0);
  if (!(t1 >= t0)) return {};
  std::vector<double> ts = {t0, t1};
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0) continue;
    for (std::int64_t m = 1; m + 1 < dims[a]; ++m) {
      const double t = (double(m) - o[a]) / d[a];
      if (t > t0 && t < t1) ts.push_back(t);
    }
  }
  std::sort(ts.begin(), ts.end());
  std::vector<bool> high(isos.size());
  bool first = true;
  for (std::size_t i = 0; i + 1 < ts.size(); ++i) {
    const double a = ts[i], b = ts[i + 1];
    if (!(b > a)) continue;
    const double mid = 0.5 * (a + b);
    std::array<std::int64_t, 3> c;
    for (int k = 0; k < 3; ++k)
      c[k] = std::clamp<std::int64_t>(std::int64_t(std::floor(o[k] + d[k] * mid)), 0,
                                      std::max<std::int64_t>(dims[k] - 2, 0));
    auto f_at = [&](double t) {
      const double p[3] = {o[0] + d[0] * t, o[1] + d[1] * t, o[2] + d[2] * t};
      return field(v, c, p);
    };
    if (first) {
      const double f0 = f_at(a);
      for (std::size_t s = 0; s < isos.size(); ++s) high[s] = f0 >= isos[s];
      first = false;
    }
    // A dense scan of the cell finds every sign change of a cubic whose roots are further apart
    // than 1/256 of the cell; bisection takes each to 1e-12 mm.
    constexpr int kSteps = 256;
    double ta = a;
    for (int step = 1; step <= kSteps; ++step) {
      const double tb = step == kSteps ? b : a + (b - a) * step / kSteps;
      const double fb = f_at(tb);  // the side at the step's end
      double best_t = std::numeric_limits<double>::infinity();
      int best_s = -1;
      for (std::size_t s = 0; s < isos.size(); ++s) {
        if ((fb >= isos[s]) == high[s]) continue;
        double lo = ta, hi = tb;
        const bool lo_high = high[s];
        for (int it = 0; it < 80 && hi - lo > 1e-12; ++it) {
          const double m = 0.5 * (lo + hi);
          ((f_at(m) >= isos[s]) == lo_high ? lo : hi) = m;
        }
        if (hi < best_t) best_t = hi, best_s = int(s);
      }
      if (best_s >= 0) return {true, best_t, best_s};
      ta = tb;
    }
  }
  return {};
}

// Compares the exact CPU frame with the reference on every pixel. A pixel whose reference
// changes when the isovalues move by a millionth of the volume's range (a tangent touch, a ray
// grazing a surface: its first hit is ill-conditioned in any arithmetic) is counted apart; the
// rest must agree: hit or miss, the first layer, and the depth within 1e-4 voxel (plus two ulps
// of the float distance).
struct Agreement {
  int checked = 0, ill_conditioned = 0, wrong = 0, hits = 0;
};
Agreement compare_with_reference(const Volume& v, const Camera& cam, const RenderSettings& s) {
  auto renderer = make_cpu_renderer();
  const Frame f = renderer->render(v, cam, s);
  const cpu::FrameSetup setup = cpu::make_frame_setup(v, cam, s);
  shader::RayLattice ray(setup);
  double lo = INFINITY, hi = -INFINITY;
  for (std::int64_t k = 0; k < v.dims()[2]; ++k)
    for (std::int64_t j = 0; j < v.dims()[1]; ++j)
      for (std::int64_t i = 0; i < v.dims()[0]; ++i) {
        const double x = v.value(i, j, k);
        if (std::isfinite(x)) lo = std::min(lo, x), hi = std::max(hi, x);
      }
  const double eps = 1e-6 * std::max(hi - lo, 1.0);
  Agreement g;
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      ray.make_ray(x, y);
      const double o[3] = {ray.r_o.x, ray.r_o.y, ray.r_o.z};
      const double d[3] = {ray.r_d.x, ray.r_d.y, ray.r_d.z};
      std::vector<double> isos, below, above;
      for (const Surface& surface : s.surfaces) {
        const double iso = double(float(surface.value));
        isos.push_back(iso), below.push_back(iso - eps), above.push_back(iso + eps);
      }
      const RefHit r = reference_first_hit(v, o, d, isos);
      const RefHit r_lo = reference_first_hit(v, o, d, below);
      const RefHit r_hi = reference_first_hit(v, o, d, above);
      // 1e-4 voxel, plus the rounding of the distance itself, a float of some hundred mm
      // (2 ulps: its own rounding and the interval's).
      const double ulp = std::nextafter(float(std::max(r.t, 1.0)), INFINITY) - float(std::max(r.t, 1.0));
      const double tol = 1e-4 / std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) + 2 * ulp;
      auto agree = [&](const RefHit& a, const RefHit& b, double t) {
        return a.hit == b.hit && (!a.hit || (a.layer == b.layer && std::abs(a.t - b.t) <= t));
      };
      if (!agree(r, r_lo, 100 * tol) || !agree(r, r_hi, 100 * tol)) {
        ++g.ill_conditioned;
        continue;
      }
      ++g.checked;
      g.hits += r.hit;
      const RefHit k{f.layer.at(x, y) >= 0, f.depth.at(x, y), f.layer.at(x, y)};
      if (!agree(k, r, tol)) {
        ++g.wrong;
        if (g.wrong <= 5)
          ADD_FAILURE() << v.source << " pixel " << x << "," << y << ": exact " << k.hit << " "
                        << k.layer << " " << k.t << ", reference " << r.hit << " " << r.layer
                        << " " << r.t << " (tolerance " << tol << " mm)";
      }
    }
  return g;
}

RenderSettings exact_baseline(const std::vector<Surface>& surfaces) {
  RenderSettings s;
  s.surfaces = surfaces;
  s.method = Method::Baseline;
  s.skip = SkipMode::None;
  return s;
}

void expect_reference(const Volume& v, const std::vector<Surface>& surfaces,
                      const CameraParams& p, int max_ill = -1) {
  const Agreement g = compare_with_reference(v, make_orbit_camera(v, p), exact_baseline(surfaces));
  EXPECT_EQ(g.wrong, 0) << v.source;
  EXPECT_GT(g.checked, 0) << v.source;
  // Ill-conditioned pixels are the grazing few, not a way out.
  const int allowed = max_ill >= 0 ? max_ill : std::max(4, (g.checked + g.ill_conditioned) / 200);
  EXPECT_LE(g.ill_conditioned, allowed) << v.source << ": " << g.hits << " hits of " << g.checked;
}

Volume cell_volume(Dims d, const std::vector<float>& values) {
  Volume v = Volume::allocate(d, ScalarType::Float32);
  std::copy(values.begin(), values.end(), v.as<float>());
  v.source = "cells";
  return v;
}

const Rgba kOpaque{0.9f, 0.9f, 0.9f, 1};

TEST(Exact, BuiltinsAgreeWithTheReference) {
  for (const std::string name : {"sphere", "torus", "filaments", "ribs", "shells", "noise"}) {
    const BuiltinVolume b = make_builtin(name, 29);
    std::vector<Surface> surfaces = b.surfaces;
    for (Surface& s : surfaces) s.color.a = 1;  // the first hit decides the reference
    expect_reference(b.volume, {surfaces[0]}, view(30, 20, 48));
    expect_reference(b.volume, {surfaces[0]}, view(90, 0.5, 40, true));  // grazing, along a face
  }
}

TEST(Exact, SeveralSurfacesFirstLayer) {
  const BuiltinVolume b = make_builtin("shells", 33);
  std::vector<Surface> surfaces = {{0.3, kOpaque}, {0.5, kOpaque}, {0.7, kOpaque}};
  expect_reference(b.volume, surfaces, view(10, 35, 48));
}

TEST(Exact, CellsThatBreakRootFinders) {
  // 2x2x2: one cell. A saddle (opposite corners high), a double crossing along the diagonal, a
  // tangent touch, every voxel at the isovalue, corner voxels exactly at it.
  const std::vector<std::vector<float>> cells = {
      {1, 0, 0, 1, 0, 1, 1, 0},       // saddles on every face
      {0, 1, 1, 0, 1, 0, 0, 1},       // the same, inverted
      {0, 0, 0, 0, 0, 0, 0, 1},       // one corner high
      {0.5f, 0.5f, 0.5f, 0.5f, 0.5f, 0.5f, 0.5f, 0.5f},  // all at the isovalue
      {0.5f, 0, 0, 0, 0, 0, 0, 0.5f},  // two corners at the isovalue
      {1, 0.2f, 0.2f, 0.2f, 0.2f, 0.2f, 0.2f, 1},  // enter and leave inside the cell
  };
  for (const auto& c : cells) {
    const Volume v = cell_volume({2, 2, 2}, c);
    for (double az : {0.0, 45.0, 33.0})
      for (double el : {0.0, 35.26438968, 10.0})
        for (bool ortho : {false, true}) {
          const Agreement g = compare_with_reference(v, make_orbit_camera(v, view(az, el, 24, ortho)),
                                                     exact_baseline({{0.5, kOpaque}}));
          EXPECT_EQ(g.wrong, 0) << "cell " << c[0] << c[1] << c[7] << " az " << az << " el " << el;
        }
  }
}

TEST(Exact, IntegerAndFloatRanges) {
  std::mt19937 rng(7);
  for (ScalarType type : {ScalarType::Int16, ScalarType::Float32, ScalarType::UInt8}) {
    Volume v = Volume::allocate({13, 11, 9}, type);
    std::uniform_int_distribution<int> u(type == ScalarType::Int16 ? -1000 : 0,
                                         type == ScalarType::Int16 ? 1000 : 255);
    for (std::size_t i = 0; i < v.voxel_count(); ++i) {
      const int x = u(rng);
      if (type == ScalarType::Int16) v.as<std::int16_t>()[i] = std::int16_t(x);
      if (type == ScalarType::Float32) v.as<float>()[i] = float(x);
      if (type == ScalarType::UInt8) v.as<std::uint8_t>()[i] = std::uint8_t(x);
    }
    v.source = "random";
    // An integer isovalue meets voxels exactly at it.
    const double iso = type == ScalarType::Int16 ? 100 : 128;
    expect_reference(v, {{iso, kOpaque}}, view(20, 15, 40));
    expect_reference(v, {{iso, kOpaque}}, view(0, 0, 40, true));  // along the axes and faces
  }
}

TEST(Exact, SphereWithinATenThousandthOfAVoxel) {
  const BuiltinVolume b = make_builtin("sphere", 41);
  expect_reference(b.volume, {{b.surfaces[0].value, kOpaque}}, view(25, 40, 64));
}

TEST(Exact, NanVoxelsAreHandledAlike) {
  const int n = 21;
  Volume v = Volume::allocate({n, n, n}, ScalarType::Float32);
  float* p = v.as<float>();
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        p[(k * n + j) * n + i] = float(std::hypot(i - 10.2, j - 9.7, k - 10.1));
  p[(10 * n + 10) * n + 3] = NAN;  // on the surface
  p[(5 * n + 4) * n + 3] = NAN;   // outside it
  v.source = "sphere with NaN voxels";
  RenderSettings s = exact_baseline({{6.5, kOpaque}});
  auto r = make_cpu_renderer();
  const Camera cam = make_orbit_camera(v, view(0, 0, 40));
  const Frame plain = r->render(v, cam, s);
  s.skip = SkipMode::MinMax;
  test::expect_same_image(r->render(v, cam, s), plain, "nan, skipping");
  s.method = Method::TwoPass;
  for (int reduction : {1, 3, 5}) {
    s.n = reduction;
    test::expect_same_image(r->render(v, cam, s), plain, "nan, certified two-pass");
  }
}

// Every method with the exact intersection equals the exact full traversal bit for bit: the
// skipping baseline, certified two-pass at every n, with and without voxel-cell certification.
TEST(Exact, EveryMethodIsTheFullTraversal) {
  auto r = make_cpu_renderer();
  for (const std::string name : {"filaments", "ribs", "shells", "torus", "blobs"}) {
    const BuiltinVolume b = make_builtin(name, 45);
    for (const CameraParams& p : {view(30, 20, 67), view(90, 0.5, 61), view(0, 0, 64, true)}) {
      const Camera cam = make_orbit_camera(b.volume, p);
      RenderSettings s = exact_baseline(b.surfaces);
      const Frame full = r->render(b.volume, cam, s);
      EXPECT_GT(full.stats.reads(), 0u);
      EXPECT_EQ(full.stats.samples(), 0u);
      s.skip = SkipMode::MinMax;
      const Frame skipped = r->render(b.volume, cam, s);
      test::expect_same_image(skipped, full, name + " skipping");
      EXPECT_LT(skipped.stats.reads(), full.stats.reads()) << name;
      s.method = Method::TwoPass;
      for (int n : {1, 2, 4, 7}) {
        for (bool voxels : {true, false}) {
          s.n = n;
          s.skip_voxels = voxels;
          test::expect_same_image(r->render(b.volume, cam, s), full,
                                  name + " certified n=" + std::to_string(n));
        }
      }
    }
  }
}

TEST(Exact, RealScansAgreeWithTheReference) {
  const int found = test::for_each_sample_scan([](const Volume& v, const test::SampleScan& scan) {
    std::vector<Surface> surfaces = scan.surfaces;
    for (Surface& s : surfaces) s.color.a = 1;
    expect_reference(v, {surfaces.back()}, view(0, 10, 40));
  });
  if (found == 0) GTEST_SKIP() << "no sample scans (scripts/fetch_data.sh)";
}

// Exact finds what sampling steps over: filaments thinner than the step.
TEST(Exact, FindsWhatSamplingMisses) {
  const BuiltinVolume b = make_builtin("filaments", 64);
  auto r = make_cpu_renderer();
  const Camera cam = make_orbit_camera(b.volume, view(30, 20, 96));
  RenderSettings s = exact_baseline(b.surfaces);
  const Frame exact = r->render(b.volume, cam, s);
  s.intersect = Intersect::Sampled;
  s.step = 2.0 * b.volume.geometry().spacing.x;  // a coarse step, to make the point plainly
  const Frame sampled = r->render(b.volume, cam, s);
  std::uint64_t exact_hits = 0, sampled_hits = 0;
  for (std::size_t i = 0; i < exact.layer.pixels.size(); ++i) {
    exact_hits += exact.layer.pixels[i] >= 0;
    sampled_hits += sampled.layer.pixels[i] >= 0;
  }
  EXPECT_GT(exact_hits, sampled_hits);
}

}  // namespace
}  // namespace isocast
