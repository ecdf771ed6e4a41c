// Placeholder until remesh13's remesh.cpp lands: the option is refused as not yet built. DELETE THIS FILE when
// core/src/retriangulate/remesh.cpp defines the function (and its CMake line in core/CMakeLists.txt).
#include "quadify/retriangulate.hpp"

namespace quadify {

Status remesh_along_field(const TriMesh&, const TriAdjacency&, const FieldView&, const RetriangulationContext&,
                          TriMesh&, RetriangulationStats&) {
  return {StatusCode::kUnimplemented, "retriangulate remesh: not built yet"};
}

}  // namespace quadify
