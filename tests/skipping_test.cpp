// Empty-space skipping (algorithm.md §6): the min-max pyramid against brute force, and every
// render with skipping against the same render marching every sample, bit for bit (colour,
// depth, layers, classes, T), on the views and volumes that break a cell walk: rays along the
// axes and through cell edges and corners, a camera inside the volume, sizes that are not
// multiples of a cell (down to 2x2x2), one-voxel-thin shells and filaments, several and
// transparent surfaces, and integer and float volumes with voxels exactly at the isovalue.
// GL variants of the same checks are in gl_parity_test.cpp.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>

#include "core/minmax_pyramid.h"
#include "cpu/ray_kernel.h"
#include "isocast/builtin.h"
#include "isocast/error.h"
#include "isocast/io.h"
#include "isocast/render.h"
#include "skipping_checks.h"
#include "test_support.h"

namespace isocast {
namespace {

using test::view;

RenderSettings with_step(RenderSettings s, double step) {
  s.step = step;
  return s;
}

// The range of pyramid cell c of level l, decoded from its words as the kernels decode it.
std::pair<double, double> stored_range(const MinMaxPyramid& p, int l, int x, int y, int z) {
  const auto& g = p.grid[l];
  const std::size_t cell = (std::size_t(z) * g[1] + y) * g[0] + x;
  const std::uint32_t* w = p.words.data() + p.offsets[l] + cell * p.words_per_cell;
  if (p.format == ISOCAST_RANGE_F32) {
    float lo, hi;
    std::memcpy(&lo, &w[0], 4);
    std::memcpy(&hi, &w[1], 4);
    return {lo, hi};
  }
  if (p.format == ISOCAST_RANGE_U16) return {double(w[0] & 0xFFFFu), double(w[0] >> 16)};
  return {double(std::int16_t(w[0] & 0xFFFFu)), double(std::int16_t(w[0] >> 16))};
}

template <class T>
Volume random_volume(Dims d, ScalarType type, double lo, double hi, unsigned seed) {
  Volume v = Volume::allocate(d, type);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(lo, hi);
  T* p = v.as<T>();
  for (std::size_t i = 0; i < v.voxel_count(); ++i) p[i] = T(u(rng));
  return v;
}

// Every cell of every level holds the range of its (S+1)^3 voxels (shared faces), clipped to
// the volume: the property skipping rests on.
void expect_ranges_are_the_voxels(const Volume& v, const std::vector<int>& cells) {
  const MinMaxPyramid p = build_minmax_pyramid(v, cells, 2);
  ASSERT_EQ(p.cells, cells);
  for (std::size_t l = 0; l < cells.size(); ++l) {
    const int s = cells[l];
    const auto& g = p.grid[l];
    for (int a = 0; a < 3; ++a)
      EXPECT_EQ(g[a], std::max<std::int64_t>(1, (v.dims()[a] - 1 + s - 1) / s));
    for (int z = 0; z < g[2]; ++z)
      for (int y = 0; y < g[1]; ++y)
        for (int x = 0; x < g[0]; ++x) {
          double lo = INFINITY, hi = -INFINITY;
          for (std::int64_t k = std::int64_t(z) * s;
               k <= std::min<std::int64_t>(z * s + s, v.dims()[2] - 1); ++k)
            for (std::int64_t j = std::int64_t(y) * s;
                 j <= std::min<std::int64_t>(y * s + s, v.dims()[1] - 1); ++j)
              for (std::int64_t i = std::int64_t(x) * s;
                   i <= std::min<std::int64_t>(x * s + s, v.dims()[0] - 1); ++i) {
                const double value = double(float(v.value(i, j, k)));
                lo = std::min(lo, value), hi = std::max(hi, value);
              }
          const auto [slo, shi] = stored_range(p, int(l), x, y, z);
          ASSERT_EQ(slo, lo) << "level " << l << " cell " << x << "," << y << "," << z;
          ASSERT_EQ(shi, hi) << "level " << l << " cell " << x << "," << y << "," << z;
        }
  }
}

TEST(MinMaxPyramid, EveryCellHoldsTheRangeOfItsVoxelsFacesIncluded) {
  expect_ranges_are_the_voxels(
      random_volume<std::int16_t>({23, 17, 9}, ScalarType::Int16, -3000, 3000, 1), {2, 8});
  expect_ranges_are_the_voxels(
      random_volume<std::uint8_t>({9, 16, 33}, ScalarType::UInt8, 0, 255, 2), {4, 16});
  expect_ranges_are_the_voxels(
      random_volume<std::int8_t>({5, 6, 7}, ScalarType::Int8, -128, 127, 3), {1, 2, 4});
  expect_ranges_are_the_voxels(
      random_volume<std::uint16_t>({31, 4, 12}, ScalarType::UInt16, 0, 65535, 4), {8});
  expect_ranges_are_the_voxels(random_volume<float>({13, 13, 13}, ScalarType::Float32, -1, 1, 5),
                               {4, 32});
  expect_ranges_are_the_voxels(random_volume<double>({2, 2, 2}, ScalarType::Float64, -1, 1, 6),
                               {4, 16});
  expect_ranges_are_the_voxels(
      random_volume<std::int32_t>({1, 1, 7}, ScalarType::Int32, -1e9, 1e9, 7), {2});
}

TEST(MinMaxPyramid, ACellWithANanIsAlwaysActive) {
  Volume v = random_volume<float>({9, 9, 9}, ScalarType::Float32, 0, 1, 8);
  v.as<float>()[5 + 9 * (5 + 9 * 5)] = NAN;  // in cell (1, 1, 1) only: voxels 4..8
  const MinMaxPyramid p = build_minmax_pyramid(v, {4}, 1);
  const auto [lo, hi] = stored_range(p, 0, 1, 1, 1);
  EXPECT_TRUE(std::isinf(lo) && lo < 0 && std::isinf(hi) && hi > 0);
  EXPECT_FALSE(std::isinf(stored_range(p, 0, 0, 0, 0).first));  // its neighbours are not
}

TEST(MinMaxPyramid, BadCellSidesAreInputErrors) {
  const Volume v = random_volume<float>({8, 8, 8}, ScalarType::Float32, 0, 1, 9);
  for (const std::vector<int>& bad :
       std::vector<std::vector<int>>{{}, {3}, {4, 4}, {8, 4}, {0}, {512}, {2, 4, 8, 16, 32}})
    EXPECT_THROW(build_minmax_pyramid(v, bad, 1), InputError);
  EXPECT_NO_THROW(build_minmax_pyramid(v, {1, 2, 4, 256}, 1));
}

TEST(MinMaxPyramid, IsBuiltOncePerVolumeAndSharedByCopies) {
  const BuiltinVolume b = make_builtin("torus", 24);
  bool built = false;
  const auto a = cached_minmax_pyramid(b.volume, {4, 32}, 1, &built);
  EXPECT_TRUE(built);
  const Volume copy = b.volume;
  const auto c = cached_minmax_pyramid(copy, {4, 32}, 1, &built);
  EXPECT_FALSE(built);
  EXPECT_EQ(a.get(), c.get());
  cached_minmax_pyramid(copy, {8}, 1, &built);
  EXPECT_TRUE(built) << "another cell size is another pyramid";
  Volume edited = b.volume;
  edited.modified();
  cached_minmax_pyramid(edited, {4, 32}, 1, &built);
  EXPECT_TRUE(built) << "modified() forgets what was derived from the voxels";
}

// ---------------------------------------------------------------- renders, CPU

class SkipEveryBuiltin : public testing::TestWithParam<std::string> {};

TEST_P(SkipEveryBuiltin, EqualsMarchingEverySampleForEveryMethodAndN) {
  auto cpu = make_cpu_renderer();
  const BuiltinVolume b = make_builtin(GetParam(), 45);  // 45 - 1: not a multiple of 8 or 32
  for (const CameraParams& p :
       {view(30, 20, 67), view(0, 0, 48, true), view(90, 0, 40, true), view(45, 35.26439, 53)}) {
    test::expect_skip_identical(*cpu, b.volume, test::settings_for(b.surfaces, Method::Baseline, 1),
                                p);
    for (int n : {1, 2, 3, 5, 7, 10})
      test::expect_skip_identical(*cpu, b.volume,
                                  test::settings_for(b.surfaces, Method::TwoPass, n), p);
  }
}

INSTANTIATE_TEST_SUITE_P(Builtins, SkipEveryBuiltin, testing::ValuesIn(builtin_names()));

TEST(Skipping, EveryCellLayoutGivesTheSameImage) {
  auto cpu = make_cpu_renderer();
  const BuiltinVolume b = make_builtin("filaments", 50);
  for (const std::vector<int>& cells : std::vector<std::vector<int>>{
           {1}, {2}, {4}, {8}, {16}, {256}, {2, 8}, {4, 32}, {8, 64}, {1, 4, 16, 64}})
    test::expect_skip_identical(*cpu, b.volume,
                                test::settings_for(b.surfaces, Method::TwoPass, 4, cells),
                                view(25, 15, 64));
}

// Rays exactly along each axis (orthographic presets), through the faces, edges and corners
// of cells (the volume's and the cells' planes at integer multiples of the cell side).
TEST(Skipping, AxisAlignedRaysThroughCellFacesEdgesAndCorners) {
  auto cpu = make_cpu_renderer();
  const BuiltinVolume b = make_builtin("shells", 33);
  for (const char* preset : {"anterior", "left", "superior"}) {
    CameraParams p = view(0, 0, 65, true);
    p.apply(*parse_view_preset(preset));
    for (const std::vector<int>& cells : std::vector<std::vector<int>>{{4, 32}, {1}, {8}})
      test::expect_skip_identical(*cpu, b.volume,
                                  test::settings_for(b.surfaces, Method::Baseline, 1, cells), p);
  }
}

TEST(Skipping, ACameraInsideTheVolume) {
  auto cpu = make_cpu_renderer();
  const BuiltinVolume b = make_builtin("noise", 40);
  Camera inside = make_orbit_camera(b.volume, view(20, 10, 72));
  inside.eye = inside.eye * 0.05;  // near the centre, inside the box
  for (Method m : {Method::Baseline, Method::TwoPass})
    test::expect_skip_identical(*cpu, b.volume, test::settings_for(b.surfaces, m, 3), inside);
}

// Surfaces one voxel thin, and tiny volumes: a shell and a rod of one voxel, 2x2x2.
TEST(Skipping, OneVoxelThinSurfacesAndTinyVolumes) {
  auto cpu = make_cpu_renderer();
  Volume shell = Volume::allocate({19, 21, 17}, ScalarType::UInt8);
  for (std::int64_t k = 0; k < 17; ++k)
    for (std::int64_t j = 0; j < 21; ++j)
      for (std::int64_t i = 0; i < 19; ++i) {
        const double r =
            std::sqrt(double((i - 9) * (i - 9) + (j - 10) * (j - 10) + (k - 8) * (k - 8)));
        const bool rod = i == 3 && j == 4;
        shell.as<std::uint8_t>()[(k * 21 + j) * 19 + i] = (std::abs(r - 6) < 0.5 || rod) ? 200 : 0;
      }
  const std::vector<Surface> s{{100, {1, 1, 1, 1}}};
  for (const CameraParams& p : {view(10, 10, 61), view(0, 0, 40, true), view(33, -27, 57)})
    for (Method m : {Method::Baseline, Method::TwoPass})
      test::expect_skip_identical(*cpu, shell, test::settings_for(s, m, 3, {2, 8}), p);
  Volume tiny = Volume::allocate({2, 2, 2}, ScalarType::Float32);
  tiny.as<float>()[7] = 1;
  for (const CameraParams& p : {view(30, 30, 33), view(0, 0, 20, true)})
    test::expect_skip_identical(*cpu, tiny,
                                test::settings_for({{0.25, {1, 1, 1, 1}}}, Method::Baseline, 1), p);
}

// Integer and float voxels exactly at the isovalue, several surfaces, transparent ones.
TEST(Skipping, VoxelsExactlyAtTheIsovalueAndTransparentLayers) {
  auto cpu = make_cpu_renderer();
  Volume i8 = random_volume<std::int8_t>({21, 18, 15}, ScalarType::Int8, -4, 4, 10);
  Volume u16 = random_volume<std::uint16_t>({17, 26, 11}, ScalarType::UInt16, 995, 1005, 11);
  Volume f32 = random_volume<float>({14, 14, 30}, ScalarType::Float32, -1, 1, 12);
  for (std::size_t i = 0; i < f32.voxel_count(); i += 3) f32.as<float>()[i] = 0.25f;
  const Rgba half{0.8f, 0.6f, 0.4f, 0.4f}, solid{1, 1, 1, 1};
  const std::vector<std::pair<const Volume*, std::vector<Surface>>> cases = {
      {&i8, {{2, solid}}},     {&i8, {{-3, half}, {0, half}, {3, solid}}},
      {&u16, {{1000, solid}}}, {&u16, {{998, half}, {1003, solid}}},
      {&f32, {{0.25, solid}}}, {&f32, {{0.25, half}, {0.9, half}}}};
  for (const auto& [v, surfaces] : cases)
    for (const CameraParams& p : {view(15, 40, 47), view(90, 0, 33, true)}) {
      test::expect_skip_identical(*cpu, *v,
                                  test::settings_for(surfaces, Method::Baseline, 1, {2, 8}), p);
      test::expect_skip_identical(*cpu, *v,
                                  test::settings_for(surfaces, Method::TwoPass, 4, {2, 8}), p);
    }
}

TEST(Skipping, TheRealScansEqualMarchingEverySample) {
  auto cpu = make_cpu_renderer();
  const int found = test::for_each_sample_scan([&](const Volume& v, const test::SampleScan& s) {
    for (const CameraParams& p : {view(35, 20, 96), view(180, 0, 64, true)}) {
      test::expect_skip_identical(*cpu, v, test::settings_for(s.surfaces, Method::Baseline, 1), p);
      for (int n : {2, 5, 9})
        test::expect_skip_identical(*cpu, v, test::settings_for(s.surfaces, Method::TwoPass, n), p);
    }
  });
  if (!found)
    GTEST_SKIP() << "no sample scans in " << test::data_dir() << " (scripts/fetch_data.sh)";
}

// A longer step than a voxel: consecutive samples read cells that do not touch, so the walk's
// boxes reach back across the gap.
TEST(Skipping, StepsLongerThanAVoxel) {
  auto cpu = make_cpu_renderer();
  const BuiltinVolume b = make_builtin("blobs", 48);
  for (double step : {1.7, 3.1, 9.0})
    test::expect_skip_identical(
        *cpu, b.volume,
        with_step(test::settings_for(b.surfaces, Method::Baseline, 1, {2, 8}), step),
        view(20, 30, 64));
}

// Without bisection a crossing's depth is the secant through the two samples around it, so
// the sample a march resumes with before a crossing must be the very one the full march took.
TEST(Skipping, WithoutRefinementTheResumedSampleIsTheFullMarchsOne) {
  auto cpu = make_cpu_renderer();
  for (const char* name : {"noise", "blobs", "shells"}) {
    const BuiltinVolume b = make_builtin(name, 46);
    for (const std::vector<int>& cells : std::vector<std::vector<int>>{{4, 32}, {2}, {8, 64}}) {
      RenderSettings s = test::settings_for(b.surfaces, Method::Baseline, 1, cells);
      s.refine_iterations = 0;
      for (const CameraParams& p : {view(30, 20, 64), view(0, 0, 40, true)}) {
        test::expect_skip_identical(*cpu, b.volume, s, p);
        s.method = Method::TwoPass;
        s.n = 4;
        test::expect_skip_identical(*cpu, b.volume, s, p);
        s.method = Method::Baseline;
      }
    }
  }
}

TEST(Skipping, TakesFarFewerSamplesAndSaysSoInItsStats) {
  auto cpu = make_cpu_renderer();
  const BuiltinVolume b = make_builtin("sphere", 64);
  RenderSettings s;
  s.surfaces = b.surfaces;
  s.method = Method::Baseline;
  const Camera cam = make_orbit_camera(b.volume, view(0, 0, 64));
  s.skip = SkipMode::None;
  const Frame plain = cpu->render(b.volume, cam, s);
  s.skip = SkipMode::MinMax;
  const Frame skipped = cpu->render(b.volume, cam, s);
  EXPECT_EQ(plain.stats.skip, SkipMode::None);
  EXPECT_EQ(plain.stats.skip_cells_visited, 0u);
  EXPECT_EQ(skipped.stats.skip, SkipMode::MinMax);
  EXPECT_GT(skipped.stats.skip_cells_visited, 0u);
  EXPECT_GT(skipped.stats.skip_bytes, 0u);
  EXPECT_LT(skipped.stats.voxel_reads() * 4, plain.stats.voxel_reads());
  EXPECT_EQ(to_json(skipped.stats).find("\"skip\": \"minmax\"") != std::string::npos, true);
}

}  // namespace
}  // namespace isocast

