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

}  // namespace
}  // namespace quadify
