// Locating, checking and reading the voxel bytes that a header describes.
#include "io/voxel_data.h"

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "isocast/error.h"

namespace isocast::detail {

namespace {

// Deflate cannot compress better than about 1032:1, so a compressed stream of n bytes that is
// meant to hold far more than 1032 n bytes is certainly truncated.
constexpr std::uint64_t kMaxDeflateRatio = 1032;

}  // namespace

std::string data_label(const std::string& header_path, const DataLayout& layout) {
  return layout.file == header_path ? header_path
                                    : header_path + " (data file " + layout.file + ")";
}

File open_data(const std::string& header_path, const DataLayout& layout) {
  std::error_code ec;
  if (layout.file != header_path && !std::filesystem::exists(layout.file, ec))
    throw_file_error(header_path, "detached data file " + layout.file + " not found");
  return File::open_read(layout.file, data_label(header_path, layout));
}

std::uint64_t locate_data(File& in, const DataLayout& layout, const ByteRuns& wanted) {
  const std::uint64_t size = in.size();
  const std::string expected = std::to_string(wanted.total) + " bytes of voxel data";
  // What a read needs, for messages: all the voxels, or those up to a box's last one.
  const std::string needs = wanted.bytes() == wanted.total
                                ? expected
                                : "bytes " + std::to_string(wanted.first) + " to " +
                                      std::to_string(wanted.end() - 1) + " (the box read) of the " +
                                      expected;
  if (layout.compression == Compression::Zlib) {
    const std::uint64_t stream = size > layout.offset ? size - layout.offset : 0;
    if (stream == 0 || (stream < UINT64_MAX / kMaxDeflateRatio &&
                        stream * kMaxDeflateRatio + 64 < layout.skip + wanted.end()))
      throw_file_error(in.label(), "truncated: " + std::to_string(stream) +
                                       " bytes of compressed data cannot hold " + needs);
    return layout.offset;
  }
  if (layout.at_end) {
    if (size < wanted.total)
      throw_file_error(in.label(), "truncated: expected " + expected + " at the end of the file, " +
                                       "found only " + std::to_string(size) + " bytes in all");
    return size - wanted.total;
  }
  const std::uint64_t found = size > layout.offset ? size - layout.offset : 0;
  const std::string after = " after byte " + std::to_string(layout.offset);
  // Headerless raw data is checked whole: the file size is the only check on its dimensions.
  if (layout.exact_size ? found < wanted.total : found < wanted.end())
    throw_file_error(in.label(), "truncated: expected " + (layout.exact_size ? expected : needs) +
                                     after + ", found " + std::to_string(found));
  if (layout.exact_size && found > wanted.total)
    throw_file_error(in.label(), "header and size disagree: expected " + expected + after +
                                     ", found " + std::to_string(found));
  return layout.offset;
}

void read_data(File& in, const DataLayout& layout, std::uint64_t offset, const ByteRuns& wanted,
               void* dst, std::size_t width) {
  if (layout.compression == Compression::Zlib) {
    ByteRuns in_stream = wanted;  // the stream holds `skip` bytes before the voxels
    in_stream.first += layout.skip;
    in_stream.total += layout.skip;
    inflate_runs(in, offset, in_stream, dst);
  } else {
    auto* out = static_cast<unsigned char*>(dst);
    for (std::uint64_t r = 0; r < wanted.count; ++r, out += wanted.run) {
      const std::uint64_t at = offset + wanted.start(r);
      in.seek(at);
      const std::size_t got = in.read_some(out, std::size_t(wanted.run));
      // locate_data checked the size; a file that shrank since is still reported, not read past.
      if (got < wanted.run)
        throw_file_error(in.label(), "truncated: expected " + std::to_string(wanted.run) +
                                         " bytes of voxel data at byte " + std::to_string(at) +
                                         ", read " + std::to_string(got));
    }
  }
  if (layout.big_endian != host_is_big_endian()) swap_bytes(dst, wanted.bytes() / width, width);
}

ByteRuns box_runs(const VoxelBox& box, const Dims& full, std::size_t width) {
  const auto n = [](std::int64_t v) { return std::uint64_t(v); };
  const std::uint64_t row = n(full[0]) * width, slice = n(full[1]) * row;
  ByteRuns r;
  r.total = n(full[2]) * slice;
  r.first = n(box.origin[2]) * slice + n(box.origin[1]) * row + n(box.origin[0]) * width;
  if (box.size[0] < full[0]) {  // rows of the box, a slice's rows to a group
    r.run = n(box.size[0]) * width;
    r.count = n(box.size[1]) * n(box.size[2]);
    r.per_group = n(box.size[1]);
    r.stride = row;
    r.group_stride = slice;
  } else if (box.size[1] < full[1]) {  // whole rows: the box's part of each slice
    r.run = n(box.size[1]) * row;
    r.count = n(box.size[2]);
    r.group_stride = slice;
  } else {  // whole slices: one run
    r.run = n(box.size[2]) * slice;
  }
  return r;
}

VoxelBox box_to_read(const LoadOptions& options, const Dims& dims, const std::string& path) {
  if (!options.region) return {{0, 0, 0}, dims};
  check_voxel_box(*options.region, dims, path);
  return *options.region;
}

void check_memory_limit(const std::string& path, std::uint64_t bytes, const LoadOptions& options) {
  const std::size_t limit =
      options.memory_limit != 0 ? options.memory_limit : default_memory_limit();
  if (bytes > limit)
    throw_file_error(path,
                     "the voxels need " + size_text(bytes) + ", over the memory limit of " +
                         size_text(limit) +
                         (options.memory_limit != 0 ? std::string() : " (this machine's memory)"));
}

void check_time_step(const std::string& path, std::int64_t step, std::int64_t steps) {
  if (step >= 0 && step < steps) return;
  throw_file_error(path, "has no time step " + std::to_string(step) + ": it holds " +
                             (steps == 1 ? std::string("one (a 3-D volume), step 0")
                                         : std::to_string(steps) + " steps, 0.." +
                                               std::to_string(steps - 1)));
}

std::uint64_t series_bytes(const std::string& path, std::uint64_t step_bytes, std::int64_t steps) {
  if (steps < 1 || (step_bytes > 0 && std::uint64_t(steps) > UINT64_MAX / step_bytes))
    throw_file_error(path, "absurd number of time steps (" + std::to_string(steps) + " of " +
                               size_text(step_bytes) + " each)");
  return std::uint64_t(steps) * step_bytes;
}

Volume load_voxels(const std::string& header_path, Dims dims, ScalarType type,
                   const DataLayout& layout, const LoadOptions& options, std::int64_t steps) {
  const std::uint64_t step_bytes = Volume::checked_byte_size(dims, type, header_path);
  const std::uint64_t all_bytes = series_bytes(header_path, step_bytes, steps);
  check_time_step(header_path, options.time_step, steps);
  const VoxelBox box = box_to_read(options, dims, header_path);
  // The limit first: a header claiming terabytes is told the size it needs, not just that the
  // file is short.
  check_memory_limit(header_path, Volume::checked_byte_size(box.size, type, header_path), options);
  File in = open_data(header_path, layout);
  ByteRuns wanted = box_runs(box, dims, scalar_size(type));
  wanted.first += std::uint64_t(options.time_step) * step_bytes;
  wanted.total = all_bytes;
  if (steps > 1) locate_data(in, layout, ByteRuns::all(all_bytes));
  const std::uint64_t offset = locate_data(in, layout, wanted);
  Volume v = Volume::allocate(box.size, type, header_path);
  read_data(in, layout, offset, wanted, v.data(), scalar_size(type));
  v.set_window(box, dims);
  return v;
}

Volume crop_volume(const Volume& v, const VoxelBox& box) {
  check_voxel_box(box, v.dims(), v.source);
  Volume out = Volume::allocate(box.size, v.type(), v.source);
  const ByteRuns rows = box_runs(box, v.dims(), scalar_size(v.type()));
  const auto* in = static_cast<const unsigned char*>(v.data());
  auto* dst = static_cast<unsigned char*>(out.data());
  for (std::uint64_t r = 0; r < rows.count; ++r)
    std::memcpy(dst + r * rows.run, in + rows.start(r), std::size_t(rows.run));
  out.set_geometry(v.geometry());
  out.metadata = v.metadata;
  const Dims& at = v.window().origin;
  out.set_window({{at[0] + box.origin[0], at[1] + box.origin[1], at[2] + box.origin[2]}, box.size},
                 v.full_dims());
  return out;
}

}  // namespace isocast::detail

namespace isocast {

std::size_t default_memory_limit() {
  static const std::size_t limit = [] {
    // MemTotal (kB) is what the kernel can hand out; cgroup limits are not consulted.
    std::FILE* f = std::fopen("/proc/meminfo", "r");
    if (f) {
      char line[256];
      unsigned long long kb = 0;
      while (std::fgets(line, sizeof line, f))
        if (std::sscanf(line, "MemTotal: %llu kB", &kb) == 1) break;
      std::fclose(f);
      if (kb > 0 && kb < SIZE_MAX / 1024) return std::size_t(kb) * 1024;
    }
    const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
    if (pages > 0 && page > 0 && std::size_t(pages) < SIZE_MAX / std::size_t(page))
      return std::size_t(pages) * std::size_t(page);
    return SIZE_MAX;
  }();
  return limit;
}

}  // namespace isocast
