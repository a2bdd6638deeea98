// Shared I/O helpers: files, zlib streams, byte order and header text.
#include "io/file_util.h"

#ifdef __EMSCRIPTEN__
#include "bindings/web/zlib_fflate.h"  // the web build's zlib API, over fflate
#else
#include <zlib.h>
#endif

#include <algorithm>
#include <bit>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "isocast/error.h"

namespace isocast::detail {

namespace {

constexpr std::size_t kChunk = 1 << 18;  // zlib and copy buffers: small next to any volume
// zlib counts in 32-bit uInt; feed it at most this much at a time.
constexpr std::size_t kMaxZlibSpan = std::size_t(1) << 30;

std::string errno_text() {
  return std::strerror(errno);
}

template <class T>
bool parse_number(std::string_view s, T& out) {
  s = trim(s);
  if (s.size() > 1 && s[0] == '+' && s[1] != '-') s.remove_prefix(1);
  if (s.empty()) return false;
  if constexpr (std::is_floating_point_v<T>) {
    // strtod: the web build's libc++ (13) has no floating-point from_chars.
    if (s[0] == '+' || std::isspace(static_cast<unsigned char>(s[0]))) return false;
    const std::string text(s);
    char* end = nullptr;
    errno = 0;
    out = T(std::strtod(text.c_str(), &end));
    return errno != ERANGE && end == text.c_str() + text.size();
  } else {
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
    return ec == std::errc() && end == s.data() + s.size();
  }
}

}  // namespace

File::File(std::FILE* f, std::string label) : f_(f, std::fclose), label_(std::move(label)) {}

File File::open_read(const std::string& path, const std::string& label) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw_file_error(label, "file not found");
  if (std::filesystem::is_directory(path, ec)) throw_file_error(label, "is a folder, not a file");
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw_file_error(label, "cannot open: " + errno_text());
  return File(f, label);
}

File File::create(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw_file_error(path, "cannot create: " + errno_text());
  return File(f, path);
}

std::uint64_t File::size() const {
  const long long here = ftello(f_.get());
  if (fseeko(f_.get(), 0, SEEK_END) != 0) throw_file_error(label_, "cannot seek: " + errno_text());
  const long long end = ftello(f_.get());
  fseeko(f_.get(), here, SEEK_SET);
  if (end < 0) throw_file_error(label_, "cannot tell its size: " + errno_text());
  return std::uint64_t(end);
}

void File::seek(std::uint64_t offset) {
  if (fseeko(f_.get(), off_t(offset), SEEK_SET) != 0)
    throw_file_error(label_, "cannot seek to byte " + std::to_string(offset) + ": " + errno_text());
}

std::size_t File::read_some(void* dst, std::size_t n) {
  const std::size_t got = std::fread(dst, 1, n, f_.get());
  if (got < n && std::ferror(f_.get())) throw_file_error(label_, "read failed: " + errno_text());
  return got;
}

void File::write(const void* src, std::size_t n) {
  if (std::fwrite(src, 1, n, f_.get()) != n)
    throw_file_error(label_, "write failed: " + errno_text());
}

void File::close() {
  std::FILE* f = f_.release();
  const bool flushed = std::fflush(f) == 0;
  if (std::fclose(f) != 0 || !flushed) throw_file_error(label_, "write failed: " + errno_text());
}

void require_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw_file_error(path, "file not found");
  if (std::filesystem::is_directory(path, ec)) throw_file_error(path, "is a folder, not a file");
}

std::string read_prefix(const std::string& path, std::size_t max_bytes) {
  File f = File::open_read(path);
  std::string text(std::size_t(std::min<std::uint64_t>(f.size(), max_bytes)), '\0');
  text.resize(f.read_some(text.data(), text.size()));
  return text;
}

void inflate_runs(File& in, std::uint64_t offset, const ByteRuns& wanted, void* dst) {
  z_stream z{};
  // 15 + 32: a 32 KiB window, gzip or zlib header detected automatically.
  if (inflateInit2(&z, 15 + 32) != Z_OK) throw_file_error(in.label(), "zlib initialisation failed");
  std::unique_ptr<z_stream, int (*)(z_stream*)> guard(&z, inflateEnd);
  in.seek(offset);
  std::vector<unsigned char> input(kChunk), scratch(kChunk);
  auto* out = static_cast<unsigned char*>(dst);
  std::uint64_t inflated = 0, written = 0, run = 0;  // run: the one being filled, or next
  bool input_done = false, stream_end = false;
  auto corrupt = [&](int rc) {
    throw_file_error(in.label(),
                     std::string("corrupt gzip/zlib data: ") + (z.msg ? z.msg : zError(rc)));
  };
  // Output goes into dst within a run and to the scratch buffer before one; after the last run
  // ends the data, one more probe into scratch tells whether the stream holds more than that.
  while (true) {
    const bool probing = run == wanted.count;
    if (probing && (stream_end || !wanted.to_the_end())) return;
    if (z.avail_in == 0 && !input_done) {
      z.avail_in = uInt(in.read_some(input.data(), input.size()));
      z.next_in = input.data();
      input_done = z.avail_in == 0;
    }
    if (stream_end) {
      // A new gzip member may follow (concatenated .gz files); anything else ends the data.
      if (input_done || z.next_in[0] != 0x1f) break;
      if (inflateReset(&z) != Z_OK) corrupt(Z_STREAM_ERROR);
      stream_end = false;
    }
    const std::uint64_t start = probing ? inflated : wanted.start(run);
    const bool keeping = !probing && inflated >= start;
    const std::size_t span =
        keeping ? std::size_t(std::min<std::uint64_t>(start + wanted.run - inflated, kMaxZlibSpan))
        : probing ? scratch.size()
                  : std::size_t(std::min<std::uint64_t>(start - inflated, scratch.size()));
    z.next_out = keeping ? out + written : scratch.data();
    z.avail_out = uInt(span);
    const int rc = inflate(&z, Z_NO_FLUSH);
    const std::size_t produced = span - z.avail_out;
    if (rc == Z_DATA_ERROR || rc == Z_NEED_DICT || rc == Z_MEM_ERROR || rc == Z_STREAM_ERROR)
      corrupt(rc);
    if (probing && produced > 0)
      throw_file_error(in.label(),
                       "header and size disagree: the compressed data holds more than " +
                           std::to_string(wanted.bytes()) + " bytes of voxel data");
    inflated += produced;
    if (keeping) {
      written += produced;
      if (inflated == start + wanted.run) ++run;
    }
    if (rc == Z_STREAM_END) stream_end = true;
    if (rc == Z_BUF_ERROR && input_done) break;  // no progress and no input left
  }
  if (run < wanted.count)
    throw_file_error(in.label(), "truncated: the compressed data ends after " +
                                     std::to_string(written) + " of the " +
                                     std::to_string(wanted.bytes()) +
                                     " bytes of voxel data to read (" + std::to_string(inflated) +
                                     " bytes inflated)");
  if (!stream_end)
    throw_file_error(in.label(), "truncated: the compressed stream ends before its trailer");
}

