// libFuzzer target: the Wavefront .obj reader on arbitrary bytes.
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return quadify::fuzz::fuzz_reader(quadify::io::MeshFormat::kObj, "fuzz.obj", data, size);
}
