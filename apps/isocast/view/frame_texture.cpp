#include "frame_texture.h"

#include <GLFW/glfw3.h>
#include <imgui.h>

#include <cstdint>

namespace isocast::cli {

FrameTexture::~FrameTexture() {
  if (texture_) glDeleteTextures(1, &texture_);
}

void FrameTexture::upload(const Image<Rgba8>& image) {
  std::vector<Rgba8> opaque(image.pixels.begin(), image.pixels.end());
  for (Rgba8& p : opaque) p.a = 255;
  if (!texture_) glGenTextures(1, &texture_);
  glBindTexture(GL_TEXTURE_2D, texture_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
  if (image.width != width_ || image.height != height_) {
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, image.width, image.height, 0, GL_RGBA,
                 GL_UNSIGNED_BYTE, opaque.data());
    width_ = image.width;
    height_ = image.height;
  } else {
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, image.width, image.height, GL_RGBA, GL_UNSIGNED_BYTE,
                    opaque.data());
  }
}

void FrameTexture::draw_fullscreen() const {
  if (!texture_) return;
  ImGui::GetBackgroundDrawList()->AddImage(
      reinterpret_cast<ImTextureID>(static_cast<std::uintptr_t>(texture_)), ImVec2(0, 0),
      ImGui::GetIO().DisplaySize);
}

}  // namespace isocast::cli
