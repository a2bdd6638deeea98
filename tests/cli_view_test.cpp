// The viewer and saved views through the built binary: `render --view-file` gives the image of
// the equivalent options; the viewer, scripted under Xvfb on llvmpipe, writes screenshots that
// match the headless render of the view it saved; without a display it says what to do.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <utility>

#include "io_fixtures.h"
#include "isocast/io.h"
#ifdef ISOCAST_HAS_GL
#include "isocast/gl.h"
#endif
#include "test_support.h"

namespace isocast {
namespace {

using test::read_file;
using test::write_file;

// A view of the transparent shells, two-pass: every kind of field. Its colours are multiples
// of 1/255, so that `--iso VALUE:RRGGBB` means the same floats.
const char* kShellsView = R"({
  "format": "isocast-view", "version": 1,
  "volume": "builtin:shells", "builtin_size": 32,
  "camera": {"azimuth": 30, "elevation": 15, "zoom": 1.3, "fov": 25, "orthographic": false,
             "width": 96, "height": 64},
  "surfaces": [{"value": 0.5, "color": [1, 0.8, 0.6], "opacity": 0.4},
               {"value": 1.5, "color": [0.2, 0.4, 1], "opacity": 1}],
  "method": "twopass", "n": 3
})";
const std::string kShellsOptions =
    "--volume builtin:shells --builtin-size 32 --azimuth 30 --elevation 15 --zoom 1.3 --fov 25 "
    "--size 96x64 --iso=0.5:ffcc99:0.4 --iso=1.5:3366ff --method twopass --n 3";

// Renders on the CPU (the reference, and quick at this size) and returns the PNG's bytes.
std::string render_png(const std::string& args, const std::string& name) {
  const std::string out = test::temp_path(name);
  const test::CliResult r = test::run_cli("render --backend cpu " + args + " --out " + out);
  EXPECT_EQ(r.status, 0) << args << "\n" << r.err;
  return read_file(out);
}

TEST(CliView, RenderViewFileGivesTheImageOfTheSameOptions) {
  const std::string view = test::temp_path("shells_view.json");
  write_file(view, kShellsView);
  const std::string from_file = render_png("--view-file " + view, "from_file.png");
  ASSERT_FALSE(from_file.empty());
  EXPECT_EQ(from_file, render_png(kShellsOptions, "explicit.png"));
  EXPECT_NE(from_file, render_png("--volume builtin:shells --builtin-size 32 --size 96x64",
                                  "no_view.png"));  // the file does change the image
}

TEST(CliView, OptionsGivenExplicitlyReplaceTheViewFilesValues) {
  const std::string view = test::temp_path("shells_view2.json");
  write_file(view, kShellsView);
  EXPECT_EQ(render_png("--view-file " + view + " --zoom 2 --method baseline --iso=1.5:3366ff",
                       "override.png"),
            render_png("--volume builtin:shells --builtin-size 32 --azimuth 30 --elevation 15 "
                       "--zoom 2 --fov 25 --size 96x64 --iso=1.5:3366ff --method baseline",
                       "override_explicit.png"));
  // --view PRESET replaces both angles of the file.
  EXPECT_EQ(render_png("--view-file " + view + " --view left", "preset.png"),
            render_png("--volume builtin:shells --builtin-size 32 --view left --zoom 1.3 --fov 25 "
                       "--size 96x64 --iso=0.5:ffcc99:0.4 --iso=1.5:3366ff --method twopass --n 3",
                       "preset_explicit.png"));
}

TEST(CliView, BadViewFileExitsTwoNamingFileAndKey) {
  const std::string view = test::temp_path("bad_view.json");
  write_file(view, R"({"format": "isocast-view", "version": 1, "camera": {"zoom": -1}})");
  const test::CliResult r = test::run_cli("render --backend cpu --view-file " + view + " --out " +
                                          test::temp_path("x.png"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find(view + ": camera.zoom"), std::string::npos) << r.err;
}

// With no display the viewer (or a build without it) exits 2 and points to the headless path.
TEST(CliView, NoDisplaySaysToRenderHeadless) {
  const test::CliResult r =
      test::run_cli("view builtin:sphere --builtin-size 16", "env -u DISPLAY -u WAYLAND_DISPLAY");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("isocast render"), std::string::npos) << r.err;
#ifdef ISOCAST_HAS_VIEWER
  EXPECT_NE(r.err.find("no display"), std::string::npos) << r.err;
#endif
}

