#include "quadify/mesh.hpp"

#include <algorithm>
#include <memory>
#include <numeric>
#include <utility>

#include "parallel.hpp"
#include "release.hpp"

namespace quadify {
namespace {

// A face side a→b; edges are matched by bucketing sides under their smaller vertex (counting sort), then by the
// larger vertex within each bucket. O(n) for bounded vertex degree. In parallel: sides are first split by fixed
// ranges of their smaller vertex (fixed whatever the thread count), each range then matched on its own; edges are
// numbered by (smaller, larger) vertex as a serial pass would number them.
struct Side {
  Index lo, hi;
  uint32_t face_side;  // face·4 + k
};

constexpr size_t kVertexRange = size_t{1} << 14;

template <typename SideCount, typename Corner>
EdgeTopology match_sides(size_t vertex_count, size_t face_count, SideCount side_count, Corner corner, int threads) {
  const size_t ranges = std::max<size_t>(1, detail::block_count(vertex_count, kVertexRange));
  const size_t face_blocks = detail::block_count(face_count);
  auto for_each_side = [&](size_t begin, size_t end, auto&& fn) {
    for (size_t f = begin; f < end; ++f) {
      const int n = side_count(f);
      for (int k = 0; k < n; ++k) {
        const Index a = corner(f, k), b = corner(f, (k + 1) % n);
        fn(Side{std::min(a, b), std::max(a, b), static_cast<uint32_t>(f * 4 + k)});
      }
    }
  };
  // Sides per (face block, vertex range); then where each face block writes each range's sides, range by range. With
  // one range (a small mesh), a block's sides are its faces' and go in face order: counted and written without a
  // counter in memory per side (each increment of one waits for the last).
  std::vector<uint32_t> at(face_blocks * ranges, 0);
  detail::for_each_block(face_count, threads, [&](size_t b, size_t begin, size_t end) {
    if (ranges == 1) {
      uint32_t count = 0;
      for (size_t f = begin; f < end; ++f) count += static_cast<uint32_t>(side_count(f));
      at[b] = count;
      return;
    }
    for_each_side(begin, end, [&](const Side& s) { ++at[b * ranges + s.lo / kVertexRange]; });
  });
  std::vector<uint32_t> range_start(ranges + 1, 0);
  for (size_t r = 0; r < ranges; ++r) {
    uint32_t sum = range_start[r];
    for (size_t b = 0; b < face_blocks; ++b) sum += std::exchange(at[b * ranges + r], sum);
    range_start[r + 1] = sum;
  }
  // Every side is written below: left uninitialised (a vector would clear them all first, on one thread).
  const std::unique_ptr<Side[]> sides = std::make_unique_for_overwrite<Side[]>(range_start[ranges]);
  detail::for_each_block(face_count, threads, [&](size_t b, size_t begin, size_t end) {
    if (ranges == 1) {
      uint32_t next = at[b];
      for_each_side(begin, end, [&](const Side& s) { sides[next++] = s; });
      return;
    }
    for_each_side(begin, end, [&](const Side& s) { sides[at[b * ranges + s.lo / kVertexRange]++] = s; });
  });
  detail::release(at);

  // Each range, in place: sides by smaller vertex, then by (larger vertex, face side); its edges in that order.
  struct RangeEdges {
    std::vector<std::array<Index, 2>> edges;
    std::vector<uint32_t> first_side;  // into the range's sorted sides, one past the end last
  };
  std::vector<RangeEdges> per_range(ranges);
  detail::for_each_block(
      ranges, threads,
      [&](size_t, size_t r_begin, size_t r_end) {
        std::vector<uint32_t> count;
        std::vector<Side> scratch;
        for (size_t r = r_begin; r < r_end; ++r) {
          const uint32_t begin = range_start[r], end = range_start[r + 1];
          const size_t base = r * kVertexRange;
          // The range's own vertices only: a small mesh's one range counts its few vertices, not 2^14.
          const size_t span = std::min(kVertexRange, std::max(vertex_count, base + 1) - base);
          scratch.assign(sides.get() + begin, sides.get() + end);
          count.assign(span + 1, 0u);
          for (const Side& side : scratch) ++count[side.lo - base + 1];
          for (size_t v = 0; v < span; ++v) count[v + 1] += count[v];
          Side* const sorted = sides.get();
          for (const Side& side : scratch) sorted[begin + count[side.lo - base]++] = side;
          RangeEdges& out = per_range[r];
          out.edges.reserve((end - begin) / 2 + 16);
          out.first_side.reserve((end - begin) / 2 + 16);
          for (uint32_t i = begin; i < end;) {
            uint32_t bucket_end = i;
            while (bucket_end < end && sorted[bucket_end].lo == sorted[i].lo) ++bucket_end;
            // By (larger vertex, face side), one 64-bit key: a vertex's sides are a handful (about six on a
            // triangle mesh), which an insertion sort orders with the fewest steps.
            const auto key = [](const Side& x) { return uint64_t{x.hi} << 32 | x.face_side; };
            for (uint32_t j = i + 1; j < bucket_end; ++j) {
              const Side side = sorted[j];
              uint32_t at = j;
              for (; at > i && key(sorted[at - 1]) > key(side); --at) sorted[at] = sorted[at - 1];
              sorted[at] = side;
            }
            for (uint32_t j = i; j < bucket_end; ++j) {
              if (j > i && sorted[j].hi == sorted[j - 1].hi) continue;
              out.edges.push_back({sorted[j].lo, sorted[j].hi});
              out.first_side.push_back(j - begin);
            }
            i = bucket_end;
          }
          out.first_side.push_back(end - begin);
        }
      },
      1);

  std::vector<size_t> edge_start(ranges + 1, 0);
  for (size_t r = 0; r < ranges; ++r) edge_start[r + 1] = edge_start[r] + per_range[r].edges.size();
  EdgeTopology topo;
  const size_t edge_count = edge_start[ranges];
  topo.edges.resize(edge_count);
  topo.edge_faces.resize(edge_count);
  topo.edge_face_count.resize(edge_count);
  topo.side_edge.assign(face_count * 4, kNone);
  detail::for_each_block(
      ranges, threads,
      [&](size_t, size_t r_begin, size_t r_end) {
        for (size_t r = r_begin; r < r_end; ++r) {
          const RangeEdges& in = per_range[r];
          const Side* range_sides = sides.get() + range_start[r];
          for (size_t e = 0; e < in.edges.size(); ++e) {
            const auto id = static_cast<int32_t>(edge_start[r] + e);
            topo.edges[id] = in.edges[e];
            std::array<int32_t, 2> faces{kNone, kNone};
            int count = 0;
            for (uint32_t j = in.first_side[e]; j < in.first_side[e + 1]; ++j, ++count) {
              if (count < 2) faces[count] = static_cast<int32_t>(range_sides[j].face_side / 4);
              topo.side_edge[range_sides[j].face_side] = id;
            }
            topo.edge_faces[id] = faces;
            topo.edge_face_count[id] = static_cast<uint8_t>(std::min(count, 255));
          }
        }
      },
      1);
  return topo;
}

}  // namespace

TriAdjacency build_adjacency(const TriMesh& mesh, int threads) {
  const auto& T = mesh.triangles;
  TriAdjacency adj;
  adj.topology = match_sides(
      mesh.vertices.size(), T.size(), [](size_t) { return 3; }, [&](size_t f, int k) { return T[f][k]; }, threads);
  adj.neighbor.resize(T.size());
  detail::for_each_block(T.size(), threads, [&](size_t, size_t begin, size_t end) {
    for (size_t t = begin; t < end; ++t) {
      for (int k = 0; k < 3; ++k) {
        const auto e = static_cast<size_t>(adj.topology.edge_of(t, k));
        const auto& faces = adj.topology.edge_faces[e];
        const bool manifold = adj.topology.edge_face_count[e] == 2;
        // One of the two faces is t: the other is what is left of their xor (no branch on which one it is).
        adj.neighbor[t][k] = manifold ? faces[0] ^ faces[1] ^ static_cast<int32_t>(t) : kNone;
      }
    }
  });
  return adj;
}

TriAdjacency patch_adjacency(const TriMesh& mesh, TriAdjacency before, std::span<const Index> changed, int threads) {
  const auto& T = mesh.triangles;
  const EdgeTopology& old = before.topology;
  std::vector<Index> slots(changed.begin(), changed.end());  // each once
  std::sort(slots.begin(), slots.end());
  slots.erase(std::unique(slots.begin(), slots.end()), slots.end());
  std::vector<uint8_t> is_changed(T.size(), 0);
  for (Index t : slots) is_changed[t] = 1;
  const auto key = [](Index a, Index b) { return std::array<Index, 2>{std::min(a, b), std::max(a, b)}; };
  // The changed triangles' sides now, and the old edges they had.
  std::vector<std::array<Index, 2>> now;
  std::vector<int32_t> had;
  for (const Index t : slots) {
    for (int k = 0; k < 3; ++k) {
      now.push_back(key(T[t][k], T[t][(k + 1) % 3]));
      had.push_back(old.edge_of(t, k));
    }
  }
  std::sort(now.begin(), now.end());
  now.erase(std::unique(now.begin(), now.end()), now.end());
  std::sort(had.begin(), had.end());
  had.erase(std::unique(had.begin(), had.end()), had.end());
  // An old edge of a changed triangle stays if an unchanged triangle has it, or a changed one has it now.
  std::vector<uint8_t> dropped(old.edges.size(), 0);
  for (int32_t e : had) {
    const auto& faces = old.edge_faces[static_cast<size_t>(e)];
    if (old.edge_face_count[static_cast<size_t>(e)] > 2) return build_adjacency(mesh, threads);  // not manifold
    const bool kept_by_unchanged = std::any_of(
        faces.begin(), faces.end(), [&](int32_t f) { return f != kNone && !is_changed[static_cast<size_t>(f)]; });
    dropped[static_cast<size_t>(e)] =
        !kept_by_unchanged && !std::binary_search(now.begin(), now.end(), old.edges[static_cast<size_t>(e)]);
  }
  std::vector<std::array<Index, 2>> added;
  for (const auto& k : now)
    if (find_edge(old, k[0], k[1]) == kNone) added.push_back(k);

  // The edges in order: the old ones not dropped, merged with the added (both sorted); each old edge's new id. In
  // blocks of old edges, side by side: block b writes its kept edges and the added ones from its first old edge's key
  // (any key, for block 0) to the next block's, from where the kept edges before it and the added below that key end.
  TriAdjacency adj;
  EdgeTopology& topo = adj.topology;
  const size_t old_count = old.edges.size(), blocks = detail::block_count(old_count);
  std::vector<size_t> kept_before(blocks + 1, 0);
  detail::for_each_block(old_count, threads, [&](size_t block, size_t begin, size_t end) {
    kept_before[block + 1] = static_cast<size_t>(std::count(dropped.begin() + begin, dropped.begin() + end, 0));
  });
  for (size_t b = 0; b < blocks; ++b) kept_before[b + 1] += kept_before[b];
  const size_t edge_count = kept_before[blocks] + added.size();
  topo.edges.resize(edge_count);
  topo.edge_faces.resize(edge_count);
  topo.edge_face_count.resize(edge_count);
  std::vector<int32_t> new_id(old_count, kNone);
  const auto added_below = [&](size_t e) {  // how many added edges sort before old edge e (all of them past the end)
    return e >= old_count
               ? added.size()
               : static_cast<size_t>(std::lower_bound(added.begin(), added.end(), old.edges[e]) - added.begin());
  };
  const auto merge = [&](size_t block, size_t begin, size_t end) {
    size_t next_added = block == 0 ? 0 : added_below(begin);
    const size_t added_end = added_below(end);
    size_t out = kept_before[block] + next_added;
    const auto put = [&](const std::array<Index, 2>& edge, const std::array<int32_t, 2>& faces, uint8_t count) {
      topo.edges[out] = edge, topo.edge_faces[out] = faces, topo.edge_face_count[out] = count;
      ++out;
    };
    for (size_t e = begin; e < end; ++e) {
      if (dropped[e]) continue;
      for (; next_added < added_end && added[next_added] < old.edges[e]; ++next_added)
        put(added[next_added], {kNone, kNone}, 0);
      new_id[e] = static_cast<int32_t>(out);
      put(old.edges[e], old.edge_faces[e], old.edge_face_count[e]);
    }
    for (; next_added < added_end; ++next_added) put(added[next_added], {kNone, kNone}, 0);
  };
  if (old_count == 0) {
    for (size_t i = 0; i < added.size(); ++i) topo.edges[i] = added[i], topo.edge_faces[i] = {kNone, kNone};
  } else {
    detail::for_each_block(old_count, threads, merge);
  }

  topo.side_edge.resize(old.side_edge.size());
  detail::for_each_block(T.size(), threads, [&](size_t, size_t begin, size_t end) {
    for (size_t t = begin; t < end; ++t)
      for (int k = 0; k < 4; ++k) {
        const int32_t e = old.side_edge[t * 4 + k];
        topo.side_edge[t * 4 + k] = e == kNone || is_changed[t] ? kNone : new_id[static_cast<size_t>(e)];
      }
  });
  // The edges a changed triangle has or had: their faces again, the unchanged ones kept, the changed ones now there.
  std::vector<int32_t> touched;
  for (int32_t e : had)
    if (new_id[static_cast<size_t>(e)] != kNone) touched.push_back(new_id[static_cast<size_t>(e)]);
  for (const auto& k : now) touched.push_back(find_edge(topo, k[0], k[1]));
  std::sort(touched.begin(), touched.end());
  touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
  std::vector<std::vector<int32_t>> faces_of(touched.size());
  const auto slot = [&](int32_t e) {
    return static_cast<size_t>(std::lower_bound(touched.begin(), touched.end(), e) - touched.begin());
  };
  for (int32_t e : touched)
    for (int32_t f : topo.edge_faces[static_cast<size_t>(e)])
      if (f != kNone && !is_changed[static_cast<size_t>(f)]) faces_of[slot(e)].push_back(f);
  for (const Index t : slots) {
    for (int k = 0; k < 3; ++k) {
      const auto [a, b] = key(T[t][k], T[t][(k + 1) % 3]);
      const int32_t e = find_edge(topo, a, b);
      topo.side_edge[t * 4 + k] = e;
      faces_of[slot(e)].push_back(static_cast<int32_t>(t));
    }
  }
  for (size_t i = 0; i < touched.size(); ++i) {
    auto& faces = faces_of[i];
    std::sort(faces.begin(), faces.end());
    const auto e = static_cast<size_t>(touched[i]);
    topo.edge_faces[e] = {faces.size() > 0 ? faces[0] : kNone, faces.size() > 1 ? faces[1] : kNone};
    topo.edge_face_count[e] = static_cast<uint8_t>(std::min<size_t>(faces.size(), 255));
  }
  // Neighbours: as before, except across the touched edges.
  adj.neighbor = std::move(before.neighbor);
  const auto across = [&](size_t t, int k) {
    const auto e = static_cast<size_t>(topo.edge_of(t, k));
    const auto& faces = topo.edge_faces[e];
    return topo.edge_face_count[e] == 2 ? faces[0] ^ faces[1] ^ static_cast<int32_t>(t) : kNone;
  };
  for (int32_t e : touched)
    for (int32_t f : topo.edge_faces[static_cast<size_t>(e)])
      if (f != kNone)
        for (int k = 0; k < 3; ++k) adj.neighbor[static_cast<size_t>(f)][k] = across(static_cast<size_t>(f), k);
  return adj;
}

EdgeTopology build_edge_topology(size_t vertex_count, const std::vector<std::array<Index, 4>>& quads,
                                 const std::vector<std::array<Index, 3>>& triangles, int threads) {
  const size_t nq = quads.size();
  return match_sides(
      vertex_count, nq + triangles.size(), [nq](size_t f) { return f < nq ? 4 : 3; },
      [&](size_t f, int k) { return f < nq ? quads[f][k] : triangles[f - nq][k]; }, threads);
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
