// What the CLI says about bad input, word for word: the option, the value as given, what it may
// be in short numbers, once, on one line; warnings that keep the exit status 0; and nothing
// else on stderr (no library's own output, no progress when stderr is not a terminal).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "io_fixtures.h"
#include "isocast/builtin.h"
#include "isocast/error.h"
#include "test_support.h"

namespace isocast {
namespace {

// Each fails with status 2 and its one line on stderr, and nothing else.
struct Case {
  std::string args, message;
};
void expect_errors(const std::vector<Case>& cases) {
  for (const Case& c : cases) {
    const test::CliResult r = test::run_cli(c.args);
    EXPECT_EQ(r.status, 2) << c.args;
    EXPECT_EQ(r.err, "isocast: error: " + c.message + "\n") << c.args;
    EXPECT_EQ(r.out, "") << c.args;
  }
}

const std::string kRender =
    "render --builtin-size 16 --out " + test::temp_path("messages.png") + " ";
const std::string kSmall = kRender + "--size 16x16 ";

TEST(CliMessages, StepSaysTheRangeInShortNumbers) {
  expect_errors({
      {kRender + "--step 0", "--step '0': give a positive number"},
      {kRender + "--step=-1", "--step '-1': give a positive number"},
      // The built-ins have 1 mm voxels.
      {kRender + "--step 1e-9",
       "--step 1e-09: give at least 0.015625 mm (1/64 of the smallest voxel spacing)"},
      {"sequence --builtin-size 16 --step 0", "--step '0': give a positive number"},
  });
}

TEST(CliMessages, RangesOfNumbersAndIntegers) {
  expect_errors({
      {kRender + "--n 0", "--n '0': give an integer in 1..64 or auto"},
      {kRender + "--size 0x5", "--size '0x5': width and height must be integers in 1..16384"},
      {kRender + "--zoom 0", "--zoom '0': give a number in 0.01..1000"},
      {kRender + "--zoom abc", "--zoom 'abc': give a number in 0.01..1000"},
      {kRender + "--elevation 100", "--elevation '100': give a number in -90..90"},
      {kRender + "--fov 0.5", "--fov '0.5': give a number in 1..170"},
      {kRender + "--threads 1.5", "--threads '1.5': give an integer in 0..1024"},
      {kRender + "--refine 31", "--refine '31': give an integer in 0..30"},
      {"render --builtin-size 4", "--builtin-size '4': give an integer in 8..2048"},
      {"render --builtin-size 2000",
       "--builtin-size 2000: at most 1024 in one process (up to 2048 with --distributed)"},
      {"sequence --frames 0", "--frames '0': give an integer in 1..100000"},
      {"sequence --zoom-max 1000", "--zoom-max '1000': give a number in 1..100"},
      {"view --builtin-size 2000", "--builtin-size '2000': give an integer in 8..1024"},
      {"bench --threads=-1", "--threads '-1': give an integer in 0..1024"},
      {kRender + "--raw-dims 4,0,4", "--raw-dims '0': give a positive integer"},
      {kRender + "--raw-dims 4,4,4 --raw-spacing 1,0,1",
       "--raw-spacing '0': give a positive number"},
      {kRender + "--raw-dims 4,4,4 --raw-skip=-1", "--raw-skip '-1': give an integer of 0 or more"},
      {kRender + "--azimuth abc", "--azimuth 'abc': give a number"},
  });
}

TEST(CliMessages, ChoicesAndUnknownOptions) {
  expect_errors({
      {kRender + "--method fast", "--method 'fast': give baseline or twopass"},
      {kRender + "--view up",
       "--view 'up': give anterior, posterior, left, right, superior or inferior"},
      {kRender + "--cull-footprint 3", "--cull-footprint '3': give 2 or 4"},
      {kRender + "--backend vulkan", "--backend 'vulkan': give cpu, gl or auto"},
      {kRender + "--bogus", "unknown option --bogus; isocast render --help lists the options"},
      {"info a.nrrd b.nrrd", "unexpected argument 'b.nrrd'; isocast info --help lists the options"},
      {kRender + "--size", "--size needs a value"},
      {kSmall + "--size 8x8", "--size is given more than once"},
      {"frobnicate",
       "unknown command 'frobnicate'; the commands are render, info, sequence, bench, view"},
  });
}

TEST(CliMessages, ACorruptNiftiIsOurMessageAlone) {
  // dim[0] = 9 (in neither byte order a valid 0..7): niftilib refuses the header and would say
  // so on stderr itself.
  std::string header(352, '\0');
  const std::int32_t size = 348;
  const std::int16_t dim0 = 9;
  std::memcpy(&header[0], &size, 4);
  std::memcpy(&header[40], &dim0, 2);
  std::memcpy(&header[344], "n+1", 4);
  const std::string path = test::temp_path("bad_dim.nii");
  test::write_file(path, header);
  expect_errors({{"info " + path, path + ": not a readable NIfTI-1 or NIfTI-2 file (bad or "
                                         "truncated header; niftilib: bad dim[0])"}});
  const test::CliResult r = test::run_cli("render --volume " + path);
  EXPECT_EQ(r.err.find("** ERROR"), std::string::npos) << r.err;
}

TEST(CliMessages, AnIsovalueOutsideTheValuesIsWarnedOnceAndTheRenderSucceeds) {
  const ValueRange range = make_builtin("torus", 16).volume.range();
  const std::string warning =
      "isocast: warning: isovalue 5000 is outside the values of "
      "builtin:torus, " +
      number_text(range.min) + ".." + number_text(range.max) + ": its surface is empty\n";
  test::CliResult r = test::run_cli(kSmall + "--iso 5000");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, warning);
  // Each surface on its own; one inside the range says nothing.
  r = test::run_cli(kSmall + "--iso 0.5 --iso 5000");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, warning);
  // At the smallest value every sample is at or above it: nothing to cross either.
  const std::string raw = test::temp_path("ten_to_17.raw");
  test::write_file(raw, "\x0a\x0b\x0c\x0d\x0e\x0f\x10\x11");
  r = test::run_cli(kSmall + "--volume " + raw + " --raw-dims 2,2,2 --iso 10");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "isocast: warning: isovalue 10 is the smallest value of " + raw +
                       ", 10..17: its surface is empty\n");
  // sequence: every surface, and the ends of an isovalue sweep.
  r = test::run_cli(
      "sequence --volume builtin:torus --builtin-size 16 --size 16x16 --frames 2 "
      "--no-compare --kind isosweep --sweep 0.5 5000");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find(warning), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("isovalue 0.5 "), std::string::npos) << r.err;
}

TEST(CliMessages, ASuccessfulRenderPrintsNothingOnStderrWhenItIsNoTerminal) {
  const test::CliResult r =
      test::run_cli(kSmall + "--method twopass --n auto --compare-baseline --stats " +
                    test::temp_path("quiet.json"));
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_NE(r.out.find("fidelity vs baseline"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace isocast
