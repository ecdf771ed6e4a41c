// Attached fields (attached.hpp): vectors and symmetric tensors per vertex or triangle, and their faults.
#include "quadify/field/attached.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <random>

#include "fixtures.hpp"
#include "surface_meshes.hpp"

namespace quadify {
namespace {

using Surface = TriMesh;

double cross_gap_degrees(const Point3& a, const Point3& b) {
  const double angle = std::atan2(a.cross(b).norm(), a.dot(b)) * 180 / M_PI;
  const double d = std::fmod(angle, 90.0);
  return std::min(d, 90.0 - d);
}

// The principal direction a second way: the eigenvectors of P T P (P = I − n nᵀ) other than n, the one of the
// larger eigenvalue.
Point3 principal_by_eigensolver(const Eigen::Matrix3d& T, const Point3& n) {
  const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - n * n.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(P * T * P);
  int best = -1;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(solver.eigenvectors().col(i).dot(n)) > 0.5) continue;  // n itself
    if (best < 0 || solver.eigenvalues()(i) > solver.eigenvalues()(best)) best = i;
  }
  return solver.eigenvectors().col(best);
}

Point3 unit_normal(const Surface& s, size_t t) {
  const auto& tri = s.triangles[t];
  return (s.vertices[tri[1]] - s.vertices[tri[0]]).cross(s.vertices[tri[2]] - s.vertices[tri[0]]).normalized();
}

TEST(AttachedField, VectorsAreTakenAsGiven) {
  const Surface grid = testing::structured_grid(2, 1);  // 6 vertices, 4 triangles
  AttachedField field;
  field.at = AttachedField::At::kTriangle;
  field.components = 2;
  field.values = {1, 0, 0, 2, -1, 1, 3, 4};
  std::vector<Point3> values;
  std::vector<std::string> warnings;
  ASSERT_TRUE(attached_field_values(grid, field, values, warnings).is_ok());
  ASSERT_EQ(values.size(), 4u);
  EXPECT_EQ(values[1], Point3(0, 2, 0));
  EXPECT_EQ(values[3], Point3(3, 4, 0));
  EXPECT_TRUE(warnings.empty());
  field.at = AttachedField::At::kVertex;
  field.components = 3;
  field.values.assign(18, 0.0);
  field.values[3 * 5 + 2] = 7;  // vertex 5: (0, 0, 7); the others zero
  ASSERT_TRUE(attached_field_values(grid, field, values, warnings).is_ok());
  EXPECT_EQ(values[5], Point3(0, 0, 7));
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("5 of 6 vertex values (83.3%) are zero"), std::string::npos) << warnings[0];
}

TEST(AttachedField, PlanarTensorGivesItsPrincipalDirection) {
  const Surface grid = testing::perturbed_grid(4, 4, 0.2, 5);
  AttachedField field;
  field.at = AttachedField::At::kTriangle;
  field.kind = AttachedField::Kind::kTensor;
  field.components = 3;
  std::mt19937 random(17);
  std::uniform_real_distribution<double> uniform(-5, 5);
  for (size_t k = 0; k < 3 * grid.triangles.size(); ++k) field.values.push_back(uniform(random));
  std::vector<Point3> values;
  std::vector<std::string> warnings;
  ASSERT_TRUE(attached_field_values(grid, field, values, warnings).is_ok());
  for (size_t t = 0; t < grid.triangles.size(); ++t) {
    const double* c = &field.values[3 * t];
    Eigen::Matrix3d T = Eigen::Matrix3d::Zero();
    T(0, 0) = c[0], T(1, 1) = c[1], T(0, 1) = T(1, 0) = c[2];
    EXPECT_NEAR(values[t].norm(), 1, 1e-12);
    EXPECT_NEAR(values[t].z(), 0, 1e-15);
    EXPECT_LT(cross_gap_degrees(values[t], principal_by_eigensolver(T, Point3::UnitZ())), 1e-9) << t;
  }
}

