// Mesh files: Gmsh .msh (4.1 and 2.2, ASCII and binary), VTK legacy .vtk (ASCII and binary), Wavefront
// .obj, .off and Triangle's .node + .ele pair. The core never reads files; the client does, through this.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "quadify/mesh.hpp"

namespace quadify::io {

enum class MeshFormat { kMsh, kVtk, kObj, kOff, kTriangle };

// From the extension: .msh, .vtk, .obj, .off, and .node or .ele (the pair is found from either name).
std::optional<MeshFormat> format_from_path(const std::filesystem::path& path);

struct ReadResult {
  bool ok = false;
  std::string error;               // on failure: file, line (or byte offset), what was expected
  QuadMesh mesh;                   // triangles and quads found; regions and tagged edges where the file has them
  std::vector<std::string> notes;  // what was skipped, e.g. "skipped 40 line elements"
};

// Reads any supported format; 3D coordinates are accepted only when every z is the same (planar) .
ReadResult read_mesh(const std::filesystem::path& path);

// Writes .msh 4.1 (ASCII), .vtk (legacy ASCII) or .obj; returns the error message, empty on success.
std::string write_mesh(const std::filesystem::path& path, const QuadMesh& mesh);

// The triangles of a read mesh as conversion input; fails (error set) when the mesh has quads.
bool to_tri_mesh(const QuadMesh& mesh, TriMesh& out, std::string& error);

}  // namespace quadify::io
