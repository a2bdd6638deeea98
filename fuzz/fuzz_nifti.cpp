// libFuzzer target: the NIfTI reader through niftilib; inputs that start with the gzip magic
// are named .nii.gz so the compressed path is fuzzed as well.
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const bool gz = size >= 2 && data[0] == 0x1f && data[1] == 0x8b;
  const std::string path =
      isocast::fuzz::write_input(gz ? "input.nii.gz" : "input.nii", data, size);
  isocast::fuzz::fuzz_reads(path, data, size, [&](const isocast::LoadOptions& o) {
    return isocast::read_nifti(path, o);
  });
  return 0;
}
