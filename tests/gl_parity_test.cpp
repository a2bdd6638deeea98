// The GL backend against the CPU reference: the same images within float rounding,
// the same classes and sample counts, and its two-pass at n = 1 equal to its own baseline.
//
// Bounds, from measurements on llvmpipe (Mesa 22.3; the totals print as "[gl parity]"):
// - hit/miss mismatches at most 0.05% of pixels (the bound). Measured over 86 frames
//   (1.25 M pixels: 6 built-ins, 7 scalar types, the CT head at -400 and 400, transparent
//   shells; baseline and two-pass n = 1, 3, 5; perspective and ortho): none.
// - colour PSNR at least 50 dB. The rays differ only in float rounding (the CPU builds them in
//   double, the kernels in float), so samples move by ~1e-6 voxel and colours by at most one
//   8-bit step: measured 88.5 dB at worst. Such a difference moves a crossing to the next
//   lattice interval only when the surface passes within ~1e-3 step of a sample: measured in 8
//   of 1.25 M first hits (0.0006%). Where that flips a grazing ray to a miss or another layer,
//   one full-scale pixel in a 128x128 image alone gives 10 log10(16384) = 42 dB; 50 dB allows
//   a few per mille of one-step pixels but no such outlier, which the hit/miss bound covers.
// - samples, shading samples and per-class pixel and sample counts within 0.1% of the CPU's:
//   a moved crossing changes one ray's count by a few samples (measured: at most 0.0011%).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cpu/ray_kernel.h"
#include "gl/egl_context.h"
#include "gl/shader_program.h"
#include "isocast/adaptive.h"
#include "isocast/builtin.h"
#include "isocast/error.h"
#include "isocast/fidelity.h"
#include "isocast/io.h"
#include "isocast/render.h"
#include "certify_checks.h"
#include "skipping_checks.h"
#include "test_support.h"

#ifdef ISOCAST_HAS_GL
#include "isocast/gl.h"

