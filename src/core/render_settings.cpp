// The rules every backend renders by: which settings are valid, and the step they resolve to.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>

#include "core/frame_params.h"
#include "core/minmax_pyramid.h"
#include "isocast/distributed.h"
#include "isocast/error.h"
#include "isocast/render.h"

namespace isocast {

double resolve_step(const Volume& volume, const RenderSettings& settings) {
  const Vec3& sp = volume.geometry().spacing;
  const double smallest = std::min({sp.x, sp.y, sp.z});
  if (settings.step == 0) return 0.5 * smallest;
  if (!(settings.step > 0) || !std::isfinite(settings.step))
    throw InputError("step " + number_text(settings.step) + ": give a positive number of mm");
  // A step under 1/64 voxel only burns samples; it also bounds the samples a ray can take.
  // The bound is checked as the message states it (number_text's digits), so that the step it
  // names is taken: 0.0149536 for the CT head's 0.9570312 mm, not 0.01495361... alone.
  const std::string bound = number_text(smallest / ISOCAST_MIN_STEP_VOXELS);
  if (settings.step < std::strtod(bound.c_str(), nullptr))
    throw InputError("step " + number_text(settings.step) + ": give at least " + bound +
                     " mm (1/64 of the smallest voxel spacing)");
  return settings.step;
}

bool needs_pyramid(const RenderSettings& s) {
  return s.skip == SkipMode::MinMax || (s.method == Method::TwoPass && s.certify);
}

bool runs_growth(const RenderSettings& s) {
  // Growth marches the lattice front of missed pixels: a sampled search's.
  return s.method == Method::TwoPass && s.growth && !s.certify &&
         s.intersect == Intersect::Sampled;
}

void validate_settings(const Volume& volume, const Camera& camera, const RenderSettings& s) {
  if (volume.empty()) throw InputError("no volume to render");
  if (camera.width < 1 || camera.height < 1 || camera.width > ISOCAST_MAX_IMAGE_SIDE ||
      camera.height > ISOCAST_MAX_IMAGE_SIDE)
    throw InputError("image size " + std::to_string(camera.width) + "x" +
                     std::to_string(camera.height) + " is outside 1..16384");
  if (s.surfaces.empty()) throw InputError("no isosurface given (use --iso VALUE)");
  if (int(s.surfaces.size()) > ISOCAST_MAX_SURFACES)
    throw InputError("at most " + std::to_string(ISOCAST_MAX_SURFACES) + " isosurfaces, got " +
                     std::to_string(s.surfaces.size()));
  for (const Surface& surface : s.surfaces) {
    // A NaN compares false with every voxel: its surface would be empty without a word.
    if (!std::isfinite(surface.value))
      throw InputError("isovalue " + number_text(surface.value) + " is not a finite number");
    const Rgba& c = surface.color;
    if (!std::isfinite(c.r + c.g + c.b + c.a) || !(c.a >= 0 && c.a <= 1))
      throw InputError("the colour of isovalue " + number_text(surface.value) +
                       " is not finite, or its opacity is outside 0..1");
  }
  if (s.refine_iterations < 0 || s.refine_iterations > ISOCAST_MAX_REFINE)
    throw InputError("refinement iterations must be within 0..30, got " +
                     std::to_string(s.refine_iterations));
  if (s.method == Method::TwoPass) {
    if (s.n < ISOCAST_MIN_N || s.n > ISOCAST_MAX_N)
      throw InputError("two-pass n must be within 1..64, got " + std::to_string(s.n));
    if (s.cull_footprint != 2 && s.cull_footprint != 4)
      throw InputError("the culling footprint must be 2 or 4 texels, got " +
                       std::to_string(s.cull_footprint));
  }
  if (needs_pyramid(s)) check_pyramid_cells(s.skip_cells);
  const double h = resolve_step(volume, s);
  // A crossing's lattice index must fit T's 24 bits: bound the samples of any ray by the box
  // diagonal in mm over the step.
  double diagonal = 0;
  const Mat3 i2w = volume.index_to_world();
  for (int a = 0; a < 3; ++a)
    diagonal += length(i2w.column(a) * double(volume.full_dims()[a] - 1));
  if (diagonal / h + 2 > double(ISOCAST_CROSSING_MAX_K))
    throw InputError("step " + number_text(h) + " mm gives rays of more than " +
                     std::to_string(ISOCAST_CROSSING_MAX_K) + " samples");
  // A brick draws only a part of the rays, and only the part its voxels hold.
  if (volume.is_brick() && !s.part)
    throw InputError(volume.source + ": a brick of a volume draws only a part of the rays "
                     "(RenderSettings::part)");
  if (s.part) {
    const VoxelBox need = part_voxels(volume, *s.part, h);
    const VoxelBox& held = volume.window();
    for (int a = 0; a < 3; ++a)
      if (need.origin[a] < held.origin[a] ||
          need.origin[a] + need.size[a] > held.origin[a] + held.size[a])
        throw InputError(volume.source + ": the ray part needs voxels " +
                         std::to_string(need.origin[a]) + ".." +
                         std::to_string(need.origin[a] + need.size[a] - 1) + " along axis " +
                         std::to_string(a) + ", the brick holds " +
                         std::to_string(held.origin[a]) + ".." +
                         std::to_string(held.origin[a] + held.size[a] - 1));
  }
}

}  // namespace isocast
