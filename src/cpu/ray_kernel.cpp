#include "cpu/ray_kernel.h"

#include <limits>

#include "isocast/error.h"

namespace isocast::cpu {

FrameSetup make_frame_setup(const Volume& volume, const Camera& camera,
                            const RenderSettings& settings) {
  if (settings.surfaces.empty()) throw InputError("no isosurface given (use --iso VALUE)");
  if (int(settings.surfaces.size()) > kMaxSurfaces)
    throw InputError("at most " + std::to_string(kMaxSurfaces) + " isosurfaces, got " +
                     std::to_string(settings.surfaces.size()));
  if (settings.refine_iterations < 0 || settings.refine_iterations > 30)
    throw InputError("refinement iterations must be within 0..30");
  FrameSetup f;
  f.camera = camera;
  f.world_to_index = inverse(volume.index_to_world());
  f.volume_origin = volume.geometry().origin;
  const Mat3 nm = transpose(f.world_to_index);
  for (int i = 0; i < 9; ++i) f.normal_matrix[i] = float(nm.m[i]);
  for (int a = 0; a < 3; ++a) f.hi[a] = float(volume.dims()[a] - 1);
  f.h = float(resolve_step(volume, settings));
  f.surface_count = int(settings.surfaces.size());
  for (int s = 0; s < f.surface_count; ++s) {
    f.iso[s] = float(settings.surfaces[s].value);
    f.color[s] = settings.surfaces[s].color;
  }
  f.shading = settings.shading;
  f.refine_iterations = settings.refine_iterations;
  f.background = settings.background;
  return f;
}

RayLattice make_ray(const FrameSetup& f, double px, double py) {
  Vec3 origin, dir;
  f.camera.ray(px, py, origin, dir);
  const Vec3 o = f.world_to_index * (origin - f.volume_origin);
  const Vec3 d = f.world_to_index * dir;
  RayLattice r;
  r.o = {float(o.x), float(o.y), float(o.z)};
  r.d = {float(d.x), float(d.y), float(d.z)};
  r.dir_world = {float(dir.x), float(dir.y), float(dir.z)};
  r.h = f.h;
  // Slab test against the box of voxel centres, in float as the GPU does it.
  float t0 = 0, t1 = std::numeric_limits<float>::max();
  const float oo[3] = {r.o.x, r.o.y, r.o.z}, dd[3] = {r.d.x, r.d.y, r.d.z};
  for (int a = 0; a < 3; ++a) {
    if (dd[a] == 0) {
      if (oo[a] < f.lo[a] || oo[a] > f.hi[a]) return r;
      continue;
    }
    const float inv = 1.0f / dd[a];
    float ta = (f.lo[a] - oo[a]) * inv, tb = (f.hi[a] - oo[a]) * inv;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  if (!(t1 >= t0)) return r;
  r.t_in = t0;
  r.count = int((t1 - t0) / r.h) + 1;
  return r;
}

Rgba8 finalize(const RayResult& r, const Rgba& bg) {
  const float rest = (1 - r.a) * bg.a;
  const float a = r.a + rest;
  auto to8 = [&](float premultiplied) {
    const float v = a > 0 ? premultiplied / a : 0;
    return std::uint8_t(std::clamp(v, 0.0f, 1.0f) * 255.0f + 0.5f);
  };
  return {to8(r.r + rest * bg.r), to8(r.g + rest * bg.g), to8(r.b + rest * bg.b),
          std::uint8_t(std::clamp(a, 0.0f, 1.0f) * 255.0f + 0.5f)};
}

}  // namespace isocast::cpu
