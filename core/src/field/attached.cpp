#include "quadify/field/attached.hpp"

#include <cmath>
#include <cstdio>

namespace quadify {
namespace {

std::string field_label(const AttachedField& field) {
  return field.name.empty() ? "attached field" : "attached field '" + field.name + "'";
}

const char* element_word(AttachedField::At at) { return at == AttachedField::At::kVertex ? "vertex" : "triangle"; }
std::string elements_phrase(AttachedField::At at, size_t n) {
  const bool one = n == 1;
  return std::to_string(n) + " " +
         (at == AttachedField::At::kVertex ? (one ? "vertex" : "vertices") : (one ? "triangle" : "triangles"));
}

bool components_allowed(AttachedField::Kind kind, int components) {
  return kind == AttachedField::Kind::kVector ? components == 2 || components == 3 : components == 3 || components == 6;
}

// The symmetric tensor of element k as a 3 × 3 matrix.
Eigen::Matrix3d tensor_at(const AttachedField& field, size_t k) {
  const double* c = field.values.data() + k * static_cast<size_t>(field.components);
  Eigen::Matrix3d T = Eigen::Matrix3d::Zero();
  if (field.components == 3) {  // xx, yy, xy
    T(0, 0) = c[0], T(1, 1) = c[1], T(0, 1) = T(1, 0) = c[2];
  } else {  // xx, yy, zz, yz, xz, xy (Voigt order)
    T(0, 0) = c[0], T(1, 1) = c[1], T(2, 2) = c[2];
    T(1, 2) = T(2, 1) = c[3], T(0, 2) = T(2, 0) = c[4], T(0, 1) = T(1, 0) = c[5];
  }
  return T;
}

std::string percent(size_t part, size_t whole) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f%%", 100.0 * static_cast<double>(part) / static_cast<double>(whole));
  return text;
}

}  // namespace

std::string allowed_components(AttachedField::Kind kind) {
  return kind == AttachedField::Kind::kVector ? "2 or 3" : "3 or 6";
}

void check_attached_field(const AttachedField& field, size_t vertex_count, size_t triangle_count, FaultList& faults) {
  const std::string label = field_label(field);
  const char* kind = field.kind == AttachedField::Kind::kVector ? "vector" : "tensor";
  if (!components_allowed(field.kind, field.components)) {
    faults.add(FaultKind::kBadOption, -1,
               label + ": a " + kind + " has " + allowed_components(field.kind) + " components, got " +
                   std::to_string(field.components));
    return;
  }
  const size_t elements = field.at == AttachedField::At::kVertex ? vertex_count : triangle_count;
  const size_t expected = elements * static_cast<size_t>(field.components);
  if (field.values.size() != expected) {
    faults.add(FaultKind::kBadOption, -1,
               label + ": " + std::to_string(field.values.size()) + " values for " +
                   elements_phrase(field.at, elements) + " × " + std::to_string(field.components) +
                   " components (expected " + std::to_string(expected) + ")");
    return;
  }
  for (size_t k = 0; k < elements; ++k) {
    for (int c = 0; c < field.components; ++c) {
      if (std::isfinite(field.values[k * field.components + c])) continue;
      faults.add(FaultKind::kNonFiniteFieldVector, static_cast<int64_t>(k),
                 label + ": component " + std::to_string(c) + " at " + element_word(field.at) + " " +
                     std::to_string(k) + " is not finite");
      break;
    }
  }
}

std::vector<Eigen::Matrix3d> attached_tensors(const AttachedField& field) {
  const size_t elements = field.values.size() / static_cast<size_t>(field.components);
  std::vector<Eigen::Matrix3d> tensors(elements);
  for (size_t k = 0; k < elements; ++k) tensors[k] = tensor_at(field, k);
  return tensors;
}

