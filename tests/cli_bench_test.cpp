// `isocast bench` through the built binary: manifest checks (good and bad), a tiny suite on
// built-in volumes whose CSV, JSON and Markdown must agree with each other and with the
// definitions (acceleration = baseline / two-pass of the same run, n = 1 exact), and the peers:
// skipped when the script is missing or says VTK is unavailable, compared when it answers.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "isocast/io.h"
#include "test_support.h"

namespace isocast {
namespace {

namespace fs = std::filesystem;

std::string write_file(const std::string& name, const std::string& text) {
  const std::string path = test::temp_path(name);
  std::ofstream(path) << text;
  return path;
}

// A manifest of two built-ins at 48x48, two views, n = 1, 2, 4 and auto.
std::string tiny_manifest(const std::string& extra = "") {
  return R"({
  "name": "tiny",
  "sizes": ["48x48"],
  "n": [1, 2, 4],
  "reps": 2,
  "views": [{"view": "anterior"}, {"name": "oblique", "azimuth": 35, "elevation": 20}],
  "models": [
    {"name": "torus", "file": "builtin:torus", "builtin_size": 40,
     "surfaces": [{"value": 0, "color": "e8c4a8"}]},
    {"name": "shells", "paper": "transparent", "file": "builtin:shells", "builtin_size": 40,
     "surfaces": [{"value": 14, "color": "ffffff", "alpha": 0.3}, {"value": 7}]}
  ],
  "sheet": {"n": [2, 4], "size": "40x40"})" +
         extra + "\n}\n";
}

std::vector<std::map<std::string, std::string>> read_csv(const std::string& path) {
  std::ifstream f(path);
  std::vector<std::map<std::string, std::string>> rows;
  auto split = [](const std::string& line) {
    std::vector<std::string> cells;
    std::string cell;
    bool quoted = false;
    for (char c : line) {
      if (c == '"')
        quoted = !quoted;
      else if (c == ',' && !quoted)
        cells.push_back(cell), cell.clear();
      else
        cell += c;
    }
    cells.push_back(cell);
    return cells;
  };
  std::string line;
  std::getline(f, line);
  const std::vector<std::string> header = split(line);
  while (std::getline(f, line)) {
    const std::vector<std::string> cells = split(line);
    EXPECT_EQ(cells.size(), header.size()) << line;
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < header.size() && i < cells.size(); ++i) row[header[i]] = cells[i];
    rows.push_back(row);
  }
  return rows;
}

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

