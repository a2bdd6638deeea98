#include "isocast/volume.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <new>
#include <type_traits>

#include "core/large_blocks.h"
#include "core/voxel_pool.h"
#include "isocast/error.h"

namespace isocast {

std::size_t scalar_size(ScalarType type) {
  switch (type) {
    case ScalarType::UInt8:
    case ScalarType::Int8:
      return 1;
    case ScalarType::UInt16:
    case ScalarType::Int16:
      return 2;
    case ScalarType::UInt32:
    case ScalarType::Int32:
    case ScalarType::Float32:
      return 4;
    case ScalarType::Float64:
      return 8;
  }
  return 1;
}

const char* scalar_name(ScalarType type) {
  switch (type) {
    case ScalarType::UInt8:
      return "uint8";
    case ScalarType::Int8:
      return "int8";
    case ScalarType::UInt16:
      return "uint16";
    case ScalarType::Int16:
      return "int16";
    case ScalarType::UInt32:
      return "uint32";
    case ScalarType::Int32:
      return "int32";
    case ScalarType::Float32:
      return "float32";
    case ScalarType::Float64:
      return "float64";
  }
  return "?";
}

std::size_t Volume::checked_byte_size(Dims dims, ScalarType type, const std::string& what) {
  for (int a = 0; a < 3; ++a) {
    if (dims[a] <= 0)
      throw InputError(what + ": dimension " + std::to_string(a) + " is " +
                       std::to_string(dims[a]) + "; every dimension must be at least 1");
  }
  const auto limit = std::numeric_limits<std::int64_t>::max() / std::int64_t(scalar_size(type));
  std::int64_t count = 1;
  for (int a = 0; a < 3; ++a) {
    if (dims[a] > limit / count)
      throw InputError(what + ": dimensions " + std::to_string(dims[0]) + "x" +
                       std::to_string(dims[1]) + "x" + std::to_string(dims[2]) +
                       " overflow a 64-bit size");
    count *= dims[a];
  }
  return std::size_t(count) * scalar_size(type);
}

namespace {
thread_local VoxelPool* current_pool = nullptr;  // VoxelPool::Use
}  // namespace

VoxelPool::~VoxelPool() { set_keep(0); }

std::size_t VoxelPool::kept() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return kept_.size();
}

void VoxelPool::set_keep(std::size_t keep) {
  std::lock_guard<std::mutex> lock(mutex_);
  keep_ = keep;
  while (kept_.size() > keep) {
    release_large_block(kept_.back(), bytes_);
    kept_.pop_back();
  }
}

std::uint64_t VoxelPool::reused() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return reused_;
}

void* VoxelPool::take() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (kept_.empty()) return nullptr;
  void* p = kept_.back();
  kept_.pop_back();
  ++reused_;
  return p;
}

void VoxelPool::give(void* p) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (kept_.size() < keep_) {
      kept_.push_back(p);
      return;
    }
  }
  release_large_block(p, bytes_);
}

VoxelPool::Use::Use(std::shared_ptr<VoxelPool> pool) : pool_(std::move(pool)) {
  current_pool = pool_.get();
}

// The pool lives on in the Volumes it handed out; this thread stops drawing on it.
VoxelPool::Use::~Use() { current_pool = nullptr; }

Volume Volume::allocate(Dims dims, ScalarType type, const std::string& what) {
  const std::size_t bytes = checked_byte_size(dims, type, what);
  VoxelPool* pool = current_pool && current_pool->bytes() == bytes ? current_pool : nullptr;
  void* p = pool ? pool->take() : nullptr;
  if (p) {
    std::memset(p, 0, bytes);  // into pages already mapped
  } else {
    try {
      p = allocate_large_block(bytes);
    } catch (const std::bad_alloc&) {
      throw InputError(what + ": cannot allocate " + std::to_string(bytes) +
                       " bytes for the voxels");
    }
  }
  std::shared_ptr<void> owner =
      pool ? std::shared_ptr<void>(p, [keep = pool->shared_from_this()](void* q) { keep->give(q); })
           : std::shared_ptr<void>(p, [bytes](void* q) { release_large_block(q, bytes); });
  Volume v = wrap(dims, type, p, std::move(owner));
  v.source = what;
  return v;
}