namespace isocast {
namespace {

// The walk itself, on the CPU kernel: its chunks cut the samples of a ray into consecutive
// runs, each sample in exactly one chunk, and every sample of a chunk it calls inactive reads
// voxels of an inactive cell, as the sampler computes the sample's position. Rays grazing cell
// faces (axis-aligned, tilted by a few ulps) are where a float DDA and the samples disagree.
TEST(SkippingWalk, InactiveChunksHoldOnlySamplesInInactiveCells) {
  Volume v = random_volume<float>({29, 22, 27}, ScalarType::Float32, 0, 1, 13);
  for (std::size_t i = 0; i < v.voxel_count(); ++i)  // sparse: mostly below the isovalue
    if (v.as<float>()[i] > 0.02f) v.as<float>()[i] *= 0.5f;
  const std::vector<Surface> surfaces{{0.49, {1, 1, 1, 1}}};
  const std::vector<int> cells{2, 8};
  const MinMaxPyramid pyr = build_minmax_pyramid(v, cells, 1);
  const cpu::Sampler<float> sampler(v);
  std::mt19937 rng(14);
  std::uniform_real_distribution<double> jitter(-1e-6, 1e-6);
  std::uint64_t chunks = 0, inactive = 0;
  for (int c = 0; c < 12; ++c) {
    CameraParams p = view(c * 60.0, c % 2 ? 0 : 30, 32, c % 6 < 3);
    if (c % 6 < 3)
      p.apply(std::array{ViewPreset::Anterior, ViewPreset::Left, ViewPreset::Superior}[c % 6]);
    Camera cam = make_orbit_camera(v, p);
    cam.forward = normalize(cam.forward + Vec3{jitter(rng), jitter(rng), jitter(rng)});
    RenderSettings s = test::settings_for(surfaces, Method::Baseline, 1, cells);
    s.skip_voxels = c >= 6;  // the walk down to voxel cells, and without it
    cpu::FrameSetup setup = cpu::make_frame_setup(v, cam, s);
    set_skip_params(setup.params, pyr, s);
    setup.pyramid = pyr.words.data();
    cpu::RayKernel<float> k(setup, sampler);
    for (int y = 0; y < 32; ++y)
      for (int x = 0; x < 32; ++x) {
        k.reset_result();
        k.make_ray(x + 0.5 * jitter(rng) * 1e6, y);
        if (k.r_count < 2) continue;
        k.walk_begin(0, k.r_count - 1, 1);
        int next = 0, ka = 0, kb = 0;
        bool act = false;
        while (k.walk_next(ka, kb, act)) {
          ++chunks;
          ASSERT_EQ(ka, next) << "chunks follow each other";
          ASSERT_GE(kb, ka);
          next = kb + 1;
          if (act) continue;
          ++inactive;
          for (int s2 = ka; s2 <= kb; ++s2) {
            shader::ivec3 lo, hi;
            k.cell_of(0, s2, lo, hi);  // its voxel cell
            ASSERT_FALSE(k.level_active(0, lo))
                << "sample " << s2 << " of an inactive chunk reads an active voxel cell";
          }
        }
        ASSERT_EQ(next, k.r_count) << "the chunks cover the whole ray";
      }
  }
  EXPECT_GT(inactive, chunks / 4) << "the volume should leave much to skip";
  EXPECT_GT(chunks, 10000u);
  std::printf("[walk] %llu chunks, %llu inactive\n", (unsigned long long)chunks, (unsigned long long)inactive);
}

}  // namespace
}  // namespace isocast

