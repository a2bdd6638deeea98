// The volume model: a 3-D grid of scalars kept in the type the file stores, with its geometry.
//
// World space is patient RAS in millimetres (+x right, +y anterior, +z superior), as NIfTI's.
// Readers of LPS formats (DICOM, NRRD "left-posterior-superior") flip x and y on load.
// A voxel index (i, j, k) maps to world as  origin + direction * (spacing ⊙ (i, j, k)),
// with voxel centres at integer indices and i the fastest axis in memory.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <functional>
#include <memory>
#include <mutex>
#include <string>

#include "isocast/math.h"

namespace isocast {

enum class ScalarType : std::uint8_t {
  UInt8,
  Int8,
  UInt16,
  Int16,
  UInt32,
  Int32,
  Float32,
  Float64
};

std::size_t scalar_size(ScalarType type);
const char* scalar_name(ScalarType type);  // "uint8", "int16", "float32", ...

using Dims = std::array<std::int64_t, 3>;

struct Geometry {
  Vec3 spacing{1, 1, 1};  // mm between voxel centres along each index axis, all > 0
  Vec3 origin{0, 0, 0};   // world position of voxel (0, 0, 0)
  Mat3 direction;         // unit columns: world direction of index axes i, j, k
};

struct ValueRange {
  double min = 0, max = 0;
};

// A box of voxels of a grid: `size` voxels per axis from voxel `origin`.
struct VoxelBox {
  Dims origin{0, 0, 0};
  Dims size{0, 0, 0};
  friend bool operator==(const VoxelBox&, const VoxelBox&) = default;
};

// Checks that `box` is non-empty and lies inside a grid of `full` voxels (InputError naming
// `what` otherwise).
void check_voxel_box(const VoxelBox& box, const Dims& full, const std::string& what);

// Data derived from a volume's voxels (its value range, a renderer's min-max pyramid), kept as
// long as the voxels: copies of a Volume share it, and it is released with the last of them.
// Entries are made on first use and never change, so a caller that rewrites voxels in place
// must call Volume::modified() (or render a new Volume).
class VolumeCache {
 public:
  // The entry `key` as a T, made by make() the first time; thread-safe.
  template <class T>
  std::shared_ptr<const T> get(const std::string& key, const std::function<T()>& make) {
    std::lock_guard<std::mutex> lock(mutex_);
    std::shared_ptr<const void>& entry = entries_[key];
    if (!entry) entry = std::make_shared<const T>(make());
    return std::static_pointer_cast<const T>(entry);
  }

 private:
  std::mutex mutex_;
  std::map<std::string, std::shared_ptr<const void>> entries_;
};

class Volume {
 public:
  Volume() = default;

  // A zero-filled volume owning its memory. Throws InputError on zero, negative or overflowing
  // dimensions (`what` names the source for the message).
  static Volume allocate(Dims dims, ScalarType type, const std::string& what = "volume");

  // Wraps memory owned elsewhere (niftilib's buffer, a numpy array). `owner` keeps it alive.
  static Volume wrap(Dims dims, ScalarType type, void* data, std::shared_ptr<void> owner);

  // Checks dims > 0 and that the voxel count and byte size fit in 64 bits; returns the byte size.
  static std::size_t checked_byte_size(Dims dims, ScalarType type, const std::string& what);

  const Dims& dims() const { return dims_; }
  ScalarType type() const { return type_; }
  std::size_t voxel_count() const {
    return static_cast<std::size_t>(dims_[0] * dims_[1] * dims_[2]);
  }
  std::size_t byte_size() const { return voxel_count() * scalar_size(type_); }
  bool empty() const { return data_ == nullptr; }

  const void* data() const { return data_; }
  void* data() { return data_; }
  template <class T>
  const T* as() const {
    return static_cast<const T*>(data_);
  }
  template <class T>
  T* as() {
    return static_cast<T*>(data_);
  }

  // A brick of a larger volume (distributed rendering, isocast/distributed.h): these voxels
  // are the box `window()` of a grid of `full_dims()` voxels, and the geometry is the whole
  // grid's (its voxel (0, 0, 0) at the origin), so that index space is the whole volume's.
  // A volume that is not a brick is its own window.
  bool is_brick() const { return full_dims_ != dims_; }
  const VoxelBox& window() const { return window_; }
  Dims full_dims() const { return full_dims_; }
  // Makes these voxels the box `window` (size: dims()) of a grid of `full` voxels.
  void set_window(const VoxelBox& window, const Dims& full);

  const Geometry& geometry() const { return geometry_; }
  void set_geometry(const Geometry& g);  // validates spacing > 0 and a non-singular direction

  // Generic, slow accessor for tests and tools; renderers use typed samplers.
  double value(std::int64_t i, std::int64_t j, std::int64_t k) const;

  // Range of the stored values, computed once and cached.
  ValueRange range() const;

  // What has been derived from the voxels (VolumeCache). Its identity is the voxels': a
  // renderer that keeps per-volume data elsewhere (GPU textures) keys it by a weak_ptr to it.
  VolumeCache& cache() const { return *cache_; }
  std::weak_ptr<const VolumeCache> cache_identity() const { return cache_; }
  // The voxels were rewritten in place: forget what was derived from them.
  void modified() { cache_ = std::make_shared<VolumeCache>(); }

  // index -> world and back (see the header comment).
  Mat3 index_to_world() const;  // direction * diag(spacing)
  Vec3 to_world(Vec3 index) const;
  Vec3 to_index(Vec3 world) const;
  // World-space bounding box of the voxel centres (of the whole grid for a brick).
  void world_bounds(Vec3& lo, Vec3& hi) const;

  std::string source;  // file or built-in name, for messages and stats
  // What the file says about itself beyond the voxels, for `isocast info` and tools: keys are
  // "FORMAT.name", e.g. "dicom.series_uid", "dicom.modality". Empty for most formats.
  std::map<std::string, std::string> metadata;

 private:
  Dims dims_{0, 0, 0};
  VoxelBox window_;    // {0, dims_} unless a brick
  Dims full_dims_{0, 0, 0};
  ScalarType type_ = ScalarType::UInt8;
  void* data_ = nullptr;
  std::shared_ptr<void> owner_;
  Geometry geometry_;
  std::shared_ptr<VolumeCache> cache_ = std::make_shared<VolumeCache>();
};

// Calls f(const T* data) with the volume's data as its stored C++ type.
template <class F>
decltype(auto) visit_scalar(const Volume& v, F&& f) {
  switch (v.type()) {
    case ScalarType::UInt8:
      return f(v.as<std::uint8_t>());
    case ScalarType::Int8:
      return f(v.as<std::int8_t>());
    case ScalarType::UInt16:
      return f(v.as<std::uint16_t>());
    case ScalarType::Int16:
      return f(v.as<std::int16_t>());
    case ScalarType::UInt32:
      return f(v.as<std::uint32_t>());
    case ScalarType::Int32:
      return f(v.as<std::int32_t>());
    case ScalarType::Float32:
      return f(v.as<float>());
    case ScalarType::Float64:
      return f(v.as<double>());
  }
  return f(v.as<std::uint8_t>());
}

}  // namespace isocast
