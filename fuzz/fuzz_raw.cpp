// libFuzzer target: the raw reader with its options decoded from the first 12 bytes
// (dimensions, type, byte order, header size, spacing); the rest is the file.
#include <cstring>

#include "fuzz_common.h"

namespace {

constexpr std::size_t kOptionBytes = 12;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < kOptionBytes) return 0;
  isocast::RawOptions raw;
  // Dimensions as signed 16-bit values, so zero, negative and large ones all occur.
  for (int a = 0; a < 3; ++a) {
    std::int16_t d = 0;
    std::memcpy(&d, data + 2 * a, 2);
    raw.dims[std::size_t(a)] = d;
  }
  raw.type = static_cast<isocast::ScalarType>(data[6] % 8);
  raw.big_endian = data[7] & 1;
  raw.header_bytes = std::size_t(data[8]) * ((data[7] & 2) ? 1000003 : 1);
  const double spacing[] = {1, 0.5, 0, -1, 1e-300, 1e300, 2.5, 0.001};
  raw.spacing = {spacing[data[9] % 8], spacing[data[10] % 8], spacing[data[11] % 8]};
  const std::string path =
      isocast::fuzz::write_input("input.raw", data + kOptionBytes, size - kOptionBytes);
  isocast::fuzz::expect_volume_or_input_error(
      [&] { return isocast::read_raw(path, raw, isocast::fuzz::fuzz_options()); });
  return 0;
}
