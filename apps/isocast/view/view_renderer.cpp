#include "view_renderer.h"

#include "backend.h"
#ifdef ISOCAST_HAS_GL
#include "isocast/gl.h"
#endif

namespace isocast::cli {
namespace {

std::string cpu_note(const std::string& backend) {
  if (backend != "auto") return "";
#ifdef ISOCAST_HAS_GL
  std::string why;
  if (gl_available(&why)) return "";
  return "the GL backend is unavailable (" + why + "); rendering on the CPU reference";
#else
  return "built without the GL backend; rendering on the CPU reference";
#endif
}

}  // namespace

ViewRenderer::ViewRenderer(const std::string& backend)
    : renderer_(make_backend(backend)), adaptive_(*renderer_), note_(cpu_note(backend)) {}

ViewFrame ViewRenderer::render(const Volume& volume, const SavedView& view, Overlay overlay) {
  const Camera camera = make_orbit_camera(volume, view.camera);
  RenderSettings rs;
  rs.surfaces = view.surfaces;
  rs.method = view.method;
  rs.growth = view.growth;
  ViewFrame out;
  if (view.method == Method::TwoPass && view.n == 0) {
    out.frame = adaptive_.render(volume, camera, rs);
  } else {
    rs.n = view.n == 0 ? adaptive_.controller().n() : view.n;
    out.frame = renderer_->render(volume, camera, rs);
  }
  if (overlay == Overlay::Difference) {
    rs.method = Method::Baseline;
    out.baseline =
        view.method == Method::Baseline ? out.frame : renderer_->render(volume, camera, rs);
    out.fidelity = compare_frames(out.frame, *out.baseline, out.frame.stats.step);
  }
  out.picture = overlay_image(out.frame, out.baseline ? &*out.baseline : nullptr, overlay);
  return out;
}

}  // namespace isocast::cli
