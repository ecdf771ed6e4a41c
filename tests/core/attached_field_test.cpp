// Attached fields (attached.hpp): vectors and symmetric tensors per vertex or triangle, and their faults.
#include "quadify/field/attached.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <random>

#include "angles.hpp"
#include "fixtures.hpp"
#include "quadify/metrics.hpp"
#include "quadify/pipeline.hpp"
#include "surface_meshes.hpp"

namespace quadify {
namespace {

using Surface = TriMesh;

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
  field.values[3 * 5 + 0] = 1, field.values[3 * 5 + 2] = 7;  // vertex 5: (1, 0, 7); the others zero
  ASSERT_TRUE(attached_field_values(grid, field, values, warnings).is_ok());
  EXPECT_EQ(values[5], Point3(1, 0, 7));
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

// ---------------------------------------------------------------------------------------------------------------
// Attached fields on planar meshes: read in the plane by the planar stages

// R(θ) diag(major, minor) R(θ)ᵀ as (xx, yy, xy): principal directions θ (the larger value) and θ + 90°, by hand.
std::array<double, 3> rotated_diagonal(double degrees, double major, double minor) {
  const double c = std::cos(degrees * M_PI / 180), s = std::sin(degrees * M_PI / 180);
  return {major * c * c + minor * s * s, major * s * s + minor * c * c, (major - minor) * c * s};
}

// The tensor above at every vertex or triangle, scaled by a positive factor that varies over the mesh (the
// directions do not): as 3 components, or as 6 with out-of-plane parts the plane z = const does not see.
AttachedField rotated_tensor_field(const TriMesh& mesh, AttachedField::At at, int components, double degrees) {
  AttachedField field;
  field.at = at;
  field.kind = AttachedField::Kind::kTensor;
  field.components = components;
  const size_t n = at == AttachedField::At::kVertex ? mesh.vertices.size() : mesh.triangles.size();
  for (size_t k = 0; k < n; ++k) {
    const double scale = 1 + 0.5 * std::sin(0.7 * static_cast<double>(k));
    const auto [xx, yy, xy] = rotated_diagonal(degrees, 3 * scale, -1 * scale);
    if (components == 3) {
      field.values.insert(field.values.end(), {xx, yy, xy});
    } else {  // xx, yy, zz, yz, xz, xy
      field.values.insert(field.values.end(), {xx, yy, 7 * scale, 0.25 * scale, -0.5 * scale, xy});
    }
  }
  return field;
}

TEST(AttachedFieldOnAPlanarMesh, ARotatedTensorGivesThePairsAndFiguresOfTheUniformField) {
  constexpr double kDegrees = 25;
  for (const testing::NamedMesh& named : testing::irregular_meshes()) {
    ConvertOptions uniform;
    uniform.field.source = FieldSource::kGrid;
    uniform.field.grid = testing::uniform_grid(kDegrees);
    const ConvertResult expected = convert(named.mesh, uniform);
    ASSERT_TRUE(expected.status.is_ok()) << named.name << ": " << expected.status.message();
    ASSERT_GT(expected.mesh.quads.size(), 0u);
    for (const AttachedField::At at : {AttachedField::At::kVertex, AttachedField::At::kTriangle}) {
      for (const int components : {3, 6}) {
        SCOPED_TRACE(named.name + (at == AttachedField::At::kVertex ? " per vertex, " : " per triangle, ") +
                     std::to_string(components) + " components");
        ConvertOptions attached;
        attached.field.source = FieldSource::kAttached;
        attached.field.attached = rotated_tensor_field(named.mesh, at, components, kDegrees);
        const ConvertResult got = convert(named.mesh, attached);
        ASSERT_TRUE(got.status.is_ok()) << got.status.message();
        EXPECT_EQ(got.mesh.quads, expected.mesh.quads);
        EXPECT_EQ(got.mesh.triangles, expected.mesh.triangles);
        EXPECT_EQ(got.metrics.mean_e_g, expected.metrics.mean_e_g);
        EXPECT_NEAR(got.metrics.mean_e_d, expected.metrics.mean_e_d, 1e-9);
        EXPECT_EQ(got.metrics.unmeasured_elements, 0u);
      }
    }
  }
}

TEST(AttachedFieldOnAPlanarMesh, VectorsAndTheMinorPrincipalDirectionGiveTheSameCross) {
  // A cross has four arms: vectors at θ + 90° and a tensor whose larger value is at θ + 90° pair as θ does.
  const TriMesh mesh = testing::perturbed_grid(12, 9, 0.2, 11);
  ConvertOptions uniform;
  uniform.field.source = FieldSource::kGrid;
  uniform.field.grid = testing::uniform_grid(-40);
  const ConvertResult expected = convert(mesh, uniform);
  ASSERT_TRUE(expected.status.is_ok());
  ConvertOptions vectors;
  vectors.field.source = FieldSource::kAttached;
  vectors.field.attached.at = AttachedField::At::kTriangle;
  vectors.field.attached.components = 2;
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const double length = 1 + static_cast<double>(t % 5);
    vectors.field.attached.values.push_back(length * std::cos(50 * M_PI / 180));
    vectors.field.attached.values.push_back(length * std::sin(50 * M_PI / 180));
  }
  ConvertOptions minor;
  minor.field.source = FieldSource::kAttached;
  minor.field.attached = rotated_tensor_field(mesh, AttachedField::At::kVertex, 3, 50);
  for (const ConvertOptions* options : {&vectors, &minor}) {
    const ConvertResult got = convert(mesh, *options);
    ASSERT_TRUE(got.status.is_ok()) << got.status.message();
    EXPECT_EQ(got.mesh.quads, expected.mesh.quads);
    EXPECT_NEAR(got.metrics.mean_e_d, expected.metrics.mean_e_d, 1e-9);
  }
}

TEST(AttachedFieldOnAPlanarMesh, ValuesAreReadByTheInputsNumbering) {
  // Directions that turn over the mesh (per vertex and per triangle): the conversion's e_d equals the output
  // measured here against the same field built on the input as given, so no stage read a value by another index.
  const TriMesh mesh = testing::perturbed_grid(20, 14, 0.2, 7);
  for (const AttachedField::At at : {AttachedField::At::kVertex, AttachedField::At::kTriangle}) {
    ConvertOptions options;
    options.field.source = FieldSource::kAttached;
    options.field.attached.at = at;
    options.field.attached.components = 2;
    const size_t n = at == AttachedField::At::kVertex ? mesh.vertices.size() : mesh.triangles.size();
    for (size_t k = 0; k < n; ++k) {
      const double angle = 0.37 * static_cast<double>(k);
      options.field.attached.values.insert(options.field.attached.values.end(), {std::cos(angle), std::sin(angle)});
    }
    const ConvertResult r = convert(mesh, options);
    ASSERT_TRUE(r.status.is_ok()) << r.status.message();
    MeshField field;
    ASSERT_TRUE(build_field(mesh, build_adjacency(mesh), options.field, {}, 1, field).is_ok());
    const Metrics m = compute_metrics(r.mesh, FieldView(field, mesh));
    EXPECT_GT(r.metrics.mean_e_d, 0.05);
    EXPECT_NEAR(r.metrics.mean_e_d, m.mean_e_d, 1e-12);
  }
}

TEST(AttachedFieldOnAPlanarMesh, BadValuesAreNamedFaults) {
  const TriMesh mesh = testing::perturbed_grid(4, 3, 0.2, 2);  // 20 vertices, 24 triangles
  auto fault_of = [&](const AttachedField& field) {
    ConvertOptions options;
    options.field.source = FieldSource::kAttached;
    options.field.attached = field;
    const ConvertResult r = convert(mesh, options);
    EXPECT_EQ(r.status.code(), StatusCode::kInvalidArgument);
    return r.status.faults().empty() ? Fault{} : r.status.faults()[0];
  };
  AttachedField tensor = rotated_tensor_field(mesh, AttachedField::At::kTriangle, 3, 10);
  tensor.name = "sigma";
  tensor.components = 4;  // 72 values: 18 rows of 4
  Fault f = fault_of(tensor);
  EXPECT_EQ(f.kind, FaultKind::kBadOption);
  EXPECT_NE(f.message.find("attached field 'sigma': a tensor has 3 or 6 components, got 4"), std::string::npos)
      << f.message;
  tensor.components = 3;
  tensor.values.resize(3 * 20);  // a row per vertex, read as per triangle
  f = fault_of(tensor);
  EXPECT_NE(f.message.find("60 values for 24 triangles × 3 components (expected 72)"), std::string::npos) << f.message;
  tensor = rotated_tensor_field(mesh, AttachedField::At::kVertex, 3, 10);
  tensor.values[3 * 7 + 2] = std::numeric_limits<double>::quiet_NaN();
  f = fault_of(tensor);
  EXPECT_EQ(f.kind, FaultKind::kNonFiniteFieldVector);
  EXPECT_EQ(f.index, 7);
  EXPECT_NE(f.message.find("component 2 at vertex 7 is not finite"), std::string::npos) << f.message;
  std::fill(tensor.values.begin(), tensor.values.end(), 0.0);
  f = fault_of(tensor);
  EXPECT_EQ(f.kind, FaultKind::kZeroFieldVector);
  EXPECT_NE(f.message.find("every vertex's value is zero"), std::string::npos) << f.message;
  for (size_t v = 0; v < 20; ++v) tensor.values[3 * v] = tensor.values[3 * v + 1] = 2;  // xx = yy: isotropic
  f = fault_of(tensor);
  EXPECT_EQ(f.kind, FaultKind::kZeroFieldVector);
  EXPECT_NE(f.message.find("isotropic in the surface's tangent plane at every vertex"), std::string::npos) << f.message;
  AttachedField vector;
  vector.at = AttachedField::At::kTriangle;
  vector.components = 3;
  for (size_t t = 0; t < 24; ++t) vector.values.insert(vector.values.end(), {0.0, 0.0, t % 2 ? 1.0 : -3.0});
  f = fault_of(vector);  // along z: normal to the plane of the mesh
  EXPECT_EQ(f.kind, FaultKind::kZeroFieldVector);
  EXPECT_NE(f.message.find("every nonzero vector is normal to the surface"), std::string::npos) << f.message;
  vector.components = 1;
  vector.values.resize(24);
  f = fault_of(vector);
  EXPECT_EQ(f.kind, FaultKind::kBadOption);
  EXPECT_NE(f.message.find("a vector has 2 or 3 components, got 1"), std::string::npos) << f.message;
}

// A symmetric tensor field linear in space, T(p) = T0 + Σ p_i T_i, as an attached field of 6 components per vertex.
struct LinearTensor {
  Eigen::Matrix3d T0, Tx, Ty, Tz;
  Eigen::Matrix3d at(const Point3& p) const { return T0 + p.x() * Tx + p.y() * Ty + p.z() * Tz; }
};

LinearTensor random_linear_tensor(uint32_t seed) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> uniform(-1, 1);
  auto symmetric = [&] {
    Eigen::Matrix3d A;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) A(i, j) = uniform(random);
    return Eigen::Matrix3d(A + A.transpose());
  };
  return {symmetric(), symmetric(), symmetric(), symmetric()};
}

