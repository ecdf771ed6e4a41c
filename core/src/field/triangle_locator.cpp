#include "quadify/field/triangle_locator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "quadify/geometry.hpp"

namespace quadify {
TriangleLocator::TriangleLocator(const TriMesh& mesh) {
  mesh_.vertices = mesh.vertices;
  mesh_.triangles = mesh.triangles;
  const size_t n = mesh.triangles.size();
  if (n == 0) return;
  BoundingBox<Point2> box;
  for (const auto& t : mesh.triangles)
    for (Index v : t) box.add(xy(mesh.vertices[v]));
  const Point2 lo = box.lo;
  // About one square bucket per triangle; at most 2^24 buckets, 2^16 along an axis.
  constexpr double kMaxBuckets = 1 << 24, kMaxPerAxis = 1 << 16;
  const Point2 size = box.size().cwiseMax(Point2::Constant(1e-300));
  const double buckets = std::min(static_cast<double>(n), kMaxBuckets);
  double side = std::sqrt(size.x() * size.y() / buckets);
  if (!(side > 0)) side = std::max(size.x(), size.y()) / buckets;
  nx_ = static_cast<int>(std::clamp(std::ceil(size.x() / side), 1.0, kMaxPerAxis));
  ny_ = static_cast<int>(std::clamp(std::ceil(size.y() / side), 1.0, kMaxPerAxis));
  while (static_cast<double>(nx_) * ny_ > 2 * buckets + 2) {  // capped along one axis, so too many in all
    nx_ = std::max(1, nx_ / 2);
    ny_ = std::max(1, ny_ / 2);
  }
  origin_ = lo;
  inverse_cell_ = Point2(nx_ / size.x(), ny_ / size.y());
  cell_ = std::min(size.x() / nx_, size.y() / ny_);

  // Every triangle goes into each bucket its bounding box overlaps (counting pass, then filling pass).
  auto bucket_range = [&](const std::array<Index, 3>& t) {
    Point2 a = xy(mesh.vertices[t[0]]), b = a;
    for (int k = 1; k < 3; ++k) {
      a = a.cwiseMin(xy(mesh.vertices[t[k]]));
      b = b.cwiseMax(xy(mesh.vertices[t[k]]));
    }
    auto cell = [&](double x, double o, double inv, int count) {
      return static_cast<int>(std::clamp(std::floor((x - o) * inv), 0.0, static_cast<double>(count - 1)));
    };
    return std::array<int, 4>{
        cell(a.x(), origin_.x(), inverse_cell_.x(), nx_), cell(b.x(), origin_.x(), inverse_cell_.x(), nx_),
        cell(a.y(), origin_.y(), inverse_cell_.y(), ny_), cell(b.y(), origin_.y(), inverse_cell_.y(), ny_)};
  };
  const size_t nb = static_cast<size_t>(nx_) * ny_;
  bucket_start_.assign(nb + 1, 0);
  for (const auto& t : mesh.triangles) {
    const auto [i0, i1, j0, j1] = bucket_range(t);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) ++bucket_start_[static_cast<size_t>(j) * nx_ + i + 1];
  }
  for (size_t b = 0; b < nb; ++b) bucket_start_[b + 1] += bucket_start_[b];
  bucket_triangles_.resize(bucket_start_[nb]);
  std::vector<uint32_t> fill(bucket_start_.begin(), bucket_start_.end() - 1);
  for (size_t t = 0; t < n; ++t) {
    const auto [i0, i1, j0, j1] = bucket_range(mesh.triangles[t]);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) bucket_triangles_[fill[static_cast<size_t>(j) * nx_ + i]++] = t;
  }
}

TriangleLocator::Location TriangleLocator::locate(const Point2& p) const {
  Location found;
  if (mesh_.triangles.empty()) return found;
  const auto& V = mesh_.vertices;
  auto cell = [](double x, double o, double inv, int count) {
    const double u = std::floor((x - o) * inv);
    return static_cast<int>(std::clamp(u == u ? u : 0.0, 0.0, static_cast<double>(count - 1)));
  };
  const int ci = cell(p.x(), origin_.x(), inverse_cell_.x(), nx_);
  const int cj = cell(p.y(), origin_.y(), inverse_cell_.y(), ny_);

  // A triangle containing p has p in its bounding box, so it is in p's bucket.
  const size_t home = static_cast<size_t>(cj) * nx_ + ci;
  for (uint32_t k = bucket_start_[home]; k < bucket_start_[home + 1]; ++k) {
    const uint32_t t = bucket_triangles_[k];
    const auto& tri = mesh_.triangles[t];
    const Point2 a = xy(V[tri[0]]), b = xy(V[tri[1]]), c = xy(V[tri[2]]);
    const double area2 = cross(b - a, c - a);
    if (area2 == 0) continue;
    const auto l = barycentric(p, a, b, c, area2);
    constexpr double kSlack = -1e-12;
    if (l[0] >= kSlack && l[1] >= kSlack && l[2] >= kSlack) {
      found.triangle = static_cast<int32_t>(t);
      found.barycentric = l;
      return found;
    }
  }

  // Outside every triangle: the nearest one, searched ring by ring of buckets around p's (clamped) bucket.
  // Projecting p onto the grid brings it no nearer to any bucket, so a bucket r rings out is at least
  // (r − 1)·cell_ away; stop once the best distance is below that.
  double best = std::numeric_limits<double>::infinity();
  auto consider = [&](size_t bucket) {
    for (uint32_t k = bucket_start_[bucket]; k < bucket_start_[bucket + 1]; ++k) {
      const uint32_t t = bucket_triangles_[k];
      const auto& tri = mesh_.triangles[t];
      for (int e = 0; e < 3; ++e) {
        const auto [d2, s] = segment_distance2(p, xy(V[tri[e]]), xy(V[tri[(e + 1) % 3]]));
        if (d2 < best) {
          best = d2;
          found.triangle = static_cast<int32_t>(t);
          found.barycentric = {0, 0, 0};
          found.barycentric[e] = 1 - s;
          found.barycentric[(e + 1) % 3] = s;
        }
      }
    }
  };
  const int max_ring = std::max(nx_, ny_);
  for (int r = 0; r <= max_ring; ++r) {
    const int i0 = ci - r, i1 = ci + r, j0 = cj - r, j1 = cj + r;
    for (int j = std::max(j0, 0); j <= std::min(j1, ny_ - 1); ++j) {
      const bool edge_row = j == j0 || j == j1;
      for (int i = std::max(i0, 0); i <= std::min(i1, nx_ - 1); ++i) {
        if (!edge_row && i != i0 && i != i1) {
          i = i1 - 1;  // jump to the ring's right column
          continue;
        }
        consider(static_cast<size_t>(j) * nx_ + i);
      }
    }
    if (found.triangle != kNone && std::sqrt(best) <= r * cell_) break;
  }
  return found;
}

}  // namespace quadify
