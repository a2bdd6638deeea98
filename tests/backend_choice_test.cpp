// How make_renderer picks a backend: the rule on made-up GL probes (a software rasteriser is
// left to "gl", a GPU is taken by "auto"), the reason every frame's stats carry, and the CLI on
// this machine's own GL.
#include "api/backend_choice.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "io_fixtures.h"
#include "isocast/builtin.h"
#include "isocast/error.h"
#include "isocast/render.h"
#include "test_support.h"

namespace isocast {
namespace {

using detail::choose_backend;
using detail::is_software_rasterizer;

GlProbe found(const std::string& renderer, bool software_device = false) {
  return {true, renderer + ", OpenGL 4.5 (EGL device 0)", renderer, software_device};
}

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(BackendChoice, SoftwareRasterizersAreToldByTheRendererStringOrTheDeviceFlag) {
  EXPECT_TRUE(is_software_rasterizer("llvmpipe (LLVM 15.0.6, 256 bits)", false));
  EXPECT_TRUE(is_software_rasterizer("softpipe", false));
  EXPECT_TRUE(is_software_rasterizer("SwiftShader Device (Subzero) (0x0000C0DE)", false));
  EXPECT_TRUE(is_software_rasterizer("Mesa X11 swrast", false));
  EXPECT_TRUE(is_software_rasterizer("Software Rasterizer", false));
  EXPECT_TRUE(is_software_rasterizer("zink (llvmpipe (LLVM 15.0.6, 256 bits))", false));
  EXPECT_TRUE(is_software_rasterizer("some new CPU driver", true));  // EGL_MESA_device_software
  EXPECT_FALSE(is_software_rasterizer("NVIDIA H100 PCIe/PCIe/SSE2", false));
  // "LLVM" in a GPU driver's string is its shader compiler, not a software rasteriser.
  EXPECT_FALSE(is_software_rasterizer(
      "AMD Radeon RX 7900 XTX (radeonsi, navi31, LLVM 15.0.7, DRM 3.54, 6.5.0)", false));
  EXPECT_FALSE(is_software_rasterizer("Mesa Intel(R) UHD Graphics 630 (CFL GT2)", false));
}

TEST(BackendChoice, AutoLeavesASoftwareRasterizerToGlAndTakesAGpu) {
  const auto llvmpipe = found("llvmpipe (LLVM 15.0.6, 256 bits)");
  const auto a = choose_backend("auto", llvmpipe);
  EXPECT_EQ(a.backend, Backend::Cpu);
  EXPECT_TRUE(has(a.reason, "llvmpipe (LLVM 15.0.6, 256 bits)")) << a.reason;
  EXPECT_TRUE(has(a.reason, "software rasterizer")) << a.reason;
  EXPECT_TRUE(has(a.reason, "--backend gl")) << a.reason;
  for (const char* soft : {"softpipe", "SwiftShader Device (Subzero)"})
    EXPECT_EQ(choose_backend("auto", found(soft)).backend, Backend::Cpu) << soft;
  EXPECT_EQ(choose_backend("auto", found("unnamed", true)).backend, Backend::Cpu);

  // --backend gl still takes it, and says what it is.
  const auto g = choose_backend("gl", llvmpipe);
  EXPECT_EQ(g.backend, Backend::Gl);
  EXPECT_TRUE(has(g.reason, "software rasterizer")) << g.reason;

  for (const char* gpu :
       {"NVIDIA H100 PCIe/PCIe/SSE2", "AMD Radeon RX 7900 XTX (radeonsi, navi31, LLVM 15.0.7)"}) {
    const auto c = choose_backend("auto", found(gpu));
    EXPECT_EQ(c.backend, Backend::Gl) << gpu;
    EXPECT_TRUE(has(c.reason, gpu)) << c.reason;
    EXPECT_FALSE(has(c.reason, "software")) << c.reason;
  }
}

TEST(BackendChoice, WithoutAContextAutoTakesTheCpuAndGlIsRefused) {
  const GlProbe none{false, "no usable OpenGL 4.5 context through EGL (tried ...)", "", false};
  const auto a = choose_backend("auto", none);
  EXPECT_EQ(a.backend, Backend::Cpu);
  EXPECT_TRUE(has(a.reason, "no OpenGL 4.5 context")) << a.reason;
  try {
    choose_backend("gl", none);
    ADD_FAILURE() << "gl without a context was accepted";
  } catch (const InputError& e) {
    EXPECT_TRUE(has(e.what(), "tried")) << e.what();
    EXPECT_TRUE(has(e.what(), "cpu backend")) << e.what();
  }
  EXPECT_EQ(choose_backend("cpu", none).reason, "asked for the cpu backend");
  EXPECT_THROW(choose_backend("vulkan", found("NVIDIA H100 PCIe/PCIe/SSE2")), InputError);
}

TEST(BackendChoice, EveryFrameOfAChosenRendererSaysWhy) {
  const BuiltinVolume b = make_builtin("sphere", 16);
  RenderSettings s;
  s.surfaces = b.surfaces;
  std::string why;
  auto r = make_renderer("cpu", {}, &why);
  EXPECT_EQ(why, "asked for the cpu backend");
  const Frame f = r->render(b.volume, make_orbit_camera(b.volume, test::view(0, 0, 16)), s);
  EXPECT_EQ(f.stats.backend_reason, why);
  EXPECT_EQ(nlohmann::json::parse(to_json(f.stats))["backend_reason"], why);
  // One made without a choice has none, and its JSON leaves the key out.
  const Frame g =
      make_cpu_renderer()->render(b.volume, make_orbit_camera(b.volume, test::view(0, 0, 16)), s);
  EXPECT_TRUE(g.stats.backend_reason.empty());
  EXPECT_FALSE(nlohmann::json::parse(to_json(g.stats)).contains("backend_reason"));
}

#ifdef ISOCAST_HAS_GL

nlohmann::json render_stats(const std::string& backend, test::CliResult* result) {
  const std::string stats = test::temp_path("choice_" + backend + ".json");
  *result = test::run_cli("render --backend " + backend +
                          " --volume builtin:sphere --builtin-size 16 --size 24x24 --out " +
                          test::temp_path("choice_" + backend + ".png") + " --stats " + stats);
  return result->status == 0 ? nlohmann::json::parse(test::read_file(stats)) : nlohmann::json();
}

// What this machine has decides what auto must do: the CPU on llvmpipe (here and in CI), GL on
// a GPU, the CPU without any context.
TEST(BackendChoice, CliAutoOnThisMachinesGl) {
  const GlProbe& gl = gl_probe();
  test::CliResult r;
  const nlohmann::json s = render_stats("auto", &r);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string reason = s["backend_reason"];
  if (!gl.available) {
    EXPECT_EQ(s["backend"], "cpu");
    EXPECT_TRUE(has(reason, "no OpenGL 4.5 context")) << reason;
  } else if (is_software_rasterizer(gl.renderer, gl.software_device)) {
    EXPECT_EQ(s["backend"], "cpu") << gl.info;
    EXPECT_TRUE(has(reason, gl.renderer)) << reason;  // "llvmpipe (LLVM ...)" here
    EXPECT_TRUE(has(reason, "software rasterizer")) << reason;
    std::printf("auto here: cpu, %s\n", reason.c_str());
  } else {
    EXPECT_EQ(s["backend"], "gl") << gl.info;
    EXPECT_TRUE(has(reason, gl.renderer)) << reason;
  }
}

TEST(BackendChoice, CliGlStillRendersOnGl) {
  if (!gl_probe().available) GTEST_SKIP() << "no OpenGL 4.5 context: " << gl_probe().info;
  test::CliResult r;
  const nlohmann::json s = render_stats("gl", &r);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(s["backend"], "gl");
  const std::string renderer = s["renderer"], reason = s["backend_reason"];
  EXPECT_TRUE(has(renderer, gl_probe().renderer)) << renderer;
  EXPECT_TRUE(has(reason, "asked for the gl backend")) << reason;
}

#endif  // ISOCAST_HAS_GL

}  // namespace
}  // namespace isocast
