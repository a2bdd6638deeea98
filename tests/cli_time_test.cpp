// Time series through the built binary: `info` lists the steps, `render --time` draws one (and
// refuses a step there is not), `sequence --kind time` plays them, each frame the image that
// `render --time K` writes, bit for bit.
#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include "io_fixtures.h"
#include "test_support.h"

namespace isocast {
namespace {

std::string write_4d_nifti() {
  const std::string path = test::temp_path("cli_t4d.nii.gz");
  std::vector<float> values(8 * 8 * 8 * 3);
  for (std::size_t n = 0; n < values.size(); ++n) values[n] = float(n % 512) + 1000.0f * float(n / 512);
  test::write_nifti(path, {8, 8, 8, 3}, DT_FLOAT32, values.data(), 1);
  return path;
}

TEST(CliTime, InfoListsTheStepsAndRenderRefusesOneThereIsNot) {
  const std::string path = write_4d_nifti();
  const test::CliResult info = test::run_cli("info " + path);
  ASSERT_EQ(info.status, 0) << info.err;
  EXPECT_NE(info.out.find("time steps  3, 1 apart (the file's time unit); the above is step 0"),
            std::string::npos)
      << info.out;
  EXPECT_NE(info.out.find("step 2    range 2000 .. 2511"), std::string::npos) << info.out;
  const test::CliResult bad = test::run_cli("render --volume " + path + " --time 3 --size 8x8");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find(path + ": has no time step 3: it holds 3 steps, 0..2"), std::string::npos)
      << bad.err;
}

TEST(CliTime, SequencePlaysEachStepAsRenderDrawsIt) {
  const std::string dir = test::temp_path("cli_time_frames"), csv = test::temp_path("time.csv");
  const std::string volume = "--volume builtin:balloon --builtin-size 24 --builtin-steps 4 ";
  const test::CliResult r = test::run_cli("sequence --kind time --backend cpu --size 40x40 " +
                                          volume + "--csv " + csv + " --frames-dir " + dir);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("played 4 steps"), std::string::npos) << r.out;
  std::ifstream c(csv);
  std::string header, line;
  std::getline(c, header);
  EXPECT_NE(header.find("time_step,read_ms,pyramid_ms,wait_ms,upload_ms,prefetch_ms,cache_bytes"),
            std::string::npos)
      << header;
  int rows = 0;
  while (std::getline(c, line)) ++rows;
  EXPECT_EQ(rows, 4);
  const std::string png = test::temp_path("time_step2.png");
  const test::CliResult one = test::run_cli("render --backend cpu --size 40x40 " + volume +
                                            "--time 2 --out " + png);
  ASSERT_EQ(one.status, 0) << one.err;
  EXPECT_EQ(test::read_file(png), test::read_file(dir + "/frame_0002.png"));
  // Playing past the last step needs --loop.
  const test::CliResult past =
      test::run_cli("sequence --kind time --size 8x8 --no-compare " + volume + "--frames 5");
  EXPECT_EQ(past.status, 2);
  EXPECT_NE(past.err.find("--loop"), std::string::npos) << past.err;
}

}  // namespace
}  // namespace isocast
