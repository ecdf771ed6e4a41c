// remesh_along_field (core/src/retriangulate/remesh.cpp): what it keeps of the input, the triangulation it makes, and
// where it places the new points, each checked against what the test computes from the input by itself.
#include <gtest/gtest.h>

#include <atomic>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <numbers>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "fixtures.hpp"
#include "quad_descent.hpp"
#include "quadify/geometry.hpp"
#include "quadify/pairing.hpp"
#include "quadify/quality.hpp"
#include "quadify/repair.hpp"
#include "quadify/retriangulate.hpp"
#include "quadify/validation.hpp"
#include "retriangulate/cdt.hpp"
#include "retriangulate/point_placement.hpp"

namespace quadify {
namespace {

using testing::structured_grid;
using testing::uniform_field;

using Edge = std::pair<Index, Index>;
Edge undirected(Index a, Index b) { return a < b ? Edge{a, b} : Edge{b, a}; }

// How many triangles use each edge, counted here from the triangles alone.
std::map<Edge, std::vector<size_t>> edge_triangles(const TriMesh& mesh) {
  std::map<Edge, std::vector<size_t>> out;
  for (size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) out[undirected(mesh.triangles[t][k], mesh.triangles[t][(k + 1) % 3])].push_back(t);
  return out;
}

// The edges the remesh must keep: used by one triangle, between two regions, or tagged.
std::set<Edge> edges_to_keep(const TriMesh& mesh) {
  std::set<Edge> keep;
  for (const auto& [edge, triangles] : edge_triangles(mesh)) {
    if (triangles.size() == 1 || (!mesh.regions.empty() && mesh.regions[triangles[0]] != mesh.regions[triangles[1]]))
      keep.insert(edge);
  }
  for (const TaggedEdge& e : mesh.tagged_edges) keep.insert(undirected(e.v0, e.v1));
  return keep;
}

// The kept edges' vertices in the input's order: what out's first vertices must be.
std::vector<Index> vertices_to_keep(const TriMesh& mesh) {
  std::set<Index> kept;
  for (const auto& [a, b] : edges_to_keep(mesh)) kept.insert({a, b});
  return {kept.begin(), kept.end()};
}

struct Remeshed {
  Status status;
  TriMesh out;
  RetriangulationStats stats;
};

// relax_on_quads: false for the tests of where the placement puts the points (before the relaxation on the quads).
Remeshed remesh(const TriMesh& mesh, const FieldView& field, const RunControl* control = nullptr,
                bool relax_on_quads = true) {
  Remeshed r;
  RetriangulationContext context;
  context.control = control;
  context.relax_on_quads = relax_on_quads;
  r.status = remesh_along_field(mesh, build_adjacency(mesh), field, context, r.out, r.stats);
  return r;
}

bool same_bits(const Point3& a, const Point3& b) { return std::memcmp(a.data(), b.data(), sizeof(double) * 3) == 0; }

double signed_area(const TriMesh& mesh, size_t t) {
  const auto [a, b, c] = corners(mesh.vertices, mesh.triangles[t]);
  return triangle_signed_area(a, b, c);
}

// A grid of unit squares in two regions (x below and above nx/2), with a tagged interior edge in each.
TriMesh two_region_grid(int nx, int ny) {
  TriMesh mesh = structured_grid(nx, ny);
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    double x = 0;
    for (Index v : mesh.triangles[t]) x += mesh.vertices[v].x() / 3;
    mesh.regions.push_back(x < nx / 2 ? 4 : 9);
  }
  auto vertex = [&](int i, int j) { return static_cast<Index>(j * (nx + 1) + i); };
  mesh.tagged_edges.push_back({vertex(2, 3), vertex(2, 4), 7});            // a vertical side of a square, in region 4
  mesh.tagged_edges.push_back({vertex(nx - 3, 2), vertex(nx - 2, 2), 8});  // a horizontal side, in region 9
  return mesh;
}

// Two grids apart (a domain of two parts): each needs its own seed.
TriMesh two_parts() {
  TriMesh mesh = structured_grid(8, 6);
  const TriMesh other = structured_grid(5, 7, 0.5);
  const auto offset = static_cast<Index>(mesh.vertices.size());
  for (const Point3& p : other.vertices) mesh.vertices.emplace_back(p.x() + 12, p.y() + 1, p.z());
  for (const auto& t : other.triangles) mesh.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  return mesh;
}

// The meshes every invariant is checked on, and the fields.
std::vector<testing::NamedMesh> planar_meshes() {
  std::vector<testing::NamedMesh> meshes = testing::irregular_meshes();
  std::erase_if(meshes, [](const testing::NamedMesh& m) {
    for (const Point3& p : m.mesh.vertices)
      if (p.z() != m.mesh.vertices.front().z()) return true;
    return false;
  });
  meshes.push_back({"two_region_grid", two_region_grid(12, 10)});
  meshes.push_back({"two_parts", two_parts()});
  return meshes;
}

TEST(Remesh, KeepsTheBoundaryVerticesFirstInTheInputsOrderBitForBit) {
  for (const auto& [name, mesh] : planar_meshes()) {
    for (double degrees : {0.0, 30.0}) {
      SCOPED_TRACE(name + " at " + std::to_string(degrees));
      const DirectionField field = uniform_field(degrees);
      const Remeshed r = remesh(mesh, field);
      ASSERT_TRUE(r.status.is_ok()) << r.status.message();
      const std::vector<Index> kept = vertices_to_keep(mesh);
      ASSERT_GE(r.out.vertices.size(), kept.size());
      for (size_t k = 0; k < kept.size(); ++k) ASSERT_TRUE(same_bits(r.out.vertices[k], mesh.vertices[kept[k]])) << k;
      EXPECT_EQ(r.stats.vertices_added, r.out.vertices.size() - kept.size());
    }
  }
}

TEST(Remesh, KeepsEveryBoundaryTaggedAndRegionBorderEdge) {
  for (const auto& [name, mesh] : planar_meshes()) {
    SCOPED_TRACE(name);
    const DirectionField field = uniform_field(30);
    const Remeshed r = remesh(mesh, field);
    ASSERT_TRUE(r.status.is_ok()) << r.status.message();
    const std::vector<Index> kept = vertices_to_keep(mesh);
    std::map<Index, Index> renumbered;
    for (size_t k = 0; k < kept.size(); ++k) renumbered[kept[k]] = static_cast<Index>(k);
    const auto out_edges = edge_triangles(r.out);
    for (const auto& [a, b] : edges_to_keep(mesh)) {
      const Edge e = undirected(renumbered.at(a), renumbered.at(b));
      ASSERT_TRUE(out_edges.count(e)) << "input edge " << a << "-" << b;
      // A boundary edge stays a boundary edge (one triangle), an interior one stays interior (two).
      EXPECT_EQ(out_edges.at(e).size(), edge_triangles(mesh).at(undirected(a, b)).size());
    }
    ASSERT_EQ(r.out.tagged_edges.size(), mesh.tagged_edges.size());
    for (size_t k = 0; k < mesh.tagged_edges.size(); ++k) {
      EXPECT_EQ(r.out.tagged_edges[k].v0, renumbered.at(mesh.tagged_edges[k].v0));
      EXPECT_EQ(r.out.tagged_edges[k].v1, renumbered.at(mesh.tagged_edges[k].v1));
      EXPECT_EQ(r.out.tagged_edges[k].tag, mesh.tagged_edges[k].tag);
    }
  }
}

TEST(Remesh, TrianglesAreCounterClockwiseAndCoverEachRegionsArea) {
  for (const auto& [name, mesh] : planar_meshes()) {
    SCOPED_TRACE(name);
    const DirectionField field = uniform_field(30);
    const Remeshed r = remesh(mesh, field);
    ASSERT_TRUE(r.status.is_ok()) << r.status.message();
    ASSERT_EQ(r.out.regions.size(), mesh.regions.empty() ? 0 : r.out.triangles.size());
    std::map<int32_t, double> input_area, output_area;
    for (size_t t = 0; t < mesh.triangles.size(); ++t)
      input_area[mesh.regions.empty() ? 0 : mesh.regions[t]] += std::abs(signed_area(mesh, t));
    std::vector<uint8_t> used(r.out.vertices.size(), 0);
    for (size_t t = 0; t < r.out.triangles.size(); ++t) {
      const double area = signed_area(r.out, t);
      ASSERT_GT(area, 0) << "triangle " << t;
      output_area[r.out.regions.empty() ? 0 : r.out.regions[t]] += area;
      for (Index v : r.out.triangles[t]) used[v] = 1;
    }
    ASSERT_EQ(output_area.size(), input_area.size());
    for (const auto& [region, area] : input_area) EXPECT_NEAR(output_area[region], area, 1e-12 * area) << region;
    for (size_t v = 0; v < used.size(); ++v) EXPECT_TRUE(used[v]) << "vertex " << v << " is in no triangle";
    // Every edge is used by one or two triangles (a manifold triangulation).
    for (const auto& [edge, triangles] : edge_triangles(r.out)) ASSERT_LE(triangles.size(), 2u);
  }
}

// Whether the new points of r (those after `kept`) are exactly the interior nodes of the n × n grid of unit squares,
// each once, triangulated as two right triangles a square.
void expect_unit_lattice(const Remeshed& r, int n, size_t kept) {
  ASSERT_EQ(r.out.vertices.size(), kept + (n - 1) * (n - 1));
  std::set<std::pair<int, int>> nodes;
  for (size_t v = kept; v < r.out.vertices.size(); ++v) {
    const Point3& p = r.out.vertices[v];
    const double i = std::round(p.x()), j = std::round(p.y());
    EXPECT_NEAR(p.x(), i, 1e-9);
    EXPECT_NEAR(p.y(), j, 1e-9);
    EXPECT_EQ(p.z(), 0.0);
    EXPECT_TRUE(i >= 1 && i <= n - 1 && j >= 1 && j <= n - 1) << p.transpose();
    nodes.insert({static_cast<int>(i), static_cast<int>(j)});
  }
  EXPECT_EQ(nodes.size(), static_cast<size_t>((n - 1) * (n - 1)));
  EXPECT_EQ(r.out.triangles.size(), static_cast<size_t>(2 * n * n));
}

// A field at 0° on a grid of unit squares: the boundary vertices step one unit along the axes, so the new points are
// exactly the grid's interior vertices.
TEST(Remesh, UniformFieldAtZeroOnASquareGivesTheSquareLattice) {
  const int n = 12;
  const DirectionField field = uniform_field(0);
  const Remeshed r = remesh(structured_grid(n, n), field);
  ASSERT_TRUE(r.status.is_ok()) << r.status.message();
  expect_unit_lattice(r, n, 4 * n);
}

// A grid of unit squares each cut into four triangles at its centre: the legs of every triangle are √½ long
// (vertex_target_lengths gives √½ at every vertex, checked), the boundary's spacing is 1. The length is uniform and
// the field follows the sides, so the lattice takes the boundary's spacing: the unit grid again, where a lattice
// stepped by the legs would fall out of step with the boundary. Under a field that follows no side, the legs' length
// stays.
TriMesh centre_cut_grid(int n) {
  TriMesh mesh;
  auto corner = [&](int i, int j) { return static_cast<Index>(j * (n + 1) + i); };
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) mesh.vertices.emplace_back(i, j, 0);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const Index c = static_cast<Index>(mesh.vertices.size());
      mesh.vertices.emplace_back(i + 0.5, j + 0.5, 0);
      const Index a = corner(i, j), b = corner(i + 1, j), d = corner(i + 1, j + 1), e = corner(i, j + 1);
      for (const auto& [from, to] : {std::pair{a, b}, {b, d}, {d, e}, {e, a}}) mesh.triangles.push_back({from, to, c});
    }
  }
  return mesh;
}

