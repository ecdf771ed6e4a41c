// Fields on surface meshes: eq. 9 over 3D distance (samples.hpp), the boundary and feature edge samples
// (boundary.hpp) and the harmonic field with the Levi-Civita connection (surface_harmonic.hpp).
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <random>
#include <vector>

#include "angles.hpp"
#include "fixtures.hpp"
#include "quadify/field/boundary.hpp"
#include "quadify/field/grid.hpp"
#include "quadify/field/harmonic.hpp"
#include "quadify/field/samples.hpp"
#include "quadify/field/surface_field.hpp"
#include "quadify/field/surface_harmonic.hpp"
#include "quadify/mesh_io.hpp"
#include "quadify/surface.hpp"
#include "quadify/validation.hpp"
#include "surface_meshes.hpp"

namespace quadify {
namespace {

using Surface = TriMesh;

double vector_gap_degrees(const Point3& a, const Point3& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180 / M_PI;
}

// A rigid rotation taking +z to a general direction.
Eigen::Matrix3d some_rotation() {
  return (Eigen::AngleAxisd(0.7, Point3(1, 2, 3).normalized()) * Eigen::AngleAxisd(-1.1, Point3::UnitX()))
      .toRotationMatrix();
}

// ---------------------------------------------------------------------------------------------------------------
// Eq. 9 on surfaces

// The same average written with angles: Σ w (cos nθ, sin nθ) in the tangent plane of normal +z.
Point3 eq9_by_angles(const Point3& at, const std::vector<Point3>& points, const std::vector<Point3>& directions,
                     int n) {
  double sx = 0, sy = 0, sw = 0;
  for (size_t k = 0; k < points.size(); ++k) {
    const double w = 1 / (at - points[k]).squaredNorm();
    const double theta = std::atan2(directions[k].y(), directions[k].x());
    sx += w * std::cos(n * theta), sy += w * std::sin(n * theta), sw += w;
  }
  const double phi = std::atan2(sy, sx) / n;
  return std::hypot(sx, sy) / sw * Point3(std::cos(phi), std::sin(phi), 0);
}

TEST(SurfaceSamples, PlanarMeshGetsEq9AtEachVertexOverThreeDimensionalDistance) {
  const Surface grid = testing::perturbed_grid(6, 5, 0.2, 3);
  // Samples off the mesh's plane: their 3D distance (not the distance of their projection) weighs them.
  const std::vector<Point3> points = {{0.5, 0.5, 2}, {5.2, 1, -1}, {3, 4.5, 0.5}};
  const std::vector<Point3> directions = {{1, 0.2, 0}, {0.3, 1, 0}, {-1, 1, 0}};
  for (Averaging averaging : {Averaging::kCross, Averaging::kPaper}) {
    std::vector<Point3> values;
    ASSERT_TRUE(samples_at_vertices(grid, points, directions, averaging, values).is_ok());
    ASSERT_EQ(values.size(), grid.vertices.size());
    for (size_t v = 0; v < grid.vertices.size(); ++v) {
      const Point3 expected =
          eq9_by_angles(grid.vertices[v], points, directions, averaging == Averaging::kCross ? 4 : 1);
      EXPECT_NEAR(values[v].norm(), expected.norm(), 1e-12) << v;
      if (averaging == Averaging::kCross) {
        EXPECT_LT(cross_gap_degrees(values[v], expected), 1e-9) << v;
      } else {
        EXPECT_LT(vector_gap_degrees(values[v], expected), 1e-9) << v;
      }
    }
  }
}

TEST(SurfaceSamples, CurvedMeshGetsEq9InEachVertexsTangentPlane) {
  // On a cylinder patch, by angles: at each vertex its area-weighted normal (the sum of its triangles' cross
  // products), any tangent basis, each sample direction's angle θ there (a direction normal to the plane left
  // out), Σ w (cos 4θ, sin 4θ) with w = 1/r² (r the 3D distance), its angle over 4 and length over Σ w.
  const Surface cylinder = testing::cylinder_patch(9, 7, 2.0, M_PI / 2, 3.0);
  const std::vector<Point3> points = {{2, 0, 0.5}, {0, 2, 2.5}, {1.5, 1.5, 1.2}, {-0.3, 0.4, 3.5}, {0, 2, 1}};
  const std::vector<Point3> directions = {{0, 0, 1}, {1, 0, 1}, {1, -1, 0.3}, {0.2, 0.7, -1}, {0, 1, 0}};
  std::vector<Point3> values;
  ASSERT_TRUE(samples_at_vertices(cylinder, points, directions, Averaging::kCross, values).is_ok());
  std::vector<Point3> normals(cylinder.vertices.size(), Point3::Zero());
  for (const auto& tri : cylinder.triangles) {
    const auto& V = cylinder.vertices;
    for (Index v : tri) normals[v] += (V[tri[1]] - V[tri[0]]).cross(V[tri[2]] - V[tri[0]]);
  }
  for (size_t v = 0; v < values.size(); ++v) {
    const Point3 n = normals[v].normalized();
    const Point3 e1 = n.unitOrthogonal(), e2 = n.cross(e1);
    double sx = 0, sy = 0, sw = 0;
    for (size_t k = 0; k < points.size(); ++k) {
      const Point3 d = directions[k].normalized();
      if (std::hypot(d.dot(e1), d.dot(e2)) < 1e-12) continue;
      const double w = 1 / (cylinder.vertices[v] - points[k]).squaredNorm();
      const double theta = std::atan2(d.dot(e2), d.dot(e1));
      sx += w * std::cos(4 * theta), sy += w * std::sin(4 * theta), sw += w;
    }
    const double phi = std::atan2(sy, sx) / 4;
    const Point3 expected = std::hypot(sx, sy) / sw * (std::cos(phi) * e1 + std::sin(phi) * e2);
    EXPECT_NEAR(values[v].norm(), expected.norm(), 1e-12) << v;
    EXPECT_LT(cross_gap_degrees(values[v], expected), 1e-9) << v;
    EXPECT_LT(std::abs(values[v].dot(n)), 1e-12) << v << ": tangent";
  }
}

TEST(SurfaceSamples, EachVertexGetsTheBitsOfPlainScalarArithmetic) {
  // The vector loop (AVX-512, AVX2 or the baseline, whichever this CPU runs) against the same formula written with
  // scalars in the samples' order: the cross of (a, b) as (p² − q², 2pq) / r2² with (p, q) = (a² − b², 2ab), weighed
  // by 1/r² in units of the mean edge squared, in one quotient. Bit for bit: no lane width or fused multiply-add may
  // change a value.
  Surface saddle = testing::perturbed_grid(11, 9, 0.2, 5);
  for (Point3& p : saddle.vertices) p.z() = 0.08 * (p.x() * p.x() - p.y() * p.y());
  std::vector<Point3> points, directions;
  surface_boundary_samples(saddle, build_adjacency(saddle), 30, points, directions);
  std::vector<Point3> values;
  ASSERT_TRUE(samples_at_vertices(saddle, points, directions, Averaging::kCross, values).is_ok());
  const std::vector<Point3> normals = vertex_normals(saddle);
  double edge_sum = 0;
  for (const auto& t : saddle.triangles)
    for (int k = 0; k < 3; ++k) edge_sum += (saddle.vertices[t[(k + 1) % 3]] - saddle.vertices[t[k]]).norm();
  const double mean_edge = edge_sum / (3.0 * static_cast<double>(saddle.triangles.size()));
  const double inverse_unit2 = 1 / (mean_edge * mean_edge);
  for (size_t v = 0; v < values.size(); ++v) {
    const TangentFrame frame = tangent_frame(normals[v]);
    double sx = 0, sy = 0, sw = 0;
    for (size_t k = 0; k < points.size(); ++k) {
      const Point3 d = directions[k].normalized(), r = saddle.vertices[v] - points[k];
      const double dist2 = r.x() * r.x() + r.y() * r.y() + r.z() * r.z();
      const double a = d.x() * frame.e1.x() + d.y() * frame.e1.y() + d.z() * frame.e1.z();
      const double b = d.x() * frame.e2.x() + d.y() * frame.e2.y() + d.z() * frame.e2.z();
      const double r2 = a * a + b * b, r4 = r2 * r2, p = a * a - b * b, q = 2 * a * b;
      if (!(r2 > 1e-24)) continue;
      const double w_over_r4 = 1.0 / (dist2 * inverse_unit2 * r4);
      sx += w_over_r4 * (p * p - q * q), sy += w_over_r4 * (2 * p * q), sw += w_over_r4 * r4;
    }
    const Point3 expected =
        (std::hypot(sx, sy) / sw) * frame.to_space(decode_direction(Point2(sx, sy), sw, Averaging::kCross));
    ASSERT_EQ(values[v], expected) << "vertex " << v;
  }
}

TEST(SurfaceSamples, TheCubeBlendGivesTheSameBitsOnAnyThreadCount) {
  // A saddle of two blocks of triangles and more (the sides' lengths are taken on the threads, their sum, the mean
  // edge that sizes the cubes, in the triangles' order): the same bits on 1, 2 and 3 threads, exact or blended.
  Surface saddle = testing::perturbed_grid(130, 128, 0.2, 3);
  ASSERT_GT(saddle.triangles.size(), size_t{1} << 15);  // kBlock: two blocks
  for (Point3& p : saddle.vertices) p.z() = 0.004 * (p.x() * p.x() - p.y() * p.y());
  std::vector<Point3> points, directions;
  surface_boundary_samples(saddle, build_adjacency(saddle), 30, points, directions);
  for (const size_t exact_limit : {size_t{0}, size_t{1} << 20}) {
    std::vector<Point3> one;
    ASSERT_TRUE(samples_at_vertices(saddle, points, directions, Averaging::kCross, one, {}, 1, exact_limit).is_ok());
    for (const int threads : {2, 3}) {
      std::vector<Point3> more;
      ASSERT_TRUE(
          samples_at_vertices(saddle, points, directions, Averaging::kCross, more, {}, threads, exact_limit).is_ok());
      ASSERT_EQ(more.size(), one.size());
      for (size_t v = 0; v < one.size(); ++v) ASSERT_EQ(more[v], one[v]) << "vertex " << v << ", threads " << threads;
    }
  }
}

// The cube blend of samples_at_vertices (large meshes) written with scalars and std::map: cubes of side
// max(2 × mean edge, longest extent / 127) from the used vertices' box, each cube's representative the vertex nearest
// the mean of its vertices (the first in vertex order on a tie), eq. 9 exactly there (the exact path's value at that
// vertex), and at every vertex the cubes around its own in dz, dy, dx order with tent weights, each cube's vector
// taken in the vertex's tangent_frame as its cross weighted by w·|value| / l2², decoded by decode_direction_fast.
std::vector<Point3> cube_blend_by_scalars(const TriMesh& mesh, const std::vector<Point3>& exact, Averaging averaging) {
  const std::vector<Point3>& x = mesh.vertices;
  const std::vector<Point3> normals = vertex_normals(mesh);
  double edge_sum = 0;
  std::vector<bool> used(x.size(), false);
  BoundingBox<Point3> box;
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      edge_sum += (x[t[(k + 1) % 3]] - x[t[k]]).norm();
      used[t[k]] = true;
      box.add(x[t[k]]);
    }
  }
  const double mean_edge = edge_sum / (3.0 * static_cast<double>(mesh.triangles.size()));
  const double cell = std::max({2 * mean_edge, box.size().maxCoeff() / 127.0, 1e-300});
  using Cube = std::array<int64_t, 3>;
  auto cube_of = [&](const Point3& p) {
    Cube c;
    for (int a = 0; a < 3; ++a) c[a] = static_cast<int64_t>(std::floor((p[a] - box.lo[a]) / cell));
    return c;
  };
  std::map<Cube, std::vector<size_t>> cubes;
  for (size_t v = 0; v < x.size(); ++v)
    if (used[v]) cubes[cube_of(x[v])].push_back(v);
  std::map<Cube, size_t> representative;
  for (const auto& [cube, members] : cubes) {
    Point3 mean = Point3::Zero();
    for (const size_t v : members) mean += x[v];
    mean /= static_cast<double>(members.size());
    double best = std::numeric_limits<double>::infinity();
    for (const size_t v : members) {
      if ((x[v] - mean).squaredNorm() < best) best = (x[v] - mean).squaredNorm(), representative[cube] = v;
    }
  }
  std::vector<Point3> values(x.size(), Point3::Zero());
  for (size_t v = 0; v < x.size(); ++v) {
    if (!used[v] || normals[v].squaredNorm() == 0) continue;
    const TangentFrame frame = tangent_frame(normals[v]);
    const Cube home = cube_of(x[v]);
    Point2 encoded = Point2::Zero();
    Point3 plain = Point3::Zero();
    double weight_sum = 0;
    for (int dz = -1; dz <= 1; ++dz) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const auto it = representative.find({home[0] + dx, home[1] + dy, home[2] + dz});
          if (it == representative.end()) continue;
          const size_t r = it->second;
          double w = 1;
          for (int a = 0; a < 3; ++a) w *= std::max(0.0, 1 - std::abs(x[r][a] - x[v][a]) * (1 / cell));
          if (!(w > 0)) continue;
          weight_sum += w;
          const Point3& value = exact[r];
          if (averaging == Averaging::kPaper) {
            plain += w * value;
            continue;
          }
          const double a = value.dot(frame.e1), b = value.dot(frame.e2);
          const double l2 = a * a + b * b;
          if (!(l2 > 1e-24 * value.squaredNorm())) continue;
          const double p = a * a - b * b, q = 2 * a * b;
          encoded += (w * std::sqrt(value.squaredNorm()) / (l2 * l2)) * Point2(p * p - q * q, 2 * p * q);
        }
      }
    }
    if (!(weight_sum > 0)) continue;
    if (averaging == Averaging::kPaper) {
      values[v] = plain / weight_sum;
      continue;
    }
    const Point2 mean = encoded / weight_sum;
    const double length = length_fast(mean);
    if (length > 1e-9) values[v] = length * frame.to_space(decode_direction_fast(mean, averaging));
  }
  return values;
}

