#include "attached_source.hpp"

namespace quadify::client {
namespace {

const char* location_word(io::DataLocation location) {
  return location == io::DataLocation::kVertex ? "point" : "cell";
}

Status bad(std::string message) {
  FaultList faults;
  faults.add(FaultKind::kBadOption, -1, std::move(message));
  return faults.to_status();
}

}  // namespace

Status attached_from_arrays(const std::vector<io::DataArray>& arrays, const AttachedSpec& spec, const std::string& file,
                            size_t vertex_count, size_t triangle_count, AttachedField& out) {
  const std::string where = std::string(location_word(spec.location)) + "-data '" + spec.name + "' of " + file;
  const io::DataArray* found = nullptr;
  std::string names;
  for (const io::DataArray& a : arrays) {
    if (a.location != spec.location) continue;
    if (a.name == spec.name) found = &a;
    names += (names.empty() ? "" : ", ") + ("'" + a.name + "'");
  }
  if (!found) {
    return bad(file + " has no " + location_word(spec.location) + "-data array '" + spec.name + "'; " +
               (names.empty() ? std::string("it has none") : "it has " + names));
  }
  const io::DataArray& a = *found;
  const size_t rows = spec.location == io::DataLocation::kVertex ? vertex_count : triangle_count;
  const char* row_word = spec.location == io::DataLocation::kVertex ? "vertices" : "triangles";
  if (a.components <= 0 || a.values.size() != rows * static_cast<size_t>(a.components)) {
    return bad(where + ": " + std::to_string(a.components > 0 ? a.values.size() / a.components : 0) +
               " rows, but the mesh has " + std::to_string(rows) + " " + row_word +
               " (the array must come from the same mesh)");
  }
  out = {};
  out.name = a.name;
  out.at = spec.location == io::DataLocation::kVertex ? AttachedField::At::kVertex : AttachedField::At::kTriangle;
  const int c = a.components;
  const bool tensor_declared = a.kind == io::DataKind::kTensor || a.kind == io::DataKind::kTensor6;
  AttachedField::Kind kind;
  if (spec.kind) {
    kind = *spec.kind;
  } else if (tensor_declared || c == 6 || c == 9) {
    kind = AttachedField::Kind::kTensor;
  } else {
    kind = AttachedField::Kind::kVector;
  }
  out.kind = kind;
  if (kind == AttachedField::Kind::kVector) {
    if (c != 2 && c != 3) {
      return bad(where + ": " + std::to_string(c) + " components; a vector field needs 2 or 3" +
                 (c == 1 ? " (a scalar has no direction)" : ""));
    }
    out.components = c;
    out.values = a.values;
    return Status::ok();
  }
  // Tensors into the core's order: 3 (xx, yy, xy) or 6 (xx, yy, zz, yz, xz, xy).
  const size_t n = rows;
  if (c == 3) {
    out.components = 3;
    out.values = a.values;
  } else if (c == 6) {
    out.components = 6;
    out.values.resize(6 * n);
    for (size_t r = 0; r < n; ++r) {
      const double* v = &a.values[6 * r];
      if (a.kind == io::DataKind::kTensor6) {  // xx yy zz xy yz xz
        const double reordered[6] = {v[0], v[1], v[2], v[4], v[5], v[3]};
        std::copy(reordered, reordered + 6, &out.values[6 * r]);
      } else {
        std::copy(v, v + 6, &out.values[6 * r]);
      }
    }
  } else if (c == 9) {  // row-major 3 × 3: its symmetric part
    out.components = 6;
    out.values.resize(6 * n);
    for (size_t r = 0; r < n; ++r) {
      const double* m = &a.values[9 * r];
      const double sym[6] = {m[0], m[4], m[8], (m[5] + m[7]) / 2, (m[2] + m[6]) / 2, (m[1] + m[3]) / 2};
      std::copy(sym, sym + 6, &out.values[6 * r]);
    }
  } else {
    return bad(where + ": " + std::to_string(c) +
               " components; a tensor field needs 3 (xx, yy, xy), 6 (xx, yy, zz, yz, xz, xy) or 9 (a 3 × 3 matrix)");
  }
  return Status::ok();
}

}  // namespace quadify::client
