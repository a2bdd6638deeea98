// Picks a backend by name for every entry point (the CLI, Python, the viewer, the bench).
#include <algorithm>
#include <cctype>

#include "api/backend_choice.h"
#include "isocast/error.h"
#include "isocast/render.h"

namespace isocast {
namespace detail {

bool is_software_rasterizer(const std::string& gl_renderer, bool software_device) {
  if (software_device) return true;
  std::string r = gl_renderer;
  std::transform(r.begin(), r.end(), r.begin(), [](unsigned char c) { return std::tolower(c); });
  // Mesa's CPU drivers, Google's, and the generic names older Mesa and Windows give theirs.
  for (const char* name : {"llvmpipe", "softpipe", "swrast", "swiftshader", "software rasterizer",
                           "software renderer", "basic render driver"})
    if (r.find(name) != std::string::npos) return true;
  return false;
}

BackendChoice choose_backend(const std::string& name, const GlProbe& gl) {
  if (name == "cpu") return {Backend::Cpu, "asked for the cpu backend"};
  if (name != "gl" && name != "auto")
    throw InputError("backend '" + name + "': expected cpu, gl or auto");
  if (!gl.available) {
    if (name == "gl") throw InputError("backend gl: " + gl.info + "; use the cpu backend");
    return {Backend::Cpu, "auto: no OpenGL 4.5 context (" + gl.info + ")"};
  }
  const bool software = is_software_rasterizer(gl.renderer, gl.software_device);
  const std::string on = gl.renderer + (software ? ", a software rasterizer" : "");
  if (name == "gl") return {Backend::Gl, "asked for the gl backend (" + on + ")"};
  if (software)
    return {Backend::Cpu, "auto: the only OpenGL here is " + on +
                              ", slower than the CPU reference (--backend gl uses it)"};
  return {Backend::Gl, "auto: OpenGL 4.5 on " + on};
}

namespace {

// A chosen backend that says in every frame's stats why it was chosen.
class ChosenRenderer final : public Renderer {
 public:
  ChosenRenderer(std::unique_ptr<Renderer> impl, std::string reason)
      : impl_(std::move(impl)), reason_(std::move(reason)) {}
  Backend backend() const override { return impl_->backend(); }
  Frame render(const Volume& volume, const Camera& camera,
               const RenderSettings& settings) override {
    Frame f = impl_->render(volume, camera, settings);
    f.stats.backend_reason = reason_;
    return f;
  }
  void set_options(const RendererOptions& options) override { impl_->set_options(options); }
  void prefetch(const Volume& next) override { impl_->prefetch(next); }

 private:
  std::unique_ptr<Renderer> impl_;
  std::string reason_;
};

GlProbe probe(const std::string& name) {
  if (name != "gl" && name != "auto") return {};  // no context is made for the CPU (or a typo)
#ifdef ISOCAST_HAS_GL
  return gl_probe();
#else
  return {false, "this isocast was built without the GL backend (ISOCAST_WITH_GL=OFF)", {}, false};
#endif
}

}  // namespace
}  // namespace detail

std::unique_ptr<Renderer> make_renderer(const std::string& backend, const RendererOptions& options,
                                        std::string* why) {
  const detail::BackendChoice choice = detail::choose_backend(backend, detail::probe(backend));
  std::unique_ptr<Renderer> r;
#ifdef ISOCAST_HAS_GL
  if (choice.backend == Backend::Gl) r = make_gl_renderer(options.gl);
#endif
  if (!r) r = make_cpu_renderer(options.cpu);
  if (why) *why = choice.reason;
  return std::make_unique<detail::ChosenRenderer>(std::move(r), choice.reason);
}

}  // namespace isocast