TEST(SurfaceSamples, TheCubeBlendGivesTheBitsOfPlainScalarArithmetic) {
  // The blend runs several vertices of a cube side by side on vector lanes (AVX-512, AVX2 or the baseline): against
  // the same formula written with scalars, bit for bit, with either averaging, on 1 and 2 threads. A saddle (normals
  // of every tilt), a cylinder patch about z (normals nearest x: the frame's other axis), a sphere cap and a sheet
  // bent 90°, each with a vertex of no triangle (zero).
  std::vector<std::pair<std::string, Surface>> surfaces = testing::curved_surfaces();
  Surface big_saddle = testing::perturbed_grid(70, 60, 0.2, 9);  // cubes of about 2 edges, some of a vertex or two
  for (Point3& p : big_saddle.vertices) p.z() = 0.01 * (p.x() * p.x() - 0.7 * p.y() * p.y());
  surfaces.emplace_back("big saddle", big_saddle);
  surfaces.emplace_back("cylinder about z", testing::cylinder_patch(40, 12, 5, 3.0, 6));
  size_t compared = 0;
  for (auto& [name, surface] : surfaces) {
    surface.vertices.emplace_back(0.25, 0.5, 0.75);  // used by no triangle
    std::vector<Point3> points, directions;
    surface_boundary_samples(surface, build_adjacency(surface), 30, points, directions);
    ASSERT_FALSE(points.empty()) << name;
    for (const Averaging averaging : {Averaging::kCross, Averaging::kPaper}) {
      std::vector<Point3> exact;
      ASSERT_TRUE(samples_at_vertices(surface, points, directions, averaging, exact, {}, 1, size_t{1} << 30).is_ok());
      const std::vector<Point3> expected = cube_blend_by_scalars(surface, exact, averaging);
      for (const int threads : {1, 2}) {
        std::vector<Point3> blended;
        ASSERT_TRUE(samples_at_vertices(surface, points, directions, averaging, blended, {}, threads, 0).is_ok());
        ASSERT_EQ(blended.size(), expected.size());
        for (size_t v = 0; v < blended.size(); ++v) {
          ASSERT_EQ(blended[v], expected[v]) << name << ", vertex " << v << ", threads " << threads;
          compared += blended[v] != Point3::Zero();
        }
        EXPECT_EQ(blended.back(), Point3::Zero()) << name << ": the vertex of no triangle";
      }
    }
  }
  EXPECT_GT(compared, 20000u);  // nonzero values compared
}