TEST(Remesh, ANearUniformLengthIsTheSpacingOfTheBoundaryTheFieldFollows) {
  const int n = 12;
  const TriMesh mesh = centre_cut_grid(n);
  for (double h : detail::vertex_target_lengths(mesh)) ASSERT_NEAR(h, std::sqrt(0.5), 1e-12);
  const DirectionField field = uniform_field(0);
  const Remeshed r = remesh(mesh, field);
  ASSERT_TRUE(r.status.is_ok()) << r.status.message();
  expect_unit_lattice(r, n, 4 * n);
  // A field at 30° follows no side: the lattice keeps the legs' length, about twice as many points as the unit grid's.
  const DirectionField turned = uniform_field(30);
  const Remeshed across = remesh(mesh, turned);
  ASSERT_TRUE(across.status.is_ok()) << across.status.message();
  EXPECT_GT(across.out.vertices.size() - 4 * n, 1.6 * (n - 1) * (n - 1));
}

// The boundary strip (issue 13): where the field follows the domain's sides, the lattice grown from the boundary fills
// the strip beside it too, so that the paper's greedy pairing (run here on the remeshed triangles by itself) leaves
// no triangle and makes only squares along the field (every kept candidate scores 0 at a = 0.5).
TEST(Remesh, GreedyLeavesNoTriangleWhereTheFieldFollowsTheSides) {
  struct Case {
    const char* name;
    TriMesh mesh;
  };
  const Case cases[] = {{"square 12", structured_grid(12, 12)},
                        {"rectangle 15 x 9", structured_grid(15, 9)},
                        {"half cells 10 x 7", structured_grid(10, 7, 0.5)}};
  for (const Case& c : cases) {
    for (double degrees : {0.0, 90.0}) {
      SCOPED_TRACE(std::string(c.name) + " at " + std::to_string(degrees));
      const DirectionField field = uniform_field(degrees);
      const Remeshed r = remesh(c.mesh, field);
      ASSERT_TRUE(r.status.is_ok()) << r.status.message();
      std::vector<Candidate> candidates;
      ASSERT_TRUE(score_candidates(r.out, build_adjacency(r.out), FieldView(field), 0.5, candidates));
      sort_candidates(candidates);
      const Pairing pairing = pair_greedy(r.out.triangles.size(), candidates);
      EXPECT_EQ(r.out.triangles.size() - 2 * pairing.pairs, 0u);
      for (const Candidate& k : candidates) {
        if (pairing.mate[k.t0] != static_cast<int32_t>(k.t1)) continue;
        EXPECT_NEAR(k.score, 0.0, 1e-9) << k.t0 << " " << k.t1;
      }
    }
  }
}

// quantized_target_lengths: a near-uniform length is left as it is, bit for bit.
TEST(TargetLengths, ANearUniformLengthIsLeftAsItIs) {
  const std::vector<double> h = {1.0, 1.1, 0.95, 1.2, 1.05, 0.9, 1.15, 1.0, 0.97, 1.12, 1.08, 0.99};
  const std::vector<Index> kept = {0, 3, 6};
  const std::vector<double> out = detail::quantized_target_lengths(h, kept);
  ASSERT_EQ(out.size(), h.size());
  for (size_t v = 0; v < h.size(); ++v) EXPECT_EQ(std::memcmp(&out[v], &h[v], sizeof(double)), 0) << v;
}

// Where the length changes across the domain (here 0.1 to 2 over 20 vertices), the kept vertices keep theirs bit for
// bit and every other becomes the power of √2 times the kept vertices' median nearest its own: checked against the
// candidates one level either side.
TEST(TargetLengths, AChangingLengthBecomesLevelsOfTheKeptVerticesMedian) {
  std::vector<double> h;
  for (int i = 0; i < 20; ++i) h.push_back(0.1 * std::pow(20.0, i / 19.0));
  const std::vector<Index> kept = {2, 9, 15};  // median: h[9]
  const std::vector<double> out = detail::quantized_target_lengths(h, kept);
  ASSERT_EQ(out.size(), h.size());
  const double reference = h[9];
  std::set<double> levels;
  for (size_t v = 0; v < h.size(); ++v) {
    if (v == 2 || v == 9 || v == 15) {
      EXPECT_EQ(std::memcmp(&out[v], &h[v], sizeof(double)), 0) << v;
      continue;
    }
    const double k = std::log(out[v] / reference) / std::log(std::numbers::sqrt2);
    EXPECT_NEAR(k, std::round(k), 1e-9) << v;                    // a level
    for (double other : {std::round(k) - 1, std::round(k) + 1})  // no other level nearer h[v] (in ratio)
      EXPECT_LE(std::abs(std::log(out[v] / h[v])),
                std::abs(std::log(reference * std::pow(std::numbers::sqrt2, other) / h[v])) + 1e-12)
          << v;
    levels.insert(std::round(k));
  }
  EXPECT_LE(levels.size(), 10u);  // 0.1 to 2 spans 8.6 levels of √2: at most 10 of them met
}

// Where the target length changes along the rows (a grid whose columns widen 12 % each, under a field at 0°), the
// placement's rows tilt less when stepped with patches of one length: the placed points' edges that run within 20° of
// the field's x arm do so by 4.5° on average, against 6.0° stepped with lengths that change along the rows (the
// target length as vertex_target_lengths gives it, quantized_target_lengths left out: the rows tilt by about the
// change per row).
TEST(Remesh, RowsStayLevelWhereTheTargetLengthChangesAlongThem) {
  TriMesh mesh = structured_grid(14, 14);
  for (Point3& p : mesh.vertices) p.x() = (std::pow(1.12, p.x()) - 1) / 0.12;
  const DirectionField field = uniform_field(0);
  const Remeshed r = remesh(mesh, field, nullptr, /*relax_on_quads=*/false);
  ASSERT_TRUE(r.status.is_ok()) << r.status.message();
  const size_t kept = vertices_to_keep(mesh).size();
  double tilt = 0;
  size_t rows = 0;
  for (const auto& [edge, triangles] : edge_triangles(r.out)) {
    if (edge.first < kept || edge.second < kept) continue;
    const Point3 d = r.out.vertices[edge.second] - r.out.vertices[edge.first];
    const double degrees = std::atan2(std::abs(d.y()), std::abs(d.x())) * 180 / std::numbers::pi;
    if (degrees > 20) continue;
    tilt += degrees;
    ++rows;
  }
  ASSERT_GT(rows, 50u);
  EXPECT_LT(tilt / rows, 5.25) << rows << " row edges";
}

// A placement of the points of `mesh` under a copy of `field`, with what it reads (which must outlive it: so not
// movable). `mesh` must outlive it too.
struct Placing {
  Placing(const TriMesh& mesh, const DirectionField& field)
      : adjacency(build_adjacency(mesh)),
        field(field),
        view(this->field),
        kept(vertices_to_keep(mesh)),
        segments(kept_segments(mesh)),
        input{mesh, adjacency, view, kept, segments},
        placement(input) {}
  Placing(const Placing&) = delete;
  Placing& operator=(const Placing&) = delete;

  static std::vector<std::array<Index, 2>> kept_segments(const TriMesh& mesh) {
    std::vector<std::array<Index, 2>> out;
    for (const auto& [a, b] : edges_to_keep(mesh)) out.push_back({a, b});
    return out;
  }

  TriAdjacency adjacency;
  DirectionField field;
  FieldView view;
  std::vector<Index> kept;
  std::vector<std::array<Index, 2>> segments;
  detail::PlacementInput input;
  detail::PointPlacement placement;
};

// The points the placement puts in `mesh` under `field` (place(), before any relaxation), and whether a quadtree's
// corners they are.
struct Placed {
  std::vector<Point2> points;
  bool on_a_quadtree = false;
};
Placed placed_points(const TriMesh& mesh, const DirectionField& field) {
  Placing placing(mesh, field);
  EXPECT_TRUE(placing.placement.place());
  const auto points = placing.placement.points();
  return {std::vector<Point2>(points.begin(), points.end()), placing.placement.on_a_quadtree()};
}

// How many of `points` lie on the lattice of spacing `unit` (to a thousandth of it) in the coordinates `to_tree` maps
// them to.
template <typename ToTree>
size_t on_dyadic_lattice(const std::vector<Point2>& points, double unit, ToTree to_tree) {
  size_t on = 0;
  for (const Point2& p : points) {
    const Point2 t = to_tree(p) / unit;
    on += std::abs(t.x() - std::round(t.x())) < 1e-3 && std::abs(t.y() - std::round(t.y())) < 1e-3;
  }
  return on;
}

// A field of one direction over a length that changes across the domain (the grid of the test above, its columns
// widening 12 % each, under a field at 0°): the placement (before its relaxation, which pulls the points near the
// boundary toward the boundary's columns) puts the points at a quadtree's corners, one square over the input's box
// split to the length: nearly all of them on the dyadic lattice of the box, x and y multiples of its side over 2^12 (to
// a thousandth of that: the field's direction is read to about 1e-8). A lattice of fronts stepped from the boundary
// puts almost none there (its columns are the boundary's, at (1.12^i − 1) / 0.12).
TEST(Remesh, AFieldOfOneDirectionOverAChangingLengthPlacesAQuadtreesCorners) {
  TriMesh mesh = structured_grid(14, 14);
  for (Point3& p : mesh.vertices) p.x() = (std::pow(1.12, p.x()) - 1) / 0.12;
  const Placed placed = placed_points(mesh, uniform_field(0));
  EXPECT_TRUE(placed.on_a_quadtree);
  const double side = (std::pow(1.12, 14) - 1) / 0.12 * (1 + 1e-9) + 1e-300;  // the box's longer side (x), as placed
  const size_t dyadic = on_dyadic_lattice(placed.points, side / std::ldexp(1.0, 12), [](const Point2& p) { return p; });
  ASSERT_GT(placed.points.size(), 100u);
  EXPECT_GT(dyadic, placed.points.size() * 9 / 10) << dyadic << " of " << placed.points.size();
}

