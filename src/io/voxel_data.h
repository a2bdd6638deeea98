// Internal to the I/O layer: where a header says the voxels are, and the one path by which every
// reader checks, allocates and reads them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "io/file_util.h"
#include "isocast/io.h"
#include "isocast/volume.h"

namespace isocast::detail {

enum class Compression { None, Zlib };  // Zlib: a gzip or zlib stream

struct DataLayout {
  std::string file;          // the file holding the voxels
  std::uint64_t offset = 0;  // where they (or their compressed stream) start in it
  bool at_end = false;       // uncompressed voxels end the file; offset is ignored
  Compression compression = Compression::None;
  std::uint64_t skip = 0;  // decompressed bytes to drop before the voxels
  bool big_endian = false;
  bool exact_size = false;  // bytes after the voxels are an error (headerless raw files)
};

// "HEADER" or "HEADER (data file DATA)": how messages name the data of `header_path`.
std::string data_label(const std::string& header_path, const DataLayout& layout);

// Opens the data file; a missing one is named in the error.
File open_data(const std::string& header_path, const DataLayout& layout);

// Checks that `in` can hold `bytes` of voxels as laid out (for compressed data: that its size
// leaves that possible at all) and returns the offset they start at. Call before allocating, so a
// hostile header cannot make a reader allocate memory for data that is not there.
std::uint64_t locate_data(File& in, const DataLayout& layout, std::size_t bytes);

// Reads `bytes` from `offset` (from locate_data) into dst, then fixes the byte order of its
// `width`-byte elements.
void read_data(File& in, const DataLayout& layout, std::uint64_t offset, void* dst,
               std::size_t bytes, std::size_t width);

// Throws, naming the bytes needed and the limit, when `bytes` is over options.memory_limit.
void check_memory_limit(const std::string& path, std::uint64_t bytes, const LoadOptions& options);

// The whole sequence for a volume: size checks, memory limit, allocation, read. The result has
// default geometry; the caller sets it.
Volume load_voxels(const std::string& header_path, Dims dims, ScalarType type,
                   const DataLayout& layout, const LoadOptions& options);

}  // namespace isocast::detail
