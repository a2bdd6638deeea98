// Locating, checking and reading the voxel bytes that a header describes.
#include "io/voxel_data.h"

#include <unistd.h>

#include <cstdint>
#include <cstdio>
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

std::uint64_t locate_data(File& in, const DataLayout& layout, std::size_t bytes) {
  const std::uint64_t size = in.size();
  const std::string expected = std::to_string(bytes) + " bytes of voxel data";
  if (layout.compression == Compression::Zlib) {
    const std::uint64_t stream = size > layout.offset ? size - layout.offset : 0;
    if (stream == 0 || (stream < UINT64_MAX / kMaxDeflateRatio &&
                        stream * kMaxDeflateRatio + 64 < layout.skip + bytes))
      throw_file_error(in.label(), "truncated: " + std::to_string(stream) +
                                       " bytes of compressed data cannot hold " + expected);
    return layout.offset;
  }
  if (layout.at_end) {
    if (size < bytes)
      throw_file_error(in.label(), "truncated: expected " + expected + " at the end of the file, " +
                                       "found only " + std::to_string(size) + " bytes in all");
    return size - bytes;
  }
  const std::uint64_t found = size > layout.offset ? size - layout.offset : 0;
  if (found < bytes)
    throw_file_error(in.label(), "truncated: expected " + expected + " after byte " +
                                     std::to_string(layout.offset) + ", found " +
                                     std::to_string(found));
  if (layout.exact_size && found > bytes)
    throw_file_error(in.label(), "header and size disagree: expected " + expected + " after byte " +
                                     std::to_string(layout.offset) + ", found " +
                                     std::to_string(found));
  return layout.offset;
}

void read_data(File& in, const DataLayout& layout, std::uint64_t offset, void* dst,
               std::size_t bytes, std::size_t width) {
  if (layout.compression == Compression::Zlib) {
    inflate_into(in, offset, layout.skip, dst, bytes);
  } else {
    in.seek(offset);
    const std::size_t got = in.read_some(dst, bytes);
    // locate_data checked the size; a file that shrank since is still reported, not read past.
    if (got < bytes)
      throw_file_error(in.label(), "truncated: expected " + std::to_string(bytes) +
                                       " bytes of voxel data, read " + std::to_string(got));
  }
  if (layout.big_endian != host_is_big_endian()) swap_bytes(dst, bytes / width, width);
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

Volume load_voxels(const std::string& header_path, Dims dims, ScalarType type,
                   const DataLayout& layout, const LoadOptions& options) {
  const std::size_t bytes = Volume::checked_byte_size(dims, type, header_path);
  // The limit first: a header claiming terabytes is told the size it needs, not just that the
  // file is short.
  check_memory_limit(header_path, bytes, options);
  File in = open_data(header_path, layout);
  const std::uint64_t offset = locate_data(in, layout, bytes);
  Volume v = Volume::allocate(dims, type, header_path);
  read_data(in, layout, offset, v.data(), bytes, scalar_size(type));
  return v;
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
