// The CLI's arguments as a user writes them: the volume as the first argument or --volume in
// every command that takes one, the built-ins in every such command, --size N, the image formats
// by the file's extension (PNG, JPEG; any other refused), --step at the bound its message
// states, and the sequence's progress in a log that is no terminal.
#include <gtest/gtest.h>

#include <cstdio>  // before jpeglib.h, which uses FILE and size_t without including them
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include <jpeglib.h>

#include "isocast/io.h"
#include "test_support.h"

namespace isocast {
namespace {

nlohmann::json read_json(const std::string& path) {
  std::ifstream f(path);
  return nlohmann::json::parse(f);
}

// A baseline JPEG decoded by libjpeg itself, as RGB (alpha 255).
Image<Rgba8> read_jpeg(const std::string& path) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"),
                                                       &std::fclose);
  if (!file) return {};
  jpeg_decompress_struct d{};
  jpeg_error_mgr err;
  d.err = jpeg_std_error(&err);  // a corrupt file exits the test binary: the test fails
  jpeg_create_decompress(&d);
  jpeg_stdio_src(&d, file.get());
  jpeg_read_header(&d, TRUE);
  d.out_color_space = JCS_RGB;
  jpeg_start_decompress(&d);
  Image<Rgba8> image(int(d.output_width), int(d.output_height));
  std::vector<JSAMPLE> row(std::size_t(d.output_width) * 3);
  while (d.output_scanline < d.output_height) {
    const int y = int(d.output_scanline);
    JSAMPROW rows[1] = {row.data()};
    jpeg_read_scanlines(&d, rows, 1);
    for (int x = 0; x < image.width; ++x)
      image.at(x, y) = {row[3 * x], row[3 * x + 1], row[3 * x + 2], 255};
  }
  jpeg_finish_decompress(&d);
  jpeg_destroy_decompress(&d);
  return image;
}

const std::string kSmall = "--backend cpu --builtin-size 16 --size 24x24 ";

TEST(CliArguments, TheVolumeIsTheFirstArgumentOrTheVolumeOption) {
  const std::string a = test::temp_path("arg_a.png"), b = test::temp_path("arg_b.png"),
                    c = test::temp_path("arg_c.png");
  ASSERT_EQ(test::run_cli("render builtin:sphere " + kSmall + "--out " + a).status, 0);
  ASSERT_EQ(test::run_cli("render --volume builtin:sphere " + kSmall + "--out " + b).status, 0);
  ASSERT_EQ(
      test::run_cli("render builtin:sphere --volume builtin:sphere " + kSmall + "--out " + c)
          .status,
      0);
  const Image<Rgba8> pa = read_png(a);
  EXPECT_EQ(pa.width, 24);
  EXPECT_TRUE(pa.pixels == read_png(b).pixels);
  EXPECT_TRUE(pa.pixels == read_png(c).pixels);
  // Not the default torus: the sphere was drawn.
  const std::string torus = test::temp_path("arg_torus.png");
  ASSERT_EQ(test::run_cli("render " + kSmall + "--out " + torus).status, 0);
  EXPECT_FALSE(pa.pixels == read_png(torus).pixels);

  const std::string json = test::temp_path("arg_seq.json");
  const test::CliResult seq = test::run_cli(
      "sequence builtin:sphere --backend cpu --builtin-size 16 --size 16 --frames 2 "
      "--no-compare --json " + json);
  ASSERT_EQ(seq.status, 0) << seq.err;
  EXPECT_EQ(read_json(json)["volume"], "builtin:sphere");

  for (const std::string command : {"render", "sequence"}) {
    const test::CliResult r =
        test::run_cli(command + " builtin:sphere --volume builtin:torus " + kSmall);
    EXPECT_EQ(r.status, 2) << command;
    EXPECT_EQ(r.err,
              "isocast: error: two volumes given: 'builtin:sphere' and --volume 'builtin:torus'; "
              "give one\n")
        << command;
  }
}

