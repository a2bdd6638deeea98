// Region reads (LoadOptions::region, a brick for distributed rendering): a box read alone holds
// exactly the voxels of that box of the whole read, with the whole read's geometry, source and
// metadata, in every format and encoding; boxes outside the volume, truncated data and the
// memory limit give InputErrors naming the file.
#include <gdcmAttribute.h>
#include <gdcmReader.h>
#include <gdcmWriter.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "io/voxel_data.h"
#include "io_fixtures.h"
#include "isocast/error.h"
#include "isocast/io.h"

namespace isocast {
namespace {

namespace fs = std::filesystem;

using test::bytes_of;
using test::compress;
using test::error_of;
using test::pattern;
using test::temp_path;
using test::write_file;

// Not a multiple of anything: rows, slices and the volume end at odd byte counts.
const Dims kDims{13, 7, 5};
constexpr std::size_t kVoxels = 13 * 7 * 5;

std::string text(const VoxelBox& b) {
  const auto three = [](const Dims& d) {
    return std::to_string(d[0]) + "," + std::to_string(d[1]) + "," + std::to_string(d[2]);
  };
  return "box at (" + three(b.origin) + ") of (" + three(b.size) + ")";
}

// Every way a read can go: rows apart, whole rows of a slice, whole slices, a single voxel, the
// last voxel (a stream's end), a box touching each far face, and the whole volume.
std::vector<VoxelBox> boxes_of(const Dims& d) {
  const Dims quarter{d[0] / 4, d[1] / 4, d[2] / 4};
  const Dims half{std::max<std::int64_t>(1, d[0] / 2), std::max<std::int64_t>(1, d[1] / 2),
                  std::max<std::int64_t>(1, d[2] / 2)};
  std::vector<VoxelBox> boxes = {
      {quarter, half},
      {{0, d[1] / 3, d[2] / 3}, {d[0], half[1], half[2]}},
      {{0, 0, d[2] / 3}, {d[0], d[1], half[2]}},
      {{d[0] / 3, d[1] / 3, d[2] / 3}, {1, 1, 1}},
      {{d[0] - 1, d[1] - 1, d[2] - 1}, {1, 1, 1}},
      {{0, 0, 0}, d},
  };
  for (int a = 0; a < 3; ++a) {
    VoxelBox far{quarter, half};
    far.origin[a] = d[a] - half[a];
    boxes.push_back(far);
  }
  return boxes;
}

using Reader = std::function<Volume(const LoadOptions&)>;

Reader loader(const std::string& path) {
  return [path](const LoadOptions& o) { return load_volume(path, o); };
}

void expect_same_geometry(const Volume& a, const Volume& b) {
  const Geometry &ga = a.geometry(), &gb = b.geometry();
  for (int r = 0; r < 3; ++r) {
    EXPECT_EQ(ga.spacing[r], gb.spacing[r]);
    EXPECT_EQ(ga.origin[r], gb.origin[r]);
    for (int c = 0; c < 3; ++c) EXPECT_EQ(ga.direction(r, c), gb.direction(r, c));
  }
}

// Reads each box of boxes_of() with `read` and checks it against the whole read.
void expect_boxes_match(const Reader& read, const LoadOptions& base = {}) {
  const Volume whole = read(base);
  ASSERT_FALSE(whole.is_brick());
  for (const VoxelBox& box : boxes_of(whole.dims())) {
    SCOPED_TRACE(text(box));
    LoadOptions options = base;
    options.region = box;
    const Volume brick = read(options);
    ASSERT_EQ(brick.dims(), box.size);
    EXPECT_EQ(brick.window(), box);
    EXPECT_EQ(brick.full_dims(), whole.dims());
    EXPECT_EQ(brick.is_brick(), box.size != whole.dims());
    EXPECT_EQ(brick.type(), whole.type());
    EXPECT_EQ(brick.source, whole.source);
    EXPECT_EQ(brick.metadata, whole.metadata);
    expect_same_geometry(brick, whole);
    int wrong = 0;
    for (std::int64_t k = 0; k < box.size[2]; ++k)
      for (std::int64_t j = 0; j < box.size[1]; ++j)
        for (std::int64_t i = 0; i < box.size[0]; ++i)
          wrong += brick.value(i, j, k) !=
                   whole.value(box.origin[0] + i, box.origin[1] + j, box.origin[2] + k);
    EXPECT_EQ(wrong, 0);
  }
}

// A volume of kDims holding pattern<T>, at an oblique pose, to write with write_nrrd.
template <class T>
Volume pattern_volume(ScalarType type) {
  Volume v = Volume::allocate(kDims, type, "pattern");
  const std::vector<T> values = pattern<T>(kVoxels);
  std::memcpy(v.data(), values.data(), v.byte_size());
  Geometry g;
  g.spacing = {0.5, 0.75, 1.25};
  g.origin = {-12.5, 3.25, 40};
  g.direction = Mat3::from_columns({0, 1, 0}, {-1, 0, 0}, {0, 0, 1});
  v.set_geometry(g);
  return v;
}

TEST(Region, RawLittleAndBigEndianWithHeaderBytes) {
  const std::string path = temp_path("region.raw");
  RawOptions raw;
  raw.dims = kDims;
  raw.spacing = {0.5, 2, 3};

  write_file(path, std::string(17, 'h') + bytes_of(pattern<std::int16_t>(kVoxels)));
  raw.type = ScalarType::Int16;
  raw.header_bytes = 17;
  expect_boxes_match([&](const LoadOptions& o) { return read_raw(path, raw, o); });

  write_file(path, std::string(5, 'h') + bytes_of(pattern<float>(kVoxels), true));
  raw.type = ScalarType::Float32;
  raw.big_endian = true;
  raw.header_bytes = 5;
  LoadOptions as_raw;  // through load_volume, which hands the region to the raw reader
  as_raw.raw = raw;
  expect_boxes_match(loader(path), as_raw);

  write_file(path, bytes_of(pattern<std::uint8_t>(kVoxels)));
  raw.type = ScalarType::UInt8;
  raw.header_bytes = 0;
  expect_boxes_match([&](const LoadOptions& o) { return read_raw(path, raw, o); });
}

TEST(Region, NrrdRawAndGzipAttachedAndDetached) {
  for (bool gzip : {false, true}) {
    SCOPED_TRACE(gzip ? "gzip" : "raw");
    const std::string path = temp_path(gzip ? "region_gz.nrrd" : "region.nrrd");
    write_nrrd(pattern_volume<std::int16_t>(ScalarType::Int16), path, gzip);
    expect_boxes_match(loader(path));
    write_nrrd(pattern_volume<float>(ScalarType::Float32), path, gzip);
    expect_boxes_match(loader(path));
    write_nrrd(pattern_volume<std::uint8_t>(ScalarType::UInt8), path, gzip);
    expect_boxes_match(loader(path));
  }

  // Big endian in LPS space, which the reader turns into RAS geometry (the data stays).
  const std::string fields =
      "type: float\ndimension: 3\nsizes: 13 7 5\nendian: big\nspace: left-posterior-superior\n"
      "space directions: (0,0.5,0) (-2,0,0) (0,0,1.5)\nspace origin: (1,2,3)\n";
  const std::string big = bytes_of(pattern<float>(kVoxels), true);
  write_file(temp_path("region_lps.nrrd"), "NRRD0004\n" + fields + "encoding: raw\n\n" + big);
  expect_boxes_match(loader(temp_path("region_lps.nrrd")));

  // Detached data files: raw after skipped lines and bytes, gzip with a byte skip counted in
  // inflated bytes.
  write_file(temp_path("region_det.raw"), "one\ntwo\nXYZ" + big);
  write_file(temp_path("region_det.nhdr"), "NRRD0004\n" + fields +
                                               "encoding: raw\ndata file: region_det.raw\n"
                                               "line skip: 2\nbyte skip: 3\n");
  expect_boxes_match(loader(temp_path("region_det.nhdr")));
  write_file(temp_path("region_det.gz"), compress("0123456" + big, true));
  write_file(temp_path("region_detgz.nhdr"),
             "NRRD0004\n" + fields + "encoding: gzip\ndata file: region_det.gz\nbyte skip: 7\n");
  expect_boxes_match(loader(temp_path("region_detgz.nhdr")));
}

TEST(Region, MetaImageLocalAndDetachedPlainAndCompressed) {
  const std::string common =
      "ObjectType = Image\nNDims = 3\nBinaryData = True\nDimSize = 13 7 5\n"
      "ElementSpacing = 0.5 1.5 2.5\nOffset = 1 2 3\nTransformMatrix = 0 1 0 -1 0 0 0 0 1\n";
  const std::string shorts = bytes_of(pattern<std::int16_t>(kVoxels));
  const std::string bytes = bytes_of(pattern<std::uint8_t>(kVoxels));
  for (bool compressed : {false, true}) {
    SCOPED_TRACE(compressed ? "compressed" : "plain");
    const std::string flags =
        std::string("CompressedData = ") + (compressed ? "True" : "False") + "\n";
    const auto payload = [&](const std::string& data) {
      return compressed ? compress(data, false) : data;
    };
    write_file(
        temp_path("region.mha"),
        common + flags + "ElementType = MET_SHORT\nElementDataFile = LOCAL\n" + payload(shorts));
    expect_boxes_match(loader(temp_path("region.mha")));
    write_file(temp_path("region.bin"), payload(bytes));
    write_file(temp_path("region.mhd"),
               common + flags + "ElementType = MET_UCHAR\nElementDataFile = region.bin\n");
    expect_boxes_match(loader(temp_path("region.mhd")));
  }

  // Big endian after a header of 16 bytes, and data that ends the file (HeaderSize = -1).
  write_file(temp_path("region_msb.raw"),
             std::string(16, 'h') + bytes_of(pattern<float>(kVoxels), true));
  for (const char* header_size : {"16", "-1"}) {
    SCOPED_TRACE(header_size);
    write_file(temp_path("region_msb.mhd"),
               common + "ElementType = MET_FLOAT\nElementByteOrderMSB = True\nHeaderSize = " +
                   header_size + "\nElementDataFile = region_msb.raw\n");
    expect_boxes_match(loader(temp_path("region_msb.mhd")));
  }
}

TEST(Region, NiftiPlainAndGzipBothVersions) {
  const std::vector<std::int16_t> shorts = pattern<std::int16_t>(kVoxels);
  const double sform[3][4] = {{2, 0, 0, -10}, {0, 0, -4, 20}, {0, 3, 0, -30}};
  const auto oblique = [&](nifti_image& n) {
    n.sform_code = NIFTI_XFORM_SCANNER_ANAT;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) n.sto_xyz.m[r][c] = sform[r][c];
  };
  for (int version : {1, 2})
    for (const char* ext : {".nii", ".nii.gz"}) {
      const std::string path = temp_path("region" + std::to_string(version) + ext);
      SCOPED_TRACE(path);
      test::write_nifti(path, {13, 7, 5}, DT_INT16, shorts.data(), version, oblique);
      expect_boxes_match(loader(path));
    }

