// Procedural volumes with known answers, for tests and for `--volume builtin:NAME`, so that the
// CLI works with no data at all. Each is float32 with unit spacing, centred on the world origin.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "isocast/render.h"
#include "isocast/volume.h"

namespace isocast {

struct BuiltinVolume {
  Volume volume;
  std::vector<Surface> surfaces;  // sensible default isosurfaces
  std::string description;
  // Analytic ground truth where one exists (world mm). Sphere: the isosurface is exactly the
  // sphere |x - center| = radius (the field is its signed distance).
  Vec3 sphere_center;
  double sphere_radius = 0;
  // The thinnest feature's radius (filaments, blobs): the scale below which a coarse sampling
  // of the image can miss it.
  double min_feature_radius = 0;
  // Filaments and blobs: each feature as a capsule (blobs have a == b), in world mm.
  struct Capsule {
    Vec3 a, b;
    double radius = 0;
  };
  std::vector<Capsule> features;
};

// sphere, torus, shells, filaments, blobs, noise, ribs: the still ones.
const std::vector<std::string>& builtin_names();
// metaballs, balloon: the ones that change with `time` (time series, builtin_series()).
const std::vector<std::string>& moving_builtin_names();
inline constexpr int kMaxBuiltinSize = 1024;         // voxels per axis of a whole built-in
inline constexpr int kMaxBuiltinBrickedSize = 2048;  // of one made brick by brick
// `size` voxels along each axis. Throws InputError for an unknown name (listing the known ones).
// `time` animates the volumes that move (one period, or the growth, is time 0..1); the others
// ignore it.
// `region`: make only that box of the voxels, a brick (Volume::window()) of the size^3 volume
// for distributed rendering, which never exists whole.
BuiltinVolume make_builtin(const std::string& name, int size = 128, double time = 0,
                           const std::optional<VoxelBox>& region = std::nullopt);

}  // namespace isocast