TEST(CliBench, GoodManifestGivesAPlan) {
  const std::string m = write_file("good.json", tiny_manifest());
  const test::CliResult r = test::run_cli("bench --dry-run --manifest " + m);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("torus"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("views anterior oblique"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("n 1 2 4 auto"), std::string::npos) << r.out;
}

TEST(CliBench, BadManifestsNameFileAndKey) {
  struct Case {
    std::string text, expect;
  };
  const std::string base = tiny_manifest();
  auto replace = [&](const std::string& from, const std::string& to) {
    std::string s = base;
    const auto at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return s.replace(at, from.size(), to);
  };
  const std::vector<Case> cases{
      {"{ \"name\": ", "not valid JSON"},
      {replace("\"reps\"", "\"repz\""), "repz: unknown key"},
      {replace("{\"value\": 0,", "{\"value\": \"zero\","),
       "models[0].surfaces[0].value: expected a number"},
      {replace("[1, 2, 4]", "[1, 0, 4]"), "n[1]: must be in 1..64"},
      {replace("\"48x48\"", "\"48by48\""), "sizes[0]: --size '48by48' is not WxH"},
      {replace("\"builtin:torus\",", "\"builtin:torus\", \"zoom\": -1,"),
       "models[0].zoom: must be positive"},
      {replace("\"alpha\": 0.3", "\"alpha\": 3"), "models[1].surfaces[0].alpha"},
      {replace("\"view\": \"anterior\"", "\"view\": \"sideways\""), "views[0].view"},
      {replace("\"name\": \"shells\"", "\"name\": \"torus\""),
       "models[1].name: model 'torus' twice"},
      {tiny_manifest(",\n  \"scaling\": {\"model\": \"teapot\"}"),
       "scaling.model: no model named 'teapot'"},
      {replace("\"builtin:torus\"", "\"no/such/file.nrrd\""), "no/such/file.nrrd not found"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const std::string m = write_file("bad" + std::to_string(i) + ".json", cases[i].text);
    const test::CliResult r = test::run_cli("bench --dry-run --manifest " + m);
    EXPECT_EQ(r.status, 2) << cases[i].expect;
    EXPECT_NE(r.err.find(m), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(cases[i].expect), std::string::npos)
        << "expected '" << cases[i].expect << "' in: " << r.err;
  }
  // A missing file of a model marked optional is skipped, not an error.
  const std::string opt = write_file(
      "optional.json", replace("\"builtin:torus\",", "\"no/such/file.nrrd\", \"optional\": true,"));
  EXPECT_EQ(test::run_cli("bench --dry-run --manifest " + opt).status, 0);
}

TEST(CliBench, TinySuiteOutputsAgree) {
  const std::string m = write_file("tiny.json", tiny_manifest());
  const std::string out = test::temp_path("tiny_out"), page = test::temp_path("page/results.md");
  const test::CliResult r = test::run_cli("bench --backend cpu --no-plots --no-peers --manifest " +
                                          m + " --out " + out + " --page " + page);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto rows = read_csv(out + "/results.csv");
  // 2 models x 2 views x (baseline, skipping, n = 1, 2, 4, sampled baseline, auto, sampled
  // auto, paper).
  ASSERT_EQ(rows.size(), 2u * 2 * 9);
  auto num = [](const std::map<std::string, std::string>& row, const char* key) {
    return std::stod(row.at(key));
  };
  std::map<std::string, std::map<std::string, std::string>> baseline, skipping;  // model/view
  for (const auto& row : rows) {
    if (row.at("method") == "baseline") baseline[row.at("model") + "/" + row.at("view")] = row;
    if (row.at("method") == "skipping") skipping[row.at("model") + "/" + row.at("view")] = row;
  }
  ASSERT_EQ(baseline.size(), 4u);
  ASSERT_EQ(skipping.size(), 4u);
  std::map<std::string, std::vector<double>> accel_by_cell;  // model/n -> per view
  for (const auto& row : rows) {
    const auto& b = baseline.at(row.at("model") + "/" + row.at("view"));
    const auto& sk = skipping.at(row.at("model") + "/" + row.at("view"));
    if (row.at("method") != "baseline") {
      EXPECT_NEAR(num(row, "skip_accel_reads"), num(sk, "voxel_reads") / num(row, "voxel_reads"),
                  1e-6);
    }
    const bool sampled = row.at("method") == "paper" || row.at("method").rfind("sampled", 0) == 0;
    EXPECT_EQ(row.at("intersect"), sampled ? "sampled" : "exact") << row.at("method");
    if (!sampled) {  // every exact configuration: not one wrong pixel
      EXPECT_EQ(row.at("wrong_pixels"), "0") << row.at("model") << " " << row.at("method");
    }
    EXPECT_NEAR(num(row, "accel_time"), num(b, "min_ms") / num(row, "min_ms"),
                1e-6 * num(row, "accel_time"));
    EXPECT_NEAR(num(row, "accel_reads"), num(b, "voxel_reads") / num(row, "voxel_reads"), 1e-6);
    EXPECT_EQ(row.at("reps"), "2");
    EXPECT_LE(num(row, "min_ms"), num(row, "median_ms"));
    EXPECT_EQ(row.at("covered_pixels"), b.at("hit_pixels"));
    EXPECT_NEAR(num(row, "limit_reads"), num(b, "hit_pixels") * 32, 1e-6);
    EXPECT_NEAR(num(row, "efficiency"), num(row, "voxel_reads") / num(row, "limit_reads"), 1e-6);
    EXPECT_EQ(num(row, "voxel_reads"),
              sampled ? 8 * (num(row, "samples") + num(row, "samples_shading")) : num(row, "reads"));
    EXPECT_GT(num(b, "hit_pixels"), 0) << row.at("model");
    if (row.at("method") == "skipping") {
      EXPECT_LE(num(row, "voxel_reads"), num(b, "voxel_reads"));
      accel_by_cell[row.at("model") + "/skipping"].push_back(num(row, "accel_time"));
    }
    if (row.at("method") == "twopass" && row.at("n") == "1") {  // n = 1 is the baseline exactly
      EXPECT_EQ(row.at("hit_miss"), "0");
      EXPECT_EQ(row.at("layer_mismatch"), "0");
      EXPECT_EQ(row.at("psnr_db"), "inf");
    }
    if (row.at("method") == "twopass") {
      EXPECT_EQ(num(row, "reads"), num(row, "reads_pass1") + num(row, "reads_pass2"));
      accel_by_cell[row.at("model") + "/" + row.at("n")].push_back(num(row, "accel_time"));
    }
    if (row.at("method") == "auto") {
      EXPECT_GE(num(row, "n"), 0);  // 0: the controller took the skipping baseline
      EXPECT_FALSE(row.at("auto_history").empty());
      EXPECT_TRUE(row.at("chosen_method") == "baseline" || row.at("chosen_method") == "twopass");
    } else if (row.at("method") != "paper" && row.at("method") != "sampled auto") {
      EXPECT_EQ(row.at("chosen_method"), "") << row.at("method");
    }
  }
  // JSON: the same rows and numbers.
  const nlohmann::json j = nlohmann::json::parse(slurp(out + "/results.json"));
  ASSERT_EQ(j["rows"].size(), rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(j["rows"][i]["model"], rows[i].at("model"));
    EXPECT_EQ(std::to_string(j["rows"][i]["stats"]["samples"].get<std::uint64_t>()),
              rows[i].at("samples"));
    EXPECT_NEAR(j["rows"][i]["time_ms"]["min"].get<double>(), num(rows[i], "min_ms"),
                1e-6 * num(rows[i], "min_ms"));
  }
  EXPECT_FALSE(j["targets"].empty());
  // Markdown: Table 1's torus row holds the mean over views of the CSV's accelerations.
  const std::string md = slurp(out + "/table1.md");
  std::string expect = "| torus | torus |";
  for (const char* n : {"skipping", "1", "2", "4"}) {
    const auto& v = accel_by_cell.at(std::string("torus/") + n);
    char cell[32];
    std::snprintf(cell, sizeof cell, " %.2f |", (v[0] + v[1]) / 2);
    expect += cell;
  }
  EXPECT_NE(md.find(expect), std::string::npos) << "expected " << expect << " in\n" << md;
  EXPECT_NE(md.find("**Targets**"), std::string::npos);
  // The sheet: render, classes and one difference image per n, 4-pixel gaps.
  const Image<Rgba8> sheet = read_png(out + "/sheets/torus.png");
  EXPECT_EQ(sheet.width, 4 * 40 + 3 * 4);
  EXPECT_EQ(sheet.height, 40);
  // The page names the machine, the backend and the date, and shows the sheet.
  const std::string p = slurp(page);
  for (const char* s : {"Machine:", "Backend: cpu", "Date:", "Table 1", "images/results/"})
    EXPECT_NE(p.find(s), std::string::npos) << s;
  EXPECT_TRUE(fs::exists(fs::path(page).parent_path() / "images/results/tiny_sheet_torus.png"));
}

// The auto row measures what the controller settled on. Where it took the skipping baseline
// (a small image, where the beams and T's rays cost more than the culling saves) the row says
// so and its counts are the skipping baseline row's; where it took two-pass, the row's n is the
// last of its history.
TEST(CliBench, AutoRowMeasuresWhatTheControllerChose) {
  const std::string m = write_file("auto_choice.json", R"({
  "name": "auto choice",
  "sizes": ["24x24", "64x64", "128x128", "256x256"],
  "n": [3],
  "reps": 1,
  "views": [{"view": "anterior"}],
  "models": [{"name": "sphere", "file": "builtin:sphere", "builtin_size": 48,
              "surfaces": [{"value": 0}]}],
  "sheet": {"n": []}
})");
  const std::string out = test::temp_path("auto_choice_out");
  const test::CliResult r =
      test::run_cli("bench --backend cpu --no-plots --no-peers --manifest " + m + " --out " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto rows = read_csv(out + "/results.csv");
  std::map<std::string, std::map<std::string, std::string>> skipping;  // by size
  for (const auto& row : rows)
    if (row.at("method") == "skipping") skipping[row.at("width") + "x" + row.at("height")] = row;
  int baseline_rows = 0, twopass_rows = 0;
  for (const auto& row : rows) {
    if (row.at("method") != "auto") continue;
    const std::string size = row.at("width") + "x" + row.at("height");
    const std::string last = row.at("auto_history").substr(row.at("auto_history").rfind(' ') + 1);
    if (row.at("chosen_method") == "baseline") {
      ++baseline_rows;
      EXPECT_EQ(row.at("n"), "0") << size;
      EXPECT_EQ(last, "0") << size << ": history " << row.at("auto_history");
      for (const char* key : {"voxel_reads", "samples", "cell_tests", "reads_pass2"})
        EXPECT_EQ(row.at(key), skipping.at(size).at(key)) << size << " " << key;
    } else {
      ++twopass_rows;
      EXPECT_EQ(row.at("chosen_method"), "twopass") << size;
      EXPECT_EQ(row.at("n"), last) << size << ": history " << row.at("auto_history");
      EXPECT_NE(row.at("voxel_reads"), skipping.at(size).at("voxel_reads")) << size;
    }
  }
  // The controller takes both over these sizes (the baseline at 64x64 here): each row must be
  // what it took.
  EXPECT_GE(baseline_rows, 1) << "no size took the baseline: the test no longer tests it";
  EXPECT_GE(twopass_rows, 1) << "no size took two-pass: the test no longer tests it";
  const nlohmann::json j = nlohmann::json::parse(slurp(out + "/results.json"));
  for (const auto& row : j["rows"])
    if (row["method"] == "auto") {
      EXPECT_TRUE(row.contains("chosen_method"));
    }
  // The per-model table says "baseline" for the adaptive n where it took the baseline.
  EXPECT_NE(slurp(out + "/table1.md").find(" | baseline | "), std::string::npos);
}

TEST(CliBench, PeersAreSkippedOrCompared) {
  const std::string m = write_file("peers.json", tiny_manifest(R"(,
  "peers": {"enabled": true, "modes": ["raycast"], "frames": 1, "warmup": 0})"));
  const std::string out = test::temp_path("peer_out");
  const std::string common = "bench --backend cpu --no-plots --manifest " + m + " --out " + out;

  // No script: skipped with a message, the suite still succeeds.
  test::CliResult r = test::run_cli(common + " --vtk-peer /no/such/vtk_peer.py");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("VTK peers skipped"), std::string::npos) << r.err;
  auto peers = read_csv(out + "/peers.csv");
  ASSERT_EQ(peers.size(), 2u);  // one per model, first view
  EXPECT_EQ(peers[0].at("available"), "0");
  EXPECT_NE(peers[0].at("reason").find("not found"), std::string::npos);
  EXPECT_NE(slurp(out + "/table1.md").find("skipped: /no/such/vtk_peer.py not found"),
            std::string::npos);

  // A peer that says VTK is unavailable (exit 3): its reason is reported.
  const std::string absent = write_file("absent_peer.sh", R"(
for a in "$@"; do case "$a" in --json=*) json=${a#--json=} ;; esac; done
echo '{"available": false, "reason": "no VTK in this test"}' > "$json"
exit 3
)");
  r = test::run_cli(common + " --python /bin/sh --vtk-peer " + absent);
  ASSERT_EQ(r.status, 0) << r.err;
  peers = read_csv(out + "/peers.csv");
  ASSERT_EQ(peers.size(), 2u);
  EXPECT_EQ(peers[1].at("reason"), "no VTK in this test");
  EXPECT_EQ(peers[1].at("ours_ms"), "0");  // nothing to set ours beside

  // A peer that answers with an image of its own; `depth`, when given, is copied as its depth
  // (float32, NaN where it misses), which then decides its hits over the colour.
  const std::string args = test::temp_path("peer_args.txt");
  auto fake_peer = [&](const std::string& name, const Image<Rgba8>& image,
                       const std::vector<float>& depth) {
    const std::string png = test::temp_path(name + ".png"), raw = test::temp_path(name + ".depth");
    write_png(png, image);
    std::ofstream(raw, std::ios::binary)
        .write(reinterpret_cast<const char*>(depth.data()),
               std::streamsize(depth.size() * sizeof(float)));
    return write_file(name + ".sh", R"(
echo "$@" >> )" + args + R"(
for a in "$@"; do
  case "$a" in
    --json=*) json=${a#--json=} ;; --png=*) png=${a#--png=} ;; --depth=*) depth=${a#--depth=} ;;
  esac
done
cp )" + png + R"( "$png"
)" + (depth.empty() ? "" : "cp " + raw + " \"$depth\"\n") +
                                        R"(
echo '{"available": true, "vtk_version": "fake", "renderer": "none", "frame_ms": [5],
  "min_ms": 5, "median_ms": 5, "new_iso_min_ms": 7}' > "$json"
)");
  };
  auto baseline_of = [](const std::vector<std::map<std::string, std::string>>& rows,
                        const std::string& model) {
    for (const auto& row : rows)
      if (row.at("model") == model && row.at("view") == "anterior" &&
          row.at("method") == "baseline")
        return row;
    ADD_FAILURE() << "no baseline row of " << model;
    return std::map<std::string, std::string>{};
  };

  // An empty (black) image, no depth: every pixel we hit is a mismatch.
  fs::remove(args);
  r = test::run_cli(common + " --python /bin/sh --vtk-peer " +
                    fake_peer("black_peer", Image<Rgba8>(48, 48, Rgba8{0, 0, 0, 255}), {}));
  ASSERT_EQ(r.status, 0) << r.err;
  peers = read_csv(out + "/peers.csv");
  auto rows = read_csv(out + "/results.csv");
  ASSERT_EQ(peers.size(), 2u);
  for (const auto& p : peers) {
    const auto b = baseline_of(rows, p.at("model"));
    EXPECT_EQ(p.at("available"), "1");
    EXPECT_EQ(p.at("min_ms"), "5");
    EXPECT_EQ(p.at("new_iso_ms"), "7");
    EXPECT_NEAR(std::stod(p.at("mismatch_share")), std::stod(b.at("hit_pixels")) / (48 * 48), 1e-9);
    EXPECT_EQ(p.at("hit_miss"), b.at("hit_pixels"));
    EXPECT_EQ(p.at("both_hit"), "0");
    EXPECT_EQ(p.at("depth_median_vox"), "-1");
    // Ours: the default (auto) on GL where there is GL, at what it settled on, timed.
    EXPECT_TRUE(p.at("ours_backend") == "gl" || p.at("ours_backend") == "cpu");
    EXPECT_TRUE(p.at("ours_method") == "baseline" ||
                p.at("ours_method").rfind("twopass n=", 0) == 0)
        << p.at("ours_method");
    EXPECT_GT(std::stod(p.at("ours_ms")), 0);
    EXPECT_GT(std::stod(p.at("ours_new_iso_ms")), 0);
  }

  // A white image whose depth says every ray hits at 0 mm: the depth decides (every pixel we
  // miss is a mismatch), and where both hit the error is our depth (the torus and shells sit
  // tens of voxels from the eye, at unit spacing).
  const std::vector<float> zero(48 * 48, 0.0f);
  r = test::run_cli(common + " --python /bin/sh --vtk-peer " +
                    fake_peer("white_peer", Image<Rgba8>(48, 48, Rgba8{255, 255, 255, 255}), zero));
  ASSERT_EQ(r.status, 0) << r.err;
  peers = read_csv(out + "/peers.csv");
  rows = read_csv(out + "/results.csv");
  ASSERT_EQ(peers.size(), 2u);
  for (const auto& p : peers) {
    const auto b = baseline_of(rows, p.at("model"));
    EXPECT_EQ(std::stoul(p.at("hit_miss")), 48 * 48 - std::stoul(b.at("hit_pixels")));
    EXPECT_EQ(p.at("both_hit"), b.at("hit_pixels"));
    EXPECT_GT(std::stod(p.at("depth_median_vox")), 10);
    EXPECT_GE(std::stod(p.at("depth_p95_vox")), std::stod(p.at("depth_median_vox")));
  }
  // The peer got the volume and the camera in VTK's frame: 40^3 float32, unit spacing, the
  // 30 degree view angle, both isovalues of the shells.
  const std::string a = slurp(args);
  for (const char* s : {"--mode=raycast", "--dims=40,40,40", "--type=float32", "--spacing=1,1,1",
                        "--view-angle=30", "--size=48x48", "--isovalue=14 --isovalue=7",
                        "--focal=19.5,19.5,19.5", "--up=0,0,1", "--iso-step=", "--depth="})
    EXPECT_NE(a.find(s), std::string::npos) << s << " in " << a;
}

