// Picks a backend by name for every entry point (the CLI, Python, the viewer, the bench).
#include "isocast/error.h"
#include "isocast/render.h"
#ifdef ISOCAST_HAS_GL
#include "isocast/gl.h"
#endif

namespace isocast {

std::unique_ptr<Renderer> make_renderer(const std::string& backend,
                                        const RendererOptions& options, std::string* why) {
  auto say = [&](const std::string& reason) {
    if (why) *why = reason;
  };
  if (backend == "cpu") {
    say("asked for the cpu backend");
    return make_cpu_renderer(options.cpu);
  }
  if (backend != "gl" && backend != "auto")
    throw InputError("backend '" + backend + "': expected cpu, gl or auto");
#ifdef ISOCAST_HAS_GL
  std::string info;
  if (gl_available(&info)) {
    say(backend == "gl" ? "asked for the gl backend" : "auto: OpenGL 4.5 is available");
    return make_gl_renderer(options.gl);
  }
  if (backend == "auto") {
    say("auto: no OpenGL 4.5 context (" + info + ")");
    return make_cpu_renderer(options.cpu);
  }
  throw InputError("backend gl: " + info + "; use the cpu backend");
#else
  if (backend == "auto") {
    say("auto: this isocast was built without the GL backend");
    return make_cpu_renderer(options.cpu);
  }
  throw InputError(
      "backend gl: this isocast was built without the GL backend (ISOCAST_WITH_GL=OFF); use the "
      "cpu backend");
#endif
}

}  // namespace isocast
