// Shared by the libFuzzer targets: the readers take paths, so each input is written to a
// scratch file of this process first; InputError is the expected answer to a bad file, and
// anything else (a crash, a sanitizer report, another exception, a hang) is a finding.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>

#include "isocast/error.h"
#include "isocast/io.h"

namespace isocast::fuzz {

// Big enough for every seed, small enough that a header claiming a large (but present) volume
// is refused instead of exhausting libFuzzer's -rss_limit_mb.
constexpr std::size_t kMemoryLimit = 64u << 20;

// A scratch folder of this process (fuzzers may run in parallel with -jobs).
inline const std::filesystem::path& scratch_dir() {
  static const std::filesystem::path dir = [] {
    const char* tmp = std::getenv("TMPDIR");
    std::filesystem::path d = std::filesystem::path(tmp && *tmp ? tmp : "/tmp") /
                              ("isocast_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

// Writes `size` bytes to scratch file `name` and returns its path.
inline std::string write_input(const std::string& name, const std::uint8_t* data,
                               std::size_t size) {
  const std::string path = (scratch_dir() / name).string();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  if (size && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
  return path;
}

inline LoadOptions fuzz_options() {
  LoadOptions o;
  o.memory_limit = kMemoryLimit;
  return o;
}

// Reads the voxels (so that a reader that returned a volume with too little memory behind it
// is caught by ASan) and the range.
inline void touch(const Volume& v) {
  if (!v.empty() && v.byte_size() > 0) {
    volatile const std::uint8_t* p = static_cast<const std::uint8_t*>(v.data());
    (void)p[0];
    (void)p[v.byte_size() - 1];
  }
  (void)v.range();
}

// Runs `read`, accepting a volume or an InputError.
template <class F>
void expect_volume_or_input_error(F&& read) {
  try {
    touch(read());
  } catch (const InputError&) {
  }
}

// A value from the input's bytes, so that libFuzzer steers the choices below too.
inline std::uint64_t input_hash(const std::uint8_t* data, std::size_t size) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a
  for (std::size_t i = 0; i < size; ++i) h = (h ^ data[i]) * 1099511628211ull;
  return h;
}

// What every reader is asked: the whole volume (time step 0), then a box of it picked from the
// input's bytes (LoadOptions::region, what each MPI rank reads), which must hold exactly the
// whole read's voxels, then the header's last time step, whole and the same box. `read` takes
// the LoadOptions; InputError is an answer, a box that differs from the whole read is a finding.
template <class F>
void fuzz_reads(const std::string& path, const std::uint8_t* data, std::size_t size, F&& read) {
  LoadOptions o = fuzz_options();
  Volume whole;
  try {
    whole = read(o);
    touch(whole);
  } catch (const InputError&) {
  }
  std::int64_t steps = 1;
  try {
    steps = read_volume_header(path, o).time_steps;
  } catch (const InputError&) {
  }
  if (whole.empty() && steps == 1) return;
  std::uint64_t h = input_hash(data, size);
  VoxelBox box;
  const Dims dims = whole.empty() ? Dims{1, 1, 1} : whole.dims();
  for (int a = 0; a < 3; ++a) {
    box.origin[a] = std::int64_t(h % std::uint64_t(dims[a]));
    h /= 7919;
    box.size[a] = 1 + std::int64_t(h % std::uint64_t(dims[a] - box.origin[a]));
    h /= 7919;
  }
  if (!whole.empty()) {
    o.region = box;
    try {
      const Volume part = read(o);
      touch(part);
      const std::size_t width = scalar_size(part.type());
      if (part.type() != whole.type() || part.dims() != box.size) std::abort();
      for (std::int64_t k = 0; k < box.size[2]; ++k)
        for (std::int64_t j = 0; j < box.size[1]; ++j) {
          const std::size_t at = std::size_t(((box.origin[2] + k) * dims[1] + box.origin[1] + j) *
                                                 dims[0] + box.origin[0]);
          const std::size_t row = std::size_t((k * box.size[1] + j) * box.size[0]);
          if (std::memcmp(static_cast<const char*>(whole.data()) + at * width,
                          static_cast<const char*>(part.data()) + row * width,
                          std::size_t(box.size[0]) * width) != 0)
            std::abort();  // the box's voxels are not the whole read's
        }
    } catch (const InputError&) {
    }
  }
  if (steps > 1) {
    o.region.reset();
    o.time_step = steps - 1;
    expect_volume_or_input_error([&] { return read(o); });
    o.region = box;
    expect_volume_or_input_error([&] { return read(o); });
  }
}

}  // namespace isocast::fuzz
