// libFuzzer target: the VTK legacy .vtk (ASCII and binary, classic and version-5 cells) reader on arbitrary bytes.
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return quadify::fuzz::fuzz_reader(quadify::io::MeshFormat::kVtk, "fuzz.vtk", data, size);
}