namespace isocast {
namespace {

constexpr double kMaxHitMissShare = 0.0005;
constexpr double kMinPsnrDb = 50;
constexpr double kCountTolerance = 0.001;

// One renderer for the whole binary: a context and the compiled programs are reused.
Renderer* gl_renderer(std::string* why) {
  static std::unique_ptr<Renderer> r;
  static std::string info;
  static bool tried = false;
  if (!tried) {
    tried = true;
    if (gl_available(&info)) r = make_gl_renderer();
  }
  *why = info;
  return r.get();
}

#define REQUIRE_GL(var)               \
  std::string why_;                   \
  Renderer* var = gl_renderer(&why_); \
  if (!var) GTEST_SKIP() << "no OpenGL 4.5 context: " << why_;

using test::view;

// f() on the GL backend's fast path, without its sample counters.
template <class F>
Frame without_counters(Renderer& gl, F&& f) {
  RendererOptions o;
  o.gl.count_samples = false;
  gl.set_options(o);
  Frame frame = f();
  gl.set_options({});
  return frame;
}

// Pixels whose first hit lies in a different lattice interval on the two backends: the float
// differences of the rays moved the crossing across a sample (t_in and h from the CPU's ray).
std::uint64_t moved_crossings(const Frame& a, const Frame& b, const Volume& v, const Camera& cam,
                              const RenderSettings& s) {
  const cpu::FrameSetup setup = cpu::make_frame_setup(v, cam, s);
  std::uint64_t moved = 0;
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      const float da = a.depth.at(x, y), db = b.depth.at(x, y);
      if (std::isinf(da) || std::isinf(db)) continue;
      cpu::RayLattice ray(setup);
      ray.make_ray(x, y);
      const double ka = std::floor((da - ray.r_t_in) / ray.r_h),
                   kb = std::floor((db - ray.r_t_in) / ray.r_h);
      moved += ka != kb;
    }
  return moved;
}

struct Totals {
  std::uint64_t pixels = 0, hit_miss = 0, moved = 0, frames = 0;
  double min_psnr = INFINITY, max_sample_diff = 0;
  ~Totals() {
    if (frames)
      std::printf(
          "[gl parity] %llu frames, %llu pixels: %llu hit/miss mismatches, %llu first "
          "hits in another lattice interval (%.4f%%), min PSNR %.1f dB, max sample-count "
          "difference %.4f%%\n",
          (unsigned long long)frames, (unsigned long long)pixels, (unsigned long long)hit_miss,
          (unsigned long long)moved, 100.0 * double(moved) / double(pixels), min_psnr,
          100 * max_sample_diff);
  }
};
Totals totals;

void expect_close_counts(std::uint64_t a, std::uint64_t b, const std::string& what) {
  const double diff = std::abs(double(a) - double(b)) / std::max(1.0, double(b));
  EXPECT_LE(diff, kCountTolerance) << what << ": gl " << a << ", cpu " << b;
  if (what.find("samples") != std::string::npos)
    totals.max_sample_diff = std::max(totals.max_sample_diff, diff);
}

// Renders with both backends and checks the bounds; returns the GL frame.
Frame check_parity(Renderer& gl, const Volume& v, const Camera& cam, const RenderSettings& s,
                   const std::string& what) {
  auto cpu = make_cpu_renderer();
  const Frame g = gl.render(v, cam, s);
  const Frame c = cpu->render(v, cam, s);
  const Fidelity f = compare_frames(g, c, c.stats.step);
  const std::uint64_t moved = moved_crossings(g, c, v, cam, s);
  totals.frames++;
  totals.pixels += f.pixels;
  totals.hit_miss += f.hit_miss_mismatch;
  totals.moved += moved;
  totals.min_psnr = std::min(totals.min_psnr, f.psnr_db);
  EXPECT_LE(f.hit_miss_share(), kMaxHitMissShare) << what;
  EXPECT_GE(f.psnr_db, kMinPsnrDb) << what;
  EXPECT_EQ(g.stats.backend, Backend::Gl);
  EXPECT_FALSE(g.stats.renderer.empty());
  expect_close_counts(g.stats.samples(), c.stats.samples(), what + " samples");
  expect_close_counts(g.stats.samples_shading, c.stats.samples_shading, what + " shading samples");
  for (int k = 0; k < kPixelClassCount; ++k) {
    const std::string cls = what + " " + pixel_class_name(PixelClass(k));
    expect_close_counts(g.stats.classes[k].pixels, c.stats.classes[k].pixels, cls + " pixels");
    expect_close_counts(g.stats.classes[k].samples, c.stats.classes[k].samples, cls + " samples");
  }
  if (s.method == Method::TwoPass) {
    EXPECT_EQ(g.aux_depth.width, c.aux_depth.width) << what;
    EXPECT_EQ(g.aux_layer.height, c.aux_layer.height) << what;
  }
  return g;
}

void check_methods(Renderer& gl, const Volume& v, const std::vector<Surface>& surfaces,
                   const CameraParams& p, const std::string& name,
                   Intersect intersect = Intersect::Exact) {
  const Camera cam = make_orbit_camera(v, p);
  RenderSettings s;
  s.surfaces = surfaces;
  s.intersect = intersect;
  s.method = Method::Baseline;
  // The paper's method: the class and sample counts then follow T alone. Certified starts
  // depend on the beam walk's float steps, which round differently on the GPU; its images are
  // checked against the GL baseline bit for bit (GlCertify).
  s.certify = false;
  const std::string where = name + " " + intersect_name(intersect) + " " +
                            std::to_string(p.width) + "px az " +
                            std::to_string(int(p.azimuth_deg)) + (p.orthographic ? " ortho" : "");
  const Frame base = check_parity(gl, v, cam, s, where + " baseline");
  s.method = Method::TwoPass;
  for (int n : {1, 3, 5}) {
    s.n = n;
    const Frame two = check_parity(gl, v, cam, s, where + " two-pass n=" + std::to_string(n));
    if (n == 1) test::expect_same_image(two, base, where);  // GL two-pass at n = 1: the baseline
  }
}

class GlEveryBuiltin : public testing::TestWithParam<std::string> {};

TEST_P(GlEveryBuiltin, MatchesTheCpuReference) {
  REQUIRE_GL(gl);
  const BuiltinVolume b = make_builtin(GetParam(), 56);
  for (const CameraParams& p : {view(20, 10, 128), view(40, 25, 120, true, 1.2)})
    check_methods(*gl, b.volume, b.surfaces, p, GetParam());
}

INSTANTIATE_TEST_SUITE_P(Builtins, GlEveryBuiltin, testing::ValuesIn(builtin_names()));

// Every texture format: the sphere's field in each stored type.
TEST(GlParity, EveryScalarTypeMatchesTheCpuReference) {
  REQUIRE_GL(gl);
  const BuiltinVolume b = make_builtin("sphere", 48);
  const float* src = b.volume.as<float>();
  for (ScalarType t : {ScalarType::UInt8, ScalarType::Int8, ScalarType::UInt16, ScalarType::Int16,
                       ScalarType::UInt32, ScalarType::Int32, ScalarType::Float64}) {
    Volume v = Volume::allocate(b.volume.dims(), t, std::string("sphere as ") + scalar_name(t));
    v.set_geometry(b.volume.geometry());
    const bool is_signed = t == ScalarType::Int8 || t == ScalarType::Int16 ||
                           t == ScalarType::Int32 || t == ScalarType::Float64;
    // Signed types straddle 0 (and reach the type's minimum); unsigned ones are offset.
    const double scale = t == ScalarType::Int8 || t == ScalarType::UInt8 ? 4 : 1000;
    const double offset = is_signed ? 0 : 128 * scale;
    double iso = offset;
    visit_scalar(v, [&](const auto* cdata) {
      using T = std::remove_cv_t<std::remove_pointer_t<decltype(cdata)>>;
      T* data = const_cast<T*>(cdata);
      const double lo = double(std::numeric_limits<T>::lowest()),
                   hi = double(std::numeric_limits<T>::max());
      for (std::size_t i = 0; i < v.voxel_count(); ++i)
        data[i] = T(std::clamp(std::round(src[i] * scale + offset), lo, hi));
    });
    RenderSettings s;
    s.surfaces = {{iso + 0.5, {1, 0.8f, 0.6f, 1}}};
    // Uncertified, as check_methods: the class counts then follow T alone (the CPU's beams come
    // in blocks, the GPU's one a cell); certified, the GL image is the GL plain baseline's.
    s.certify = false;
    const Camera cam = make_orbit_camera(v, view(30, 20, 96));
    check_parity(*gl, v, cam, s, v.source + " baseline");
    s.method = Method::TwoPass;
    s.n = 3;
    check_parity(*gl, v, cam, s, v.source + " two-pass n=3");
    test::expect_certified_exact(*gl, v, s.surfaces, 3, view(30, 20, 96));
  }
}

TEST(GlParity, CtHeadSkinAndBoneMatchTheCpuReference) {
  REQUIRE_GL(gl);
  const std::string path = test::data_dir() + "/ct/cranium.nrrd";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is absent (scripts/fetch_data.sh)";
  const Volume v = load_volume(path);
  for (double iso : {-400.0, 400.0})
    for (const CameraParams& p : {view(0, 0, 128), view(120, 30, 128)})
      for (Intersect mode : {Intersect::Exact, Intersect::Sampled})
        check_methods(*gl, v, {{iso, {0.95f, 0.9f, 0.85f, 1}}}, p,
                      "CT head iso " + std::to_string(int(iso)), mode);
}

// Growth's rounds (ISOCAST_METHOD_GROW) against the CPU's: the same pixels found, in the same
// number of rounds, on views where it finds many; and it lowers GL's own mismatches as much.
TEST(GlParity, GrowthMatchesTheCpuReference) {
  REQUIRE_GL(gl);
  auto cpu = make_cpu_renderer();
  const BuiltinVolume b = make_builtin("filaments", 96);
  for (int n : {4, 8}) {
    const Camera cam = make_orbit_camera(b.volume, view(25, 10, 160));
    RenderSettings s;  // growth serves the paper's method: certified two-pass needs none
    s.surfaces = b.surfaces;
    s.method = Method::Baseline;
    s.certify = false;
    s.intersect = Intersect::Sampled;  // growth marches the sampled lattice
    const Frame base = gl->render(b.volume, cam, s);
    s.method = Method::TwoPass;
    s.n = n;
    const std::string where = "filaments growth n=" + std::to_string(n);
    const Frame g = check_parity(*gl, b.volume, cam, s, where);
    const Frame c = cpu->render(b.volume, cam, s);
    EXPECT_GT(c.stats.growth.hits, 10u) << where;
    EXPECT_NEAR(double(g.stats.growth.hits), double(c.stats.growth.hits), 2) << where;
    EXPECT_NEAR(double(g.stats.growth.pixels), double(c.stats.growth.pixels), 2) << where;
    EXPECT_EQ(g.stats.growth.rounds, c.stats.growth.rounds) << where;
    s.growth = false;
    const Frame plain = gl->render(b.volume, cam, s);
    EXPECT_LT(compare_frames(g, base, base.stats.step).hit_miss_mismatch,
              compare_frames(plain, base, base.stats.step).hit_miss_mismatch)
        << where;
  }
}

TEST(GlParity, TransparentLayersMatchTheCpuReference) {
  REQUIRE_GL(gl);
  const BuiltinVolume b = make_builtin("shells", 64);
  for (const CameraParams& p : {view(10, 5, 128), view(60, -20, 112, true)})
    check_methods(*gl, b.volume, b.surfaces, p, "shells 64");
}

// Skipping on the GL backend: its renders with the pyramid equal its own renders marching every
// sample, bit for bit (tests/skipping_test.cpp does the same on the CPU): every built-in, rays
// along the axes, several cell layouts, transparent layers, int8 / uint16 / float data, the
// texture unit's filter, bricks.
TEST(GlSkipping, EqualsMarchingEverySampleOnTheGlBackend) {
  REQUIRE_GL(gl);
  for (const std::string& name : builtin_names()) {
    const BuiltinVolume b = make_builtin(name, 37);
    for (const CameraParams& p : {view(30, 20, 41), view(0, 0, 33, true)}) {
      test::expect_skip_identical(*gl, b.volume, test::settings_for(b.surfaces), p);
      for (int n : {1, 3, 8})
        test::expect_skip_identical(*gl, b.volume,
                                    test::settings_for(b.surfaces, Method::TwoPass, n), p);
    }
  }
  const BuiltinVolume shells = make_builtin("shells", 33);
  for (const std::vector<int>& cells : std::vector<std::vector<int>>{{1}, {2, 8}, {8, 64}}) {
    RenderSettings s = test::settings_for(shells.surfaces, Method::TwoPass, 4, cells);
    s.refine_iterations = 0;  // the depth is then the secant of the samples around a crossing
    test::expect_skip_identical(*gl, shells.volume, s, view(45, 35.26439, 40));
  }
  for (ScalarType t : {ScalarType::Int8, ScalarType::UInt16, ScalarType::Float32}) {
    const BuiltinVolume b = make_builtin("blobs", 31);
    Volume v = Volume::allocate(b.volume.dims(), t);
    for (std::size_t i = 0; i < v.voxel_count(); ++i) {
      const float f = b.volume.as<float>()[i];
      const double q = std::round(std::clamp(double(f) * 40, -100.0, 100.0));
      if (t == ScalarType::Int8) v.as<std::int8_t>()[i] = std::int8_t(q);
      if (t == ScalarType::UInt16) v.as<std::uint16_t>()[i] = std::uint16_t(q + 1000);
      if (t == ScalarType::Float32) v.as<float>()[i] = float(q);
    }
    const double offset = t == ScalarType::UInt16 ? 1000 : 0;  // isovalues that voxels take
    const Rgba half{0.8f, 0.6f, 0.4f, 0.4f}, solid{1, 1, 1, 1};
    test::expect_skip_identical(
        *gl, v, test::settings_for({{offset + 5, half}, {offset + 20, solid}}), view(15, 40, 35));
  }
}

// Certified two-pass on the GL backend equals the GL plain baseline bit for bit: every built-in
// (ribs too), the CT head, n = 2..10.
TEST(GlCertify, EqualsThePlainBaselineOnTheGlBackend) {
  REQUIRE_GL(gl);
  for (const std::string& name : builtin_names()) {
    const BuiltinVolume b = make_builtin(name, 45);
    for (const CameraParams& p : {view(30, 20, 77), view(0, 0, 64, true)})
      for (int n : {2, 3, 5, 7, 10}) test::expect_certified_exact(*gl, b.volume, b.surfaces, n, p);
  }
  const std::string path = test::data_dir() + "/ct/cranium.nrrd";
  if (!std::ifstream(path)) GTEST_SKIP() << "no CT head in " << test::data_dir();
  const Volume v = load_volume(path);
  for (double iso : {-400.0, 400.0})
    for (int n : {2, 5, 9})
      test::expect_certified_exact(*gl, v, {{iso, {0.95f, 0.9f, 0.85f, 1}}}, n, view(120, 0, 128));
}

TEST(GlSkipping, TheTextureFilterAndBricksSkipAsTheyMarch) {
  REQUIRE_GL(gl);
  const BuiltinVolume b = make_builtin("torus", 41);
  RendererOptions o;
  o.gl.hardware_filtering = true;
  gl->set_options(o);
  test::expect_skip_identical(*gl, b.volume, test::settings_for(b.surfaces, Method::TwoPass, 3),
                              view(20, 60, 40));
  o.gl.hardware_filtering = false;
  o.gl.max_brick_size = 16;
  gl->set_options(o);
  test::expect_skip_identical(*gl, b.volume, test::settings_for(b.surfaces, Method::TwoPass, 3),
                              view(20, 60, 40));
  gl->set_options({});
}

TEST(GlStats, TheFastPathGivesTheSameImagesWithoutCounters) {
  REQUIRE_GL(gl);
  const BuiltinVolume b = make_builtin("torus", 48);
  const Camera cam = make_orbit_camera(b.volume, view(15, 35, 100));
  RenderSettings s;
  s.surfaces = b.surfaces;
  s.method = Method::TwoPass;
  s.n = 4;
  const Frame counted = gl->render(b.volume, cam, s);
  const Frame fast = without_counters(*gl, [&] { return gl->render(b.volume, cam, s); });
  EXPECT_EQ(fast.color.pixels, counted.color.pixels);
  EXPECT_EQ(fast.depth.pixels, counted.depth.pixels);
  EXPECT_EQ(fast.pixel_class.pixels, counted.pixel_class.pixels);
  EXPECT_EQ(fast.stats.voxel_reads(), 0u);
  EXPECT_GT(counted.stats.voxel_reads(), 0u);
  for (int c = 0; c < kPixelClassCount; ++c)  // from the class image
    EXPECT_EQ(fast.stats.classes[c].pixels, counted.stats.classes[c].pixels);
  EXPECT_GE(fast.stats.time_ms, 0.0);
}

TEST(GlAdaptive, TheAsynchronousAnalysisOfTMatchesTheCpuAnalysis) {
  REQUIRE_GL(gl);
  const BuiltinVolume b = make_builtin("blobs", 56);
  const Camera cam = make_orbit_camera(b.volume, view(20, 10, 120));
  RenderSettings s;
  s.surfaces = b.surfaces;
  s.method = Method::TwoPass;
  s.n = 5;
  s.analyze_aux = true;
  // The analysis is part of the fast path.
  const Frame f = without_counters(*gl, [&] { return gl->render(b.volume, cam, s); });
  ASSERT_TRUE(f.stats.analysis);
  const AuxAnalysis gl_side = f.stats.analysis->aux;
  const AuxAnalysis cpu_side = analyze_aux(f.aux_layer);  // T as read back with the frame
  EXPECT_EQ(gl_side.lone, cpu_side.lone);
  EXPECT_EQ(gl_side.tooth, cpu_side.tooth);
  EXPECT_EQ(gl_side.hits, cpu_side.hits);
  EXPECT_GT(gl_side.lone + gl_side.tooth, 0u) << "small blobs make lone and tooth texels";
  // And the controller runs on the GL backend as on the CPU (two-pass: its probe may otherwise
  // pick the baseline for this small image).
  ControllerParams twopass;
  twopass.choose_method = false;
  AdaptiveRenderer adaptive(*gl, twopass);
  const Frame a = adaptive.render(b.volume, cam, s);
  EXPECT_TRUE(a.stats.analysis);
  EXPECT_GE(a.stats.next_n, 1);
}

// Volumes beyond GL_MAX_3D_TEXTURE_SIZE: tests/gl_bricking_test.cpp.

TEST(GlSettings, BadSettingsAreInputErrors) {
  REQUIRE_GL(gl);
  const BuiltinVolume b = make_builtin("sphere", 16);
  const Camera cam = make_orbit_camera(b.volume, view(0, 0, 16));
  RenderSettings s;
  EXPECT_THROW(gl->render(b.volume, cam, s), InputError);  // no surface
  s.surfaces = b.surfaces;
  s.method = Method::TwoPass;
  s.n = 0;
  EXPECT_THROW(gl->render(b.volume, cam, s), InputError);
  s.n = 2;
  s.cull_footprint = 3;
  EXPECT_THROW(gl->render(b.volume, cam, s), InputError);
}

TEST(GlShaders, ACompileErrorNamesTheShaderFileAndLine) {
  REQUIRE_GL(gl);
  auto ctx = gl::EglContext::create();
  ctx->make_current();
  // raycast.comp without gl_volume.glsl: its first use of FrameParams P fails to compile.
  try {
    gl::ShaderProgram::compute({"ISOCAST_METHOD_BASELINE 1"},
                               {"shim.h", "contract.h", "raycast.comp"});
    ADD_FAILURE() << "an incomplete shader compiled";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("shaders/raycast.comp:"), std::string::npos) << m;
    EXPECT_NE(m.find("OpenGL"), std::string::npos) << m;
  }
  ctx->release();
}