TEST(SurfaceSamples, EachVertexGetsTheSameBitsWhateverItsNumber) {
  // Eq. 9 runs several vertices side by side on vector lanes: a vertex's value must not depend on which vertices
  // share its lanes. The same surface with its vertices renumbered (the triangles' order kept, so that normals and
  // the mean edge sum alike) gives every vertex the same bits.
  const Surface cylinder = testing::cylinder_patch(13, 11, 2.0, M_PI / 2, 3.0);
  Surface renumbered = cylinder;
  const size_t nv = cylinder.vertices.size();
  std::vector<Index> new_index(nv);
  for (size_t v = 0; v < nv; ++v) new_index[v] = static_cast<Index>((v * 37 + 11) % nv);  // 37 is prime to nv
  ASSERT_NE(nv % 37, 0u);
  for (size_t v = 0; v < nv; ++v) renumbered.vertices[new_index[v]] = cylinder.vertices[v];
  for (auto& tri : renumbered.triangles)
    for (Index& v : tri) v = new_index[v];
  std::vector<Point3> points, directions;
  surface_boundary_samples(cylinder, build_adjacency(cylinder), 30, points, directions);
  for (const Averaging averaging : {Averaging::kCross, Averaging::kPaper}) {
    std::vector<Point3> values, renumbered_values;
    ASSERT_TRUE(samples_at_vertices(cylinder, points, directions, averaging, values, {}, 1).is_ok());
    ASSERT_TRUE(samples_at_vertices(renumbered, points, directions, averaging, renumbered_values, {}, 2).is_ok());
    for (size_t v = 0; v < nv; ++v) ASSERT_EQ(renumbered_values[new_index[v]], values[v]) << v;
  }
}

