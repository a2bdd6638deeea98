// The images' memory (isocast/image_memory.h): a freed image's memory goes to the next image of
// its size, and only to one of its size; small ones and too many are not kept.
#include <gtest/gtest.h>

#include <sys/resource.h>

#include <cstdint>
#include <thread>
#include <vector>

#include "core/large_blocks.h"
#include "isocast/image.h"

namespace isocast {
namespace {

TEST(ImageMemory, AFreedImageIsTheNextOfItsSize) {
  const void* first = nullptr;
  {
    Image<float> a(640, 480);
    first = a.pixels.data();
  }
  Image<std::uint8_t> other(640, 480);  // another size: not its memory
  EXPECT_NE(static_cast<const void*>(other.pixels.data()), first);
  Image<Rgba8> b(640, 480, {1, 2, 3, 4});  // the same bytes as the floats
  EXPECT_EQ(static_cast<const void*>(b.pixels.data()), first);
  for (const Rgba8& p : b.pixels) ASSERT_EQ(p, (Rgba8{1, 2, 3, 4}));  // filled, not as left
}

// Page faults of this thread so far.
long minor_faults() {
  rusage u{};
  getrusage(RUSAGE_THREAD, &u);
  return u.ru_minflt;
}

TEST(ImageMemory, AnImageAfterOneOfItsSizeFaultsInNoPages) {
  // 41 MB: glibc maps each allocation this large afresh (its threshold stops at 32 MiB), 10,000
  // pages of 4 KiB to fault in, as a 3200x3200 frame's depth would.
  { Image<float> first(3200, 3200, 1.0f); }
  const long before = minor_faults();
  Image<float> second(3200, 3200, 2.0f);
  EXPECT_LE(minor_faults() - before, 16);
  EXPECT_EQ(second.pixels[123457], 2.0f);
}

TEST(ImageMemory, AFreshLargeImageLivesInHugePages) {
  if (!large_blocks_ask_huge_pages())
    GTEST_SKIP() << "small pages here (a sanitizer's build, or no transparent huge pages)";
  // 36 MB of a size no other test takes, so fresh: 8,800 pages of 4 KiB, 18 huge ones (under
  // half of them in small pages leaves room for a system short of free huge pages).
  const long before = minor_faults();
  Image<float> image(3001, 3001, 3.0f);
  EXPECT_LT(minor_faults() - before, 8800 / 2);
  EXPECT_EQ(image.pixels[3001 * 3000 + 3000], 3.0f);
}

TEST(ImageMemory, SmallImagesAreNotKept) {
  // 64x64 floats: 16 KiB, under the smallest kept. Whatever operator new returns, a block of
  // the kept sizes freed in between must not be what a small image gets.
  const void* large = nullptr;
  {
    Image<float> a(512, 512);
    large = a.pixels.data();
  }
  Image<float> small(64, 64);
  EXPECT_NE(static_cast<const void*>(small.pixels.data()), large);
  Image<float> again(512, 512);
  EXPECT_EQ(static_cast<const void*>(again.pixels.data()), large);
}

TEST(ImageMemory, OnlyTheLastFreedAreKept) {
  // 40 images of 1 MiB freed: at most 16 come back (and at most 256 MiB). One that comes back
  // faults in no page; a fresh one faults in at least one (the system may map a fresh one where
  // a freed one was, so its address tells nothing).
  std::vector<Image<float>> images;
  for (int i = 0; i < 40; ++i) images.emplace_back(512, 512);
  images.clear();
  int back = 0;
  for (int i = 0; i < 40; ++i) {
    const long before = minor_faults();
    images.emplace_back(512, 512, 1.0f);
    back += minor_faults() == before;
  }
  EXPECT_LE(back, 16);
  EXPECT_GE(back, 1);
}

TEST(ImageMemory, ThreadsShareItSafely) {
  // Four threads at once, two sizes: a race in the freed images' list would hand one block to
  // two images, and one of them would not read back what it was filled with.
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([t] {
      for (int i = 0; i < 200; ++i) {
        Image<float> image(256 + 64 * (t % 2), 256, float(i));
        ASSERT_EQ(image.pixels.front(), float(i));
        ASSERT_EQ(image.pixels.back(), float(i));
      }
    });
  for (auto& th : threads) th.join();
}

}  // namespace
}  // namespace isocast
