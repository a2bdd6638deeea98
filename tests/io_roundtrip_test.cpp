// Readers and writers on good files: values, type and geometry survive, in every format and
// encoding, with files written by isocast itself, by hand, by niftilib and by libpng.
#include <algorithm>
#include <gtest/gtest.h>
#include <png.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "io_fixtures.h"
#include "isocast/io.h"

namespace isocast {
namespace {

using test::bytes_of;
using test::compress;
using test::pattern;
using test::temp_path;
using test::write_file;

void expect_near(Vec3 a, Vec3 b, double tol = 1e-9) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

void expect_geometry(const Volume& v, Vec3 spacing, Vec3 origin, Vec3 i, Vec3 j, Vec3 k,
                     double tol = 1e-9) {
  expect_near(v.geometry().spacing, spacing, tol);
  expect_near(v.geometry().origin, origin, tol);
  expect_near(v.geometry().direction.column(0), i, tol);
  expect_near(v.geometry().direction.column(1), j, tol);
  expect_near(v.geometry().direction.column(2), k, tol);
}

template <class T>
void expect_values(const Volume& v, const std::vector<T>& values) {
  ASSERT_EQ(v.voxel_count(), values.size());
  EXPECT_EQ(std::memcmp(v.data(), values.data(), v.byte_size()), 0);
}

// A rotation about an oblique axis, so every direction component is non-trivial.
Geometry oblique_geometry() {
  const double c = std::cos(0.3), s = std::sin(0.3);
  const Mat3 rz = Mat3::from_columns({c, s, 0}, {-s, c, 0}, {0, 0, 1});
  const Mat3 rx = Mat3::from_columns({1, 0, 0}, {0, c, s}, {0, -s, c});
  Geometry g;
  g.direction = rx * rz;
  g.spacing = {0.5, 0.75, 1.25};
  g.origin = {-12.5, 3.25, 40};
  return g;
}

template <class T>
void nrrd_round_trip(ScalarType type, bool gzip) {
  SCOPED_TRACE(std::string(scalar_name(type)) + (gzip ? " gzip" : " raw"));
  const Dims dims{7, 5, 3};
  Volume v = Volume::allocate(dims, type);
  const std::vector<T> values = pattern<T>(v.voxel_count());
  std::memcpy(v.data(), values.data(), v.byte_size());
  v.set_geometry(oblique_geometry());
  const std::string path =
      temp_path(std::string("rt_") + scalar_name(type) + (gzip ? "_gz" : "") + ".nrrd");
  write_nrrd(v, path, gzip);
  const Volume r = load_volume(path);
  EXPECT_EQ(r.type(), type);
  EXPECT_EQ(r.dims(), dims);
  expect_values(r, values);
  const Geometry& g = oblique_geometry();
  expect_geometry(r, g.spacing, g.origin, g.direction.column(0), g.direction.column(1),
                  g.direction.column(2));
  EXPECT_EQ(r.source, path);
}

TEST(NrrdRoundTrip, EveryTypeRawAndGzip) {
  for (bool gzip : {false, true}) {
    nrrd_round_trip<std::uint8_t>(ScalarType::UInt8, gzip);
    nrrd_round_trip<std::int16_t>(ScalarType::Int16, gzip);
    nrrd_round_trip<std::uint16_t>(ScalarType::UInt16, gzip);
    nrrd_round_trip<float>(ScalarType::Float32, gzip);
    nrrd_round_trip<std::int8_t>(ScalarType::Int8, gzip);
    nrrd_round_trip<std::int32_t>(ScalarType::Int32, gzip);
    nrrd_round_trip<std::uint32_t>(ScalarType::UInt32, gzip);
    nrrd_round_trip<double>(ScalarType::Float64, gzip);
  }
}

TEST(NrrdReader, BigEndianAndTypeSpellings) {
  const std::vector<std::int16_t> values = pattern<std::int16_t>(24);
  for (const char* spelling : {"short", "int16", "int16_t", "signed short int", "short  int"}) {
    SCOPED_TRACE(spelling);
    const std::string path = temp_path("big.nrrd");
    write_file(path, std::string("NRRD0004\n# a comment\ntype: ") + spelling +
                         "\ndimension: 3\nsizes: 4 3 2\nendian: big\nencoding: raw\n"
                         "spacings: 2 3 4\nnote:=key value pairs are ignored\n\n" +
                         bytes_of(values, true));
    const Volume v = read_nrrd(path);
    EXPECT_EQ(v.type(), ScalarType::Int16);
    expect_values(v, values);
    expect_geometry(v, {2, 3, 4}, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1});
  }
  const std::pair<const char*, ScalarType> spellings[] = {
      {"uchar", ScalarType::UInt8},         {"unsigned char", ScalarType::UInt8},
      {"uint8_t", ScalarType::UInt8},       {"signed char", ScalarType::Int8},
      {"ushort", ScalarType::UInt16},       {"unsigned short int", ScalarType::UInt16},
      {"int", ScalarType::Int32},           {"uint", ScalarType::UInt32},
      {"unsigned int", ScalarType::UInt32}, {"float", ScalarType::Float32},
      {"double", ScalarType::Float64}};
  for (const auto& [name, type] : spellings) {
    SCOPED_TRACE(name);
    const std::string path = temp_path("spelling.nrrd");
    write_file(path, std::string("NRRD0005\ntype: ") + name +
                         "\ndimension: 3\nsizes: 1 1 1\nendian: little\nencoding: raw\n\n" +
                         std::string(scalar_size(type), '\0'));
    EXPECT_EQ(read_nrrd(path).type(), type);
  }
}

TEST(NrrdReader, LpsSpaceBecomesRas) {
  const std::vector<std::uint8_t> values = pattern<std::uint8_t>(8);
  const std::string path = temp_path("lps.nrrd");
  write_file(path,
             "NRRD0004\ntype: uint8\ndimension: 3\nspace: left-posterior-superior\n"
             "sizes: 2 2 2\nspace directions: (1,0,0) (0, 2, 0) (0,0,3)\n"
             "space origin: (10,20,30)\nencoding: raw\n\n" +
                 bytes_of(values));
  const Volume v = read_nrrd(path);
  expect_values(v, values);
  expect_geometry(v, {1, 2, 3}, {-10, -20, 30}, {-1, 0, 0}, {0, -1, 0}, {0, 0, 1});
  // Voxel (1, 1, 1) is at LPS (11, 22, 33), i.e. RAS (-11, -22, 33).
  expect_near(v.to_world({1, 1, 1}), {-11, -22, 33});

  write_file(path,
             "NRRD0004\ntype: uint8\ndimension: 3\nspace: LAS\nsizes: 2 2 2\n"
             "space directions: (0,2,0) (1,0,0) (0,0,1)\nspace origin: (1,2,3)\n"
             "encoding: raw\n\n" +
                 bytes_of(values));
  expect_geometry(read_nrrd(path), {2, 1, 1}, {-1, 2, 3}, {0, 1, 0}, {-1, 0, 0}, {0, 0, 1});
}

TEST(NrrdReader, DetachedHeaders) {
  const std::vector<float> values = pattern<float>(60);
  const std::string header = "NRRD0004\ntype: float\ndimension: 3\nsizes: 5 4 3\nendian: little\n";
  // Relative to the header's folder; raw, then gzip, then with skips before the data.
  write_file(temp_path("det.raw"), bytes_of(values));
  write_file(temp_path("det.nhdr"), header + "encoding: raw\ndata file: det.raw\n");
  expect_values(load_volume(temp_path("det.nhdr")), values);

  write_file(temp_path("det.raw.gz"), compress(bytes_of(values), true));
  write_file(temp_path("detgz.nhdr"), header + "encoding: gz\ndatafile: det.raw.gz\n");
  expect_values(load_volume(temp_path("detgz.nhdr")), values);

  write_file(temp_path("skip.raw"), "line one\nline two\nXYZ" + bytes_of(values));
  write_file(temp_path("skip.nhdr"),
             header + "encoding: raw\ndata file: skip.raw\nline skip: 2\nbyte skip: 3\n");
  expect_values(load_volume(temp_path("skip.nhdr")), values);

  write_file(temp_path("end.raw"), "any preamble" + bytes_of(values));
  write_file(temp_path("end.nhdr"), header + "encoding: raw\ndata file: end.raw\nbyte skip: -1\n");
  expect_values(load_volume(temp_path("end.nhdr")), values);

  // gzip with a byte skip counts decompressed bytes.
  write_file(temp_path("skip.gz"), compress("0123456" + bytes_of(values), true));
  write_file(temp_path("skipgz.nhdr"),
             header + "encoding: gzip\ndata file: skip.gz\nbyte skip: 7\n");
  expect_values(load_volume(temp_path("skipgz.nhdr")), values);

  // An absolute data file path.
  write_file(temp_path("abs.nhdr"),
             header + "encoding: raw\ndata file: " + temp_path("det.raw") + "\n");
  expect_values(load_volume(temp_path("abs.nhdr")), values);
}

TEST(NrrdReader, ConcatenatedGzipMembers) {
  const std::vector<std::uint16_t> values = pattern<std::uint16_t>(100);
  const std::string bytes = bytes_of(values);
  write_file(temp_path("multi.nrrd"),
             "NRRD0004\ntype: ushort\ndimension: 3\nsizes: 10 5 2\nendian: little\n"
             "encoding: gzip\n\n" +
                 compress(bytes.substr(0, 77), true) + compress(bytes.substr(77), true));
  expect_values(read_nrrd(temp_path("multi.nrrd")), values);
}

// MetaImage: .mha with LOCAL data and .mhd with a data file, plain and compressed.
TEST(MetaImageReader, LocalAndDetachedPlainAndCompressed) {
  const std::vector<std::int16_t> values = pattern<std::int16_t>(4 * 3 * 2);
  const std::string common =
      "ObjectType = Image\nNDims = 3\nBinaryData = True\nDimSize = 4 3 2\n"
      "ElementType = MET_SHORT\nElementSpacing = 0.5 1.5 2.5\nOffset = 1 2 3\n"
      "TransformMatrix = 1 0 0 0 1 0 0 0 1\nAnatomicalOrientation = RAI\n";
  for (bool compressed : {false, true}) {
    SCOPED_TRACE(compressed ? "compressed" : "plain");
    const std::string payload = compressed ? compress(bytes_of(values), false) : bytes_of(values);
    const std::string flags = std::string("CompressedData = ") + (compressed ? "True" : "False") +
                              "\nBinaryDataByteOrderMSB = False\n";
    write_file(temp_path("local.mha"), common + flags + "ElementDataFile = LOCAL\n" + payload);
    write_file(temp_path("data.bin"), payload);
    write_file(temp_path("detached.mhd"), common + flags + "ElementDataFile = data.bin\n");
    for (const char* name : {"local.mha", "detached.mhd"}) {
      const Volume v = load_volume(temp_path(name));
      EXPECT_EQ(v.type(), ScalarType::Int16);
      expect_values(v, values);
      // LPS identity axes and origin (1, 2, 3) in RAS.
      expect_geometry(v, {0.5, 1.5, 2.5}, {-1, -2, 3}, {-1, 0, 0}, {0, -1, 0}, {0, 0, 1});
    }
  }
}

TEST(MetaImageReader, BigEndianRotatedHeaderSize) {
  const std::vector<float> values = pattern<float>(2 * 2 * 2);
  write_file(temp_path("msb.raw"), std::string(16, 'h') + bytes_of(values, true));
  // ITK writes axis i's direction as the i-th triple: here i -> +y, j -> -x (LPS).
  write_file(temp_path("msb.mhd"),
             "NDims = 3\nDimSize = 2 2 2\nElementType = MET_FLOAT\nElementByteOrderMSB = True\n"
             "ElementSize = 1 2 3\nPosition = 4 5 6\nOrientation = 0 1 0 -1 0 0 0 0 1\n"
             "HeaderSize = 16\nElementDataFile = msb.raw\n");
  const Volume v = read_metaimage(temp_path("msb.mhd"));
  expect_values(v, values);
  expect_geometry(v, {1, 2, 3}, {-4, -5, 6}, {0, -1, 0}, {1, 0, 0}, {0, 0, 1});

  write_file(temp_path("end.mhd"),
             "NDims = 3\nDimSize = 2 2 2\nElementType = MET_FLOAT\nElementByteOrderMSB = True\n"
             "HeaderSize = -1\nElementDataFile = msb.raw\n");
  expect_values(read_metaimage(temp_path("end.mhd")), values);
}

// NIfTI through niftilib: sform first, then qform, then pixdim; scaling; versions 1 and 2.
TEST(NiftiReader, RotatedSformBothVersionsPlainAndGzip) {
  const std::vector<std::int16_t> values = pattern<std::int16_t>(6 * 5 * 4);
  // Rows of the sform: a rotation by 90 degrees about x (j -> +z, k -> -y), spacing 2, 3, 4.
  const double sform[3][4] = {{2, 0, 0, -10}, {0, 0, -4, 20}, {0, 3, 0, -30}};
  for (int version : {1, 2})
    for (const char* ext : {".nii", ".nii.gz"}) {
      const std::string path = temp_path("sform" + std::to_string(version) + ext);
      SCOPED_TRACE(path);
      test::write_nifti(path, {6, 5, 4}, DT_INT16, values.data(), version, [&](nifti_image& n) {
        n.sform_code = NIFTI_XFORM_SCANNER_ANAT;
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 4; ++c) n.sto_xyz.m[r][c] = sform[r][c];
        n.qform_code = NIFTI_XFORM_UNKNOWN;
      });
      const Volume v = load_volume(path);
      EXPECT_EQ(v.type(), ScalarType::Int16);
      EXPECT_EQ(v.dims(), (Dims{6, 5, 4}));
      expect_values(v, values);
      expect_geometry(v, {2, 3, 4}, {-10, 20, -30}, {1, 0, 0}, {0, 0, 1}, {0, -1, 0});
    }
}

