// MetaImage reader (ITK's .mha with LOCAL data, .mhd with a detached data file). MetaImage world
// coordinates are LPS, as ITK's; x and y are negated to give RAS.
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <string_view>
#include <utility>

#include "io/file_util.h"
#include "io/volume_headers.h"
#include "io/voxel_data.h"
#include "isocast/error.h"
#include "isocast/io.h"

namespace isocast {

namespace {

using detail::excerpt;
using detail::parse_doubles;
using detail::parse_int;
using detail::to_lower;

constexpr std::size_t kMaxHeaderBytes = 1 << 20;

constexpr std::array<std::pair<std::string_view, ScalarType>, 8> kElementTypes{{
    {"MET_UCHAR", ScalarType::UInt8},
    {"MET_CHAR", ScalarType::Int8},
    {"MET_USHORT", ScalarType::UInt16},
    {"MET_SHORT", ScalarType::Int16},
    {"MET_UINT", ScalarType::UInt32},
    {"MET_INT", ScalarType::Int32},
    {"MET_FLOAT", ScalarType::Float32},
    {"MET_DOUBLE", ScalarType::Float64},
}};

bool parse_bool(std::string_view s, bool& out) {
  const std::string v = to_lower(s);
  if (v != "true" && v != "false" && v != "1" && v != "0") return false;
  out = v == "true" || v == "1";
  return true;
}

// The header: one step's grid, type and geometry, and where the voxels are.
struct MetaImageFile {
  VolumeHeader header;
  detail::DataLayout layout;
};

MetaImageFile parse_metaimage(const std::string& path) {
  const std::string text = detail::read_prefix(path, kMaxHeaderBytes);
  auto bad = [&](std::string_view key, std::string_view value) {
    throw_file_error(path, "invalid '" + std::string(key) + "' value " + excerpt(value));
  };
  std::int64_t ndims = -1, header_size = 0;
  std::vector<std::int64_t> dims;
  std::optional<ScalarType> type;
  std::vector<double> spacing, element_size, origin, matrix;
  bool compressed = false, msb = false;
  std::string data_file;
  std::size_t pos = 0, data_start = 0;
  std::string_view line;
  bool complete = false;
  while (data_start == 0 && detail::next_line(text, pos, line, complete)) {
    if (detail::trim(line).empty()) continue;
    const std::size_t eq = line.find('=');
    if (eq == std::string_view::npos)
      throw_file_error(path, "malformed header line " + excerpt(line) + " (not 'Key = Value')");
    const std::string_view key = detail::trim(line.substr(0, eq));
    const std::string_view value = detail::trim(line.substr(eq + 1));
    const std::string k = to_lower(key);
    std::vector<double> numbers;
    bool flag = false;
    std::int64_t n = 0;
    if (k == "objecttype") {
      if (to_lower(value) != "image")
        throw_file_error(path, "ObjectType " + excerpt(value) + " is not an image");
    } else if (k == "ndims") {
      if (!parse_int(value, ndims)) bad(key, value);
    } else if (k == "dimsize") {
      dims.clear();
      for (std::string_view w : detail::split_words(value)) {
        if (!parse_int(w, n)) bad(key, value);
        dims.push_back(n);
      }
    } else if (k == "elementtype") {
      const auto it = std::find_if(kElementTypes.begin(), kElementTypes.end(),
                                   [&](const auto& t) { return t.first == value; });
      if (it == kElementTypes.end())
        throw_file_error(path, "unknown or unsupported scalar type " + excerpt(value));
      type = it->second;
    } else if (k == "elementnumberofchannels") {
      if (!parse_int(value, n)) bad(key, value);
      if (n != 1)
        throw_file_error(path, "has " + std::to_string(n) +
                                   " channels; only single-channel volumes can be loaded");
    } else if (k == "binarydata") {
      if (!parse_bool(value, flag)) bad(key, value);
      if (!flag) throw_file_error(path, "ASCII (BinaryData = False) data is not supported");
    } else if (k == "compresseddata") {
      if (!parse_bool(value, compressed)) bad(key, value);
    } else if (k == "binarydatabyteordermsb" || k == "elementbyteordermsb") {
      if (!parse_bool(value, msb)) bad(key, value);
    } else if (k == "elementspacing") {
      if (!parse_doubles(value, spacing)) bad(key, value);
    } else if (k == "elementsize") {
      if (!parse_doubles(value, element_size)) bad(key, value);
    } else if (k == "offset" || k == "position" || k == "origin") {
      if (!parse_doubles(value, origin)) bad(key, value);
    } else if (k == "transformmatrix" || k == "orientation" || k == "rotation") {
      if (!parse_doubles(value, matrix)) bad(key, value);
    } else if (k == "headersize") {
      if (!parse_int(value, header_size) || header_size < -1) bad(key, value);
    } else if (k == "elementdatafile") {
      // It ends the header: LOCAL data starts on the next line.
      if (!complete) throw_file_error(path, "the header ends inside its 'ElementDataFile' line");
      data_file = std::string(value);
      data_start = pos;
    }
    // Other fields (AnatomicalOrientation, CenterOfRotation, CompressedDataSize, ...) do not
    // affect loading.
  }

  if (data_start == 0)
    throw_file_error(path, text.size() == kMaxHeaderBytes
                               ? "header longer than 1 MiB, or it has no 'ElementDataFile'"
                               : "missing required field 'ElementDataFile'");
  if (ndims < 0) throw_file_error(path, "missing required field 'NDims'");
  if (ndims != 3)
    throw_file_error(
        path, "is not 3-D (NDims = " + std::to_string(ndims) + "); only 3-D volumes can be loaded");
  if (dims.size() != 3)
    throw_file_error(path, "'DimSize' has " + std::to_string(dims.size()) + " values for NDims 3");
  if (!type) throw_file_error(path, "missing required field 'ElementType'");
  if (spacing.empty()) spacing = element_size;
  if (!spacing.empty() && spacing.size() != 3)
    throw_file_error(path,
                     "'ElementSpacing' needs 3 values, has " + std::to_string(spacing.size()));
  if (!origin.empty() && (origin.size() != 3 || !std::isfinite(origin[0] + origin[1] + origin[2])))
    throw_file_error(path, "'Offset' must be 3 finite numbers");
  if (!matrix.empty() && matrix.size() != 9)
    throw_file_error(path,
                     "'TransformMatrix' needs 9 values, has " + std::to_string(matrix.size()));

  detail::DataLayout layout;
  layout.big_endian = msb;
  layout.compression = compressed ? detail::Compression::Zlib : detail::Compression::None;
  if (to_lower(data_file) == "local") {
    layout.file = path;
    layout.offset = data_start;  // HeaderSize applies to detached data files only
  } else {
    if (data_file.empty() || data_file.rfind("LIST", 0) == 0 ||
        data_file.find('%') != std::string::npos)
      throw_file_error(path, "'ElementDataFile' " + excerpt(data_file) +
                                 " is empty or names several files, which is not supported");
    std::filesystem::path file(data_file);
    if (file.is_relative()) file = std::filesystem::path(path).parent_path() / file;
    layout.file = file.string();
    if (header_size == -1) {
      if (compressed) throw_file_error(path, "'HeaderSize = -1' needs uncompressed data");
      layout.at_end = true;
    } else {
      layout.offset = std::uint64_t(header_size);
    }
  }

  Geometry g;
  if (!spacing.empty()) g.spacing = {spacing[0], spacing[1], spacing[2]};
  if (!origin.empty()) g.origin = {-origin[0], -origin[1], origin[2]};
  if (!matrix.empty()) {
    // ITK writes axis i's direction as the i-th triple, i.e. the matrix's columns in a row.
    Vec3 columns[3];
    for (int a = 0; a < 3; ++a) {
      const Vec3 c{-matrix[3 * a], -matrix[3 * a + 1], matrix[3 * a + 2]};
      if (!(length(c) > 0) || !std::isfinite(length(c)))
        throw_file_error(path,
                         "'TransformMatrix' gives axis " + std::to_string(a) + " no direction");
      columns[a] = normalize(c);
    }
    g.direction = Mat3::from_columns(columns[0], columns[1], columns[2]);
  } else {
    g.direction(0, 0) = g.direction(1, 1) = -1;  // identity in LPS
  }
  return {{{dims[0], dims[1], dims[2]}, *type, g}, layout};
}

}  // namespace

VolumeHeader detail::read_metaimage_header(const std::string& path) {
  return parse_metaimage(path).header;
}

Volume read_metaimage(const std::string& path, const LoadOptions& options) {
  const MetaImageFile f = parse_metaimage(path);
  Volume v = detail::load_voxels(path, f.header.dims, f.header.type, f.layout, options);
  v.set_geometry(f.header.geometry);
  return v;
}

}  // namespace isocast
