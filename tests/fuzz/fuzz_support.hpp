// What the fuzz targets share: a check that turns a broken promise into a finding, and the mesh readers'
// promises (a clear error naming the file, or a mesh whose every index is in range).
#pragma once

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "quadify/mesh_io.hpp"

namespace quadify::fuzz {

// Aborts (a libFuzzer finding, with the input saved) when `ok` is false.
inline void require(bool ok, const std::string& what) {
  if (ok) return;
  std::fprintf(stderr, "fuzz check failed: %s\n", what.c_str());
  std::abort();
}

inline std::string_view as_text(const uint8_t* data, size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// A read either fails with a message that starts with the file's name, or gives faces whose corners are vertices
// of the mesh and region lists that match the faces.
inline void check_read(const io::ReadResult& result, const std::string& name) {
  if (!result.ok) {
    require(result.error.rfind(name, 0) == 0, "the error does not name the file: " + result.error);
    return;
  }
  const QuadMesh& mesh = result.mesh;
  require(!mesh.triangles.empty() || !mesh.quads.empty(), "a mesh read without faces");
  const size_t n = mesh.vertices.size();
  for (const auto& t : mesh.triangles) {
    for (Index v : t) require(v < n, "a triangle corner beyond the vertices");
  }
  for (const auto& q : mesh.quads) {
    for (Index v : q) require(v < n, "a quad corner beyond the vertices");
  }
  for (const auto& e : mesh.tagged_edges) require(e.v0 < n && e.v1 < n, "a tagged edge beyond the vertices");
  require(mesh.triangle_regions.empty() || mesh.triangle_regions.size() == mesh.triangles.size(),
          "triangle regions do not match the triangles");
  require(mesh.quad_regions.empty() || mesh.quad_regions.size() == mesh.quads.size(),
          "quad regions do not match the quads");
  for (const Point3& p : mesh.vertices) require(p.allFinite(), "a vertex with a non-finite coordinate");
}

// One read of `data` as a file of `format`.
inline int fuzz_reader(io::MeshFormat format, const char* name, const uint8_t* data, size_t size) {
  check_read(io::read_mesh(format, {as_text(data, size), name}), name);
  return 0;
}

}  // namespace quadify::fuzz
