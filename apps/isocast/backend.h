// Picks the rendering backend for the CLI by name.
#pragma once

#include <memory>
#include <string>

#include "isocast/render.h"

namespace isocast::cli {

// "cpu": the reference backend. "gl": OpenGL 4.5 through EGL; without a usable context an
// InputError says what was tried and suggests --backend cpu. "auto": gl when a context can be
// made (and the build has GL), else cpu. `gl_brick_size` is GlOptions::max_brick_size.
std::unique_ptr<Renderer> make_backend(const std::string& name, int gl_brick_size = 0);

}  // namespace isocast::cli