// front_step against every from·2^k, k in [−60, 60]: the one it returns lies in the window (target / 1.7, 1.2·target)
// and no k nearer 0 does (the step changes only as far as the window makes it), over targets and steps log-uniform
// across a factor 10^6.
TEST(FrontStep, ChangesTheStepByTheLeastPowerOfTwoThatBringsItIntoItsWindow) {
  std::mt19937_64 random(13);
  std::uniform_real_distribution<double> exponent(-3, 3);
  for (int trial = 0; trial < 10000; ++trial) {
    const double from = std::pow(10.0, exponent(random)), target = std::pow(10.0, exponent(random));
    const double step = detail::front_step(from, target);
    const double k = std::log2(step / from);
    ASSERT_NEAR(k, std::round(k), 1e-9) << from << " " << target;
    auto in_window = [&](double s) { return target < 1.7 * s && s < 1.2 * target; };
    EXPECT_TRUE(in_window(step)) << from << " " << target << ": " << step;
    for (int other = -60; other <= 60; ++other) {
      if (std::abs(other) < std::abs(std::lround(k))) {
        EXPECT_FALSE(in_window(std::ldexp(from, other))) << from << " " << target << ": k " << other;
      }
    }
  }
}

// The placement's points on a 60 × 16 grid whose rows are 1 high but for the middle eight, up to 2.2 high (the target
// length, the mean of a cell's sides, 1 to 1.6: a level of √2 above the boundary's from about 1.19), its columns 1
// wide, sheared by x += shear·y, under a field turning 1.5° across it (not one direction, so the fronts place the
// points): of those in the middle third (x − shear·y in [20, 40], away from the sides), how many have the next point up
// their column 0.95–1.05 above them.
struct ColumnSteps {
  size_t unit = 0, middle = 0;
};
ColumnSteps column_steps_over_taller_rows(double shear) {
  TriMesh mesh = structured_grid(60, 16);
  auto height = [](int row) {  // 1 + 1.2·sin²(π(row − 4)/8) for rows 4 to 11, 1 outside
    const double s = row >= 4 && row < 12 ? std::sin(std::numbers::pi * (row - 4) / 8) : 0.0;
    return 1 + 1.2 * s * s;
  };
  for (Point3& p : mesh.vertices) {
    double y = 0;
    for (int row = 0; row < static_cast<int>(p.y()); ++row) y += height(row);
    p = Point3(p.x() + shear * y, y, 0);
  }
  DirectionGrid grid;
  grid.spec = {Point2(0, 0), Point2(60 + 30 * shear, 30), 2, 2};
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 2; ++i) {
      const double turn = 1.5 * i * std::numbers::pi / 180;
      grid.directions.emplace_back(std::cos(turn), std::sin(turn));
    }
  const Placed placed = placed_points(mesh, DirectionField::from_grid(grid, Averaging::kCross));
  EXPECT_FALSE(placed.on_a_quadtree);
  std::vector<Point2> all = placed.points;
  for (Index k : vertices_to_keep(mesh)) all.push_back(xy(mesh.vertices[k]));
  ColumnSteps out;
  for (const Point2& p : placed.points) {
    if (p.x() - shear * p.y() < 20 || p.x() - shear * p.y() > 40) continue;
    double nearest = std::numeric_limits<double>::infinity();  // the next point up its column
    for (const Point2& q : all)
      if (q.y() - p.y() > 0.1 && std::abs(q.x() - p.x()) < 0.3) nearest = std::min(nearest, q.y() - p.y());
    if (!std::isfinite(nearest)) continue;  // the top row
    ++out.middle;
    out.unit += nearest > 0.95 && nearest < 1.05;
  }
  return out;
}

// Where the target length grades and the field follows the boundary, a front keeps its step through a patch of the
// next quantized length: on the grid above unsheared, the bottom's and top's fronts step 1, as their seeds do, into
// the taller rows, and nine in ten of the middle third's points have the next point up their column 1 above them (the
// rest: the row where the two fronts meet). Stepped with the quantized length instead, the middle rows step √2 under
// the boundary's columns (cells 1 × √2): 200 of 340 at 1.
TEST(Remesh, AFrontKeepsItsStepThroughAPatchOfTheNextLength) {
  const ColumnSteps steps = column_steps_over_taller_rows(0);
  ASSERT_GT(steps.middle, 300u);
  EXPECT_GT(steps.unit, steps.middle * 9 / 10) << steps.unit << " of " << steps.middle;
}

// … but only where the field follows nearly all the boundary (9 in 10 of the kept vertices on kept edges seed fronts):
// sheared by 0.3 the grid's sides run 17° off the field, 118 of its 152 such vertices seed, and the fronts step the
// quantized length, √2 in the taller rows: fewer than three in four of the middle third's points step 1 up their
// column (160 of 235; with the fronts' own half instead of 9 in 10, 267 of 278).
TEST(Remesh, AFrontStepsTheQuantizedLengthWhereTheFieldLeavesPartOfTheBoundary) {
  const ColumnSteps steps = column_steps_over_taller_rows(0.3);
  ASSERT_GT(steps.middle, 150u) << steps.unit;
  EXPECT_LT(steps.unit, steps.middle * 3 / 4) << steps.unit << " of " << steps.middle;
}

// A structured mesh of the annulus between radii 5 and 5·outer about `centre`: 96 cells around and `rings` rings out,
// each ring's radius outer^(1/rings) times the last (1.116 for the default 3 and 10); the inner circle's vertex i at
// angle 2πi/96 plus shift(i).
template <typename Shift>
TriMesh structured_annulus(const Point2& centre, Shift shift, double outer = 3, int rings = 10) {
  const int around = 96;
  TriMesh mesh;
  for (int k = 0; k <= rings; ++k)
    for (int i = 0; i < around; ++i) {
      const double r = 5 * std::pow(outer, static_cast<double>(k) / rings);
      const double a = 2 * std::numbers::pi * i / around + (k == 0 ? shift(i) : 0.0);
      mesh.vertices.push_back({centre.x() + r * std::cos(a), centre.y() + r * std::sin(a), 0});
    }
  auto at = [&](int k, int i) { return static_cast<Index>(k * around + (i % around)); };
  for (int k = 0; k < rings; ++k)
    for (int i = 0; i < around; ++i) {
      mesh.triangles.push_back({at(k, i), at(k, i + 1), at(k + 1, i + 1)});
      mesh.triangles.push_back({at(k, i), at(k + 1, i + 1), at(k + 1, i)});
    }
  return mesh;
}

// A field circular about the centre of an annulus (structured_annulus, under a 400 × 400 grid of the field) whose
// inner circle's vertices are not evenly spaced (every other one turned by a third of the angle between them, so no
// circle of kept vertices sets the tree's cells): the placement (before its relaxation) puts the points at the corners
// of a quadtree in log r and θ about the centre, one square of side 2π over the box (log r from log 5, θ from −π) split
// to the length: nearly all of them on its dyadic lattice, log(r / 5) and θ + π multiples of 2π over 2^12 (to a
// thousandth of that). The fronts stepped from the two circles put almost none there.
TEST(Remesh, ACircularFieldAboutAHolePlacesALogPolarQuadtreesCorners) {
  const Point2 centre(20, 20);
  const TriMesh mesh =
      structured_annulus(centre, [](int i) { return i % 2 == 1 ? 2 * std::numbers::pi / 96 / 3 : 0.0; });
  const Placed placed = placed_points(mesh, testing::circular_field(centre, 400));
  EXPECT_TRUE(placed.on_a_quadtree);
  const size_t dyadic =
      on_dyadic_lattice(placed.points, 2 * std::numbers::pi / std::ldexp(1.0, 12), [&](const Point2& p) {
        const Point2 d = p - centre;
        return Point2(std::log(d.norm() / 5), std::atan2(d.y(), d.x()) + std::numbers::pi);
      });
  ASSERT_GT(placed.points.size(), 300u);
  EXPECT_GT(dyadic, placed.points.size() * 9 / 10) << dyadic << " of " << placed.points.size();
}

// … and where the inner circle's 96 vertices are evenly spaced, the tree's roots are 96 squares around, one at each of
// them (concentric_circle in point_placement.cpp): the first ring of points out from the circle, within one and a half
// of its angles 2π/96 in log r, is 96 points, one on each vertex's ray (to 1e-6 radians). Red with the single root of
// the test above: 25 points in that band, 12 of them on a vertex's ray.
TEST(Remesh, ACircularFieldAboutACircleOfEvenlySpacedVerticesPlacesTheTreesCornersOnTheirRays) {
  const Point2 centre(20, 20);
  const TriMesh mesh = structured_annulus(centre, [](int) { return 0.0; });
  const Placed placed = placed_points(mesh, testing::circular_field(centre, 400));
  EXPECT_TRUE(placed.on_a_quadtree);
  const double gap = 2 * std::numbers::pi / 96;
  size_t first_ring = 0, on_a_ray = 0;
  for (const Point2& p : placed.points) {
    const Point2 d = p - centre;
    if (std::log(d.norm() / 5) > 1.5 * gap) continue;
    ++first_ring;
    const double steps = (std::atan2(d.y(), d.x()) + std::numbers::pi) / gap;
    on_a_ray += std::abs(steps - std::round(steps)) * gap < 1e-6;
  }
  EXPECT_EQ(first_ring, 96u);
  EXPECT_EQ(on_a_ray, 96u);
}

