#include "quadify/smoothing.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <random>

#include "fixtures.hpp"
#include "quadify/pipeline.hpp"
#include "quadify/quality.hpp"
#include "quadify/split.hpp"
#include "quadify/surface_projection.hpp"

#include <Eigen/Geometry>

namespace quadify {
namespace {

double min_quality(const QuadMesh& mesh) {
  double worst = 1e300;
  for (const auto& q : mesh.quads) worst = std::min(worst, scaled_jacobian(corners(mesh.vertices, q)));
  return worst;
}

TEST(Smoothing, OneInteriorNodeMovesToTheCentreOfItsNeighbours) {
  QuadMesh mesh = testing::structured_quads(2, 2);  // node 4 is the only interior node
  mesh.vertices[4] = Point3(1.3, 0.8, 0);
  const QuadMesh before = mesh;
  ASSERT_TRUE(smooth(mesh, 1, SmoothingMethod::kLaplacian));
  EXPECT_NEAR((mesh.vertices[4] - Point3(1, 1, 0)).norm(), 0.0, 1e-15);  // mean of (1,0) (0,1) (2,1) (1,2)
  for (size_t v = 0; v < mesh.vertices.size(); ++v)
    if (v != 4) {
      EXPECT_EQ(mesh.vertices[v], before.vertices[v]);
    }
}

TEST(Smoothing, LaplacianRestoresAPerturbedStructuredGrid) {
  QuadMesh mesh = testing::structured_quads(6, 6);
  std::mt19937 rng(7);
  for (size_t v = 0; v < mesh.vertices.size(); ++v) {
    const int i = static_cast<int>(v % 7), j = static_cast<int>(v / 7);
    if (i > 0 && i < 6 && j > 0 && j < 6) mesh.vertices[v] += Point3((rng() % 100) / 400.0, (rng() % 100) / 400.0, 0);
  }
  ASSERT_TRUE(smooth(mesh, 400, SmoothingMethod::kLaplacian));
  // The regular grid is the discrete harmonic map with these boundary values: the fixed point.
  for (size_t v = 0; v < mesh.vertices.size(); ++v)
    EXPECT_NEAR((mesh.vertices[v] - Point3(v % 7, v / 7, 0)).norm(), 0.0, 1e-9) << v;
}

// The guard's invariant: no element at or below the floor that was not there before, and none inverted.
TEST(Smoothing, GuardedKeepsTheWorstElementAtTheFloorOrAsItWas) {
  QuadMesh mesh = testing::structured_quads(8, 8);
  std::mt19937 rng(11);
  for (size_t v = 0; v < mesh.vertices.size(); ++v) {
    const int i = static_cast<int>(v % 9), j = static_cast<int>(v / 9);
    if (i > 0 && i < 8 && j > 0 && j < 8)
      mesh.vertices[v] += Point3((rng() % 100) / 250.0 - 0.2, (rng() % 100) / 250.0 - 0.2, 0);
  }
  const double before = min_quality(mesh);
  ASSERT_GT(before, 0.0);
  ASSERT_TRUE(smooth(mesh, 20, SmoothingMethod::kGuarded));
  EXPECT_GE(min_quality(mesh), std::min(before, kGuardedQualityFloor));
}

// The 2 × 2 grid's interior node 4 among four boundary nodes (1, 3, 5 and 7; the corners stay where they are).
QuadMesh star_of_four(const Point3& bottom, const Point3& left, const Point3& right, const Point3& top,
                      const Point3& centre) {
  QuadMesh mesh = testing::structured_quads(2, 2);
  mesh.vertices[1] = bottom;
  mesh.vertices[3] = left;
  mesh.vertices[5] = right;
  mesh.vertices[7] = top;
  mesh.vertices[4] = centre;
  return mesh;
}

// Node 4 on the straight line x = 1.5 between the shifted bottom and top nodes: four rectangles, 1.5 and 0.5 wide,
// the best worst corner there is (1). The centre of its neighbours, (1.25, 1), bends that line and lowers the worst
// corner to 0.97, above the floor: the move is made whole (a guard that let no star's worst drop would refuse it, its
// half and its quarter, and keep the node where it is).
TEST(Smoothing, GuardedTakesAMoveThatLowersTheStarsWorstAboveTheFloor) {
  QuadMesh mesh = star_of_four({1.5, 0, 0}, {0, 1, 0}, {2, 1, 0}, {1.5, 2, 0}, {1.5, 1, 0});
  QuadMesh at_centre = mesh;
  at_centre.vertices[4] = Point3(1.25, 1, 0);  // (1.5 + 0 + 2 + 1.5) / 4, (0 + 1 + 1 + 2) / 4
  ASSERT_NEAR(min_quality(mesh), 1.0, 1e-15);
  ASSERT_LT(min_quality(at_centre), min_quality(mesh));
  ASSERT_GE(min_quality(at_centre), kGuardedQualityFloor);
  ASSERT_TRUE(smooth(mesh, 1, SmoothingMethod::kGuarded));
  EXPECT_NEAR((mesh.vertices[4] - at_centre.vertices[4]).norm(), 0.0, 1e-15);
}

// The centre of node 4's neighbours, (0.95, 0.875), would leave a corner of the star under 30° (a scaled Jacobian
// below the floor, from 0.81); half the way there it stays above: the move is halved once.
TEST(Smoothing, GuardedHalvesAMoveThatWouldTakeTheStarBelowTheFloor) {
  const Point3 start(0.7, 1, 0), centre(0.95, 0.875, 0);  // (0.7 + 0 + 2.4 + 0.7) / 4, (0.5 + 0.5 + 0.5 + 2) / 4
  QuadMesh mesh = star_of_four({0.7, 0.5, 0}, {0, 0.5, 0}, {2.4, 0.5, 0}, {0.7, 2, 0}, start);
  QuadMesh at_centre = mesh, half_way = mesh;
  at_centre.vertices[4] = centre;
  half_way.vertices[4] = (start + centre) / 2;
  ASSERT_GT(min_quality(mesh), kGuardedQualityFloor);
  ASSERT_GT(min_quality(at_centre), 0.0);
  ASSERT_LT(min_quality(at_centre), kGuardedQualityFloor);
  ASSERT_GE(min_quality(half_way), kGuardedQualityFloor);
  ASSERT_TRUE(smooth(mesh, 1, SmoothingMethod::kGuarded));
  EXPECT_NEAR((mesh.vertices[4] - half_way.vertices[4]).norm(), 0.0, 1e-15);
}

// Both kinds of smoothing give the same bits on 1, 2, 3 and 8 threads, on a mesh whose moving nodes fill many blocks
// of moves (quads and, where a quad is cut, triangles; every interior node moved, some far enough that the guard
// halves or drops its move). A class whose nodes share a face, or a sweep whose result depends on the order the
// blocks run in, would differ between the thread counts.
TEST(Smoothing, TheSameBitsOnAnyNumberOfThreads) {
  constexpr int n = 220;
  QuadMesh mesh = testing::structured_quads(n, n);
  std::mt19937 rng(23);
  for (size_t v = 0; v < mesh.vertices.size(); ++v) {
    const int i = static_cast<int>(v % (n + 1)), j = static_cast<int>(v / (n + 1));
    if (i > 0 && i < n && j > 0 && j < n)
      mesh.vertices[v] += Point3((rng() % 1000) / 2000.0 - 0.25, (rng() % 1000) / 2000.0 - 0.25, 0);
  }
  for (size_t q = 0; q < mesh.quads.size(); q += 7) {  // every seventh quad cut into two triangles
    const auto c = mesh.quads[q];
    mesh.triangles.push_back({c[0], c[1], c[2]});
    mesh.triangles.push_back({c[0], c[2], c[3]});
    mesh.quads[q] = mesh.quads.back();
    mesh.quads.pop_back();
  }
  mesh.triangle_sources.assign(mesh.triangles.size(), kNone);
  for (const SmoothingMethod method : {SmoothingMethod::kGuarded, SmoothingMethod::kLaplacian}) {
    QuadMesh one = mesh;
    ASSERT_TRUE(smooth(one, 3, method, {}, nullptr, 1));
    size_t moved = 0;
    for (size_t v = 0; v < mesh.vertices.size(); ++v) moved += one.vertices[v] != mesh.vertices[v];
    EXPECT_GT(moved, 40000u);
    for (const int threads : {2, 3, 8}) {
      QuadMesh many = mesh;
      ASSERT_TRUE(smooth(many, 3, method, {}, nullptr, threads));
      size_t differ = 0;
      for (size_t v = 0; v < mesh.vertices.size(); ++v) differ += many.vertices[v] != one.vertices[v];
      EXPECT_EQ(differ, 0u) << threads << " threads, " << (method == SmoothingMethod::kGuarded ? "guarded" : "plain");
    }
  }
}

// Remesh's all-quad split of `mesh` under a field at 30°, smoothed 5 times (guarded): convert's mesh before its search
// of the quads still far from square (the remeshed triangulation converted again, without remesh, as convert's second
// pass converts it), and that field.
struct SmoothedSplit {
  QuadMesh mesh;
  DirectionField field;
};
SmoothedSplit remeshed_smoothed_split(const TriMesh& mesh) {
  ConvertOptions options;
  options.field.source = FieldSource::kGrid;
  options.field.grid = testing::uniform_grid(30);
  options.retriangulate = Retriangulation::kRemesh;
  const ConvertResult remeshed = convert(mesh, options);
  EXPECT_TRUE(remeshed.status.is_ok()) << remeshed.status.message();
  options.retriangulate = Retriangulation::kNone;
  options.all_quad = true;
  options.smoothing_iterations = 5;
  ConvertResult split = convert(remeshed.retriangulated, options);
  EXPECT_TRUE(split.status.is_ok()) << split.status.message();
  return {std::move(split.mesh), testing::uniform_field(30)};
}

struct ShapeFigures {
  double mean_e_g = 0, max_e_g = 0, min_scaled_jacobian = 1;
};
ShapeFigures shape_figures(const QuadMesh& mesh) {
  ShapeFigures f;
  for (const auto& q : mesh.quads) {
    const Quad at = corners(mesh.vertices, q);
    const double e_g = geometric_irregularity(at);
    f.mean_e_g += e_g / static_cast<double>(mesh.quads.size());
    f.max_e_g = std::max(f.max_e_g, e_g);
    f.min_scaled_jacobian = std::min(f.min_scaled_jacobian, scaled_jacobian(at));
  }
  return f;
}

// On remesh's smoothed all-quad split of every planar fixture (field at 30°), the search lowers the mean e_g on every
// one, leaves no quad's e_g above max(the worst before, 0.3) and no scaled Jacobian below min(the least before, the
// guard's floor), keeps the boundary vertices where they are, bit for bit, and gives the same bits on 1 and 3 threads.
// Red when no vertex is searched, or when a step may raise its star's worst e_g without a ceiling (the worst then rises
// above max(before, 0.3) on some fixtures).
TEST(DescendOnSmoothedQuads, LowersTheMeanEGOfRemeshsSmoothedSplitWithinTheCeilingAndTheFloor) {
  for (const auto& [name, input] : testing::irregular_meshes()) {
    if (std::any_of(input.vertices.begin(), input.vertices.end(),
                    [&](const Point3& p) { return p.z() != input.vertices.front().z(); }))
      continue;  // remesh is for planar meshes
    SCOPED_TRACE(name);
    const SmoothedSplit split = remeshed_smoothed_split(input);
    const ShapeFigures before = shape_figures(split.mesh);
    QuadMesh one = split.mesh, three = split.mesh;
    EXPECT_GT(descend_on_smoothed_quads(one, FieldView(split.field), {}, 1), 0u);
    descend_on_smoothed_quads(three, FieldView(split.field), {}, 3);
    const ShapeFigures after = shape_figures(one);
    EXPECT_LT(after.mean_e_g, before.mean_e_g);
    EXPECT_LE(after.max_e_g, std::max(before.max_e_g, 0.3));
    EXPECT_GE(after.min_scaled_jacobian, std::min(before.min_scaled_jacobian, kGuardedQualityFloor));
    const EdgeTopology topo = build_edge_topology(one.vertices.size(), one.quads, one.triangles);
    const std::vector<uint8_t> boundary = boundary_vertices(one.vertices.size(), topo);
    size_t moved_on_boundary = 0, differ = 0;
    for (size_t v = 0; v < one.vertices.size(); ++v) {
      moved_on_boundary += boundary[v] && one.vertices[v] != split.mesh.vertices[v];
      differ += std::memcmp(&one.vertices[v], &three.vertices[v], sizeof(Point3)) != 0;
    }
    EXPECT_EQ(moved_on_boundary, 0u);
    EXPECT_EQ(differ, 0u);
  }
}

TEST(Smoothing, CancelledSmoothingStops) {
  QuadMesh mesh = testing::structured_quads(3, 3);
  RunControl control;
  control.cancelled = [] { return true; };
  EXPECT_FALSE(smooth(mesh, 10, SmoothingMethod::kLaplacian, control));
}

}  // namespace
}  // namespace quadify