  // Scaled values become float32 in the brick as in the whole read.
  const std::string scaled = temp_path("region_scaled.nii.gz");
  test::write_nifti(scaled, {13, 7, 5}, DT_INT16, shorts.data(), 1, [](nifti_image& n) {
    n.scl_slope = 0.5;
    n.scl_inter = -3;
  });
  expect_boxes_match(loader(scaled));
  EXPECT_EQ(load_volume(scaled).type(), ScalarType::Float32);

  const std::vector<float> floats = pattern<float>(kVoxels);
  test::write_nifti(temp_path("region_f.nii"), {13, 7, 5}, DT_FLOAT32, floats.data(), 2);
  expect_boxes_match(loader(temp_path("region_f.nii")));
  // niftilib's whole read sets NaN and infinities to 0; a box does too (a fuzzer found them
  // differing), and so does a step of a series.
  std::vector<float> holes = floats;
  holes[0] = std::numeric_limits<float>::quiet_NaN();
  holes[kVoxels / 2] = std::numeric_limits<float>::infinity();
  holes[kVoxels - 1] = -std::numeric_limits<float>::infinity();
  const std::string holed = temp_path("region_nan.nii");
  test::write_nifti(holed, {13, 7, 5}, DT_FLOAT32, holes.data(), 1);
  expect_boxes_match(loader(holed));
  EXPECT_EQ(load_volume(holed).as<float>()[kVoxels / 2], 0.0f);
  holes.insert(holes.end(), floats.begin(), floats.end());
  const std::string holed_4d = temp_path("region_nan_4d.nii");
  test::write_nifti(holed_4d, {13, 7, 5, 2}, DT_FLOAT32, holes.data(), 1);
  LoadOptions first;
  first.time_step = 0;
  expect_boxes_match(loader(holed_4d), first);
  EXPECT_EQ(load_volume(holed_4d, first).as<float>()[0], 0.0f);
  // scan.nii.gz beside scan.nii: its voxels are its own (niftilib's load would read scan.nii's).
  test::write_nifti(temp_path("region_twin.nii"), {13, 7, 5}, DT_FLOAT32, holes.data(), 1);
  test::write_nifti(temp_path("region_twin.nii.gz"), {13, 7, 5}, DT_FLOAT32, floats.data(), 1);
  const Volume twin = load_volume(temp_path("region_twin.nii.gz"));
  EXPECT_EQ(std::memcmp(twin.data(), floats.data(), twin.byte_size()), 0);
  expect_boxes_match(loader(temp_path("region_twin.nii.gz")));
  const std::vector<std::uint8_t> bytes = pattern<std::uint8_t>(kVoxels);
  test::write_nifti(temp_path("region_4d.nii.gz"), {13, 7, 5, 1}, DT_UINT8, bytes.data(), 1);
  expect_boxes_match(loader(temp_path("region_4d.nii.gz")));
}

// A DICOM series of kDims made from a slice of the fuzz corpus (written by GDCM's writer) with
// its size, position and pixels replaced: slice k (along z, LPS) holds values[k * 13 * 7 ...].
// Names run against the positions, so the reader's sorting decides the slice order.
std::string write_dicom_series(const std::vector<std::int16_t>& values) {
  const std::string dir = temp_path("region_dicom");
  fs::remove_all(dir);
  fs::create_directories(dir);
  gdcm::Reader reader;
  const std::string seed =
      std::string(ISOCAST_SOURCE_DIR) + "/fuzz/corpus/dicom/ct_explicit_le.dcm";
  reader.SetFileName(seed.c_str());
  EXPECT_TRUE(reader.Read()) << seed;
  gdcm::DataSet& ds = reader.GetFile().GetDataSet();
  ds.Replace(gdcm::Attribute<0x0028, 0x0010>{std::uint16_t(kDims[1])}.GetAsDataElement());
  ds.Replace(gdcm::Attribute<0x0028, 0x0011>{std::uint16_t(kDims[0])}.GetAsDataElement());
  const std::size_t slice = std::size_t(kDims[0] * kDims[1]);
  for (std::int64_t k = 0; k < kDims[2]; ++k) {
    ds.Replace(
        gdcm::Attribute<0x0020, 0x0032>{{-10.0, 20.0, 5.0 + 2.5 * double(k)}}.GetAsDataElement());
    gdcm::DataElement pixels(gdcm::Tag(0x7fe0, 0x0010), 0, gdcm::VR::OW);
    pixels.SetByteValue(reinterpret_cast<const char*>(values.data() + std::size_t(k) * slice),
                        gdcm::VL(std::uint32_t(slice * sizeof(std::int16_t))));
    ds.Replace(pixels);
    gdcm::Writer writer;
    writer.SetFile(reader.GetFile());
    const std::string name = dir + "/IM" + std::to_string(kDims[2] - k);
    writer.SetFileName(name.c_str());
    EXPECT_TRUE(writer.Write()) << name;
  }
  return dir;
}

TEST(Region, DicomSeriesAndMultiFrameFile) {
  const std::vector<std::int16_t> values = pattern<std::int16_t>(kVoxels);
  const std::string dir = write_dicom_series(values);
  const Volume whole = load_volume(dir);
  ASSERT_EQ(whole.dims(), kDims);
  ASSERT_EQ(whole.type(), ScalarType::Int16);
  EXPECT_EQ(std::memcmp(whole.data(), values.data(), whole.byte_size()), 0);
  expect_boxes_match(loader(dir));

  // A multi-frame file is decoded whole, then cropped.
  expect_boxes_match(
      loader(std::string(ISOCAST_SOURCE_DIR) + "/fuzz/corpus/dicom/enhanced_multiframe.dcm"));
}

LoadOptions region(const VoxelBox& box) {
  LoadOptions o;
  o.region = box;
  return o;
}

// Expects an InputError from reading `path` with `options` that names the file and says `what`.
void expect_error(const std::string& path, const LoadOptions& options, const std::string& what) {
  const std::string message = error_of([&] { load_volume(path, options); });
  EXPECT_NE(message.find(path), std::string::npos) << message;
  EXPECT_NE(message.find(what), std::string::npos) << message;
}

TEST(Region, BoxOutsideTheVolumeNamesTheFile) {
  const std::string nrrd = temp_path("region_out.nrrd");
  write_nrrd(pattern_volume<std::int16_t>(ScalarType::Int16), nrrd, true);
  const std::string nii = temp_path("region_out.nii");
  const std::vector<std::int16_t> shorts = pattern<std::int16_t>(kVoxels);
  test::write_nifti(nii, {13, 7, 5}, DT_INT16, shorts.data(), 1);
  const std::string mha = temp_path("region_out.mha");
  write_file(mha,
             "NDims = 3\nDimSize = 13 7 5\nElementType = MET_SHORT\nElementDataFile = LOCAL\n" +
                 bytes_of(shorts));
  const std::string dicom = write_dicom_series(shorts);
  const std::string raw = temp_path("region_out.raw");
  write_file(raw, bytes_of(shorts));
  LoadOptions as_raw;
  as_raw.raw = RawOptions{kDims, ScalarType::Int16};

  const VoxelBox bad[] = {{{10, 0, 0}, {4, 1, 1}},  // past the +x face
                          {{0, 0, 5}, {1, 1, 1}},   // past the last slice
                          {{-1, 0, 0}, {2, 2, 2}},  // before the first voxel
                          {{0, 0, 0}, {0, 7, 5}}};  // empty
  for (const VoxelBox& box : bad) {
    SCOPED_TRACE(text(box));
    for (const std::string& path : {nrrd, nii, mha, dicom})
      expect_error(path, region(box), "is not inside the volume's 13x7x5");
    LoadOptions o = as_raw;
    o.region = box;
    expect_error(raw, o, "is not inside the volume's 13x7x5");
  }
}

// The data of a uint8 NRRD of kDims cut after `kept` bytes: slices 0 and 1 and 5 rows of slice 2.
constexpr std::size_t kKept = 13 * 7 * 2 + 13 * 5;

TEST(Region, TruncatedUncompressedData) {
  const std::vector<std::uint8_t> bytes = pattern<std::uint8_t>(kVoxels);
  const std::string data = bytes_of(bytes).substr(0, kKept);
  const std::string path = temp_path("region_short.nrrd");
  write_file(path, "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 13 7 5\nencoding: raw\n\n" + data);
  // Boxes whose rows lie past the end name the bytes they need.
  expect_error(path, region({{0, 0, 3}, {13, 7, 2}}),
               "truncated: expected bytes 273 to 454 (the box read) of the 455 bytes of voxel "
               "data after byte");
  expect_error(path, region({{2, 5, 2}, {3, 2, 1}}), "found " + std::to_string(kKept));
  expect_error(path, {}, "truncated: expected 455 bytes of voxel data");
  // A box whose rows all lie before the cut reads: only the bytes it needs must be there.
  const VoxelBox early{{4, 1, 1}, {6, 3, 2}};
  const Volume v = load_volume(path, region(early));
  for (std::int64_t k = 0; k < 2; ++k)
    for (std::int64_t j = 0; j < 3; ++j)
      for (std::int64_t i = 0; i < 6; ++i)
        EXPECT_EQ(v.value(i, j, k), bytes[std::size_t(((1 + k) * 7 + 1 + j) * 13 + 4 + i)]);

  // The same for NIfTI, whose uncompressed data a region read reads itself.
  const std::string nii = temp_path("region_short.nii");
  test::write_nifti(nii, {13, 7, 5}, DT_UINT8, bytes.data(), 1);
  const std::string whole = test::read_file(nii);
  write_file(nii, whole.substr(0, whole.size() - (kVoxels - kKept)));
  expect_error(nii, region({{0, 0, 4}, {13, 7, 1}}), "truncated");
  EXPECT_EQ(load_volume(nii, region(early)).value(0, 0, 0), bytes[(7 + 1) * 13 + 4]);

  // A headerless raw file is checked whole, as its size is the only check on the dimensions.
  const std::string raw = temp_path("region_short.raw");
  write_file(raw, data);
  LoadOptions o;
  o.raw = RawOptions{kDims, ScalarType::UInt8};
  o.region = early;
  expect_error(raw, o, "truncated: expected 455 bytes of voxel data");
}

TEST(Region, TruncatedCorruptAndOverlongGzip) {
  const std::string data = bytes_of(pattern<std::uint16_t>(kVoxels));
  const std::string header =
      "NRRD0004\ntype: uint16\ndimension: 3\nsizes: 13 7 5\nendian: little\nencoding: gzip\n\n";
  const std::string gz = compress(data, true);
  const VoxelBox last_slice{{0, 0, 4}, {13, 7, 1}}, first_rows{{0, 0, 0}, {13, 2, 1}};

  const std::string cut = temp_path("region_cut.nrrd");
  write_file(cut, header + gz.substr(0, gz.size() / 2));
  expect_error(cut, region(last_slice), "truncated: the compressed data ends after");
  expect_error(cut, region({{12, 6, 4}, {1, 1, 1}}), "ends after 0 of the 2 bytes of voxel data");
  // Inflating stops after the box's last byte, so a box early in the stream reads.
  EXPECT_EQ(load_volume(cut, region(first_rows)).dims(), first_rows.size);

  std::string garbled = gz;
  for (std::size_t i = 20; i < garbled.size() - 20; i += 7) garbled[i] = char(garbled[i] ^ 0x5a);
  const std::string corrupt = temp_path("region_corrupt.nrrd");
  write_file(corrupt, header + garbled);
  expect_error(corrupt, region(last_slice), "corrupt gzip/zlib data");

  // A stream longer than the header says: a box that ends the data finds out, one before does not.
  const std::string longer = temp_path("region_long.nrrd");
  write_file(longer, header + compress(data + "extra bytes", true));
  expect_error(longer, region(last_slice), "header and size disagree");
  EXPECT_EQ(load_volume(longer, region(first_rows)).dims(), first_rows.size);
}

TEST(Region, MemoryLimitAppliesToTheBox) {
  const std::vector<std::int16_t> shorts = pattern<std::int16_t>(kVoxels);  // 910 bytes
  const std::string nrrd = temp_path("region_limit.nrrd");
  write_nrrd(pattern_volume<std::int16_t>(ScalarType::Int16), nrrd, false);
  const std::string nii = temp_path("region_limit.nii");
  test::write_nifti(nii, {13, 7, 5}, DT_INT16, shorts.data(), 1,
                    [](nifti_image& n) { n.scl_slope = 2; });
  const std::string dicom = write_dicom_series(shorts);

  LoadOptions small;
  small.memory_limit = 400;
  for (const std::string& path : {nrrd, nii, dicom}) {
    SCOPED_TRACE(path);
    expect_error(path, small, "over the memory limit of 400 bytes");
    // 30 bytes of int16; NIfTI scales them into 60 more of float; DICOM decodes the box's slice
    // whole (182 bytes) into a buffer of 182 bytes, 394 in all.
    LoadOptions box = small;
    box.region = VoxelBox{{3, 2, 1}, {5, 3, 1}};
    EXPECT_EQ(load_volume(path, box).dims(), box.region->size);
    box.region = VoxelBox{{0, 0, 1}, {13, 7, 3}};  // 546 bytes
    expect_error(path, box, "over the memory limit of 400 bytes");
  }
}

TEST(Region, WholeRowsAndSlicesAreReadInOneRunEach) {
  const Dims d = kDims;
  const detail::ByteRuns rows = detail::box_runs({{2, 1, 1}, {5, 3, 2}}, d, 2);
  EXPECT_EQ(rows.count, 6u);
  EXPECT_EQ(rows.run, 10u);
  EXPECT_EQ(rows.start(0), ((1u * 7 + 1) * 13 + 2) * 2);
  EXPECT_EQ(rows.start(4), ((2u * 7 + 2) * 13 + 2) * 2);  // slice 2, row 2
  EXPECT_EQ(rows.total, kVoxels * 2);

  const detail::ByteRuns slabs = detail::box_runs({{0, 2, 1}, {13, 3, 3}}, d, 2);
  EXPECT_EQ(slabs.count, 3u);
  EXPECT_EQ(slabs.run, 13u * 3 * 2);
  EXPECT_EQ(slabs.start(1), ((2u * 7 + 2) * 13) * 2);

  const detail::ByteRuns slices = detail::box_runs({{0, 0, 2}, {13, 7, 3}}, d, 2);
  EXPECT_EQ(slices.count, 1u);
  EXPECT_EQ(slices.run, 13u * 7 * 3 * 2);
  EXPECT_TRUE(slices.to_the_end());
}

TEST(Region, CropOfABrickIsABrickOfTheWholeGrid) {
  const std::string path = temp_path("region_crop.nrrd");
  write_nrrd(pattern_volume<float>(ScalarType::Float32), path, false);
  const Volume brick = load_volume(path, region({{2, 1, 1}, {9, 5, 4}}));
  const Volume crop = detail::crop_volume(brick, {{3, 2, 1}, {4, 2, 2}});
  const Volume direct = load_volume(path, region({{5, 3, 2}, {4, 2, 2}}));
  EXPECT_EQ(crop.window(), direct.window());
  EXPECT_EQ(crop.full_dims(), kDims);
  EXPECT_EQ(crop.source, path);
  expect_same_geometry(crop, direct);
  ASSERT_EQ(crop.byte_size(), direct.byte_size());
  EXPECT_EQ(std::memcmp(crop.data(), direct.data(), crop.byte_size()), 0);
  const std::string outside = error_of([&] { detail::crop_volume(brick, {{5, 0, 0}, {5, 1, 1}}); });
  EXPECT_NE(outside.find(path), std::string::npos) << outside;
}

}  // namespace
}  // namespace isocast
