// flip_toward_field (retriangulate.hpp): what every flip keeps, a case worked out by hand, the objective it lowers
// (recomputed apart, from the pairing's own candidates), thread independence, cancellation and surfaces.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <random>
#include <set>
#include <utility>

#include "fixtures.hpp"
#include "quadify/pairing.hpp"
#include "quadify/retriangulate.hpp"
#include "quadify/validation.hpp"
#include "surface_meshes.hpp"

namespace quadify {
namespace {

using testing::area;
using testing::circular_field;
using testing::irregular_meshes;
using testing::perturbed_grid;
using testing::structured_grid;
using testing::uniform_field;

using Edge = std::pair<Index, Index>;

Edge edge(Index u, Index v) { return {std::min(u, v), std::max(u, v)}; }

// Every edge with the regions of the triangles on it (one entry for a boundary edge).
std::map<Edge, std::vector<int32_t>> edges_of(const TriMesh& mesh) {
  std::map<Edge, std::vector<int32_t>> out;
  for (size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k)
      out[edge(mesh.triangles[t][k], mesh.triangles[t][(k + 1) % 3])].push_back(mesh.regions.empty() ? 0
                                                                                                     : mesh.regions[t]);
  return out;
}

struct Flipped {
  Status status;
  TriMesh mesh;
  RetriangulationStats stats;
};

// Field for field the same adjacency.
void expect_same_adjacency(const TriAdjacency& a, const TriAdjacency& b, const std::string& label) {
  EXPECT_EQ(a.neighbor, b.neighbor) << label;
  EXPECT_EQ(a.topology.edges, b.topology.edges) << label;
  EXPECT_EQ(a.topology.edge_faces, b.topology.edge_faces) << label;
  EXPECT_EQ(a.topology.edge_face_count, b.topology.edge_face_count) << label;
  EXPECT_EQ(a.topology.side_edge, b.topology.side_edge) << label;
}

Flipped flip(const TriMesh& input, const FieldView& field, RetriangulationContext context = {}) {
  Flipped out{Status::ok(), input, {}};
  TriAdjacency adjacency = build_adjacency(input);
  out.status = flip_toward_field(out.mesh, adjacency, field, context, out.stats);
  // The adjacency it leaves is the flipped mesh's (or, cancelled, the input's), as built again.
  expect_same_adjacency(adjacency, build_adjacency(out.mesh), "the adjacency flip_toward_field leaves");
  return out;
}

// What the flips lower, recomputed from score_candidates: each triangle's best candidate score (2 without one),
// summed over the mesh.
double objective(const TriMesh& mesh, const FieldView& field, double weight) {
  std::vector<Candidate> candidates;
  EXPECT_TRUE(score_candidates(mesh, build_adjacency(mesh), field, weight, candidates, {}, 1, 30));
  std::vector<double> best(mesh.triangles.size(), 2.0);
  for (const Candidate& c : candidates) {
    best[c.t0] = std::min(best[c.t0], c.score);
    best[c.t1] = std::min(best[c.t1], c.score);
  }
  double sum = 0;
  for (double b : best) sum += b;
  return sum;
}

double smallest_corner_sine(const TriMesh& mesh, const std::array<Index, 3>& t) {
  double worst = 1;
  for (int k = 0; k < 3; ++k) {
    const Point2 p = xy(mesh.vertices[t[k]]);
    worst = std::min(worst, signed_sine(xy(mesh.vertices[t[(k + 1) % 3]]) - p, xy(mesh.vertices[t[(k + 2) % 3]]) - p));
  }
  return worst;
}

// What every planar flip keeps (see the test names below), checked against the input.
void expect_kept(const TriMesh& in, const Flipped& out, const std::string& name) {
  ASSERT_TRUE(out.status.is_ok()) << name << ": " << out.status.message();
  const TriMesh& mesh = out.mesh;
  ASSERT_EQ(mesh.vertices, in.vertices) << name;  // every vertex, bit for bit
  ASSERT_EQ(mesh.triangles.size(), in.triangles.size()) << name;
  EXPECT_EQ(mesh.regions, in.regions) << name;
  EXPECT_EQ(mesh.tagged_edges.size(), in.tagged_edges.size()) << name;
  const auto before = edges_of(in), after = edges_of(mesh);
  EXPECT_EQ(after.size(), before.size()) << name << ": the edge count (Euler: the same vertices and triangles)";
  size_t new_edges = 0;
  for (const auto& [e, faces] : after) {
    EXPECT_LE(faces.size(), 2u) << name << ": edge " << e.first << "-" << e.second << " is non-manifold";
    new_edges += before.count(e) == 0;
  }
  // A flip changes one diagonal: the edges not in the input are at most the flips (an edge flipped twice, or
  // flipped back, counts twice but changes at most one).
  EXPECT_LE(new_edges, out.stats.edges_flipped) << name;
  if (out.stats.edges_flipped > 0) {
    EXPECT_GT(new_edges, 0u) << name;
  }
  for (const auto& [e, faces] : before) {
    const bool boundary = faces.size() == 1, border = faces.size() == 2 && faces[0] != faces[1];
    if (!boundary && !border) continue;
    const auto it = after.find(e);
    ASSERT_TRUE(it != after.end()) << name << ": boundary or region border " << e.first << "-" << e.second << " lost";
    EXPECT_EQ(it->second.size(), faces.size()) << name;
  }
  for (const TaggedEdge& te : in.tagged_edges)
    EXPECT_TRUE(after.count(edge(te.v0, te.v1))) << name << ": tagged edge " << te.v0 << "-" << te.v1 << " lost";
  const std::set<std::array<Index, 3>> old_triangles(in.triangles.begin(), in.triangles.end());
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    EXPECT_GT(orientation(xy(mesh.vertices[tri[0]]), xy(mesh.vertices[tri[1]]), xy(mesh.vertices[tri[2]])), 0)
        << name << ": triangle " << t << " is not counter-clockwise";
    if (!old_triangles.count(tri)) {
      EXPECT_GE(smallest_corner_sine(mesh, tri), 1e-3) << name << ": new triangle " << t;
    }
  }
  EXPECT_NEAR(area(mesh), area(in), 1e-12 * area(in)) << name;
  TriMesh check = mesh;  // an independent validity check: manifold, consistently oriented, nothing to fix
  const MeshCheck validated = validate_and_orient(check);
  EXPECT_TRUE(validated.status.is_ok()) << name << ": " << validated.status.message();
  EXPECT_EQ(validated.reoriented, 0u) << name;
}

// ---------------------------------------------------------------------------------------------------------------
// A case by hand

// a = (0, 0), b = (1, 1), c = (0, 1), d = (1, 0), e = (0, 2): T1 = (a, b, c) and T2 = (b, a, d) cut the unit square
// along a–b; T3 = (c, b, e) sits on its top side. Field 0°, a = 0.5. T1 and T2 form the square (score 0); T3's only
// neighbour is T1, and their quad (a, b, e, c) has c on the segment e–a: no candidate, so T3 scores 2. Flipping a–b
// to c–d keeps the square for both new triangles and gives T3 the neighbour (d, b, c), whose quad (d, b, e, c) is a
// parallelogram (< 1): the sum falls by more than 1. Flipping b–c next would cost (c, a, d) its square (its quad with
// (e, c, d) is (a, d, e, c), c again on a–e, and its other sides are boundary): +2. So exactly one flip.
TEST(FlipTowardField, TheHandCaseFlipsTheSquaresDiagonalOnce) {
  TriMesh mesh;
  mesh.vertices = {{0, 0, 0}, {1, 1, 0}, {0, 1, 0}, {1, 0, 0}, {0, 2, 0}};
  const Index a = 0, b = 1, c = 2, d = 3, e = 4;
  mesh.triangles = {{a, b, c}, {b, a, d}, {c, b, e}};
  const DirectionField field = uniform_field(0);
  const Flipped out = flip(mesh, field);
  expect_kept(mesh, out, "hand case");
  EXPECT_EQ(out.stats.edges_flipped, 1u);
  const auto edges = edges_of(out.mesh);
  EXPECT_TRUE(edges.count(edge(c, d)));
  EXPECT_FALSE(edges.count(edge(a, b)));
  EXPECT_TRUE(edges.count(edge(b, c)));
  EXPECT_LT(objective(out.mesh, field, 0.5), objective(mesh, field, 0.5) - 1);
}

// Every triangle of the unit grid with the field along its sides already has its square (score 0): no flip can
// lower the sum, so none is made, whatever the diagonals.
TEST(FlipTowardField, AnAlignedGridIsLeftAsItIs) {
  for (const TriMesh& mesh : {structured_grid(6, 5), perturbed_grid(6, 5, 0.0, 7)}) {
    const Flipped out = flip(mesh, uniform_field(0));
    ASSERT_TRUE(out.status.is_ok());
    EXPECT_EQ(out.stats.edges_flipped, 0u);
    EXPECT_EQ(out.mesh.triangles, mesh.triangles);
  }
}

// ---------------------------------------------------------------------------------------------------------------
// Invariants over meshes, fields and weights

// The meshes of the fixtures, validated and oriented as the pipeline gives them to the flips.
std::vector<testing::NamedMesh> oriented_meshes() {
  auto meshes = irregular_meshes();
  for (auto& [name, mesh] : meshes) EXPECT_TRUE(validate_and_orient(mesh).status.is_ok()) << name;
  return meshes;
}

// Perturbed grids get two regions (left and right of the middle) and a few tagged interior edges.
std::vector<testing::NamedMesh> meshes_with_constraints() {
  auto meshes = oriented_meshes();
  for (auto& [name, mesh] : meshes) {
    if (name.rfind("perturbed", 0) != 0) continue;
    double mid = 0;
    for (const Point3& p : mesh.vertices) mid += p.x() / static_cast<double>(mesh.vertices.size());
    mesh.regions.resize(mesh.triangles.size());
    for (size_t t = 0; t < mesh.triangles.size(); ++t)
      mesh.regions[t] = mesh.vertices[mesh.triangles[t][0]].x() < mid ? 1 : 2;
    for (size_t t = 3; t < mesh.triangles.size(); t += 17)
      mesh.tagged_edges.push_back({mesh.triangles[t][0], mesh.triangles[t][1], 5});
  }
  return meshes;
}

TEST(FlipTowardField, KeepsVerticesBoundaryTagsRegionsAreaAndEdgeCountAndLowersTheSum) {
  size_t flips = 0;
  for (const auto& [name, mesh] : meshes_with_constraints()) {
    for (const double degrees : {0.0, 30.0}) {
      for (const double weight : {0.5, 0.9}) {
        const DirectionField field = uniform_field(degrees);
        RetriangulationContext context;
        context.weight = weight;
        const Flipped out = flip(mesh, field, context);
        const std::string label = name + " at " + std::to_string(degrees) + "°, a = " + std::to_string(weight);
        expect_kept(mesh, out, label);
        EXPECT_LE(objective(out.mesh, field, weight), objective(mesh, field, weight) + 1e-9) << label;
        flips += out.stats.edges_flipped;
      }
    }
  }
  EXPECT_GT(flips, 100u);  // the checks above saw flips
}

// No single allowed flip of the result lowers the sum (recomputed from scratch for each): the flips stopped at a
// local minimum, not early. Edges near the limits of what may flip (a corner sine within twice the flips' bound of
// zero) are left out of the check.
TEST(FlipTowardField, NoSingleFlipOfTheResultLowersTheSum) {
  for (const auto& [name, mesh] : meshes_with_constraints()) {
    if (mesh.triangles.size() > 500) continue;
    const DirectionField field = uniform_field(30);
    RetriangulationContext context;
    context.weight = 0.9;
    const Flipped out = flip(mesh, field, context);
    ASSERT_TRUE(out.status.is_ok());
    const double reached = objective(out.mesh, field, context.weight);
    const TriAdjacency adjacency = build_adjacency(out.mesh);
    std::set<Edge> tagged;
    for (const TaggedEdge& te : mesh.tagged_edges) tagged.insert(edge(te.v0, te.v1));
    size_t checked = 0;
    for (size_t t = 0; t < out.mesh.triangles.size(); ++t) {
      for (int k = 0; k < 3; ++k) {
        const int32_t m = adjacency.neighbor[t][k];
        if (m == kNone || static_cast<size_t>(m) < t) continue;
        if (!mesh.regions.empty() && mesh.regions[t] != mesh.regions[m]) continue;
        const auto tri = out.mesh.triangles[t];
        const Index a = tri[k], b = tri[(k + 1) % 3], c = tri[(k + 2) % 3];
        if (tagged.count(edge(a, b))) continue;
        Index d = 0;
        for (Index v : out.mesh.triangles[m])
          if (v != a && v != b) d = v;
        TriMesh other = out.mesh;
        other.triangles[t] = {c, a, d};
        other.triangles[m] = {d, b, c};
        if (!(smallest_corner_sine(other, other.triangles[t]) > 2e-3 &&
              smallest_corner_sine(other, other.triangles[m]) > 2e-3))
          continue;
        ++checked;
        EXPECT_GE(objective(other, field, context.weight), reached - 1e-9)
            << name << ": flipping " << a << "-" << b << " lowers the sum";
      }
    }
    EXPECT_GT(checked, 0u) << name;
  }
}

// Two ways to the same flips: on meshes with constraints and a perturbed grid, uniform 0° and 30° and circular fields
// and a = 0, 0.5, 0.9, the flips with `option` false and true are the same, triangle for triangle. How many flips the
// comparisons saw.
size_t expect_the_same_flips(bool RetriangulationContext::*option) {
  auto meshes = meshes_with_constraints();
  meshes.push_back({"perturbed_60x60 (0.24)", perturbed_grid(60, 60, 0.24, 21)});
  std::vector<std::pair<std::string, DirectionField>> fields;
  fields.emplace_back("uniform 0°", uniform_field(0));
  fields.emplace_back("uniform 30°", uniform_field(30));
  fields.emplace_back("circular", circular_field(Point2(5, 4)));
  size_t flips = 0;
  for (const auto& [name, mesh] : meshes) {
    for (const auto& [field_name, field] : fields) {
      for (const double weight : {0.0, 0.5, 0.9}) {
        const std::string label = name + ", " + field_name + ", a = " + std::to_string(weight);
        RetriangulationContext context;
        context.weight = weight;
        context.*option = false;
        const Flipped off = flip(mesh, field, context);
        context.*option = true;
        const Flipped on = flip(mesh, field, context);
        EXPECT_TRUE(off.status.is_ok() && on.status.is_ok()) << label;
        EXPECT_EQ(on.stats.edges_flipped, off.stats.edges_flipped) << label;
        EXPECT_EQ(on.mesh.triangles, off.mesh.triangles) << label;
        flips += off.stats.edges_flipped;
      }
    }
  }
  return flips;
}

// The pre-test (RetriangulationContext::bound_flips) only skips edges whose flip cannot gain: with it and without it
// (every edge scored in full) the flips are the same.
TEST(FlipTowardField, TheBoundSkipsNoFlipTheFullEvaluationMakes) {
  EXPECT_GT(expect_the_same_flips(&RetriangulationContext::bound_flips), 1000u);  // the comparisons saw flips
}

// The first scores of a planar mesh's quads on vector lanes (RetriangulationContext::score_in_lanes) and one quad at
// a time (quad_score) give the same flips (red when the lanes' scores drop eq. 7's term; that the lanes give
// quad_score's very bits is planar_scoring_test's).
TEST(FlipTowardField, ScoresOnLanesMakeTheFlipsScoresOneAtATimeMake) {
  EXPECT_GT(expect_the_same_flips(&RetriangulationContext::score_in_lanes), 1000u);
}

// After the flips flip_toward_field patches the adjacency (patch_adjacency) instead of building it again: the same
// neighbours, edges, edge faces and counts, side by side, on every mesh and field of the comparisons above, on 1 and
// 2 threads, and for the flips undone again (the changed slots hold their old triangles: only the edges move back).
// The 190 x 190 grid has several blocks of edges, which patch_adjacency merges side by side.
TEST(FlipTowardField, ThePatchedAdjacencyIsTheOneBuiltAgain) {
  auto meshes = meshes_with_constraints();
  meshes.push_back({"perturbed_60x60 (0.24)", perturbed_grid(60, 60, 0.24, 21)});
  meshes.push_back({"perturbed_190x190 (0.24)", perturbed_grid(190, 190, 0.24, 11)});
  const auto expect_equal = expect_same_adjacency;
  size_t patched = 0;
  for (const auto& [name, mesh] : meshes) {
    for (const double degrees : {0.0, 30.0}) {
      const Flipped flipped = flip(mesh, uniform_field(degrees), {});
      ASSERT_TRUE(flipped.status.is_ok()) << name;
      std::vector<Index> changed;
      for (size_t t = 0; t < mesh.triangles.size(); ++t)
        if (flipped.mesh.triangles[t] != mesh.triangles[t]) changed.push_back(static_cast<Index>(t));
      if (changed.empty()) continue;
      const std::string label = name + ", uniform " + std::to_string(degrees) + "°";
      const TriAdjacency original = build_adjacency(mesh), rebuilt = build_adjacency(flipped.mesh);
      for (const int threads : {1, 2})
        expect_equal(patch_adjacency(flipped.mesh, original, changed, threads), rebuilt, label);
      expect_equal(patch_adjacency(mesh, rebuilt, changed), original, label + ", undone");
      ++patched;
    }
  }
  EXPECT_GT(patched, 3u);
}

TEST(FlipTowardField, TheResultDoesNotDependOnTheThreadCount) {
  auto meshes = oriented_meshes();
  meshes.push_back({"perturbed_190x190 (three blocks of triangles)", perturbed_grid(190, 190, 0.2, 11)});
  for (const auto& [name, mesh] : meshes) {
    const DirectionField field = uniform_field(30);
    RetriangulationContext context;
    context.weight = 0.9;
    context.threads = 1;
    const Flipped one = flip(mesh, field, context);
    for (const int threads : {2, 3}) {
      context.threads = threads;
      const Flipped many = flip(mesh, field, context);
      EXPECT_EQ(many.mesh.triangles, one.mesh.triangles) << name << " on " << threads << " threads";
      EXPECT_EQ(many.stats.edges_flipped, one.stats.edges_flipped) << name;
    }
  }
}

// The quads the flips hand to scoring (flip_toward_field's `scored`, ScoredSides) are what score_candidates computes
// for the flipped mesh, bit for bit, each at the side of its pair's triangle first in the input's numbering (shuffled
// here, so that it is not the mesh's), none across a side a flip changed; and score_candidates given them returns the
// very candidates and figures it computes without them (red when a flip leaves a neighbour's stale figure behind).
TEST(FlipTowardField, TheQuadsHandedToScoringAreTheOnesItScores) {
  const TriMesh input = perturbed_grid(60, 60, 0.24, 21);
  const size_t n = input.triangles.size();
  std::vector<Index> ids(n);
  for (size_t t = 0; t < n; ++t) ids[t] = static_cast<Index>(t);
  std::mt19937 random(7);
  std::shuffle(ids.begin(), ids.end(), random);
  std::vector<std::pair<std::string, DirectionField>> fields;
  fields.emplace_back("uniform 30°", uniform_field(30));
  fields.emplace_back("circular", circular_field(Point2(5, 4)));
  const auto same_bits = [](double x, double y) { return std::bit_cast<uint64_t>(x) == std::bit_cast<uint64_t>(y); };
  size_t flips = 0;
  for (const auto& [field_name, field] : fields) {
    for (const double weight : {0.0, 0.5, 0.9}) {
      const std::string label = field_name + ", a = " + std::to_string(weight);
      TriMesh mesh = input;
      TriAdjacency adjacency = build_adjacency(mesh);
      RetriangulationContext context;
      context.weight = weight;
      context.input_triangle = ids;
      RetriangulationStats stats;
      ScoredSides scored;
      ASSERT_TRUE(flip_toward_field(mesh, adjacency, field, context, stats, &scored).is_ok()) << label;
      ASSERT_EQ(scored.size(), n) << label;
      flips += stats.edges_flipped;
      std::vector<Candidate> fresh, taken;
      std::vector<QuadFigures> fresh_figures, taken_figures;
      const double any_warp = std::numeric_limits<double>::infinity();
      ASSERT_TRUE(score_candidates(mesh, adjacency, field, weight, fresh, {}, 1, any_warp, ids, &fresh_figures));
      ASSERT_TRUE(
          score_candidates(mesh, adjacency, field, weight, taken, {}, 1, any_warp, ids, &taken_figures, &scored));
      ASSERT_EQ(taken.size(), fresh.size()) << label;
      for (size_t i = 0; i < fresh.size(); ++i)
        ASSERT_TRUE(same_bits(taken[i].score, fresh[i].score) && taken[i].t0 == fresh[i].t0 &&
                    taken[i].t1 == fresh[i].t1)
            << label << ": candidate " << i;
      ASSERT_EQ(taken_figures.size(), fresh_figures.size()) << label;
      for (size_t e = 0; e < fresh_figures.size(); ++e)
        ASSERT_TRUE(same_bits(taken_figures[e].e_g, fresh_figures[e].e_g) &&
                    same_bits(taken_figures[e].e_d, fresh_figures[e].e_d))
            << label << ": edge " << e;
      size_t handed = 0;
      for (size_t t = 0; t < n; ++t)
        for (int k = 0; k < 3; ++k) {
          const QuadFigures& f = scored[t][k];
          if (std::isnan(f.e_g)) continue;
          ++handed;
          EXPECT_EQ(mesh.triangles[t], input.triangles[t]) << label << ": triangle " << t << " was flipped";
          const int32_t m = adjacency.neighbor[t][k];
          ASSERT_NE(m, kNone) << label;
          EXPECT_LT(ids[t], ids[m]) << label << ": triangle " << t << " side " << k;
          EXPECT_EQ(mesh.triangles[m], input.triangles[m]) << label << ": triangle " << m << " was flipped";
          const QuadFigures& computed = fresh_figures[adjacency.topology.edge_of(t, k)];
          if (std::isinf(f.e_g)) {
            EXPECT_TRUE(std::isnan(computed.e_g)) << label << ": triangle " << t << " side " << k << " is a candidate";
          } else {
            EXPECT_TRUE(same_bits(f.e_g, computed.e_g) && same_bits(f.e_d, computed.e_d))
                << label << ": triangle " << t << " side " << k;
          }
        }
      // Handed over: 37-93 % of the candidates (a = 0.9 flips much of this grid; a gmsh mesh, 99 %).
      EXPECT_GT(handed, fresh.size() / 4) << label;
    }
  }
  EXPECT_GT(flips, 100u);  // and the flips changed some
}

TEST(FlipTowardField, CancellationLeavesTheMeshAsItWas) {
  const TriMesh mesh = perturbed_grid(40, 40, 0.2, 5);
  const DirectionField field = uniform_field(30);
  for (const int allowed : {0, 1, 3}) {  // cancelled before the first pass, and during later ones
    std::atomic<int> polls{0};
    RunControl control;
    control.cancelled = [&] { return polls.fetch_add(1) >= allowed; };
    RetriangulationContext context;
    context.weight = 0.9;
    context.control = &control;
    const Flipped out = flip(mesh, field, context);
    EXPECT_EQ(out.status.code(), StatusCode::kCancelled) << allowed;
    EXPECT_EQ(out.mesh.triangles, mesh.triangles) << allowed;
  }
  RunControl never;
  never.cancelled = [] { return false; };
  RetriangulationContext context;
  context.weight = 0.9;
  context.control = &never;
  const Flipped out = flip(mesh, field, context);
  EXPECT_TRUE(out.status.is_ok());
  EXPECT_GT(out.stats.edges_flipped, 0u);
}

// ---------------------------------------------------------------------------------------------------------------
// Surfaces

// A perturbed grid turned into a tilted plane in space is a surface to the stages (not at one z). The flips keep it
// a valid mesh of the same vertices, every triangle facing the plane's side, the same area.
TEST(FlipTowardField, ATiltedPlaneIsFlippedInItsOwnPlane) {
  TriMesh mesh = perturbed_grid(14, 11, 0.2, 9);
  const Eigen::Matrix3d turn =
      (Eigen::AngleAxisd(0.7, Point3(1, 2, 0).normalized()) * Eigen::AngleAxisd(0.3, Point3::UnitZ())).matrix();
  for (Point3& p : mesh.vertices) p = turn * p;
  const Point3 normal = turn * Point3::UnitZ();
  SurfaceField surface;
  surface.at = SurfaceField::At::kTriangle;
  surface.values.assign(mesh.triangles.size(), turn * Point3(std::cos(0.5), std::sin(0.5), 0));
  const MeshField field = surface;
  const FieldView view(field, mesh);
  ASSERT_FALSE(view.is_planar());
  RetriangulationContext context;
  context.weight = 0.9;
  const Flipped out = flip(mesh, view, context);
  ASSERT_TRUE(out.status.is_ok());
  EXPECT_GT(out.stats.edges_flipped, 0u);
  EXPECT_EQ(out.mesh.vertices, mesh.vertices);
  double area_in = 0, area_out = 0;
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto &p = mesh.triangles[t], &q = out.mesh.triangles[t];
    area_in += 0.5 * cross_norm(mesh.vertices[p[1]] - mesh.vertices[p[0]], mesh.vertices[p[2]] - mesh.vertices[p[0]]);
    const Point3 n =
        (out.mesh.vertices[q[1]] - out.mesh.vertices[q[0]]).cross(out.mesh.vertices[q[2]] - out.mesh.vertices[q[0]]);
    EXPECT_GT(n.dot(normal), 0) << "triangle " << t;
    area_out += 0.5 * n.norm();
  }
  EXPECT_NEAR(area_out, area_in, 1e-9 * area_in);
  EXPECT_EQ(edges_of(out.mesh).size(), edges_of(mesh).size());
  TriMesh check = out.mesh;
  const MeshCheck validated = validate_and_orient(check);
  EXPECT_TRUE(validated.status.is_ok()) << validated.status.message();
  EXPECT_EQ(validated.reoriented, 0u);
}

