// libFuzzer target: the STL reader (ASCII and binary, told apart by size and content) and its corner welding.
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return quadify::fuzz::fuzz_reader(quadify::io::MeshFormat::kStl, "fuzz.stl", data, size);
}