// The real peer (Debian's python3-vtk9, scripts/install_deps.sh) where it runs: VTK's images
// of the torus agree with our exact one but for a rim of pixels, and its depth within a voxel.
TEST(CliBench, VtkPeerAgreesWithOurImage) {
  if (std::system("/usr/bin/python3 -c 'import vtkmodules.vtkRenderingVolumeOpenGL2' 2>/dev/null"))
    GTEST_SKIP() << "VTK cannot be imported by /usr/bin/python3";
  const std::string m = write_file("vtk.json", tiny_manifest(R"(,
  "peers": {"enabled": true, "modes": ["raycast", "contour"], "frames": 1, "warmup": 0})"));
  const std::string out = test::temp_path("vtk_out");
  const test::CliResult r =
      test::run_cli("bench --backend cpu --no-plots --no-scaling --only torus --manifest " + m +
                    " --out " + out + " --vtk-peer " + ISOCAST_SOURCE_DIR + "/scripts/vtk_peer.py");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto peers = read_csv(out + "/peers.csv");
  ASSERT_EQ(peers.size(), 2u);
  for (const auto& p : peers) {
    if (p.at("available") != "1" && p.at("reason").find("display") != std::string::npos)
      GTEST_SKIP() << p.at("reason");
    ASSERT_EQ(p.at("available"), "1") << p.at("mode") << ": " << p.at("reason");
    EXPECT_GT(std::stod(p.at("min_ms")), 0);
    EXPECT_GT(std::stod(p.at("new_iso_ms")), 0);
    EXPECT_LT(std::stod(p.at("mismatch_share")), 0.03) << p.at("mode");
    EXPECT_GT(std::stoul(p.at("both_hit")), 80u) << p.at("mode");  // the torus: ~116 px
    EXPECT_LT(std::stod(p.at("depth_median_vox")), 1.0) << p.at("mode");
  }
}

}  // namespace
}  // namespace isocast
