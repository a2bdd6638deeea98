// Small files for the I/O tests, written by hand or through the same libraries other tools use
// (zlib, niftilib), so the readers are tested against independent writers.
#pragma once

#include <gtest/gtest.h>
#include <nifti2_io.h>
#include <zlib.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>
#include <type_traits>
#include <vector>

#include "isocast/error.h"
#include "test_support.h"

namespace isocast::test {

// The message of the InputError that `f` throws, or "(no InputError)".
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

inline void write_file(const std::string& path, const std::string& bytes) {
  std::ofstream f(path, std::ios::binary);
  f.write(bytes.data(), std::streamsize(bytes.size()));
  ASSERT_TRUE(f.good()) << path;
}

inline std::string read_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

// The bytes of `values` in host (little-endian) order; big-endian when `swap`.
template <class T>
std::string bytes_of(const std::vector<T>& values, bool swap = false) {
  std::string s(values.size() * sizeof(T), '\0');
  std::memcpy(s.data(), values.data(), s.size());
  if (swap)
    for (std::size_t i = 0; i < s.size(); i += sizeof(T))
      std::reverse(s.begin() + std::ptrdiff_t(i), s.begin() + std::ptrdiff_t(i + sizeof(T)));
  return s;
}

// A gzip stream (NRRD "encoding: gzip") or a bare zlib stream (MetaImage CompressedData).
inline std::string compress(const std::string& data, bool gzip) {
  z_stream z{};
  deflateInit2(&z, Z_BEST_SPEED, Z_DEFLATED, gzip ? 15 + 16 : 15, 8, Z_DEFAULT_STRATEGY);
  std::string out(deflateBound(&z, uLong(data.size())), '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
  z.avail_in = uInt(data.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = uInt(out.size());
  EXPECT_EQ(deflate(&z, Z_FINISH), Z_STREAM_END);
  out.resize(z.total_out);
  deflateEnd(&z);
  return out;
}

// n values that vary (so compression and byte order matter) and fit T.
template <class T>
std::vector<T> pattern(std::size_t n) {
  std::vector<T> v(n);
  std::uint32_t s = 12345;
  for (std::size_t i = 0; i < n; ++i) {
    s = s * 1103515245u + 12345u;
    if constexpr (std::is_floating_point_v<T>)
      v[i] = T(int(s >> 16) - 32768) / T(7);
    else
      v[i] = T(s >> 13);
  }
  return v;
}

// Writes a NIfTI file through niftilib: `version` 1 or 2, the extension of `path` choosing .nii
// or .nii.gz; `setup` sets the transforms and scaling on the image before it is written.
inline void write_nifti(const std::string& path, std::vector<std::int64_t> dim, int datatype,
                        const void* data, int version,
                        const std::function<void(nifti_image&)>& setup = {}) {
  std::int64_t dims[8] = {std::int64_t(dim.size()), 1, 1, 1, 1, 1, 1, 1};
  for (std::size_t i = 0; i < dim.size(); ++i) dims[i + 1] = dim[i];
  nifti_image* nim = nifti_make_new_nim(dims, datatype, 1);
  ASSERT_NE(nim, nullptr);
  nim->nifti_type = version == 2 ? NIFTI_FTYPE_NIFTI2_1 : NIFTI_FTYPE_NIFTI1_1;
  std::memcpy(nim->data, data, std::size_t(nim->nvox) * std::size_t(nim->nbyper));
  if (setup) setup(*nim);
  ASSERT_EQ(nifti_set_filenames(nim, path.c_str(), 0, 1), 0);
  nifti_image_write(nim);
  nifti_image_free(nim);
}

}  // namespace isocast::test