TEST(SurfaceSamples, RigidRotationRotatesTheField) {
  const Surface grid = testing::perturbed_grid(5, 5, 0.2, 7);
  const std::vector<Point3> points = {{0.5, 0.5, 0}, {4.5, 1, 0}, {2, 4, 0}};
  const std::vector<Point3> directions = {{1, 0.2, 0}, {0.3, 1, 0}, {-1, 1, 0}};
  const Eigen::Matrix3d R = some_rotation();
  Surface turned = grid;
  for (Point3& p : turned.vertices) p = R * p;
  std::vector<Point3> turned_points, turned_directions;
  for (size_t k = 0; k < points.size(); ++k) {
    turned_points.push_back(R * points[k]);
    turned_directions.push_back(R * directions[k]);
  }
  std::vector<Point3> flat, rotated;
  ASSERT_TRUE(samples_at_vertices(grid, points, directions, Averaging::kCross, flat).is_ok());
  ASSERT_TRUE(samples_at_vertices(turned, turned_points, turned_directions, Averaging::kCross, rotated).is_ok());
  for (size_t v = 0; v < flat.size(); ++v) {
    EXPECT_NEAR(rotated[v].norm(), flat[v].norm(), 1e-12);
    EXPECT_LT(cross_gap_degrees(rotated[v], R * flat[v]), 1e-8) << v;
    EXPECT_LT(std::abs(rotated[v].dot(R * Point3::UnitZ())), 1e-12) << "tangent to the rotated plane";
  }
}

TEST(SurfaceSamples, DirectionsAreProjectedOntoEachVertexsTangentPlane) {
  // On a cylinder, a sample along the axis and one along the surface normal at its point: the normal one has no
  // say anywhere near it, so every vertex gets the axial cross.
  const Surface cylinder = testing::cylinder_patch(12, 6, 2.0, M_PI / 2, 3.0);
  const std::vector<Point3> points = {{2, 0, 1}, {0, 2, 2}};
  const std::vector<Point3> directions = {{0, 0, 1}, {0, 1, 0}};  // the second is the normal at its point
  std::vector<Point3> values;
  ASSERT_TRUE(samples_at_vertices(cylinder, points, directions, Averaging::kCross, values).is_ok());
  const Point3 apex(0, 2, 2);
  size_t checked = 0;
  for (size_t v = 0; v < values.size(); ++v) {
    if ((cylinder.vertices[v] - apex).norm() < 1e-9) continue;
    ASSERT_GT(values[v].norm(), 0) << v;
    EXPECT_LT(cross_gap_degrees(values[v], Point3::UnitZ()), 1e-6) << v;
    ++checked;
  }
  EXPECT_GT(checked, 80u);
}