// … but not where the circle's roots would be far finer than the domain needs: the annulus of the test above out to
// radius 5·10^4 in 50 rings (each 1.2 times the last, 4896 vertices; the field from its values at them), where 96
// roots around over log r's 9.2 would be 13,536, past 2 per input vertex (kMaxRootsPerVertex). The single root
// places the points: nearly all on its dyadic lattice (log(r / 5) and θ + π multiples of its side, 9.2, over 2^12),
// and fewer than 2 per input vertex. Red with the guard off: 9,408 points on the circle's roots, none on that lattice.
TEST(Remesh, ACircleOfVerticesFarFinerThanItsDomainKeepsTheSingleRoot) {
  const Point2 centre(0, 0);
  const TriMesh mesh = structured_annulus(
      centre, [](int) { return 0.0; }, 1e4, 50);
  std::vector<Point2> tangent;  // the circular field at each vertex, as kCross encodes it: (cos 4θ, sin 4θ)
  for (const Point3& p : mesh.vertices) {
    const double a = 4 * std::atan2(p.x(), -p.y());  // the angle of (−y, x)
    tangent.emplace_back(std::cos(a), std::sin(a));
  }
  const Placed placed = placed_points(mesh, DirectionField::from_vertex_values(mesh, tangent));
  EXPECT_TRUE(placed.on_a_quadtree);
  const double side = std::log(1e4) * (1 + 1e-9);  // the single root's, log r's extent (above θ's 2π)
  const size_t dyadic = on_dyadic_lattice(placed.points, side / std::ldexp(1.0, 12), [&](const Point2& p) {
    const Point2 d = p - centre;
    return Point2(std::log(d.norm() / 5), std::atan2(d.y(), d.x()) + std::numbers::pi);
  });
  ASSERT_GT(placed.points.size(), 1000u);
  EXPECT_LT(placed.points.size(), 2 * mesh.vertices.size());
  EXPECT_GT(dyadic, placed.points.size() * 9 / 10) << dyadic << " of " << placed.points.size();
}

// The same about a centre inside the domain, where the length does not vary: a grid of 20 × 20 unit squares over
// [10, 30]², a vertex at its centre (20, 20), under the circular field about it. Within 3 target lengths of the centre
// the field is not read and the tree places nothing (the fronts fill that core); beyond, nearly all placed points lie
// on the log-polar tree's dyadic lattice (its box from the nearest vertex outside the core, r = 3 at (23, 20) for a
// target length of 1), and no two points are nearer than a third of a cell. Red when the tree is not used (no point
// on the lattice).
TEST(Remesh, ACircularFieldAboutAPointInsideTheDomainPlacesALogPolarQuadtreesCornersAroundItsCore) {
  TriMesh mesh = structured_grid(20, 20);
  for (Point3& p : mesh.vertices) p += Point3(10, 10, 0);
  const Point2 centre(20, 20);
  const Placed placed = placed_points(mesh, testing::circular_field(centre, 400));
  EXPECT_TRUE(placed.on_a_quadtree);
  std::vector<Point2> beyond;
  for (const Point2& p : placed.points)
    if ((p - centre).norm() >= 3.5) beyond.push_back(p);
  const size_t dyadic = on_dyadic_lattice(beyond, 2 * std::numbers::pi / std::ldexp(1.0, 12), [&](const Point2& p) {
    const Point2 d = p - centre;
    return Point2(std::log(d.norm() / 3), std::atan2(d.y(), d.x()) + std::numbers::pi);
  });
  ASSERT_GT(beyond.size(), 200u);
  EXPECT_GT(dyadic, beyond.size() * 9 / 10) << dyadic << " of " << beyond.size();
  double nearest = std::numeric_limits<double>::infinity();
  for (size_t a = 0; a < placed.points.size(); ++a)
    for (size_t b = a + 1; b < placed.points.size(); ++b)
      nearest = std::min(nearest, (placed.points[a] - placed.points[b]).norm());
  EXPECT_GT(nearest, 1.0 / 3);
}

// … but not where the length varies (the grid whose columns widen 12 % each, under the circular field about its box's
// centre, which lies inside it): there the tree's balance refines across the grading, and the fronts place the points
// (point_placement.cpp, circular_centre: on the graded square at 1M the tree took more than the remesh's 3 s).
TEST(Remesh, ACircularFieldAboutAPointInsideAGradedDomainKeepsTheFronts) {
  TriMesh mesh = structured_grid(14, 14);
  for (Point3& p : mesh.vertices) p.x() = (std::pow(1.12, p.x()) - 1) / 0.12;
  const Point2 centre((std::pow(1.12, 14) - 1) / 0.12 / 2, 7);
  const Placed placed = placed_points(mesh, testing::circular_field(centre, 400));
  EXPECT_FALSE(placed.on_a_quadtree);
  EXPECT_GT(placed.points.size(), 100u);
}

// The placement's points of `mesh` under `field` before and after relax() on the Delaunay triangulation of the kept
// vertices and them (the mesh a convex square: that triangulation has the boundary's edges), and whether a quadtree
// placed them.
struct RelaxedPlacement {
  std::vector<Point2> before, after;
  bool on_a_quadtree = false;
};
RelaxedPlacement relaxed_placement(const TriMesh& mesh, const DirectionField& field) {
  Placing placing(mesh, field);
  RelaxedPlacement r;
  EXPECT_TRUE(placing.placement.place());
  r.on_a_quadtree = placing.placement.on_a_quadtree();
  const auto placed = placing.placement.points();
  r.before.assign(placed.begin(), placed.end());
  std::vector<Point2> points;
  for (Index k : placing.kept) points.push_back(xy(mesh.vertices[k]));
  points.insert(points.end(), r.before.begin(), r.before.end());
  detail::Triangulation cdt;
  EXPECT_TRUE(detail::constrained_delaunay(points, {}, nullptr, cdt).is_ok());
  EXPECT_TRUE(placing.placement.relax(cdt.triangles));
  const auto relaxed = placing.placement.points();
  r.after.assign(relaxed.begin(), relaxed.end());
  return r;
}

// The placement's relaxation on the triangulation (relax()) moves a point only where its move is more than a
// ten-thousandth of its spacing, and after the first pass only where it or a neighbour moved in the pass before: on a
// 40 × 40 grid of squares 0.1 wide under a field at 0° (the fronts step from its sides, 0.1 at a time: their lattice
// is the field's to within rounding), every point keeps its bits. Red when every point is moved by its pass (the
// targets, stepped back from the neighbours, differ from the points by rounding: 30 of the 1521 then keep theirs).
TEST(Remesh, TheRelaxationLeavesTheLatticeWhereNoNeighbourMoves) {
  TriMesh mesh = structured_grid(40, 40);
  for (Point3& p : mesh.vertices) p *= 0.1;
  const RelaxedPlacement r = relaxed_placement(mesh, uniform_field(0));
  EXPECT_FALSE(r.on_a_quadtree);
  ASSERT_GT(r.before.size(), 1000u);
  ASSERT_EQ(r.after.size(), r.before.size());
  size_t kept_bits = 0;
  for (size_t i = 0; i < r.before.size(); ++i)
    kept_bits += std::bit_cast<uint64_t>(r.before[i].x()) == std::bit_cast<uint64_t>(r.after[i].x()) &&
                 std::bit_cast<uint64_t>(r.before[i].y()) == std::bit_cast<uint64_t>(r.after[i].y());
  EXPECT_EQ(kept_bits, r.before.size());
}

// … and holds a quadtree's corners beyond two edges of every point the tree did not place (the kept boundary, the
// fronts' few points beside it), where the length is near-uniform: on a 40 × 40 grid of unit squares under a field at
// 30° (a quadtree's corners, its leaves 1 wide), the corners more than 4.5 from the boundary (beyond 1.5, where the
// fronts' points are, and two edges of up to √2) keep their bits, while within 2 of it over a quarter move. Red when
// the tree's corners are relaxed throughout (those 4.5 to 14 from the boundary then move: the boundary layer's pull
// reaches them within the 8 passes).
TEST(Remesh, TheRelaxationHoldsTheTreesCornersAwayFromThePointsItDidNotPlace) {
  const int n = 40;
  const RelaxedPlacement r = relaxed_placement(structured_grid(n, n), uniform_field(30));
  ASSERT_TRUE(r.on_a_quadtree);
  auto bits = [](const Point2& p) { return std::pair(std::bit_cast<uint64_t>(p.x()), std::bit_cast<uint64_t>(p.y())); };
  std::set<std::pair<uint64_t, uint64_t>> was;
  for (const Point2& p : r.before) was.insert(bits(p));
  size_t inside = 0, inside_kept = 0, outside = 0, outside_moved = 0;
  for (const Point2& p : r.after) {
    const double from_boundary = std::min({p.x(), p.y(), n - p.x(), n - p.y()});
    const bool kept_bits = was.count(bits(p)) > 0;
    if (from_boundary > 4.5) ++inside, inside_kept += kept_bits;
    if (from_boundary < 2) ++outside, outside_moved += !kept_bits;
  }
  ASSERT_GT(inside, 800u);
  EXPECT_EQ(inside_kept, inside);
  EXPECT_GT(outside_moved, outside / 4) << outside_moved << " of " << outside;
}

// A field at 30° on a square whose sides it does not follow: a quadtree's corners in the field's frame, so away from
// the boundary the points are the nodes of one lattice of unit spacing turned 30°, every node there present: the
// placement's points, before the relaxation on the quads. (The placement's own relaxation on the triangulation moves
// the points near the boundary and holds the tree's corners two edges further in: the margin of 11 is well beyond.)
TEST(Remesh, UniformFieldAtThirtyDegreesGivesATurnedLatticeAwayFromTheBoundary) {
  const int n = 40;
  const TriMesh mesh = structured_grid(n, n);
  const DirectionField field = uniform_field(30);
  const Remeshed r = remesh(mesh, field, nullptr, /*relax_on_quads=*/false);
  ASSERT_TRUE(r.status.is_ok()) << r.status.message();
  const size_t kept = 4 * n;
  const double angle = 30 * std::numbers::pi / 180;
  const Point2 u(std::cos(angle), std::sin(angle)), v(-u.y(), u.x());
  const double margin = 11;
  auto deep = [&](const Point2& p) { return p.minCoeff() >= margin && p.maxCoeff() <= n - margin; };
  // The lattice's origin: any deep point (the lattice is the same from each of its nodes).
  Point2 origin = Point2::Constant(std::nan(""));
  std::set<std::pair<long, long>> nodes;
  for (size_t k = kept; k < r.out.vertices.size(); ++k) {
    const Point2 p = xy(r.out.vertices[k]);
    if (!deep(p)) continue;
    if (std::isnan(origin.x())) origin = p;
    const double a = (p - origin).dot(u), b = (p - origin).dot(v);
    ASSERT_NEAR(a, std::round(a), 1e-6) << p.transpose();
    ASSERT_NEAR(b, std::round(b), 1e-6) << p.transpose();
    nodes.insert({std::lround(a), std::lround(b)});
  }
  ASSERT_FALSE(std::isnan(origin.x()));
  size_t expected = 0;
  for (long a = -2 * n; a <= 2 * n; ++a)
    for (long b = -2 * n; b <= 2 * n; ++b) {
      const Point2 p = origin + a * u + b * v;
      if (deep(p) && std::min({p.x() - margin, p.y() - margin, n - margin - p.x(), n - margin - p.y()}) > 1e-6) {
        ++expected;
        EXPECT_TRUE(nodes.count({a, b})) << "no point at " << p.transpose();
      }
    }
  EXPECT_GT(expected, 300u);
}

