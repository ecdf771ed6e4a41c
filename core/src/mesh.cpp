#include "quadify/mesh.hpp"

#include <algorithm>
#include <numeric>

namespace quadify {
namespace {

// A face side a→b; edges are matched by bucketing sides under their smaller vertex (counting sort),
// then by the larger vertex within each bucket. O(n) for bounded vertex degree.
struct Side {
  Index hi;
  uint32_t face_side;  // face·4 + k
};

template <typename SideCount, typename Corner>
EdgeTopology match_sides(size_t vertex_count, size_t face_count, SideCount side_count, Corner corner) {
  std::vector<uint32_t> start(vertex_count + 1, 0);
  for (size_t f = 0; f < face_count; ++f) {
    const int n = side_count(f);
    for (int k = 0; k < n; ++k) {
      const Index a = corner(f, k), b = corner(f, (k + 1) % n);
      ++start[std::min(a, b) + 1];
    }
  }
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<Side> sides(start.back());
  std::vector<uint32_t> fill(start.begin(), start.end() - 1);
  for (size_t f = 0; f < face_count; ++f) {
    const int n = side_count(f);
    for (int k = 0; k < n; ++k) {
      const Index a = corner(f, k), b = corner(f, (k + 1) % n);
      sides[fill[std::min(a, b)]++] = {std::max(a, b), static_cast<uint32_t>(f * 4 + k)};
    }
  }
  fill.clear();
  fill.shrink_to_fit();

  EdgeTopology topo;
  topo.edges.reserve(sides.size() / 2 + 16);
  topo.edge_faces.reserve(sides.size() / 2 + 16);
  topo.edge_face_count.reserve(sides.size() / 2 + 16);
  topo.side_edge.assign(face_count * 4, kNone);
  for (size_t lo = 0; lo < vertex_count; ++lo) {
    const auto first = sides.begin() + start[lo], last = sides.begin() + start[lo + 1];
    if (first == last) continue;
    std::sort(first, last,
              [](const Side& x, const Side& y) { return x.hi != y.hi ? x.hi < y.hi : x.face_side < y.face_side; });
    for (auto it = first; it != last;) {
      auto run = it;
      while (run != last && run->hi == it->hi) ++run;
      const auto id = static_cast<int32_t>(topo.edges.size());
      topo.edges.push_back({static_cast<Index>(lo), it->hi});
      std::array<int32_t, 2> faces{kNone, kNone};
      int count = 0;
      for (auto s = it; s != run; ++s, ++count) {
        if (count < 2) faces[count] = static_cast<int32_t>(s->face_side / 4);
        topo.side_edge[s->face_side] = id;
      }
      topo.edge_faces.push_back(faces);
      topo.edge_face_count.push_back(static_cast<uint8_t>(std::min(count, 255)));
      it = run;
    }
  }
  return topo;
}

}  // namespace

TriAdjacency build_adjacency(const TriMesh& mesh) {
  const auto& T = mesh.triangles;
  TriAdjacency adj;
  adj.topology = match_sides(
      mesh.vertices.size(), T.size(), [](size_t) { return 3; }, [&](size_t f, int k) { return T[f][k]; });
  adj.neighbor.resize(T.size());
  for (size_t t = 0; t < T.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      const auto e = static_cast<size_t>(adj.topology.edge_of(t, k));
      const auto& faces = adj.topology.edge_faces[e];
      const bool manifold = adj.topology.edge_face_count[e] == 2;
      adj.neighbor[t][k] = !manifold ? kNone : (faces[0] == static_cast<int32_t>(t) ? faces[1] : faces[0]);
    }
  }
  return adj;
}

EdgeTopology build_edge_topology(size_t vertex_count, const std::vector<std::array<Index, 4>>& quads,
                                 const std::vector<std::array<Index, 3>>& triangles) {
  const size_t nq = quads.size();
  return match_sides(
      vertex_count, nq + triangles.size(), [nq](size_t f) { return f < nq ? 4 : 3; },
      [&](size_t f, int k) { return f < nq ? quads[f][k] : triangles[f - nq][k]; });
}

int32_t find_edge(const EdgeTopology& topology, Index a, Index b) {
  const std::array<Index, 2> key{std::min(a, b), std::max(a, b)};
  const auto it = std::lower_bound(topology.edges.begin(), topology.edges.end(), key);
  return it != topology.edges.end() && *it == key ? static_cast<int32_t>(it - topology.edges.begin()) : kNone;
}

std::vector<uint8_t> boundary_vertices(size_t vertex_count, const EdgeTopology& topology) {
  std::vector<uint8_t> on_boundary(vertex_count, 0);
  for (size_t e = 0; e < topology.edges.size(); ++e) {
    if (topology.edge_face_count[e] == 1) {
      on_boundary[topology.edges[e][0]] = 1;
      on_boundary[topology.edges[e][1]] = 1;
    }
  }
  return on_boundary;
}

}  // namespace quadify
