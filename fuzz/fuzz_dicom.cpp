// libFuzzer target: the DICOM reader (GDCM's parser and codecs, then our checks) on one file.
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = isocast::fuzz::write_input("input.dcm", data, size);
  isocast::fuzz::expect_volume_or_input_error(
      [&] { return isocast::read_dicom(path, isocast::fuzz::fuzz_options()); });
  return 0;
}