// On a grid of unit squares the target length is 1 everywhere: no new point comes nearer to the boundary than its
// clearance (half the length where the field runs along the sides, at 0°; 0.5 − 0.2·(θ − 10°)/35° of it at θ = 12°
// and 30°: SegmentClearance below), nor (in the field's L∞ metric) than 0.35 of it to another point (a seam
// template's spacing; the lattice's own points keep 0.5 after the relaxation), the templates' points too (at 30° and
// 12° greedy leaves triangles in the strip beside the boundary, where they go): the placement's points, before the
// relaxation on the quads (which keeps only the triangles valid).
TEST(Remesh, NewPointsKeepTheirClearanceFromTheBoundaryAndAThirdFromEachOther) {
  const int n = 20;
  const TriMesh mesh = structured_grid(n, n);
  for (double degrees : {30.0, 0.0, 12.0}) {
    SCOPED_TRACE(degrees);
    const DirectionField field = uniform_field(degrees);
    const Remeshed r = remesh(mesh, field, nullptr, /*relax_on_quads=*/false);
    ASSERT_TRUE(r.status.is_ok()) << r.status.message();
    const double angle = degrees * std::numbers::pi / 180;
    const Point2 u(std::cos(angle), std::sin(angle)), v(-u.y(), u.x());
    const double clearance = degrees > 10 ? 0.5 - 0.2 * (degrees - 10) / 35 : 0.5;
    const size_t kept = 4 * n;
    ASSERT_GT(r.out.vertices.size(), kept + 200);
    for (size_t a = kept; a < r.out.vertices.size(); ++a) {
      const Point2 p = xy(r.out.vertices[a]);
      EXPECT_GE(std::min({p.x(), p.y(), n - p.x(), n - p.y()}), clearance - 1e-12) << p.transpose();
      for (size_t b = kept; b < a; ++b) {
        const Point2 d = xy(r.out.vertices[b]) - p;
        ASSERT_GE(std::max(std::abs(d.dot(u)), std::abs(d.dot(v))), 0.35 - 1e-12) << a << " " << b;
      }
    }
  }
}

// A segment's clearance, by hand: half the length within 10° of the field's cross (either arm, either way along the
// segment, at any length), then linear in the angle to 0.3 at 45°.
TEST(SegmentClearance, IsHalfAlongTheFieldAndFallsToThreeTenthsAt45Degrees) {
  auto at = [](double degrees) {
    return Point2(std::cos(degrees * std::numbers::pi / 180), std::sin(degrees * std::numbers::pi / 180));
  };
  const Point2 u = at(20);  // the field's arm
  for (const auto& [off, expected] : std::vector<std::pair<double, double>>{
           {0, 0.5}, {5, 0.5}, {10, 0.5}, {27.5, 0.4}, {45, 0.3}, {62.5, 0.4}, {85, 0.5}, {90, 0.5}, {135, 0.3}}) {
    SCOPED_TRACE(off);
    for (double length : {0.1, 3.0})
      for (double sign : {1.0, -1.0})
        EXPECT_NEAR(detail::segment_clearance(sign * length * at(20 + off), u), expected, 1e-12);
  }
}

// Where the field crosses a wall, lattice points come nearer to it than half the length, down to the oblique
// clearance. The grid of unit squares cut at their centres has legs of √½ (the length everywhere) and a boundary
// spacing of 1, so the kept vertices leave room by the wall. At 30° the nearest new point lies within
// [0.5 − 0.2·20/35, 0.5) of the length from a side (a clearance of half the length would keep every point at least
// half of it away); under a field along the sides every point keeps half the boundary's spacing (the length there).
TEST(Remesh, LatticePointsComeNearerToAWallTheFieldCrosses) {
  const int n = 12;
  const TriMesh mesh = centre_cut_grid(n);
  const size_t kept = 4 * n;
  auto nearest = [&](const Remeshed& r) {
    double d = std::numeric_limits<double>::infinity();
    for (size_t a = kept; a < r.out.vertices.size(); ++a) {
      const Point2 p = xy(r.out.vertices[a]);
      d = std::min({d, p.x(), p.y(), n - p.x(), n - p.y()});
    }
    return d;
  };
  const double h = std::sqrt(0.5);
  const Remeshed across = remesh(mesh, uniform_field(30), nullptr, /*relax_on_quads=*/false);
  ASSERT_TRUE(across.status.is_ok()) << across.status.message();
  EXPECT_GE(nearest(across), (0.5 - 0.2 * 20 / 35) * h - 1e-12);
  EXPECT_LT(nearest(across), 0.5 * h);
  const Remeshed along = remesh(mesh, uniform_field(0), nullptr, /*relax_on_quads=*/false);
  ASSERT_TRUE(along.status.is_ok()) << along.status.message();
  EXPECT_GE(nearest(along), 0.5 - 1e-12);
}

// The clearance bounds the points from below too. The centre-cut grid with every other boundary vertex taken out
// (a boundary spacing of 2 against legs of √½ inside, triangulated again) leaves the lattice room by the walls
// between the kept vertices. Under fields that cross the sides at 12° to 45° no new point comes nearer to a side
// than that angle's clearance (0.5 − 0.2·(θ − 10°)/35°) times the least target length at any vertex (each point's
// own length is an average of the vertices').
TEST(Remesh, NoNewPointComesNearerToAWallThanItsClearance) {
  const int n = 12;
  const TriMesh grid = centre_cut_grid(n);
  std::vector<Point2> points;
  for (const Point3& p : grid.vertices) {
    const bool on_side = p.x() == 0 || p.y() == 0 || p.x() == n || p.y() == n;
    if (!on_side || (static_cast<int>(p.x()) % 2 == 0 && static_cast<int>(p.y()) % 2 == 0)) points.push_back(xy(p));
  }
  std::vector<Index> ring;  // the boundary counter-clockwise from (0, 0)
  auto boundary_index = [&](double x, double y) {
    for (size_t k = 0; k < points.size(); ++k)
      if (points[k].x() == x && points[k].y() == y) return static_cast<Index>(k);
    return Index{0};
  };
  for (int i = 0; i < n; i += 2) ring.push_back(boundary_index(i, 0));
  for (int j = 0; j < n; j += 2) ring.push_back(boundary_index(n, j));
  for (int i = n; i > 0; i -= 2) ring.push_back(boundary_index(i, n));
  for (int j = n; j > 0; j -= 2) ring.push_back(boundary_index(0, j));
  std::vector<std::array<Index, 2>> segments;
  for (size_t k = 0; k < ring.size(); ++k) segments.push_back({ring[k], ring[(k + 1) % ring.size()]});
  detail::Triangulation cdt;
  ASSERT_TRUE(detail::constrained_delaunay(points, segments, nullptr, cdt).is_ok());
  TriMesh mesh;
  for (const Point2& p : points) mesh.vertices.emplace_back(p.x(), p.y(), 0);
  mesh.triangles = cdt.triangles;
  const std::vector<double> lengths = detail::vertex_target_lengths(mesh);
  const double least = *std::min_element(lengths.begin(), lengths.end());
  for (double degrees : {12.0, 30.0, 45.0}) {
    SCOPED_TRACE(degrees);
    const Remeshed r = remesh(mesh, uniform_field(degrees), nullptr, /*relax_on_quads=*/false);
    ASSERT_TRUE(r.status.is_ok()) << r.status.message();
    const double bound = (0.5 - 0.2 * (degrees - 10) / 35) * least;
    double nearest = std::numeric_limits<double>::infinity();
    for (size_t a = ring.size(); a < r.out.vertices.size(); ++a) {
      const Point2 p = xy(r.out.vertices[a]);
      nearest = std::min({nearest, p.x(), p.y(), n - p.x(), n - p.y()});
    }
    EXPECT_GE(nearest, bound - 1e-12);
  }
}

// The seam templates' polygon (counter-clockwise corners) with the template's points inside, triangulated (every
// side of the polygon a segment) and paired by greedy at a = 0.5 with the field at 0°: the quads, each as the set
// of its corners (polygon corners 0.., the points after them), and how many triangles were left.
std::pair<std::set<std::set<Index>>, size_t> template_quads(std::vector<Point2> points, size_t corners) {
  std::vector<std::array<Index, 2>> sides;
  for (size_t k = 0; k < corners; ++k) sides.push_back({static_cast<Index>(k), static_cast<Index>((k + 1) % corners)});
  detail::Triangulation cdt;
  EXPECT_TRUE(detail::constrained_delaunay(points, sides, nullptr, cdt).is_ok());
  TriMesh mesh;
  for (const Point2& p : points) mesh.vertices.emplace_back(p.x(), p.y(), 0);
  mesh.triangles = cdt.triangles;
  const TriAdjacency adjacency = build_adjacency(mesh);
  const DirectionField field = uniform_field(0);
  std::vector<Candidate> candidates;
  EXPECT_TRUE(score_candidates(mesh, adjacency, FieldView(field), 0.5, candidates));
  sort_candidates(candidates);
  const Pairing pairing = pair_greedy(mesh.triangles.size(), candidates);
  std::set<std::set<Index>> quads;
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const int32_t m = pairing.mate[t];
    if (m == kNone || static_cast<size_t>(m) < t) continue;
    std::set<Index> quad(mesh.triangles[t].begin(), mesh.triangles[t].end());
    quad.insert(mesh.triangles[static_cast<size_t>(m)].begin(), mesh.triangles[static_cast<size_t>(m)].end());
    quads.insert(quad);
  }
  return {quads, mesh.triangles.size() - 2 * pairing.pairs};
}