Volume Volume::wrap(Dims dims, ScalarType type, void* data, std::shared_ptr<void> owner) {
  Volume v;
  v.dims_ = dims;
  v.window_ = {{0, 0, 0}, dims};
  v.full_dims_ = dims;
  v.type_ = type;
  v.data_ = data;
  v.owner_ = std::move(owner);
  return v;
}

void check_voxel_box(const VoxelBox& box, const Dims& full, const std::string& what) {
  for (int a = 0; a < 3; ++a)
    if (box.size[a] < 1 || box.origin[a] < 0 || box.origin[a] > full[a] - box.size[a])
      throw InputError(what + ": the box of " + std::to_string(box.size[0]) + "x" +
                       std::to_string(box.size[1]) + "x" + std::to_string(box.size[2]) +
                       " voxels at (" + std::to_string(box.origin[0]) + ", " +
                       std::to_string(box.origin[1]) + ", " + std::to_string(box.origin[2]) +
                       ") is not inside the volume's " + std::to_string(full[0]) + "x" +
                       std::to_string(full[1]) + "x" + std::to_string(full[2]));
}

void Volume::set_window(const VoxelBox& window, const Dims& full) {
  if (window.size != dims_)
    throw InputError(source + ": a window of " + std::to_string(window.size[0]) + "x" +
                     std::to_string(window.size[1]) + "x" + std::to_string(window.size[2]) +
                     " voxels for a volume of " + std::to_string(dims_[0]) + "x" +
                     std::to_string(dims_[1]) + "x" + std::to_string(dims_[2]));
  check_voxel_box(window, full, source);
  window_ = window;
  full_dims_ = full;
}

void Volume::set_geometry(const Geometry& g) {
  for (int a = 0; a < 3; ++a) {
    if (!(g.spacing[a] > 0) || !std::isfinite(g.spacing[a]))
      throw InputError(source + ": spacing along axis " + std::to_string(a) + " is " +
                       std::to_string(g.spacing[a]) + "; it must be positive");
  }
  if (!(std::abs(determinant(g.direction)) > 1e-6))
    throw InputError(source + ": the orientation (direction cosines) is singular");
  geometry_ = g;
}

double Volume::value(std::int64_t i, std::int64_t j, std::int64_t k) const {
  const std::size_t idx = std::size_t((k * dims_[1] + j) * dims_[0] + i);
  return visit_scalar(*this, [&](const auto* p) { return double(p[idx]); });
}

ValueRange Volume::range() const {
  return *cache().get<ValueRange>("range", [this] {
    return visit_scalar(*this, [&](const auto* p) {
      const std::size_t n = voxel_count();
      if (n == 0) return ValueRange{};
      using T = std::remove_cv_t<std::remove_pointer_t<decltype(p)>>;
      if constexpr (std::is_floating_point_v<T>) {  // NaN as minmax_element orders it
        auto [lo, hi] = std::minmax_element(p, p + n);
        return ValueRange{double(*lo), double(*hi)};
      } else {  // a loop the compiler vectorises: minmax_element's iterators keep it scalar
        T lo = p[0], hi = p[0];
        for (std::size_t i = 1; i < n; ++i) {
          lo = std::min(lo, p[i]);
          hi = std::max(hi, p[i]);
        }
        return ValueRange{double(lo), double(hi)};
      }
    });
  });
}

Mat3 Volume::index_to_world() const {
  Mat3 s;
  s.m = {geometry_.spacing.x, 0, 0, 0, geometry_.spacing.y, 0, 0, 0, geometry_.spacing.z};
  return geometry_.direction * s;
}

Vec3 Volume::to_world(Vec3 index) const {
  return geometry_.origin + index_to_world() * index;
}

Vec3 Volume::to_index(Vec3 world) const {
  return inverse(index_to_world()) * (world - geometry_.origin);
}

void Volume::world_bounds(Vec3& lo, Vec3& hi) const {
  lo = {1e300, 1e300, 1e300};
  hi = {-1e300, -1e300, -1e300};
  for (int c = 0; c < 8; ++c) {
    Vec3 idx{(c & 1) ? double(full_dims_[0] - 1) : 0.0,
             (c & 2) ? double(full_dims_[1] - 1) : 0.0, (c & 4) ? double(full_dims_[2] - 1) : 0.0};
    Vec3 w = to_world(idx);
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], w[a]);
      hi[a] = std::max(hi[a], w[a]);
    }
  }
}

}  // namespace isocast
