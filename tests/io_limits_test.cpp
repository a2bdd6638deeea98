// Memory limits and hostile files: headers that claim more than the machine has
// are refused before any allocation, with the size they would need; files the
// fuzzers found are kept in tests/data/regressions/ and must stay InputErrors.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "io_fixtures.h"
#include "isocast/error.h"
#include "isocast/io.h"

namespace isocast {
namespace {

namespace fs = std::filesystem;

using test::error_of;

// 60000^3 uint8 voxels: 216 TB, far beyond any machine this runs on.
const char kHugeNrrd[] =
    "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 60000 "
    "60000 60000\nencoding: raw\n\nabc";

TEST(MemoryLimit, DefaultIsThisMachinesMemory) {
  const std::size_t limit = default_memory_limit();
  EXPECT_GT(limit, std::size_t(64) << 20);
  EXPECT_LT(limit, std::size_t(1) << 50);
}

TEST(MemoryLimit, HugeHeaderRefusedBeforeAllocation) {
  const std::string path = test::temp_path("huge.nrrd");
  test::write_file(path, kHugeNrrd);
  const auto start = std::chrono::steady_clock::now();
  const std::string msg = error_of([&] { load_volume(path); });  // default limit
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(seconds, 1.0);
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find("need 216000000000000 bytes"), std::string::npos) << msg;
  EXPECT_NE(msg.find("this machine's memory"), std::string::npos) << msg;

  // The same through the other readers' headers.
  const std::string mha = test::temp_path("huge.mha");
  test::write_file(mha,
                   "NDims = 3\nDimSize = 60000 60000 60000\nElementType = MET_SHORT\n"
                   "ElementDataFile = LOCAL\nxx");
  const std::string msg2 = error_of([&] { load_volume(mha); });
  EXPECT_NE(msg2.find("need 432000000000000 bytes"), std::string::npos) << msg2;
  LoadOptions small;
  small.memory_limit = 1000;
  const std::string msg3 = error_of([&] { load_volume(mha, small); });
  EXPECT_NE(msg3.find("over the memory limit of 1000 bytes"), std::string::npos) << msg3;
}

TEST(MemoryLimit, CliRefusesHugeHeaderUnderLowAddressSpaceLimit) {
  const std::string path = test::temp_path("huge_cli.nrrd");
  test::write_file(path, kHugeNrrd);
  const test::CliResult r = test::run_cli("info \"" + path + "\"");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("216000000000000 bytes"), std::string::npos) << r.err;

  const test::CliResult small = test::run_cli("info --memory-limit 1K \"" + path + "\"");
  EXPECT_EQ(small.status, 2);
  EXPECT_NE(small.err.find("memory limit of 1024 bytes"), std::string::npos) << small.err;
  EXPECT_EQ(test::run_cli("info --memory-limit lots \"" + path + "\"").status, 2);

#if defined(__SANITIZE_ADDRESS__) || defined(ISOCAST_SANITIZED_CLI)
  GTEST_SKIP() << "AddressSanitizer reserves terabytes of address space: no "
                  "ulimit -v here";
#else
  // Under a 512 MiB address-space limit any attempt to allocate the volume
  // would fail with another message (or a crash): the refusal must come first.
  const std::string err = test::temp_path("ulimit.err");
  const std::string cmd = "ulimit -v 524288; \"" + std::string(ISOCAST_CLI) + "\" info \"" + path +
                          "\" >/dev/null 2>\"" + err + "\"";
  const int raw = std::system(("bash -c '" + cmd + "'").c_str());
  EXPECT_TRUE(WIFEXITED(raw) && WEXITSTATUS(raw) == 2) << raw;
  const std::string text = test::read_file(err);
  EXPECT_NE(text.find("the voxels need 216000000000000 bytes"), std::string::npos) << text;
#endif
}

// Every input a fuzzer found (fuzz/, scripts/fuzz.sh) once crashed, leaked or hung a reader;
// now each must be refused with an InputError naming the file, or, where the fix made it a
// readable file ("-loads" in its name), load. Named <reader>-<what>[-loads].<ext>.
TEST(Regressions, FuzzerFindingsAreInputErrors) {
  const fs::path dir = fs::path(ISOCAST_SOURCE_DIR) / "tests/data/regressions";
  int count = 0;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name == "README.md") continue;
    const std::string path = e.path().string();
    const std::string reader = name.substr(0, name.find('-'));
    LoadOptions options;
    options.memory_limit = 64u << 20;  // as the fuzzers run
    SCOPED_TRACE(name);
    try {
      if (reader == "nrrd")
        read_nrrd(path, options);
      else if (reader == "metaimage")
        read_metaimage(path, options);
      else if (reader == "nifti")
        read_nifti(path, options);
      else if (reader == "dicom")
        read_dicom(path, options);
      else
        ADD_FAILURE() << "unknown reader prefix in " << name;
      EXPECT_NE(name.find("-loads"), std::string::npos) << name << " loaded; it should be refused";
    } catch (const InputError& ex) {
      EXPECT_EQ(name.find("-loads"), std::string::npos) << ex.what();
      EXPECT_NE(std::string(ex.what()).find(path), std::string::npos) << ex.what();
    }
    ++count;
  }
  std::printf("%d regression files\n", count);
}

}  // namespace
}  // namespace isocast