AttachedField per_vertex(const TriMesh& mesh, const LinearTensor& tensor) {
  AttachedField field;
  field.at = AttachedField::At::kVertex;
  field.kind = AttachedField::Kind::kTensor;
  field.components = 6;
  for (const Point3& p : mesh.vertices) {
    const Eigen::Matrix3d T = tensor.at(p);
    field.values.insert(field.values.end(), {T(0, 0), T(1, 1), T(2, 2), T(1, 2), T(0, 2), T(0, 1)});
  }
  return field;
}

// The vertices' principal directions averaged as crosses (cos 4θ, sin 4θ) in t's plane: what a field interpolating
// directions instead of tensors would read, computed here to show that the meshes below tell the two apart.
Point3 cross_mean_of_corners(const TriMesh& mesh, size_t t, const std::array<double, 3>& l, const LinearTensor& T) {
  const auto& tri = mesh.triangles[t];
  const Point3 n = unit_normal(mesh, t);
  const Point3 e1 = (mesh.vertices[tri[1]] - mesh.vertices[tri[0]]).normalized(), e2 = n.cross(e1);
  Point2 sum = Point2::Zero();
  for (int k = 0; k < 3; ++k) {
    const Point3 d = principal_by_eigensolver(T.at(mesh.vertices[tri[k]]), n);
    const double theta = std::atan2(d.dot(e2), d.dot(e1));
    sum += l[k] * Point2(std::cos(4 * theta), std::sin(4 * theta));
  }
  const double theta = std::atan2(sum.y(), sum.x()) / 4;
  return std::cos(theta) * e1 + std::sin(theta) * e2;
}