TEST(SurfaceSamples, OppositeVectorsCancelInPaperModeOnly) {
  const Surface grid = testing::structured_grid(2, 2);
  const std::vector<Point3> points = {{1, 1, 0}, {1, 1, 0}};
  const std::vector<Point3> directions = {{1, 0, 0}, {-1, 0, 0}};
  std::vector<Point3> paper, cross;
  ASSERT_TRUE(samples_at_vertices(grid, points, directions, Averaging::kPaper, paper).is_ok());
  ASSERT_TRUE(samples_at_vertices(grid, points, directions, Averaging::kCross, cross).is_ok());
  for (size_t v = 0; v < grid.vertices.size(); ++v) {
    EXPECT_EQ(paper[v], Point3::Zero()) << v;
    EXPECT_NEAR(cross[v].norm(), 1, 1e-12) << v;
    EXPECT_LT(cross_gap_degrees(cross[v], Point3::UnitX()), 1e-9) << v;
  }
}

// Large meshes average at one vertex per cube and blend; the planar grid of the paper (eq. 5 over a grid of about
// two mean edge lengths) approximates eq. 9 at the vertices too. On curved boundaries (annulus, plate with a hole;
// the field turns everywhere) the blend must be about as close to eq. 9 at every vertex as the planar grid is:
// mean gap at most 1.5 times the grid's, plus 0.05°.
TEST(SurfaceSamples, CubeBlendForLargeMeshesIsAsCloseToEq9AsThePlanarGrid) {
  for (const char* name : {"annulus.msh", "plate_hole.msh"}) {
    const io::ReadResult read = io::read_mesh(testing::data_dir() / name);
    ASSERT_TRUE(read.ok) << read.error;
    TriMesh mesh;
    std::string error;
    ASSERT_TRUE(io::to_tri_mesh(read.mesh, mesh, error)) << error;
    MeshCheck check = validate_and_orient(mesh);
    ASSERT_TRUE(check.status.is_ok());
    const Surface surface = mesh;
    const FieldSamples planar_samples = boundary_samples(mesh, check.adjacency);
    std::vector<Point3> points, directions, exact, blended;
    surface_boundary_samples(surface, check.adjacency, 30, points, directions);
    ASSERT_EQ(points.size(), planar_samples.points.size());
    ASSERT_TRUE(
        samples_at_vertices(surface, points, directions, Averaging::kCross, exact, {}, 0, size_t{1} << 30).is_ok());
    ASSERT_TRUE(samples_at_vertices(surface, points, directions, Averaging::kCross, blended, {}, 0, 0).is_ok());
    const DirectionField grid = DirectionField::from_samples(planar_samples, choose_grid(mesh), Averaging::kCross);
    double blend_gap = 0, grid_gap = 0;
    size_t n = 0;
    for (size_t v = 0; v < exact.size(); ++v) {
      if (exact[v].norm() == 0) continue;
      const Point2 g = grid.direction_at(Point2(surface.vertices[v].x(), surface.vertices[v].y()));
      blend_gap += cross_gap_degrees(blended[v], exact[v]);
      grid_gap += cross_gap_degrees(Point3(g.x(), g.y(), 0), exact[v]);
      ++n;
    }
    blend_gap /= n, grid_gap /= n;
    EXPECT_LE(blend_gap, 1.5 * grid_gap + 0.05) << name << ": grid " << grid_gap << "°";
    EXPECT_GT(blend_gap, 0) << name << ": the blend was used";
    RecordProperty(std::string(name) + "_blend_gap_deg", std::to_string(blend_gap));
    RecordProperty(std::string(name) + "_grid_gap_deg", std::to_string(grid_gap));
    std::printf("%s: mean gap to eq. 9 at the vertices: blend %.3f°, planar grid %.3f°\n", name, blend_gap, grid_gap);
  }
}

TEST(SurfaceFieldView, AFieldPerTriangleReadsTheBitsOfTheScalarFunctions) {
  // FieldView decodes a field per triangle once, several triangles side by side on vector lanes: each triangle's
  // direction and frame normal must be those of surface_direction and triangle_frame, bit for bit, on 1 and 2 threads.
  // Surfaces of every tilt (the four curved ones, a planar grid at one z, which takes the plane's own frame), and
  // values of every kind: one direction for all, random vectors, vectors normal to their triangle, zero, tiny and
  // huge ones; and a degenerate triangle.
  std::vector<std::pair<std::string, Surface>> surfaces = testing::curved_surfaces();
  surfaces.emplace_back("planar grid", testing::perturbed_grid(9, 7, 0.2, 4));
  Surface degenerate = testing::cylinder_patch(6, 3, 2, 1.5, 2);
  degenerate.triangles.push_back({0, 0, 1});
  surfaces.emplace_back("with a degenerate triangle", degenerate);
  std::mt19937_64 random(17);
  std::uniform_real_distribution<double> unit(-1, 1);
  size_t compared = 0;
  for (const auto& [name, surface] : surfaces) {
    const size_t nt = surface.triangles.size();
    const std::vector<Point3> normals = triangle_normals(surface);
    std::vector<std::vector<Point3>> value_sets = {std::vector<Point3>(nt, Point3(0.8, 0.5, -0.3))};
    std::vector<Point3> mixed(nt);
    for (size_t t = 0; t < nt; ++t) {
      const Point3 r(unit(random), unit(random), unit(random));
      switch (t % 6) {
        case 0:
          mixed[t] = normals[t];
          break;  // no tangent part
        case 1:
          mixed[t] = Point3::Zero();
          break;
        case 2:
          mixed[t] = 1e-200 * r;
          break;
        case 3:
          mixed[t] = 1e200 * r;
          break;
        default:
          mixed[t] = r;
      }
    }
    value_sets.push_back(mixed);
    for (const std::vector<Point3>& values : value_sets) {
      const MeshField field = SurfaceField{SurfaceField::At::kTriangle, Averaging::kCross, values, {}};
      const SurfaceField& surface_field = std::get<SurfaceField>(field);
      for (const int threads : {1, 2}) {
        const FieldView view(field, surface, threads);
        for (size_t t = 0; t < nt; ++t) {
          const auto& tri = surface.triangles[t];
          const TangentFrame frame =
              triangle_frame(surface.vertices[tri[0]], surface.vertices[tri[1]], surface.vertices[tri[2]]);
          FieldView::Read read;
          view.begin_read(t, surface.vertices[tri[0]], read);
          const Point3 expected = surface_direction(surface_field, surface, t, frame, {});
          ASSERT_EQ(read.direction, expected) << name << ", triangle " << t << ", threads " << threads;
          ASSERT_EQ(read.normal, frame.n) << name << ", triangle " << t << ", threads " << threads;
          compared += expected != Point3::Zero();
        }
      }
    }
  }
  EXPECT_GT(compared, 5000u);
}