TEST(CliView, HelpListsTheScriptSteps) {
  const test::CliResult r = test::run_cli("view --help");
  EXPECT_EQ(r.status, 0);
  for (const char* word : {"--script", "screenshot=", "save-view=", "--view-file"})
    EXPECT_NE(r.out.find(word), std::string::npos) << word << "\n" << r.out;
}

#ifdef ISOCAST_HAS_VIEWER

TEST(CliView, BadScriptExitsTwoBeforeAnyWindow) {
  for (const char* script : {"spin=3", "frames=0", "orbit=30", "overlay=x", "quit=now"}) {
    const test::CliResult r = test::run_cli(
        std::string("view builtin:sphere --builtin-size 16 --script \"") + script + "\"",
        "env -u DISPLAY");
    EXPECT_EQ(r.status, 2) << script;
    EXPECT_NE(r.err.find(std::string("--script step '") + script + "'"), std::string::npos)
        << script << "\n"
        << r.err;
  }
}

// How far a screenshot is from the headless render of the same view.
struct ImageDifference {
  double share_over_2 = 1;  // pixels with a channel more than 2/255 apart
  int max_error = 255;
};

ImageDifference compare_png(const std::string& a_path, const std::string& b_path) {
  const Image<Rgba8> a = read_png(a_path), b = read_png(b_path);
  ImageDifference d;
  if (a.width != b.width || a.height != b.height) return d;
  std::size_t over = 0;
  d.max_error = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) {
    const Rgba8 p = a.pixels[i], q = b.pixels[i];
    const int e = std::max({std::abs(p.r - q.r), std::abs(p.g - q.g), std::abs(p.b - q.b)});
    d.max_error = std::max(d.max_error, e);
    over += e > 2;
  }
  d.share_over_2 = double(over) / double(a.pixels.size());
  return d;
}

double covered_share(const std::string& path) {  // pixels that are not the black background
  const Image<Rgba8> im = read_png(path);
  const auto n = std::count_if(im.pixels.begin(), im.pixels.end(),
                               [](Rgba8 p) { return p.r + p.g + p.b > 0; });
  return double(n) / double(im.pixels.size());
}

// The stated tolerance (README "Viewer"): at most 0.1% of the pixels more than 2/255 apart.
// Both sides run the same renderer on the same view and the window shows the frame texel for
// texel, so it measures 0 here; a shifted, scaled, flipped or panel-covered image is far off.
constexpr double kScreenshotTolerance = 0.001;

