// Names and resolved defaults shared by every backend.
#include <algorithm>
#include <cmath>

#include "isocast/error.h"
#include "isocast/render.h"

namespace isocast {

const char* method_name(Method m) {
  return m == Method::Baseline ? "baseline" : "twopass";
}

std::optional<Method> parse_method(const std::string& name) {
  for (Method m : {Method::Baseline, Method::TwoPass})
    if (name == method_name(m)) return m;
  return std::nullopt;
}

const char* pixel_class_name(PixelClass c) {
  switch (c) {
    case PixelClass::Traced:
      return "traced";
    case PixelClass::Culled:
      return "culled";
    case PixelClass::Inner:
      return "inner";
    case PixelClass::Outline:
      return "outline";
    case PixelClass::LayerChange:
      return "layer_change";
    case PixelClass::Count:
      break;
  }
  return "?";
}

void check_render_inputs(const Volume& volume, const Camera& camera) {
  if (volume.empty()) throw InputError("no volume to render");
  if (camera.width < 1 || camera.height < 1 || camera.width > 16384 || camera.height > 16384)
    throw InputError("image size " + std::to_string(camera.width) + "x" +
                     std::to_string(camera.height) + " is outside 1..16384");
}

double resolve_step(const Volume& volume, const RenderSettings& settings) {
  const Vec3& sp = volume.geometry().spacing;
  const double smallest = std::min({sp.x, sp.y, sp.z});
  if (settings.step == 0) return 0.5 * smallest;
  if (!(settings.step > 0) || !std::isfinite(settings.step))
    throw InputError("step must be positive, got " + std::to_string(settings.step));
  // A step under 1/64 voxel only burns samples; it also bounds the samples a ray can take.
  if (settings.step < smallest / 64)
    throw InputError("step " + std::to_string(settings.step) + " mm is under 1/64 voxel (" +
                     std::to_string(smallest / 64) + " mm)");
  return settings.step;
}

}  // namespace isocast