TEST(SurfaceFieldView, AFieldPerVertexOnAPlaneReadsTheBitsOfTheScalarFunctions) {
  // On a planar mesh FieldView encodes values per vertex once, in the plane's frame, and blends those: each read must
  // be surface_direction's (which encodes every corner's value in the triangle's own frame) at the barycentric
  // coordinates blend computes, bit for bit, in both averagings. A grid at z = 3 facing up (the plane's frame), the
  // same grid with every triangle turned clockwise (facing down: another frame, read without the stored values), and
  // values of every kind: random vectors with a z part, zero, tiny and huge ones, and one along z alone.
  TriMesh up = testing::perturbed_grid(9, 7, 0.2, 4);
  for (Point3& p : up.vertices) p.z() = 3;
  TriMesh down = up;
  for (auto& tri : down.triangles) std::swap(tri[1], tri[2]);
  std::mt19937_64 random(23);
  std::uniform_real_distribution<double> unit(-1, 1), inside(0.05, 1);
  std::vector<Point3> values(up.vertices.size());
  for (size_t v = 0; v < values.size(); ++v) {
    const Point3 r(unit(random), unit(random), unit(random));
    const double scale[] = {1, 0, 1e-200, 1e200, 1, 1, 1};
    values[v] = v % 7 == 6 ? Point3::UnitZ() : Point3(scale[v % 7] * r);
  }
  size_t compared = 0;
  for (const TriMesh* mesh : {&up, &down}) {
    for (const Averaging averaging : {Averaging::kCross, Averaging::kPaper}) {
      const MeshField field = SurfaceField{SurfaceField::At::kVertex, averaging, values, {}};
      const FieldView view(field, *mesh, 2);
      ASSERT_TRUE(view.is_planar());
      for (size_t t = 0; t < mesh->triangles.size(); ++t) {
        const auto& tri = mesh->triangles[t];
        const Point3 &a = mesh->vertices[tri[0]], &b = mesh->vertices[tri[1]], &c = mesh->vertices[tri[2]];
        const TangentFrame frame = triangle_frame(a, b, c);
        ASSERT_EQ(frame.is_xy, mesh == &up) << "triangle " << t;
        for (int k = 0; k < 4; ++k) {
          const double l0 = inside(random), l1 = inside(random), l2 = inside(random), sum = l0 + l1 + l2;
          const Point3 p = (l0 / sum) * a + (l1 / sum) * b + (l2 / sum) * c;
          // blend's coordinates: p's barycentrics in the frame's plane, clamped to the triangle.
          const Point2 pa = frame.to_plane(a), pb = frame.to_plane(b), pc = frame.to_plane(c);
          std::array<double, 3> l = barycentric(frame.to_plane(p), pa, pb, pc, cross(pb - pa, pc - pa));
          double total = 0;
          for (double& x : l) total += (x = std::max(x, 0.0));
          for (double& x : l) x = x / total;
          const Point3 expected = surface_direction(std::get<SurfaceField>(field), *mesh, t, frame, l);
          ASSERT_EQ(view.direction(t, p), expected) << (mesh == &up ? "up" : "down") << ", triangle " << t;
          compared += expected != Point3::Zero();
        }
      }
    }
  }
  EXPECT_GT(compared, 500u);
}

// ---------------------------------------------------------------------------------------------------------------
// Boundary and feature edge samples

