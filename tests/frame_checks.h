// Frame equality as the exactness tests check it, in one place.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <string>

#include "isocast/render.h"

namespace isocast::test {

// The image: colour, depth and layer, bit for bit.
inline void expect_same_image(const Frame& test, const Frame& ref, const std::string& what) {
  EXPECT_EQ(test.color.pixels, ref.color.pixels) << what;
  EXPECT_EQ(test.depth.pixels, ref.depth.pixels) << what;
  EXPECT_EQ(test.layer.pixels, ref.layer.pixels) << what;
}

// The image and how it was made: pixel classes and T too.
inline void expect_same_frame(const Frame& test, const Frame& ref, const std::string& what) {
  expect_same_image(test, ref, what);
  EXPECT_EQ(test.pixel_class.pixels, ref.pixel_class.pixels) << what;
  EXPECT_EQ(test.aux_depth.pixels, ref.aux_depth.pixels) << what;
  EXPECT_EQ(test.aux_layer.pixels, ref.aux_layer.pixels) << what;
}

// The largest difference of two images in any channel of any pixel (the same size).
inline int max_channel_difference(const Image<Rgba8>& a, const Image<Rgba8>& b) {
  int worst = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) {
    const Rgba8 p = a.pixels[i], q = b.pixels[i];
    worst = std::max({worst, std::abs(p.r - q.r), std::abs(p.g - q.g), std::abs(p.b - q.b),
                      std::abs(p.a - q.a)});
  }
  return worst;
}

}  // namespace isocast::test
