// libFuzzer target: the NRRD reader, as fuzz_reads asks (whole, a box, the last time step);
// attached headers: detached data files are resolved relative to the scratch folder, so they
// are mostly absent.
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = isocast::fuzz::write_input("input.nrrd", data, size);
  isocast::fuzz::fuzz_reads(path, data, size, [&](const isocast::LoadOptions& o) {
    return isocast::read_nrrd(path, o);
  });
  return 0;
}
