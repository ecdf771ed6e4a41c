// remesh_along_field (retriangulate.hpp): the input's boundary, tagged edges and region borders kept as segments,
// new interior points placed along the field (point_placement.hpp), a constrained Delaunay triangulation of both
// (cdt.hpp), the points relaxed on it and triangulated again, and the triangles inside the domain, each with the
// region it lies in.
#include <algorithm>
#include <string>
#include <vector>

#include "quadify/geometry.hpp"
#include "quadify/retriangulate.hpp"
#include "quadify/surface.hpp"
#include "retriangulate/cdt.hpp"
#include "retriangulate/point_placement.hpp"
#include "retriangulate/predicates.hpp"

namespace quadify {
namespace {

constexpr std::string_view kWhat = "retriangulate remesh: ";

Status remesh_fault(FaultKind kind, int64_t index, std::string message) {
  return Status::invalid({Fault{kind, index, std::string(kWhat) + std::move(message)}}, 1);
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
    Status status = detail::constrained_delaunay(points, segments, context.control, cdt);
    if (status.is_ok() || status.code() == StatusCode::kCancelled) return status;
    return Status(StatusCode::kInternal, std::string(kWhat) + "the triangulation failed: " + status.message());
  };
  if (!placement.place()) return Status::cancelled("cancelled while placing the remesh's points");
  if (Status status = triangulate(); !status.is_ok()) return status;
  // The lattice relaxed on the first triangulation's neighbours, then triangulated anew.
  if (!placement.relax(cdt.triangles)) return Status::cancelled("cancelled while relaxing the remesh's points");
  if (Status status = triangulate(); !status.is_ok()) return status;
  if (cancelled(context.control)) return Status::cancelled("cancelled while remeshing");

  const std::vector<int32_t> source = input_triangle_of_pieces(cdt, mesh, topology, kept);
  out = {};
  out.vertices.reserve(points.size());
  for (Index v : kept) out.vertices.push_back(mesh.vertices[v]);
  const double z = mesh.vertices.empty() ? 0.0 : mesh.vertices.front().z();
  for (const Point2& p : placement.points()) out.vertices.emplace_back(p.x(), p.y(), z);
  for (size_t t = 0; t < cdt.triangles.size(); ++t) {
    if (source[t] == kNone) continue;
    out.triangles.push_back(cdt.triangles[t]);
    if (!mesh.regions.empty()) out.regions.push_back(mesh.regions[static_cast<size_t>(source[t])]);
  }
  for (const TaggedEdge& tagged : mesh.tagged_edges)
    out.tagged_edges.push_back(
        {static_cast<Index>(kept_index[tagged.v0]), static_cast<Index>(kept_index[tagged.v1]), tagged.tag});
  stats.vertices_added = placement.points().size();
  return Status::ok();
}

}  // namespace quadify