TEST(NiftiReader, QformWhenNoSform) {
  const std::vector<float> values = pattern<float>(3 * 3 * 3);
  // Quaternion (0, 0, sin 45deg): 90 degrees about z; qfac -1 flips k.
  for (int version : {1, 2}) {
    const std::string path = temp_path("qform" + std::to_string(version) + ".nii");
    test::write_nifti(path, {3, 3, 3}, DT_FLOAT32, values.data(), version, [](nifti_image& n) {
      n.qform_code = NIFTI_XFORM_SCANNER_ANAT;
      n.sform_code = NIFTI_XFORM_UNKNOWN;
      n.quatern_b = 0;
      n.quatern_c = 0;
      n.quatern_d = std::sqrt(0.5);
      n.qfac = -1;
      n.qoffset_x = 5;
      n.qoffset_y = 6;
      n.qoffset_z = 7;
      n.dx = n.pixdim[1] = 2;
      n.dy = n.pixdim[2] = 3;
      n.dz = n.pixdim[3] = 4;
    });
    const Volume v = read_nifti(path);
    EXPECT_EQ(v.type(), ScalarType::Float32);
    expect_values(v, values);
    // NIfTI-1 stores the quaternion as float.
    expect_geometry(v, {2, 3, 4}, {5, 6, 7}, {0, 1, 0}, {-1, 0, 0}, {0, 0, -1}, 1e-6);
  }
}