// A sheet bent 90° along x = 4 (a perturbed grid whose vertices keep their columns, the half x > 4 turned up): the
// crease is a feature edge (30° limit) and stays, and no triangle crosses it; a cylinder patch of 12 facets over 90°
// (7.5° between neighbours) is not flat enough to flip across its facets, even with no feature edges at all.
TEST(FlipTowardField, ASurfaceKeepsItsCreaseAndItsCurvature) {
  TriMesh sheet = perturbed_grid(8, 6, 0.2, 4);
  std::vector<std::pair<double, Index>> crease;
  for (Index v = 0; v < sheet.vertices.size(); ++v) {
    Point3& p = sheet.vertices[v];
    p.x() = std::round(p.x());
    if (p.x() == 4) crease.emplace_back(p.y(), v);
    if (p.x() > 4) p = Point3(4, p.y(), p.x() - 4);
  }
  std::sort(crease.begin(), crease.end());
  ASSERT_EQ(crease.size(), 7u);
  SurfaceField surface;
  surface.at = SurfaceField::At::kTriangle;
  surface.values.assign(sheet.triangles.size(), Point3(1, 0.4, 1));
  const MeshField field = surface;
  RetriangulationContext context;
  context.weight = 0.9;
  const Flipped out = flip(sheet, FieldView(field, sheet), context);
  ASSERT_TRUE(out.status.is_ok());
  EXPECT_GT(out.stats.edges_flipped, 0u);
  const auto edges = edges_of(out.mesh);
  for (size_t j = 0; j + 1 < crease.size(); ++j)
    EXPECT_TRUE(edges.count(edge(crease[j].second, crease[j + 1].second))) << "crease edge " << j;
  for (const auto& tri : out.mesh.triangles) {
    bool left = false, right = false;
    for (Index v : tri) {
      left |= sheet.vertices[v].x() < 4 - 1e-9;
      right |= sheet.vertices[v].z() > 1e-9;
    }
    EXPECT_FALSE(left && right) << "a triangle spans the crease";
  }
  const TriMesh patch = testing::cylinder_patch(12, 4, 1.0, std::numbers::pi / 2, 1.0);
  SurfaceField along;
  along.at = SurfaceField::At::kTriangle;
  along.values.assign(patch.triangles.size(), Point3(1, 0, 1));
  const MeshField patch_field = along;
  context.max_dihedral_deg = 180;  // no feature edges, and candidates may fold: only the flips' own flatness limit
  const Flipped bent = flip(patch, FieldView(patch_field, patch), context);
  ASSERT_TRUE(bent.status.is_ok());
  for (const auto& [e, faces] : edges_of(bent.mesh)) {
    // Every edge joins two vertices at most one facet apart around the axis: none crosses a facet line.
    const double angle_u = std::atan2(patch.vertices[e.first].y(), patch.vertices[e.first].x());
    const double angle_v = std::atan2(patch.vertices[e.second].y(), patch.vertices[e.second].x());
    EXPECT_LE(std::abs(angle_u - angle_v), std::numbers::pi / 24 + 1e-9);
  }
}

}  // namespace
}  // namespace quadify
