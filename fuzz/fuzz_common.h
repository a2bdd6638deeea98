// Shared by the libFuzzer targets: the readers take paths, so each input is written to a
// scratch file of this process first; InputError is the expected answer to a bad file, and
// anything else (a crash, a sanitizer report, another exception, a hang) is a finding.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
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

// Runs `read`, accepting a volume or an InputError; touches the voxels so that a reader that
// returned a volume with too little memory behind it is caught by ASan.
template <class F>
void expect_volume_or_input_error(F&& read) {
  try {
    const Volume v = read();
    if (!v.empty() && v.byte_size() > 0) {
      volatile const std::uint8_t* p = static_cast<const std::uint8_t*>(v.data());
      (void)p[0];
      (void)p[v.byte_size() - 1];
    }
    (void)v.range();
  } catch (const InputError&) {
  }
}

}  // namespace isocast::fuzz