void write_gzip(File& out, const void* src, std::size_t bytes) {
  z_stream z{};
  // 15 + 16: a gzip (not bare zlib) stream, which NRRD's "encoding: gzip" names.
  if (deflateInit2(&z, Z_DEFAULT_COMPRESSION, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK)
    throw_file_error(out.label(), "zlib initialisation failed");
  std::unique_ptr<z_stream, int (*)(z_stream*)> guard(&z, deflateEnd);
  std::vector<unsigned char> buffer(kChunk);
  const auto* in = static_cast<const unsigned char*>(src);
  std::size_t consumed = 0;
  int rc = Z_OK;
  while (rc != Z_STREAM_END) {
    if (z.avail_in == 0 && consumed < bytes) {
      const std::size_t span = std::min(bytes - consumed, kMaxZlibSpan);
      z.next_in = const_cast<unsigned char*>(in + consumed);
      z.avail_in = uInt(span);
      consumed += span;
    }
    z.next_out = buffer.data();
    z.avail_out = uInt(buffer.size());
    rc = deflate(&z, consumed == bytes ? Z_FINISH : Z_NO_FLUSH);
    if (rc == Z_STREAM_ERROR) throw_file_error(out.label(), "gzip compression failed");
    out.write(buffer.data(), buffer.size() - z.avail_out);
  }
}

bool host_is_big_endian() {
  return std::endian::native == std::endian::big;
}

void swap_bytes(void* data, std::size_t count, std::size_t width) {
  auto* p = static_cast<unsigned char*>(data);
  if (width <= 1) return;
  for (std::size_t i = 0; i < count; ++i, p += width) std::reverse(p, p + width);
}

std::string_view trim(std::string_view s) {
  const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  while (!s.empty() && blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && blank(s.back())) s.remove_suffix(1);
  return s;
}

std::string to_lower(std::string_view s) {
  std::string r(s);
  for (char& c : r) c = char(std::tolower(static_cast<unsigned char>(c)));
  return r;
}

std::vector<std::string_view> split_words(std::string_view s) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
    std::size_t j = i;
    while (j < s.size() && s[j] != ' ' && s[j] != '\t') ++j;
    if (j > i) words.push_back(s.substr(i, j - i));
    i = j;
  }
  return words;
}

bool parse_int(std::string_view s, std::int64_t& out) {
  return parse_number(s, out);
}
bool parse_double(std::string_view s, double& out) {
  return parse_number(s, out);
}

bool parse_doubles(std::string_view s, std::vector<double>& out) {
  out.clear();
  for (std::string_view w : split_words(s)) {
    double v;
    if (!parse_double(w, v)) return false;
    out.push_back(v);
  }
  return true;
}

bool next_line(std::string_view text, std::size_t& pos, std::string_view& line, bool& complete) {
  if (pos >= text.size()) return false;
  const std::size_t nl = text.find('\n', pos);
  complete = nl != std::string_view::npos;
  const std::size_t end = complete ? nl : text.size();
  line = text.substr(pos, end - pos);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  pos = complete ? nl + 1 : text.size();
  return true;
}

std::string excerpt(std::string_view s) {
  constexpr std::size_t kMax = 60;
  // Appended piecewise: GCC 12 warns (-Wrestrict, falsely) on the operator+ chain.
  std::string r(1, '\'');
  r.append(s.substr(0, kMax));
  r.append(s.size() > kMax ? "...'" : "'");
  return r;
}

std::string size_text(std::uint64_t bytes) {
  std::string text = std::to_string(bytes) + " bytes";
  if (bytes < 1024) return text;
  char buf[32];
  if (bytes < (std::uint64_t(1) << 30))
    std::snprintf(buf, sizeof buf, " (%.1f MiB)", double(bytes) / (1 << 20));
  else
    std::snprintf(buf, sizeof buf, " (%.2f GiB)", double(bytes) / (1 << 30));
  return text + buf;
}

}  // namespace isocast::detail
