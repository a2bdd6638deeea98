#include "core/large_blocks.h"

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <new>
#include <string>

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define ISOCAST_SMALL_PAGES 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(__EMSCRIPTEN__)
#define ISOCAST_SMALL_PAGES 1  // the sanitizer's allocator sees every block; wasm has no pages
#endif

#if !defined(ISOCAST_SMALL_PAGES)
#include <sys/mman.h>
#endif

namespace isocast {

namespace {

// A small block, or any block where none is mapped in huge pages: malloc's.
void* zeroed_block(std::size_t bytes) {
  void* p = std::calloc(bytes ? bytes : 1, 1);
  if (!p) throw std::bad_alloc();
  return p;
}

}  // namespace

#if !defined(ISOCAST_SMALL_PAGES) && defined(MADV_HUGEPAGE)

namespace {

constexpr std::size_t kHugePage = std::size_t(2) << 20;
constexpr std::size_t kHugeFrom = kHugePage / 2;

std::size_t huge_rounded(std::size_t bytes) {
  return (bytes + kHugePage - 1) / kHugePage * kHugePage;
}

}  // namespace

// A large block is mapped on its own, never a piece of malloc's heap (which would hand its
// memory out again in small pieces), on a huge page boundary: the mapping is a huge page
// longer, and its ends beside the aligned block are unmapped again.
void* allocate_large_block(std::size_t bytes) {
  if (bytes < kHugeFrom) return zeroed_block(bytes);
  const std::size_t rounded = huge_rounded(bytes);
  if (rounded < bytes || rounded + kHugePage < rounded) throw std::bad_alloc();
  void* m = mmap(nullptr, rounded + kHugePage, PROT_READ | PROT_WRITE,
                 MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (m == MAP_FAILED) throw std::bad_alloc();
  char* base = static_cast<char*>(m);
  char* p = base + (kHugePage - reinterpret_cast<std::uintptr_t>(base) % kHugePage) % kHugePage;
  char* end = base + rounded + kHugePage;
  if (p > base) munmap(base, std::size_t(p - base));
  if (p + rounded < end) munmap(p + rounded, std::size_t(end - (p + rounded)));
  madvise(p, rounded, MADV_HUGEPAGE);  // advice: where it is refused, the pages are small
  return p;
}

void release_large_block(void* p, std::size_t bytes) noexcept {
  if (!p) return;
  if (bytes < kHugeFrom)
    std::free(p);
  else
    munmap(p, huge_rounded(bytes));
}

bool large_blocks_ask_huge_pages() {
  static const bool offered = [] {
    std::ifstream f("/sys/kernel/mm/transparent_hugepage/enabled");
    std::string modes;
    std::getline(f, modes);
    return modes.find("[always]") != std::string::npos ||
           modes.find("[madvise]") != std::string::npos;
  }();
  return offered;
}

#else

void* allocate_large_block(std::size_t bytes) { return zeroed_block(bytes); }

void release_large_block(void* p, std::size_t) noexcept { std::free(p); }

bool large_blocks_ask_huge_pages() { return false; }

#endif

}  // namespace isocast
