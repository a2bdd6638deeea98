// libFuzzer target: the MetaImage reader (.mha, LOCAL data).
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = isocast::fuzz::write_input("input.mha", data, size);
  isocast::fuzz::fuzz_reads(path, data, size, [&](const isocast::LoadOptions& o) {
    return isocast::read_metaimage(path, o);
  });
  return 0;
}
