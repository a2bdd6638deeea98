// The check every certification test makes: certified two-pass (with skipping) against the plain
// ray caster (the baseline marching every sample), bit for bit in colour, depth and layer.
#pragma once

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "frame_checks.h"
#include "isocast/render.h"

namespace isocast::test {

// Certified two-pass at n with skipping; the rest the library's defaults.
inline RenderSettings certified(const std::vector<Surface>& surfaces, int n) {
  RenderSettings s;
  s.surfaces = surfaces;
  s.method = Method::TwoPass;
  s.n = n;
  s.certify = true;
  s.skip = SkipMode::MinMax;
  return s;
}

// Certified two-pass at n against the plain baseline of the same view.
inline void expect_certified_exact(Renderer& r, const Volume& v,
                                   const std::vector<Surface>& surfaces, int n,
                                   const CameraParams& p) {
  const Camera cam = make_orbit_camera(v, p);
  RenderSettings plain = certified(surfaces, 1);
  plain.method = Method::Baseline;
  plain.skip = SkipMode::None;
  const Frame test = r.render(v, cam, certified(surfaces, n));
  expect_same_image(test, r.render(v, cam, plain),
                    v.source + " n=" + std::to_string(n) + " azimuth " +
                        std::to_string(p.azimuth_deg) + " elevation " +
                        std::to_string(p.elevation_deg));
  EXPECT_TRUE(test.stats.certified) << v.source;
}

}  // namespace isocast::test
