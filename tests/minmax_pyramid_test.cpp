// The min-max pyramid's build (src/core/minmax_pyramid.cpp: rows folded eight at a time, a slab
// of layers a task, the voxel plane two layers share folded once, 32-byte vectors where the
// processor has them) against a straightforward build, word for word: every type, sizes that
// are not multiples of a cell, NaN, infinities, -0 and +0, each type's extremes, several cell
// lists and thread counts. skipping_test.cpp checks the ranges against the voxels themselves.
#include "core/minmax_pyramid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <type_traits>

namespace isocast {
namespace {

// The type a cell's range is kept in (docs/design.md): 8- and 16-bit integers as 16-bit
// integers, every other type as the float the sampler converts it to.
template <class T>
using Kept =
    std::conditional_t<std::is_integral_v<T> && sizeof(T) <= 2,
                       std::conditional_t<std::is_signed_v<T>, std::int16_t, std::uint16_t>, float>;

template <class K>
struct Span {
  K lo = std::numeric_limits<K>::max(), hi = std::numeric_limits<K>::lowest();
  bool nan = false;
  // Of equal values the first stays (-0 against +0).
  void add(K v) {
    if (v != v) {
      nan = true;
      return;
    }
    if (v < lo) lo = v;
    if (hi < v) hi = v;
  }
  void add(const Span& s) {
    nan = nan || s.nan;
    if (s.lo < lo) lo = s.lo;
    if (hi < s.hi) hi = s.hi;
  }
  void put(std::uint32_t* w) const {
    if constexpr (std::is_floating_point_v<K>) {
      const float a = nan ? -INFINITY : lo, b = nan ? INFINITY : hi;
      std::memcpy(&w[0], &a, 4);
      std::memcpy(&w[1], &b, 4);
    } else {
      w[0] = std::uint32_t(std::uint16_t(lo)) | std::uint32_t(std::uint16_t(hi)) << 16;
    }
  }
};

// The pyramid's words the straightforward way: a level-0 cell holds its (S+1)^3 voxels (the
// range of each voxel column along z and y, then of those columns along x: the order in which
// ties are kept), a coarser cell its children in z, y, x order.
template <class T>
std::vector<std::uint32_t> reference_words(const Volume& v, const std::vector<int>& cells) {
  using K = Kept<T>;
  const T* data = v.as<T>();
  const Dims d = v.dims();
  const int wpc = std::is_floating_point_v<K> ? 2 : 1;
  std::vector<std::uint32_t> words;
  std::vector<Span<K>> finer, level;
  std::array<std::int64_t, 3> fg{};
  for (std::size_t l = 0; l < cells.size(); ++l) {
    const int s = cells[l];
    std::array<std::int64_t, 3> g{};
    for (int a = 0; a < 3; ++a) g[a] = std::max<std::int64_t>(1, (d[a] - 1 + s - 1) / s);
    level.assign(std::size_t(g[0] * g[1] * g[2]), {});
    for (std::int64_t cz = 0; cz < g[2]; ++cz)
      for (std::int64_t cy = 0; cy < g[1]; ++cy)
        for (std::int64_t cx = 0; cx < g[0]; ++cx) {
          Span<K>& c = level[std::size_t((cz * g[1] + cy) * g[0] + cx)];
          if (l == 0) {
            for (std::int64_t x = cx * s; x <= std::min(cx * s + s, d[0] - 1); ++x) {
              Span<K> column;
              for (std::int64_t z = cz * s; z <= std::min(cz * s + s, d[2] - 1); ++z)
                for (std::int64_t y = cy * s; y <= std::min(cy * s + s, d[1] - 1); ++y)
                  column.add(K(data[(z * d[1] + y) * d[0] + x]));
              c.add(column);
            }
          } else {
            const std::int64_t f = s / cells[l - 1];
            for (std::int64_t z = cz * f; z < std::min((cz + 1) * f, fg[2]); ++z)
              for (std::int64_t y = cy * f; y < std::min((cy + 1) * f, fg[1]); ++y)
                for (std::int64_t x = cx * f; x < std::min((cx + 1) * f, fg[0]); ++x)
                  c.add(finer[std::size_t((z * fg[1] + y) * fg[0] + x)]);
          }
        }
    const std::size_t at = words.size();
    words.resize(at + level.size() * wpc);
    for (std::size_t i = 0; i < level.size(); ++i) level[i].put(words.data() + at + i * wpc);
    finer.swap(level);
    fg = g;
  }
  return words;
}

// Random voxels of the type's whole range, with its extremes, -0 and +0, infinities and NaN
// (floats) sprinkled in: about one voxel in 40 is special. `zeros`: the others are -0 or +0
// (for floats; 0 and 1 for integers), so that which of equal values a cell keeps shows.
template <class T>
Volume special_volume(Dims d, ScalarType type, unsigned seed, bool zeros) {
  Volume v = Volume::allocate(d, type);
  std::mt19937 rng(seed);
  using L = std::numeric_limits<T>;
  std::vector<T> special = {L::lowest(), L::max(), T(0), T(1)};
  if constexpr (std::is_floating_point_v<T>) {
    special.insert(special.end(), {T(-0.0), L::infinity(), -L::infinity(), L::quiet_NaN(),
                                   -L::quiet_NaN(), L::denorm_min(), -L::min()});
    if constexpr (sizeof(T) == 8) special.insert(special.end(), {T(1e300), T(-1e300), T(1e-300)});
  }
  std::uniform_int_distribution<int> pick(0, 39), which(0, int(special.size()) - 1);
  std::uniform_real_distribution<double> u(-1, 1);
  T* p = v.as<T>();
  for (std::size_t i = 0; i < v.voxel_count(); ++i) {
    if (pick(rng) == 0) {
      p[i] = special[std::size_t(which(rng))];
    } else if (zeros) {
      p[i] = std::is_floating_point_v<T> ? (u(rng) < 0 ? T(-0.0) : T(0)) : T(u(rng) < 0);
    } else if constexpr (std::is_floating_point_v<T>) {
      p[i] = T(u(rng) * 1000);
    } else {
      p[i] = T(double(L::lowest()) + (u(rng) + 1) / 2 * (double(L::max()) - double(L::lowest())));
    }
  }
  return v;
}

template <class T>
void expect_reference(ScalarType type, unsigned seed) {
  const std::vector<std::vector<int>> lists = {{1}, {2, 8}, {4, 32}, {8, 16, 64}, {1, 2, 4, 8}};
  for (const Dims& d : std::vector<Dims>{
           {37, 29, 70}, {1, 1, 1}, {2, 1, 9}, {70, 3, 1}, {9, 40, 33}, {5, 6, 130}}) {
    for (bool zeros : {false, true}) {
      const Volume v = special_volume<T>(d, type, seed++, zeros);
      for (const std::vector<int>& cells : lists) {
        const std::vector<std::uint32_t> want = reference_words<T>(v, cells);
        for (int threads : {1, 2, 3, 7}) {
          const MinMaxPyramid p = build_minmax_pyramid(v, cells, threads);
          ASSERT_EQ(p.words.size(), want.size());
          for (std::size_t i = 0; i < want.size(); ++i)
            ASSERT_EQ(p.words[i], want[i])
                << scalar_name(type) << " " << d[0] << "x" << d[1] << "x" << d[2] << ", cells "
                << cells.front() << ".." << cells.back() << ", " << threads << " threads, word "
                << i << (zeros ? ", zeros" : "");
        }
      }
    }
  }
}

TEST(MinMaxPyramidBuild, EqualsAStraightforwardBuildWordForWordOnEveryType) {
  expect_reference<std::uint8_t>(ScalarType::UInt8, 10);
  expect_reference<std::int8_t>(ScalarType::Int8, 20);
  expect_reference<std::uint16_t>(ScalarType::UInt16, 30);
  expect_reference<std::int16_t>(ScalarType::Int16, 40);
  expect_reference<std::uint32_t>(ScalarType::UInt32, 50);
  expect_reference<std::int32_t>(ScalarType::Int32, 60);
  expect_reference<float>(ScalarType::Float32, 70);
  expect_reference<double>(ScalarType::Float64, 80);
}

// A NaN on a face that cells share makes each of them always active, and only them.
TEST(MinMaxPyramidBuild, ANanOnASharedFaceMakesEveryCellAroundItActive) {
  Volume v = Volume::allocate({17, 17, 17}, ScalarType::Float32);
  std::fill_n(v.as<float>(), v.voxel_count(), 1.0f);
  v.as<float>()[8 + 17 * (8 + 17 * 8)] = NAN;  // voxel (8, 8, 8): a corner of 8 cells of side 4
  for (int threads : {1, 2, 5}) {
    const MinMaxPyramid p = build_minmax_pyramid(v, {4}, threads);
    for (int z = 0; z < 4; ++z)
      for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x) {
          float lo;
          std::memcpy(&lo, &p.words[std::size_t(((z * 4 + y) * 4 + x) * 2)], 4);
          const auto near = [](int c) { return c == 1 || c == 2; };  // voxels 4..8, 8..12
          const bool around = near(x) && near(y) && near(z);
          EXPECT_EQ(std::isinf(lo), around) << x << "," << y << "," << z << ", " << threads;
        }
  }
}

}  // namespace
}  // namespace isocast
