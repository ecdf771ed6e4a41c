// Placeholder until flip13's flip.cpp lands: the option is refused as not yet built. DELETE THIS FILE when
// core/src/retriangulate/flip.cpp defines the function (and its CMake line in core/CMakeLists.txt).
#include "quadify/retriangulate.hpp"

namespace quadify {

Status flip_toward_field(TriMesh&, const TriAdjacency&, const FieldView&, const RetriangulationContext&,
                         RetriangulationStats&) {
  return {StatusCode::kUnimplemented, "retriangulate flip: not built yet"};
}

}  // namespace quadify
