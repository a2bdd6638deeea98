#include "core/frame_params.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "isocast/distributed.h"

namespace isocast {

// The layouts std140 / std430 give the contract's structs in GLSL.
using shader::AuxTexel;
using shader::FrameParams;
static_assert(sizeof(shader::vec4) == 16 && sizeof(shader::ivec4) == 16);
static_assert(offsetof(FrameParams, eye) == 0);
static_assert(offsetof(FrameParams, world_forward) == 64);
static_assert(offsetof(FrameParams, screen) == 112);
static_assert(offsetof(FrameParams, box_hi) == 128);
static_assert(offsetof(FrameParams, normal_row0) == 144);
static_assert(offsetof(FrameParams, shading) == 192);
static_assert(offsetof(FrameParams, iso) == 224);
static_assert(offsetof(FrameParams, color) == 224 + 16 * ISOCAST_MAX_SURFACES);
static_assert(offsetof(FrameParams, dims) == 224 + 32 * ISOCAST_MAX_SURFACES);
static_assert(offsetof(FrameParams, image) == 256 + 32 * ISOCAST_MAX_SURFACES);
static_assert(offsetof(FrameParams, bricks) == 272 + 32 * ISOCAST_MAX_SURFACES);
static_assert(offsetof(FrameParams, brick_stride) == 288 + 32 * ISOCAST_MAX_SURFACES);
static_assert(offsetof(FrameParams, skip) == 304 + 32 * ISOCAST_MAX_SURFACES);
static_assert(offsetof(FrameParams, skip_grid) == 320 + 32 * ISOCAST_MAX_SURFACES);
static_assert(offsetof(FrameParams, beam) == 336 + 32 * ISOCAST_MAX_SURFACES + 16 * ISOCAST_MAX_LEVELS);
static_assert(offsetof(FrameParams, window) == 352 + 32 * ISOCAST_MAX_SURFACES + 16 * ISOCAST_MAX_LEVELS);
static_assert(offsetof(FrameParams, region_hi) == 432 + 32 * ISOCAST_MAX_SURFACES + 16 * ISOCAST_MAX_LEVELS);
static_assert(offsetof(FrameParams, mode) == 448 + 32 * ISOCAST_MAX_SURFACES + 16 * ISOCAST_MAX_LEVELS);
static_assert(sizeof(FrameParams) == 464 + 32 * ISOCAST_MAX_SURFACES + 16 * ISOCAST_MAX_LEVELS);
static_assert(offsetof(AuxTexel, depth) == 0 && offsetof(AuxTexel, color) == 4);
static_assert(offsetof(AuxTexel, header) == 8 && offsetof(AuxTexel, crossings) == 16);
static_assert(offsetof(AuxTexel, beam) == 16 + 4 * ISOCAST_MAX_CROSSINGS);
static_assert(sizeof(AuxTexel) == 20 + 4 * ISOCAST_MAX_CROSSINGS);
static_assert(ISOCAST_MAX_SURFACES <= 15 && ISOCAST_MAX_CROSSINGS <= 15, "4-bit header fields");
static_assert(ISOCAST_MAX_SURFACES <= (1 << (32 - ISOCAST_CROSSING_SURFACE_SHIFT)),
              "the surface must fit a packed crossing");
// The public mirrors of the contract.
static_assert(kMaxSurfaces == ISOCAST_MAX_SURFACES && kMinN == ISOCAST_MIN_N &&
              kMaxN == ISOCAST_MAX_N && kMaxImageSide == ISOCAST_MAX_IMAGE_SIDE &&
              kMaxRefineIterations == ISOCAST_MAX_REFINE);
static_assert(ISOCAST_CLASS_TRACED == int(PixelClass::Traced) &&
              ISOCAST_CLASS_CULLED == int(PixelClass::Culled) &&
              ISOCAST_CLASS_INNER == int(PixelClass::Inner) &&
              ISOCAST_CLASS_OUTLINE == int(PixelClass::Outline) &&
              ISOCAST_CLASS_LAYER_CHANGE == int(PixelClass::LayerChange) &&
              ISOCAST_CLASS_COUNT == kPixelClassCount);

namespace {

shader::vec4 v4(Vec3 v, double w = 0) {
  return {float(v.x), float(v.y), float(v.z), float(w)};
}

}  // namespace

namespace {

// The frame's distributed fields (FrameParams::window .. region_hi): the voxels held and the
// rays' part, or the whole volume.
void set_part_params(FrameParams& p, const Volume& volume, const RenderSettings& settings,
                     double step) {
  const VoxelBox& w = volume.window();
  p.window = {std::int32_t(w.origin[0]), std::int32_t(w.origin[1]), std::int32_t(w.origin[2]),
              settings.part ? 1 : 0};
  p.window_dims = {std::int32_t(w.size[0]), std::int32_t(w.size[1]), std::int32_t(w.size[2]), 0};
  constexpr float kFar = 3.0e38f;  // an infinite bound, finite for the kernels' arithmetic
  p.own_lo = shader::vec4(-kFar);
  p.own_hi = shader::vec4(kFar);
  p.region_lo = shader::vec4(0);
  p.region_hi = p.box_hi;
  if (!settings.part) return;
  // The part's planes are voxel planes, exact in float; its samples lie within a sample's
  // move of them (lattice_margin), and a voxel more covers the rounding.
  const Vec3 m = lattice_margin(volume, step);
  for (int a = 0; a < 3; ++a) {
    const double lo = settings.part->lo[a], hi = settings.part->hi[a];
    p.own_lo[a] = std::isfinite(lo) ? float(lo) : -kFar;
    p.own_hi[a] = std::isfinite(hi) ? float(hi) : kFar;
    p.region_lo[a] = std::isfinite(lo) ? float(std::max(0.0, lo - m[a] - 1)) : 0.0f;
    p.region_hi[a] =
        std::isfinite(hi) ? float(std::min(double(p.box_hi[a]), hi + m[a] + 1)) : p.box_hi[a];
  }
}

}  // namespace

int aux_extent(int pixels, int n) {
  return (pixels - 1) / n + 1 + ((pixels - 1) % n != 0);
}

FrameParams make_frame_params(const Volume& volume, const Camera& camera,
                              const RenderSettings& settings, double value_scale) {
  validate_settings(volume, camera, settings);
  const double h = resolve_step(volume, settings);
  const Mat3 w2i = inverse(volume.index_to_world());
  const Vec3 origin = volume.geometry().origin;
  const Dims d = volume.full_dims();  // a brick's rays are the whole volume's

  FrameParams p;
  const double aspect = double(camera.width) / double(camera.height);
  const double hh = camera.half_height;
  // Camera::ray: sx = (2 (px + 0.5) / width - 1) hh aspect, sy = (1 - 2 (py + 0.5) / height) hh.
  p.screen = {float(2 * hh * aspect / camera.width), float(-hh * aspect),
              float(-2 * hh / camera.height), float(hh)};
  p.eye = v4(w2i * (camera.eye - origin));
  p.forward = v4(w2i * camera.forward);
  p.right = v4(w2i * camera.right);
  p.up = v4(w2i * camera.up);
  p.world_forward = v4(camera.forward);
  p.world_right = v4(camera.right);
  p.world_up = v4(camera.up);
  p.box_hi = {float(d[0] - 1), float(d[1] - 1), float(d[2] - 1), float(h)};
  const Mat3 nm = transpose(w2i);
  p.normal_row0 = {float(nm.m[0]), float(nm.m[1]), float(nm.m[2]), 0};
  p.normal_row1 = {float(nm.m[3]), float(nm.m[4]), float(nm.m[5]), 0};
  p.normal_row2 = {float(nm.m[6]), float(nm.m[7]), float(nm.m[8]), 0};
  const Shading& sh = settings.shading;
  p.shading = {sh.ambient, sh.diffuse, sh.specular, sh.shininess};
  const Rgba& bg = settings.background;
  p.background = {bg.r, bg.g, bg.b, bg.a};
  const int count = int(settings.surfaces.size());
  for (int s = 0; s < ISOCAST_MAX_SURFACES; ++s) {
    p.iso[s] = shader::vec4(0);
    p.color[s] = shader::vec4(0);
  }
  for (int s = 0; s < count; ++s) {
    const Surface& surf = settings.surfaces[s];
    // The isovalue rounded to float, in data units; the filtered path's samples are
    // normalized, so its isovalue is divided by the same scale.
    const float iso = float(surf.value);
    p.iso[s] = {value_scale == 1 ? iso : float(double(iso) / value_scale), iso, 0, 0};
    p.color[s] = {surf.color.r, surf.color.g, surf.color.b, surf.color.a};
  }
  p.dims = {std::int32_t(d[0]), std::int32_t(d[1]), std::int32_t(d[2]), count};
  const int n = settings.method == Method::TwoPass ? settings.n : 1;
  p.config = {settings.refine_iterations, camera.orthographic ? 1 : 0, n, settings.cull_footprint};
  p.image = {camera.width, camera.height, aux_extent(camera.width, n),
             aux_extent(camera.height, n)};
  p.skip = shader::ivec4(0);  // off until a backend sets its pyramid (set_skip_params)
  for (int l = 0; l < ISOCAST_MAX_LEVELS; ++l) p.skip_grid[l] = shader::ivec4(0);
  p.skip_offset = shader::ivec4(0);
  // Every sample of every ray lies in the volume's bounding sphere (centre c, radius r), at a
  // distance t from its ray's origin within [|c - eye| - r, |c - eye| + r] (perspective), or
  // within the sphere's extent along the view (orthographic); widened for rounding.
  Vec3 lo, hi;
  volume.world_bounds(lo, hi);
  const Vec3 centre = (lo + hi) * 0.5;
  const double radius = 0.5 * length(hi - lo);
  const double along =
      camera.orthographic ? dot(centre - camera.eye, camera.forward) : length(centre - camera.eye);
  const double slack = 1e-5 * (std::abs(along) + radius) + 1e-3;
  p.beam = {float(std::max(0.0, along - radius - slack)), float(along + radius + slack),
            settings.method == Method::TwoPass && settings.certify ? 1.0f : 0.0f, 0};
  const Dims& held = volume.dims();
  p.bricks = {1, 1, 1, 0};
  p.brick_stride = {std::int32_t(held[0]), std::int32_t(held[1]), std::int32_t(held[2]), 0};
  set_part_params(p, volume, settings, h);
  p.mode = {settings.intersect == Intersect::Exact ? 1 : 0, 0, 0, 0};
  return p;
}

}  // namespace isocast
