// Attached fields for the CLI (`--field point-data:NAME`, `--field cell-data:NAME`, `--field-file FILE`): a named
// data array of a mesh file (mesh_io's DataArray) turned into the core's AttachedField.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "quadify/data_array.hpp"
#include "quadify/field/attached.hpp"
#include "quadify/status.hpp"

namespace quadify::client {

struct AttachedSpec {
  io::DataLocation location = io::DataLocation::kVertex;  // point-data: vertex, cell-data: triangle
  std::string name;
  std::optional<AttachedField::Kind> kind;  // `:vector` / `:tensor`; unset: from the array (see below)
};

// The array `spec` names among `arrays` (read from `file`, whose mesh has these counts), as an attached field.
// Kind, unless the spec says: VTK VECTORS/NORMALS and 2 or 3 components a vector; TENSORS (9, row-major; its
// symmetric part), TENSORS6 (xx yy zz xy yz xz) and any 6 or 9 components a tensor; a spec's `:tensor` makes 3
// components a planar tensor (xx, yy, xy). Errors name the file and the array: a missing name (with the names the
// file has at that location), a component count no field has, a row count that is not the mesh's.
Status attached_from_arrays(const std::vector<io::DataArray>& arrays, const AttachedSpec& spec, const std::string& file,
                            size_t vertex_count, size_t triangle_count, AttachedField& out);

}  // namespace quadify::client
