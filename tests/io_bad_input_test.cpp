// Readers on bad and hostile files: each case must raise InputError naming the file and the
// problem, and nothing may crash.
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <random>

#include "io_fixtures.h"
#include "isocast/error.h"
#include "isocast/io.h"

namespace isocast {
namespace {

using test::bytes_of;
using test::compress;
using test::pattern;
using test::temp_path;
using test::write_file;

// Runs `load` and expects an InputError whose message names `file` and contains `keyword`.
void expect_error(const std::function<void()>& load, const std::string& file,
                  const std::string& keyword) {
  try {
    load();
    ADD_FAILURE() << "no error; expected one about '" << keyword << "' in " << file;
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(file), std::string::npos) << message;
    EXPECT_NE(message.find(keyword), std::string::npos) << message;
  }
}

void expect_load_error(const std::string& path, const std::string& keyword,
                       const LoadOptions& options = {}) {
  expect_error([&] { load_volume(path, options); }, path, keyword);
}

std::string nrrd_header(const std::string& sizes, const std::string& extra = "",
                        const std::string& type = "uint8") {
  return "NRRD0004\ntype: " + type + "\ndimension: 3\nsizes: " + sizes + "\n" + extra;
}

const std::string kRaw = "encoding: raw\n\n";

TEST(BadInput, TruncatedNrrdRaw) {
  write_file(temp_path("short.nrrd"), nrrd_header("4 4 4") + kRaw + std::string(50, 'a'));
  expect_load_error(temp_path("short.nrrd"), "truncated: expected 64 bytes");
  expect_load_error(temp_path("short.nrrd"), "found 50");
}

TEST(BadInput, TruncatedNrrdGzip) {
  const std::string gz = compress(bytes_of(pattern<std::uint16_t>(4096)), true);
  write_file(temp_path("short_gz.nrrd"),
             nrrd_header("16 16 16", "endian: little\nencoding: gzip\n\n", "uint16") +
                 gz.substr(0, gz.size() / 2));
  expect_load_error(temp_path("short_gz.nrrd"), "truncated");
}

TEST(BadInput, TruncatedMetaImage) {
  write_file(temp_path("short.mha"),
             "NDims = 3\nDimSize = 4 4 4\nElementType = MET_UCHAR\n"
             "ElementDataFile = LOCAL\n" +
                 std::string(63, 'a'));
  expect_load_error(temp_path("short.mha"), "truncated");
}

TEST(BadInput, TruncatedNifti) {
  const std::vector<std::int16_t> values = pattern<std::int16_t>(16 * 16 * 16);
  const std::string nii = temp_path("short.nii");
  test::write_nifti(nii, {16, 16, 16}, DT_INT16, values.data(), 1);
  std::filesystem::resize_file(nii, std::filesystem::file_size(nii) - 100);
  expect_load_error(nii, "truncated: expected 8192 bytes");

  const std::string gz = temp_path("short.nii.gz");
  test::write_nifti(gz, {16, 16, 16}, DT_INT16, values.data(), 2);
  std::filesystem::resize_file(gz, std::filesystem::file_size(gz) / 2);
  expect_load_error(gz, "truncated");
}

TEST(BadInput, TruncatedRaw) {
  write_file(temp_path("short.raw"), std::string(99, 'a'));
  LoadOptions options;
  options.raw = RawOptions{};
  options.raw->dims = {10, 10, 1};
  expect_load_error(temp_path("short.raw"), "truncated: expected 100 bytes", options);
}

TEST(BadInput, HeaderAndSizeDisagree) {
  write_file(temp_path("long.raw"), std::string(101, 'a'));
  LoadOptions options;
  options.raw = RawOptions{};
  options.raw->dims = {10, 10, 1};
  expect_load_error(temp_path("long.raw"), "header and size disagree", options);

  write_file(temp_path("long_gz.nrrd"),
             nrrd_header("4 4 4", "encoding: gzip\n\n") + compress(std::string(65, 'a'), true));
  expect_load_error(temp_path("long_gz.nrrd"), "header and size disagree");
}

TEST(BadInput, UnknownScalarType) {
  write_file(temp_path("type.nrrd"), nrrd_header("1 1 1", kRaw, "quaternion") + "abcd");
  expect_load_error(temp_path("type.nrrd"), "scalar type 'quaternion'");
  write_file(temp_path("int64.nrrd"),
             nrrd_header("1 1 1", "endian: little\n" + kRaw, "int64") + std::string(8, '\0'));
  expect_load_error(temp_path("int64.nrrd"), "scalar type 'int64'");
  write_file(temp_path("type.mha"),
             "NDims = 3\nDimSize = 1 1 1\nElementType = MET_QUAD\n"
             "ElementDataFile = LOCAL\nabcd");
  expect_load_error(temp_path("type.mha"), "scalar type 'MET_QUAD'");
  const std::vector<std::uint8_t> rgb(8 * 3);
  test::write_nifti(temp_path("rgb.nii"), {2, 2, 2}, DT_RGB24, rgb.data(), 1);
  expect_load_error(temp_path("rgb.nii"), "scalar type 'NIFTI_TYPE_RGB24'");
}

TEST(BadInput, ZeroNegativeAndOverflowingDims) {
  write_file(temp_path("zero.nrrd"), nrrd_header("4 0 4") + kRaw);
  expect_load_error(temp_path("zero.nrrd"), "dimension 1 is 0");
  write_file(temp_path("negative.nrrd"), nrrd_header("4 4 -5") + kRaw);
  expect_load_error(temp_path("negative.nrrd"), "dimension 2 is -5");
  write_file(temp_path("huge.nrrd"), nrrd_header("4000000000 4000000000 4000000000") + kRaw);
  expect_load_error(temp_path("huge.nrrd"), "overflow");
  write_file(temp_path("huge.mha"),
             "NDims = 3\nDimSize = 4000000000 4000000000 4000000000\n"
             "ElementType = MET_UCHAR\nElementDataFile = LOCAL\n");
  expect_load_error(temp_path("huge.mha"), "overflow");
  // Too large for 64 bits even as a number.
  write_file(temp_path("digits.nrrd"), nrrd_header("4 4 99999999999999999999") + kRaw);
  expect_load_error(temp_path("digits.nrrd"), "invalid 'sizes'");
  // Large but representable: refused before any allocation, by the (default) memory limit and,
  // without a limit, for the missing data.
  LoadOptions unlimited;
  unlimited.memory_limit = SIZE_MAX;
  write_file(temp_path("big.nrrd"), nrrd_header("100000 100000 100000") + kRaw + "abc");
  expect_load_error(temp_path("big.nrrd"), "over the memory limit");
  expect_load_error(temp_path("big.nrrd"), "truncated", unlimited);
  write_file(temp_path("big_gz.nrrd"),
             nrrd_header("100000 100000 100000", "encoding: gzip\n\n") + compress("abc", true));
  expect_load_error(temp_path("big_gz.nrrd"), "over the memory limit");
  expect_load_error(temp_path("big_gz.nrrd"), "truncated", unlimited);
}

TEST(BadInput, CorruptGzip) {
  std::string gz = compress(bytes_of(pattern<std::uint8_t>(4096)), true);
  for (std::size_t i = gz.size() / 3; i < gz.size() / 3 + 40; ++i) gz[i] = char(0xff);
  write_file(temp_path("corrupt.nrrd"), nrrd_header("16 16 16", "encoding: gzip\n\n") + gz);
  expect_load_error(temp_path("corrupt.nrrd"), "corrupt");
  // A bad checksum at the end is caught too.
  std::string crc = compress(std::string(64, 'z'), true);
  crc[crc.size() - 6] ^= 0x55;
  write_file(temp_path("crc.nrrd"), nrrd_header("4 4 4", "encoding: gzip\n\n") + crc);
  expect_load_error(temp_path("crc.nrrd"), "corrupt");
  // MetaImage's zlib stream.
  write_file(temp_path("corrupt.mha"),
             "NDims = 3\nDimSize = 16 16 16\nElementType = MET_UCHAR\n"
             "CompressedData = True\nElementDataFile = LOCAL\n" +
                 std::string(500, 'q'));
  expect_load_error(temp_path("corrupt.mha"), "corrupt");
}

TEST(BadInput, MissingDetachedDataFile) {
  write_file(temp_path("lost.nhdr"), nrrd_header("2 2 2", "encoding: raw\ndata file: lost.raw\n"));
  expect_load_error(temp_path("lost.nhdr"), temp_path("lost.raw") + " not found");
  write_file(temp_path("lost.mhd"),
             "NDims = 3\nDimSize = 2 2 2\nElementType = MET_UCHAR\nElementDataFile = gone.raw\n");
  expect_load_error(temp_path("lost.mhd"), temp_path("gone.raw") + " not found");
}

TEST(BadInput, NotThreeD) {
  write_file(
      temp_path("flat.nrrd"),
      "NRRD0004\ntype: uint8\ndimension: 2\nsizes: 4 4\nencoding: raw\n\n" + std::string(16, 'a'));
  expect_load_error(temp_path("flat.nrrd"), "not 3-D");
  write_file(temp_path("rgb.nrrd"),
             "NRRD0004\ntype: uint8\ndimension: 4\nsizes: 3 2 2 2\nkinds: RGB-color domain "
             "domain domain\nencoding: raw\n\n" +
                 std::string(24, 'a'));
  expect_load_error(temp_path("rgb.nrrd"), "axis 0 is of kind 'rgb-color'");
  write_file(temp_path("five.nrrd"),
             "NRRD0004\ntype: uint8\ndimension: 5\nsizes: 2 2 2 2 2\nencoding: raw\n\n" +
                 std::string(32, 'a'));
  expect_load_error(temp_path("five.nrrd"), "not 3-D or 4-D");
  const std::vector<float> series(2 * 2 * 2 * 3 * 2);
  test::write_nifti(temp_path("series.nii"), {2, 2, 2, 3, 2}, DT_FLOAT32, series.data(), 1);
  expect_load_error(temp_path("series.nii"), "more than 4 dimensions");
  write_file(temp_path("flat.mha"),
             "NDims = 2\nDimSize = 4 4\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n" +
                 std::string(16, 'a'));
  expect_load_error(temp_path("flat.mha"), "not 3-D");
}

TEST(BadInput, UnknownExtensionAndMissingFile) {
  write_file(temp_path("volume.xyz"), "whatever");
  expect_load_error(temp_path("volume.xyz"), "unknown file extension");
  write_file(temp_path("volume.raw"), "whatever");
  expect_load_error(temp_path("volume.raw"), "raw file has no header");
  expect_load_error(temp_path("nowhere.nrrd"), "file not found");
  expect_error([] { read_nifti(temp_path("nowhere.nii.gz")); }, temp_path("nowhere.nii.gz"),
               "file not found");
  expect_error([] { read_depth(temp_path("nowhere.pfm")); }, temp_path("nowhere.pfm"),
               "file not found");
}

TEST(BadInput, MemoryLimitExceeded) {
  write_file(temp_path("limit.nrrd"), nrrd_header("4 4 4") + kRaw + std::string(64, 'a'));
  LoadOptions options;
  options.memory_limit = 63;
  expect_load_error(temp_path("limit.nrrd"), "need 64 bytes", options);
  expect_load_error(temp_path("limit.nrrd"), "memory limit of 63 bytes", options);
  const std::vector<std::uint8_t> values(64);
  test::write_nifti(temp_path("limit.nii"), {4, 4, 4}, DT_UINT8, values.data(), 1);
  expect_load_error(temp_path("limit.nii"), "memory limit", options);
}

TEST(BadInput, MalformedHeaders) {
  const std::pair<std::string, std::string> cases[] = {
      {"NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2\nencoding: raw\n\n", "'sizes' has 2"},
      {"NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 x\nencoding: raw\n\n", "invalid 'sizes'"},
      {"NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\n\n", "'encoding'"},
      {"NRRD0004\ntype: short\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n\n", "'endian'"},
      {"NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\nencoding: bzip2\n\n", "encoding"},
      {"NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\nencoding: raw\nspace: weird\n\n",
       "unsupported space"},
      {"NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n"
       "space directions: (1,0,0) (0,1) (0,0,1)\n\n",
       "invalid 'space directions'"},
      {"NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n"
       "space directions: (1,0,0) (2,0,0) (0,0,1)\n\n" +
           std::string(8, 'a'),
       "singular"},
      {"NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\nencoding: raw\nno colon here\n\n",
       "malformed"},
      {"NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n", "blank line"},
      {"P5 not a nrrd", "not a NRRD file"},
  };
  for (const auto& [text, keyword] : cases) {
    SCOPED_TRACE(text);
    write_file(temp_path("bad.nrrd"), text);
    expect_load_error(temp_path("bad.nrrd"), keyword);
  }
  write_file(temp_path("bad.nii"), std::string(400, 'n'));
  expect_load_error(temp_path("bad.nii"), "not a readable NIfTI");
  write_file(temp_path("bad.pfm"), "P6\n2 2\n255\n");
  expect_error([] { read_depth(temp_path("bad.pfm")); }, temp_path("bad.pfm"), "PFM");
  write_file(temp_path("vol.nrrd"), nrrd_header("2 2 2") + kRaw + std::string(8, 'a'));
  expect_error([] { read_depth(temp_path("vol.nrrd")); }, temp_path("vol.nrrd"), "2-D float");
}

TEST(BadInput, WriteErrorsNameThePath) {
  const std::string missing = temp_path("no/such/folder/out");
  const Volume v = Volume::allocate({2, 2, 2}, ScalarType::UInt8);
  expect_error([&] { write_nrrd(v, missing + ".nrrd"); }, missing + ".nrrd", "cannot create");
  expect_error([&] { write_png(missing + ".png", Image<Rgba8>(2, 2)); }, missing + ".png",
               "cannot write PNG");
  expect_error([&] { write_depth(missing + ".pfm", Image<float>(2, 2)); }, missing + ".pfm",
               "cannot create");
  expect_error([&] { write_depth(temp_path("depth.tiff"), Image<float>(2, 2)); },
               temp_path("depth.tiff"), "extension");
}

// Mutated copies of good files: every outcome must be a volume or an InputError.
TEST(BadInput, MutatedFilesNeverCrash) {
  Volume v = Volume::allocate({6, 5, 4}, ScalarType::Int16);
  const std::vector<std::int16_t> values = pattern<std::int16_t>(v.voxel_count());
  std::memcpy(v.data(), values.data(), v.byte_size());
  write_nrrd(v, temp_path("good.nrrd"), true);
  write_nrrd(v, temp_path("good_raw.nrrd"), false);
  const std::string sources[] = {
      test::read_file(temp_path("good.nrrd")), test::read_file(temp_path("good_raw.nrrd")),
      "NDims = 3\nDimSize = 6 5 4\nElementType = MET_SHORT\nElementSpacing = 1 1 1\n"
      "CompressedData = True\nElementDataFile = LOCAL\n" +
          compress(bytes_of(values), false)};
  const char* names[] = {"fuzz.nrrd", "fuzz.nrrd", "fuzz.mha"};
  std::mt19937 rng(7);
  for (int round = 0; round < 600; ++round) {
    const int which = round % 3;
    std::string bytes = sources[which];
    const int edits = 1 + int(rng() % 4);
    for (int e = 0; e < edits; ++e) {
      const std::size_t at = rng() % bytes.size();
      switch (rng() % 3) {
        case 0:
          bytes[at] = char(rng());
          break;
        case 1:
          bytes.resize(at);
          break;
        default:
          bytes.insert(at, 1, "0123456789 -\n:("[rng() % 15]);
          break;
      }
      if (bytes.empty()) bytes.push_back('N');
    }
    write_file(temp_path(names[which]), bytes);
    try {
      load_volume(temp_path(names[which]));
    } catch (const InputError&) {
    }
  }
}

}  // namespace
}  // namespace isocast
