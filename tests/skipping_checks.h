// The check every skipping test makes: a render with the min-max pyramid equals the same render
// marching every sample, bit for bit (colour, depth, layers, pixel classes, T), and takes no
// more samples.
#pragma once

#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "frame_checks.h"
#include "isocast/render.h"

namespace isocast::test {

// Settings for a check: these surfaces, method and n; the rest the library's defaults.
inline RenderSettings settings_for(const std::vector<Surface>& surfaces,
                                   Method m = Method::Baseline, int n = 1,
                                   const std::vector<int>& cells = {4, 32}) {
  RenderSettings s;
  s.surfaces = surfaces;
  s.method = m;
  s.n = n;
  s.skip_cells = cells;
  return s;
}

inline std::string describe(const Volume& v, const RenderSettings& s) {
  std::ostringstream t;  // (string += "..." + to_string trips a false -Wrestrict in GCC 12)
  t << v.source << " " << method_name(s.method) << " n=" << s.n
    << " refine=" << s.refine_iterations << " cells";
  for (int c : s.skip_cells) t << " " << c;
  t << " iso";
  for (const Surface& surface : s.surfaces) t << " " << surface.value;
  return t.str();
}

// `settings` with skip none against the same with skip minmax (its skip_cells).
inline void expect_skip_identical(Renderer& r, const Volume& v, RenderSettings settings,
                                  const Camera& cam) {
  settings.skip = SkipMode::None;
  const Frame plain = r.render(v, cam, settings);
  settings.skip = SkipMode::MinMax;
  const Frame skipped = r.render(v, cam, settings);
  const std::string what = describe(v, settings);
  expect_same_frame(skipped, plain, what);
  EXPECT_LE(skipped.stats.samples(), plain.stats.samples()) << what;
}

inline void expect_skip_identical(Renderer& r, const Volume& v, const RenderSettings& settings,
                                  const CameraParams& p) {
  expect_skip_identical(r, v, settings, make_orbit_camera(v, p));
}

}  // namespace isocast::test