namespace isocast {
namespace {

// box_active over voxel cells, which the CPU decides from the range of all the box's voxels
// (kernel_walk.glsl box_range_active): the same answer as its cells tested one by one, on
// int16 voxels with isovalues at a voxel's value, just inside and just outside the 8 ulps every
// range is widened by, several at once, and on float voxels with a NaN.
// Returns how many of its random boxes were active and how many not.
template <class T>
std::array<int, 2> expect_boxes_decide_as_their_cells(const Volume& v,
                                                      const std::vector<Surface>& surfaces) {
  const Camera cam = make_orbit_camera(v, view(30, 20, 16, false));
  RenderSettings s = test::settings_for(surfaces, Method::Baseline, 1, {2});
  const cpu::FrameSetup setup = cpu::make_frame_setup(v, cam, s);
  const cpu::Sampler<T> sampler(v);
  cpu::RayKernel<T> k(setup, sampler);
  const auto d = v.dims();
  std::mt19937 rng(3);
  int active = 0, inactive = 0;
  for (int b = 0; b < 4000; ++b) {
    shader::ivec3 lo, hi;
    for (int a = 0; a < 3; ++a) {
      const int cells = std::max(int(d[a]) - 1, 1);
      const int x = int(rng() % cells), y = int(rng() % cells);
      lo[a] = std::min(x, y), hi[a] = std::min(std::max(x, y), lo[a] + 2);
    }
    bool any = false;
    for (int z = lo.z; z <= hi.z; ++z)
      for (int y = lo.y; y <= hi.y; ++y)
        for (int x = lo.x; x <= hi.x; ++x) any = any || k.level_active(0, shader::ivec3(x, y, z));
    EXPECT_EQ(k.box_active(0, lo, hi), any)
        << "box " << lo.x << " " << lo.y << " " << lo.z << " .. " << hi.x << " " << hi.y << " "
        << hi.z;
    (any ? active : inactive)++;
  }
  return {active, inactive};
}

TEST(SkippingWalk, ABoxOfVoxelCellsIsActiveWhereOneOfItsCellsIs) {
  // Mostly 0, with voxels of 1000 scattered: boxes that hold none, one, or several.
  Volume v = Volume::allocate({13, 11, 9}, ScalarType::Int16);
  std::mt19937 rng(21);
  for (std::size_t i = 0; i < v.voxel_count(); ++i)
    v.as<std::int16_t>()[i] = std::int16_t(rng() % 40 == 0 ? 1000 : rng() % 60 == 0 ? -1000 : 0);
  const float pad = 1000.0f * 9.5367431640625e-07f;  // kernel_walk.glsl range_active's
  for (const double iso : {1000.0, 500.0, 1000.0 + 0.5 * pad, 0.0, -3.0}) {
    SCOPED_TRACE(testing::Message() << "isovalue " << iso);
    const auto [active, inactive] =
        expect_boxes_decide_as_their_cells<std::int16_t>(v, {{iso, {1, 1, 1, 1}}});
    EXPECT_GT(active, 100);
    if (iso != 0.0) {  // at 0, every box holds a cell of 0s
      EXPECT_GT(inactive, 100);
    }
  }
  // Past the margin of the largest voxel: no box is active.
  EXPECT_EQ(expect_boxes_decide_as_their_cells<std::int16_t>(v, {{1000.0 + 2.0 * pad, {}}})[0], 0);
  const auto [active, inactive] = expect_boxes_decide_as_their_cells<std::int16_t>(
      v, {{1000.0 + 2.0 * pad, {1, 1, 1, 1}}, {-500.0, {1, 1, 1, 1}}});
  EXPECT_GT(active, 100);
  EXPECT_GT(inactive, 100);
  // An isovalue in the box's margin but in no cell's: 10, 500, 1000 along x. Just under 10 by
  // 0.9 of the box's pad (1000's), more than the pad of the cell of 10 and 500.
  Volume ramp = Volume::allocate({4, 2, 2}, ScalarType::Int16);
  for (std::size_t i = 0; i < ramp.voxel_count(); ++i)
    ramp.as<std::int16_t>()[i] = std::array<std::int16_t, 4>{10, 500, 1000, 1000}[i % 4];
  {
    const Camera cam = make_orbit_camera(ramp, view(30, 20, 16, false));
    const double iso = 10.0 - 0.9 * pad;
    const cpu::FrameSetup setup = cpu::make_frame_setup(
        ramp, cam, test::settings_for({{iso, {1, 1, 1, 1}}}, Method::Baseline, 1, {2}));
    const cpu::Sampler<std::int16_t> sampler(ramp);
    cpu::RayKernel<std::int16_t> k(setup, sampler);
    EXPECT_FALSE(k.level_active(0, shader::ivec3(0, 0, 0)));
    EXPECT_FALSE(k.box_active(0, shader::ivec3(0, 0, 0), shader::ivec3(2, 0, 0)));
  }
  Volume f = random_volume<float>({9, 7, 6}, ScalarType::Float32, -1, 1, 22);
  for (std::size_t i = 0; i < f.voxel_count(); ++i) f.as<float>()[i] = f.as<float>()[i] * 0.4f;
  for (std::size_t i = 0; i < f.voxel_count(); i += 37) f.as<float>()[i] = 0.9f;
  f.as<float>()[5 * 9 * 7 + 3 * 9 + 4] = std::numeric_limits<float>::quiet_NaN();
  const auto [f_active, f_inactive] =
      expect_boxes_decide_as_their_cells<float>(f, {{0.5, {1, 1, 1, 1}}});
  EXPECT_GT(f_active, 100);
  EXPECT_GT(f_inactive, 100);
}

}  // namespace
}  // namespace isocast
