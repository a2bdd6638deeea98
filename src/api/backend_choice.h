// make_renderer's rule, apart from the probing, so that tests can show it any GL.
#pragma once

#include <string>

#include "isocast/gl.h"  // GlProbe, a plain struct, also without the GL backend
#include "isocast/stats.h"

namespace isocast::detail {

// A rasteriser on the CPU: EGL flags its device as software, or GL_RENDERER names one
// (llvmpipe, softpipe, swrast, SwiftShader, ...; case does not matter).
bool is_software_rasterizer(const std::string& gl_renderer, bool software_device);

struct BackendChoice {
  Backend backend = Backend::Cpu;
  std::string reason;  // FrameStats::backend_reason
};

// The backend `name` (cpu, gl, auto) takes given what the GL probe found: auto takes GL when a
// context can be made on hardware, the CPU reference otherwise. InputError for another name,
// and for gl without a context.
BackendChoice choose_backend(const std::string& name, const GlProbe& gl);

}  // namespace isocast::detail
