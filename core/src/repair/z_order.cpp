#include "z_order.hpp"

#include <algorithm>
#include <cstdint>

#include "parallel.hpp"
#include "quadify/geometry.hpp"

namespace quadify::repair_detail {

// The triangles in Z (Morton) order of their centroids: new index i is old triangle order[i]. The searches jump
// from a triangle to its neighbours, and gmsh numbers a Delaunay mesh's triangles in no spatial order (the median
// index gap between neighbours is 156k on a 1M mesh), so in file order nearly every step misses the cache; in Z
// order neighbours are mostly close (repair ran 4× faster at 1M triangles).
std::vector<Index> z_order(const TriMesh& mesh, int threads) {
  const size_t n = mesh.triangles.size();
  BoundingBox<Point2> box;
  for (const Point3& v : mesh.vertices) box.add(xy(v));
  const Point2 lo = box.lo;
  const Point2 scale = box.size().cwiseMax(Point2::Constant(1e-300)).cwiseInverse() * 65535.0;
  auto spread = [](uint32_t x) {  // the 16 bits of x to the even bits of the result
    x = (x | (x << 8)) & 0x00FF00FFu;
    x = (x | (x << 4)) & 0x0F0F0F0Fu;
    x = (x | (x << 2)) & 0x33333333u;
    return (x | (x << 1)) & 0x55555555u;
  };
  std::vector<uint64_t> keys(n);
  detail::for_each_block(n, threads, [&](size_t, size_t begin, size_t end) {
    for (size_t t = begin; t < end; ++t) {
      const auto& tri = mesh.triangles[t];
      const Point2 c = (xy(mesh.vertices[tri[0]]) + xy(mesh.vertices[tri[1]]) + xy(mesh.vertices[tri[2]])) / 3.0;
      const Point2 q = ((c - lo).cwiseProduct(scale)).cwiseMax(Point2::Zero()).cwiseMin(Point2::Constant(65535.0));
      const uint64_t code = spread(static_cast<uint32_t>(q.x())) | (spread(static_cast<uint32_t>(q.y())) << 1);
      keys[t] = (code << 32) | t;  // ties keep file order
    }
  });
  // LSD radix sort on the code's two 16-bit halves (the low 32 bits only break ties, already in order).
  std::vector<uint64_t> tmp(n);
  for (int shift : {32, 48}) {
    std::vector<size_t> count((1u << 16) + 1, 0);
    for (uint64_t k : keys) ++count[((k >> shift) & 0xFFFF) + 1];
    for (size_t b = 1; b < count.size(); ++b) count[b] += count[b - 1];
    for (uint64_t k : keys) tmp[count[(k >> shift) & 0xFFFF]++] = k;
    keys.swap(tmp);
  }
  std::vector<Index> order(n);
  for (size_t i = 0; i < n; ++i) order[i] = static_cast<Index>(keys[i] & 0xFFFFFFFFu);
  return order;
}

}  // namespace quadify::repair_detail