TEST(SurfaceBoundarySamples, CreaseEdgesAreSampledWhenSharperThanTheLimit) {
  const Surface sheet = testing::bent_sheet(6, 4, M_PI / 2);  // bent 90° along x = 3
  const TriAdjacency adjacency = testing::adjacency_of(sheet);
  size_t boundary_edges = 0;
  for (uint8_t count : adjacency.topology.edge_face_count) boundary_edges += count == 1;
  const size_t crease_edges = 4;  // the crease runs along 4 cell sides
  for (const auto& [limit, expected] : {std::pair{30.0, boundary_edges + crease_edges}, {100.0, boundary_edges}}) {
    std::vector<Point3> points, directions;
    surface_boundary_samples(sheet, adjacency, limit, points, directions);
    ASSERT_EQ(points.size(), expected) << limit;
    ASSERT_EQ(directions.size(), expected);
    size_t on_crease = 0;
    for (size_t k = 0; k < points.size(); ++k) {
      EXPECT_NEAR(directions[k].norm(), 1, 1e-12);
      if (std::abs(points[k].x() - 3) < 1e-12 && std::abs(points[k].z()) < 1e-12 && points[k].y() > 0 &&
          points[k].y() < 4) {
        ++on_crease;
        EXPECT_LT(cross_gap_degrees(directions[k], Point3::UnitY()), 1e-9);
      }
    }
    EXPECT_EQ(on_crease, limit < 90 ? crease_edges : 0u);
  }
}

TEST(SurfaceBoundarySamples, FeatureFlagsGivenAreReadInsteadOfComputedAgain) {
  // The pipeline passes the feature edges it tagged: the same samples, bit for bit, as when they are computed here;
  // and they are read, not recomputed (flags that name no feature leave the boundary's samples alone).
  const Surface sheet = testing::bent_sheet(6, 4, M_PI / 2);
  const TriAdjacency adjacency = testing::adjacency_of(sheet);
  const std::vector<uint8_t> flags = feature_edge_flags(adjacency.topology, triangle_normals(sheet), 30);
  std::vector<Point3> points, directions, given_points, given_directions;
  surface_boundary_samples(sheet, adjacency, 30, points, directions);
  surface_boundary_samples(sheet, adjacency, 30, given_points, given_directions, 2, &flags);
  ASSERT_EQ(given_points.size(), points.size());
  for (size_t k = 0; k < points.size(); ++k) {
    EXPECT_EQ(given_points[k], points[k]) << k;
    EXPECT_EQ(given_directions[k], directions[k]) << k;
  }
  size_t boundary_edges = 0;
  for (uint8_t count : adjacency.topology.edge_face_count) boundary_edges += count == 1;
  const std::vector<uint8_t> none(flags.size(), 0);
  std::vector<Point3> boundary_points, boundary_directions;
  surface_boundary_samples(sheet, adjacency, 30, boundary_points, boundary_directions, 1, &none);
  EXPECT_EQ(points.size(), boundary_edges + 4);  // and the crease's 4 cell sides
  EXPECT_EQ(boundary_points.size(), boundary_edges);
}

// ---------------------------------------------------------------------------------------------------------------
// The harmonic field with the Levi-Civita connection

SurfaceHarmonicOptions exact_solve(Averaging averaging) {
  SurfaceHarmonicOptions options;
  options.averaging = averaging;
  options.solver.solver = HarmonicSolver::kCholesky;
  return options;
}

