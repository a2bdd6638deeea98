// Internal to the I/O layer (not installed, may change): files, zlib streams, byte order and the
// text of key-value headers, shared by the readers and writers.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace isocast::detail {

// An open file that closes itself. Every failure throws InputError naming `label` (the file as
// the user knows it: a header's name with its data file's, for detached data).
class File {
 public:
  // Throws "file not found" or "cannot open" (with the system's reason).
  static File open_read(const std::string& path, const std::string& label);
  static File open_read(const std::string& path) { return open_read(path, path); }
  // Creates or truncates `path` for writing; throws "cannot create" (e.g. a missing folder).
  static File create(const std::string& path);

  const std::string& label() const { return label_; }
  std::uint64_t size() const;
  void seek(std::uint64_t offset);
  // Reads up to n bytes; fewer only at the end of the file.
  std::size_t read_some(void* dst, std::size_t n);
  void write(const void* src, std::size_t n);
  // Flushes and closes, so a full disk is reported here rather than lost in a destructor.
  void close();

 private:
  File(std::FILE* f, std::string label);
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f_;
  std::string label_;
};

// Throws "file not found" unless `path` names an existing regular file.
void require_file(const std::string& path);

// The first min(file size, max_bytes) bytes: header text to parse.
std::string read_prefix(const std::string& path, std::size_t max_bytes);

// The bytes a reader wants of `total` bytes of data (a file's voxels, an inflated stream):
// `count` runs of `run` bytes, run r starting at byte start(r), in increasing order and not
// overlapping, stored one after another. Runs come in groups of `per_group`, `stride` apart
// within a group and `group_stride` from group to group: the rows of a box of voxels, grouped
// by slice (see box_runs in voxel_data.h).
struct ByteRuns {
  std::uint64_t total = 0;
  std::uint64_t first = 0, run = 0, count = 1;
  std::uint64_t per_group = 1, stride = 0, group_stride = 0;

  static ByteRuns all(std::uint64_t total) { return {total, 0, total}; }  // as one run
  std::uint64_t start(std::uint64_t r) const {
    return first + r % per_group * stride + r / per_group * group_stride;
  }
  std::uint64_t end() const { return start(count - 1) + run; }  // past the last wanted byte
  std::uint64_t bytes() const { return count * run; }
  bool to_the_end() const { return end() == total; }
};

// Inflates the zlib or gzip stream (detected from its first bytes) that starts at `offset` in
// `in` and writes the runs of its output that `wanted` names into dst, discarding the rest,
// chunk by chunk so no copy of the compressed data is held; stops after the last run unless it
// ends the data (to_the_end()), when the stream must end there too. Throws on corrupt or
// truncated streams, and on over-long ones ("header and size disagree").
void inflate_runs(File& in, std::uint64_t offset, const ByteRuns& wanted, void* dst);
// Writes `bytes` from src to `out` as one gzip member.
void write_gzip(File& out, const void* src, std::size_t bytes);

bool host_is_big_endian();
// Reverses the byte order of `count` elements of `width` bytes (1, 2, 4 or 8) in place.
void swap_bytes(void* data, std::size_t count, std::size_t width);

// Text of headers. None of these throws; parsers check the results.
std::string_view trim(std::string_view s);
std::string to_lower(std::string_view s);
std::vector<std::string_view> split_words(std::string_view s);  // on blanks and tabs
// Whole-string numbers: no trailing characters, a leading '+' allowed.
bool parse_int(std::string_view s, std::int64_t& out);
bool parse_double(std::string_view s, double& out);
// Parses every word of s as a double; false if any word is not a number.
bool parse_doubles(std::string_view s, std::vector<double>& out);
// The next line of `text` from `pos` (without "\n" or "\r\n"); advances pos past it. False at
// the end of the text; `complete` tells whether the line ended with a newline.
bool next_line(std::string_view text, std::size_t& pos, std::string_view& line, bool& complete);

// "'text'" for messages, cut short: hostile headers can have very long lines.
std::string excerpt(std::string_view s);
// "12345678 bytes (11.8 MiB)": sizes in messages.
std::string size_text(std::uint64_t bytes);

}  // namespace isocast::detail
