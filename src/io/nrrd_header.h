// Internal to the I/O layer: the NRRD header (http://teem.sourceforge.net/nrrd/format.html),
// shared by the volume and depth-image readers and writers.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "io/voxel_data.h"
#include "isocast/math.h"
#include "isocast/volume.h"

namespace isocast::detail {

struct NrrdHeader {
  int dimension = 0;
  std::vector<std::int64_t> sizes;
  ScalarType type = ScalarType::UInt8;
  std::vector<double> spacings;                 // empty when absent; NaN for "nan" entries
  std::vector<std::optional<Vec3>> directions;  // "space directions", RAS; nullopt for "none"
  std::optional<Vec3> origin;                   // "space origin", RAS
  std::vector<std::string> kinds;               // "kinds", lower case; empty when absent
  DataLayout layout;                            // where and how the data is stored
};

// Parses and validates the header of an attached (.nrrd) or detached (.nhdr) file: magic, type,
// encoding, endianness, sizes and the space fields, converted to RAS. Throws InputError naming
// `path` and the field for anything malformed or unsupported.
NrrdHeader read_nrrd_header(const std::string& path);

// The NRRD type name of a scalar type, as write_nrrd spells it ("uint8", "int16", "float").
const char* nrrd_type_name(ScalarType type);

// Writes an attached NRRD: the magic, `fields` (lines ending in '\n', without endian and
// encoding, which this adds), a blank line, then `bytes` of data in host byte order, gzipped
// when `gzip`.
void write_nrrd_file(const std::string& path, const std::string& fields, const void* data,
                     std::size_t bytes, bool gzip);

}  // namespace isocast::detail
