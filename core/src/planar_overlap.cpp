#include "planar_overlap.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>
#include <vector>

#include "quadify/geometry.hpp"
#include "retriangulate/cdt.hpp"
#include "retriangulate/predicates.hpp"
#include "triangle_side.hpp"

namespace quadify::detail {
namespace {

std::string pair_text(Index a, Index b) { return "(" + std::to_string(a) + ", " + std::to_string(b) + ")"; }

// A boundary edge as its one triangle runs it, counter-clockwise: the triangle is on its left.
struct BoundaryEdge {
  Index from, to;      // mesh vertices
  Index a = 0, b = 0;  // the same ends as points of the outline (vertices at one position are one point)
  int32_t face;
};

std::vector<BoundaryEdge> boundary_edges(const TriMesh& mesh, const EdgeTopology& topology) {
  std::vector<BoundaryEdge> boundary;
  for (size_t e = 0; e < topology.edges.size(); ++e) {
    if (topology.edge_face_count[e] != 1) continue;
    const int32_t face = topology.edge_faces[e][0];
    const auto [lo, hi] = topology.edges[e];
    boundary.push_back(runs_forward(mesh.triangles[static_cast<size_t>(face)], lo, hi)
                           ? BoundaryEdge{lo, hi, 0, 0, face}
                           : BoundaryEdge{hi, lo, 0, 0, face});
  }
  return boundary;
}

// The outline's points: the boundary vertices, one per position (the smallest vertex id there names it); sets each
// edge's a and b.
void outline_points(const TriMesh& mesh, std::vector<BoundaryEdge>& boundary, std::vector<Point2>& points,
                    std::vector<Index>& names) {
  std::vector<Index> vertices;
  vertices.reserve(2 * boundary.size());
  for (const BoundaryEdge& e : boundary) vertices.push_back(e.from), vertices.push_back(e.to);
  std::sort(vertices.begin(), vertices.end());
  vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
  auto position = [&](Index v) { return std::pair(mesh.vertices[v].x(), mesh.vertices[v].y()); };
  std::vector<Index> by_position(vertices);
  std::sort(by_position.begin(), by_position.end(),
            [&](Index u, Index v) { return std::pair(position(u), u) < std::pair(position(v), v); });
  std::vector<Index> point_of(vertices.size());  // by the vertex's rank in `vertices`
  auto rank = [&](Index v) { return std::lower_bound(vertices.begin(), vertices.end(), v) - vertices.begin(); };
  for (size_t k = 0; k < by_position.size(); ++k) {
    const Index v = by_position[k];
    if (k == 0 || position(by_position[k - 1]) != position(v)) {
      points.emplace_back(position(v).first, position(v).second);
      names.push_back(v);
    }
    point_of[static_cast<size_t>(rank(v))] = static_cast<Index>(points.size() - 1);
  }
  for (BoundaryEdge& e : boundary) {
    e.a = point_of[static_cast<size_t>(rank(e.from))];
    e.b = point_of[static_cast<size_t>(rank(e.to))];
  }
}

// The shortcut for the commonest outline, one convex polygon (a square, a disc): whether the boundary edges make one
// loop through every point of the outline, each once, that turns left or runs straight on at each point and turns
// once round in all. Then the mesh covers no point twice, and the triangulation has nothing to find. The proof:
//  - Off the outline, the cover of a point is the winding number of the loop round it: both are 0 far away, and both
//    change only across a boundary edge, by 1, up on its left (the side of its triangle: planar_overlap.hpp).
//  - The loop's turns are each in [0, π) (left, or 0 when straight on), so its direction turns 2πk in all for some
//    k ≥ 1. The x component of the direction changes sign each time the direction passes a vertical, and a turn
//    under π passes one vertical at most (an edge that is itself vertical sits on one, and the turns before and
//    after it, each under π, reach no other); so the edges' nonzero x components change sign 2k times round the
//    loop, and k = 1 iff they change sign twice.
//  - A closed polygon that never turns right and turns 2π in all has total curvature 2π, so it is convex and simple
//    (Fenchel's theorem): a convex polygon run counter-clockwise once, winding number 1 inside, 0 outside. No point
//    is covered twice, and no point of the outline lies inside another's edge (no T-junction).
// The turns use the exact orientation predicate, exact while no product of two coordinate differences underflows
// or overflows: the shortcut takes only outlines whose nonzero coordinates lie within 2^±100 (differences of distinct
// ones are then at least 2^-152), and leaves any other to the triangulation, which scales them.
bool one_convex_loop(const std::vector<Point2>& points, const std::vector<BoundaryEdge>& boundary) {
  const size_t n = points.size();
  if (n < 3 || boundary.size() != n) return false;
  const double least = std::ldexp(1.0, -100), largest = std::ldexp(1.0, 100);
  for (const Point2& p : points) {
    for (const double c : {std::abs(p.x()), std::abs(p.y())})
      if (c != 0 && !(c >= least && c <= largest)) return false;
  }
  // As many edges as points, none with two leaving one point: one leaves each. One loop iff the walk from point 0
  // comes back to it after n steps and not before.
  constexpr Index kUnset = std::numeric_limits<Index>::max();
  std::vector<Index> next(n, kUnset);
  for (const BoundaryEdge& e : boundary) {
    if (e.a == e.b || next[e.a] != kUnset) return false;
    next[e.a] = e.b;
  }
  std::vector<Index> loop;
  loop.reserve(n);
  for (Index p = 0; loop.size() < n; p = next[p]) {
    if (!loop.empty() && p == 0) return false;
    loop.push_back(p);
  }
  if (next[loop.back()] != 0) return false;
  auto sign = [](double from, double to) { return (to > from) - (to < from); };
  int x_sign_changes = 0, last_x_sign = 0, first_x_sign = 0;
  for (size_t i = 0; i < n; ++i) {
    const Point2& u = points[loop[(i + n - 1) % n]];
    const Point2& v = points[loop[i]];
    const Point2& w = points[loop[(i + 1) % n]];
    const double turn = orient2d(u, v, w);
    if (turn < 0) return false;
    // Straight on, not back: on one line, v → w runs as u → v does.
    if (turn == 0 && (sign(u.x(), v.x()) != sign(v.x(), w.x()) || sign(u.y(), v.y()) != sign(v.y(), w.y())))
      return false;
    const int x_sign = sign(v.x(), w.x());
    if (x_sign == 0) continue;
    if (last_x_sign != 0 && x_sign != last_x_sign) ++x_sign_changes;
    if (first_x_sign == 0) first_x_sign = x_sign;
    last_x_sign = x_sign;
  }
  if (last_x_sign != first_x_sign) ++x_sign_changes;  // round the loop's end
  return x_sign_changes == 2;
}

}  // namespace

OverlapCheck check_planar_overlap(const TriMesh& mesh, const EdgeTopology& topology, const RunControl& control,
                                  ConvexLoopShortcut shortcut) {
  OverlapCheck check;
  std::vector<BoundaryEdge> boundary = boundary_edges(mesh, topology);
  if (boundary.empty()) return check;
  std::vector<Point2> points;
  std::vector<Index> names;
  outline_points(mesh, boundary, points, names);
  if (shortcut == ConvexLoopShortcut::kTake && one_convex_loop(points, boundary)) {
    check.by_convex_loop = true;
    return check;
  }

  // The outline's segments, each once, with its net count: boundary edges running it from its smaller point to its
  // larger, less those running it back (a cut's two sides cancel; two triangles on one side add up).
  struct Segment {
    Index lo, hi;
    int net;
    size_t edge;  // one boundary edge on it, for messages
  };
  std::vector<Segment> segments;
  segments.reserve(boundary.size());
  for (size_t i = 0; i < boundary.size(); ++i) {
    const BoundaryEdge& e = boundary[i];
    segments.push_back({std::min(e.a, e.b), std::max(e.a, e.b), e.a < e.b ? 1 : -1, i});
  }
  std::sort(segments.begin(), segments.end(), [](const Segment& x, const Segment& y) {
    return std::tie(x.lo, x.hi, x.edge) < std::tie(y.lo, y.hi, y.edge);
  });
  size_t unique = 0;
  for (size_t i = 0; i < segments.size(); ++i) {
    if (unique > 0 && segments[unique - 1].lo == segments[i].lo && segments[unique - 1].hi == segments[i].hi)
      segments[unique - 1].net += segments[i].net;
    else
      segments[unique++] = segments[i];
  }
  segments.resize(unique);
  std::vector<std::array<Index, 2>> ends(segments.size());
  for (size_t s = 0; s < segments.size(); ++s) ends[s] = {segments[s].lo, segments[s].hi};

  Triangulation cdt;
  const Status status = constrained_delaunay(points, ends, &control, cdt, names);
  if (status.code() == StatusCode::kCancelled) {
    check.cancelled = true;
    return check;
  }
  auto edge_text = [&](const Segment& s) {
    const BoundaryEdge& e = boundary[s.edge];
    return "boundary edge " + pair_text(e.from, e.to);
  };
  if (!status.is_ok()) {
    if (cdt.conflict && cdt.conflict->crosses >= 0) {
      const Segment& s = segments[cdt.conflict->segment];
      const Segment& t = segments[static_cast<size_t>(cdt.conflict->crosses)];
      // Short: the gRPC trailers keep 200 characters of a fault's message.
      check.faults.add(FaultKind::kOverlappingTriangles, boundary[s.edge].face,
                       "triangles " + std::to_string(boundary[t.edge].face) + " and " +
                           std::to_string(boundary[s.edge].face) + " overlap: their " + edge_text(t) + " and " +
                           edge_text(s) + " cross");
    } else if (cdt.conflict && cdt.conflict->through >= 0) {
      const BoundaryEdge& e = boundary[segments[cdt.conflict->segment].edge];
      check.t_junction = TJunction{names[static_cast<size_t>(cdt.conflict->through)], e.from, e.to};
    } else if (!status.faults().empty() && status.faults()[0].kind == FaultKind::kCoordinateRange) {
      check.skipped =
          "not checked for overlaps: a boundary coordinate is too near 0 beside the largest for exact "
          "predicates";
    } else {
      check.skipped = "not checked for overlaps: its boundary did not triangulate";
    }
    return check;
  }

  // The net count of boundary edges running u → v, or 0 where no segment lies.
  auto net = [&](Index u, Index v) {
    const Index lo = std::min(u, v), hi = std::max(u, v);
    const auto it = std::lower_bound(
        segments.begin(), segments.end(), std::pair(lo, hi),
        [](const Segment& s, const std::pair<Index, Index>& key) { return std::pair(s.lo, s.hi) < key; });
    if (it == segments.end() || it->lo != lo || it->hi != hi) return 0;
    return u == lo ? it->net : -it->net;
  };
  // The cover of each piece: 0 beyond the hull; across side u → v of triangle t (t on its left), the cover
  // changes by the boundary edges running u → v (their triangles are on t's side) less those running v → u.
  const size_t n = cdt.triangles.size();
  constexpr int kUnknown = std::numeric_limits<int>::min();
  std::vector<int> cover(n, kUnknown);
  std::vector<int32_t> stack;
  for (size_t seed = 0; seed < n && stack.empty(); ++seed) {
    for (int k = 0; k < 3 && stack.empty(); ++k) {
      if (cdt.neighbor[seed][k] != kNone) continue;
      cover[seed] = net(cdt.triangles[seed][k], cdt.triangles[seed][(k + 1) % 3]);
      stack.push_back(static_cast<int32_t>(seed));
    }
  }
  bool consistent = true;
  while (!stack.empty()) {
    const auto t = static_cast<size_t>(stack.back());
    stack.pop_back();
    for (int k = 0; k < 3; ++k) {
      const Index u = cdt.triangles[t][k], v = cdt.triangles[t][(k + 1) % 3];
      const int change = cdt.constrained[t][k] ? net(u, v) : 0;
      const int32_t nb = cdt.neighbor[t][k];
      const int expected = nb == kNone ? 0 : cover[t] - change;
      if (nb == kNone) {
        consistent &= cover[t] == change;
      } else if (cover[static_cast<size_t>(nb)] == kUnknown) {
        cover[static_cast<size_t>(nb)] = expected;
        stack.push_back(nb);
      } else {
        consistent &= cover[static_cast<size_t>(nb)] == expected;
      }
    }
  }
  // The boundary edges of a mesh close up (at each vertex as many run in as out), so every way round gives one
  // count; if not, the counts mean nothing, and the check says so rather than name a triangle.
  if (!consistent || std::count(cover.begin(), cover.end(), kUnknown) > 0) {
    check.skipped = "not checked for overlaps: its boundary does not close up";
    return check;
  }

  // A piece covered twice or more is bounded by some side across which the cover drops (beyond the hull it is 0),
  // and a boundary edge on that side has its triangle in the piece: that triangle overlaps others.
  for (size_t t = 0; t < n; ++t) {
    if (cover[t] <= 1) continue;
    for (int k = 0; k < 3; ++k) {
      const int32_t nb = cdt.neighbor[t][k];
      if (!cdt.constrained[t][k] || nb == kNone || cover[static_cast<size_t>(nb)] >= cover[t]) continue;
      const Index u = cdt.triangles[t][k], v = cdt.triangles[t][(k + 1) % 3];
      for (const BoundaryEdge& e : boundary) {
        if (e.a != u || e.b != v) continue;
        check.faults.add(FaultKind::kOverlappingTriangles, e.face,
                         "triangle " + std::to_string(e.face) + " overlaps others: the mesh covers the plane " +
                             std::to_string(cover[t]) + " times beside its boundary edge " + pair_text(e.from, e.to));
        return check;
      }
    }
  }
  return check;
}

}  // namespace quadify::detail
