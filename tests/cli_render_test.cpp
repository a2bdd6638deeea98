// `isocast render` through the built binary: it works with no data, writes what it is asked
// for, and answers bad options and values with a message and exit status 2.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>

#include "test_support.h"

namespace isocast {
namespace {

nlohmann::json read_json(const std::string& path) {
  std::ifstream f(path);
  return nlohmann::json::parse(f);
}

TEST(CliRender, RendersABuiltInWithNoDataAndWritesStats) {
  const std::string png = test::temp_path("torus.png"), json = test::temp_path("torus.json"),
                    depth = test::temp_path("torus.pfm");
  const test::CliResult r =
      test::run_cli("render --backend cpu --size 64x48 --builtin-size 32 --out " + png +
                    " --stats " + json + " --depth " + depth);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(std::filesystem::file_size(png) > 100);
  EXPECT_TRUE(std::filesystem::exists(depth));
  const nlohmann::json s = read_json(json);
  for (const char* key : {"samples", "time_ms", "width", "height", "method", "backend"})
    EXPECT_TRUE(s.contains(key)) << key;
  EXPECT_EQ(s["width"], 64);
  EXPECT_EQ(s["height"], 48);
  // The defaults: the exact intersection, skipping and the adaptive n, which takes certified
  // two-pass or, where its cost model finds it cheaper (a small image like this), the skipping
  // baseline.
  EXPECT_EQ(s["intersect"], "exact");
  EXPECT_EQ(s["certify"], s["method"] == "twopass");
  EXPECT_EQ(s["skip"], "minmax");
  EXPECT_TRUE(s.contains("auto_history"));
  EXPECT_EQ(s["backend"], "cpu");
  EXPECT_EQ(s["samples"].get<double>(), 0);
  EXPECT_GT(s["reads"].get<double>(), 0);
  EXPECT_GT(s["cell_tests"].get<double>(), 0);
}

TEST(CliRender, TwoPassReportsFidelityClassesAndT) {
  const std::string json = test::temp_path("tp.json"), classes = test::temp_path("classes.png"),
                    aux = test::temp_path("aux.png"), diff = test::temp_path("diff.png");
  const test::CliResult r = test::run_cli(
      "render --backend cpu --volume builtin:sphere --builtin-size 32 --size 64x64 --method "
      "twopass "
      "--n 4 --compare-baseline --stats " +
      json + " --classes " + classes + " --aux " + aux + " --diff " + diff + " --out " +
      test::temp_path("tp.png"));
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json s = read_json(json);
  EXPECT_EQ(s["n"], 4);
  EXPECT_TRUE(s.contains("samples_pass1") && s.contains("samples_pass2"));
  EXPECT_TRUE(s["classes"].contains("outline"));
  for (const char* key : {"hit_miss_mismatch", "layer_mismatch", "max_depth_error_steps", "psnr_db",
                          "speedup_reads", "speedup_time"})
    EXPECT_TRUE(s["fidelity"].contains(key)) << key;
  EXPECT_EQ(s["fidelity"]["hit_miss_mismatch"], 0);
  EXPECT_GT(s["fidelity"]["speedup_reads"].get<double>(), 1.0);
  for (const auto& p : {classes, aux, diff}) EXPECT_TRUE(std::filesystem::exists(p)) << p;
}

TEST(CliRender, AutoNRecordsTheAnalysisAndTheNextN) {
  const std::string json = test::temp_path("auto.json");
  const test::CliResult r = test::run_cli(
      "render --backend cpu --volume builtin:blobs --builtin-size 48 "
      "--size 96x96 --method twopass --n auto --stats " +
      json + " --out " + test::temp_path("auto.png"));
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json s = read_json(json);
  EXPECT_TRUE(s["aux"].contains("lone") && s["aux"].contains("tooth") && s["aux"].contains("S"));
  EXPECT_GE(s["next_n"].get<int>(), 1);
  EXPECT_FALSE(s["auto_history"].empty());
}

TEST(CliRender, BadOptionsAndValuesExitTwo) {
  const std::string out = " --out " + test::temp_path("bad.png");
  struct Case {
    const char* args;
    const char* says;  // part of the message
  };
  for (const Case& c :
       {Case{"render --no-such-option", "no-such-option"}, Case{"render --iso abc", "abc"},
        Case{"render --iso=1:zzzzzz", "zzzzzz"}, Case{"render --iso=1:ffffff:2", "opacity"},
        Case{"render --size 0x10", "size"}, Case{"render --size big", "big"},
        Case{"render --n 0", "--n"}, Case{"render --n fast", "fast"},
        Case{"render --method magic", "magic"}, Case{"render --view sideways", "sideways"},
        Case{"render --volume builtin:cube", "cube"},
        Case{"render --volume /nonexistent/head.nrrd", "/nonexistent/head.nrrd"},
        Case{"frobnicate", "frobnicate"}}) {
    const test::CliResult r = test::run_cli(std::string(c.args) + " --backend cpu" + out);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.err;
    EXPECT_NE((r.err + r.out).find(c.says), std::string::npos) << c.args << "\n" << r.err;
  }
}

// On a terminal the steps show on one line redrawn in place, which is erased at the end; the
// output on stdout is the same as without a terminal.
TEST(CliRender, ShowsItsStepsOnATerminalAndErasesThem) {
  if (!test::has_script()) GTEST_SKIP() << "script(1) (util-linux) is not installed";
  const std::string args =
      "render --backend cpu --volume builtin:sphere --builtin-size 24 --size 48x48 --method "
      "twopass --n auto --compare-baseline --out " +
      test::temp_path("tty.png");
  const test::CliResult t = test::run_cli_on_terminal(args);
  ASSERT_EQ(t.status, 0) << t.err;
  for (const char* step :
       {"] 0/4", "loading builtin:sphere", "] 1/4", "rendering 48x48 twopass, n auto", "] 2/4",
        "writing ", "] 3/4", "rendering 48x48 baselines, to compare"})
    EXPECT_NE(t.err.find(step), std::string::npos) << step << " in\n" << t.err;
  EXPECT_EQ(t.err.find('\n'), std::string::npos) << "the bar is redrawn in place:\n" << t.err;
  const std::string erase = "\r\033[K";
  ASSERT_GE(t.err.size(), erase.size());
  EXPECT_EQ(t.err.substr(t.err.size() - erase.size()), erase) << "the bar is left on screen";
  const test::CliResult plain = test::run_cli(args);
  ASSERT_EQ(plain.status, 0) << plain.err;
  EXPECT_EQ(plain.err, "");
  // Certified --n auto picks n from the pass times, so n and the sample counts may differ run to
  // run (the image does not).
  auto without_times = [](const std::string& s) {
    return std::regex_replace(
        s,
        std::regex("[0-9.]+ ms|[0-9.]+x time|n=[0-9]+|[0-9]+ samples \\([0-9.]+ per pixel\\)|"
                   "[0-9.]+x samples"),
        "T");
  };
  EXPECT_EQ(without_times(t.out), without_times(plain.out));
}

TEST(CliRender, HelpOnEveryCommand) {
  for (const char* cmd : {"--help", "render --help", "info --help"}) {
    const test::CliResult r = test::run_cli(cmd);
    EXPECT_EQ(r.status, 0) << cmd;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << cmd << "\n" << r.out;
  }
}

}  // namespace
}  // namespace isocast
