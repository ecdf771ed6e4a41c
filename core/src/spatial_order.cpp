#include "spatial_order.hpp"

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <limits>
#include <memory>

#include "parallel.hpp"
#include "prefetch.hpp"
#include "radix_sort.hpp"

namespace quadify::detail {
namespace {

constexpr size_t kMaxTriangles = size_t{1} << 29;  // validation's limit: face·4 + side fits in 32 bits

// x's low 32 bits to the even bits of the result (a 2D Morton code's x part).
uint64_t spread2(uint64_t x) {
  x &= 0xFFFFFFFFull;
  x = (x | (x << 16)) & 0x0000FFFF0000FFFFull;
  x = (x | (x << 8)) & 0x00FF00FF00FF00FFull;
  x = (x | (x << 4)) & 0x0F0F0F0F0F0F0F0Full;
  x = (x | (x << 2)) & 0x3333333333333333ull;
  return (x | (x << 1)) & 0x5555555555555555ull;
}

// x's low 16 bits to every third bit of the result (a 3D Morton code's x part).
uint64_t spread3(uint64_t x) {
  x &= 0xFFFF;
  x = (x | (x << 32)) & 0x001F00000000FFFFull;
  x = (x | (x << 16)) & 0x001F0000FF0000FFull;
  x = (x | (x << 8)) & 0x100F00F00F00F00Full;
  x = (x | (x << 4)) & 0x10C30C30C30C30C3ull;
  return (x | (x << 2)) & 0x1249249249249249ull;
}

using Cell = std::array<uint32_t, 3>;

// Every vertex's cell, 2^16 an axis of the larger side of the mesh's box in its own frame (cubic cells).
struct Quantized {
  std::vector<Cell> cells;
  bool flat = true;  // every third coordinate in cell 0 (a planar mesh, moved or not): a 2D code
  int bits() const { return flat ? 32 : 48; }

  static uint64_t code(const Cell& c, bool flat) {
    return flat ? morton_code(c[0], c[1]) : spread3(c[0]) | (spread3(c[1]) << 1) | (spread3(c[2]) << 2);
  }
};

// The lowest vertex index whose value is within a relative 1e-9 of the largest (so that a value a rotation
// changes in its last bits does not change the choice among ties).
Index farthest(const std::vector<double>& value, int threads) {
  std::vector<double> block_max(block_count(value.size()), 0);
  for_each_block(value.size(), threads, [&](size_t b, size_t begin, size_t end) {
    for (size_t v = begin; v < end; ++v) block_max[b] = std::max(block_max[b], value[v]);
  });
  const double top = *std::max_element(block_max.begin(), block_max.end());
  const double bar = top * (1 - 1e-9);
  for (size_t v = 0; v < value.size(); ++v)
    if (value[v] >= bar) return static_cast<Index>(v);
  return 0;
}

// The mesh's own frame (rows e1, e2, n) at the vertices' mean: n normal to the mesh's mean plane (its triangles'
// area vectors summed), e1 towards the vertex farthest from the mean within that plane, e2 towards the vertex
// farthest from the e1 line, n = e1 × e2. A rigid motion moves the frame with the mesh, and neither the triangles'
// orientation nor their order changes it, so the Z order of a moved copy is the original's (issue 9). A surface with
// no mean plane (closed, say) keeps the coordinate axes.
struct Frame {
  Point3 origin;
  Eigen::Matrix3d rows = Eigen::Matrix3d::Identity();
};

Frame mesh_frame(const TriMesh& mesh, int threads) {
  const auto& V = mesh.vertices;
  const size_t nv = V.size(), nt = mesh.triangles.size();
  Frame f;
  std::vector<Point3> sums(block_count(nv), Point3::Zero());
  for_each_block(nv, threads, [&](size_t b, size_t begin, size_t end) {
    for (size_t v = begin; v < end; ++v) sums[b] += V[v];
  });
  f.origin = Point3::Zero();
  for (const Point3& s : sums) f.origin += s;
  f.origin /= static_cast<double>(nv);
  std::vector<std::pair<Point3, double>> areas(block_count(nt), {Point3::Zero(), 0.0});
  for_each_block(nt, threads, [&](size_t b, size_t begin, size_t end) {
    for (size_t t = begin; t < end; ++t) {
      if (t + kPrefetchAhead < end)
        for (Index c : mesh.triangles[t + kPrefetchAhead]) prefetch(&V[c]);
      const auto& tri = mesh.triangles[t];
      const Point3 a = (V[tri[1]] - V[tri[0]]).cross(V[tri[2]] - V[tri[0]]);
      areas[b].first += a;
      areas[b].second += a.norm();
    }
  });
  Point3 normal = Point3::Zero();
  double total = 0;
  for (const auto& [a, norm] : areas) {
    normal += a;
    total += norm;
  }
  if (!(normal.norm() > 1e-6 * total)) return f;  // no mean plane: the coordinate axes
  normal.normalize();
  std::vector<double> value(nv);
  auto in_plane = [&](size_t v) {
    const Point3 d = V[v] - f.origin;
    return Point3(d - d.dot(normal) * normal);
  };
  for_each_block(nv, threads, [&](size_t, size_t begin, size_t end) {
    for (size_t v = begin; v < end; ++v) value[v] = in_plane(v).squaredNorm();
  });
  const Point3 e1 = in_plane(farthest(value, threads)).normalized();
  if (!e1.allFinite()) return f;
  for_each_block(nv, threads, [&](size_t, size_t begin, size_t end) {
    for (size_t v = begin; v < end; ++v) {
      const Point3 d = in_plane(v);
      value[v] = (d - d.dot(e1) * e1).squaredNorm();
    }
  });
  const Point3 d2 = in_plane(farthest(value, threads));
  const Point3 e2 = (d2 - d2.dot(e1) * e1).normalized();
  if (!e2.allFinite()) return f;
  f.rows.row(0) = e1.transpose();
  f.rows.row(1) = e2.transpose();
  f.rows.row(2) = e1.cross(e2).transpose();
  return f;
}

// The cells: 2^16 an axis of the larger side of the mesh's box in its own frame (cubic cells).
struct Grid {
  Frame frame;
  Point3 lo;
  double scale = 1;
  bool flat = true;  // as Quantized::flat