// ---------------------------------------------------------------------------------------------------------------
// On surfaces

namespace quadify {
namespace {

// A perturbed planar grid wrapped onto a cylinder of radius 1 (x: arc length, y: height): vertices on the cylinder,
// facets chords of it, so the input surface is the faceted one and not the cylinder.
TriMesh wrapped_grid(int n, double amplitude, uint32_t seed, double bend_at = -1) {
  TriMesh mesh = testing::perturbed_grid(n, n, amplitude, seed);
  for (Point3& p : mesh.vertices) {
    if (bend_at >= 0 && std::round(p.x()) == bend_at * n) p.x() = bend_at * n;  // the crease: a column of vertices
    const double arc = p.x() * 1.5 / n, height = p.y() / n;
    if (bend_at < 0) {
      p = Point3(std::cos(arc), std::sin(arc), height);
    } else {  // a flat sheet bent 90° along the line x = bend_at (a crease, no curvature elsewhere)
      const double x = p.x() / n;
      p = x <= bend_at ? Point3(x, height, 0) : Point3(bend_at, height, x - bend_at);
    }
  }
  return mesh;
}

double distance_to_surface(const TriMesh& surface, const Point3& p) {  // brute force over every triangle
  double best = std::numeric_limits<double>::infinity();
  for (const auto& t : surface.triangles)
    best = std::min(
        best, (closest_point_on_triangle(p, surface.vertices[t[0]], surface.vertices[t[1]], surface.vertices[t[2]]) - p)
                  .norm());
  return best;
}

// Every triangle of the input as its own face, then the all-quad split on the surface: the mesh to smooth.
QuadMesh split_on_surface(const TriMesh& input) {
  QuadMesh faces;
  faces.vertices = input.vertices;
  faces.triangles = input.triangles;
  for (size_t t = 0; t < input.triangles.size(); ++t) faces.triangle_sources.push_back(static_cast<int32_t>(t));
  return split_to_all_quads(faces, &input);
}

TEST(SmoothingOnSurface, VerticesStayOnTheInputSurfaceAndNoFaceFolds) {
  const TriMesh input = wrapped_grid(10, 0.3, 4);
  const TriAdjacency adjacency = build_adjacency(input);
  QuadMesh mesh = split_on_surface(input);
  const QuadMesh before = mesh;
  for (const Point3& p : mesh.vertices) ASSERT_LE(distance_to_surface(input, p), 1e-12);  // the split's too

  const SurfaceProjection projection(input.vertices, input.triangles, adjacency.neighbor);
  for (SmoothingMethod method : {SmoothingMethod::kGuarded, SmoothingMethod::kLaplacian}) {
    mesh = before;
    SurfaceConstraint constraint = surface_constraint(mesh, input, projection, 30);
    ASSERT_TRUE(smooth(mesh, 5, method, {}, &constraint));
    double moved = 0;
    const EdgeTopology topo = build_edge_topology(mesh.vertices.size(), mesh.quads, mesh.triangles);
    const std::vector<uint8_t> boundary = boundary_vertices(mesh.vertices.size(), topo);
    for (size_t v = 0; v < mesh.vertices.size(); ++v) {
      EXPECT_LE(distance_to_surface(input, mesh.vertices[v]), 1e-9) << "vertex " << v;  // the size is ~1.5
      if (boundary[v]) {
        EXPECT_EQ(mesh.vertices[v], before.vertices[v]) << "boundary vertex " << v;
      }
      moved = std::max(moved, (mesh.vertices[v] - before.vertices[v]).norm());
    }
    EXPECT_GT(moved, 1e-3);  // it did smooth
    if (method == SmoothingMethod::kGuarded) {
      // No face folds: each corner turns the same way about the face's source normal (computed here anew).
      for (size_t q = 0; q < mesh.quads.size(); ++q) {
        const auto& src = input.triangles[mesh.quad_sources[q][0]];
        const Point3 n =
            (input.vertices[src[1]] - input.vertices[src[0]]).cross(input.vertices[src[2]] - input.vertices[src[0]]);
        for (int k = 0; k < 4; ++k) {
          const Point3& a = mesh.vertices[mesh.quads[q][k]];
          const Point3 next = mesh.vertices[mesh.quads[q][(k + 1) % 4]] - a,
                       prev = mesh.vertices[mesh.quads[q][(k + 3) % 4]] - a;
          EXPECT_GT(next.cross(prev).dot(n), 0) << "quad " << q << " corner " << k;
        }
      }
    }
  }
}

TEST(SmoothingOnSurface, NodesOfACreaseStayAndTheRestMoves) {
  const TriMesh input = wrapped_grid(10, 0.2, 8, 0.5);
  const TriAdjacency adjacency = build_adjacency(input);
  QuadMesh mesh = split_on_surface(input);
  const QuadMesh before = mesh;
  const SurfaceProjection projection(input.vertices, input.triangles, adjacency.neighbor);
  SurfaceConstraint constraint = surface_constraint(mesh, input, projection, 30);
  ASSERT_TRUE(smooth(mesh, 5, SmoothingMethod::kGuarded, {}, &constraint));
  size_t on_crease = 0, moved_off_crease = 0;
  for (size_t v = 0; v < mesh.vertices.size(); ++v) {
    const Point3& p = before.vertices[v];
    // On the crease: x = 0.5 and z = 0 (both sheets hold it); a node there never moves.
    if (std::abs(p.x() - 0.5) < 1e-12 && std::abs(p.z()) < 1e-12) {
      ++on_crease;
      EXPECT_EQ(mesh.vertices[v], p) << "crease vertex " << v;
    } else if ((mesh.vertices[v] - p).norm() > 1e-6) {
      ++moved_off_crease;
    }
    EXPECT_LE(distance_to_surface(input, mesh.vertices[v]), 1e-9);
  }
  EXPECT_GT(on_crease, 10u);
  EXPECT_GT(moved_off_crease, 10u);
}

}  // namespace
}  // namespace quadify
