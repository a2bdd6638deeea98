// A volume as a 3-D texture in a format fitting its stored type, so no voxel is requantised:
//   uint8 -> R8, int8 -> R8_SNORM, uint16 -> R16, int16 -> R16_SNORM (normalized, so the texture
//   unit can filter them), each with an integer view (R8UI, R8I, R16UI, R16I) through which
//   texelFetch reads the exact stored integers, as the CPU's sampler converts them to float;
//   uint32, int32, float32, float64 -> R32F, converted to float as the CPU sampler does.
// Isovalues stay in data units; the filtered (normalized) path divides them by value_scale().
//
// A volume wider than the brick size (GL_MAX_3D_TEXTURE_SIZE, or less when forced) along any
// axis is split into bricks that overlap by one voxel, so that every trilinear cell lies wholly
// inside one brick, and the bricks are packed side by side into one 3-D texture, the atlas, each
// axis within the limit. A kernel finds a sample's brick by integer division and its place in
// the atlas in a table (shaders/gpu_sampling.glsl): one texture, so no per-sample branch.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "isocast/volume.h"

namespace isocast::gl {

class VolumeTexture {
 public:
  enum class Fetch { UInt, Int, Float };  // what texelFetch on exact() returns

  // Uploads the volume, in bricks of at most `max_brick_size` voxels a side (0: the GL limit;
  // a smaller value forces bricking, for tests). Throws InputError naming the volume, its size
  // and the limit it breaks: bricks beyond what one GL_MAX_3D_TEXTURE_SIZE texture holds, the
  // driver's proxy check, known free memory, or GL_OUT_OF_MEMORY.
  static std::unique_ptr<VolumeTexture> upload(const Volume& volume, int max_brick_size = 0);
  ~VolumeTexture();
  VolumeTexture(const VolumeTexture&) = delete;
  VolumeTexture& operator=(const VolumeTexture&) = delete;

  int brick_count() const { return grid_[0] * grid_[1] * grid_[2]; }
  // Bricks per axis (x fastest in the brick index); brick b of axis a starts at b * stride[a].
  const std::array<int, 3>& brick_grid() const { return grid_; }
  const std::array<int, 3>& brick_stride() const { return stride_; }
  // When bricked: per brick, atlas minus volume coordinates of its voxels, as ivec4 (std430).
  unsigned brick_offsets() const { return offsets_; }
  unsigned exact() const { return view_ ? view_ : texture_; }  // GL_NEAREST, for texelFetch
  unsigned filtered() const { return texture_; }               // GL_LINEAR, normalized
  Fetch fetch() const { return fetch_; }
  // Data units per unit of a filtered sample (255 for R8, 32767 for R16_SNORM, 1 for R32F).
  double value_scale() const { return scale_; }
  std::size_t bytes() const { return bytes_; }

 private:
  VolumeTexture() = default;
  unsigned texture_ = 0, view_ = 0, offsets_ = 0;
  std::array<int, 3> grid_{1, 1, 1}, stride_{1, 1, 1};
  Fetch fetch_ = Fetch::Float;
  double scale_ = 1;
  std::size_t bytes_ = 0;
};

}  // namespace isocast::gl
