// libFuzzer target: the NRRD reader (attached headers; detached data files are resolved
// relative to the scratch folder, so they are mostly absent).
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = isocast::fuzz::write_input("input.nrrd", data, size);
  isocast::fuzz::expect_volume_or_input_error(
      [&] { return isocast::read_nrrd(path, isocast::fuzz::fuzz_options()); });
  return 0;
}