TEST(CliView, ScreenshotUnderXvfbMatchesTheHeadlessRenderOfTheSavedView) {
  if (std::system("command -v xvfb-run >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "xvfb-run is not installed (scripts/install_deps.sh installs it)";
  const std::string view = test::temp_path("xvfb_view.json"), shot = test::temp_path("shot.png"),
                    classes = test::temp_path("shot_classes.png"),
                    diff = test::temp_path("shot_diff.png");
  // GL where a context can be made (llvmpipe here and in CI; auto would take the CPU there),
  // on both sides.
#ifdef ISOCAST_HAS_GL
  const std::string backend = gl_available() ? " --backend gl" : " --backend cpu";
#else
  const std::string backend = " --backend cpu";
#endif
  const test::CliResult v =
      test::run_cli("view builtin:torus --builtin-size 48 --size 192x144 --skip none "
                    "--certify on" + backend +
                        " --script \"method=twopass;n=3;certify=off;"
                        "orbit=35,20;zoom=1.8;frames=3;save-view=" +
                        view + ";screenshot=" + shot + ";overlay=classes;screenshot=" + classes +
                        ";overlay=diff;screenshot=" + diff + ";quit\"",
                    // An auth file of our own: xvfb-run then has no temporary folder to remove,
                    // whose removal can fail after the viewer has exited (xvfb-run's status 5).
                    "xvfb-run -a -f " + test::temp_path("xvfb_auth"));
  ASSERT_EQ(v.status, 0) << v.err;

  const nlohmann::json saved = nlohmann::json::parse(read_file(view));
  EXPECT_EQ(saved["camera"]["width"], 192);
  EXPECT_EQ(saved["camera"]["height"], 144);
  EXPECT_EQ(saved["camera"]["azimuth"], 35.0);
  EXPECT_EQ(saved["method"], "twopass");
  EXPECT_EQ(saved["n"], 3);
  EXPECT_EQ(saved["skip"], "none");    // --skip
  EXPECT_EQ(saved["certify"], false);  // the script's step after --certify on

  const std::string ref = test::temp_path("headless.png"),
                    ref_classes = test::temp_path("headless_classes.png"),
                    ref_diff = test::temp_path("headless_diff.png");
  const test::CliResult r = test::run_cli("render --view-file " + view + backend + " --out " + ref +
                                          " --classes " + ref_classes + " --diff " + ref_diff);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_GT(covered_share(shot), 0.1) << "the screenshot shows no torus";
  for (const auto& [a, b] : {std::pair{shot, ref}, {classes, ref_classes}, {diff, ref_diff}}) {
    const ImageDifference d = compare_png(a, b);
    EXPECT_LE(d.share_over_2, kScreenshotTolerance) << a << " vs " << b;
    std::printf("%s: %.4f%% of pixels over 2/255, max error %d\n", a.c_str(), 100 * d.share_over_2,
                d.max_error);
  }
  // The check can fail: 5 degrees of elevation apart is far outside the tolerance.
  const std::string turned = test::temp_path("turned.png");
  ASSERT_EQ(
      test::run_cli("render --view-file " + view + backend + " --elevation 25 --out " + turned)
          .status,
      0);
  const ImageDifference far = compare_png(shot, turned);
  EXPECT_GT(far.share_over_2, 10 * kScreenshotTolerance);
  std::printf("5 degrees away: %.2f%% of pixels over 2/255\n", 100 * far.share_over_2);
}

// A time series in the viewer: `time=2` shows step 2 as `render --time 2` draws it; playing
// moves on a step a frame (here 3, to step 1 of 4).
TEST(CliView, TimeStepsShowAndPlay) {
  if (std::system("command -v xvfb-run >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "xvfb-run is not installed (scripts/install_deps.sh installs it)";
  const std::string view = test::temp_path("time_view.json"), at2 = test::temp_path("time2.png"),
                    played = test::temp_path("played.png"), ref = test::temp_path("ref2.png");
  // The GL backend where it can be made, as above (with the CPU backend the window's GL alone
  // is loaded, and LeakSanitizer cannot name the driver it unloads at exit).
#ifdef ISOCAST_HAS_GL
  const std::string backend = gl_available() ? " --backend gl" : " --backend cpu";
#else
  const std::string backend = " --backend cpu";
#endif
  const std::string series = " --builtin-size 24 --builtin-steps 4" + backend;
  const test::CliResult v = test::run_cli(
      "view builtin:balloon --size 96x96" + series + " --script \"time=2;frames=2;save-view=" +
          view + ";screenshot=" + at2 + ";play=on;frames=2;play=off;screenshot=" + played +
          ";quit\"",
      "xvfb-run -a -f " + test::temp_path("xvfb_auth_time"));
  ASSERT_EQ(v.status, 0) << v.err;
  const test::CliResult r =
      test::run_cli("render --view-file " + view + series + " --time 2 --out " + ref);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_LE(compare_png(at2, ref).share_over_2, kScreenshotTolerance);
  EXPECT_GT(compare_png(at2, played).share_over_2, 10 * kScreenshotTolerance);
}

#endif  // ISOCAST_HAS_VIEWER

}  // namespace
}  // namespace isocast