TEST(AttachedTensorBetweenVertices, ALinearTensorFieldIsReproducedExactlyInsideEachTriangle) {
  // The field inside a triangle is the principal direction (in its plane) of the tensor interpolated there, which
  // for a linear tensor field is the field's own tensor at that point: checked against an eigensolver of T(p)
  // projected onto the triangle's plane, on a planar mesh (read in the plane) and on a cylinder patch.
  const std::array<std::array<double, 3>, 4> points = {{{0.2, 0.3, 0.5}, {0.6, 0.2, 0.2}, {0.1, 0.1, 0.8}, {1, 0, 0}}};
  const std::vector<std::pair<const char*, TriMesh>> meshes = {
      {"perturbed grid", testing::perturbed_grid(8, 6, 0.25, 5)},
      {"cylinder patch", testing::cylinder_patch(10, 4, 2.0, 2.0, 3.0)}};
  for (const auto& [name, mesh] : meshes) {
    const LinearTensor tensor = random_linear_tensor(11);
    FieldOptions options;
    options.source = FieldSource::kAttached;
    options.attached = per_vertex(mesh, tensor);
    MeshField field;
    ASSERT_TRUE(build_field(mesh, build_adjacency(mesh), options, {}, 1, field).is_ok()) << name;
    const FieldView view(field, mesh);
    double worst = 0, worst_cross_mean = 0;
    for (size_t t = 0; t < mesh.triangles.size(); ++t) {
      const auto& tri = mesh.triangles[t];
      for (const auto& l : points) {
        const Point3 p = l[0] * mesh.vertices[tri[0]] + l[1] * mesh.vertices[tri[1]] + l[2] * mesh.vertices[tri[2]];
        const Point3 expected = principal_by_eigensolver(tensor.at(p), unit_normal(mesh, t));
        const Point3 got = view.direction(t, p);
        ASSERT_NEAR(got.norm(), 1, 1e-12) << name << " triangle " << t;
        EXPECT_NEAR(got.dot(unit_normal(mesh, t)), 0, 1e-12) << name << " triangle " << t;
        worst = std::max(worst, cross_gap_degrees(got, expected));
        worst_cross_mean =
            std::max(worst_cross_mean, cross_gap_degrees(cross_mean_of_corners(mesh, t, l, tensor), expected));
      }
    }
    EXPECT_LT(worst, 1e-7) << name;
    EXPECT_GT(worst_cross_mean, 1.0) << name << ": the corners' directions averaged would not be told apart";
  }
}

}  // namespace
}  // namespace quadify
