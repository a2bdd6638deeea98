// The GL backend: OpenGL 4.5 compute shaders, headless through EGL, the same semantics as the
// CPU reference (src/cpu). Built when ISOCAST_HAS_GL is defined (CMake ISOCAST_WITH_GL).
#pragma once

#include <memory>
#include <string>

#include "isocast/render.h"

namespace isocast {

// True when a headless OpenGL 4.5 core context can be made here (the first call tries, later
// calls return the cached answer). `info` (may be null) gets the GL renderer string on success
// and, on failure, what was tried and why each attempt failed.
bool gl_available(std::string* info = nullptr);

// What a headless context here runs on, for make_renderer's "auto" (a software rasterizer is
// slower than the CPU reference). A plain struct: src/api fills one without the GL backend too.
struct GlProbe {
  bool available = false;
  // As gl_available's `info`: "GL_RENDERER, OpenGL GL_VERSION (EGL platform)", or what was
  // tried and why each attempt failed.
  std::string info;
  std::string renderer;          // GL_RENDERER; empty when unavailable
  bool software_device = false;  // EGL flags the device as software (EGL_MESA_device_software)
};
// The first call makes (and destroys) a context; later calls return the cached answer.
const GlProbe& gl_probe();

// A renderer with its own headless context (EGL device platform, then Mesa surfaceless, then
// the default display). Throws InputError, saying what was tried, when no context can be made,
// or for a max_brick_size of 1 or less than 0.
// render() may be called from any thread; calls are serialised, and the context is current on
// the calling thread only during the call.
// It keeps the texture of the volume it last rendered for as long as that volume (its
// VolumeCache) lives: a caller that rewrites a volume's voxels in place must call
// Volume::modified() or render a new Volume.
// FrameStats::renderer is "GL_RENDERER string, OpenGL GL_VERSION (EGL platform)".
std::unique_ptr<Renderer> make_gl_renderer(const GlOptions& options = {});

}  // namespace isocast
