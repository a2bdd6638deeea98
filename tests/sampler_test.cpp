// The CPU sampler's voxel-cell range (cpu/sampler.h cell_range, and grid_cell_range for the
// walks' cells), which the exact walk tests every voxel cell by: found in the voxels' own type
// (SSE2 lanes for 16-bit and float voxels, unsigned ones by a flipped top bit), it must equal the least and largest of the floats the
// cell's 8 voxels convert to, for every type, at the extremes of each, and at the far border
// where the voxels are clamped; a box of cells read at once (box_range) must equal the union of
// its cells' ranges; a cell decided in the voxels' own type (grid_cell_side) must be decided as
// its range decides it.
#include "cpu/sampler.h"

#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "isocast/volume.h"

namespace isocast {
namespace {

// Every voxel cell of v, away from and at the border, against the floats of cell_voxels.
template <class T>
void expect_ranges_match(const Volume& v) {
  const cpu::Sampler<T> s(v);
  const auto d = v.dims();
  for (int k = 0; k < int(d[2]); ++k)  // the last cell of an axis: its far voxels clamped
    for (int j = 0; j < int(d[1]); ++j)
      for (int i = 0; i < int(d[0]); ++i) {
        float f[8];
        s.cell_voxels(i, j, k, f);
        bool nan = false;
        float lo = f[0], hi = f[0];
        for (const float x : f) {
          nan = nan || std::isnan(x);
          lo = std::min(lo, x), hi = std::max(hi, x);
        }
        const glm::vec2 r = s.cell_range(i, j, k);
        // A cell of the walks' grid (max(d - 1, 1) cells an axis): the reads without the
        // per-cell border test give the same.
        if (i <= std::max(int(d[0]) - 2, 0) && j <= std::max(int(d[1]) - 2, 0) &&
            k <= std::max(int(d[2]) - 2, 0)) {
          float g[8];
          s.grid_cell_voxels(i, j, k, g);
          for (int c = 0; c < 8; ++c)
            EXPECT_TRUE(g[c] == f[c] || (std::isnan(g[c]) && std::isnan(f[c])))
                << "grid cell " << i << " " << j << " " << k << " voxel " << c;
          const glm::vec2 gr = s.grid_cell_range(i, j, k);
          EXPECT_TRUE(gr.x == r.x && gr.y == r.y) << "grid cell " << i << " " << j << " " << k;
        }
        if (nan) {
          EXPECT_EQ(r.x, -INFINITY) << "NaN voxel in cell " << i << " " << j << " " << k;
          EXPECT_EQ(r.y, INFINITY);
        } else {
          EXPECT_EQ(r.x, lo) << "cell " << i << " " << j << " " << k;
          EXPECT_EQ(r.y, hi) << "cell " << i << " " << j << " " << k;
        }
      }
}

// A volume of T (7 x 5 x 4 unless told): random values with the type's least and largest, and
// zero, planted.
template <class T>
Volume random_volume(ScalarType type, unsigned seed, Dims dims = {7, 5, 4}) {
  Volume v = Volume::allocate(dims, type, "sampler test");
  std::mt19937 rng(seed);
  T* p = v.as<T>();
  const std::vector<T> planted{std::numeric_limits<T>::lowest(), std::numeric_limits<T>::max(),
                               T(0), T(1)};
  for (std::size_t i = 0; i < v.voxel_count(); ++i) {
    if (rng() % 4 == 0) {
      p[i] = planted[rng() % planted.size()];
    } else if constexpr (std::is_floating_point_v<T>) {
      p[i] = T(std::uniform_real_distribution<double>(-1e3, 1e3)(rng));
    } else {
      p[i] = T(std::uniform_int_distribution<long long>(std::numeric_limits<T>::lowest(),
                                                        std::numeric_limits<T>::max())(rng));
    }
  }
  return v;
}

template <class T>
void check_type(ScalarType type) {
  for (unsigned seed = 0; seed < 4; ++seed) expect_ranges_match<T>(random_volume<T>(type, seed));
}

TEST(SamplerRange, EqualsTheFloatsOfItsVoxelsForEveryType) {
  check_type<std::uint8_t>(ScalarType::UInt8);
  check_type<std::int8_t>(ScalarType::Int8);
  check_type<std::uint16_t>(ScalarType::UInt16);
  check_type<std::int16_t>(ScalarType::Int16);
  check_type<std::uint32_t>(ScalarType::UInt32);
  check_type<std::int32_t>(ScalarType::Int32);
  check_type<float>(ScalarType::Float32);
  check_type<double>(ScalarType::Float64);
}

// A volume one voxel thick along an axis: its single layer of cells reads that voxel twice.
TEST(SamplerRange, OneVoxelThickVolumes) {
  for (const Dims dims : {Dims{7, 1, 4}, Dims{1, 5, 4}, Dims{7, 5, 1}, Dims{1, 1, 1}}) {
    SCOPED_TRACE(testing::Message() << dims[0] << " x " << dims[1] << " x " << dims[2]);
    expect_ranges_match<std::int16_t>(random_volume<std::int16_t>(ScalarType::Int16, 7, dims));
    expect_ranges_match<float>(random_volume<float>(ScalarType::Float32, 8, dims));
  }
}

// A box of voxel cells read at once (box_range, the beams' test of a box): the union of its
// cells' ranges, for every box of a volume of each type, the far border's clamped voxels and a
// NaN among them included.
template <class T>
void expect_box_ranges_match(const Volume& v) {
  const cpu::Sampler<T> s(v);
  const auto d = v.dims();
  const glm::ivec3 cells{int(d[0]), int(d[1]), int(d[2])};  // the last ones clamped
  int boxes = 0;
  for (int az = 0; az < cells.z; ++az)
    for (int bz = az; bz < cells.z; ++bz)
      for (int ay = 0; ay < cells.y; ++ay)
        for (int by = ay; by < cells.y; ++by)
          for (int ax = 0; ax < cells.x; ++ax)
            for (int bx = ax; bx < cells.x; ++bx) {
              glm::vec2 u(INFINITY, -INFINITY);
              for (int k = az; k <= bz; ++k)
                for (int j = ay; j <= by; ++j)
                  for (int i = ax; i <= bx; ++i) {
                    const glm::vec2 r = s.corner_range(i, j, k);
                    u = {std::min(u.x, r.x), std::max(u.y, r.y)};
                  }
              const glm::vec2 r = s.box_range({ax, ay, az}, {bx, by, bz});
              ASSERT_TRUE(r.x == u.x && r.y == u.y)
                  << "box " << ax << " " << ay << " " << az << " .. " << bx << " " << by << " "
                  << bz << ": " << r.x << " " << r.y << " against " << u.x << " " << u.y;
              ++boxes;
            }
  EXPECT_GT(boxes, 0);
}

TEST(SamplerRange, ABoxIsTheUnionOfItsCells) {
  expect_box_ranges_match<std::uint8_t>(random_volume<std::uint8_t>(ScalarType::UInt8, 1));
  expect_box_ranges_match<std::int8_t>(random_volume<std::int8_t>(ScalarType::Int8, 11));
  // Rows of up to a register's lanes read at once (8- and 16-bit) and wider ones voxel by voxel.
  for (const Dims dims : {Dims{17, 3, 3}, Dims{9, 4, 3}}) {
    expect_box_ranges_match<std::uint8_t>(random_volume<std::uint8_t>(ScalarType::UInt8, 12, dims));
    expect_box_ranges_match<std::int8_t>(random_volume<std::int8_t>(ScalarType::Int8, 13, dims));
    expect_box_ranges_match<std::int16_t>(random_volume<std::int16_t>(ScalarType::Int16, 14, dims));
    expect_box_ranges_match<std::uint16_t>(random_volume<std::uint16_t>(ScalarType::UInt16, 15, dims));
    Volume g = random_volume<float>(ScalarType::Float32, 16, dims);
    expect_box_ranges_match<float>(g);
    g.as<float>()[dims[0] + 2] = std::numeric_limits<float>::quiet_NaN();  // inside, read at once
    expect_box_ranges_match<float>(g);
  }
  expect_box_ranges_match<std::int16_t>(random_volume<std::int16_t>(ScalarType::Int16, 2));
  expect_box_ranges_match<std::uint16_t>(random_volume<std::uint16_t>(ScalarType::UInt16, 3));
  expect_box_ranges_match<std::int32_t>(random_volume<std::int32_t>(ScalarType::Int32, 4));
  expect_box_ranges_match<double>(random_volume<double>(ScalarType::Float64, 5));
  Volume f = random_volume<float>(ScalarType::Float32, 6);
  expect_box_ranges_match<float>(f);
  f.as<float>()[2 * 7 * 5 + 3 * 7 + 6] = std::numeric_limits<float>::quiet_NaN();  // far x border
  expect_box_ranges_match<float>(f);
  for (const Dims dims : {Dims{7, 1, 4}, Dims{1, 1, 1}})
    expect_box_ranges_match<std::int16_t>(random_volume<std::int16_t>(ScalarType::Int16, 9, dims));
}

// Unsigned 16-bit voxels on both sides of the top bit, where a signed comparison would order
// 40000 below 100.
TEST(SamplerRange, UnsignedSixteenBitOrdersAcrossTheTopBit) {
  Volume v = Volume::allocate({2, 2, 2}, ScalarType::UInt16, "sampler test");
  const std::uint16_t values[8] = {100, 40000, 32767, 32768, 65535, 0, 200, 300};
  std::copy(values, values + 8, v.as<std::uint16_t>());
  const glm::vec2 r = cpu::Sampler<std::uint16_t>(v).cell_range(0, 0, 0);
  EXPECT_EQ(r.x, 0.0f);
  EXPECT_EQ(r.y, 65535.0f);
  expect_ranges_match<std::uint16_t>(v);
}

// Float voxels: NaN anywhere in the cell, infinities, and signed zeros.
TEST(SamplerRange, FloatNanInfinitiesAndZeros) {
  Volume v = Volume::allocate({2, 2, 2}, ScalarType::Float32, "sampler test");
  float* p = v.as<float>();
  const cpu::Sampler<float> s(v);
  for (int at = 0; at < 8; ++at) {  // a NaN in each of the 8 places
    std::fill(p, p + 8, 1.0f);
    p[at] = std::numeric_limits<float>::quiet_NaN();
    const glm::vec2 r = s.cell_range(0, 0, 0);
    EXPECT_EQ(r.x, -INFINITY) << "NaN at voxel " << at;
    EXPECT_EQ(r.y, INFINITY) << "NaN at voxel " << at;
  }
  const float values[8] = {-0.0f, 0.0f, INFINITY, -INFINITY, 2.5f, -7.0f, 1e-40f, -1e-40f};
  std::copy(values, values + 8, p);
  const glm::vec2 r = s.cell_range(0, 0, 0);
  EXPECT_EQ(r.x, -INFINITY);
  EXPECT_EQ(r.y, INFINITY);
  std::fill(p, p + 8, 0.0f);
  p[3] = -0.0f;
  EXPECT_EQ(s.cell_range(0, 0, 0).x, 0.0f);  // either zero: they compare equal
}

// One isovalue's test of a grid cell before its range in float (grid_cell_side, the exact
// walk's first look at a voxel cell): where it decides, it must agree with the float test of
// the cell's range that the kernel would make (kernel_exact.glsl range_sides), and it must
// decide every cell clearly away from the isovalue: integers a whole unit or more, floats
// 1/1000 of (|iso| + 1) within 64 (|iso| + 1). Voxels `step` apart a few steps around `base`,
// isovalues on them, within the bounds' margins of them and far beyond, at both ends of each
// integer type.
template <class T>
void expect_sides_agree(ScalarType type, double base, double step) {
  Volume v = Volume::allocate({9, 6, 5}, type, "sampler test");
  std::mt19937 rng(unsigned(std::fabs(base)) + 17u);
  constexpr double least = double(std::numeric_limits<T>::lowest());
  constexpr double largest = double(std::numeric_limits<T>::max());
  T* p = v.as<T>();
  for (std::size_t i = 0; i < v.voxel_count(); ++i)
    p[i] = T(std::clamp(base + step * double(int(rng() % 7) - 3), least, largest));
  for (int k = 0; k < 2; ++k)  // a block of equal voxels: cells exactly at their value
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) p[(k * 6 + j) * 9 + i] = T(base);
  const cpu::Sampler<T> s(v);
  int decided = 0, required = 0;
  for (const double offset : {-4.0, -3.0, -2.5, -1.0, -0.5, -0.126, -0.125, -0.0625, -1e-4, 0.0,
                              1e-4, 0.0625, 0.125, 0.126, 0.5, 1.0, 3.0, 4.0, -1e6, 1e6}) {
    const float iso = float(base + offset * step);
    const auto bounds = s.side_bounds(iso);
    ASSERT_TRUE(bounds.usable);
    const double away = std::is_floating_point_v<T> ? 1e-3 * (std::fabs(double(iso)) + 1) : 1.0;
    const double within = std::is_floating_point_v<T> ? 64 * (std::fabs(double(iso)) + 1) : INFINITY;
    for (int k = 0; k < 4; ++k)
      for (int j = 0; j < 5; ++j)
        for (int i = 0; i < 8; ++i) {
          const glm::vec2 r = s.grid_cell_range(i, j, k);
          const float pad = std::max(std::fabs(r.x), std::fabs(r.y)) * 9.5367431640625e-07f;
          const bool holds = iso >= r.x - pad && iso <= r.y + pad;
          const bool high = !holds && iso < r.x;
          const int side = s.grid_cell_side(i, j, k, bounds);
          SCOPED_TRACE(testing::Message() << "iso " << iso << " cell " << i << " " << j << " "
                                          << k << " range " << r.x << " " << r.y);
          if (side >= 0) {
            EXPECT_FALSE(holds);
            EXPECT_EQ(side == 1, high);
            ++decided;
          }
          const bool small = std::max(std::fabs(double(r.x)), std::fabs(double(r.y))) <= within;
          if (small && double(r.y) <= double(iso) - away) {
            EXPECT_EQ(side, 0);
            ++required;
          }
          if (small && double(r.x) >= double(iso) + away) {
            EXPECT_EQ(side, 1);
            ++required;
          }
        }
  }
  EXPECT_GE(decided, required);
  // Only where float steps vanish beside the isovalue (1e6 in steps of 1e-5) is nothing away.
  if (!(std::is_floating_point_v<T> && std::fabs(base) * 1e-9 > step)) {
    EXPECT_GT(required, 0);
  }
}

TEST(SamplerSide, AgreesWithTheFloatRangeTestWhereItDecides) {
  for (const double base : {0.0, 100.0, -100.0, -32768.0, -32766.0, 32767.0, 32765.0}) {
    SCOPED_TRACE(testing::Message() << "int16 around " << base);
    expect_sides_agree<std::int16_t>(ScalarType::Int16, base, 1.0);
  }
  for (const double base : {0.0, 2.0, 400.0, 32767.0, 32768.0, 65535.0, 65533.0}) {
    SCOPED_TRACE(testing::Message() << "uint16 around " << base);
    expect_sides_agree<std::uint16_t>(ScalarType::UInt16, base, 1.0);
  }
  for (const double base : {0.0, 2.0, 60.0, 253.0, 255.0}) {
    SCOPED_TRACE(testing::Message() << "uint8 around " << base);
    expect_sides_agree<std::uint8_t>(ScalarType::UInt8, base, 1.0);
  }
  for (const double base : {-128.0, -126.0, 0.0, 125.0, 127.0}) {
    SCOPED_TRACE(testing::Message() << "int8 around " << base);
    expect_sides_agree<std::int8_t>(ScalarType::Int8, base, 1.0);
  }
  // Floats: steps of a unit and of a hundred-thousandth, near zero, a CT's values, and values
  // beyond the limit (a cell there is left to its range).
  for (const double base : {0.0, 0.05, -8.0, 400.0, -1000.0, 1e6}) {
    for (const double step : {1.0, 1e-5, 3e4}) {
      SCOPED_TRACE(testing::Message() << "float around " << base << " step " << step);
      expect_sides_agree<float>(ScalarType::Float32, base, step);
    }
  }
}

// Other types, a NaN or infinite isovalue and a volume one voxel thick are left to the range
// test; so is a float cell with a NaN or an infinity.
TEST(SamplerSide, DecidesNothingWhereItCannot) {
  const Volume d = random_volume<double>(ScalarType::Float64, 3);
  EXPECT_FALSE(cpu::Sampler<double>(d).side_bounds(0.5f).usable);
  const cpu::Sampler<double> ds(d);
  EXPECT_EQ(ds.grid_cell_side(0, 0, 0, ds.side_bounds(0.5f)), -1);
  const Volume w = random_volume<std::int32_t>(ScalarType::Int32, 4);
  EXPECT_FALSE(cpu::Sampler<std::int32_t>(w).side_bounds(0.5f).usable);
  const Volume v = random_volume<std::int16_t>(ScalarType::Int16, 5);
  EXPECT_FALSE(cpu::Sampler<std::int16_t>(v).side_bounds(NAN).usable);
  EXPECT_FALSE(cpu::Sampler<std::int16_t>(v).side_bounds(INFINITY).usable);
  const Volume thin = random_volume<std::int16_t>(ScalarType::Int16, 6, {7, 1, 4});
  EXPECT_FALSE(cpu::Sampler<std::int16_t>(thin).side_bounds(0.5f).usable);
  Volume f = Volume::allocate({2, 2, 2}, ScalarType::Float32, "sampler test");
  for (const float odd : {NAN, INFINITY, -INFINITY}) {
    std::fill(f.as<float>(), f.as<float>() + 8, -5.0f);
    const cpu::Sampler<float> fs(f);
    EXPECT_EQ(fs.grid_cell_side(0, 0, 0, fs.side_bounds(0.0f)), 0);
    f.as<float>()[5] = odd;
    EXPECT_EQ(fs.grid_cell_side(0, 0, 0, fs.side_bounds(0.0f)), -1) << odd;
  }
}

// A float cell's pad comes from its largest magnitude: voxels at -63.9 widen the range of a cell
// whose largest voxel is -3e-5 past the isovalue 0 (pad 6.1e-5), so the range holds it, and
// the test in the voxels' type must leave that cell to the range.
TEST(SamplerSide, AFarVoxelsPadKeepsAFloatCellOpen) {
  Volume f = Volume::allocate({2, 2, 2}, ScalarType::Float32, "sampler test");
  std::fill(f.as<float>(), f.as<float>() + 8, -63.9f);
  f.as<float>()[3] = -3e-5f;
  const cpu::Sampler<float> s(f);
  const glm::vec2 r = s.grid_cell_range(0, 0, 0);
  ASSERT_LE(0.0f, r.y + std::max(std::fabs(r.x), std::fabs(r.y)) * 9.5367431640625e-07f);
  EXPECT_EQ(s.grid_cell_side(0, 0, 0, s.side_bounds(0.0f)), -1);
  f.as<float>()[3] = -3e-4f;  // now below the pad: decided
  EXPECT_EQ(s.grid_cell_side(0, 0, 0, s.side_bounds(0.0f)), 0);
}

}  // namespace
}  // namespace isocast
