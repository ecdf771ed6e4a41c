// libFuzzer target: the Triangle .node + .ele reader. The input is the .node file, a NUL byte, then the .ele file
// (no NUL: all of it is the .node file and the .ele file is empty).
#include <string_view>

#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view input = quadify::fuzz::as_text(data, size);
  const size_t split = input.find('\0');
  const std::string_view node = input.substr(0, split);
  const std::string_view ele = split == std::string_view::npos ? std::string_view() : input.substr(split + 1);
  const auto result =
      quadify::io::read_mesh(quadify::io::MeshFormat::kTriangle, {node, "fuzz.node"}, {ele, "fuzz.ele"});
  // An error names the file at fault, either of the two.
  quadify::fuzz::check_read(result, result.error.rfind("fuzz.ele", 0) == 0 ? "fuzz.ele" : "fuzz.node");
  return 0;
}
