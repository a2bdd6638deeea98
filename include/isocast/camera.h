// The orbit camera. The same parameters give the same rays on every backend: a backend asks the
// Camera for its eye and basis and builds rays with the formula in `Camera::ray`.
#pragma once

#include <optional>
#include <string>

#include "isocast/math.h"
#include "isocast/volume.h"

namespace isocast {

// Anatomical viewpoints in RAS world: `anterior` puts the viewer in front of the face.
enum class ViewPreset { Anterior, Posterior, Left, Right, Superior, Inferior };
std::optional<ViewPreset> parse_view_preset(const std::string& name);

struct CameraParams {
  // The viewer orbits the volume's centre. Azimuth turns about the superior axis (+z):
  // 0 = anterior (viewer at +y), 90 = the patient's left (-x), 180 = posterior.
  double azimuth_deg = 0;
  double elevation_deg = 0;  // towards superior; +90 looks down from above, anterior at the top
  double zoom = 1;           // image magnification; 1 frames the volume's bounding sphere
  double fov_deg = 30;       // vertical field of view (perspective)
  bool orthographic = false;
  int width = 512, height = 512;

  void apply(ViewPreset preset);  // sets azimuth and elevation
};

struct Camera {
  Vec3 eye, forward, right, up;  // world; forward, right, up orthonormal
  double half_height = 0;        // tan(fov/2)/zoom (perspective) or world half-height (ortho)
  bool orthographic = false;
  int width = 0, height = 0;

  // Ray through the centre of pixel (px, py); row 0 is the top. Works for pixels outside the
  // image too (the two-pass T grid may reach one texel past the edge). Inline: the CPU builds
  // every pixel's ray with it.
  void ray(double px, double py, Vec3& origin, Vec3& direction) const {
    const double aspect = double(width) / double(height);
    const double sx = (2 * (px + 0.5) / width - 1) * half_height * aspect;
    const double sy = (1 - 2 * (py + 0.5) / height) * half_height;
    if (orthographic) {
      origin = eye + right * sx + up * sy;
      direction = forward;
    } else {
      origin = eye;
      direction = normalize(forward + right * sx + up * sy);
    }
  }
};

// Frames the volume: the bounding sphere of its voxel centres fills the image height at zoom 1.
Camera make_orbit_camera(const Volume& volume, const CameraParams& params);

}  // namespace isocast
