// `mpirun -np P isocast render --distributed` (the MPI transport of isocast/distributed.h) on
// this machine, P = 1..4 oversubscribed: every rank reads or makes only its brick, and rank 0's
// image and depth are the single-process render's of the same command, bit for bit for opaque
// surfaces and within 1/255 per channel for transparent ones, with the same defaults (the exact
// intersection, certified two-pass, n auto). A rank that cannot read its brick stops all of
// them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <vector>

#include "frame_checks.h"
#include "isocast/io.h"
#include "test_support.h"

namespace isocast {
namespace {

#ifdef ISOCAST_HAS_MPI

std::string mpirun(int ranks) {
  // As root (CI's containers) OpenMPI must be told so; --oversubscribe: more ranks than cores.
  std::string command = std::string("\"") + ISOCAST_MPIEXEC + "\" -np " + std::to_string(ranks) +
                        " --oversubscribe --allow-run-as-root";
  // Under the sanitizers (scripts/test_sanitizers.sh): OpenMPI's plugins leak at exit and are
  // unloaded before LeakSanitizer looks, so their leaks cannot be suppressed by library name;
  // the ranks run with AddressSanitizer's other checks and without leak detection.
  if (const char* asan = std::getenv("ASAN_OPTIONS"))
    command += " -x ASAN_OPTIONS=" + std::string(asan) + ":detect_leaks=0";
  return command;
}

struct Outputs {
  Image<Rgba8> color;
  Image<float> depth;
};

// `args` on one process (ranks 0) or `ranks` of them; the ranks run a thread each (two cores).
Outputs render(const std::string& args, const std::string& tag, int ranks) {
  const std::string png = test::temp_path(tag + ".png"), depth = test::temp_path(tag + ".pfm");
  const std::string json = test::temp_path(tag + ".json");
  const std::string all = "render --backend cpu " + args + " --out " + png + " --depth " + depth;
  const test::CliResult r =
      ranks == 0 ? test::run_cli(all)
                 : test::run_cli(all + " --distributed --threads 1 --stats " + json, mpirun(ranks));
  EXPECT_EQ(r.status, 0) << tag << ": " << r.err << r.out;
  if (r.status != 0) return {};
  if (ranks > 0) {
    std::ifstream f(json);
    const nlohmann::json s = nlohmann::json::parse(f);
    EXPECT_EQ(s["ranks"], ranks) << tag;
    EXPECT_EQ(s["per_rank"].size(), std::size_t(ranks)) << tag;
    for (const auto& rank : s["per_rank"]) {
      EXPECT_GT(rank["voxels"].get<double>(), 0) << tag;
      EXPECT_TRUE(rank.contains("render_ms") && rank.contains("composite_ms") &&
                  rank.contains("bytes_sent") && rank.contains("voxel_reads") &&
                  rank.contains("method"))
          << tag;
    }
    EXPECT_GT(s["total"]["voxel_reads"].get<double>(), 0) << tag;
    // No --intersect: the single process's default.
    EXPECT_EQ(s["intersect"], args.find("--intersect sampled") == std::string::npos ? "exact"
                                                                                   : "sampled")
        << tag;
  }
  return {read_png(png), read_depth(depth)};
}

void expect_same(const std::string& args, const std::string& tag, std::vector<int> ranks,
                 bool transparent) {
  const Outputs one = render(args, tag + "_single", 0);
  ASSERT_FALSE(one.color.empty());
  for (int p : ranks) {
    const Outputs many = render(args, tag + "_np" + std::to_string(p), p);
    ASSERT_EQ(many.color.pixels.size(), one.color.pixels.size()) << tag << " np " << p;
    if (transparent)
      EXPECT_LE(test::max_channel_difference(many.color, one.color), 1) << tag << " np " << p;
    else
      EXPECT_EQ(many.color.pixels, one.color.pixels) << tag << " np " << p;
    EXPECT_EQ(many.depth.pixels, one.depth.pixels) << tag << " np " << p;
  }
}

TEST(CliDistributed, BuiltInsMatchOneProcess) {
  // The default method (certified two-pass, skipping, each rank's own adaptive n), the
  // baseline, a view across the cuts, and the sampled lattice.
  expect_same("--volume builtin:ribs --builtin-size 61 --size 96x80 --azimuth 30 --elevation 20",
              "ribs", {1, 2, 3, 4}, false);
  expect_same("--volume builtin:filaments --builtin-size 53 --size 64x64 --method baseline "
              "--azimuth 90",
              "filaments", {2, 4}, false);
  expect_same("--volume builtin:torus --builtin-size 45 --size 64x64 --ortho --elevation 60 --n 5",
              "torus", {3}, false);
  expect_same("--volume builtin:blobs --builtin-size 45 --size 64x64 --intersect sampled "
              "--azimuth 120",
              "blobs_sampled", {3}, false);
}

TEST(CliDistributed, TransparentLayersWithinOneLevel) {
  expect_same("--volume builtin:shells --builtin-size 47 --size 80x80 --azimuth 45", "shells",
              {2, 3, 4}, true);
}

// No method or intersection flags: the defaults of one process, its PNG and depth.
TEST(CliDistributed, CtHeadMatchesOneProcess) {
  const std::string ct = test::data_dir() + "/ct/cranium.nrrd";
  if (!std::ifstream(ct)) GTEST_SKIP() << ct << " is not there (scripts/fetch_data.sh)";
  expect_same("--volume " + ct + " --iso 400 --size 128x128 --azimuth 200", "ct_bone", {3},
              false);
  expect_same("--volume " + ct + " --iso=-400 --size 128x128 --azimuth 30 --elevation 20",
              "ct_skin", {3}, false);
  expect_same("--volume " + ct + " --iso=-400:e8c4a8:0.3 --iso 400 --size 128x128", "ct_layers",
              {4}, true);
}

// A rank whose brick lies past the end of a truncated file fails; every rank stops with its
// message and exit status 2, none waits for it.
TEST(CliDistributed, ARankThatCannotReadItsBrickStopsAll) {
  const std::string raw = test::temp_path("truncated.nrrd");
  {
    std::ofstream f(raw, std::ios::binary);
    f << "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 16 16 64\nencoding: raw\n\n";
    std::vector<char> bytes(16 * 16 * 40, 7);  // of 64 slices: the far brick's are missing
    f.write(bytes.data(), std::streamsize(bytes.size()));
  }
  const test::CliResult r = test::run_cli("render --distributed --volume " + raw +
                                              " --iso 3 --size 32x32 --out " +
                                              test::temp_path("truncated.png"),
                                          mpirun(2));
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("rank 1 of 2"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(raw), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("truncated"), std::string::npos) << r.err;
  // Both ranks said so.
  std::size_t lines = 0;
  for (std::size_t at = r.err.find("rank 1 of 2"); at != std::string::npos;
       at = r.err.find("rank 1 of 2", at + 1))
    ++lines;
  EXPECT_EQ(lines, 2u) << r.err;
}

#endif

// Without mpirun, the options that need the whole volume or a GPU are refused up front.
TEST(CliDistributed, RefusesWhatNoRankCanDo) {
  for (const char* extra : {"--compare-baseline", "--backend gl"}) {
    const test::CliResult r =
        test::run_cli(std::string("render --distributed --builtin-size 16 --size 8x8 ") + extra +
                      " --out " + test::temp_path("refused.png"));
    EXPECT_EQ(r.status, 2) << extra << ": " << r.err;
    EXPECT_NE(r.err.find("--distributed"), std::string::npos) << r.err;
  }
}

}  // namespace
}  // namespace isocast
