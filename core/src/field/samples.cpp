#include "quadify/field/samples.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <string>

#include "grid_cell.hpp"
#include "parallel.hpp"

namespace quadify {
namespace {

bool usable_vector(const Point2& d) { return d.allFinite() && d.squaredNorm() > 0; }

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
    const Point2 e = encode_direction(samples.directions[k].normalized(), averaging);
    px[m] = samples.points[k].x();
    py[m] = samples.points[k].y();
    ex[m] = e.x();
    ey[m] = e.y();
  }

  DirectionField field;
  field.spec_ = spec;
  field.averaging_ = averaging;
  const size_t nx = static_cast<size_t>(spec.nx), ny = static_cast<size_t>(spec.ny);
  field.values_.assign(nx * ny, Point2::Zero());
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
          field.values_[at] = Point2(wx, wy);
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
    const Point2& d = samples.directions[k];
    if (!d.allFinite()) {
      faults.add(FaultKind::kNonFiniteFieldVector, static_cast<int64_t>(k),
                 "field.samples: direction of sample " + std::to_string(k) + " is not finite");
    } else if (!usable_vector(d)) {
      faults.add(FaultKind::kZeroFieldVector, static_cast<int64_t>(k),
                 "field.samples: direction of sample " + std::to_string(k) + " is zero");
    }
  }
}

}  // namespace quadify
