// What every bench that converts a mesh file shares: the file read into the core's mesh, and a field spec (the
// CLI's --field text) made into the options' field, each failure printed with its cause.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include "field_spec.hpp"
#include "quadify/mesh_io.hpp"
#include "quadify/pipeline.hpp"

namespace quadify::bench {

// 0 when `path` was read into `mesh` and `field_spec` into `field`; else the exit code to stop with (3: the file or
// the field does not fit the mesh, 2: the spec is not one), the error printed.
inline int load_mesh_case(const char* path, const std::string& field_spec, TriMesh& mesh, FieldOptions& field) {
  std::string error;
  {
    io::ReadResult read = io::read_mesh(path);
    if (!read.ok || !io::to_tri_mesh(read.mesh, mesh, error)) {
      std::fprintf(stderr, "%s\n", read.ok ? error.c_str() : read.error.c_str());
      return 3;
    }
  }
  const auto spec = client::parse_field_spec(field_spec, error);
  if (!spec) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return 2;
  }
  std::vector<std::string> notes;
  if (!client::make_field_options(*spec, mesh, Averaging::kCross, field, notes, error)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return 3;
  }
  return 0;
}

}  // namespace quadify::bench
