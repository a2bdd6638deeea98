// The saved-view JSON (include/isocast/view.h): exact round trips, defaults for left-out keys,
// and every kind of bad file answered with the file name and the key.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "io_fixtures.h"
#include "isocast/error.h"
#include "isocast/view.h"

namespace isocast {
namespace {

SavedView sample_view() {
  SavedView v;
  v.volume = "/data/ct/cranium.nrrd";
  v.builtin_size = 96;
  v.camera.azimuth_deg = -37.25;
  v.camera.elevation_deg = 12.5;
  v.camera.zoom = 1.7;
  v.camera.fov_deg = 22;
  v.camera.orthographic = true;
  v.camera.width = 640;
  v.camera.height = 360;
  v.surfaces = {{-400, {0.9f, 0.77f, 0.66f, 0.3f}}, {400.125, {1.0f / 3, 0.1f, 0.0f, 1.0f}}};
  v.method = Method::TwoPass;
  v.n = 0;
  v.growth = false;
  return v;
}

void expect_same(const SavedView& a, const SavedView& b) {
  EXPECT_EQ(a.volume, b.volume);
  EXPECT_EQ(a.builtin_size, b.builtin_size);
  EXPECT_EQ(a.camera.azimuth_deg, b.camera.azimuth_deg);
  EXPECT_EQ(a.camera.elevation_deg, b.camera.elevation_deg);
  EXPECT_EQ(a.camera.zoom, b.camera.zoom);
  EXPECT_EQ(a.camera.fov_deg, b.camera.fov_deg);
  EXPECT_EQ(a.camera.orthographic, b.camera.orthographic);
  EXPECT_EQ(a.camera.width, b.camera.width);
  EXPECT_EQ(a.camera.height, b.camera.height);
  ASSERT_EQ(a.surfaces.size(), b.surfaces.size());
  for (std::size_t i = 0; i < a.surfaces.size(); ++i) {
    EXPECT_EQ(a.surfaces[i].value, b.surfaces[i].value) << i;
    EXPECT_EQ(a.surfaces[i].color.r, b.surfaces[i].color.r) << i;
    EXPECT_EQ(a.surfaces[i].color.g, b.surfaces[i].color.g) << i;
    EXPECT_EQ(a.surfaces[i].color.b, b.surfaces[i].color.b) << i;
    EXPECT_EQ(a.surfaces[i].color.a, b.surfaces[i].color.a) << i;
  }
  EXPECT_EQ(a.method, b.method);
  EXPECT_EQ(a.n, b.n);
  EXPECT_EQ(a.growth, b.growth);
}

TEST(ViewFile, RoundTripsExactlyThroughAFile) {
  SavedView v = sample_view();
  const std::string path = test::temp_path("view.json");
  write_view_file(path, v);
  expect_same(read_view_file(path), v);
  v.n = 7;
  v.method = Method::Baseline;
  expect_same(view_from_json(view_to_json(v), "text"), v);
}

TEST(ViewFile, WritesFloatColoursAsTheirShortestDecimal) {
  const std::string text = view_to_json(sample_view());
  EXPECT_NE(text.find("0.9,"), std::string::npos) << text;  // not 0.8999999761581421
  EXPECT_NE(text.find("\"n\": \"auto\""), std::string::npos) << text;
  EXPECT_NE(text.find("\"version\": 1"), std::string::npos) << text;
}

TEST(ViewFile, LeftOutKeysTakeTheDefaults) {
  const SavedView v =
      view_from_json(R"({"format": "isocast-view", "version": 1, "camera": {"zoom": 2}})", "v");
  const SavedView d;
  EXPECT_EQ(v.camera.zoom, 2);
  EXPECT_EQ(v.camera.azimuth_deg, d.camera.azimuth_deg);
  EXPECT_EQ(v.camera.width, d.camera.width);
  EXPECT_TRUE(v.surfaces.empty());
  EXPECT_TRUE(v.volume.empty());
  EXPECT_EQ(v.method, d.method);
  EXPECT_EQ(v.n, d.n);
  EXPECT_EQ(v.certify, d.certify);
}

TEST(ViewFile, BadFilesNameTheFileAndTheKey) {
  const std::string head = R"({"format": "isocast-view", "version": 1, )";
  struct Case {
    std::string text, says;
  };
  const std::vector<Case> cases = {
      {"{\"format\": ", "not a JSON file"},
      {"[1, 2]", "the top level: expected an object"},
      {R"({"version": 1})", "format: missing"},
      {R"({"format": "png", "version": 1})", "format: 'png' is not isocast-view"},
      {R"({"format": "isocast-view"})", "version: missing"},
      {R"({"format": "isocast-view", "version": 2})",
       "version: 2 is not supported; this isocast reads version 1"},
      {R"({"format": "isocast-view", "version": "1"})", "version: expected an integer"},
      {head + R"("zom": 2})", "zom: unknown key"},
      {head + R"("camera": {"zom": 2}})", "camera.zom: unknown key"},
      {head + R"("camera": {"zoom": "big"}})", "camera.zoom: expected a number"},
      {head + R"("camera": {"zoom": 0}})", "camera.zoom: 0.0 is outside 0.01..1000.0"},
      {head + R"("camera": {"elevation": 120}})", "camera.elevation"},
      {head + R"("camera": {"width": 10.5}})", "camera.width: expected an integer"},
      {head + R"("camera": {"height": 0}})", "camera.height: 0 is outside 1..16384"},
      {head + R"("camera": {"orthographic": 1}})", "camera.orthographic: expected true or false"},
      {head + R"("camera": 3})", "camera: expected an object"},
      {head + R"("surfaces": []})", "surfaces: expected a non-empty array"},
      {head + R"("surfaces": [{"color": [1, 1, 1]}]})", "surfaces[0].value: missing"},
      {head + R"("surfaces": [{"value": 1}, {"value": 2, "color": [1, 1]}]})",
       "surfaces[1].color: expected [red, green, blue] in 0..1"},
      {head + R"("surfaces": [{"value": 1, "color": [1, 2, 0]}]})", "surfaces[0].color"},
      {head + R"("surfaces": [{"value": 1, "opacity": 0}]})",
       "surfaces[0].opacity: must be in (0, 1]"},
      {head + R"("surfaces": [{"value": 1, "colour": [1, 1, 1]}]})",
       "surfaces[0].colour: unknown key"},
      {head + R"("method": "magic"})", "method: 'magic': expected baseline or twopass"},
      {head + R"("n": 0})", "n: 0: expected an integer in 1..64 or \"auto\""},
      {head + R"("n": "fast"})", "n: \"fast\""},
      {head + R"("growth": "yes"})", "growth: expected true or false"},
      {head + R"("builtin_size": 4})", "builtin_size: 4 is outside 8..1024"},
      {head + R"("volume": 5})", "volume: expected a string"},
  };
  for (const Case& c : cases) {
    const std::string e = test::error_of([&] { view_from_json(c.text, "bad.json"); });
    EXPECT_EQ(e.rfind("bad.json: ", 0), 0u) << c.text << "\n" << e;
    EXPECT_NE(e.find(c.says), std::string::npos) << c.text << "\n" << e;
  }
}

TEST(ViewFile, MissingAndUnwritableFilesNameThePath) {
  EXPECT_NE(test::error_of([] {
              read_view_file("/nonexistent/view.json");
            }).find("/nonexistent/view.json: cannot open"),
            std::string::npos);
  EXPECT_THROW(write_view_file("/nonexistent/dir/view.json", sample_view()), InputError);
}

}  // namespace
}  // namespace isocast