// The 1:3 template (a coarse side of 3 facing three fine sides of 1, two units apart): its points lie halfway from
// the middles of the leftovers' sides to the quad's centre, (1, 1) and (2, 1) here, and the hexagon with them
// triangulates into triangles that greedy pairs into the template's four quads, none left.
TEST(SeamTemplates, OneToThreeTurnsTheHexagonIntoFourQuads) {
  // Corners 0..5: A (0,0), B (3,0), then the fine row from the right, T3 (3,2) .. T0 (0,2).
  std::vector<Point2> points = {{0, 0}, {3, 0}, {3, 2}, {2, 2}, {1, 2}, {0, 2}};
  // The quad A B T2 T1 between leftovers (A, T1, T0) and (B, T3, T2): corners from T1, so that the leftovers lie
  // across its sides (T1, A) and (B, T2).
  const std::array<Point2, 2> c = detail::one_to_three_points({points[4], points[0], points[1], points[3]});
  EXPECT_NEAR((c[0] - Point2(1, 1)).norm(), 0, 1e-15) << c[0].transpose();
  EXPECT_NEAR((c[1] - Point2(2, 1)).norm(), 0, 1e-15) << c[1].transpose();
  points.insert(points.end(), c.begin(), c.end());  // c1 = 6, c2 = 7
  const auto [quads, left] = template_quads(points, 6);
  EXPECT_EQ(left, 0u);
  const std::set<std::set<Index>> expected = {{0, 6, 4, 5}, {6, 7, 3, 4}, {7, 1, 2, 3}, {0, 1, 7, 6}};
  EXPECT_EQ(quads, expected);
}

// The 2:4 template (two coarse cells 1 x 1.5 facing four fine sides of 0.75 that hang on them): each pentagon's
// point lies halfway between its hanging vertex and the middle of the side opposite it, (-0.5, 0.75) and
// (-0.5, 2.25), and with the middle of the shared side (-0.5, 1.5) the octagon triangulates into triangles that greedy
// pairs into the template's six quads, none left. A pentagon that bends everywhere (regular) has no hanging vertex.
TEST(SeamTemplates, TwoToFourTurnsTheOctagonIntoSixQuads) {
  // Corners 0..7: B0 (-1,0), the fine row T0 (0,0) .. T4 (0,3), then B2 (-1,3), B1 (-1,1.5).
  std::vector<Point2> points = {{-1, 0}, {0, 0}, {0, 0.75}, {0, 1.5}, {0, 2.25}, {0, 3}, {-1, 3}, {-1, 1.5}};
  // The pentagons from the shared side (T2, B1) and (B1, T2), counter-clockwise.
  const std::optional<Point2> low =
      detail::two_to_four_point({points[3], points[7], points[0], points[1], points[2]}, 135);
  const std::optional<Point2> high =
      detail::two_to_four_point({points[7], points[3], points[4], points[5], points[6]}, 135);
  ASSERT_TRUE(low && high);
  EXPECT_NEAR((*low - Point2(-0.5, 0.75)).norm(), 0, 1e-15) << low->transpose();
  EXPECT_NEAR((*high - Point2(-0.5, 2.25)).norm(), 0, 1e-15) << high->transpose();
  points.insert(points.end(), {*low, *high, 0.5 * (points[3] + points[7])});  // c0 = 8, c2 = 9, c1 = 10
  const auto [quads, left] = template_quads(points, 8);
  EXPECT_EQ(left, 0u);
  const std::set<std::set<Index>> expected = {{0, 1, 2, 8}, {8, 2, 3, 10}, {10, 3, 4, 9},
                                              {9, 4, 5, 6}, {0, 8, 10, 7}, {7, 10, 9, 6}};
  EXPECT_EQ(quads, expected);

  std::array<Point2, 5> regular;
  for (int k = 0; k < 5; ++k)
    regular[k] = Point2(std::cos(0.4 * std::numbers::pi * k), std::sin(0.4 * std::numbers::pi * k));
  EXPECT_FALSE(detail::two_to_four_point(regular, 135));
}

// A domain of two parts, apart: no front from one reaches the other, yet both get their lattice (0°: the grids'
// interior vertices, 7·5 in the unit grid and 4·6 in the grid of half units).
TEST(Remesh, EveryPartOfTheDomainGetsItsPoints) {
  const TriMesh mesh = two_parts();
  const DirectionField field = uniform_field(0);
  const Remeshed r = remesh(mesh, field);
  ASSERT_TRUE(r.status.is_ok()) << r.status.message();
  const size_t kept = vertices_to_keep(mesh).size();
  size_t first = 0, second = 0;
  for (size_t v = kept; v < r.out.vertices.size(); ++v) ++(r.out.vertices[v].x() < 10 ? first : second);
  EXPECT_EQ(first, 7u * 5u);
  EXPECT_EQ(second, 4u * 6u);
}

// Two squares whose corners meet at (1, 1) as two vertices: a triangulation cannot hold both; the error names them.
TEST(Remesh, RefusesABoundaryThatTouchesItself) {
  TriMesh mesh;
  mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {1, 1, 0}, {2, 1, 0}, {2, 2, 0}, {1, 2, 0}};
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}, {4, 5, 6}, {4, 6, 7}};
  const DirectionField field = uniform_field(0);
  const Remeshed r = remesh(mesh, field);
  EXPECT_EQ(r.status.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(r.status.message().find("boundary vertices 2 and 4 are at the same point"), std::string::npos)
      << r.status.message();
}

TEST(Remesh, RefusesASurface) {
  TriMesh mesh = structured_grid(4, 4);
  mesh.vertices[7].z() = 0.5;
  const DirectionField field = uniform_field(0);
  const Remeshed r = remesh(mesh, field);
  EXPECT_EQ(r.status.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(r.status.message().find("retriangulate remesh: planar meshes only"), std::string::npos)
      << r.status.message();
}

TEST(Remesh, StopsWhenCancelled) {
  const TriMesh mesh = structured_grid(200, 200);
  const DirectionField field = uniform_field(30);
  std::atomic<int> asked{0};
  RunControl control;
  control.cancelled = [&] {
    ++asked;
    return true;
  };
  const Remeshed r = remesh(mesh, field, &control);
  EXPECT_EQ(r.status.code(), StatusCode::kCancelled) << r.status.message();
  EXPECT_GT(asked.load(), 0);
}

TEST(Remesh, IsTheSameForAnyThreadCount) {
  const TriMesh mesh = testing::perturbed_grid(200, 190, 0.2, 7);  // over 32768 new points: relax() runs in 2 blocks
  const DirectionField field = uniform_field(20);
  std::vector<TriMesh> outs;
  for (int threads : {1, 2, 3}) {
    RetriangulationContext context;
    context.threads = threads;
    TriMesh out;
    RetriangulationStats stats;
    ASSERT_TRUE(remesh_along_field(mesh, build_adjacency(mesh), field, context, out, stats).is_ok());
    ASSERT_GT(stats.vertices_added, 32768u);
    outs.push_back(std::move(out));
  }
  for (size_t k = 1; k < outs.size(); ++k) {
    ASSERT_EQ(outs[k].vertices.size(), outs[0].vertices.size());
    for (size_t v = 0; v < outs[0].vertices.size(); ++v)
      ASSERT_TRUE(same_bits(outs[k].vertices[v], outs[0].vertices[v]));
    EXPECT_EQ(outs[k].triangles, outs[0].triangles);
  }
}

TEST(Remesh, ReportsItsProgressAsTheRetriangulateStage) {
  const TriMesh mesh = structured_grid(200, 200);
  const DirectionField field = uniform_field(30);
  std::vector<std::pair<Stage, double>> reports;
  RunControl control;
  control.progress = [&](Stage stage, double fraction) { reports.emplace_back(stage, fraction); };
  const Remeshed r = remesh(mesh, field, &control);
  ASSERT_TRUE(r.status.is_ok()) << r.status.message();
  ASSERT_FALSE(reports.empty());
  for (size_t k = 0; k < reports.size(); ++k) {
    EXPECT_EQ(reports[k].first, Stage::kRetriangulate);
    EXPECT_GE(reports[k].second, k == 0 ? 0.0 : reports[k - 1].second);
    EXPECT_LE(reports[k].second, 1.0);
  }
}

// ---------------------------------------------------------------------------------------------------------------
// The relaxation on the quads (relax_on_quads)

// `mesh` with its vertices renumbered: `first` (in that order), then the others in their order.
TriMesh with_vertices_first(const TriMesh& mesh, const std::vector<Index>& first) {
  std::vector<Index> order(first);
  std::vector<uint8_t> taken(mesh.vertices.size(), 0);
  for (Index v : first) taken[v] = 1;
  for (size_t v = 0; v < mesh.vertices.size(); ++v)
    if (!taken[v]) order.push_back(static_cast<Index>(v));
  std::vector<Index> renumbered(mesh.vertices.size());
  TriMesh out;
  for (size_t k = 0; k < order.size(); ++k) {
    renumbered[order[k]] = static_cast<Index>(k);
    out.vertices.push_back(mesh.vertices[order[k]]);
  }
  for (const auto& t : mesh.triangles) out.triangles.push_back({renumbered[t[0]], renumbered[t[1]], renumbered[t[2]]});
  return out;
}

// A grid of n × n unit squares cut by diagonals, its boundary vertices first (then `held`, grid vertex (i, j) at
// j·(n + 1) + i, if any), paired by greedy at a = 0.5 with the field at 0° into its n² squares.
struct PairedGrid {
  TriMesh mesh;
  QuadMesh paired;
  size_t first_free = 0;
};

PairedGrid paired_grid(int n, std::vector<Index> held = {}) {
  const TriMesh grid = structured_grid(n, n);
  std::vector<Index> first;
  for (size_t v = 0; v < grid.vertices.size(); ++v) {
    const Point3& p = grid.vertices[v];
    if (p.x() == 0 || p.y() == 0 || p.x() == n || p.y() == n) first.push_back(static_cast<Index>(v));
  }
  first.insert(first.end(), held.begin(), held.end());
  PairedGrid g;
  g.mesh = with_vertices_first(grid, first);
  g.first_free = first.size();
  const TriAdjacency adjacency = build_adjacency(g.mesh);
  const DirectionField field = uniform_field(0);
  std::vector<Candidate> candidates;
  EXPECT_TRUE(score_candidates(g.mesh, adjacency, FieldView(field), 0.5, candidates));
  sort_candidates(candidates);
  const Pairing pairing = pair_greedy(g.mesh.triangles.size(), candidates);
  EXPECT_EQ(pairing.pairs, static_cast<size_t>(n * n));
  g.paired = assemble(g.mesh, adjacency, pairing);
  return g;
}

// Every triangle counter-clockwise and far from collinear by the relaxation's own bound (|2·area| > 1e-6 · longest
// side²), computed here.
void expect_valid_triangles(const TriMesh& mesh) {
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto [a, b, c] = corners(mesh.vertices, mesh.triangles[t]);
    const double longest2 = std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
    EXPECT_GT(cross(b - a, c - a), 1e-6 * longest2) << "triangle " << t;
  }
}

