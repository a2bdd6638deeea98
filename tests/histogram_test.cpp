// Histograms, percentiles and suggested isovalues on volumes whose populations are known.
#include "isocast/histogram.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "isocast/error.h"

namespace isocast {
namespace {

// A volume whose voxels are `values` repeated in order.
template <class T>
Volume volume_of(ScalarType type, const std::vector<T>& values) {
  Volume v = Volume::allocate({std::int64_t(values.size()), 1, 1}, type);
  std::copy(values.begin(), values.end(), v.as<T>());
  return v;
}

// n voxels around each centre, Gaussian with spread sd, in proportion to its weight.
std::vector<std::int16_t> populations(const std::vector<std::pair<double, int>>& classes,
                                      double sd) {
  std::mt19937 rng(1);
  std::vector<std::int16_t> values;
  for (const auto& [centre, count] : classes) {
    std::normal_distribution<double> noise(centre, sd);
    for (int i = 0; i < count; ++i) values.push_back(std::int16_t(std::lround(noise(rng))));
  }
  return values;
}

TEST(Histogram, CountsRangeAndPercentiles) {
  std::vector<float> ramp(1000);
  for (int i = 0; i < 1000; ++i) ramp[i] = float(i);
  const Histogram h = compute_histogram(volume_of(ScalarType::Float32, ramp), 100);
  EXPECT_EQ(h.total, 1000u);
  EXPECT_EQ(h.counts.size(), 100u);
  EXPECT_EQ(h.min, 0);
  EXPECT_EQ(h.max, 999);
  std::uint64_t sum = 0;
  for (auto c : h.counts) sum += c;
  EXPECT_EQ(sum, 1000u);
  EXPECT_NEAR(h.percentile(0.5), 500, h.bin_width());
  EXPECT_NEAR(h.percentile(0.25), 250, h.bin_width());
  EXPECT_EQ(h.percentile(0), 0);
  EXPECT_NEAR(h.percentile(1), 999, 1e-9);
}

TEST(Histogram, SkipsNonFiniteValues) {
  const float inf = std::numeric_limits<float>::infinity();
  const std::vector<float> values = {1, 2, std::nanf(""), inf, -inf, 3};
  const Histogram h = compute_histogram(volume_of(ScalarType::Float32, values), 8);
  EXPECT_EQ(h.total, 3u);
  EXPECT_EQ(h.min, 1);
  EXPECT_EQ(h.max, 3);
}

// The nearest-rank percentile by its definition: sort, take rank max(1, ceil(p/100 * n)).
template <class T>
double reference_percentile(std::vector<T> values, double p) {
  std::sort(values.begin(), values.end());
  const auto rank =
      std::max<std::size_t>(std::size_t(std::ceil(p * double(values.size()) / 100)), 1);
  return double(values[rank - 1]);
}

const std::vector<double> kSomePercents = {0, 1, 5, 10, 25, 33, 50, 66.5, 75, 90, 95, 99, 100};

// Random values of T against the sorted reference, for every percent.
template <class T>
void expect_reference(ScalarType type, const std::vector<T>& values) {
  const std::vector<double> got = exact_percentiles(volume_of(type, values), kSomePercents);
  ASSERT_EQ(got.size(), kSomePercents.size());
  for (std::size_t i = 0; i < got.size(); ++i)
    EXPECT_EQ(got[i], reference_percentile(values, kSomePercents[i]))
        << scalar_name(type) << " p = " << kSomePercents[i];
}

TEST(ExactPercentiles, KnownAnswersOnSmallIntegers) {
  // Ten voxels, 1..10 shuffled: p% is the value ceil(p/10), and 0% the minimum.
  const std::vector<std::uint8_t> ten = {7, 3, 10, 1, 9, 2, 8, 5, 4, 6};
  const std::vector<double> got =
      exact_percentiles(volume_of(ScalarType::UInt8, ten), {0, 1, 10, 11, 25, 50, 51, 90, 99, 100});
  EXPECT_EQ(got, (std::vector<double>{1, 1, 1, 2, 3, 5, 6, 9, 10, 10}));

  // Repeated values: 0 x 6, 5 x 3, 200 x 1. The median is rank 5, a 0; 60% is still 0 (rank 6).
  const std::vector<std::uint8_t> mixed = {5, 0, 200, 0, 5, 0, 0, 5, 0, 0};
  EXPECT_EQ(exact_percentiles(volume_of(ScalarType::UInt8, mixed), {50, 60, 61, 90, 91}),
            (std::vector<double>{0, 0, 5, 5, 200}));
}

TEST(ExactPercentiles, NegativeValuesOfEveryWidth) {
  const std::vector<std::int16_t> ct = {-1024, -1024, -1024, -1024, -1000, -500, 0, 40, 40, 3071};
  EXPECT_EQ(exact_percentiles(volume_of(ScalarType::Int16, ct), {0, 40, 41, 50, 60, 75, 95, 100}),
            (std::vector<double>{-1024, -1024, -1000, -1000, -500, 40, 3071, 3071}));
  const std::vector<double> quarters = {0, 25, 26, 50, 51, 100};
  const std::vector<std::int8_t> i8 = {-128, 127, -1, 0};
  EXPECT_EQ(exact_percentiles(volume_of(ScalarType::Int8, i8), quarters),
            (std::vector<double>{-128, -128, -1, -1, 0, 127}));
  const std::vector<std::int32_t> i32 = {INT32_MAX, -1, INT32_MIN, 0};
  EXPECT_EQ(exact_percentiles(volume_of(ScalarType::Int32, i32), quarters),
            (std::vector<double>{INT32_MIN, INT32_MIN, -1, -1, 0, INT32_MAX}));
  const std::vector<std::uint32_t> u32 = {UINT32_MAX, 7, 0, 1u << 31};
  EXPECT_EQ(exact_percentiles(volume_of(ScalarType::UInt32, u32), quarters),
            (std::vector<double>{0, 0, 7, 7, 1u << 31, UINT32_MAX}));
  // Signed zeros are equal values; the smallest subnormals are values like any other.
  const std::vector<double> f64 = {5e-324, -0.0, -1e300, -5e-324};
  EXPECT_EQ(exact_percentiles(volume_of(ScalarType::Float64, f64), quarters),
            (std::vector<double>{-1e300, -1e300, -5e-324, -5e-324, 0, 5e-324}));
}

TEST(ExactPercentiles, FloatValuesAreVoxelValues) {
  // Five floats: 20% steps; no interpolation between them.
  const std::vector<float> f = {0.5f, -2.25f, 1e-3f, 7.75f, 0.1f};
  EXPECT_EQ(exact_percentiles(volume_of(ScalarType::Float32, f), {0, 20, 21, 50, 80, 81, 100}),
            (std::vector<double>{-2.25, -2.25, 1e-3f, 0.1f, 0.5, 7.75, 7.75}));
  // Ranks at the ends of runs: 49 zeros, 51 small values above them, then the 50 floats just
  // below 1000 (whose keys share their top bits with 1000's) and 50 at 1000 (200 voxels).
  std::vector<float> shared(49, 0.0f);
  for (int i = 1; i <= 51; ++i) shared.push_back(1e-7f * float(i));
  for (float x = 1000; shared.size() < 150;) shared.push_back(x = std::nextafter(x, 0.0f));
  shared.insert(shared.end(), 50, 1000.0f);
  EXPECT_EQ(exact_percentiles(volume_of(ScalarType::Float32, shared), {24.5, 25, 75, 75.5}),
            (std::vector<double>{0, 1e-7f, std::nextafter(1000.0f, 0.0f), 1000}));
  // NaN and infinities are not values: the ranks count the finite voxels only.
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<double> d = {inf, 3, std::nan(""), -inf, 1, 2};
  EXPECT_EQ(exact_percentiles(volume_of(ScalarType::Float64, d), {0, 34, 100}),
            (std::vector<double>{1, 2, 3}));
  EXPECT_TRUE(exact_percentiles(volume_of(ScalarType::Float32, std::vector<float>{NAN, NAN}), {50})
                  .empty());
}

TEST(ExactPercentiles, OneVoxelAndAllEqual) {
  EXPECT_EQ(
      exact_percentiles(volume_of(ScalarType::Int16, std::vector<std::int16_t>{-7}), {0, 50, 100}),
      (std::vector<double>{-7, -7, -7}));
  EXPECT_EQ(exact_percentiles(volume_of(ScalarType::Float64, std::vector<double>{2.5}), {0, 100}),
            (std::vector<double>{2.5, 2.5}));
  EXPECT_EQ(exact_percentiles(volume_of(ScalarType::Float32, std::vector<float>(1000, 4.5f)),
                              {0, 1, 50, 100}),
            (std::vector<double>{4.5, 4.5, 4.5, 4.5}));
  EXPECT_EQ(exact_percentiles(volume_of(ScalarType::UInt16, std::vector<std::uint16_t>(99, 65535)),
                              {0, 100}),
            (std::vector<double>{65535, 65535}));
  EXPECT_TRUE(exact_percentiles(Volume(), {50}).empty());
}

// n values of T drawn from dist (which may draw a wider type: there is no distribution of bytes).
template <class T, class Dist>
std::vector<T> draw(Dist dist, std::size_t n) {
  std::mt19937 rng(3);
  std::vector<T> v(n);
  for (T& x : v) x = T(dist(rng));
  return v;
}

TEST(ExactPercentiles, EveryTypeMatchesSorting) {
  using Int = std::uniform_int_distribution<std::int64_t>;
  expect_reference(ScalarType::UInt8, draw<std::uint8_t>(Int(0, 255), 5001));
  expect_reference(ScalarType::Int8, draw<std::int8_t>(Int(-128, 127), 5000));
  expect_reference(ScalarType::Int16, draw<std::int16_t>(Int(-32768, 32767), 20000));
  expect_reference(ScalarType::UInt16, draw<std::uint16_t>(Int(0, 65535), 20000));
  // 32-bit integers (two passes), a narrow range and the full range.
  expect_reference(ScalarType::Int32, draw<std::int32_t>(Int(-70000, -40000), 20000));
  expect_reference(ScalarType::Int32, draw<std::int32_t>(Int(INT32_MIN, INT32_MAX), 20001));
  expect_reference(ScalarType::UInt32, draw<std::uint32_t>(Int(0, UINT32_MAX), 20000));
  expect_reference(ScalarType::Float32,
                   draw<float>(std::normal_distribution<float>(0, 100), 30000));
  // Doubles (four passes) that span the whole range, and a heavy tail.
  expect_reference(ScalarType::Float64,
                   std::vector<double>{-1.7e308, 1.7e308, 0, 1, -1, 5e-324, 1e300, 3});
  expect_reference(ScalarType::Float64,
                   draw<double>(std::lognormal_distribution<double>(0, 6), 30000));
  // A background at 0 and a saturation at 1000, each beside values that share its top bits.
  std::vector<float> mri(6000, 0.0f);
  for (float x : draw<float>(std::uniform_real_distribution<float>(0, 1e-3f), 4000))
    mri.push_back(x);
  for (float x : draw<float>(std::uniform_real_distribution<float>(999.999f, 1000), 300))
    mri.push_back(x);
  mri.insert(mri.end(), 1500, 1000.0f);
  expect_reference(ScalarType::Float32, mri);
}

TEST(ExactPercentiles, NamesAPercentOutsideTheRange) {
  const Volume v = volume_of(ScalarType::UInt8, std::vector<std::uint8_t>{1, 2});
  for (double p : {-1.0, 100.5, double(NAN)}) {
    try {
      exact_percentiles(v, {50, p});
      ADD_FAILURE() << "no error for " << p;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("percentile "), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("0..100"), std::string::npos) << e.what();
    }
  }
}

TEST(SuggestIsovalues, SeparatesThreePopulations) {
  // Background 0 (most voxels), then two tissues at 100 and 200.
  const auto values = populations({{0, 60000}, {100, 20000}, {200, 20000}}, 8);
  const Histogram h = compute_histogram(volume_of(ScalarType::Int16, values), 256);
  const std::vector<double> iso = suggest_isovalues(h, 2);
  ASSERT_EQ(iso.size(), 2u);
  EXPECT_NEAR(iso[0], 50, 10);
  EXPECT_NEAR(iso[1], 150, 10);
}

TEST(SuggestIsovalues, CtLikeGivesSkinAndBone) {
  // Padding at -1024 dominates; air around -1000, soft tissue around 40, bone around 1000.
  auto values = populations({{-1000, 30000}, {40, 40000}, {1000, 8000}}, 30);
  values.insert(values.end(), 200000, std::int16_t(-1024));
  const Histogram h = compute_histogram(volume_of(ScalarType::Int16, values), 256);
  const std::vector<double> iso = suggest_isovalues(h, 2);
  ASSERT_EQ(iso.size(), 2u);
  EXPECT_GT(iso[0], -900);
  EXPECT_LT(iso[0], -100);
  EXPECT_GT(iso[1], 150);
  EXPECT_LT(iso[1], 900);
}

TEST(SuggestIsovalues, BinaryMaskAndConstantVolume) {
  const std::vector<std::uint8_t> mask = {0, 0, 0, 0, 0, 0, 1, 1};
  const std::vector<double> iso =
      suggest_isovalues(compute_histogram(volume_of(ScalarType::UInt8, mask)), 2);
  ASSERT_EQ(iso.size(), 1u);  // two values allow one threshold
  EXPECT_NEAR(iso[0], 0.5, 1e-9);

  const std::vector<std::uint8_t> flat(10, 7);
  EXPECT_TRUE(suggest_isovalues(compute_histogram(volume_of(ScalarType::UInt8, flat))).empty());
  EXPECT_TRUE(suggest_isovalues(compute_histogram(volume_of(ScalarType::UInt8, mask)), 0).empty());
}

TEST(SuggestIsovalues, MoreThresholdsAreSorted) {
  const auto values = populations({{0, 5000}, {100, 5000}, {200, 5000}, {300, 5000}}, 5);
  const std::vector<double> iso =
      suggest_isovalues(compute_histogram(volume_of(ScalarType::Int16, values)), 3);
  ASSERT_EQ(iso.size(), 3u);
  EXPECT_NEAR(iso[0], 50, 10);
  EXPECT_NEAR(iso[1], 150, 10);
  EXPECT_NEAR(iso[2], 250, 10);
}

}  // namespace
}  // namespace isocast
