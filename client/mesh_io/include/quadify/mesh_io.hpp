// Mesh files: Gmsh .msh (4.1 and 2.2, ASCII and binary), VTK legacy .vtk (ASCII and binary), Wavefront
// .obj, .off, STL (ASCII and binary) and Triangle's .node + .ele pair. The core never reads files; the client does,
// through this.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "quadify/data_array.hpp"
#include "quadify/mesh.hpp"

namespace quadify::io {

enum class MeshFormat { kMsh, kVtk, kObj, kOff, kTriangle, kStl };

// From the extension: .msh, .vtk, .obj, .off, .stl, and .node or .ele (the pair is found from either name).
std::optional<MeshFormat> format_from_path(const std::filesystem::path& path);

struct ReadResult {
  bool ok = false;
  std::string error;               // on failure: file, line (or byte offset), what was expected
  QuadMesh mesh;                   // triangles and quads found; regions and tagged edges where the file has them
  int dimension = 2;               // 2: planar (every z the same, and made exactly that), 3: a surface in space
  std::vector<std::string> notes;  // what was skipped, e.g. "skipped 40 line elements"
  std::map<int32_t, std::string> region_names;    // .msh $PhysicalNames of surfaces, by physical tag
  std::map<int32_t, std::string> edge_tag_names;  // .msh $PhysicalNames of lines, by physical tag
  std::vector<DataArray> data_arrays;             // in file order
};

// Reads any supported format, in 3D: a mesh whose vertices all have one z (within 1e-12 of the extent) is planar
// (dimension 2, z made exactly that one), else it is a surface in space (dimension 3).
// Vertices no triangle, quad or tagged edge uses are dropped (and counted in notes); the rest keep file order.
// STL: corners closer than 1e-9 x the bounding box diagonal are welded into one vertex (in file order, through a
// hash grid: deterministic); notes say how many were welded. Facets that weld degenerate are kept (validation
// names them). A file is binary when its size is what the facet count at byte 80 says (even if it begins with
// "solid"), unless what follows a "solid" line reads as ASCII STL.
// Regions: the .msh physical surface (0 for faces outside one when others have one), the VTK cell array
// "region", "gmsh:physical", "CellEntityIds" or else the first integer one, the first .ele attribute.
// Never throws; files are memory-mapped and no count in a header is trusted beyond what the file can hold.
ReadResult read_mesh(const std::filesystem::path& path);

// A file's bytes already in memory, and the name its messages give it.
struct FileView {
  std::string_view bytes;
  std::string name;
};

// As read_mesh, from bytes in memory (the format is given, not taken from a name). kTriangle reads `file` as the
// .node file and `ele` as the .ele file; the other formats ignore `ele`.
ReadResult read_mesh(MeshFormat format, const FileView& file, const FileView& ele = {});

struct WriteOptions {
  bool binary = false;  // binary .msh 4.1 (this machine's byte order, as Gmsh writes it) and .vtk (big-endian)
};

// Writes .msh 4.1 or .vtk (legacy, ASCII or binary), or .obj; returns the error message, empty on success.
// Regions go to .msh (physical surfaces; region 0 is written without one, negative regions are an error) and
// .vtk (CELL_DATA "region"); tagged edges (positive tags) only to .msh, as physical lines. .obj holds geometry.
std::string write_mesh(const std::filesystem::path& path, const QuadMesh& mesh, const WriteOptions& options = {});

// The triangles of a read mesh as conversion input; fails (error set) when the mesh has quads.
bool to_tri_mesh(const QuadMesh& mesh, TriMesh& out, std::string& error);

}  // namespace quadify::io
