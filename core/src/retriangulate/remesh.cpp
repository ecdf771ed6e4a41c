// remesh_along_field (retriangulate.hpp): the input's boundary, tagged edges and region borders kept as segments, new
// interior points placed along the field (point_placement.hpp), a constrained Delaunay triangulation of both (cdt.hpp),
// the points relaxed on it and triangulated again, and the triangles inside the domain, each with the region it lies
// in. Then the seams' and the boundary strip's leftovers: where greedy's pairing of the result leaves two triangles
// near each other, a quad template's points (1:3 or 2:4, place_seam_templates) make them and the quads between them
// quads only, and the points are inserted into the triangulation (insert_points). Last, the new points are relaxed on
// the quads the triangles will form (relax_new_points): the final triangles paired as the pipeline pairs them (greedy
// then repair, scored with the field where each point was placed), and each new point moved a few times toward the mean
// of its quad neighbours' centre and of where its quads put it for squares along the field (relax_on_quads), then,
// where one of its quads is still far from square, searched toward a lower summed score of its quads without making
// the worst of them worse (descend_on_quads); the triangles kept as they are (none inverted or near collinear). So the
// quads a conversion reports are made of remesh's own points placed and then relaxed on those quads: the kept vertices
// (the input's boundary, tagged edges and region borders) never move, and the input's interior vertices are not among
// the output's.
#include <algorithm>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "quad_descent.hpp"
#include "quadify/geometry.hpp"
#include "quadify/pairing.hpp"
#include "quadify/quality.hpp"
#include "quadify/repair.hpp"
#include "quadify/retriangulate.hpp"
#include "quadify/surface.hpp"
#include "quadify/validation.hpp"
#include "retriangulate/cdt.hpp"
#include "retriangulate/point_placement.hpp"
#include "retriangulate/predicates.hpp"

