#include "backend.h"

#include "isocast/error.h"
#ifdef ISOCAST_HAS_GL
#include "isocast/gl.h"
#endif

namespace isocast::cli {

std::unique_ptr<Renderer> make_backend(const std::string& name, int gl_brick_size) {
  if (name == "cpu") return make_cpu_renderer();
  if (name != "gl" && name != "auto")
    throw InputError("--backend " + name + ": expected cpu, gl or auto");
#ifdef ISOCAST_HAS_GL
  std::string why;
  GlOptions options;
  options.max_brick_size = gl_brick_size;
  if (gl_available(&why)) return make_gl_renderer(options);
  if (name == "auto") return make_cpu_renderer();
  throw InputError("--backend gl: " + why + "; use --backend cpu");
#else
  (void)gl_brick_size;
  if (name == "auto") return make_cpu_renderer();
  throw InputError(
      "--backend gl: this isocast was built without the GL backend "
      "(ISOCAST_WITH_GL=OFF); use --backend cpu");
#endif
}

}  // namespace isocast::cli
