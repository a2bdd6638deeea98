// 2-D images: colour, depth and per-pixel labels, row 0 at the top.
#pragma once

#include <cstdint>
#include <vector>

#include "isocast/image_memory.h"

namespace isocast {

struct Rgba8 {
  std::uint8_t r = 0, g = 0, b = 0, a = 0;
  friend bool operator==(Rgba8, Rgba8) = default;
};

template <class T>
struct Image {
  int width = 0, height = 0;
  std::vector<T, ImageAllocator<T>> pixels;

  Image() = default;
  Image(int w, int h, T fill = T{}) : width(w), height(h), pixels(std::size_t(w) * h, fill) {}
  T& at(int x, int y) { return pixels[std::size_t(y) * width + x]; }
  const T& at(int x, int y) const { return pixels[std::size_t(y) * width + x]; }
  bool empty() const { return pixels.empty(); }
};

}  // namespace isocast