// The planar harmonic field's z at every vertex, and the surface field's value encoded the same way: both
// minimise the same energy with the same constraints, the surface one in per-vertex frames turned back by the
// connection, so they agree to the rounding of the two exact (Cholesky) solves: 1e-9 allows condition numbers of
// the cotangent matrices up to about 1e6 at 1e-16 rounding.
TEST(SurfaceHarmonicField, PlanarMeshAgreesWithThePlanarHarmonicField) {
  std::vector<testing::NamedMesh> meshes = testing::irregular_meshes();
  size_t compared = 0;
  for (const auto& [name, input] : meshes) {
    TriMesh mesh = input;
    MeshCheck check = validate_and_orient(mesh);
    ASSERT_TRUE(check.status.is_ok()) << name;
    const Surface surface = mesh;
    for (Averaging averaging : {Averaging::kCross, Averaging::kPaper}) {
      BoundaryFieldOptions planar_options;
      planar_options.averaging = averaging;
      planar_options.solver.solver = HarmonicSolver::kCholesky;
      DirectionField planar;
      ASSERT_TRUE(boundary_harmonic_field(mesh, check.adjacency, {}, planar_options, {}, planar).is_ok()) << name;
      std::vector<Point3> values;
      const Status status = surface_harmonic_field(surface, check.adjacency, exact_solve(averaging), {}, values);
      ASSERT_TRUE(status.is_ok()) << name << ": " << status.message();
      for (size_t v = 0; v < values.size(); ++v) {
        const Point2 expected = planar.encoded_values()[v];
        const double length = values[v].norm();
        ASSERT_NEAR(values[v].z(), 0, 1e-12);
        const Point2 encoded =
            length > 0 ? Point2(length * encode_direction(Point2(values[v].x(), values[v].y()) / length, averaging))
                       : Point2(Point2::Zero());
        ASSERT_NEAR((encoded - expected).norm(), 0, 1e-9) << name << " vertex " << v;
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 1000u);
}

TEST(SurfaceHarmonicField, RigidRotationRotatesTheField) {
  TriMesh mesh = testing::perturbed_grid(8, 6, 0.2, 11);
  MeshCheck check = validate_and_orient(mesh);
  ASSERT_TRUE(check.status.is_ok());
  const Surface flat = mesh;
  Surface turned = flat;
  const Eigen::Matrix3d R = some_rotation();
  for (Point3& p : turned.vertices) p = R * p;
  std::vector<Point3> a, b;
  ASSERT_TRUE(surface_harmonic_field(flat, check.adjacency, exact_solve(Averaging::kCross), {}, a).is_ok());
  ASSERT_TRUE(surface_harmonic_field(turned, check.adjacency, exact_solve(Averaging::kCross), {}, b).is_ok());
  for (size_t v = 0; v < a.size(); ++v) {
    EXPECT_NEAR(a[v].norm(), b[v].norm(), 1e-9);
    EXPECT_LT(cross_gap_degrees(R * a[v], b[v]), 1e-6) << v;
  }
}

// A faceted cylinder is developable (every interior vertex's angles sum to 2π), so the connection turns the
// tangent planes into one flat strip; the constraints (axial sides, circumferential ends: the same cross) are one
// constant cross there, and Laplace's solution is that constant: the axial cross at every vertex, to the rounding
// of the exact solve. The iterative default (relative residual 1e-6) must be within 0.01° of it.
TEST(SurfaceHarmonicField, CylinderPatchWithAxialSidesIsAxialEverywhere) {
  const Surface cylinder = testing::cylinder_patch(24, 10, 1.5, 2.0, 4.0);
  const TriAdjacency adjacency = testing::adjacency_of(cylinder);
  for (HarmonicSolver solver : {HarmonicSolver::kCholesky, HarmonicSolver::kMultigrid}) {
    SurfaceHarmonicOptions options = exact_solve(Averaging::kCross);
    options.solver.solver = solver;
    std::vector<Point3> values;
    HarmonicStats stats;
    const Status status = surface_harmonic_field(cylinder, adjacency, options, {}, values, &stats);
    ASSERT_TRUE(status.is_ok()) << status.message();
    EXPECT_EQ(stats.unknowns, 23u * 9u);
    const double tolerance = solver == HarmonicSolver::kCholesky ? 1e-8 : 1e-2;
    for (size_t v = 0; v < values.size(); ++v) {
      const Point3& p = cylinder.vertices[v];
      const Point3 normal = Point3(p.x(), p.y(), 0).normalized();
      ASSERT_NEAR(values[v].norm(), 1, tolerance / 10) << v;
      EXPECT_LT(std::abs(values[v].normalized().dot(normal)), 0.15) << "nearly tangent at " << v;
      EXPECT_LT(cross_gap_degrees(values[v], Point3::UnitZ()), tolerance) << v;
    }
  }
}

// On a sphere cap, unlike the cylinder, the connection is not flat: the field is not a constant in any frame.
// Held to the circular boundary (whose tangents are one cross in each vertex's frame only after transport), the
// field stays of length near 1 and tangent; a check that the curved solve runs and stays tangent.
TEST(SurfaceHarmonicField, SphereCapFieldIsTangentAndAlignedToTheRim) {
  const Surface cap = testing::sphere_cap(16, 6, 2.0, 0.8);
  const TriAdjacency adjacency = testing::adjacency_of(cap);
  std::vector<Point3> values;
  ASSERT_TRUE(surface_harmonic_field(cap, adjacency, exact_solve(Averaging::kCross), {}, values).is_ok());
  const std::vector<uint8_t> rim = boundary_vertices(cap.vertices.size(), adjacency.topology);
  for (size_t v = 0; v < values.size(); ++v) {
    const Point3& p = cap.vertices[v];
    if (values[v].norm() == 0) continue;  // the pole may be singular
    EXPECT_LT(std::abs(values[v].normalized().dot(p.normalized())), 0.2) << v;
    if (rim[v]) {
      const Point3 along_rim = Point3(-p.y(), p.x(), 0).normalized();
      EXPECT_LT(cross_gap_degrees(values[v], along_rim), 1e-6) << v;
    }
  }
}

TEST(SurfaceHarmonicField, ClosedSurfaceWithoutFeaturesIsANamedFault) {
  const Surface torus = testing::torus(32, 16, 3.0, 1.0);
  const TriAdjacency adjacency = testing::adjacency_of(torus);
  std::vector<Point3> values;
  const Status status = surface_harmonic_field(torus, adjacency, exact_solve(Averaging::kCross), {}, values);
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(status.message().find("triangle 0 has none"), std::string::npos) << status.message();
  // With a feature limit below its dihedral angles every edge is a feature: nothing left to solve, no fault.
  SurfaceHarmonicOptions sharp = exact_solve(Averaging::kCross);
  sharp.max_dihedral_deg = 1;
  EXPECT_TRUE(surface_harmonic_field(torus, adjacency, sharp, {}, values).is_ok());
}

TEST(SurfaceHarmonicField, CreaseEdgesHoldTheFieldAlongThem) {
  // A sheet bent 90°: with the limit at 30° the crease is a constraint, so its vertices hold the crease's cross.
  const Surface sheet = testing::bent_sheet(8, 5, M_PI / 2);
  const TriAdjacency adjacency = testing::adjacency_of(sheet);
  std::vector<Point3> values;
  ASSERT_TRUE(surface_harmonic_field(sheet, adjacency, exact_solve(Averaging::kCross), {}, values).is_ok());
  for (size_t v = 0; v < values.size(); ++v) {
    const Point3& p = sheet.vertices[v];
    if (std::abs(p.x() - 4) < 1e-12 && std::abs(p.z()) < 1e-12) {
      EXPECT_NEAR(values[v].norm(), 1, 1e-12) << v;
      EXPECT_LT(cross_gap_degrees(values[v], Point3::UnitY()), 1e-9) << v;
    }
  }
}

}  // namespace
}  // namespace quadify
