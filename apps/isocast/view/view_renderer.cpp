#include "view_renderer.h"

#include "volume_source.h"

namespace isocast::cli {

ViewRenderer::ViewRenderer(const std::string& backend)
    : renderer_(open_renderer(backend, {}, &note_)), adaptive_(*renderer_) {}

ViewFrame ViewRenderer::render(const Volume& volume, const SavedView& view, Overlay overlay) {
  const Camera camera = make_orbit_camera(volume, view.camera);
  RenderSettings rs;
  rs.surfaces = view.surfaces;
  rs.method = view.method;
  rs.growth = view.growth;
  rs.skip = view.skip;
  rs.certify = view.certify;
  rs.intersect = view.intersect;
  ViewFrame out;
  if (view.method == Method::TwoPass && view.n == 0) {
    out.frame = adaptive_.render(volume, camera, rs);
  } else {
    rs.n = view.n == 0 ? adaptive_.controller().n() : view.n;
    out.frame = renderer_->render(volume, camera, rs);
  }
  if (overlay == Overlay::Difference) {
    out.baseline.emplace();
    out.frame.stats.comparison =
        compare_with_baselines(*renderer_, volume, camera, rs, out.frame, &*out.baseline);
  }
  out.picture = overlay_image(out.frame, out.baseline ? &*out.baseline : nullptr, overlay);
  return out;
}

}  // namespace isocast::cli
