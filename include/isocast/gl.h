// The GL backend: OpenGL 4.5 compute shaders, headless through EGL, the same semantics as the
// CPU reference (src/cpu). Built when ISOCAST_HAS_GL is defined (CMake ISOCAST_WITH_GL).
#pragma once

#include <memory>
#include <string>

#include "isocast/render.h"

namespace isocast {

struct GlOptions {
  // Trilinear samples by the texture unit (GL_LINEAR) instead of 8 texelFetch and the CPU's
  // lerps, isovalues divided by the format's scale. Faster; GPUs (NVIDIA, AMD) interpolate with
  // 8-bit weights, so it is not the CPU's arithmetic (llvmpipe's filter is float: it matched
  // the CPU to 90 dB on the CT head, at half the time of texelFetch).
  bool hardware_filtering = false;
  // The largest brick side in voxels: 0 takes GL_MAX_3D_TEXTURE_SIZE; 2 or more forces volumes
  // wider than that into bricks (tests, `isocast render --gl-brick-size`). Bricked texelFetch
  // renders equal unbricked ones bit for bit (docs/design.md); FrameStats::bricks counts them.
  int max_brick_size = 0;
};

// True when a headless OpenGL 4.5 core context can be made here (the first call tries, later
// calls return the cached answer). `info` (may be null) gets the GL renderer string on success
// and, on failure, what was tried and why each attempt failed.
bool gl_available(std::string* info = nullptr);

// A renderer with its own headless context (EGL device platform, then Mesa surfaceless, then
// the default display). Throws InputError, saying what was tried, when no context can be made,
// or for a max_brick_size of 1 or less than 0.
// render() may be called from any thread; calls are serialised, and the context is current on
// the calling thread only during the call.
// It uploads each volume once and keeps it while the (data pointer, dims, type) stay the same:
// a caller that rewrites a volume's voxels in place must render a new Volume.
// FrameStats::renderer is "GL_RENDERER string, OpenGL GL_VERSION (EGL platform)".
std::unique_ptr<Renderer> make_gl_renderer(const GlOptions& options = {});

}  // namespace isocast
