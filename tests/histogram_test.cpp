// Histograms, percentiles and suggested isovalues on volumes whose populations are known.
#include "isocast/histogram.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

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