// One interior point of the square lattice moved off its node by (0.3, −0.2): its quads' other corners put it back
// on its node, as does the mean of its neighbours, and the neighbours it pulled along in the first pass come back in
// the next ones: after five passes every point within 0.05 of its node (0.025 at most when written). Red when the
// relaxation does nothing (the point stays 0.36 away).
TEST(RelaxOnQuads, MovesADisplacedLatticePointBackToItsNode) {
  const int n = 6;
  PairedGrid g = paired_grid(n);
  std::vector<Point2> node(g.mesh.vertices.size());
  for (size_t v = 0; v < node.size(); ++v) node[v] = xy(g.mesh.vertices[v]);
  size_t moved = g.first_free;
  while (node[moved] != Point2(3, 3)) ++moved;
  g.mesh.vertices[moved] += Point3(0.3, -0.2, 0);
  const std::vector<Point2> direction(g.mesh.vertices.size(), Point2::UnitX());
  EXPECT_GT(detail::relax_on_quads(g.mesh, g.first_free, g.paired, direction, 5, 1), 0u);
  for (size_t v = 0; v < node.size(); ++v)
    EXPECT_LT((xy(g.mesh.vertices[v]) - node[v]).norm(), 0.05) << v << ": " << g.mesh.vertices[v].transpose();
  expect_valid_triangles(g.mesh);
}

// The vertices before first_free never move, not a bit: here the displaced point is among them, and stays displaced
// (while the relaxation moves the others: bit-for-bit compared with where they were).
TEST(RelaxOnQuads, NeverMovesAVertexBeforeTheFirstFreeOne) {
  const int n = 6;
  PairedGrid g = paired_grid(n, {3 * (n + 1) + 3});  // grid vertex (3, 3) held
  g.mesh.vertices[g.first_free - 1] += Point3(0.3, -0.2, 0);
  const std::vector<Point3> before = g.mesh.vertices;
  const std::vector<Point2> direction(g.mesh.vertices.size(), Point2::UnitX());
  EXPECT_GT(detail::relax_on_quads(g.mesh, g.first_free, g.paired, direction, 5, 1), 0u);
  for (size_t v = 0; v < g.first_free; ++v) EXPECT_TRUE(same_bits(g.mesh.vertices[v], before[v])) << v;
  size_t moved = 0;
  for (size_t v = g.first_free; v < before.size(); ++v) moved += !same_bits(g.mesh.vertices[v], before[v]);
  EXPECT_GT(moved, 0u);
  expect_valid_triangles(g.mesh);
}

// A free point p in the corner square of an L (the fan of its triangles to the L's six corners, all held, left as
// triangles): the mean of its neighbours, (11/3, 11/3), lies in the L's notch, outside the domain, and so do the half
// and the quarter of the way there; each would turn triangles clockwise. The point stays, every triangle valid.
TEST(RelaxOnQuads, MakesNoMoveThatInvertsATriangle) {
  TriMesh mesh;
  mesh.vertices = {{0, 0, 0}, {10, 0, 0}, {10, 1, 0}, {1, 1, 0}, {1, 10, 0}, {0, 10, 0}, {0.5, 0.5, 0}};
  for (Index k = 0; k < 6; ++k) mesh.triangles.push_back({k, static_cast<Index>((k + 1) % 6), 6});
  expect_valid_triangles(mesh);
  QuadMesh paired;  // no quads: every triangle left over
  paired.triangles = mesh.triangles;
  const std::vector<Point2> direction(mesh.vertices.size(), Point2::UnitX());
  EXPECT_EQ(detail::relax_on_quads(mesh, 6, paired, direction, 5, 1), 0u);
  EXPECT_EQ(mesh.vertices[6], Point3(0.5, 0.5, 0));
  expect_valid_triangles(mesh);
  // The same fan in an L whose arms are 3 wide: the quarter step, (1.29, 1.29), lies inside: it is made.
  mesh.vertices = {{0, 0, 0}, {10, 0, 0}, {10, 3, 0}, {3, 3, 0}, {3, 10, 0}, {0, 10, 0}, {0.5, 0.5, 0}};
  expect_valid_triangles(mesh);
  EXPECT_EQ(detail::relax_on_quads(mesh, 6, paired, direction, 1, 1), 1u);
  EXPECT_NE(mesh.vertices[6], Point3(0.5, 0.5, 0));
  expect_valid_triangles(mesh);
}

// Remesh's search's score of a quad, (1 − a)·e_g + a·e_d with its a, computed here from eq. 6 and eq. 7.
double remesh_search_score(const Quad& at, const Point2& arm) {
  const double a = detail::kRemeshDescent.field_weight;
  return (1 - a) * geometric_irregularity(at) + a * directionality_error(at, arm);
}

// Over the quads of `g.paired` at g.mesh's positions, with the field at 0°: the summed remesh_search_score and the
// largest e_g.
std::pair<double, double> summed_score_and_worst(const PairedGrid& g) {
  double sum = 0, worst = 0;
  for (const auto& q : g.paired.quads) {
    const Quad at = corners(g.mesh.vertices, q);
    const double e_g = geometric_irregularity(at);
    sum += remesh_search_score(at, Point2::UnitX());
    worst = std::max(worst, e_g);
  }
  return {sum, worst};
}

// One interior point of the square lattice moved off its node by (0.4, −0.3), so far that its quads are far from
// square (e_g above 0.3; checked): the search moves it back toward its node (0.5 away before, under 0.25 after) until
// none of the quads is far from square (their worst e_g under 0.3), lowers the summed score of all the quads, and
// turns no triangle. Its neighbours on those quads are searched from too (some first, in the classes' order: they step
// toward it, and back while their quads are far from square; within 0.15 of their nodes), every other point stays
// where it is, bit for bit. Red when the search does nothing.
TEST(DescendOnQuads, MovesAPointThatMakesItsQuadsFarFromSquareBackTowardItsNode) {
  PairedGrid g = paired_grid(6);
  size_t moved = g.first_free;
  while (xy(g.mesh.vertices[moved]) != Point2(3, 3)) ++moved;
  std::vector<Point2> node(g.mesh.vertices.size());
  for (size_t v = 0; v < node.size(); ++v) node[v] = xy(g.mesh.vertices[v]);
  g.mesh.vertices[moved] += Point3(0.4, -0.3, 0);
  const auto [sum_before, worst_before] = summed_score_and_worst(g);
  ASSERT_GT(worst_before, 0.3);
  const std::vector<Point3> before = g.mesh.vertices;
  const std::vector<Point2> direction(g.mesh.vertices.size(), Point2::UnitX());
  EXPECT_GE(detail::descend_on_quads(g.mesh, g.first_free, g.paired, direction, 1), 1u);
  for (size_t v = 0; v < node.size(); ++v) {
    EXPECT_LT((xy(g.mesh.vertices[v]) - node[v]).norm(), v == moved ? 0.25 : 0.15) << v;
    const bool on_its_quads = (node[v] - Point2(3, 3)).lpNorm<Eigen::Infinity>() <= 1;
    if (!on_its_quads) {
      EXPECT_TRUE(same_bits(g.mesh.vertices[v], before[v])) << v;
    }
  }
  const auto [sum_after, worst_after] = summed_score_and_worst(g);
  EXPECT_LT(sum_after, sum_before);
  EXPECT_LT(worst_after, 0.3);
  expect_valid_triangles(g.mesh);
}

// The same point moved by only (0.05, 0): its quads stay near square (e_g below the search's threshold; checked), so
// nothing moves, not a bit. Red when every point is searched from.
TEST(DescendOnQuads, LeavesAPointWhoseQuadsAreNearSquare) {
  PairedGrid g = paired_grid(6);
  size_t moved = g.first_free;
  while (xy(g.mesh.vertices[moved]) != Point2(3, 3)) ++moved;
  g.mesh.vertices[moved] += Point3(0.05, 0, 0);
  ASSERT_LT(summed_score_and_worst(g).second, detail::kRemeshDescent.shape_above);
  const std::vector<Point3> before = g.mesh.vertices;
  const std::vector<Point2> direction(g.mesh.vertices.size(), Point2::UnitX());
  EXPECT_EQ(detail::descend_on_quads(g.mesh, g.first_free, g.paired, direction, 1), 0u);
  for (size_t v = 0; v < before.size(); ++v) EXPECT_TRUE(same_bits(g.mesh.vertices[v], before[v])) << v;
}

// On each planar fixture under a field at 30°, the quads the pipeline's pairing (greedy, then repair) makes of the
// placed points, relaxed on them (relax_on_quads), as remesh does: the search lowers their summed score and raises
// their worst e_g to no more than max(as it was, the search's ceiling), every triangle stays counter-clockwise, the
// kept vertices stay where they are, bit for bit. Red when steps are taken whether or not they lower the star's score,
// or when a step may raise the worst e_g of its star without the ceiling.
TEST(DescendOnQuads, LowersTheSummedScoreWithoutWorseningTheWorstQuad) {
  const DirectionField field = uniform_field(30);
  const Point2 arm(std::cos(std::numbers::pi / 6), std::sin(std::numbers::pi / 6));
  for (const testing::NamedMesh& m : planar_meshes()) {
    SCOPED_TRACE(m.name);
    Remeshed r = remesh(m.mesh, field, nullptr, /*relax_on_quads=*/false);
    ASSERT_TRUE(r.status.is_ok());
    const size_t first_free = r.out.vertices.size() - r.stats.vertices_added;
    const TriAdjacency adjacency = build_adjacency(r.out);
    std::vector<Candidate> candidates;
    ASSERT_TRUE(score_candidates(r.out, adjacency, FieldView(field), 0.5, candidates));
    sort_candidates(candidates);
    const Pairing pairing =
        repair_pairing(r.out, adjacency, candidates, pair_greedy(r.out.triangles.size(), candidates));
    const QuadMesh paired = assemble(r.out, adjacency, pairing);
    const std::vector<Point2> direction(r.out.vertices.size(), arm);
    detail::relax_on_quads(r.out, first_free, paired, direction, 5, 1);
    auto sum_and_worst = [&] {
      double sum = 0, worst = 0;
      for (const auto& q : paired.quads) {
        const Quad at = corners(r.out.vertices, q);
        sum += remesh_search_score(at, arm);
        worst = std::max(worst, geometric_irregularity(at));
      }
      return std::pair{sum, worst};
    };
    const auto [sum_before, worst_before] = sum_and_worst();
    const std::vector<Point3> before = r.out.vertices;
    EXPECT_GT(detail::descend_on_quads(r.out, first_free, paired, direction, 1), 0u);
    const auto [sum_after, worst_after] = sum_and_worst();
    EXPECT_LT(sum_after, sum_before);
    EXPECT_LE(worst_after, std::max(worst_before, detail::kRemeshDescent.shape_ceiling));
    for (size_t v = 0; v < first_free; ++v) EXPECT_TRUE(same_bits(r.out.vertices[v], before[v])) << v;
    expect_valid_triangles(r.out);
  }
}

