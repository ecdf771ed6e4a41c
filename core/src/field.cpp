#include "quadify/field.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <string>

#include "parallel.hpp"
#include "quadify/geometry.hpp"

namespace quadify {
namespace {

constexpr int kMaxGridPoints = 1 << 24;

// (cos θ, sin θ) → (cos 4θ, sin 4θ) without trigonometry.
Point encode_cross(const Point& unit) {
  const double c2 = unit.x() * unit.x() - unit.y() * unit.y(), s2 = 2 * unit.x() * unit.y();
  return {c2 * c2 - s2 * s2, 2 * c2 * s2};
}

// Half of the angle of a nonzero vector, as a unit vector with angle in (−π/2, π/2]. (hypot, not norm(): a
// value of 1e-180 squares to zero.)
Point half_angle(const Point& v) {
  const Point u = v / std::hypot(v.x(), v.y());
  const Point bisector(1 + u.x(), u.y());
  const double n = std::hypot(bisector.x(), bisector.y());
  return n > 1e-12 ? Point(bisector / n) : Point(0, 1);
}

Point encode(const Point& unit, Averaging averaging) {
  return averaging == Averaging::kCross ? encode_cross(unit) : unit;
}

// `scale` is what |value| would be without cancellation; a value far below it has no direction.
Point decode(const Point& value, double scale, Averaging averaging) {
  const double n = std::hypot(value.x(), value.y());
  if (!(n > 1e-9 * scale) || n == 0) return Point::Zero();
  return averaging == Averaging::kCross ? half_angle(half_angle(value)) : Point(value / n);
}

bool usable_vector(const Point& d) { return d.allFinite() && d.squaredNorm() > 0; }

// The cell containing p along one axis (clamped to the grid), and p's parameter in it (clamped to [0, 1]).
// Where the parameter is not a number (a grid whose extent overflowed to infinity), the first cell's corner:
// defined, unlike casting NaN to an index.
std::pair<int, double> locate(double p, double origin, double spacing, int n) {
  const double ratio = (p - origin) / spacing;
  const double u = std::isnan(ratio) ? 0.0 : ratio;
  const int i = static_cast<int>(std::clamp(std::floor(u), 0.0, static_cast<double>(n - 2)));
  return {i, std::clamp(u - i, 0.0, 1.0)};
}

}  // namespace

DirectionField DirectionField::from_grid(const DirectionGrid& grid, Averaging averaging) {
  DirectionField field;
  field.spec_ = grid.spec;
  field.averaging_ = averaging;
  field.values_.reserve(grid.directions.size());
  for (const Point& d : grid.directions) field.values_.push_back(encode(d.normalized(), averaging));
  field.weights_.assign(field.values_.size(), 1.0);
  return field;
}

DirectionField DirectionField::from_samples(const FieldSamples& samples, const GridSpec& spec, Averaging averaging,
                                            int max_per_cell, const RunControl& control, int threads) {
  // §4.4: limit the samples used per grid cell so that clusters do not outweigh the rest.
  std::vector<size_t> chosen;
  if (max_per_cell > 0) {
    const int cells_x = spec.nx - 1, cells_y = spec.ny - 1;
    std::vector<std::vector<size_t>> per_cell(static_cast<size_t>(cells_x) * cells_y);
    for (size_t k = 0; k < samples.points.size(); ++k) {
      const auto [i, s] = locate(samples.points[k].x(), spec.origin.x(), spec.spacing.x(), spec.nx);
      const auto [j, t] = locate(samples.points[k].y(), spec.origin.y(), spec.spacing.y(), spec.ny);
      per_cell[static_cast<size_t>(j) * cells_x + i].push_back(k);
    }
    for (const auto& cell : per_cell) {
      const size_t n = cell.size(), keep = std::min(n, static_cast<size_t>(max_per_cell));
      for (size_t m = 0; m < keep; ++m) chosen.push_back(cell[m * n / keep]);  // evenly spread over the cell's list
    }
    std::sort(chosen.begin(), chosen.end());
  } else {
    chosen.resize(samples.points.size());
    for (size_t k = 0; k < chosen.size(); ++k) chosen[k] = k;
  }
  // Structure of arrays, so that the inner loop of eq. 9 vectorises.
  const size_t ns = chosen.size();
  std::vector<double> px(ns), py(ns), ex(ns), ey(ns);
  for (size_t m = 0; m < ns; ++m) {
    const size_t k = chosen[m];
    const Point e = encode(samples.directions[k].normalized(), averaging);
    px[m] = samples.points[k].x();
    py[m] = samples.points[k].y();
    ex[m] = e.x();
    ey[m] = e.y();
  }

  DirectionField field;
  field.spec_ = spec;
  field.averaging_ = averaging;
  const size_t nx = static_cast<size_t>(spec.nx), ny = static_cast<size_t>(spec.ny);
  field.values_.assign(nx * ny, Point::Zero());
  field.weights_.assign(field.values_.size(), 0.0);
  // A sample closer than this to a grid point gives that point its own value (eq. 9's singularity).
  const double coincide2 = std::pow(1e-9 * std::min(spec.spacing.x(), spec.spacing.y()), 2);
  // Eq. 9's weights 1/r² in units of the grid's cell area, so that they neither underflow on a mesh of 1e90 nor
  // overflow on one of 1e-90 (the field does not change: eq. 9 divides by the sum of the weights).
  const double unit2 = spec.spacing.x() * spec.spacing.y();
  std::atomic<bool> stop{false};
  const detail::BlockControl block_control(control);
  detail::for_each_block(
      nx * ny, threads,
      [&](size_t row, size_t begin, size_t end) {
        if (stop.load(std::memory_order_relaxed)) return;
        if (!block_control.keep_going(Stage::kField, row, ny)) {
          stop = true;
          return;
        }
        for (size_t at = begin; at < end; ++at) {
          const double gx = spec.origin.x() + static_cast<double>(at % nx) * spec.spacing.x();
          const double gy = spec.origin.y() + static_cast<double>(at / nx) * spec.spacing.y();
          double wx = 0, wy = 0, weight_sum = 0, min_dist2 = std::numeric_limits<double>::infinity();
          for (size_t m = 0; m < ns; ++m) {  // eq. 9
            const double dx = gx - px[m], dy = gy - py[m];
            const double dist2 = dx * dx + dy * dy;
            min_dist2 = std::min(min_dist2, dist2);
            const double w = unit2 / dist2;
            wx += w * ex[m];
            wy += w * ey[m];
            weight_sum += w;
          }
          if (min_dist2 <= coincide2) {  // the samples on the point alone decide it
            wx = wy = weight_sum = 0;
            for (size_t m = 0; m < ns; ++m) {
              const double dx = gx - px[m], dy = gy - py[m];
              if (dx * dx + dy * dy > coincide2) continue;
              wx += ex[m];
              wy += ey[m];
              weight_sum += 1;
            }
          }
          field.values_[at] = Point(wx, wy);
          field.weights_[at] = weight_sum;
        }
      },
      nx);
  return field;
}

Point DirectionField::direction_at(const Point& p) const {  // eq. 5
  if (!p.allFinite()) return Point::Zero();  // no cell to read (and casting NaN to a cell index is undefined)
  if (mesh_) return mesh_direction_at(p);
  if (values_.empty()) return Point::Zero();  // a default-constructed field has no preference
  const auto [i, s] = locate(p.x(), spec_.origin.x(), spec_.spacing.x(), spec_.nx);
  const auto [j, t] = locate(p.y(), spec_.origin.y(), spec_.spacing.y(), spec_.ny);
  const size_t nx = static_cast<size_t>(spec_.nx);
  const Point& d00 = values_[j * nx + i];
  const Point& d10 = values_[j * nx + i + 1];
  const Point& d01 = values_[(j + 1) * nx + i];
  const Point& d11 = values_[(j + 1) * nx + i + 1];
  const double w00 = (1 - s) * (1 - t), w01 = (1 - s) * t, w10 = s * (1 - t), w11 = s * t;
  const Point d = w00 * d00 + w01 * d01 + w10 * d10 + w11 * d11;
  const double scale = w00 * weights_[j * nx + i] + w01 * weights_[(j + 1) * nx + i] + w10 * weights_[j * nx + i + 1] +
                       w11 * weights_[(j + 1) * nx + i + 1];
  return decode(d, scale, averaging_);
}

// ---------------------------------------------------------------------------------------------------------------
// Mesh fields

TriangleLocator::TriangleLocator(const TriMesh& mesh) {
  mesh_.vertices = mesh.vertices;
  mesh_.triangles = mesh.triangles;
  const size_t n = mesh.triangles.size();
  if (n == 0) return;
  BoundingBox<Point> box;
  for (const auto& t : mesh.triangles)
    for (Index v : t) box.add(mesh.vertices[v]);
  const Point lo = box.lo;
  // About one square bucket per triangle; at most 2^24 buckets, 2^16 along an axis.
  constexpr double kMaxBuckets = 1 << 24, kMaxPerAxis = 1 << 16;
  const Point size = box.size().cwiseMax(Point::Constant(1e-300));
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
  inverse_cell_ = Point(nx_ / size.x(), ny_ / size.y());
  cell_ = std::min(size.x() / nx_, size.y() / ny_);

  // Every triangle goes into each bucket its bounding box overlaps (counting pass, then filling pass).
  auto bucket_range = [&](const std::array<Index, 3>& t) {
    Point a = mesh.vertices[t[0]], b = a;
    for (int k = 1; k < 3; ++k) {
      a = a.cwiseMin(mesh.vertices[t[k]]);
      b = b.cwiseMax(mesh.vertices[t[k]]);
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

TriangleLocator::Location TriangleLocator::locate(const Point& p) const {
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
    const Point &a = V[tri[0]], &b = V[tri[1]], &c = V[tri[2]];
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
        const auto [d2, s] = segment_distance2(p, V[tri[e]], V[tri[(e + 1) % 3]]);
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

DirectionField DirectionField::from_vertex_values(const TriMesh& mesh, std::vector<Point> encoded,
                                                  Averaging averaging) {
  return from_vertex_values(TriangleLocator(mesh), std::move(encoded), averaging);
}

DirectionField DirectionField::from_vertex_values(TriangleLocator locator, std::vector<Point> encoded,
                                                  Averaging averaging) {
  DirectionField field;
  field.averaging_ = averaging;
  field.mesh_ = std::make_shared<const TriangleLocator>(std::move(locator));
  field.values_ = std::move(encoded);
  return field;
}

Point DirectionField::mesh_direction_at(const Point& p) const {
  const TriangleLocator::Location at = mesh_->locate(p);
  if (at.triangle == kNone) return Point::Zero();
  const auto& tri = mesh_->mesh().triangles[static_cast<size_t>(at.triangle)];
  const Point value =
      at.barycentric[0] * values_[tri[0]] + at.barycentric[1] * values_[tri[1]] + at.barycentric[2] * values_[tri[2]];
  return decode(value, 1.0, averaging_);
}

Point encode_direction(const Point& unit, Averaging averaging) { return encode(unit, averaging); }

void check_grid(const DirectionGrid& grid, FaultList& faults) {
  const GridSpec& g = grid.spec;
  bool shape_ok = true;
  if (g.nx < 2 || g.ny < 2 || static_cast<int64_t>(g.nx) * g.ny > kMaxGridPoints) {
    faults.add(FaultKind::kMalformedGrid, -1,
               "field.grid: needs 2 … " + std::to_string(kMaxGridPoints) + " points with at least 2 per axis, got " +
                   std::to_string(g.nx) + " × " + std::to_string(g.ny));
    shape_ok = false;
  }
  if (!g.origin.allFinite()) faults.add(FaultKind::kMalformedGrid, -1, "field.grid: origin is not finite");
  if (!g.spacing.allFinite() || !(g.spacing.x() > 0) || !(g.spacing.y() > 0)) {
    faults.add(FaultKind::kMalformedGrid, -1, "field.grid: spacing must be finite and positive on both axes");
  }
  if (shape_ok && grid.directions.size() != static_cast<size_t>(g.nx) * g.ny) {
    faults.add(FaultKind::kMalformedGrid, -1,
               "field.grid: " + std::to_string(grid.directions.size()) + " directions for " + std::to_string(g.nx) +
                   " × " + std::to_string(g.ny) + " grid points");
    return;
  }
  for (size_t k = 0; k < grid.directions.size(); ++k) {
    const Point& d = grid.directions[k];
    if (!d.allFinite()) {
      faults.add(FaultKind::kNonFiniteFieldVector, static_cast<int64_t>(k),
                 "field.grid: direction at grid point " + std::to_string(k) + " is not finite");
    } else if (d.squaredNorm() == 0) {
      faults.add(FaultKind::kZeroFieldVector, static_cast<int64_t>(k),
                 "field.grid: direction at grid point " + std::to_string(k) + " is zero");
    }
  }
}

void check_samples(const FieldSamples& samples, FaultList& faults) {
  if (samples.points.size() != samples.directions.size()) {
    faults.add(FaultKind::kBadOption, -1,
               "field.samples: " + std::to_string(samples.points.size()) + " points but " +
                   std::to_string(samples.directions.size()) + " directions");
    return;
  }
  if (samples.points.empty()) faults.add(FaultKind::kBadOption, -1, "field.samples: no samples given");
  for (size_t k = 0; k < samples.points.size(); ++k) {
    if (!samples.points[k].allFinite()) {
      faults.add(FaultKind::kNonFiniteSamplePoint, static_cast<int64_t>(k),
                 "field.samples: point of sample " + std::to_string(k) + " is not finite");
    }
    const Point& d = samples.directions[k];
    if (!d.allFinite()) {
      faults.add(FaultKind::kNonFiniteFieldVector, static_cast<int64_t>(k),
                 "field.samples: direction of sample " + std::to_string(k) + " is not finite");
    } else if (!usable_vector(d)) {
      faults.add(FaultKind::kZeroFieldVector, static_cast<int64_t>(k),
                 "field.samples: direction of sample " + std::to_string(k) + " is zero");
    }
  }
}

GridSpec choose_grid(const TriMesh& mesh, int max_points_per_axis) {
  BoundingBox<Point> box;
  double edge_sum = 0;
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const Point& p = mesh.vertices[t[k]];
      box.add(p);
      edge_sum += (mesh.vertices[t[(k + 1) % 3]] - p).norm();
    }
  }
  const double mean_edge = edge_sum / (3.0 * std::max<size_t>(mesh.triangles.size(), 1));
  const double cell = 2 * mean_edge;
  const int cap = std::max(2, max_points_per_axis);
  GridSpec spec;
  spec.origin = box.lo;
  const Point size = box.size();
  auto points_along = [&](double extent) {
    if (!(cell > 0) || !(extent > 0)) return 2;
    return static_cast<int>(std::clamp(std::ceil(extent / cell) + 1, 2.0, static_cast<double>(cap)));
  };
  spec.nx = points_along(size.x());
  spec.ny = points_along(size.y());
  spec.spacing = Point(size.x() > 0 ? size.x() / (spec.nx - 1) : 1.0, size.y() > 0 ? size.y() / (spec.ny - 1) : 1.0);
  return spec;
}

FieldSamples boundary_samples(const TriMesh& mesh, const TriAdjacency& adjacency) {
  FieldSamples samples;
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      if (adjacency.topology.edge_face_count[adjacency.topology.edge_of(t, k)] != 1) continue;
      const Point& a = mesh.vertices[mesh.triangles[t][k]];
      const Point& b = mesh.vertices[mesh.triangles[t][(k + 1) % 3]];
      samples.points.push_back((a + b) / 2);
      samples.directions.push_back((b - a).normalized());
    }
  }
  return samples;
}

}  // namespace quadify
