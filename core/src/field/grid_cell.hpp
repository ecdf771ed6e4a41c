// Internal to the field module: the grid cell containing a coordinate.
#pragma once

#include <algorithm>
#include <cmath>
#include <utility>

namespace quadify::detail {

// The cell containing p along one axis (clamped to the grid), and p's parameter in it (clamped to [0, 1]).
// Where the parameter is not a number (a grid whose extent overflowed to infinity), the first cell's corner:
// defined, unlike casting NaN to an index.
inline std::pair<int, double> grid_cell(double p, double origin, double spacing, int n) {
  const double ratio = (p - origin) / spacing;
  const double u = std::isnan(ratio) ? 0.0 : ratio;
  const int i = static_cast<int>(std::clamp(std::floor(u), 0.0, static_cast<double>(n - 2)));
  return {i, std::clamp(u - i, 0.0, 1.0)};
}

}  // namespace quadify::detail
