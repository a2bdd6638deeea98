// Bricking on the GL backend: a volume split into bricks that overlap by one voxel
// renders as it does in one texture. Bricks are forced small (GlOptions::max_brick_size) on
// volumes that fit one texture, so the unbricked GL render is the reference.
//
// Bounds:
// - texelFetch (the default): identical images, depth, layers, classes, T and sample counts.
//   Every sample reads the same 8 voxels from the brick holding its cell and does the same
//   arithmetic, so there is nothing to round differently.
// - hardware filtering: the texture unit gets the atlas coordinate (x + offset + 0.5) / atlas
//   size instead of (x + 0.5) / volume size, which rounds a few ulps apart before the filter's
//   own fractions. That is the kind of difference the GL and CPU backends have
//   (gl_parity_test.cpp), so the same bounds: hit/miss at most 0.05% of pixels, colour PSNR at
//   least 50 dB, sample counts within 0.1%. Measured on llvmpipe: 24 of 27 frames identical, the
//   int16 sphere one 8-bit step off in a few pixels (91 dB), the same sample counts.
#include <epoxy/gl.h>
#include <gtest/gtest.h>
#include <sys/mman.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <tuple>

#include "gl/egl_context.h"
#include "isocast/builtin.h"
#include "isocast/error.h"
#include "isocast/fidelity.h"
#include "isocast/io.h"
#include "isocast/render.h"
#include "frame_checks.h"
#include "test_support.h"

#ifdef ISOCAST_HAS_GL
#include "isocast/gl.h"

