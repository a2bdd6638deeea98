// The memory of images. A frame's images are as large as the frame and written in full, and
// frames come one after another at the same size (the viewer, a sequence, the bench, a script's
// loop): freed images of 128 KiB and more (where glibc maps each allocation afresh) are kept a
// while and given to the next image of the same size, whose pages are then mapped already. On
// this machine a 1024x1024 frame's fresh pages in 4 KiB pages cost 21-29 ms of its first frame;
// a fresh image of a megabyte and more is mapped in huge pages (src/core/large_blocks.h), where
// they cost 0.4-1.3 ms (docs/design.md).
#pragma once

#include <cstddef>
#include <new>

namespace isocast {

// Memory of at least `bytes`, aligned for any image type, not cleared; released by
// release_image_memory with the same size. Throws std::bad_alloc when there is none.
void* allocate_image_memory(std::size_t bytes);
void release_image_memory(void* p, std::size_t bytes) noexcept;

template <class T>
struct ImageAllocator {
  using value_type = T;
  ImageAllocator() = default;
  template <class U>
  ImageAllocator(const ImageAllocator<U>&) noexcept {}
  T* allocate(std::size_t n) {
    if (n > std::size_t(-1) / sizeof(T)) throw std::bad_array_new_length();
    return static_cast<T*>(allocate_image_memory(n * sizeof(T)));
  }
  void deallocate(T* p, std::size_t n) noexcept { release_image_memory(p, n * sizeof(T)); }
  template <class U>
  bool operator==(const ImageAllocator<U>&) const noexcept {
    return true;
  }
};

}  // namespace isocast
