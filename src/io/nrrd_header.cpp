// NRRD header parsing (teem's format spec, NRRD0001..NRRD0005): fields, spaces and data layout.
#include "io/nrrd_header.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <string_view>
#include <utility>

#include "io/file_util.h"
#include "isocast/error.h"

namespace isocast::detail {

namespace {

constexpr std::size_t kMaxHeaderBytes = 1 << 20;

// Every spelling of the supported types in the NRRD spec, spaces collapsed to one.
constexpr std::array<std::pair<std::string_view, ScalarType>, 28> kTypeNames{{
    {"signed char", ScalarType::Int8},
    {"int8", ScalarType::Int8},
    {"int8_t", ScalarType::Int8},
    {"uchar", ScalarType::UInt8},
    {"unsigned char", ScalarType::UInt8},
    {"uint8", ScalarType::UInt8},
    {"uint8_t", ScalarType::UInt8},
    {"short", ScalarType::Int16},
    {"short int", ScalarType::Int16},
    {"signed short", ScalarType::Int16},
    {"signed short int", ScalarType::Int16},
    {"int16", ScalarType::Int16},
    {"int16_t", ScalarType::Int16},
    {"ushort", ScalarType::UInt16},
    {"unsigned short", ScalarType::UInt16},
    {"unsigned short int", ScalarType::UInt16},
    {"uint16", ScalarType::UInt16},
    {"uint16_t", ScalarType::UInt16},
    {"int", ScalarType::Int32},
    {"signed int", ScalarType::Int32},
    {"int32", ScalarType::Int32},
    {"int32_t", ScalarType::Int32},
    {"uint", ScalarType::UInt32},
    {"unsigned int", ScalarType::UInt32},
    {"uint32", ScalarType::UInt32},
    {"uint32_t", ScalarType::UInt32},
    {"float", ScalarType::Float32},
    {"double", ScalarType::Float64},
}};

// Per-axis sign that takes a NRRD space to RAS; nullopt for spaces this reader does not take.
std::optional<Vec3> space_to_ras(std::string_view space) {
  const std::string s = to_lower(space);
  if (s == "right-anterior-superior" || s == "ras") return Vec3{1, 1, 1};
  if (s == "left-anterior-superior" || s == "las") return Vec3{-1, 1, 1};
  if (s == "left-posterior-superior" || s == "lps") return Vec3{-1, -1, 1};
  // Non-anatomical spaces carry no patient orientation: taken as RAS-aligned.
  if (s == "scanner-xyz" || s == "3d-right-handed" || s == "3d-left-handed") return Vec3{1, 1, 1};
  return std::nullopt;
}

// "(x,y,z)" with optional blanks; false if malformed or not 3 finite numbers.
bool parse_vector(std::string_view s, Vec3& v) {
  s = trim(s);
  if (s.size() < 2 || s.front() != '(' || s.back() != ')') return false;
  s = s.substr(1, s.size() - 2);
  for (int a = 0; a < 3; ++a) {
    const std::size_t comma = s.find(',');
    if ((a < 2) != (comma != std::string_view::npos)) return false;
    if (!parse_double(s.substr(0, comma), v[a]) || !std::isfinite(v[a])) return false;
    s = a < 2 ? s.substr(comma + 1) : std::string_view{};
  }
  return true;
}

// Splits "(a,b,c) none (d, e, f)" into its vectors and "none"s.
bool split_vectors(std::string_view s, std::vector<std::string_view>& parts) {
  parts.clear();
  std::size_t i = 0;
  while (true) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
    if (i == s.size()) return true;
    std::size_t end;
    if (s[i] == '(') {
      end = s.find(')', i);
      if (end == std::string_view::npos) return false;
      ++end;
    } else {
      end = std::min(s.find_first_of(" \t", i), s.size());
    }
    parts.push_back(s.substr(i, end - i));
    i = end;
  }
}

// Offset just past the n-th newline from `start` ("line skip").
std::uint64_t skip_lines(File& in, std::uint64_t start, std::int64_t n) {
  in.seek(start);
  std::vector<char> buffer(1 << 16);
  std::uint64_t pos = start;
  while (n > 0) {
    const std::size_t got = in.read_some(buffer.data(), buffer.size());
    if (got == 0) throw_file_error(in.label(), "truncated: the data ends inside its 'line skip'");
    for (std::size_t i = 0; i < got && n > 0; ++i) {
      if (buffer[i] == '\n') --n;
      if (n == 0) return pos + i + 1;
    }
    pos += got;
  }
  return pos;
}

}  // namespace

