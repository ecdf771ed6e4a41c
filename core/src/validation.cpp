#include "quadify/validation.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <numeric>
#include <span>
#include <string>

#include "parallel.hpp"
#include "planar_overlap.hpp"
#include "quadify/geometry.hpp"
#include "quadify/surface.hpp"
#include "triangle_side.hpp"

namespace quadify {
namespace {

using detail::runs_forward;

constexpr size_t kMaxTriangles = size_t{1} << 29;  // face·4 + side must fit in 32 bits

std::string tri_name(size_t t) { return "triangle " + std::to_string(t); }
std::string vertex_name(size_t v) { return "vertex " + std::to_string(v); }

// Per-triangle checks; returns false where the triangle's indices cannot be used for topology.
// A planar mesh's clockwise triangle is turned counter-clockwise here; a surface's are oriented by
// orient_components.
bool check_triangle(TriMesh& mesh, size_t t, const std::vector<uint8_t>& finite, bool planar, FaultList& faults,
                    size_t& reoriented) {
  auto& tri = mesh.triangles[t];
  const size_t nv = mesh.vertices.size();
  for (int k = 0; k < 3; ++k) {
    if (tri[k] >= nv) {
      faults.add(FaultKind::kIndexOutOfRange, static_cast<int64_t>(t),
                 tri_name(t) + ": vertex index " + std::to_string(tri[k]) + " out of range (mesh has " +
                     std::to_string(nv) + " vertices)");
      return false;
    }
  }
  if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2]) {
    faults.add(FaultKind::kRepeatedVertex, static_cast<int64_t>(t),
               tri_name(t) + ": repeated vertex (" + std::to_string(tri[0]) + ", " + std::to_string(tri[1]) + ", " +
                   std::to_string(tri[2]) + ")");
    return false;
  }
  if (!finite[tri[0]] || !finite[tri[1]] || !finite[tri[2]]) return true;  // already reported per vertex
  const Point3 &a3 = mesh.vertices[tri[0]], &b3 = mesh.vertices[tri[1]], &c3 = mesh.vertices[tri[2]];
  const Point2 a = xy(a3), b = xy(b3), c = xy(c3);
  const double twice_area = planar ? cross(b - a, c - a) : cross_norm(b3 - a3, c3 - a3);
  const double longest2 = planar
                              ? std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()})
                              : std::max({(b3 - a3).squaredNorm(), (c3 - b3).squaredNorm(), (a3 - c3).squaredNorm()});
  // Distinct corners whose squared edges underflow to 0 (subnormal coordinates such as 1e-310) are out of range,
  // not collinear: only corners at one point have no extent at all.
  const bool extent = longest2 > 0 || a3 != b3 || b3 != c3;
  if (extent && !(longest2 >= kMinEdgeLength * kMinEdgeLength && longest2 <= kMaxEdgeLength * kMaxEdgeLength)) {
    faults.add(FaultKind::kCoordinateRange, static_cast<int64_t>(t),
               tri_name(t) + ": its longest edge is " + (longest2 > 1 ? "longer than 1e100" : "shorter than 1e-100") +
                   ", outside what quadify computes with in double precision; rescale the mesh");
    return true;
  }
  if (!(std::abs(twice_area) > kZeroAreaTolerance * longest2)) {
    faults.add(FaultKind::kZeroArea, static_cast<int64_t>(t), tri_name(t) + ": zero area (its vertices are collinear)");
    return true;
  }
  if (twice_area < 0) {
    std::swap(tri[1], tri[2]);
    ++reoriented;
  }
  return true;
}

std::array<Index, 3> sorted(std::array<Index, 3> t) {
  std::sort(t.begin(), t.end());
  return t;
}

// Triangles with the vertex set of an earlier one, found by bucketing under the smallest vertex: O(n).
std::vector<uint8_t> find_duplicates(const TriMesh& mesh, FaultList& faults) {
  const size_t nt = mesh.triangles.size();
  std::vector<uint32_t> start(mesh.vertices.size() + 1, 0);
  for (const auto& t : mesh.triangles) ++start[std::min({t[0], t[1], t[2]}) + 1];
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<uint32_t> bucket(nt), fill(start.begin(), start.end() - 1);
  for (size_t t = 0; t < nt; ++t) {
    const auto& tri = mesh.triangles[t];
    bucket[fill[std::min({tri[0], tri[1], tri[2]})]++] = static_cast<uint32_t>(t);  // ascending t per bucket
  }
  std::vector<uint8_t> duplicate(nt, 0);
  for (size_t v = 0; v < mesh.vertices.size(); ++v) {
    for (uint32_t i = start[v]; i < start[v + 1]; ++i) {
      const auto key = sorted(mesh.triangles[bucket[i]]);
      for (uint32_t j = start[v]; j < i; ++j) {
        if (duplicate[bucket[j]] || sorted(mesh.triangles[bucket[j]]) != key) continue;
        duplicate[bucket[i]] = 1;
        faults.add(FaultKind::kDuplicateTriangle, bucket[i], tri_name(bucket[i]) + " repeats " + tri_name(bucket[j]));
        break;
      }
    }
  }
  return duplicate;
}

