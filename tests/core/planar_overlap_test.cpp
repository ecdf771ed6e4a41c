// Validation of planar meshes that overlap themselves away from their shared edges (planar_overlap.hpp): parts
// that cross, a part inside another, a fan that winds twice, against cuts, pinches and parts that only touch,
// which are not overlaps; and on random arrangements of patches, the verdict of a brute-force test of every pair
// of triangles (exact on the dyadic coordinates used here).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <random>
#include <string>

#include "planar_overlap.hpp"
#include "quadify/pipeline.hpp"
#include "quadify/validation.hpp"

namespace quadify {
namespace {

// An nx × ny grid of unit squares at (x0, y0), each cut along a diagonal chosen by `rng` (if given), interior
// vertices moved by multiples of 1/16 up to 3/16 (no triangle can fold below 1/4, fixtures.hpp): every coordinate a
// dyadic number of a few bits, so that the cross products below are exact.
TriMesh patch(int nx, int ny, double x0, double y0, std::mt19937* rng = nullptr) {
  TriMesh mesh;
  std::uniform_int_distribution<int> nudge(-3, 3), coin(0, 1);
  for (int j = 0; j <= ny; ++j) {
    for (int i = 0; i <= nx; ++i) {
      const bool interior = i > 0 && j > 0 && i < nx && j < ny;
      const double dx = rng && interior ? nudge(*rng) / 16.0 : 0, dy = rng && interior ? nudge(*rng) / 16.0 : 0;
      mesh.vertices.emplace_back(x0 + i + dx, y0 + j + dy, 0);
    }
  }
  auto at = [&](int i, int j) { return static_cast<Index>(j * (nx + 1) + i); };
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const Index a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
      if (rng && coin(*rng)) {
        mesh.triangles.push_back({a, b, d});
        mesh.triangles.push_back({b, c, d});
      } else {
        mesh.triangles.push_back({a, b, c});
        mesh.triangles.push_back({a, c, d});
      }
    }
  }
  return mesh;
}