TEST(NiftiReader, PixdimOnlyTypesAndSingleVolume4D) {
  const std::vector<std::uint8_t> u8 = pattern<std::uint8_t>(8);
  test::write_nifti(temp_path("pixdim.nii"), {2, 2, 2}, DT_UINT8, u8.data(), 1, [](nifti_image& n) {
    n.qform_code = n.sform_code = 0;
    n.dx = n.pixdim[1] = 1.5;
    n.dy = n.pixdim[2] = 2.5;
    n.dz = n.pixdim[3] = 3.5;
  });
  const Volume v = read_nifti(temp_path("pixdim.nii"));
  EXPECT_EQ(v.type(), ScalarType::UInt8);
  expect_values(v, u8);
  expect_geometry(v, {1.5, 2.5, 3.5}, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1});

  const std::vector<std::uint16_t> u16 = pattern<std::uint16_t>(8);
  test::write_nifti(temp_path("nt1.nii.gz"), {2, 2, 2, 1}, DT_UINT16, u16.data(), 2);
  const Volume w = read_nifti(temp_path("nt1.nii.gz"));
  EXPECT_EQ(w.type(), ScalarType::UInt16);
  expect_values(w, u16);

  const std::pair<int, ScalarType> types[] = {{DT_INT8, ScalarType::Int8},
                                              {DT_INT32, ScalarType::Int32},
                                              {DT_UINT32, ScalarType::UInt32},
                                              {DT_FLOAT64, ScalarType::Float64}};
  const std::vector<double> zeros(8, 0.0);  // 64 bytes: enough for 8 voxels of any type
  for (const auto& [dt, type] : types) {
    test::write_nifti(temp_path("type.nii"), {2, 2, 2}, dt, zeros.data(), 1);
    EXPECT_EQ(read_nifti(temp_path("type.nii")).type(), type) << dt;
  }
}