  Point3 local(const Point3& p) const { return frame.rows * (p - frame.origin); }
  Cell cell(const Point3& p) const {
    const Point3 l = local(p);
    Cell c;
    for (int k = 0; k < 3; ++k) {
      // NaN when the box's extent overflows a double (finite corners near ±1.8e308; validation refuses them
      // later): cell 0, never a NaN cast to an integer.
      const double t = (l[k] - lo[k]) * scale;
      c[k] = t > 0 ? static_cast<uint32_t>(std::min(t, kTop)) : 0;
    }
    return c;
  }
  static constexpr double kTop = double((1 << 16) - 1);
};

Grid grid(const TriMesh& mesh, int threads) {
  Grid g;
  g.frame = mesh_frame(mesh, threads);
  const auto& V = mesh.vertices;
  const size_t n = V.size();
  std::vector<std::pair<Point3, Point3>> boxes(block_count(n));
  for_each_block(n, threads, [&](size_t b, size_t begin, size_t end) {
    Point3 lo = Point3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (size_t v = begin; v < end; ++v) {
      const Point3 l = g.local(V[v]);
      lo = lo.cwiseMin(l);
      hi = hi.cwiseMax(l);
    }
    boxes[b] = {lo, hi};
  });
  Point3 lo = boxes[0].first, hi = boxes[0].second;
  for (const auto& [block_lo, block_hi] : boxes) {
    lo = lo.cwiseMin(block_lo);
    hi = hi.cwiseMax(block_hi);
  }
  g.lo = lo;
  g.scale = Grid::kTop / std::max((hi - lo).maxCoeff(), std::numeric_limits<double>::min());
  // Every vertex's third cell is 0 when the highest one's is (cell() is monotone in the coordinate).
  g.flat = !((hi[2] - lo[2]) * g.scale >= 1);
  return g;
}

Quantized quantize(const TriMesh& mesh, int threads) {
  const Grid g = grid(mesh, threads);
  Quantized q;
  q.cells.resize(mesh.vertices.size());
  for_each_block(q.cells.size(), threads, [&](size_t, size_t begin, size_t end) {
    for (size_t v = begin; v < end; ++v) q.cells[v] = g.cell(mesh.vertices[v]);
  });
  q.flat = g.flat;
  return q;
}

struct Keyed {
  uint64_t code;
  Index id;
};

// The ids by code (of `bits` bits), ties in id order, as a Renumbering.
Renumbering by_code(std::vector<Keyed> keyed, int bits, int threads) {
  stable_radix_sort(
      keyed, [](const Keyed& k) { return k.code; }, bits, threads);
  Renumbering r;
  const size_t n = keyed.size();
  r.input.resize(n);
  r.rank.resize(n);
  for_each_block(n, threads, [&](size_t, size_t begin, size_t end) {
    for (size_t i = begin; i < end; ++i) {
      r.input[i] = keyed[i].id;
      r.rank[keyed[i].id] = static_cast<Index>(i);
    }
  });
  return r;
}

// A triangle's code: that of the mean of its quantized corners.
uint64_t centroid_code(const std::array<Cell, 3>& corners, bool flat) {
  Cell centroid;
  for (int k = 0; k < 3; ++k) {
    const uint64_t sum = uint64_t{corners[0][k]} + corners[1][k] + corners[2][k];
    centroid[k] = static_cast<uint32_t>(sum / 3);
  }
  return Quantized::code(centroid, flat);
}

std::vector<Keyed> triangle_codes(const TriMesh& mesh, const Quantized& q, int threads) {
  std::vector<Keyed> keyed(mesh.triangles.size());
  for_each_block(keyed.size(), threads, [&](size_t, size_t begin, size_t end) {
    for (size_t t = begin; t < end; ++t) {
      if (t + kPrefetchAhead < end)
        for (Index c : mesh.triangles[t + kPrefetchAhead]) prefetch(&q.cells[c]);
      const auto& tri = mesh.triangles[t];
      keyed[t] = {centroid_code({q.cells[tri[0]], q.cells[tri[1]], q.cells[tri[2]]}, q.flat), static_cast<Index>(t)};
    }
  });
  return keyed;
}

}  // namespace

uint64_t morton_code(uint64_t x, uint64_t y) { return spread2(x) | (spread2(y) << 1); }

bool can_order(const TriMesh& mesh, int threads) {
  const size_t nv = mesh.vertices.size(), nt = mesh.triangles.size();
  if (nv == 0 || nt == 0 || nt > kMaxTriangles || nv > size_t(std::numeric_limits<int32_t>::max())) return false;
  std::atomic<bool> usable{true};
  for_each_block(nv, threads, [&](size_t, size_t begin, size_t end) {
    for (size_t v = begin; v < end; ++v)
      if (!mesh.vertices[v].allFinite()) usable = false;
  });
  for_each_block(nt, threads, [&](size_t, size_t begin, size_t end) {
    for (size_t t = begin; t < end; ++t)
      for (Index v : mesh.triangles[t])
        if (v >= nv) usable = false;
  });
  for (const TaggedEdge& e : mesh.tagged_edges)
    if (e.v0 >= nv || e.v1 >= nv) return false;
  return usable;
}

SpatialOrder spatial_order(const TriMesh& mesh, int threads) {
  SpatialOrder order;
  const Quantized q = quantize(mesh, threads);
  order.triangles = by_code(triangle_codes(mesh, q, threads), q.bits(), threads);
  // Vertices in the order the ordered triangles first reach them (then those of no triangle, in input order): one
  // pass instead of a second sort, and the vertices of consecutive triangles are as close as those triangles. The
  // pass is serial and reads the input's triangles and their corners' ranks out of order: each triangle is fetched
  // 2·kPrefetchAhead steps ahead, its corners' ranks kPrefetchAhead steps ahead (the triangle is there by then). A
  // corner's rank is written whether or not it is new (about one in six is: a coin toss to a branch predictor).
  const size_t nv = mesh.vertices.size();
  constexpr Index kUnset = std::numeric_limits<Index>::max();
  Renumbering& v = order.vertices;
  v.rank.assign(nv, kUnset);
  Index next = 0;
  const std::vector<Index>& by_order = order.triangles.input;
  const size_t nt = by_order.size();
  for (size_t i = 0; i < nt; ++i) {
    if (i + 2 * kPrefetchAhead < nt) prefetch(&mesh.triangles[by_order[i + 2 * kPrefetchAhead]]);
    if (i + kPrefetchAhead < nt)
      for (Index c : mesh.triangles[by_order[i + kPrefetchAhead]]) prefetch(&v.rank[c]);
    for (Index c : mesh.triangles[by_order[i]]) {
      const Index rank = v.rank[c];
      const bool fresh = rank == kUnset;
      v.rank[c] = fresh ? next : rank;
      next += fresh;
    }
  }
  for (Index& r : v.rank)
    if (r == kUnset) r = next++;
  v.input.resize(nv);
  for_each_block(nv, threads, [&](size_t, size_t begin, size_t end) {
    for (size_t i = begin; i < end; ++i) v.input[v.rank[i]] = static_cast<Index>(i);
  });
  return order;
}

std::vector<Index> triangle_order(const TriMesh& mesh, int threads) {
  const Quantized q = quantize(mesh, threads);
  return by_code(triangle_codes(mesh, q, threads), q.bits(), threads).input;
}

struct TriangleCodes::Grid : detail::Grid {};

TriangleCodes::TriangleCodes(const TriMesh& mesh, int threads)
    : mesh_(mesh), grid_(std::make_unique<Grid>(Grid{grid(mesh, threads)})) {}

TriangleCodes::~TriangleCodes() = default;

uint64_t TriangleCodes::operator()(Index t) const {
  const auto& tri = mesh_.triangles[t];
  const auto& V = mesh_.vertices;
  return centroid_code({grid_->cell(V[tri[0]]), grid_->cell(V[tri[1]]), grid_->cell(V[tri[2]])}, grid_->flat);
}

TriMesh renumbered(const TriMesh& mesh, const SpatialOrder& order, int threads) {
  const auto& vertex_input = order.vertices.input;
  const auto& vertex_rank = order.vertices.rank;
  const auto& triangle_input = order.triangles.input;
  TriMesh out;
  out.vertices.resize(mesh.vertices.size());
  for_each_block(out.vertices.size(), threads, [&](size_t, size_t begin, size_t end) {
    for (size_t v = begin; v < end; ++v) out.vertices[v] = mesh.vertices[vertex_input[v]];
  });
  out.triangles.resize(mesh.triangles.size());
  const bool has_regions = mesh.regions.size() == mesh.triangles.size();
  if (has_regions) out.regions.resize(mesh.regions.size());
  for_each_block(out.triangles.size(), threads, [&](size_t, size_t begin, size_t end) {
    for (size_t t = begin; t < end; ++t) {
      if (t + kPrefetchAhead < end) prefetch(&mesh.triangles[triangle_input[t + kPrefetchAhead]]);
      const auto& tri = mesh.triangles[triangle_input[t]];
      out.triangles[t] = {vertex_rank[tri[0]], vertex_rank[tri[1]], vertex_rank[tri[2]]};
      if (has_regions) out.regions[t] = mesh.regions[triangle_input[t]];
    }
  });
  if (!has_regions) out.regions = mesh.regions;  // a list of the wrong length: validation names it
  out.tagged_edges = mesh.tagged_edges;
  for (TaggedEdge& e : out.tagged_edges) e = {vertex_rank[e.v0], vertex_rank[e.v1], e.tag};
  return out;
}

std::vector<std::array<Index, 3>> input_triangles(const TriMesh& mesh, const SpatialOrder& order, int threads) {
  const auto& vertex_input = order.vertices.input;
  std::vector<std::array<Index, 3>> out(mesh.triangles.size());
  for_each_block(out.size(), threads, [&](size_t, size_t begin, size_t end) {
    for (size_t t = begin; t < end; ++t) {
      const auto& tri = mesh.triangles[t];
      out[order.triangles.input[t]] = {vertex_input[tri[0]], vertex_input[tri[1]], vertex_input[tri[2]]};
    }
  });
  return out;
}

QuadMesh to_input_numbering(const QuadMesh& ordered, const SpatialOrder& order, std::vector<Point3> vertices,
                            std::vector<TaggedEdge> tagged_edges, int threads, std::vector<uint32_t>& quad_position) {
  const auto& vertex_input = order.vertices.input;
  const auto& triangle_input = order.triangles.input;
  const size_t n = triangle_input.size(), nq = ordered.quads.size(), nt = ordered.triangles.size();
  constexpr uint32_t kEmpty = std::numeric_limits<uint32_t>::max();
  // slot[input triangle]: the quad it is the first source of (q), or its leftover triangle (nq + j).
  std::vector<uint32_t> slot(n, kEmpty);
  for_each_block(nq, threads, [&](size_t, size_t begin, size_t end) {
    for (size_t q = begin; q < end; ++q) slot[triangle_input[ordered.quad_sources[q][0]]] = static_cast<uint32_t>(q);
  });
  for_each_block(nt, threads, [&](size_t, size_t begin, size_t end) {
    for (size_t j = begin; j < end; ++j)
      slot[triangle_input[ordered.triangle_sources[j]]] = static_cast<uint32_t>(nq + j);
  });
  // Where each block of input triangles starts writing its quads and triangles.
  std::vector<std::array<size_t, 2>> start(block_count(n) + 1, {0, 0});
  for_each_block(n, threads, [&](size_t b, size_t begin, size_t end) {
    size_t quads = 0, triangles = 0;
    for (size_t i = begin; i < end; ++i) {
      quads += slot[i] < nq;
      triangles += slot[i] >= nq && slot[i] != kEmpty;
    }
    start[b + 1] = {quads, triangles};
  });
  for (size_t b = 1; b < start.size(); ++b) start[b] = {start[b][0] + start[b - 1][0], start[b][1] + start[b - 1][1]};

  QuadMesh out;
  out.vertices = std::move(vertices);
  out.tagged_edges = std::move(tagged_edges);
  out.quads.resize(nq);
  out.quad_sources.resize(nq);
  out.triangles.resize(nt);
  out.triangle_sources.resize(nt);
  const bool has_regions = !ordered.quad_regions.empty() || !ordered.triangle_regions.empty();
  if (has_regions) {
    out.quad_regions.resize(nq);
    out.triangle_regions.resize(nt);
  }
  quad_position.resize(nq);
  auto input_source = [&](int32_t t) { return t == kNone ? kNone : static_cast<int32_t>(triangle_input[t]); };
  for_each_block(n, threads, [&](size_t b, size_t begin, size_t end) {
    auto [p, r] = start[b];
    for (size_t i = begin; i < end; ++i) {
      if (i + kPrefetchAhead < end) {  // the element the input triangle ahead made, read out of order
        const uint32_t ahead = slot[i + kPrefetchAhead];
        if (ahead < nq) {
          prefetch(&ordered.quads[ahead]);
          prefetch(&ordered.quad_sources[ahead]);
        } else if (ahead != kEmpty) {
          prefetch(&ordered.triangles[ahead - nq]);
        }
      }
      const uint32_t s = slot[i];
      if (s == kEmpty) continue;
      if (s < nq) {
        const auto& quad = ordered.quads[s];
        out.quads[p] = {vertex_input[quad[0]], vertex_input[quad[1]], vertex_input[quad[2]], vertex_input[quad[3]]};
        out.quad_sources[p] = {input_source(ordered.quad_sources[s][0]), input_source(ordered.quad_sources[s][1])};
        if (has_regions) out.quad_regions[p] = ordered.quad_regions[s];
        quad_position[s] = static_cast<uint32_t>(p++);
      } else {
        const size_t j = s - nq;
        const auto& tri = ordered.triangles[j];
        out.triangles[r] = {vertex_input[tri[0]], vertex_input[tri[1]], vertex_input[tri[2]]};
        out.triangle_sources[r] = input_source(ordered.triangle_sources[j]);
        if (has_regions) out.triangle_regions[r] = ordered.triangle_regions[j];
        ++r;
      }
    }
  });
  return out;
}

}  // namespace quadify::detail