// `b`'s triangles after `a`'s, with vertices of their own.
TriMesh joined(TriMesh a, const TriMesh& b) {
  const auto offset = static_cast<Index>(a.vertices.size());
  a.vertices.insert(a.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (auto t : b.triangles) a.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  return a;
}

double orient(const Point3& a, const Point3& b, const Point3& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

// Whether the interiors of triangles s and t meet: no side of either has the other wholly on its closed outer side
// (separating axes; counter-clockwise or not).
bool interiors_meet(const TriMesh& mesh, size_t s, size_t t) {
  auto corners = [&](size_t f) {
    std::array<Point3, 3> p;
    for (int k = 0; k < 3; ++k) p[k] = mesh.vertices[mesh.triangles[f][k]];
    if (orient(p[0], p[1], p[2]) < 0) std::swap(p[1], p[2]);
    return p;
  };
  const auto a = corners(s), b = corners(t);
  auto separates = [](const std::array<Point3, 3>& p, const std::array<Point3, 3>& q) {
    for (int k = 0; k < 3; ++k) {
      bool outside = true;
      for (const Point3& x : q) outside &= orient(p[k], p[(k + 1) % 3], x) <= 0;
      if (outside) return true;
    }
    return false;
  };
  return !separates(a, b) && !separates(b, a);
}

// The brute force: whether triangle t meets another's interior (any other, when t is -1).
bool overlaps(const TriMesh& mesh, int64_t t = -1) {
  for (size_t s = 0; s < mesh.triangles.size(); ++s)
    for (size_t u = s + 1; u < mesh.triangles.size(); ++u)
      if ((t < 0 || static_cast<int64_t>(s) == t || static_cast<int64_t>(u) == t) && interiors_meet(mesh, s, u))
        return true;
  return false;
}

std::vector<Fault> overlap_faults(TriMesh mesh) {
  const MeshCheck check = validate_and_orient(mesh);
  std::vector<Fault> found;
  for (const Fault& f : check.status.faults())
    if (f.kind == FaultKind::kOverlappingTriangles) found.push_back(f);
  EXPECT_EQ(found.size(), check.status.faults().size()) << check.status.message();
  return found;
}

TEST(PlanarOverlap, PartsWhoseBoundariesCrossAreNamed) {
  const TriMesh mesh = joined(patch(2, 2, 0, 0), patch(2, 2, 1.5, 0.5));
  const auto faults = overlap_faults(mesh);
  ASSERT_EQ(faults.size(), 1u);
  EXPECT_NE(faults[0].message.find("cross"), std::string::npos) << faults[0].message;
  EXPECT_LE(faults[0].message.size(), 200u) << "the gRPC trailers keep 200 characters of a fault's message";
  EXPECT_TRUE(overlaps(mesh, faults[0].index)) << faults[0].message;
}

TEST(PlanarOverlap, APartInsideAnotherIsNamedAtOneOfItsTriangles) {
  const TriMesh outer = patch(4, 4, 0, 0), mesh = joined(outer, patch(1, 1, 1.5, 1.5));
  const auto faults = overlap_faults(mesh);
  ASSERT_EQ(faults.size(), 1u);
  EXPECT_NE(faults[0].message.find("covers the plane 2 times"), std::string::npos) << faults[0].message;
  EXPECT_GE(faults[0].index, static_cast<int64_t>(outer.triangles.size())) << "the inner square's triangle";
  EXPECT_TRUE(overlaps(mesh, faults[0].index));
}

// Two copies of one square at one place, inside a third: the cover jumps from 1 to 3 across their sides, which
// run one way twice, so it is the count, not its parity, that finds them.
TEST(PlanarOverlap, TwoCopiesInsideAThirdPartAreNamed) {
  const TriMesh mesh = joined(joined(patch(3, 3, 0, 0), patch(1, 1, 1, 1)), patch(1, 1, 1, 1));
  const auto faults = overlap_faults(mesh);
  ASSERT_EQ(faults.size(), 1u);
  EXPECT_NE(faults[0].message.find("covers the plane 3 times"), std::string::npos) << faults[0].message;
  EXPECT_TRUE(overlaps(mesh, faults[0].index));
}

// Ten triangles round a vertex, two full turns: every shared edge is run both ways (no fold), and its outer rim
// winds twice round the centre.
TEST(PlanarOverlap, AFanThatWindsTwiceIsNamed) {
  TriMesh mesh;
  mesh.vertices.emplace_back(0, 0, 0);
  for (int k = 0; k < 10; ++k) {
    const double angle = 2 * std::numbers::pi * k / 5, radius = k < 5 ? 1.0 : 2.0;
    mesh.vertices.emplace_back(radius * std::cos(angle), radius * std::sin(angle), 0);
  }
  for (Index k = 0; k < 10; ++k) mesh.triangles.push_back({0, 1 + k, 1 + (k + 1) % 10});
  const auto faults = overlap_faults(mesh);
  ASSERT_EQ(faults.size(), 1u);
  EXPECT_TRUE(overlaps(mesh, faults[0].index)) << faults[0].message;
}

// A square cut from the middle of its top side down to its centre (the cut's vertices doubled on its right), two
// squares with vertices of their own side by side and corner to corner, and a square with a square hole: the
// plane is covered once or not at all.
TEST(PlanarOverlap, CutsTouchingPartsAndHolesAreNotOverlaps) {
  TriMesh cut = patch(2, 2, 0, 0);  // vertices (i, j) at 3j + i; the cut runs from (1, 2) = 7 down to (1, 1) = 4
  const auto top = static_cast<Index>(cut.vertices.size());
  cut.vertices.push_back(cut.vertices[7]);
  for (auto& t : cut.triangles) {
    const bool right_of_cut = std::all_of(t.begin(), t.end(), [&](Index v) { return cut.vertices[v].x() >= 1; });
    const bool upper = std::all_of(t.begin(), t.end(), [&](Index v) { return cut.vertices[v].y() >= 1; });
    if (right_of_cut && upper)
      for (Index& v : t)
        if (v == 7) v = top;
  }
  TriMesh hole = patch(3, 3, 0, 0);
  hole.triangles.erase(hole.triangles.begin() + 8, hole.triangles.begin() + 10);  // the middle square (1, 1)
  for (const TriMesh& mesh :
       {cut, joined(patch(1, 1, 0, 0), patch(1, 1, 1, 0)), joined(patch(1, 1, 0, 0), patch(1, 1, 1, 1)), hole}) {
    TriMesh copy = mesh;
    const MeshCheck check = validate_and_orient(copy);
    EXPECT_TRUE(check.status.is_ok()) << check.status.message();
    EXPECT_FALSE(check.t_junction.has_value());
    EXPECT_TRUE(check.overlap_unchecked.empty()) << check.overlap_unchecked;
    EXPECT_FALSE(overlaps(mesh));
  }
}

// Two unit squares side by side, the right one with a vertex at the middle of the shared side (1, 0.5), which lies
// inside the left square's side: converted, with a warning that names the T-junction in the input's vertex numbers
// whatever order the vertices come in (the pipeline validates them renumbered in spatial order).
TEST(PlanarOverlap, ATJunctionIsAWarningInTheInputsNumbers) {
  TriMesh mesh;
  mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {1, 0.5, 0}, {2, 0, 0}, {2, 1, 0}};
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}, {1, 5, 4}, {4, 5, 6}, {4, 6, 2}};
  std::mt19937 rng(7);
  for (int round = 0; round < 5; ++round) {
    std::vector<Index> to(mesh.vertices.size());
    std::iota(to.begin(), to.end(), 0);
    std::shuffle(to.begin(), to.end(), rng);
    TriMesh shuffled;
    shuffled.vertices.resize(mesh.vertices.size());
    for (size_t v = 0; v < to.size(); ++v) shuffled.vertices[to[v]] = mesh.vertices[v];
    for (const auto& t : mesh.triangles) shuffled.triangles.push_back({to[t[0]], to[t[1]], to[t[2]]});
    const ConvertResult result = convert(shuffled, {});
    ASSERT_TRUE(result.status.is_ok()) << result.status.message();
    const std::string side_1_2 = "boundary edge (" + std::to_string(to[1]) + ", " + std::to_string(to[2]) + ")";
    const std::string warning = "vertex " + std::to_string(to[4]) + " lies inside " + side_1_2;
    EXPECT_TRUE(std::any_of(result.warnings.begin(), result.warnings.end(),
                            [&](const std::string& w) { return w.find(warning) != std::string::npos; }))
        << "expected a warning with \"" << warning << "\"";
  }
}