// Whether some triangles may repeat another's vertices. A repeat shares all three sides with its twin: either one of
// them is shared by three triangles or more, or the twin is its neighbour across all three. Where neither is
// seen there is no repeat, and find_duplicates need not run.
bool may_have_repeats(const TriAdjacency& adjacency, int threads) {
  std::atomic<bool> may{false};
  detail::for_each_block(adjacency.neighbor.size(), threads, [&](size_t, size_t begin, size_t end) {
    for (size_t t = begin; t < end; ++t) {
      const auto& nb = adjacency.neighbor[t];
      if ((nb[0] != kNone && (nb[0] == nb[1] || nb[0] == nb[2])) || (nb[1] != kNone && nb[1] == nb[2])) may = true;
    }
  });
  const auto& count = adjacency.topology.edge_face_count;
  detail::for_each_block(count.size(), threads, [&](size_t, size_t begin, size_t end) {
    for (size_t e = begin; e < end; ++e)
      if (count[e] > 2) may = true;
  });
  return may;
}

// Whether every triangle's neighbours run their shared sides the other way: then orient_components, which walks the
// same test, would turn nothing and name nothing. Most surfaces come consistently oriented, and this check runs
// in parallel where the walk cannot.
bool consistently_oriented(const TriMesh& mesh, const TriAdjacency& adjacency, int threads) {
  std::atomic<bool> consistent{true};
  detail::for_each_block(mesh.triangles.size(), threads, [&](size_t, size_t begin, size_t end) {
    for (size_t t = begin; t < end && consistent.load(std::memory_order_relaxed); ++t) {
      const auto& tri = mesh.triangles[t];
      for (int k = 0; k < 3; ++k) {
        const int32_t nb = adjacency.neighbor[t][k];
        if (nb != kNone && runs_forward(mesh.triangles[nb], tri[k], tri[(k + 1) % 3])) consistent = false;
      }
    }
  });
  return consistent;
}

// A surface's orientation, made consistent per connected component by a walk over the adjacency: each component
// keeps the orientation most of its triangles have (ties: its first triangle's). A component on which no
// orientation is consistent (a Möbius strip) is a fault, named at the triangle where the walk closes on itself.
// Returns how many triangles were turned.
size_t orient_components(TriMesh& mesh, const TriAdjacency& adjacency, FaultList& faults) {
  const size_t nt = mesh.triangles.size();
  std::vector<int8_t> flip(nt, -1);  // -1: not reached yet
  std::vector<Index> component, queue;
  size_t turned = 0;
  for (size_t seed = 0; seed < nt; ++seed) {
    if (flip[seed] >= 0) continue;
    component.clear();
    queue.assign(1, static_cast<Index>(seed));
    flip[seed] = 0;
    bool orientable = true;
    size_t flipped = 0;
    for (size_t head = 0; head < queue.size(); ++head) {
      const Index t = queue[head];
      component.push_back(t);
      flipped += flip[t];
      const auto& tri = mesh.triangles[t];
      for (int k = 0; k < 3; ++k) {
        const int32_t nb = adjacency.neighbor[t][k];
        if (nb == kNone) continue;
        // Consistent: the neighbour runs the shared side the other way, once both flips are applied.
        const int8_t want = static_cast<int8_t>(flip[t] ^ runs_forward(mesh.triangles[nb], tri[k], tri[(k + 1) % 3]));
        if (flip[nb] < 0) {
          flip[nb] = want;
          queue.push_back(static_cast<Index>(nb));
        } else if (flip[nb] != want && orientable) {
          orientable = false;
          faults.add(FaultKind::kNonOrientable, nb,
                     tri_name(static_cast<size_t>(nb)) + ": the surface of " + tri_name(seed) +
                         " cannot be oriented consistently (a Möbius strip?): walking round it reaches " +
                         tri_name(static_cast<size_t>(nb)) + " with both orientations");
        }
      }
    }
    if (!orientable) continue;
    const int8_t keep = 2 * flipped > component.size() ? 1 : 0;  // the majority's orientation stays
    for (Index t : component) {
      if (flip[t] == keep) continue;
      std::swap(mesh.triangles[t][1], mesh.triangles[t][2]);
      ++turned;
    }
  }
  return turned;
}