TEST(CliArguments, InfoTakesTheBuiltIns) {
  const test::CliResult r = test::run_cli("info builtin:ribs --builtin-size 32 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["file"], "builtin:ribs");
  EXPECT_EQ(j["dims"], nlohmann::json::array({32, 32, 32}));
  EXPECT_FALSE(j["suggested_isovalues"].empty());
  // A moving one, with its steps.
  const test::CliResult m =
      test::run_cli("info builtin:balloon --builtin-size 16 --builtin-steps 3 --time 2 --json");
  ASSERT_EQ(m.status, 0) << m.err;
  const nlohmann::json k = nlohmann::json::parse(m.out);
  EXPECT_EQ(k["time_steps"], 3);
  EXPECT_EQ(k["time_step"], 2);
  EXPECT_EQ(test::run_cli("info builtin:teapot").status, 2);
}

TEST(CliArguments, ASingleSizeIsASquare) {
  const std::string png = test::temp_path("square.png");
  ASSERT_EQ(test::run_cli("render --backend cpu --builtin-size 16 --size 40 --out " + png).status,
            0);
  const Image<Rgba8> image = read_png(png);
  EXPECT_EQ(image.width, 40);
  EXPECT_EQ(image.height, 40);
  const test::CliResult bad = test::run_cli("render --size 40by40");
  EXPECT_EQ(bad.status, 2);
  EXPECT_EQ(bad.err, "isocast: error: --size '40by40' is not WxH or N (a square)\n");
  const test::CliResult zero = test::run_cli("render --size 0");
  EXPECT_EQ(zero.status, 2);
  EXPECT_EQ(zero.err,
            "isocast: error: --size '0': width and height must be integers in 1..16384\n");
}

TEST(CliArguments, JpegByTheExtensionAndOtherExtensionsRefused) {
  const std::string png = test::temp_path("fmt.png"), jpg = test::temp_path("fmt.jpg"),
                    classes_png = test::temp_path("fmt_classes.png"),
                    classes_jpg = test::temp_path("fmt_classes.JPEG");
  const std::string args =
      "render --backend cpu --volume builtin:sphere --builtin-size 32 --size 64x48 "
      "--method twopass --n 4 ";
  ASSERT_EQ(test::run_cli(args + "--out " + png + " --classes " + classes_png).status, 0);
  const test::CliResult r = test::run_cli(args + "--out " + jpg + " --classes " + classes_jpg);
  ASSERT_EQ(r.status, 0) << r.err;
  for (const auto& [p, j] : {std::pair{png, jpg}, std::pair{classes_png, classes_jpg}}) {
    const Image<Rgba8> want = read_png(p), got = read_jpeg(j);
    ASSERT_EQ(got.width, want.width) << j;
    ASSERT_EQ(got.height, want.height) << j;
    // Quality 92, 4:4:4: close colours; the edges ring by a few levels, most in the pixel
    // classes' saturated one-pixel patches (mean 4.2 levels at 64x48, against under 2 for the
    // render).
    double sum = 0;
    std::size_t far = 0, n = 0;
    for (std::size_t i = 0; i < want.pixels.size(); ++i) {
      const Rgba8 a = want.pixels[i], b = got.pixels[i];
      for (int e : {a.r - b.r, a.g - b.g, a.b - b.b}) {
        sum += std::abs(e);
        far += std::abs(e) > 24;
        ++n;
      }
    }
    EXPECT_LT(sum / double(n), 5.0) << j;
    EXPECT_LT(double(far) / double(n), 0.01) << j;
  }
  // Another extension is refused before anything is rendered, naming the formats there are.
  for (const std::string option : {"--out", "--classes", "--aux", "--diff"}) {
    const std::string tiff = test::temp_path("fmt" + option.substr(2) + ".tiff");
    const test::CliResult bad = test::run_cli(args + option + " " + tiff);
    EXPECT_EQ(bad.status, 2) << option;
    EXPECT_EQ(bad.err, "isocast: error: " + tiff +
                           ": unknown image format '.tiff'; the formats are PNG (.png) and JPEG "
                           "(.jpg, .jpeg)\n")
        << option;
    EXPECT_EQ(bad.out, "") << option;
    EXPECT_FALSE(std::filesystem::exists(tiff)) << option;
  }
  const test::CliResult none = test::run_cli(args + "--out " + test::temp_path("fmt_noext"));
  EXPECT_EQ(none.status, 2);
  EXPECT_NE(none.err.find("fmt_noext: no extension to tell the image format by"),
            std::string::npos)
      << none.err;
}

// The bound the message states is taken, to its last digit, and a step below it is refused.
TEST(CliArguments, TheStepAtTheBoundItsMessageStates) {
  struct Case {
    std::string volume, bound, below;
  };
  std::vector<Case> cases{{"--volume builtin:sphere --builtin-size 16", "0.015625", "0.0156249"}};
  const std::string ct = test::data_dir() + "/ct/cranium.nrrd";  // 0.9570312 mm voxels
  if (std::filesystem::exists(ct)) cases.push_back({"--volume " + ct, "0.0149536", "0.0149535"});
  for (const Case& c : cases) {
    for (const std::string intersect : {"exact", "sampled"}) {
      const std::string args = "render --backend cpu --size 8x8 --intersect " + intersect + " " +
                               c.volume + " --out " + test::temp_path("step.png") + " --step ";
      const test::CliResult at = test::run_cli(args + c.bound);
      EXPECT_EQ(at.status, 0) << c.volume << " " << at.err;
      const test::CliResult below = test::run_cli(args + c.below);
      EXPECT_EQ(below.status, 2) << c.volume;
      EXPECT_EQ(below.err, "isocast: error: --step " + c.below + ": give at least " + c.bound +
                               " mm (1/64 of the smallest voxel spacing)\n");
    }
  }
}

TEST(CliArguments, SequenceProgressInALogIsWholeLinesAndItsSummaryCountsTheModesUnit) {
  for (const std::string intersect : {"exact", "sampled"}) {
    const test::CliResult r = test::run_cli(
        "sequence --backend cpu --volume builtin:sphere --builtin-size 16 --size 16 --frames 3 "
        "--intersect " + intersect);
    ASSERT_EQ(r.status, 0) << r.err;
    // stderr is a file here: no carriage return, a whole line a frame.
    EXPECT_EQ(r.err.find('\r'), std::string::npos) << r.err;
    std::istringstream lines(r.err);
    int frames = 0;
    for (std::string line; std::getline(lines, line);)
      frames += line.rfind("frame ", 0) == 0 && line.find(" voxel reads ") != std::string::npos;
    EXPECT_EQ(frames, 3) << r.err;
    EXPECT_TRUE(r.err.empty() || r.err.back() == '\n');
    const bool exact = intersect == "exact";
    EXPECT_EQ(r.out.find(" voxel reads, wrong pixels") != std::string::npos, exact) << r.out;
    EXPECT_EQ(r.out.find(" samples, wrong pixels") != std::string::npos, !exact) << r.out;
    EXPECT_EQ(r.out.find(" 0 voxel reads,"), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find(" 0 samples,"), std::string::npos) << r.out;
  }
}

}  // namespace
}  // namespace isocast
