// Voxel buffers of one size for Volume::allocate to reuse (volume.cpp): StepStream's reading
// thread writes each step into the buffer of a step already drawn.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

namespace isocast {

// On a thread where a Use of the pool lives, Volume::allocate of the pool's size takes a kept
// buffer (zeroed) instead of fresh memory, and gives it back when the Volume's last copy goes
// (kept up to `keep`, else freed). A kept buffer's pages stay mapped, so a step of a series is
// written without a page fault per 4 KiB: 64 MiB of fresh memory cost 69-145 ms in faults
// against 10-23 ms written into a reused buffer (docs/design.md).
class VoxelPool : public std::enable_shared_from_this<VoxelPool> {
 public:
  VoxelPool(std::size_t bytes, std::size_t keep) : bytes_(bytes), keep_(keep) {}
  ~VoxelPool();
  VoxelPool(const VoxelPool&) = delete;
  VoxelPool& operator=(const VoxelPool&) = delete;

  std::size_t bytes() const { return bytes_; }  // of one buffer
  std::size_t kept() const;                     // buffers kept, free for the next allocate
  std::uint64_t reused() const;                 // allocations that took a kept buffer
  void set_keep(std::size_t keep);              // keeps at most `keep`, freeing the rest
  void* take();                                 // a kept buffer, or nullptr
  void give(void* p);                           // back from a Volume's last copy

  // While it lives, Volume::allocate on this thread draws on `pool` (one pool a thread).
  class Use {
   public:
    explicit Use(std::shared_ptr<VoxelPool> pool);
    ~Use();
    Use(const Use&) = delete;
    Use& operator=(const Use&) = delete;

   private:
    std::shared_ptr<VoxelPool> pool_;
  };

 private:
  std::size_t bytes_, keep_;
  mutable std::mutex mutex_;
  std::vector<void*> kept_;
  std::uint64_t reused_ = 0;
};

}  // namespace isocast
