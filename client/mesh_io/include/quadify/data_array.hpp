// Named arrays of values that mesh files carry beside the mesh (analysis results, per vertex or per triangle).
#pragma once

#include <string>
#include <vector>

namespace quadify::io {

// Where a data array's rows belong.
enum class DataLocation { kVertex, kTriangle };
// How the file declared an array. Tensor orders as in the files: kTensor 9 values row-major (xx xy xz yx yy yz zx
// zy zz: VTK TENSORS, and a 9-component .msh array), kTensor6 xx yy zz xy yz xz (VTK TENSORS6).
enum class DataKind { kScalars, kVectors, kTensor, kTensor6, kField };

// A named array read with the mesh: VTK POINT_DATA / CELL_DATA (SCALARS of 1-4 components, VECTORS, NORMALS,
// TENSORS, TENSORS6, FIELD arrays) and .msh $NodeData / $ElementData (the last time step of each name). One row
// of `components` values per vertex or per triangle, in the order of ReadResult::mesh (vertices as renumbered,
// triangles as read; cell rows of other cells are left out). A row the file has no value for is NaN (.msh data
// may cover part of the mesh; the notes count them).
struct DataArray {
  std::string name;
  DataLocation location = DataLocation::kVertex;
  DataKind kind = DataKind::kScalars;
  int components = 1;
  std::vector<double> values;  // values[row * components + k]
};

}  // namespace quadify::io