const char* nrrd_type_name(ScalarType type) {
  switch (type) {
    case ScalarType::Float32:
      return "float";
    case ScalarType::Float64:
      return "double";
    default:
      return scalar_name(type);  // uint8, int16, ... are NRRD spellings too
  }
}

NrrdHeader read_nrrd_header(const std::string& path) {
  const std::string text = read_prefix(path, kMaxHeaderBytes);
  if (text.rfind("NRRD000", 0) != 0)
    throw_file_error(path, "not a NRRD file (it does not start with \"NRRD000x\")");
  auto bad = [&](std::string_view field, std::string_view value) {
    throw_file_error(path, "invalid '" + std::string(field) + "' field " + excerpt(value));
  };

  NrrdHeader h;
  std::optional<Vec3> flip{Vec3{1, 1, 1}};
  std::string encoding, endian, data_file;
  bool have_type = false;
  std::int64_t line_skip = 0, byte_skip = 0;
  std::size_t pos = 0, header_end = 0;
  std::string_view line;
  bool complete = false;
  next_line(text, pos, line, complete);  // the magic
  while (next_line(text, pos, line, complete)) {
    if (line.empty() && complete) {
      header_end = pos;
      break;
    }
    if (line.empty() || line[0] == '#') continue;
    const std::size_t colon = line.find(':');
    if (colon == std::string_view::npos)
      throw_file_error(path, "malformed header line " + excerpt(line));
    if (colon + 1 < line.size() && line[colon + 1] == '=') continue;  // "key:=value" pair
    std::string key = to_lower(line.substr(0, colon));
    key.erase(std::remove(key.begin(), key.end(), ' '), key.end());
    const std::string_view field = trim(line.substr(0, colon));
    const std::string_view value = trim(line.substr(colon + 1));
    std::int64_t n;
    if (key == "dimension") {
      if (!parse_int(value, n) || n < 1 || n > 16) bad(field, value);
      h.dimension = int(n);
    } else if (key == "type") {
      std::string name;
      for (std::string_view w : split_words(value)) {
        if (!name.empty()) name += ' ';
        name += to_lower(w);
      }
      const auto it = std::find_if(kTypeNames.begin(), kTypeNames.end(),
                                   [&](const auto& t) { return t.first == name; });
      if (it == kTypeNames.end())
        throw_file_error(path, "unknown or unsupported scalar type " + excerpt(value));
      h.type = it->second;
      have_type = true;
    } else if (key == "sizes") {
      h.sizes.clear();
      for (std::string_view w : split_words(value)) {
        if (!parse_int(w, n)) bad(field, value);
        h.sizes.push_back(n);
      }
    } else if (key == "spacings") {
      if (!parse_doubles(value, h.spacings)) bad(field, value);
    } else if (key == "space") {
      flip = space_to_ras(value);
      if (!flip) throw_file_error(path, "unsupported space " + excerpt(value));
    } else if (key == "spacedimension") {
      if (!parse_int(value, n) || n != 3)
        throw_file_error(path, "unsupported space dimension " + excerpt(value) + " (only 3)");
    } else if (key == "spacedirections") {
      std::vector<std::string_view> parts;
      if (!split_vectors(value, parts)) bad(field, value);
      h.directions.clear();
      for (std::string_view p : parts) {
        Vec3 v;
        if (p == "none")
          h.directions.emplace_back(std::nullopt);
        else if (parse_vector(p, v))
          h.directions.emplace_back(v);
        else
          bad(field, value);
      }
    } else if (key == "spaceorigin") {
      Vec3 v;
      if (!parse_vector(value, v)) bad(field, value);
      h.origin = v;
    } else if (key == "endian") {
      endian = to_lower(value);
      if (endian != "little" && endian != "big") bad(field, value);
    } else if (key == "encoding") {
      encoding = to_lower(value);
      if (encoding == "gz") encoding = "gzip";
      if (encoding != "raw" && encoding != "gzip")
        throw_file_error(path, "unsupported encoding " + excerpt(value) + " (raw or gzip only)");
    } else if (key == "datafile") {
      if (value.rfind("LIST", 0) == 0 || value.find('%') != std::string_view::npos ||
          split_words(value).size() != 1)
        throw_file_error(path, "data split over several files is not supported");
      data_file = std::string(value);
    } else if (key == "lineskip") {
      if (!parse_int(value, n) || n < 0) bad(field, value);
      line_skip = n;
    } else if (key == "byteskip") {
      if (!parse_int(value, n) || n < -1) bad(field, value);
      byte_skip = n;
    } else if (key == "kinds") {
      h.kinds.clear();
      for (std::string_view w : split_words(value)) h.kinds.push_back(to_lower(w));
    }
    // Other fields (centerings, labels, units, content, ...) do not affect loading.
  }

  if (h.dimension == 0) throw_file_error(path, "missing required field 'dimension'");
  if (!have_type) throw_file_error(path, "missing required field 'type'");
  if (encoding.empty()) throw_file_error(path, "missing required field 'encoding'");
  if (h.sizes.size() != std::size_t(h.dimension))
    throw_file_error(path, "'sizes' has " + std::to_string(h.sizes.size()) +
                               " values for dimension " + std::to_string(h.dimension));
  if (!h.spacings.empty() && h.spacings.size() != std::size_t(h.dimension))
    throw_file_error(path, "'spacings' has " + std::to_string(h.spacings.size()) +
                               " values for dimension " + std::to_string(h.dimension));
  if (!h.kinds.empty() && h.kinds.size() != std::size_t(h.dimension))
    throw_file_error(path, "'kinds' has " + std::to_string(h.kinds.size()) +
                               " values for dimension " + std::to_string(h.dimension));
  if (!h.directions.empty() && h.directions.size() != std::size_t(h.dimension))
    throw_file_error(path, "'space directions' has " + std::to_string(h.directions.size()) +
                               " entries for dimension " + std::to_string(h.dimension));
  if (endian.empty() && scalar_size(h.type) > 1)
    throw_file_error(path, "missing field 'endian', required for a multi-byte type");
  for (auto& d : h.directions)
    if (d) d = hadamard(*d, *flip);
  if (h.origin) h.origin = hadamard(*h.origin, *flip);

  DataLayout& layout = h.layout;
  layout.big_endian = endian == "big";
  layout.compression = encoding == "gzip" ? Compression::Zlib : Compression::None;
  if (data_file.empty()) {
    if (header_end == 0)
      throw_file_error(path, text.size() == kMaxHeaderBytes
                                 ? "header longer than 1 MiB, or no blank line ends it"
                                 : "no blank line ends the header, so there is no attached data");
    layout.file = path;
    layout.offset = header_end;
  } else {
    std::filesystem::path file(data_file);
    if (file.is_relative()) file = std::filesystem::path(path).parent_path() / file;
    layout.file = file.string();
  }
  if (line_skip > 0) {
    File in = open_data(path, layout);
    layout.offset = skip_lines(in, layout.offset, line_skip);
  }
  if (byte_skip == -1) {
    if (layout.compression != Compression::None)
      throw_file_error(path, "'byte skip: -1' is only valid with raw encoding");
    layout.at_end = true;
  } else if (layout.compression == Compression::None) {
    layout.offset += std::uint64_t(byte_skip);
  } else {
    layout.skip = std::uint64_t(byte_skip);  // for compressed data it counts decompressed bytes
  }
  return h;
}

}  // namespace isocast::detail
