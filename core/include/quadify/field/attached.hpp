// Fields from earlier analysis results (§6: "automatically generated from previous analytic results"): one value
// per vertex or per triangle, either a vector or a symmetric tensor whose principal directions are the field.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "quadify/geometry.hpp"
#include "quadify/mesh.hpp"
#include "quadify/status.hpp"
#include "quadify/surface.hpp"

namespace quadify {

struct AttachedField {
  using At = ValuesAt;
  enum class Kind {
    kVector,  // 2 components (x, y; z = 0) or 3 (x, y, z)
    kTensor,  // symmetric: 3 components (xx, yy, xy; the rest 0) or 6 (xx, yy, zz, yz, xz, xy)
  };
  At at = At::kVertex;
  Kind kind = Kind::kVector;
  int components = 3;
  std::vector<double> values;  // `components` numbers per vertex (or triangle), element after element
  std::string name;            // what messages call it (the array's name in the file), may be empty
};

// The component counts a kind allows, for messages: "2 or 3", "3 or 6".
std::string allowed_components(AttachedField::Kind kind);

// Faults of an attached field on a mesh of these sizes: the component count for its kind (kBadOption), the
// number of values (kBadOption: names the count expected), a value that is not finite (kNonFiniteFieldVector,
// index: the vertex or triangle, the message naming the component). Added to `faults`.
void check_attached_field(const AttachedField& field, size_t vertex_count, size_t triangle_count, FaultList& faults);

// The symmetric 3 × 3 tensor of each element of a tensor field (the 3-component form's zz, yz, xz are 0).
std::vector<Eigen::Matrix3d> attached_tensors(const AttachedField& field);

// The major principal direction of T in the plane of `frame`, in space: the unit eigenvector of the larger eigenvalue
// of the 2 × 2 tensor [e1ᵀTe1, e1ᵀTe2; e2ᵀTe1, e2ᵀTe2]; zero where its two eigenvalues are equal to 1e-9 of `size`
// (isotropic in the plane), or T is zero.
Point3 principal_direction(const Eigen::Matrix3d& T, const TangentFrame& frame, double size);

// The field's value at each vertex (or triangle) as a 3D vector, for a SurfaceField of the same `at`. A vector is
// taken as it is (the evaluation projects it onto each triangle's plane; zero: no preference). A tensor T is
// projected onto the tangent plane (the triangle's, or the vertex's area-weighted normal's): its principal_direction
// (size: T's norm), a cross (both principal directions; average it as kCross), zero where isotropic in the plane.
// (A SurfaceField per vertex from a tensor interpolates the tensors themselves between vertices: surface_field.hpp.)
// Field checked (check_attached_field). Faults (kZeroFieldVector, index -1): every value zero, or every nonzero vector
// normal to the surface (its tangent part under 1e-9 of its length; on a planar mesh: along z), or every tensor
// isotropic in its plane. Where only part is so, a warning gives the share.
Status attached_field_values(const TriMesh& mesh, const AttachedField& field, std::vector<Point3>& values,
                             std::vector<std::string>& warnings);

}  // namespace quadify
