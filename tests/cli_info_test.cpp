// `isocast info` through the built binary: exit status 2 and the file's name for bad input,
// JSON that parses for good input.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "io_fixtures.h"
#include "isocast/io.h"

namespace isocast {
namespace {

TEST(CliInfo, BadFileExitsTwoNamingIt) {
  const std::string path = test::temp_path("broken.nrrd");
  test::write_file(path, "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 9 9 9\nencoding: raw\n\nab");
  const test::CliResult r = test::run_cli("info \"" + path + "\"");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find(path), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("truncated"), std::string::npos) << r.err;

  const test::CliResult missing =
      test::run_cli("info \"" + test::temp_path("absent.nii.gz") + "\"");
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.err.find("absent.nii.gz"), std::string::npos) << missing.err;
}

TEST(CliInfo, BadRawOptionsExitTwo) {
  EXPECT_EQ(test::run_cli("info x.raw --raw-dims 4,4").status, 2);
  EXPECT_EQ(test::run_cli("info x.raw --raw-dims 4,4,4 --raw-type complex").status, 2);
  EXPECT_EQ(test::run_cli("info x.raw --raw-type uint8").status, 2);  // needs --raw-dims
}

TEST(CliInfo, JsonDescribesTheVolume) {
  Volume v = Volume::allocate({6, 5, 4}, ScalarType::Int16);
  const std::vector<std::int16_t> values = test::pattern<std::int16_t>(v.voxel_count());
  std::copy(values.begin(), values.end(), v.as<std::int16_t>());
  Geometry g;
  g.spacing = {0.5, 1, 2};
  v.set_geometry(g);
  const std::string path = test::temp_path("good.nrrd");
  write_nrrd(v, path);
  const test::CliResult r = test::run_cli("info --json \"" + path + "\"");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["dims"], nlohmann::json({6, 5, 4}));
  EXPECT_EQ(j["type"], "int16");
  EXPECT_EQ(j["spacing_mm"], nlohmann::json({0.5, 1.0, 2.0}));
  EXPECT_EQ(j["memory_bytes"], 240);
  EXPECT_EQ(j["histogram"]["counts"].size(), 256u);
  EXPECT_TRUE(j["percentiles"].contains("50"));
  EXPECT_TRUE(j["suggested_isovalues"].is_array());

  // The same volume as raw voxels through the --raw-* options.
  const std::string raw = test::temp_path("good.raw");
  test::write_file(raw, test::bytes_of(values));
  const test::CliResult rr = test::run_cli(
      "info --json --raw-dims 6,5,4 --raw-type int16 --raw-spacing 1,2,3 \"" + raw + "\"");
  ASSERT_EQ(rr.status, 0) << rr.err;
  const nlohmann::json jr = nlohmann::json::parse(rr.out);
  EXPECT_EQ(jr["dims"], nlohmann::json({6, 5, 4}));
  EXPECT_EQ(jr["spacing_mm"], nlohmann::json({1.0, 2.0, 3.0}));
  EXPECT_EQ(jr["range"], j["range"]);

  const test::CliResult text = test::run_cli("info \"" + path + "\"");
  ASSERT_EQ(text.status, 0) << text.err;
  EXPECT_NE(text.out.find("6 x 5 x 4"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("suggested isovalues"), std::string::npos) << text.out;
}

struct InfoOutput {
  std::string text;
  nlohmann::json json;
};

// `isocast info` and `isocast info --json` of an NRRD file that holds `values` in a row.
template <class T>
InfoOutput info_of(const std::string& name, ScalarType type, const std::vector<T>& values) {
  Volume v = Volume::allocate({std::int64_t(values.size()), 1, 1}, type);
  std::copy(values.begin(), values.end(), v.as<T>());
  const std::string path = test::temp_path(name);
  write_nrrd(v, path);
  const test::CliResult text = test::run_cli("info \"" + path + "\"");
  const test::CliResult json = test::run_cli("info --json \"" + path + "\"");
  EXPECT_EQ(text.status, 0) << text.err;
  EXPECT_EQ(json.status, 0) << json.err;
  return {text.out, json.status == 0 ? nlohmann::json::parse(json.out) : nlohmann::json()};
}

// Percentiles are exact order statistics, so integer data prints integers.
TEST(CliInfo, PercentilesAreVoxelValues) {
  const InfoOutput u8 =
      info_of<std::uint8_t>("ten.nrrd", ScalarType::UInt8, {10, 1, 9, 2, 8, 3, 7, 4, 6, 5});
  EXPECT_NE(u8.text.find("range       1 .. 10\n"), std::string::npos) << u8.text;
  EXPECT_NE(u8.text.find("percentiles  1%: 1  5%: 1  25%: 3  50%: 5  75%: 8  95%: 10  99%: 10\n"),
            std::string::npos)
      << u8.text;
  EXPECT_EQ(u8.json["percentiles"],
            nlohmann::json(
                {{"1", 1}, {"5", 1}, {"25", 3}, {"50", 5}, {"75", 8}, {"95", 10}, {"99", 10}}));
  EXPECT_TRUE(u8.json["percentiles"]["50"].is_number_integer());
  EXPECT_TRUE(u8.json["range"]["max"].is_number_integer());

  // Floats print in the shortest form that reads back as the stored float.
  const InfoOutput f32 =
      info_of<float>("four.nrrd", ScalarType::Float32, {0.1f, -2.5f, 1e-7f, 3.25f});
  EXPECT_NE(f32.text.find("percentiles  1%: -2.5  5%: -2.5  25%: -2.5  50%: 1e-07  75%: 0.1  95%: "
                          "3.25  99%: 3.25\n"),
            std::string::npos)
      << f32.text;
  EXPECT_EQ(f32.json["percentiles"]["75"].get<double>(), double(0.1f));
}

}  // namespace
}  // namespace isocast
