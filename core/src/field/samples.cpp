#include "quadify/field/samples.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <string>

#include "grid_cell.hpp"
#include "parallel.hpp"
#include "surface_geometry.hpp"

namespace quadify {
namespace {

bool usable_vector(const Point& d) { return d.allFinite() && d.squaredNorm() > 0; }

}  // namespace

DirectionField DirectionField::from_samples(const FieldSamples& samples, const GridSpec& spec, Averaging averaging,
                                            int max_per_cell, const RunControl& control, int threads) {
  // §4.4: limit the samples used per grid cell so that clusters do not outweigh the rest.
  std::vector<size_t> chosen;
  if (max_per_cell > 0) {
    const int cells_x = spec.nx - 1, cells_y = spec.ny - 1;
    std::vector<std::vector<size_t>> per_cell(static_cast<size_t>(cells_x) * cells_y);
    for (size_t k = 0; k < samples.points.size(); ++k) {
      const auto [i, s] = detail::grid_cell(samples.points[k].x(), spec.origin.x(), spec.spacing.x(), spec.nx);
      const auto [j, t] = detail::grid_cell(samples.points[k].y(), spec.origin.y(), spec.spacing.y(), spec.ny);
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
    const Point e = encode_direction(samples.directions[k].normalized(), averaging);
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

Status samples_at_vertices(const std::vector<Point3>& vertices, const std::vector<std::array<Index, 3>>& triangles,
                           const std::vector<Point3>& points, const std::vector<Point3>& directions,
                           Averaging averaging, std::vector<Point3>& values, const RunControl& control, int threads) {
  const size_t nv = vertices.size(), ns = points.size();
  values.assign(nv, Point3::Zero());
  const std::vector<Point3> normals = detail::vertex_normals(vertices, triangles);
  double edge_sum = 0;
  for (const auto& t : triangles)
    for (int k = 0; k < 3; ++k) edge_sum += (vertices[t[(k + 1) % 3]] - vertices[t[k]]).norm();
  const double mean_edge = triangles.empty() ? 1.0 : edge_sum / (3.0 * static_cast<double>(triangles.size()));
  // Weights 1/r² in units of the mean edge length squared, so that no mesh scale under- or overflows them.
  const double unit2 = mean_edge > 0 ? mean_edge * mean_edge : 1.0;
  const double coincide2 = std::pow(1e-9 * mean_edge, 2);
  // Structure of arrays for the inner loop.
  std::vector<double> px(ns), py(ns), pz(ns), dx(ns), dy(ns), dz(ns);
  for (size_t k = 0; k < ns; ++k) {
    const Point3 d = directions[k].normalized();
    px[k] = points[k].x(), py[k] = points[k].y(), pz[k] = points[k].z();
    dx[k] = d.x(), dy[k] = d.y(), dz[k] = d.z();
  }

  // Eq. 9's sums at vertex v (Σ w·encoded, Σ w) and the nearest sample's squared distance; with
  // `coincident_only`, the samples on v alone, each of weight 1.
  auto average = [&](size_t v, bool coincident_only) {
    const Point3& g = vertices[v];
    const auto basis = detail::tangent_basis(normals[v]);
    const Point3 &e1 = basis[0], &e2 = basis[1];
    double sx = 0, sy = 0, sz = 0, weight_sum = 0, min_dist2 = std::numeric_limits<double>::infinity();
    for (size_t k = 0; k < ns; ++k) {
      const double rx = g.x() - px[k], ry = g.y() - py[k], rz = g.z() - pz[k];
      const double dist2 = rx * rx + ry * ry + rz * rz;
      min_dist2 = std::min(min_dist2, dist2);
      double w = unit2 / dist2;
      if (coincident_only) w = dist2 <= coincide2 ? 1.0 : 0.0;
      if (averaging == Averaging::kPaper) {
        sx += w * dx[k], sy += w * dy[k], sz += w * dz[k];
      } else {
        const double a = dx[k] * e1.x() + dy[k] * e1.y() + dz[k] * e1.z();
        const double b = dx[k] * e2.x() + dy[k] * e2.y() + dz[k] * e2.z();
        const double r2 = a * a + b * b;
        if (!(r2 > 1e-24)) continue;  // perpendicular to the tangent plane: no direction in it
        const double c2 = (a * a - b * b) / r2, s2 = 2 * a * b / r2;
        sx += w * (c2 * c2 - s2 * s2), sy += w * (2 * c2 * s2);
      }
      weight_sum += w;
    }
    return std::make_pair(std::array<double, 4>{sx, sy, sz, weight_sum}, min_dist2);
  };

  std::atomic<bool> stop{false};
  const detail::BlockControl block_control(control);
  constexpr size_t kBlockVertices = 256;
  const size_t blocks = detail::block_count(nv, kBlockVertices);
  detail::for_each_block(
      nv, threads,
      [&](size_t block, size_t begin, size_t end) {
        if (stop.load(std::memory_order_relaxed)) return;
        if (!block_control.keep_going(Stage::kField, block, blocks)) {
          stop = true;
          return;
        }
        for (size_t v = begin; v < end; ++v) {
          if (normals[v].squaredNorm() == 0 || ns == 0) continue;  // no triangle (or only degenerate ones)
          auto [sum, min_dist2] = average(v, false);
          if (min_dist2 <= coincide2) sum = average(v, true).first;  // eq. 9's singularity: the sample decides
          const double weight_sum = sum[3];
          if (!(weight_sum > 0)) continue;
          if (averaging == Averaging::kPaper) {
            const Point3 s(sum[0], sum[1], sum[2]);
            if (s.norm() > 1e-9 * weight_sum) values[v] = s / weight_sum;
          } else {
            const Point2 s(sum[0], sum[1]);
            const Point2 u = decode_direction(s, weight_sum, Averaging::kCross);
            values[v] =
                (std::hypot(s.x(), s.y()) / weight_sum) * detail::from_plane(u, detail::tangent_basis(normals[v]));
          }
        }
      },
      kBlockVertices);
  if (stop) return Status::cancelled("cancelled while averaging the field samples");
  return Status::ok();
}

}  // namespace quadify
