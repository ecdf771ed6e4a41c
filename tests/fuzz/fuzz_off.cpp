// libFuzzer target: the Object File Format .off reader on arbitrary bytes.
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return quadify::fuzz::fuzz_reader(quadify::io::MeshFormat::kOff, "fuzz.off", data, size);
}