TEST(GlShaders, CompilerLogsNameTheFileAndLine) {
  const std::vector<gl::SourceSpan> spans{
      {"<preamble>", 1, 3}, {"shaders/contract.h", 4, 100}, {"shaders/raycast.comp", 104, 50}};
  EXPECT_EQ(gl::map_log_locations("0:2(3): error: x\n", spans), "<preamble>:2(3): error: x\n");
  EXPECT_EQ(gl::map_log_locations("0:140(7): error: y\n", spans),
            "shaders/raycast.comp:37(7): error: y\n");
  EXPECT_EQ(gl::map_log_locations("0(104) : error C0000: z\n", spans),
            "shaders/raycast.comp:1 : error C0000: z\n");
  EXPECT_EQ(gl::map_log_locations("no location\n", spans), "no location\n");
}

std::string read_text(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

TEST(GlCli, RenderWithTheGlBackendNamesItAndItsRendererInTheStats) {
  REQUIRE_GL(gl);
  const std::string stats = test::temp_path("gl_cli_stats.json"), png = test::temp_path("gl.png");
  const std::string cmd = std::string(ISOCAST_CLI) +
                          " render --backend gl --volume builtin:sphere --builtin-size 24 "
                          "--size 40x32 --method twopass --n 3 --compare-baseline --out " +
                          png + " --stats " + stats + " > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const auto j = nlohmann::json::parse(read_text(stats));
  EXPECT_EQ(j["backend"], "gl");
  EXPECT_NE(j["renderer"].get<std::string>().find("OpenGL"), std::string::npos);
  EXPECT_EQ(j["fidelity"]["hit_miss_mismatch"], 0);
  EXPECT_TRUE(std::filesystem::exists(png));
}

TEST(GlCli, WithoutAContextGlSaysWhatWasTriedAndAutoFallsBackToCpu) {
  // glvnd's libEGL loads no vendor library when pointed at a missing one: no EGL at all.
  const std::string err = test::temp_path("gl_cli_err.txt"), stats = test::temp_path("auto.json");
  const std::string env = "__EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent/none.json ";
  const std::string args = " --volume builtin:sphere --builtin-size 16 --size 16x16 --out " +
                           test::temp_path("none.png");
  const int rc = std::system(
      (env + ISOCAST_CLI + " render --backend gl" + args + " 2> " + err + " > /dev/null").c_str());
  if (rc == 0) GTEST_SKIP() << "this EGL does not honour __EGL_VENDOR_LIBRARY_FILENAMES";
  EXPECT_EQ(WEXITSTATUS(rc), 2);
  const std::string msg = read_text(err);
  EXPECT_NE(msg.find("tried"), std::string::npos) << msg;
  EXPECT_NE(msg.find("--backend cpu"), std::string::npos) << msg;
  ASSERT_EQ(std::system((env + ISOCAST_CLI + " render --backend auto" + args + " --stats " + stats +
                         " > /dev/null")
                            .c_str()),
            0);
  EXPECT_EQ(nlohmann::json::parse(read_text(stats))["backend"], "cpu");
}

}  // namespace
}  // namespace isocast

#else
TEST(GlParity, NotBuilt) {
  GTEST_SKIP() << "built without the GL backend (ISOCAST_WITH_GL=OFF)";
}
#endif
