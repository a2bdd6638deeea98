// `isocast sequence` through the built binary: per-frame CSV and JSON against the baseline.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "test_support.h"

namespace isocast {
namespace {

TEST(CliSequence, RecordsEveryFrameAgainstItsBaseline) {
  const std::string csv = test::temp_path("seq.csv"), json = test::temp_path("seq.json");
  for (const char* kind : {"animated", "orbit"}) {
    const test::CliResult r = test::run_cli(
        std::string("sequence --backend cpu --method twopass --builtin-size 32 --size 48x48 "
                    "--frames 3 --kind ") +
        kind + " --csv " + csv + " --json " + json);
    ASSERT_EQ(r.status, 0) << kind << "\n" << r.err;
    std::ifstream c(csv);
    std::string header, line;
    std::getline(c, header);
    EXPECT_NE(header.find("hit_miss"), std::string::npos);
    int rows = 0;
    while (std::getline(c, line)) ++rows;
    EXPECT_EQ(rows, 3) << kind;
    std::ifstream j(json);
    const nlohmann::json s = nlohmann::json::parse(j);
    ASSERT_EQ(s["frames"].size(), 3u);
    for (const auto& f : s["frames"]) {
      EXPECT_TRUE(f.contains("fidelity"));
      EXPECT_TRUE(f.contains("aux"));
      EXPECT_GE(f["next_n"].get<int>(), 1);
    }
    EXPECT_TRUE(s["summary"].contains("hit_miss_total"));
  }
}

TEST(CliSequence, BadKindAndNExitTwo) {
  EXPECT_EQ(test::run_cli("sequence --kind spin").status, 2);
  EXPECT_EQ(test::run_cli("sequence --n 0 --frames 1").status, 2);
}

}  // namespace
}  // namespace isocast
