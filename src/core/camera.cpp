#include "isocast/camera.h"

#include <numbers>

namespace isocast {

std::optional<ViewPreset> parse_view_preset(const std::string& name) {
  if (name == "anterior") return ViewPreset::Anterior;
  if (name == "posterior") return ViewPreset::Posterior;
  if (name == "left") return ViewPreset::Left;
  if (name == "right") return ViewPreset::Right;
  if (name == "superior") return ViewPreset::Superior;
  if (name == "inferior") return ViewPreset::Inferior;
  return std::nullopt;
}

void CameraParams::apply(ViewPreset preset) {
  switch (preset) {
    case ViewPreset::Anterior:
      azimuth_deg = 0, elevation_deg = 0;
      break;
    case ViewPreset::Posterior:
      azimuth_deg = 180, elevation_deg = 0;
      break;
    case ViewPreset::Left:
      azimuth_deg = 90, elevation_deg = 0;
      break;
    case ViewPreset::Right:
      azimuth_deg = -90, elevation_deg = 0;
      break;
    // From above and below, anterior is at the top of the image.
    case ViewPreset::Superior:
      azimuth_deg = 180, elevation_deg = 90;
      break;
    case ViewPreset::Inferior:
      azimuth_deg = 0, elevation_deg = -90;
      break;
  }
}

Camera make_orbit_camera(const Volume& volume, const CameraParams& p) {
  Vec3 lo, hi;
  volume.world_bounds(lo, hi);
  const Vec3 center = (lo + hi) * 0.5;
  const double radius = std::max(length(hi - lo) * 0.5, 1e-6);

  const double a = p.azimuth_deg * std::numbers::pi / 180;
  const double e = p.elevation_deg * std::numbers::pi / 180;
  const Vec3 horizontal{-std::sin(a), std::cos(a), 0};  // viewer's side, in the axial plane
  const Vec3 superior{0, 0, 1};
  const Vec3 to_eye = horizontal * std::cos(e) + superior * std::sin(e);

  const double half_fov = p.fov_deg * std::numbers::pi / 360;
  Camera c;
  c.orthographic = p.orthographic;
  c.width = p.width;
  c.height = p.height;
  // Perspective: the bounding sphere just fits the vertical field of view at zoom 1.
  const double distance = radius / std::sin(half_fov);
  c.eye = center + to_eye * distance;
  c.forward = -to_eye;
  // d(to_eye)/de: continuous over the poles, and superior-up at elevation 0.
  c.up = superior * std::cos(e) - horizontal * std::sin(e);
  c.right = cross(c.forward, c.up);
  c.half_height = p.orthographic ? radius / p.zoom : std::tan(half_fov) / p.zoom;
  return c;
}

}  // namespace isocast