TEST(NiftiReader, SlopeAndInterceptGiveFloat) {
  const std::vector<std::int16_t> values = pattern<std::int16_t>(8);
  test::write_nifti(temp_path("scaled.nii"), {2, 2, 2}, DT_INT16, values.data(), 1,
                    [](nifti_image& n) {
                      n.scl_slope = 2;
                      n.scl_inter = -1;
                    });
  const Volume v = read_nifti(temp_path("scaled.nii"));
  ASSERT_EQ(v.type(), ScalarType::Float32);
  for (std::size_t i = 0; i < values.size(); ++i)
    EXPECT_FLOAT_EQ(v.as<float>()[i], float(values[i]) * 2 - 1);

  // Slope 1, intercept 0 is no scaling: the stored type stays.
  test::write_nifti(temp_path("unscaled.nii"), {2, 2, 2}, DT_INT16, values.data(), 1,
                    [](nifti_image& n) { n.scl_slope = 1; });
  EXPECT_EQ(read_nifti(temp_path("unscaled.nii")).type(), ScalarType::Int16);
}

TEST(RawReader, OptionsGiveTheLayout) {
  const std::vector<std::uint16_t> values = pattern<std::uint16_t>(5 * 4 * 3);
  write_file(temp_path("vol.raw"), std::string(10, 'x') + bytes_of(values, true));
  RawOptions raw;
  raw.dims = {5, 4, 3};
  raw.type = ScalarType::UInt16;
  raw.big_endian = true;
  raw.header_bytes = 10;
  raw.spacing = {0.25, 0.5, 2};
  const Volume v = read_raw(temp_path("vol.raw"), raw);
  expect_values(v, values);
  expect_geometry(v, {0.25, 0.5, 2}, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1});
  // Raw options win over any extension.
  write_file(temp_path("vol.dat"), bytes_of(values));
  raw.big_endian = false;
  raw.header_bytes = 0;
  LoadOptions options;
  options.raw = raw;
  expect_values(load_volume(temp_path("vol.dat"), options), values);
}

