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

// Checks that `in` can hold the voxels as laid out (`wanted.total` bytes of them) and returns
// the offset they start at. For a box of them (box_runs) only the bytes up to the box's last one
// must be there, unless the layout needs them all (at_end, exact_size); for compressed data the
// file's size must merely leave that possible. Call before allocating, so a hostile header
// cannot make a reader allocate memory for data that is not there.
std::uint64_t locate_data(File& in, const DataLayout& layout, const ByteRuns& wanted);

// Reads the runs `wanted` of the voxels at `offset` (from locate_data) into dst, one after
// another (uncompressed data: a seek and a read per run), then fixes the byte order of their
// `width`-byte elements.
void read_data(File& in, const DataLayout& layout, std::uint64_t offset, const ByteRuns& wanted,
               void* dst, std::size_t width);

// Where the voxels of `box` lie in the data of a grid of `full` voxels of `width` bytes: a run
// per row of the box, or per slice where it spans whole rows, or one where it spans whole
// slices.
ByteRuns box_runs(const VoxelBox& box, const Dims& full, std::size_t width);

// The box to read of a volume of `dims` voxels: options.region, checked to lie inside (an
// InputError naming `path` otherwise), or the whole volume.
VoxelBox box_to_read(const LoadOptions& options, const Dims& dims, const std::string& path);

// Throws, naming the bytes needed and the limit, when `bytes` is over options.memory_limit.
void check_memory_limit(const std::string& path, std::uint64_t bytes, const LoadOptions& options);

// Throws, naming the file and its steps, unless 0 <= step < steps.
void check_time_step(const std::string& path, std::int64_t step, std::int64_t steps);

// The bytes of `steps` time steps of `step_bytes` each, or an InputError naming the file when
// they overflow 64 bits (an absurd step count in a hostile header).
std::uint64_t series_bytes(const std::string& path, std::uint64_t step_bytes, std::int64_t steps);

// The whole sequence for a volume of `dims` voxels: size checks, memory limit, allocation,
// read, of the box that box_to_read() gives (the result a brick, Volume::window(), when it is
// not the whole). The result has default geometry; the caller sets the whole volume's. Data of
// `steps` time steps (stored one after another, each of `dims` voxels) reads step
// options.time_step, and checks first that the file can hold every step, so that a truncated
// last step is refused whichever step is read, as a truncated 3-D volume is.
Volume load_voxels(const std::string& header_path, Dims dims, ScalarType type,
                   const DataLayout& layout, const LoadOptions& options, std::int64_t steps = 1);

// A copy of the voxels `box` (in v's index space) of `v`, with its geometry, source and
// metadata: a brick (Volume::window()) of the grid that v is, or that v is a brick of.
Volume crop_volume(const Volume& v, const VoxelBox& box);

}  // namespace isocast::detail