// `original[t]` is the input index of triangle t of `mesh` (which may have had its duplicates removed; empty: t
// itself). A fold
// (two triangles running a shared edge the same way) is a fault of planar meshes only: a surface's orientation
// is made consistent by orient_components.
// One edge's fault, if any: shared by more than two triangles, or a fold.
void check_edge(const TriMesh& mesh, const EdgeTopology& topo, std::span<const uint32_t> original, bool planar,
                size_t e, FaultList& faults) {
  const int count = topo.edge_face_count[e];
  if (count < 2) return;
  const auto [lo, hi] = topo.edges[e];
  const auto f0 = static_cast<size_t>(topo.edge_faces[e][0]), f1 = static_cast<size_t>(topo.edge_faces[e][1]);
  const size_t t0 = original.empty() ? f0 : original[f0], t1 = original.empty() ? f1 : original[f1];
  const bool folded =
      planar && count == 2 && runs_forward(mesh.triangles[f0], lo, hi) == runs_forward(mesh.triangles[f1], lo, hi);
  if (count <= 2 && !folded) return;
  const std::string edge = "edge (" + std::to_string(lo) + ", " + std::to_string(hi) + ")";
  if (count > 2) {
    faults.add(FaultKind::kNonManifoldEdge, static_cast<int64_t>(t0),
               edge + " is shared by " + std::to_string(count) + " triangles (" + tri_name(t0) + ", " + tri_name(t1) +
                   ", ...)");
  } else {
    faults.add(FaultKind::kOverlappingTriangles, static_cast<int64_t>(t1),
               tri_name(t1) + " folds over " + tri_name(t0) + " across " + edge);
  }
}

// Every edge's fault, in fixed blocks of edges on up to `threads` threads, listed in edge order.
void check_topology(const TriMesh& mesh, const EdgeTopology& topo, std::span<const uint32_t> original, bool planar,
                    FaultList& faults, const RunControl& control, int threads) {
  std::vector<FaultList> per_block(detail::block_count(topo.edges.size()));
  const detail::BlockControl block_control(control);
  std::atomic<bool> stop{false};
  detail::for_each_block(topo.edges.size(), threads, [&](size_t b, size_t begin, size_t end) {
    if (stop.load(std::memory_order_relaxed) || !block_control.keep_going(Stage::kValidate, begin, topo.edges.size())) {
      stop = true;
      return;
    }
    for (size_t e = begin; e < end; ++e) check_edge(mesh, topo, original, planar, e, per_block[b]);
  });
  for (const FaultList& block : per_block) faults.append(block);
}

void check_tagged_edges(const TriMesh& mesh, const EdgeTopology* topo, FaultList& faults) {
  const size_t nv = mesh.vertices.size();
  for (size_t i = 0; i < mesh.tagged_edges.size(); ++i) {
    const auto& te = mesh.tagged_edges[i];
    const std::string name = "tagged edge " + std::to_string(i);
    if (te.v0 >= nv || te.v1 >= nv) {
      faults.add(FaultKind::kBadConstrainedEdge, static_cast<int64_t>(i), name + ": vertex index out of range");
    } else if (te.v0 == te.v1) {
      faults.add(FaultKind::kBadConstrainedEdge, static_cast<int64_t>(i), name + ": both ends are the same vertex");
    } else if (topo && find_edge(*topo, te.v0, te.v1) == kNone) {
      faults.add(FaultKind::kBadConstrainedEdge, static_cast<int64_t>(i),
                 name + ": (" + std::to_string(te.v0) + ", " + std::to_string(te.v1) + ") is not an edge of the mesh");
    }
  }
}

}  // namespace

