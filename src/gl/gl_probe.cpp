// gl_probe(): one headless context, made once, to learn what the GL backend would run on.
#include <mutex>

#include "gl/egl_context.h"
#include "isocast/gl.h"

namespace isocast {

const GlProbe& gl_probe() {
  static GlProbe probe;
  static std::once_flag once;
  std::call_once(once, [] {
    try {
      const auto ctx = gl::EglContext::create();
      probe.available = true;
      probe.info = ctx->description();
      probe.renderer = ctx->renderer();
      probe.software_device = ctx->software_device();
    } catch (const std::exception& e) {
      probe.info = e.what();
    }
  });
  return probe;
}

}  // namespace isocast
