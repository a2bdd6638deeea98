// Headless OpenGL 4.5 core contexts through EGL, kept apart from rendering so that the same
// renderer can later run inside a window's context (the viewer).
#pragma once

#include <memory>
#include <string>

namespace isocast::gl {

class EglContext {
 public:
  // Tries, in order: the EGL device platform (EGL_EXT_platform_device: NVIDIA without a display),
  // Mesa's surfaceless platform (EGL_PLATFORM_SURFACELESS_MESA: llvmpipe in CI), the default
  // display. Each needs OpenGL 4.5 core and surfaceless contexts. Throws InputError whose
  // message lists every attempt and why it failed.
  static std::unique_ptr<EglContext> create();
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  void make_current() const;  // on the calling thread
  void release() const;       // makes no context current on the calling thread
  const std::string& platform() const { return platform_; }  // e.g. "EGL device 0"

 private:
  EglContext() = default;
  void* display_ = nullptr;  // EGLDisplay
  void* context_ = nullptr;  // EGLContext
  std::string platform_;
};

}  // namespace isocast::gl
