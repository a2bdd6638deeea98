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
  // True when EGL says the display's device is software (EGL_MESA_device_software: llvmpipe,
  // softpipe); false when it says otherwise or cannot say (EGL_EXT_device_query missing).
  bool software_device() const { return software_device_; }
  const std::string& renderer() const { return renderer_; }  // GL_RENDERER
  // "GL_RENDERER, OpenGL GL_VERSION (platform)", as FrameStats::renderer names a GL backend.
  const std::string& description() const { return description_; }

 private:
  EglContext() = default;
  void* display_ = nullptr;  // EGLDisplay
  void* context_ = nullptr;  // EGLContext
  std::string platform_, renderer_, description_;
  bool software_device_ = false;
};

}  // namespace isocast::gl
