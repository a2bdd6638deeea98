// Zeroed memory for the large buffers a frame or a volume writes in full (images, voxels). A
// fresh page costs a fault when it is first written, and on this machine 4 KiB pages cost
// 2.1-2.9 ms a megabyte (a 1024x1024 frame's 10 MB of images: 21-29 ms, against 0.4-1.3 ms in
// huge pages; docs/design.md): blocks of a megabyte and more are mapped in transparent huge
// pages (2 MiB) where the system offers them, rounded up to whole ones (at most twice the block).
#pragma once

#include <cstddef>

namespace isocast {

// `bytes` of zeroed memory, aligned for any type; throws std::bad_alloc when there is none.
void* allocate_large_block(std::size_t bytes);
// Frees a block of allocate_large_block, given the same size.
void release_large_block(void* p, std::size_t bytes) noexcept;

// Whether large blocks ask for huge pages here: this build maps them (not under a sanitizer, not
// in WebAssembly) and the system offers them where asked (transparent_hugepage "always" or
// "madvise").
bool large_blocks_ask_huge_pages();

}  // namespace isocast