// Two to four patches at random places (some apart, some touching, some overlapping): validation names an
// overlap exactly when some two triangles' interiors meet, and its triangle is one of them.
TEST(PlanarOverlap, AgreesWithEveryPairOfTrianglesOnRandomArrangements) {
  std::mt19937 rng(2026);
  std::uniform_int_distribution<int> size(1, 3), parts(2, 4), quarter(0, 24);
  int overlapping = 0, apart = 0, skipped = 0;
  for (int round = 0; round < 300; ++round) {
    TriMesh mesh;
    const int n = parts(rng);
    for (int p = 0; p < n; ++p) {
      const TriMesh piece = patch(size(rng), size(rng), quarter(rng) / 4.0, quarter(rng) / 4.0, &rng);
      mesh = p == 0 ? piece : joined(mesh, piece);
    }
    const bool expected = overlaps(mesh);
    TriMesh copy = mesh;
    const MeshCheck check = validate_and_orient(copy);
    if (check.t_junction) {  // a part's corner inside another's side: not checked, by design
      ++skipped;
      continue;
    }
    ASSERT_TRUE(check.overlap_unchecked.empty()) << check.overlap_unchecked;
    const auto& faults = check.status.faults();
    ASSERT_EQ(!faults.empty(), expected) << "round " << round << ": " << check.status.message();
    if (!expected) {
      ++apart;
      continue;
    }
    ++overlapping;
    ASSERT_EQ(faults.size(), 1u);
    EXPECT_EQ(faults[0].kind, FaultKind::kOverlappingTriangles);
    EXPECT_TRUE(overlaps(mesh, faults[0].index)) << "round " << round << ": " << faults[0].message;
  }
  EXPECT_GT(overlapping, 50);
  EXPECT_GT(apart, 20);
  EXPECT_LT(skipped, 100);
}

// A fan of triangles round vertex 0 through rim vertices at the angles `angles` (radians, increasing by less than π
// each, the last back to the first plus 2π·turns) and the radii `radii`.
TriMesh fan(const std::vector<double>& angles, const std::vector<double>& radii) {
  TriMesh mesh;
  mesh.vertices.emplace_back(0, 0, 0);
  for (size_t k = 0; k < angles.size(); ++k)
    mesh.vertices.emplace_back(radii[k] * std::cos(angles[k]), radii[k] * std::sin(angles[k]), 0);
  const auto n = static_cast<Index>(angles.size());
  for (Index k = 0; k < n; ++k) mesh.triangles.push_back({0, 1 + k, 1 + (k + 1) % n});
  return mesh;
}

