// libFuzzer target: the Gmsh .msh (4.1 and 2.2, ASCII and binary) reader on arbitrary bytes.
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return quadify::fuzz::fuzz_reader(quadify::io::MeshFormat::kMsh, "fuzz.msh", data, size);
}