namespace isocast {
namespace {

using test::view;

constexpr double kMaxHitMissShare = 0.0005;
constexpr double kMinPsnrDb = 50;
constexpr double kCountTolerance = 0.001;

// One renderer per (brick size, fetch path), each with its own context, kept for the binary.
Renderer* gl_renderer(int brick_size, bool hardware_filtering, std::string* why) {
  static std::map<std::pair<int, bool>, std::unique_ptr<Renderer>> renderers;
  if (!gl_available(why)) return nullptr;
  auto& r = renderers[{brick_size, hardware_filtering}];
  if (!r) {
    GlOptions o;
    o.max_brick_size = brick_size;
    o.hardware_filtering = hardware_filtering;
    r = make_gl_renderer(o);
  }
  return r.get();
}

#define REQUIRE_GL() \
  std::string why_;  \
  if (!gl_renderer(0, false, &why_)) GTEST_SKIP() << "no OpenGL 4.5 context: " << why_;

// The box [lo, lo + dims) of `v`, with its geometry.
Volume crop(const Volume& v, Dims lo, Dims dims, const std::string& name) {
  Volume out = Volume::allocate(dims, v.type(), name);
  out.set_geometry(v.geometry());
  const std::size_t size = scalar_size(v.type());
  const auto* src = static_cast<const char*>(v.data());
  auto* dst = static_cast<char*>(out.data());
  const Dims& d = v.dims();
  for (std::int64_t k = 0; k < dims[2]; ++k)
    for (std::int64_t j = 0; j < dims[1]; ++j) {
      const std::size_t from = std::size_t(((lo[2] + k) * d[1] + lo[1] + j) * d[0] + lo[0]);
      const std::size_t to = std::size_t((k * dims[1] + j) * dims[0]);
      std::copy_n(src + from * size, std::size_t(dims[0]) * size, dst + to * size);
    }
  return out;
}

// The volume converted to another stored type (values rounded, as the parity test does).
Volume as_type(const Volume& v, ScalarType t, double scale, double offset) {
  Volume out = Volume::allocate(v.dims(), t, v.source + " as " + scalar_name(t));
  out.set_geometry(v.geometry());
  visit_scalar(out, [&](const auto* cdata) {
    using T = std::remove_cv_t<std::remove_pointer_t<decltype(cdata)>>;
    T* data = const_cast<T*>(cdata);
    for (std::size_t i = 0; i < v.voxel_count(); ++i)
      data[i] = T(std::round(v.as<float>()[i] * scale + offset));
  });
  return out;
}

// The first voxel of the second brick along each axis (bricks as few as fit brick_size, of equal
// size but the last): some above and some below the isovalue, so a brick boundary crosses the
// surface.
void expect_boundary_crosses_surface(const Volume& v, int brick_size, double iso) {
  const Dims& d = v.dims();
  for (int a = 0; a < 3; ++a) {
    ASSERT_GT(d[a], brick_size) << v.source << ": one brick along axis " << a;
    const std::int64_t bricks = (d[a] - 2) / (brick_size - 1) + 1;
    const std::int64_t plane = (d[a] - 2) / bricks + 1;
    bool above = false, below = false;
    for (std::int64_t u = 0; u < d[(a + 1) % 3]; ++u)
      for (std::int64_t w = 0; w < d[(a + 2) % 3]; ++w) {
        std::array<std::int64_t, 3> ijk{};
        ijk[a] = plane;
        ijk[(a + 1) % 3] = u;
        ijk[(a + 2) % 3] = w;
        (v.value(ijk[0], ijk[1], ijk[2]) >= iso ? above : below) = true;
      }
    EXPECT_TRUE(above && below) << v.source << ": brick boundary " << plane << " along axis " << a
                                << " misses the surface";
  }
}

void expect_close(std::uint64_t a, std::uint64_t b, const std::string& what) {
  EXPECT_LE(std::abs(double(a) - double(b)) / std::max(1.0, double(b)), kCountTolerance)
      << what << ": bricked " << a << ", unbricked " << b;
}

// Renders with and without bricks (brick_size voxels a side, expected_bricks of them), both
// methods, both fetch paths, and compares.
void check_bricked(const Volume& v, const std::vector<Surface>& surfaces, int brick_size,
                   int expected_bricks, const CameraParams& p, const std::string& name) {
  std::string why;
  const Camera cam = make_orbit_camera(v, p);
  for (bool hw : {false, true}) {
    Renderer& whole = *gl_renderer(0, hw, &why);
    Renderer& bricked = *gl_renderer(brick_size, hw, &why);
    RenderSettings s;
    s.surfaces = surfaces;
    for (int n : {0, 3, 5}) {
      s.method = n == 0 ? Method::Baseline : Method::TwoPass;
      s.n = std::max(n, 1);
      const std::string what = name + (hw ? " filtered" : " texelFetch") +
                               (n ? " two-pass n=" + std::to_string(n) : " baseline") + " az " +
                               std::to_string(int(p.azimuth_deg));
      const Frame a = whole.render(v, cam, s), b = bricked.render(v, cam, s);
      EXPECT_EQ(a.stats.bricks, 1) << what;
      EXPECT_EQ(b.stats.bricks, expected_bricks) << what;
      EXPECT_GT(a.stats.hit_pixels, 0u) << what;
      if (!hw) {
        test::expect_same_frame(b, a, what);
        EXPECT_EQ(b.stats.samples(), a.stats.samples()) << what;
        EXPECT_EQ(b.stats.samples_shading, a.stats.samples_shading) << what;
        EXPECT_EQ(b.stats.classes, a.stats.classes) << what;
        continue;
      }
      const Fidelity f = compare_frames(b, a, a.stats.step);
      EXPECT_LE(f.hit_miss_share(), kMaxHitMissShare) << what;
      EXPECT_GE(f.psnr_db, kMinPsnrDb) << what;
      expect_close(b.stats.samples(), a.stats.samples(), what + " samples");
      expect_close(b.stats.samples_shading, a.stats.samples_shading, what + " shading samples");
    }
  }
}

TEST(GlBricks, NonCubicTorusInTwelveBricksEqualsOneTexture) {
  REQUIRE_GL();
  const BuiltinVolume b = make_builtin("torus", 56);
  // 53 x 47 x 41 in bricks of 24 (stride 23): 3 x 2 x 2, the last ones partial; 47 - 1 = 2 * 23.
  const Volume v = crop(b.volume, {1, 4, 8}, {53, 47, 41}, "torus 53x47x41");
  expect_boundary_crosses_surface(v, 24, b.surfaces[0].value);
  for (const CameraParams& p : {view(20, 10, 96), view(115, -35, 88, true, 1.3)})
    check_bricked(v, b.surfaces, 24, 12, p, v.source);
}

TEST(GlBricks, TransparentShellsEqualOneTexture) {
  REQUIRE_GL();
  const BuiltinVolume b = make_builtin("shells", 64);
  const Volume v = crop(b.volume, {2, 3, 5}, {61, 58, 50}, "shells 61x58x50");
  expect_boundary_crosses_surface(v, 30, b.surfaces[0].value);
  check_bricked(v, b.surfaces, 30, 12, view(35, 20, 96), v.source);
}

// The integer views (uint8, int16) and the host's float conversion (float64) upload each
// brick's box from the volume's rows.
TEST(GlBricks, EveryUploadPathEqualsOneTexture) {
  REQUIRE_GL();
  const BuiltinVolume b = make_builtin("sphere", 40);
  const Volume sphere = crop(b.volume, {0, 2, 1}, {40, 37, 39}, "sphere 40x37x39");
  for (auto [type, scale, offset] :
       {std::tuple{ScalarType::UInt8, 4.0, 128.0}, std::tuple{ScalarType::Int16, 1000.0, 0.0},
        std::tuple{ScalarType::Float64, 1.0, 0.0}}) {
    const Volume v = as_type(sphere, type, scale, offset);
    const std::vector<Surface> surfaces{{offset + 0.5, {1, 0.8f, 0.6f, 1}}};
    expect_boundary_crosses_surface(v, 20, offset + 0.5);
    // Bricks of 20 (stride 19): 3 x 2 x 2.
    check_bricked(v, surfaces, 20, 12, view(30, 20, 80), v.source);
  }
}

TEST(GlBricks, CtHeadEqualsOneTexture) {
  REQUIRE_GL();
  const std::string path = test::data_dir() + "/ct/cranium.nrrd";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is absent (scripts/fetch_data.sh)";
  const Volume v = load_volume(path);
  // Bricks of 130 voxels: two along each axis of 256 or fewer.
  int expected = 1;
  for (int a = 0; a < 3; ++a) expected *= v.dims()[a] > 130 ? 2 : 1;
  for (double iso : {-400.0, 400.0})
    check_bricked(v, {{iso, {0.95f, 0.9f, 0.85f, 1}}}, 130, expected, view(120, 30, 128),
                  "CT head iso " + std::to_string(int(iso)));
}

// Bricks of 3 voxels (stride 2): 20 x 18 x 19 = 6840 of them, packed into an atlas many slots
// wide, so a brick's neighbours in the atlas are not its neighbours in the volume.
TEST(GlBricks, ThousandsOfTinyBricksEqualOneTexture) {
  REQUIRE_GL();
  const BuiltinVolume b = make_builtin("sphere", 40);
  const Volume v = crop(b.volume, {0, 2, 1}, {40, 37, 39}, "sphere 40x37x39");
  check_bricked(v, b.surfaces, 3, 6840, view(30, 20, 64), v.source);
}

TEST(GlBricks, ABrickSizeOfOneIsAnInputError) {
  EXPECT_THROW(make_gl_renderer(GlOptions{false, 1}), InputError);
  EXPECT_THROW(make_gl_renderer(GlOptions{false, -2}), InputError);
}

int max_3d_texture_size() {
  auto ctx = gl::EglContext::create();
  ctx->make_current();
  GLint max = 0;
  glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &max);
  ctx->release();
  return max;
}

// At the real GL_MAX_3D_TEXTURE_SIZE: a volume twice as long renders in two bricks (as the CPU
// renders it); one whose bricks do not fit one texture is refused, saying why.
TEST(GlBricks, BeyondTheMax3dTextureSizeRendersInBricks) {
  REQUIRE_GL();
  std::string why;
  Renderer& gl = *gl_renderer(0, false, &why);
  const int max = max_3d_texture_size();
  // 4 x 4 x (2 max - 1): two bricks that meet at the middle, where a slanted plane crosses.
  const std::int64_t nz = 2 * std::int64_t(max) - 1, mid = max - 1;
  Volume v = Volume::allocate({4, 4, nz}, ScalarType::UInt8, "twice-too-long");
  auto* data = v.as<std::uint8_t>();
  for (std::int64_t k = 0; k < nz; ++k)
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 4; ++i)
        data[(k * 4 + j) * 4 + i] =
            std::uint8_t(std::clamp<std::int64_t>(100 + 8 * i - 4 * j + (k - mid), 0, 255));
  RenderSettings s;
  s.surfaces = {{100.5, {1, 0.8f, 0.6f, 1}}};
  const Camera cam = make_orbit_camera(v, view(90, 0, 64, true, 60));
  const Frame g = gl.render(v, cam, s);
  EXPECT_EQ(g.stats.bricks, 2);
  const Frame c = make_cpu_renderer()->render(v, cam, s);
  ASSERT_GT(c.stats.hit_pixels, 0u);
  const Fidelity f = compare_frames(g, c, c.stats.step);
  EXPECT_LE(f.hit_miss_share(), kMaxHitMissShare);
  EXPECT_GE(f.psnr_db, kMinPsnrDb);
}

