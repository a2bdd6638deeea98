// libFuzzer target: the DICOM reader (GDCM's parser and codecs, then our checks) on one file.
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = isocast::fuzz::write_input("input.dcm", data, size);
  isocast::fuzz::fuzz_reads(path, data, size, [&](const isocast::LoadOptions& o) {
    return isocast::read_dicom(path, o);
  });
  return 0;
}
