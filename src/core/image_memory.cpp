#include "isocast/image_memory.h"

#include <mutex>
#include <utility>
#include <vector>

#include "core/large_blocks.h"

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define ISOCAST_ASAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define ISOCAST_ASAN 1
#endif

#ifdef ISOCAST_ASAN
#include <sanitizer/asan_interface.h>
// A kept image is poisoned, so that a read or write through a freed image's pointer is still
// caught as a use after free.
#define ISOCAST_POISON(p, n) ASAN_POISON_MEMORY_REGION(p, n)
#define ISOCAST_UNPOISON(p, n) ASAN_UNPOISON_MEMORY_REGION(p, n)
#else
#define ISOCAST_POISON(p, n) ((void)(p), (void)(n))
#define ISOCAST_UNPOISON(p, n) ((void)(p), (void)(n))
#endif

namespace isocast {

namespace {

// The images freed last, oldest first, that the next images of their size take.
class FreedImages {
 public:
  static constexpr std::size_t kSmallest = std::size_t(128) << 10;
  static constexpr std::size_t kMostBlocks = 16;
  static constexpr std::size_t kMostBytes = std::size_t(256) << 20;

  void* take(std::size_t bytes) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (std::size_t i = blocks_.size(); i-- > 0;)
      if (blocks_[i].first == bytes) {
        void* p = blocks_[i].second;
        blocks_.erase(blocks_.begin() + std::ptrdiff_t(i));
        held_ -= bytes;
        ISOCAST_UNPOISON(p, bytes);
        return p;
      }
    return nullptr;
  }

  void keep(void* p, std::size_t bytes) noexcept {
    if (bytes > kMostBytes) {
      release_large_block(p, bytes);
      return;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    while (!blocks_.empty() && (blocks_.size() >= kMostBlocks || held_ + bytes > kMostBytes)) {
      held_ -= blocks_.front().first;
      ISOCAST_UNPOISON(blocks_.front().second, blocks_.front().first);
      release_large_block(blocks_.front().second, blocks_.front().first);
      blocks_.erase(blocks_.begin());
    }
    ISOCAST_POISON(p, bytes);
    blocks_.emplace_back(bytes, p);
    held_ += bytes;
  }

  FreedImages() { blocks_.reserve(kMostBlocks); }  // so that keep() never allocates

 private:
  std::mutex mutex_;
  std::vector<std::pair<std::size_t, void*>> blocks_;
  std::size_t held_ = 0;
};

// Never destroyed: images freed during the program's exit still find it.
FreedImages& freed_images() {
  static FreedImages* freed = new FreedImages;
  return *freed;
}

}  // namespace

// Small images are operator new's (filled by the image, no zeroing needed); the kept sizes are
// large blocks (huge pages where large enough).
void* allocate_image_memory(std::size_t bytes) {
  if (bytes < FreedImages::kSmallest) return ::operator new(bytes);
  if (void* p = freed_images().take(bytes)) return p;
  return allocate_large_block(bytes);
}

void release_image_memory(void* p, std::size_t bytes) noexcept {
  if (!p) return;
  if (bytes >= FreedImages::kSmallest)
    freed_images().keep(p, bytes);
  else
    ::operator delete(p);
}

}  // namespace isocast
