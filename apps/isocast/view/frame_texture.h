// An image as a GL texture in the window's context, drawn behind the panels.
#pragma once

#include "isocast/image.h"

namespace isocast::cli {

class FrameTexture {
 public:
  FrameTexture() = default;
  ~FrameTexture();
  FrameTexture(const FrameTexture&) = delete;
  FrameTexture& operator=(const FrameTexture&) = delete;

  // Replaces the texture's contents; opaque, so that the window shows the colours exactly.
  void upload(const Image<Rgba8>& image);
  // Stretches it over the whole window (pixel for pixel when it has the window's size), with
  // nearest-texel filtering, in ImGui's background draw list.
  void draw_fullscreen() const;

 private:
  unsigned texture_ = 0;
  int width_ = 0, height_ = 0;
};

}  // namespace isocast::cli