TEST(LoadVolume, MemoryLimitJustFits) {
  const std::vector<std::uint8_t> values = pattern<std::uint8_t>(64);
  write_file(temp_path("fits.nrrd"),
             "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 4 4 4\n"
             "encoding: raw\n\n" +
                 bytes_of(values));
  LoadOptions options;
  options.memory_limit = 64;
  expect_values(load_volume(temp_path("fits.nrrd"), options), values);
}

TEST(PngWriter, ReadsBackWithLibpng) {
  Image<Rgba8> image(5, 3);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 5; ++x)
      image.at(x, y) = {std::uint8_t(x * 50), std::uint8_t(y * 100), 7, std::uint8_t(255 - x)};
  const std::string path = temp_path("image.png");
  write_png(path, image);
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  ASSERT_TRUE(png_image_begin_read_from_file(&png, path.c_str())) << png.message;
  EXPECT_EQ(png.width, 5u);
  EXPECT_EQ(png.height, 3u);
  png.format = PNG_FORMAT_RGBA;
  std::vector<Rgba8> pixels(15);
  ASSERT_TRUE(png_image_finish_read(&png, nullptr, pixels.data(), 0, nullptr)) << png.message;
  // Row 0 at the top in both.
  EXPECT_TRUE(std::equal(pixels.begin(), pixels.end(), image.pixels.begin(), image.pixels.end()));
}

TEST(DepthImage, PfmAndNrrdRoundTripWithInfinity) {
  Image<float> depth(4, 3);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 4; ++x) depth.at(x, y) = float(10 * y + x) + 0.5f;
  depth.at(1, 2) = std::numeric_limits<float>::infinity();
  for (const char* name : {"depth.pfm", "depth.nrrd"}) {
    SCOPED_TRACE(name);
    write_depth(temp_path(name), depth);
    const Image<float> back = read_depth(temp_path(name));
    EXPECT_EQ(back.width, 4);
    EXPECT_EQ(back.height, 3);
    EXPECT_EQ(back.pixels, depth.pixels);
  }
  // PFM stores the bottom row first, little-endian (scale -1).
  const std::string pfm = test::read_file(temp_path("depth.pfm"));
  const std::string header = "Pf\n4 3\n-1\n";
  ASSERT_EQ(pfm.substr(0, header.size()), header);
  float first;
  std::memcpy(&first, pfm.data() + header.size(), sizeof first);
  EXPECT_EQ(first, depth.at(0, 2));
}

TEST(DepthImage, ReadsBigEndianPfm) {
  const std::vector<float> rows = {1, 2, 3, 4};  // bottom row first: (1, 2) is y = 1
  write_file(temp_path("big.pfm"), "Pf\n2 2\n1.0\n" + bytes_of(rows, true));
  const Image<float> d = read_depth(temp_path("big.pfm"));
  EXPECT_EQ(d.at(0, 0), 3);
  EXPECT_EQ(d.at(1, 1), 2);
}

}  // namespace
}  // namespace isocast