TEST(GlBricks, MoreBricksThanOneTextureHoldsIsAnInputErrorNamingTheLimit) {
  REQUIRE_GL();
  std::string why;
  Renderer& gl = *gl_renderer(0, false, &why);
  const int max = max_3d_texture_size();
  // (max + 1)^3 voxels: 8 bricks of (max / 2 + 1)^3, of which one texture holds one. The
  // volume is address space only: it is refused before its voxels are read (the cache key
  // reads 4096 of them, zero pages).
  const Dims d{max + 1, max + 1, max + 1};
  const std::size_t bytes = std::size_t(d[0]) * std::size_t(d[1]) * std::size_t(d[2]);
  void* p = mmap(nullptr, bytes, PROT_READ | PROT_WRITE,
                 MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
  if (p == MAP_FAILED) GTEST_SKIP() << "cannot reserve " << bytes << " bytes of address space";
  Volume v = Volume::wrap(d, ScalarType::UInt8, p,
                          std::shared_ptr<void>(p, [bytes](void* q) { munmap(q, bytes); }));
  v.source = "huge";
  RenderSettings s;
  s.surfaces = {{0.5, {}}};
  try {
    gl.render(v, make_orbit_camera(v, view(0, 0, 8)), s);
    FAIL() << "a volume of " << bytes << " voxels was accepted";
  } catch (const InputError& e) {
    const std::string m = e.what();
    const std::string size = std::to_string(max + 1);
    EXPECT_NE(m.find("huge: " + size + "x" + size + "x" + size + " uint8"), std::string::npos) << m;
    EXPECT_NE(m.find("needs 8 bricks"), std::string::npos) << m;
    EXPECT_NE(m.find("GL_MAX_3D_TEXTURE_SIZE is " + std::to_string(max)), std::string::npos) << m;
    EXPECT_NE(m.find("--backend cpu"), std::string::npos) << m;
  }
}

TEST(GlBricks, TheCliForcesABrickSizeAndTheStatsCountTheBricks) {
  REQUIRE_GL();
  auto stats_of = [](const std::string& name, const std::string& extra) {
    const std::string path = test::temp_path(name + ".json");
    const test::CliResult r = test::run_cli(
        "render --backend gl --volume builtin:torus --builtin-size 24 --size 40x40 --method "
        "twopass --n 3 --out " +
        test::temp_path("bricks.png") + " --stats " + path + " " + extra);
    EXPECT_EQ(r.status, 0) << r.err;
    std::ifstream f(path);
    return nlohmann::json::parse(f);
  };
  const auto whole = stats_of("whole", ""), bricked = stats_of("bricked", "--gl-brick-size 20");
  EXPECT_EQ(whole["bricks"], 1);
  EXPECT_EQ(bricked["bricks"], 8);  // 24 voxels in bricks of 20 (stride 19): 2 per axis
  EXPECT_EQ(bricked["samples"], whole["samples"]);
  EXPECT_EQ(bricked["hit_pixels"], whole["hit_pixels"]);
  const test::CliResult bad = test::run_cli("render --backend gl --gl-brick-size 1 --out " +
                                            test::temp_path("bricks1.png"));
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("brick size 1"), std::string::npos) << bad.err;
}

TEST(GlBricks, StatsJsonCountsTheBricks) {
  FrameStats s;
  EXPECT_EQ(nlohmann::json::parse(to_json(s)).count("bricks"), 0u) << "none on the CPU";
  s.bricks = 12;
  EXPECT_EQ(nlohmann::json::parse(to_json(s))["bricks"], 12);
}

}  // namespace
}  // namespace isocast

#else
TEST(GlBricks, NotBuilt) {
  GTEST_SKIP() << "built without the GL backend (ISOCAST_WITH_GL=OFF)";
}
#endif
