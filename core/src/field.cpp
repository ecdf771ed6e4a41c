#include "quadify/field.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <string>
#include <thread>

#include "parallel.hpp"

namespace quadify {
namespace {

constexpr int kMaxGridPoints = 1 << 24;

// (cos θ, sin θ) → (cos 4θ, sin 4θ) without trigonometry.
Point encode_cross(const Point& unit) {
  const double c2 = unit.x() * unit.x() - unit.y() * unit.y(), s2 = 2 * unit.x() * unit.y();
  return {c2 * c2 - s2 * s2, 2 * c2 * s2};
}

// Half of the angle of a nonzero vector, as a unit vector with angle in (−π/2, π/2].
Point half_angle(const Point& v) {
  const Point u = v.normalized();
  const Point bisector(1 + u.x(), u.y());
  const double n = bisector.norm();
  return n > 1e-12 ? Point(bisector / n) : Point(0, 1);
}

Point encode(const Point& unit, Averaging averaging) {
  return averaging == Averaging::kCross ? encode_cross(unit) : unit;
}

// `scale` is what |value| would be without cancellation; a value far below it has no direction.
Point decode(const Point& value, double scale, Averaging averaging) {
  const double n = value.norm();
  if (!(n > 1e-9 * scale) || n == 0) return Point::Zero();
  return averaging == Averaging::kCross ? half_angle(half_angle(value)) : Point(value / n);
}

bool usable_vector(const Point& d) { return d.allFinite() && d.squaredNorm() > 0; }

// The cell containing p along one axis (clamped to the grid), and p's parameter in it (clamped to [0, 1]).
std::pair<int, double> locate(double p, double origin, double spacing, int n) {
  const double u = (p - origin) / spacing;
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
  std::atomic<bool> stop{false};
  const auto caller = std::this_thread::get_id();
  detail::for_each_block(
      nx * ny, threads,
      [&](size_t row, size_t begin, size_t end) {
        if (stop.load(std::memory_order_relaxed)) return;
        if (control.cancelled && control.cancelled()) {
          stop = true;
          return;
        }
        if (control.progress && std::this_thread::get_id() == caller) {
          control.progress(Stage::kField, static_cast<double>(row) / static_cast<double>(ny));
        }
        for (size_t at = begin; at < end; ++at) {
          const double gx = spec.origin.x() + static_cast<double>(at % nx) * spec.spacing.x();
          const double gy = spec.origin.y() + static_cast<double>(at / nx) * spec.spacing.y();
          double wx = 0, wy = 0, weight_sum = 0, min_dist2 = std::numeric_limits<double>::infinity();
          for (size_t m = 0; m < ns; ++m) {  // eq. 9
            const double dx = gx - px[m], dy = gy - py[m];
            const double dist2 = dx * dx + dy * dy;
            min_dist2 = std::min(min_dist2, dist2);
            const double w = 1 / dist2;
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
  Point lo = Point::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  double edge_sum = 0;
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const Point& p = mesh.vertices[t[k]];
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
      edge_sum += (mesh.vertices[t[(k + 1) % 3]] - p).norm();
    }
  }
  const double mean_edge = edge_sum / (3.0 * std::max<size_t>(mesh.triangles.size(), 1));
  const double cell = 2 * mean_edge;
  const int cap = std::max(2, max_points_per_axis);
  GridSpec spec;
  spec.origin = lo;
  const Point size = hi - lo;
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