// Two points of the square lattice moved off their nodes, one far ((0.4, −0.3) at (2, 2)), one less ((0.15, 0.1) at
// (6, 6)), searched with remesh's settings but a budget of one search: the one search is from the lowest-numbered free
// corner of the worst quad (found here from eq. 6), which moves; every other point keeps its bits, the one less moved
// among them. With a budget of 4 in one sweep (under the sweep's count of points to search; checked), between one and
// four points move, none of them on (6, 6)'s quads, whose worst e_g is the lower. Red when the budget is not kept or
// not spent on the worst quads first.
TEST(DescendOnQuads, ABudgetOfSearchesGoesToTheWorstQuadsFirst) {
  PairedGrid g = paired_grid(8);
  auto index_of = [&](const Point2& p) {
    size_t v = g.first_free;
    while (xy(g.mesh.vertices[v]) != p) ++v;
    return v;
  };
  const size_t far = index_of({2, 2}), near = index_of({6, 6});
  g.mesh.vertices[far] += Point3(0.4, -0.3, 0);
  g.mesh.vertices[near] += Point3(0.15, 0.1, 0);
  std::vector<Point2> at(g.mesh.vertices.size());
  for (size_t v = 0; v < at.size(); ++v) at[v] = xy(g.mesh.vertices[v]);
  std::vector<uint32_t> movable;
  for (size_t v = g.first_free; v < at.size(); ++v) movable.push_back(static_cast<uint32_t>(v));
  const std::vector<Point2> corner_direction(4 * g.paired.quads.size(), Point2::UnitX());
  double worst = -1;
  size_t expected = at.size();
  std::vector<uint8_t> on_near_quads(at.size(), 0);
  for (const auto& q : g.paired.quads) {
    const double e_g = geometric_irregularity(corners(g.mesh.vertices, q));
    const bool has_near = std::find(q.begin(), q.end(), near) != q.end();
    for (Index v : q) on_near_quads[v] |= has_near;
    for (Index v : q) {
      if (v < g.first_free) continue;
      if (e_g > worst || (e_g == worst && v < expected)) worst = e_g, expected = v;
    }
  }
  ASSERT_GT(worst, 0.3);
  detail::DescentSettings settings = detail::kRemeshDescent;
  settings.max_searches = 1;
  std::vector<Point2> one = at;
  EXPECT_EQ(detail::descend_on_quads(one, movable, g.paired.quads, g.mesh.triangles, corner_direction, settings, 1),
            1u);
  for (size_t v = 0; v < at.size(); ++v) EXPECT_EQ(one[v] != at[v], v == expected) << v;

  settings.max_searches = 4;
  settings.sweeps = 1;
  size_t first_sweep = 0;
  for (uint32_t v : movable)
    for (const auto& q : g.paired.quads)
      if (std::find(q.begin(), q.end(), v) != q.end() &&
          geometric_irregularity(corners(g.mesh.vertices, q)) > settings.shape_above) {
        ++first_sweep;
        break;
      }
  ASSERT_GT(first_sweep, 4u);
  std::vector<Point2> four = at;
  const size_t moved =
      detail::descend_on_quads(four, movable, g.paired.quads, g.mesh.triangles, corner_direction, settings, 1);
  EXPECT_LE(moved, 4u);
  EXPECT_GE(moved, 1u);
  for (size_t v = 0; v < at.size(); ++v) {
    if (on_near_quads[v]) {
      EXPECT_EQ(four[v], at[v]) << v;
    }
  }
}

// A 100 × 100 lattice, every free point jittered by up to ±0.2 along each axis (a fixed seed): searched on 1, 2 and 3
// threads, every point ends at the same bits (thousands of searches, the classes in blocks of 512 side by side). Red
// when the searched points are all put in one class.
TEST(DescendOnQuads, TheSameBitsOnAnyNumberOfThreads) {
  PairedGrid g = paired_grid(100);
  std::mt19937 random(11);
  std::uniform_real_distribution<double> jitter(-0.2, 0.2);
  for (size_t v = g.first_free; v < g.mesh.vertices.size(); ++v)
    g.mesh.vertices[v] += Point3(jitter(random), jitter(random), 0);
  expect_valid_triangles(g.mesh);
  const std::vector<Point2> direction(g.mesh.vertices.size(), Point2::UnitX());
  TriMesh one = g.mesh;
  EXPECT_GT(detail::descend_on_quads(one, g.first_free, g.paired, direction, 1), 2000u);
  for (const int threads : {2, 3}) {
    TriMesh many = g.mesh;
    detail::descend_on_quads(many, g.first_free, g.paired, direction, threads);
    size_t differ = 0;
    for (size_t v = 0; v < one.vertices.size(); ++v) differ += !same_bits(many.vertices[v], one.vertices[v]);
    EXPECT_EQ(differ, 0u) << threads << " threads";
  }
}

// The mean e_g and e_d (eq. 6, eq. 7) of the quads repair pairs `mesh` into, read with `field`.
std::pair<double, double> repaired_means(const TriMesh& mesh, const FieldView& field) {
  const TriAdjacency adjacency = build_adjacency(mesh);
  std::vector<Candidate> candidates;
  EXPECT_TRUE(score_candidates(mesh, adjacency, field, 0.5, candidates));
  sort_candidates(candidates);
  const Pairing pairing = repair_pairing(mesh, adjacency, candidates, pair_greedy(mesh.triangles.size(), candidates));
  const QuadMesh quads = assemble(mesh, adjacency, pairing);
  double e_g = 0, e_d = 0;
  for (const auto& q : quads.quads) {
    const Quad at = corners(quads.vertices, q);
    e_g += geometric_irregularity(at);
    e_d += directionality_error(at, field.in_plane(at, kNone, kNone));
  }
  return {e_g / static_cast<double>(quads.quads.size()), e_d / static_cast<double>(quads.quads.size())};
}

// The relaxation on the quads, against the same remesh without it, on the planar fixtures under a field at 30° (the
// quadtree places their points: the field is one direction): the quads that the pipeline's pairing (greedy, then
// repair) makes of the triangles are more regular relaxed than as placed, on every fixture (mean e_g 21–51 % lower
// when written; 44 % on the mean of the fixtures' reductions), at the price of a little alignment on these small
// meshes, whose quads lie mostly in the boundary strip and whose search weighs e_g 0.7 against e_d 0.3 (the sum of
// the fixtures' mean e_d 2.19 → 2.42 when written, +10 %: within 15 %. Before the oblique walls' clearance of
// session 23 it was 2.46 → 2.59: the points it lets in by the walls start better aligned, and relaxed stay so).
TEST(RelaxOnQuads, LowersTheMeanShapeErrorOfTheRepairedQuads) {
  const DirectionField field = uniform_field(30);
  double sum_before = 0, sum_after = 0, reductions = 0;
  size_t fixtures = 0;
  for (const testing::NamedMesh& m : planar_meshes()) {
    SCOPED_TRACE(m.name);
    const Remeshed placed = remesh(m.mesh, field, nullptr, /*relax_on_quads=*/false);
    const Remeshed relaxed = remesh(m.mesh, field);
    ASSERT_TRUE(placed.status.is_ok() && relaxed.status.is_ok());
    ASSERT_EQ(placed.out.triangles, relaxed.out.triangles);  // the connectivity kept
    const auto [g0, d0] = repaired_means(placed.out, FieldView(field));
    const auto [g1, d1] = repaired_means(relaxed.out, FieldView(field));
    EXPECT_LT(g1, g0);
    reductions += 1 - g1 / g0;
    sum_before += d0, sum_after += d1;
    ++fixtures;
  }
  EXPECT_GT(reductions / fixtures, 0.3);
  EXPECT_LT(sum_after, 1.15 * sum_before);
}

}  // namespace
// The fuzzer's input (tests/data/fuzz-regressions/fuzz_convert_request/remesh-sliver-to-a-far-vertex.bin): a
// boundary edge 6e-8 long beside a vertex 1.3e10 away. No spacing of the lattice puts a point by the short edge, so
// its triangle reaches the far vertex and has zero area by validation's test: refused as the input's fault, named at
// the input triangle, rather than passed on to a second conversion that fails.
TEST(Remesh, RefusesABoundaryWhoseEdgesDifferTooMuchToPlacePointsBetween) {
  TriMesh mesh;
  mesh.vertices = {{0, 0, 0},
                   {1, 0, 0},
                   {2, 0, 0},
                   {2.0000000596046466, 0, 0},
                   {0, 1, 0},
                   {0.8305233164690435, 0.890935629978776, 0},
                   {2.111967518273741, 0.9275888910517096, 0},
                   {12884901888.0, 1, 0},
                   {0, 2.12060546875, 0},
                   {0.9753636899404228, 2.1912891584448517, 0},
                   {2.0893860719166697, 1.9822339630685746, 0},
                   {3, 2, 0},
                   {0, 3, 0},
                   {1.0000000000000067, 3.0000001192092896, 0},
                   {2, 3, 0},
                   {2.000000000001819, 3.000000000000004, 0}};
  mesh.triangles = {{0, 1, 4},  {1, 5, 4},   {1, 2, 6},   {1, 6, 5},   {2, 3, 6},    {3, 7, 6},
                    {4, 5, 9},  {4, 9, 8},   {5, 6, 9},   {6, 10, 9},  {6, 7, 11},   {6, 11, 10},
                    {8, 9, 13}, {8, 13, 12}, {9, 10, 14}, {9, 14, 13}, {10, 11, 15}, {10, 15, 14}};
  TriMesh checked = mesh;
  ASSERT_TRUE(validate_and_orient(checked).status.is_ok());  // the input itself is a valid mesh
  const DirectionField field = uniform_field(0);
  const Remeshed r = remesh(mesh, field);
  ASSERT_EQ(r.status.code(), StatusCode::kInvalidArgument) << r.status.message();
  ASSERT_EQ(r.status.faults().size(), 1u);
  EXPECT_EQ(r.status.faults()[0].kind, FaultKind::kZeroArea);
  EXPECT_NE(r.status.message().find("would have zero area"), std::string::npos) << r.status.message();
}

}  // namespace quadify