TEST(AttachedField, SpaceTensorIsProjectedOntoEachTangentPlane) {
  const Surface cylinder = testing::cylinder_patch(10, 4, 2.0, 2.0, 3.0);
  std::mt19937 random(3);
  std::uniform_real_distribution<double> uniform(-5, 5);
  for (AttachedField::At at : {AttachedField::At::kTriangle, AttachedField::At::kVertex}) {
    AttachedField field;
    field.at = at;
    field.kind = AttachedField::Kind::kTensor;
    field.components = 6;
    const size_t n = at == AttachedField::At::kVertex ? cylinder.vertices.size() : cylinder.triangles.size();
    for (size_t k = 0; k < 6 * n; ++k) field.values.push_back(uniform(random));
    std::vector<Point3> values;
    std::vector<std::string> warnings;
    ASSERT_TRUE(attached_field_values(cylinder, field, values, warnings).is_ok());
    // Vertex normals by area weighting, here computed from the triangles' unit normals and areas.
    std::vector<Point3> vertex_normal(cylinder.vertices.size(), Point3::Zero());
    for (size_t t = 0; t < cylinder.triangles.size(); ++t) {
      const auto& tri = cylinder.triangles[t];
      const double area = 0.5 * (cylinder.vertices[tri[1]] - cylinder.vertices[tri[0]])
                                    .cross(cylinder.vertices[tri[2]] - cylinder.vertices[tri[0]])
                                    .norm();
      for (Index v : tri) vertex_normal[v] += area * unit_normal(cylinder, t);
    }
    for (size_t k = 0; k < n; ++k) {
      const double* c = &field.values[6 * k];
      Eigen::Matrix3d T;
      T << c[0], c[5], c[4], c[5], c[1], c[3], c[4], c[3], c[2];
      const Point3 normal =
          at == AttachedField::At::kVertex ? Point3(vertex_normal[k].normalized()) : unit_normal(cylinder, k);
      EXPECT_NEAR(values[k].norm(), 1, 1e-12);
      EXPECT_NEAR(values[k].dot(normal), 0, 1e-12) << "tangent";
      EXPECT_LT(cross_gap_degrees(values[k], principal_by_eigensolver(T, normal)), 1e-7) << k;
    }
  }
}

TEST(AttachedField, IsotropicAndZeroTensorsAreNoDirection) {
  const Surface grid = testing::structured_grid(2, 2);  // 8 triangles
  AttachedField field;
  field.at = AttachedField::At::kTriangle;
  field.kind = AttachedField::Kind::kTensor;
  field.components = 6;
  field.values.assign(6 * 8, 0.0);
  std::vector<Point3> values;
  std::vector<std::string> warnings;
  Status status = attached_field_values(grid, field, values, warnings);
  ASSERT_EQ(status.code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(status.faults().at(0).kind, FaultKind::kZeroFieldVector);
  EXPECT_NE(status.message().find("every triangle's value is zero"), std::string::npos) << status.message();

  // xx = yy (any zz, yz, xz: they leave the plane z = 0 isotropic).
  for (size_t t = 0; t < 8; ++t) {
    field.values[6 * t + 0] = field.values[6 * t + 1] = 2;
    field.values[6 * t + 2] = 9, field.values[6 * t + 3] = 1, field.values[6 * t + 4] = -1;
  }
  status = attached_field_values(grid, field, values, warnings);
  ASSERT_EQ(status.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(status.message().find("isotropic in the surface's tangent plane at every triangle"), std::string::npos)
      << status.message();

  field.values[6 * 3 + 5] = 1;                              // triangle 3: xy shear, principal directions at ±45°
  for (int c = 0; c < 6; ++c) field.values[6 * 6 + c] = 0;  // triangle 6: zero
  warnings.clear();
  ASSERT_TRUE(attached_field_values(grid, field, values, warnings).is_ok());
  EXPECT_LT(cross_gap_degrees(values[3], Point3(1, 1, 0)), 1e-9);
  for (size_t t : {0u, 6u}) EXPECT_EQ(values[t], Point3::Zero());
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_NE(warnings[0].find("1 of 8 triangle values (12.5%) are zero"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[1].find("6 of 8 triangle tensors (75.0%) are isotropic"), std::string::npos) << warnings[1];
}

TEST(AttachedField, ShapeAndValueFaultsNameTheProblem) {
  const Surface grid = testing::structured_grid(2, 1);  // 6 vertices, 4 triangles
  auto message_of = [&](const AttachedField& field) {
    std::vector<Point3> values;
    std::vector<std::string> warnings;
    const Status status = attached_field_values(grid, field, values, warnings);
    EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
    return status.message();
  };
  AttachedField field;
  field.name = "stress";
  field.kind = AttachedField::Kind::kTensor;
  field.components = 4;
  field.values.assign(24, 1.0);
  EXPECT_NE(message_of(field).find("attached field 'stress': a tensor has 3 or 6 components, got 4"), std::string::npos)
      << message_of(field);
  field.components = 6;
  field.values.assign(30, 1.0);
  EXPECT_NE(message_of(field).find("30 values for 6 vertices × 6 components (expected 36)"), std::string::npos)
      << message_of(field);
  field.kind = AttachedField::Kind::kVector;
  field.at = AttachedField::At::kTriangle;
  field.components = 3;
  field.values.assign(12, 1.0);
  field.values[3 * 2 + 1] = std::numeric_limits<double>::quiet_NaN();
  const std::string nan = message_of(field);
  EXPECT_NE(nan.find("component 1 at triangle 2 is not finite"), std::string::npos) << nan;
}

}  // namespace
}  // namespace quadify