Point3 principal_direction(const Eigen::Matrix3d& T, const TangentFrame& frame, double size) {
  const double a = frame.e1.dot(T * frame.e1), b = frame.e1.dot(T * frame.e2), d = frame.e2.dot(T * frame.e2);
  // Eigenvalues (a + d)/2 ± r; the larger one's eigenvector at angle φ = ½ atan2(2b, a − d).
  const double r = std::hypot((a - d) / 2, b);
  if (!(r > 1e-9 * size)) return Point3::Zero();
  const double phi = 0.5 * std::atan2(2 * b, a - d);
  return frame.to_space(Point2(std::cos(phi), std::sin(phi)));
}

Status attached_field_values(const TriMesh& mesh, const AttachedField& field, std::vector<Point3>& values,
                             std::vector<std::string>& warnings) {
  const std::vector<Point3>& vertices = mesh.vertices;
  const std::vector<std::array<Index, 3>>& triangles = mesh.triangles;
  FaultList faults;
  check_attached_field(field, vertices.size(), triangles.size(), faults);
  if (!faults.empty()) return faults.to_status();
  const bool at_vertex = field.at == AttachedField::At::kVertex;
  const size_t elements = at_vertex ? vertices.size() : triangles.size();
  const std::string label = field_label(field);
  values.assign(elements, Point3::Zero());
  size_t zero = 0, isotropic = 0, normal = 0;  // isotropic: tensors; normal: vectors with no tangent part
  const std::vector<Point3> normals = at_vertex ? vertex_normals(mesh) : triangle_normals(mesh);
  if (field.kind == AttachedField::Kind::kVector) {
    for (size_t k = 0; k < elements; ++k) {
      const double* c = field.values.data() + k * static_cast<size_t>(field.components);
      values[k] = Point3(c[0], c[1], field.components == 3 ? c[2] : 0.0);
      const double length = values[k].norm();
      if (length == 0) {
        ++zero;
      } else if (normals[k].squaredNorm() > 0 &&
                 !((values[k] - values[k].dot(normals[k]) * normals[k]).norm() > 1e-9 * length)) {
        ++normal;
      }
    }
  } else {
    for (size_t k = 0; k < elements; ++k) {
      const Eigen::Matrix3d T = tensor_at(field, k);
      const double size = T.norm();
      if (size == 0) {
        ++zero;
        continue;
      }
      if (normals[k].squaredNorm() == 0) continue;  // a vertex of no triangle, or a degenerate triangle
      values[k] = principal_direction(T, tangent_frame(normals[k]), size);
      if (values[k].squaredNorm() == 0) ++isotropic;
    }
  }
  const char* word = element_word(field.at);
  if (zero == elements) {
    faults.add(FaultKind::kZeroFieldVector, -1,
               label + ": every " + word + "'s value is zero: the field prefers no direction anywhere");
    return faults.to_status();
  }
  if (zero + normal == elements) {
    faults.add(FaultKind::kZeroFieldVector, -1,
               label + ": every nonzero vector is normal to the surface at its " + word +
                   ": it has no direction in the tangent plane anywhere");
    return faults.to_status();
  }
  if (zero + isotropic == elements) {
    faults.add(FaultKind::kZeroFieldVector, -1,
               label + ": the tensor is isotropic in the surface's tangent plane at every " + word +
                   " (equal principal values): no principal direction anywhere");
    return faults.to_status();
  }
  if (zero > 0) {
    warnings.push_back(label + ": " + std::to_string(zero) + " of " + std::to_string(elements) + " " + word +
                       " values (" + percent(zero, elements) + ") are zero and give no direction");
  }
  if (normal > 0) {
    warnings.push_back(label + ": " + std::to_string(normal) + " of " + std::to_string(elements) + " " + word +
                       " vectors (" + percent(normal, elements) +
                       ") are normal to the surface and give no direction in it");
  }
  if (isotropic > 0) {
    warnings.push_back(label + ": " + std::to_string(isotropic) + " of " + std::to_string(elements) + " " + word +
                       " tensors (" + percent(isotropic, elements) +
                       ") are isotropic in the tangent plane and give no direction");
  }
  return Status::ok();
}

}  // namespace quadify