// The shortcut for a boundary of one convex loop (planar_overlap.cpp, one_convex_loop) against the triangulation
// on the same meshes: rectangles with points along their sides (convex, collinear runs: the shortcut must answer),
// polygons on a circle or an ellipse (convex but for rounding), star-shaped polygons (not convex), fans that wind
// twice (every turn left, two turns in all: the shortcut must leave them, and the triangulation names the overlap),
// and the random arrangements of patches above (several loops). Same faults, same T-junction, same reason to skip.
TEST(PlanarOverlap, TheConvexLoopShortcutAnswersAsTheTriangulationDoes) {
  std::mt19937 rng(1224);
  std::uniform_real_distribution<double> unit(0, 1);
  std::uniform_int_distribution<int> small(1, 4), rim(5, 40), quarter(0, 24);
  int shortcut_taken = 0, wound = 0;
  for (int round = 0; round < 500; ++round) {
    const int kind = round % 5;
    TriMesh mesh;
    if (kind == 0) {
      mesh = patch(small(rng), small(rng), quarter(rng) / 4.0 - 3, quarter(rng) / 4.0 - 3, &rng);
    } else if (kind == 1 || kind == 2 || kind == 3) {
      const int n = rim(rng), turns = kind == 3 ? 2 : 1;
      std::vector<double> angles(static_cast<size_t>(n)), radii(static_cast<size_t>(n));
      for (int k = 0; k < n; ++k) {  // evenly spaced, jittered by under half a step: each step under π
        angles[k] = 2 * std::numbers::pi * turns * (k + 0.45 * (unit(rng) - 0.5)) / n;
        const double ellipse = 1 / std::hypot(std::cos(angles[k]), 2 * std::sin(angles[k]));  // x² + 4y² = 1
        radii[k] = kind == 1 ? ellipse : kind == 2 ? 0.3 + unit(rng) : 1 + 0.5 * k / n;
      }
      mesh = fan(angles, radii);
    } else {
      mesh = joined(patch(small(rng), small(rng), 0, 0, &rng),
                    patch(small(rng), small(rng), quarter(rng) / 4.0, quarter(rng) / 4.0, &rng));
    }
    const bool expected = overlaps(mesh);
    ASSERT_FALSE(validate_and_orient(mesh).status.code() == StatusCode::kCancelled);  // counter-clockwise now
    const TriAdjacency adjacency = build_adjacency(mesh);
    const EdgeTopology& topology = adjacency.topology;
    const detail::OverlapCheck fast = detail::check_planar_overlap(mesh, topology, {});
    const detail::OverlapCheck slow =
        detail::check_planar_overlap(mesh, topology, {}, detail::ConvexLoopShortcut::kSkip);
    ASSERT_FALSE(slow.by_convex_loop);
    const Status fast_faults = fast.faults.to_status(), slow_faults = slow.faults.to_status();
    ASSERT_EQ(fast_faults.faults().size(), slow_faults.faults().size()) << "round " << round;
    for (size_t f = 0; f < fast_faults.faults().size(); ++f) {
      EXPECT_EQ(fast_faults.faults()[f].index, slow_faults.faults()[f].index) << "round " << round;
      EXPECT_EQ(fast_faults.faults()[f].message, slow_faults.faults()[f].message) << "round " << round;
    }
    EXPECT_EQ(fast.t_junction.has_value(), slow.t_junction.has_value()) << "round " << round;
    EXPECT_EQ(fast.skipped, slow.skipped) << "round " << round;
    if (!slow.t_junction && slow.skipped.empty()) {
      EXPECT_EQ(!slow.faults.empty(), expected) << "round " << round << ": the triangulation against every pair";
    }
    if (fast.by_convex_loop) {
      ++shortcut_taken;
      EXPECT_FALSE(expected) << "round " << round << ": the shortcut answered a mesh that overlaps itself";
    }
    if (kind == 0) {
      EXPECT_TRUE(fast.by_convex_loop) << "round " << round << ": a rectangle is one convex loop";
    }
    if (kind == 3) {
      ++wound;
      EXPECT_FALSE(fast.by_convex_loop) << "round " << round << ": a loop that winds twice";
      EXPECT_EQ(fast.faults.total(), 1u) << "round " << round;
    }
  }
  EXPECT_GE(shortcut_taken, 150);  // the rectangles and most of the ellipses
  EXPECT_EQ(wound, 100);

  // An L of three squares: one loop, its x components changing sign twice, but one right turn (at (1, 1)): left to
  // the triangulation, though it finds nothing either.
  TriMesh l_shape = patch(2, 2, 0, 0);
  l_shape.triangles.erase(l_shape.triangles.begin() + 6, l_shape.triangles.end());  // the square at (1, 1)
  ASSERT_TRUE(validate_and_orient(l_shape).status.is_ok());
  const TriAdjacency adjacency = build_adjacency(l_shape);
  const detail::OverlapCheck l_check = detail::check_planar_overlap(l_shape, adjacency.topology, {});
  EXPECT_FALSE(l_check.by_convex_loop);
  EXPECT_TRUE(l_check.faults.empty() && l_check.skipped.empty() && !l_check.t_junction);
}

}  // namespace
}  // namespace quadify