namespace quadify {
namespace {

constexpr std::string_view kWhat = "retriangulate remesh: ";
// A seam template's points: at least this·h (L∞, the field's frame) from every other point (the lattice's 0.7, or
// 0.5 after its relaxation, would keep most templates out of the strips where they belong) and from a kept segment.
constexpr double kTemplateSpacing = 0.35;
constexpr double kTemplateClearance = 0.5;
constexpr double kHangingDegrees = 135;  // a 2:4 template's pentagon bends at least this at its hanging vertex
constexpr int kQuadRelaxPasses = 5;      // of the new points on their quads (relax_on_quads)

Status remesh_fault(FaultKind kind, int64_t index, std::string message) {
  return Status::invalid({Fault{kind, index, std::string(kWhat) + std::move(message)}}, 1);
}

// A triangulation's status as remesh's: a fault in it is ours (the kept edges alone triangulate: outline_fault).
Status triangulation_status(Status status) {
  if (status.is_ok() || status.code() == StatusCode::kCancelled) return status;
  return Status(StatusCode::kInternal, std::string(kWhat) + "the triangulation failed: " + status.message());
}

bool cancelled(const RunControl* control) { return control != nullptr && control->cancelled && control->cancelled(); }

// The input's edges that the remesh keeps: boundary edges, region borders and tagged edges (edge ids, ascending).
Status kept_edges(const TriMesh& mesh, const EdgeTopology& topology, std::vector<int32_t>& edges) {
  std::vector<uint8_t> keep(topology.edges.size(), 0);
  for (size_t e = 0; e < topology.edges.size(); ++e) {
    const auto faces = topology.edge_faces[e];
    keep[e] = topology.edge_face_count[e] == 1 ||
              (!mesh.regions.empty() && faces[1] != kNone &&
               mesh.regions[static_cast<size_t>(faces[0])] != mesh.regions[static_cast<size_t>(faces[1])]);
  }
  for (size_t k = 0; k < mesh.tagged_edges.size(); ++k) {
    const TaggedEdge& tagged = mesh.tagged_edges[k];
    const int32_t e = find_edge(topology, tagged.v0, tagged.v1);
    if (e == kNone) {
      return remesh_fault(FaultKind::kBadConstrainedEdge, static_cast<int64_t>(k),
                          "tagged edge " + std::to_string(k) + " (" + std::to_string(tagged.v0) + ", " +
                              std::to_string(tagged.v1) + ") is not an edge of the mesh");
    }
    keep[static_cast<size_t>(e)] = 1;
  }
  edges.clear();
  for (size_t e = 0; e < keep.size(); ++e)
    if (keep[e]) edges.push_back(static_cast<int32_t>(e));
  return Status::ok();
}

// Labels the triangles of `cdt` by the input triangle they lie in. The segments cut the triangulation into pieces
// (flood fill across unconstrained sides), each inside one region of the input or outside it: a piece lies on the
// side of its first constrained side (a, b) where the triangle of the piece is, which is the side of the input
// triangle on edge (kept[a], kept[b]) that lies to the left of a → b (the triangle's side is a → b counter-clockwise),
// if there is one (none: outside, across a boundary edge). Per triangle: the input triangle, or kNone outside.
std::vector<int32_t> input_triangle_of_pieces(const detail::Triangulation& cdt, const TriMesh& mesh,
                                              const EdgeTopology& topology, std::span<const Index> kept) {
  const size_t n = cdt.triangles.size();
  std::vector<int32_t> located(n, kNone);
  std::vector<uint8_t> seen(n, 0);
  std::vector<uint32_t> stack, members;
  // The input triangle left of a → b (kept numbering), or kNone.
  auto left_of = [&](Index a, Index b) {
    const Index A = kept[a], B = kept[b];
    const int32_t e = find_edge(topology, A, B);
    if (e == kNone) return kNone;
    for (int32_t f : topology.edge_faces[static_cast<size_t>(e)]) {
      if (f == kNone) continue;
      const auto& tri = mesh.triangles[static_cast<size_t>(f)];
      Index third = tri[0];
      for (Index v : tri)
        if (v != A && v != B) third = v;
      if (detail::orient2d(xy(mesh.vertices[A]), xy(mesh.vertices[B]), xy(mesh.vertices[third])) > 0) return f;
    }
    return kNone;
  };
  for (size_t seed = 0; seed < n; ++seed) {
    if (seen[seed]) continue;
    members.clear();
    stack.assign(1, static_cast<uint32_t>(seed));
    seen[seed] = 1;
    int32_t inside = kNone;
    bool decided = false;
    while (!stack.empty()) {
      const uint32_t t = stack.back();
      stack.pop_back();
      members.push_back(t);
      for (int k = 0; k < 3; ++k) {
        if (cdt.constrained[t][k]) {
          if (!decided) inside = left_of(cdt.triangles[t][k], cdt.triangles[t][(k + 1) % 3]), decided = true;
          continue;
        }
        const int32_t across = cdt.neighbor[t][k];
        if (across == kNone || seen[static_cast<size_t>(across)]) continue;
        seen[static_cast<size_t>(across)] = 1;
        stack.push_back(static_cast<uint32_t>(across));
      }
    }
    for (uint32_t t : members) located[t] = inside;
  }
  return located;
}

// The fault in the outline the kept edges draw, if any: the constrained triangulation of the kept vertices and edges
// alone (a few thousand at 1M triangles), so that the full one, with the placed points, fails only on our own fault.
// Faults are the input's, in its numbers: an edge's at a triangle on it, a vertex's at a triangle of the vertex.
Status outline_fault(const TriMesh& mesh, const EdgeTopology& topology, const std::vector<int32_t>& edges,
                     const std::vector<Index>& kept, const std::vector<std::array<Index, 2>>& segments,
                     const RunControl* control) {
  std::vector<Point2> points(kept.size());
  for (size_t k = 0; k < kept.size(); ++k) points[k] = xy(mesh.vertices[kept[k]]);
  detail::Triangulation outline;
  Status status = detail::constrained_delaunay(points, segments, control, outline, kept);
  if (status.is_ok() || status.code() == StatusCode::kCancelled) return status;
  if (status.code() != StatusCode::kInvalidArgument || status.faults().empty())
    return Status(StatusCode::kInternal, std::string(kWhat) + "the outline did not triangulate: " + status.message());
  const Fault& fault = status.faults()[0];
  const auto index = static_cast<size_t>(fault.index);
  if (fault.kind == FaultKind::kBadConstrainedEdge && fault.index >= 0 && index < edges.size()) {
    // Short: the gRPC trailers keep 200 characters of a fault's message.
    return remesh_fault(FaultKind::kOverlappingTriangles, topology.edge_faces[static_cast<size_t>(edges[index])][0],
                        fault.message + ": kept edges (input vertex numbers) may not cross or touch other vertices");
  }
  int64_t triangle = -1;
  if (fault.index >= 0 && index < kept.size()) {
    const Index vertex = kept[index];
    for (size_t t = 0; t < mesh.triangles.size() && triangle < 0; ++t)
      for (Index v : mesh.triangles[t])
        if (v == vertex) triangle = static_cast<int64_t>(t);
  }
  return remesh_fault(fault.kind, triangle, fault.message);
}

// Eq. 8's candidates (at context.weight) of the remeshed triangles `mesh` in score_candidates' order, the field read at
// each of its vertices where the placement put it; only the pairs with a triangle `touching` marks, if given.
std::vector<Candidate> scored_candidates(const TriMesh& mesh, const TriAdjacency& adjacency,
                                         const detail::PointPlacement& placement, const RetriangulationContext& context,
                                         std::span<const uint8_t> touching = {}) {
  SurfaceField sampled;
  sampled.at = ValuesAt::kVertex;
  sampled.values.resize(mesh.vertices.size());
  for (size_t v = 0; v < mesh.vertices.size(); ++v) {
    const Point2 u = placement.direction_of(static_cast<Index>(v));
    sampled.values[v] = Point3(u.x(), u.y(), 0);
  }
  const MeshField field = std::move(sampled);
  const FieldView view(field, mesh, context.threads);
  std::vector<Candidate> candidates;
  score_candidates(mesh, adjacency, view, context.weight, candidates, RunControl{}, context.threads,
                   std::numeric_limits<double>::infinity(), {}, nullptr, nullptr, touching);
  return candidates;
}

std::vector<Candidate> sorted(std::vector<Candidate> candidates, const RetriangulationContext& context) {
  sort_candidates(candidates, context.threads);
  return candidates;
}

// The candidates of `mesh`, the remeshed triangles `before` changed in a few places (the seam templates' points
// inserted), from `scored`, those of `before`: its pairs of triangles that kept their slot and corners, and the pairs
// with a triangle that did not scored anew; the same list, in the same order, as scoring `mesh` afresh gives (the
// kept triangles keep their numbers and so their order, the field at their corners is the same, and eq. 8 reads only
// the two triangles).
std::vector<Candidate> rescored_candidates(const TriMesh& mesh, const TriAdjacency& adjacency,
                                           std::span<const std::array<Index, 3>> before, std::vector<Candidate> scored,
                                           const detail::PointPlacement& placement,
                                           const RetriangulationContext& context) {
  std::vector<uint8_t> changed(mesh.triangles.size(), 1);
  for (size_t t = 0; t < std::min(before.size(), changed.size()); ++t) changed[t] = mesh.triangles[t] != before[t];
  std::erase_if(scored, [&](const Candidate& c) { return changed[c.t0] || changed[c.t1]; });
  const std::vector<Candidate> fresh = scored_candidates(mesh, adjacency, placement, context, changed);
  std::vector<Candidate> merged(scored.size() + fresh.size());
  std::merge(scored.begin(), scored.end(), fresh.begin(), fresh.end(), merged.begin(),
             [](const Candidate& a, const Candidate& b) { return std::pair(a.t0, a.t1) < std::pair(b.t0, b.t1); });
  return merged;
}

// The side of triangle `t` across which `neighbour` lies (adjacency.neighbor's numbering), or -1.
int side_toward(const TriAdjacency& adjacency, size_t t, int32_t neighbour) {
  for (int k = 0; k < 3; ++k)
    if (adjacency.neighbor[t][k] == neighbour) return k;
  return -1;
}

// Quad templates where greedy's pairing of the remeshed triangles `mesh` (`mate`) leaves two triangles near each other
// (where fronts of different column counts meet, or the lattice's first row meets the boundary strip: each column
// gained a leftover), their points added to the placement (to be inserted into the triangulation; point_placement.hpp
// says where they go).
// Each replaces two leftovers and the quads between them with quads only:
// - 1:3, leftovers t and s on opposite sides of one quad Q = a + b: the hexagon t + Q + s becomes four quads;
// - 2:4, t beside quad Q_t and s beside quad Q_s, Q_t and Q_s sharing a side: the octagon of the pentagons
//   P_t = t + Q_t and P_s = s + Q_s becomes six quads; of the octagons at t, the one of the largest quads (the
//   coarse cells, which the template refines toward the fine ones).
// First every 1:3, then every 2:4 (a leftover, a quad, is in one template at most). How many templates it placed.
size_t place_seam_templates(const TriMesh& mesh, const TriAdjacency& adjacency, std::span<const int32_t> mate,
                            detail::PointPlacement& placement) {
  std::vector<uint8_t> used(mesh.triangles.size(), 0);
  auto at = [&](Index v) { return xy(mesh.vertices[v]); };
  auto free_quad = [&](int32_t a) {
    return a != kNone && mate[static_cast<size_t>(a)] != kNone && !used[static_cast<size_t>(a)] &&
           !used[static_cast<size_t>(mate[static_cast<size_t>(a)])];
  };
  auto free_leftover = [&](int32_t s) {
    return s != kNone && mate[static_cast<size_t>(s)] == kNone && !used[static_cast<size_t>(s)];
  };
  size_t added = 0;
  // Inserts a template's points (or none, if one would come too near another point or a segment) and marks its
  // triangles used: the leftovers either way, the quads if it was placed.
  auto place = [&](std::span<const Point2> points, std::span<const Index> near, std::span<const int32_t> leftovers,
                   std::span<const int32_t> quads) {
    for (int32_t x : leftovers) used[static_cast<size_t>(x)] = 1;
    if (!placement.insert_points(points, near, kTemplateClearance, kTemplateSpacing)) return;
    for (int32_t x : quads) used[static_cast<size_t>(x)] = 1;
    ++added;
  };
  // The 1:3 template at leftover t across its side k.
  auto one_to_three = [&](size_t t, int k) {
    const int32_t a = adjacency.neighbor[t][k];
    if (!free_quad(a)) return;
    const int32_t b = mate[static_cast<size_t>(a)];
    for (int j = 0; j < 3; ++j) {
      const int32_t s = adjacency.neighbor[static_cast<size_t>(b)][j];
      if (s == a || static_cast<size_t>(s) == t || !free_leftover(s)) continue;
      const std::array<Index, 4> q = quad_of(mesh, static_cast<Index>(a),
                                             side_toward(adjacency, static_cast<size_t>(a), b), static_cast<Index>(b));
      const auto& T = mesh.triangles[t];
      const auto& S = mesh.triangles[static_cast<size_t>(s)];
      const int side_of_s = side_toward(adjacency, static_cast<size_t>(s), b);
      const Index t0 = T[k], t1 = T[(k + 1) % 3], s0 = S[side_of_s], s1 = S[(side_of_s + 1) % 3];
      int first = -1;  // Q's corners q[first], q[first + 1] are t's side (t1, t0)
      for (int m = 0; m < 4; ++m)
        if (q[m] == t1 && q[(m + 1) % 4] == t0) first = m;
      if (first < 0 || q[(first + 2) % 4] != s1 || q[(first + 3) % 4] != s0) continue;  // not opposite sides
      const std::array<Point2, 2> points = detail::one_to_three_points({at(t1), at(t0), at(s1), at(s0)});
      const std::array<Index, 2> near = {t0, s0};
      place(points, near, std::array{static_cast<int32_t>(t), s}, std::array{a, b});
      return;
    }
  };
  // The pentagon of leftover t and the quad {a, b} across its side k, counter-clockwise from side (x, y) of the quad
  // (all zero if that is not one of its sides).
  auto pentagon = [&](size_t t, int k, int32_t a, int32_t b, Index x, Index y) {
    const std::array<Index, 4> q =
        quad_of(mesh, static_cast<Index>(a), side_toward(adjacency, static_cast<size_t>(a), b), static_cast<Index>(b));
    const auto& T = mesh.triangles[t];
    const Index t0 = T[k], t1 = T[(k + 1) % 3], apex = T[(k + 2) % 3];
    std::array<Index, 5> p{};
    for (int m = 0; m < 4; ++m)
      if (q[m] == t1 && q[(m + 1) % 4] == t0) p = {t1, apex, t0, q[(m + 2) % 4], q[(m + 3) % 4]};
    for (int m = 0; m < 5; ++m)
      if ((p[m] == x && p[(m + 1) % 5] == y) || (p[m] == y && p[(m + 1) % 5] == x)) {
        std::rotate(p.begin(), p.begin() + m, p.end());
        return p;
      }
    return std::array<Index, 5>{};
  };
  auto area = [&](int32_t x) {
    const auto [p, q, r] = corners(mesh.vertices, mesh.triangles[static_cast<size_t>(x)]);
    return std::abs(cross(xy(q) - xy(p), xy(r) - xy(p)));
  };
  // The 2:4 template at leftover t.
  auto two_to_four = [&](size_t t) {
    double best = 0;
    std::array<Point2, 3> best_points;
    std::array<Index, 3> best_near{};
    std::array<int32_t, 4> best_quads{};
    int32_t best_s = kNone;
    for (int k = 0; k < 3; ++k) {
      const int32_t a = adjacency.neighbor[t][k];
      if (!free_quad(a)) continue;
      const int32_t b = mate[static_cast<size_t>(a)];
      for (int32_t x : {a, b}) {
        for (int j = 0; j < 3; ++j) {
          const int32_t c = adjacency.neighbor[static_cast<size_t>(x)][j];
          if (c == a || c == b || static_cast<size_t>(c) == t || !free_quad(c)) continue;
          const int32_t d = mate[static_cast<size_t>(c)];
          if (d == a || d == b || static_cast<size_t>(d) == t) continue;
          const auto& X = mesh.triangles[static_cast<size_t>(x)];
          const Index e0 = X[j], e1 = X[(j + 1) % 3];  // the side Q_t and Q_s share
          const std::array<Index, 5> pt = pentagon(t, k, a, b, e0, e1);
          if (pt[0] == pt[1]) continue;
          for (int32_t y : {c, d}) {
            for (int m = 0; m < 3; ++m) {
              const int32_t s = adjacency.neighbor[static_cast<size_t>(y)][m];
              if (static_cast<size_t>(s) == t || !free_leftover(s)) continue;
              const std::array<Index, 5> ps = pentagon(
                  static_cast<size_t>(s), side_toward(adjacency, static_cast<size_t>(s), y), y, y == c ? d : c, e0, e1);
              if (ps[0] == ps[1]) continue;
              if (std::any_of(ps.begin() + 2, ps.end(),
                              [&](Index v) { return std::find(pt.begin(), pt.end(), v) != pt.end(); }))
                continue;  // the pentagons share more than their side: not an octagon
              const auto corners_of = [&](const std::array<Index, 5>& p) {
                return std::array<Point2, 5>{at(p[0]), at(p[1]), at(p[2]), at(p[3]), at(p[4])};
              };
              const std::optional<Point2> in_t = detail::two_to_four_point(corners_of(pt), kHangingDegrees);
              const std::optional<Point2> in_s = detail::two_to_four_point(corners_of(ps), kHangingDegrees);
              const double size = area(a) + area(b) + area(c) + area(d);
              if (!in_t || !in_s || size <= best) continue;
              best = size, best_s = s, best_quads = {a, b, c, d};
              best_points = {*in_t, *in_s, 0.5 * (at(e0) + at(e1))};
              best_near = {pt[0], ps[0], e0};
            }
          }
        }
      }
    }
    if (best_s != kNone) place(best_points, best_near, std::array{static_cast<int32_t>(t), best_s}, best_quads);
  };
  for (size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int k = 0; k < 3 && free_leftover(static_cast<int32_t>(t)); ++k) one_to_three(t, k);
  for (size_t t = 0; t < mesh.triangles.size(); ++t)
    if (free_leftover(static_cast<int32_t>(t))) two_to_four(t);
  return added;
}

// The new points of `out` (its vertices from `kept` on) relaxed on the quads its triangles pair into: its candidates
// (`candidates`, sorted), greedy then repair (relax_on_quads).
void relax_new_points(TriMesh& out, const TriAdjacency& adjacency, const std::vector<Candidate>& candidates,
                      size_t kept, const detail::PointPlacement& placement, const RetriangulationContext& context) {
  Pairing pairing = repair_pairing(out, adjacency, candidates, pair_greedy(out.triangles.size(), candidates),
                                   RunControl{}, RepairLimits{}, context.threads);
  const QuadMesh paired = assemble(out, adjacency, pairing, {}, context.threads);
  std::vector<Point2> direction(out.vertices.size());
  for (size_t v = 0; v < out.vertices.size(); ++v) direction[v] = placement.direction_of(static_cast<Index>(v));
  detail::relax_on_quads(out, kept, paired, direction, kQuadRelaxPasses, context.threads);
  detail::descend_on_quads(out, kept, paired, direction, context.threads);
}

// The first remeshed triangle that validation would refuse as collinear (|2·area| <= kZeroAreaTolerance · longest
// edge², validation.cpp's test), as the input's fault at the input triangle it lies in (`source`, out's triangles'):
// where the kept boundary's edges differ in length by many orders of magnitude (an edge of 1e-8 beside a vertex 1e10
// away), the lattice's spacing puts no point near the short edge, and its triangle reaches across to the far vertex.
Status sliver_fault(const TriMesh& out, const std::vector<int32_t>& source) {
  for (size_t t = 0; t < out.triangles.size(); ++t) {
    const auto [pa, pb, pc] = corners(out.vertices, out.triangles[t]);
    const double longest2 = std::max({(pb - pa).squaredNorm(), (pc - pb).squaredNorm(), (pa - pc).squaredNorm()});
    if (std::abs(cross(pb - pa, pc - pa)) > kZeroAreaTolerance * longest2) continue;
    return remesh_fault(FaultKind::kZeroArea, source[t],
                        "the remeshed triangles in input triangle " + std::to_string(source[t]) +
                            " would have zero area: the boundary's edge lengths differ too much there (by " +
                            "orders of magnitude) to place points between them; convert without remesh, or "
                            "refine the boundary");
  }
  return Status::ok();
}

}  // namespace

Status remesh_along_field(const TriMesh& mesh, const TriAdjacency& adjacency, const FieldView& field,
                          const RetriangulationContext& context, TriMesh& out, RetriangulationStats& stats) {
  if (!is_planar(mesh.vertices) || !field.is_planar())
    return remesh_fault(FaultKind::kBadOption, -1, "planar meshes only");
  const EdgeTopology& topology = adjacency.topology;
  std::vector<int32_t> edges;
  if (Status status = kept_edges(mesh, topology, edges); !status.is_ok()) return status;

  // The kept vertices, in the input's order, become out's first vertices.
  std::vector<int32_t> kept_index(mesh.vertices.size(), kNone);
  for (int32_t e : edges)
    for (Index v : topology.edges[static_cast<size_t>(e)]) kept_index[v] = 0;
  std::vector<Index> kept;
  for (size_t v = 0; v < mesh.vertices.size(); ++v) {
    if (kept_index[v] == kNone) continue;
    kept_index[v] = static_cast<int32_t>(kept.size());
    kept.push_back(static_cast<Index>(v));
  }
  std::vector<std::array<Index, 2>> input_segments, segments;
  for (int32_t e : edges) {
    const auto& ends = topology.edges[static_cast<size_t>(e)];
    input_segments.push_back(ends);
    segments.push_back({static_cast<Index>(kept_index[ends[0]]), static_cast<Index>(kept_index[ends[1]])});
  }

  // Two kept vertices at one point (boundaries that touch there) cannot both be vertices of one triangulation.
  std::vector<Index> by_position(kept);
  auto position = [&](Index v) { return std::pair(mesh.vertices[v].x(), mesh.vertices[v].y()); };
  std::sort(by_position.begin(), by_position.end(),
            [&](Index a, Index b) { return std::pair(position(a), a) < std::pair(position(b), b); });
  for (size_t k = 1; k < by_position.size(); ++k) {
    if (position(by_position[k - 1]) != position(by_position[k])) continue;
    return remesh_fault(FaultKind::kBadOption, by_position[k],
                        "boundary vertices " + std::to_string(by_position[k - 1]) + " and " +
                            std::to_string(by_position[k]) + " are at the same point: the boundary touches itself");
  }

  // The kept edges alone must triangulate: a kept edge through another kept vertex (a T-junction: the mesh does not
  // conform there, which validation lets pass with a warning) or two that cross (a tagged edge or region border
  // across another) is the input's fault, named in its vertex numbers. Validation has refused any input that overlaps
  // itself, so the triangles inside the kept edges cover what the input's did.
  if (Status status = outline_fault(mesh, topology, edges, kept, segments, context.control); !status.is_ok())
    return status;

  const detail::PlacementInput placement_input{mesh,           adjacency,       field,          kept,
                                               input_segments, context.control, context.threads};
  detail::PointPlacement placement(placement_input);
  std::vector<Point2> points;
  detail::Triangulation cdt;
  auto triangulate = [&] {
    points.assign(kept.size() + placement.points().size(), Point2::Zero());
    for (size_t k = 0; k < kept.size(); ++k) points[k] = xy(mesh.vertices[kept[k]]);
    std::copy(placement.points().begin(), placement.points().end(),
              points.begin() + static_cast<std::ptrdiff_t>(kept.size()));
    return triangulation_status(detail::constrained_delaunay(points, segments, context.control, cdt));
  };
  if (!placement.place()) return Status::cancelled("cancelled while placing the remesh's points");
  if (Status status = triangulate(); !status.is_ok()) return status;
  // The lattice relaxed on the first triangulation's neighbours, then triangulated anew.
  if (!placement.relax(cdt.triangles)) return Status::cancelled("cancelled while relaxing the remesh's points");
  if (Status status = triangulate(); !status.is_ok()) return status;
  if (cancelled(context.control)) return Status::cancelled("cancelled while remeshing");

  // The triangles inside the domain, each with its region, and the tagged edges in out's numbering.
  std::vector<int32_t> out_source;  // the input triangle each of out's lies in
  auto assemble_out = [&] {
    const std::vector<int32_t> source = input_triangle_of_pieces(cdt, mesh, topology, kept);
    out = {};
    out_source.clear();
    out.vertices.reserve(points.size());
    for (Index v : kept) out.vertices.push_back(mesh.vertices[v]);
    const double z = mesh.vertices.empty() ? 0.0 : mesh.vertices.front().z();
    for (const Point2& p : placement.points()) out.vertices.emplace_back(p.x(), p.y(), z);
    for (size_t t = 0; t < cdt.triangles.size(); ++t) {
      if (source[t] == kNone) continue;
      out.triangles.push_back(cdt.triangles[t]);
      out_source.push_back(source[t]);
      if (!mesh.regions.empty()) out.regions.push_back(mesh.regions[static_cast<size_t>(source[t])]);
    }
    for (const TaggedEdge& tagged : mesh.tagged_edges)
      out.tagged_edges.push_back(
          {static_cast<Index>(kept_index[tagged.v0]), static_cast<Index>(kept_index[tagged.v1]), tagged.tag});
  };
  assemble_out();
  // Greedy's pairing of it, for the seam templates; its candidates kept for relax_new_points.
  TriAdjacency out_adjacency = build_adjacency(out, context.threads);
  std::vector<Candidate> candidates = scored_candidates(out, out_adjacency, placement, context);
  const std::vector<int32_t> mate = pair_greedy(out.triangles.size(), sorted(candidates, context)).mate;
  const size_t triangulated = points.size();
  if (place_seam_templates(out, out_adjacency, mate, placement) > 0) {
    const std::vector<std::array<Index, 3>> before = std::move(out.triangles);
    // The templates' few points inserted into the triangulation (where one cannot be, a bug, all are triangulated
    // again: `points` are then kept + placement.points(), what triangulate() reads).
    points.insert(points.end(), placement.points().begin() + static_cast<std::ptrdiff_t>(triangulated - kept.size()),
                  placement.points().end());
    if (Status status =
            triangulation_status(detail::insert_or_triangulate(points, triangulated, segments, context.control, cdt));
        !status.is_ok())
      return status;
    if (cancelled(context.control)) return Status::cancelled("cancelled while remeshing");
    assemble_out();
    cdt = {};            // out holds its triangles now: its memory is the scoring's and the relaxation's below
    out_adjacency = {};  // the seam pass's, freed before out's is built (read only by the relaxation)
    if (context.relax_on_quads) {
      out_adjacency = build_adjacency(out, context.threads);
      candidates = rescored_candidates(out, out_adjacency, before, std::move(candidates), placement, context);
    }
  }
  // The input's fault, if any, before the relaxation (which makes no triangle near collinear, and moves none of its
  // corners where one is).
  if (Status status = sliver_fault(out, out_source); !status.is_ok()) return status;
  if (context.relax_on_quads)
    relax_new_points(out, out_adjacency, sorted(std::move(candidates), context), kept.size(), placement, context);
  if (cancelled(context.control)) return Status::cancelled("cancelled while remeshing");
  stats.vertices_added = placement.points().size();
  return Status::ok();
}

}  // namespace quadify