MeshCheck validate_and_orient(TriMesh& mesh, const RunControl& control, int threads) {
  MeshCheck check;
  FaultList faults;
  if (mesh.vertices.empty() || mesh.triangles.empty()) {
    faults.add(FaultKind::kEmptyMesh, -1,
               "the mesh is empty (" + std::to_string(mesh.vertices.size()) + " vertices, " +
                   std::to_string(mesh.triangles.size()) + " triangles)");
    check.status = faults.to_status();
    return check;
  }
  if (mesh.triangles.size() > kMaxTriangles || mesh.vertices.size() > std::numeric_limits<int32_t>::max()) {
    faults.add(FaultKind::kBadOption, -1, "the mesh is too large for 32-bit indices");
    check.status = faults.to_status();
    return check;
  }

  check.planar = is_planar(mesh.vertices);
  std::vector<uint8_t> finite(mesh.vertices.size());
  std::vector<FaultList> vertex_faults(detail::block_count(finite.size()));
  detail::for_each_block(finite.size(), threads, [&](size_t b, size_t begin, size_t end) {
    for (size_t v = begin; v < end; ++v) {
      finite[v] = mesh.vertices[v].allFinite();
      if (!finite[v]) {
        vertex_faults[b].add(FaultKind::kNonFiniteCoordinate, static_cast<int64_t>(v),
                             vertex_name(v) + ": non-finite coordinate");
      }
    }
  });
  for (const FaultList& block : vertex_faults) faults.append(block);

  // Per-triangle checks in fixed blocks; faults are merged in block order, as a serial loop would list them.
  struct BlockResult {
    FaultList faults;
    size_t reoriented = 0;
    bool indices_usable = true;
  };
  std::vector<BlockResult> blocks(detail::block_count(mesh.triangles.size()));
  std::vector<uint8_t> used(mesh.vertices.size(), 0);  // by some triangle (marked on the way)
  std::atomic<bool> stop{false};
  const detail::BlockControl block_control(control);
  detail::for_each_block(mesh.triangles.size(), threads, [&](size_t b, size_t begin, size_t end) {
    if (stop.load(std::memory_order_relaxed) ||
        !block_control.keep_going(Stage::kValidate, begin, mesh.triangles.size())) {
      stop = true;
      return;
    }
    BlockResult& r = blocks[b];
    for (size_t t = begin; t < end; ++t) {
      r.indices_usable &= check_triangle(mesh, t, finite, check.planar, r.faults, r.reoriented);
      for (Index v : mesh.triangles[t])
        if (v < used.size()) std::atomic_ref<uint8_t>(used[v]).store(1, std::memory_order_relaxed);
    }
  });
  if (stop) {
    check.status = Status::cancelled("cancelled during validation");
    return check;
  }
  bool indices_usable = true;
  for (const BlockResult& r : blocks) {
    faults.append(r.faults);
    check.reoriented += r.reoriented;
    indices_usable &= r.indices_usable;
  }
  check.unused_vertices = static_cast<size_t>(std::count(used.begin(), used.end(), 0));

  if (!mesh.regions.empty() && mesh.regions.size() != mesh.triangles.size()) {
    faults.add(FaultKind::kBadRegion, -1,
               "regions: " + std::to_string(mesh.regions.size()) + " ids for " + std::to_string(mesh.triangles.size()) +
                   " triangles");
  }

  if (indices_usable) {
    TriAdjacency adjacency = build_adjacency(mesh, threads);
    const std::vector<uint8_t> duplicate =
        may_have_repeats(adjacency, threads) ? find_duplicates(mesh, faults) : std::vector<uint8_t>{};
    if (std::find(duplicate.begin(), duplicate.end(), 1) == duplicate.end()) {
      check.adjacency = std::move(adjacency);
      if (!check.planar && faults.empty() && !consistently_oriented(mesh, check.adjacency, threads)) {
        check.reoriented = orient_components(mesh, check.adjacency, faults);
        if (check.reoriented > 0) check.adjacency = build_adjacency(mesh, threads);
      }
      check_topology(mesh, check.adjacency.topology, {}, check.planar, faults, control, threads);
      check_tagged_edges(mesh, &check.adjacency.topology, faults);
      if (check.planar && faults.empty()) {  // sound across every shared edge: now away from them
        detail::OverlapCheck overlap = detail::check_planar_overlap(mesh, check.adjacency.topology, control);
        if (overlap.cancelled) {
          check.status = Status::cancelled("cancelled during validation");
          return check;
        }
        faults.append(overlap.faults);
        check.t_junction = overlap.t_junction;
        check.overlap_unchecked = std::move(overlap.skipped);
      }
    } else {  // check the rest of the topology as if the repeats were not there
      TriMesh unique;
      unique.vertices = mesh.vertices;
      std::vector<uint32_t> original;
      for (size_t t = 0; t < mesh.triangles.size(); ++t) {
        if (duplicate[t]) continue;
        unique.triangles.push_back(mesh.triangles[t]);
        original.push_back(static_cast<uint32_t>(t));
      }
      const TriAdjacency adjacency = build_adjacency(unique, threads);
      check_topology(unique, adjacency.topology, original, check.planar, faults, control, threads);
      check_tagged_edges(mesh, &adjacency.topology, faults);
    }
  } else {
    check_tagged_edges(mesh, nullptr, faults);
  }
  if (control.cancelled && control.cancelled()) {
    check.status = Status::cancelled("cancelled during validation");
    return check;
  }
  check.status = faults.to_status();
  if (!check.status.is_ok()) check.adjacency = {};
  return check;
}

}  // namespace quadify
