// Internal to the field module: the grid cell containing a coordinate.
#pragma once

#include <algorithm>
#include <cmath>
#include <utility>

namespace quadify::detail {

// The cell containing p along one axis (clamped to the grid), and p's parameter in it (clamped to [0, 1]).
// Where the parameter is not a number (a grid whose extent overflowed to infinity), the first cell's corner:
// defined, unlike casting NaN to an index.
// The cell is floor(u) clamped to [0, n − 2], found without std::floor (a library call, or a long sequence, before
// SSE4.1): below 0 it is 0, from n − 2 on it is n − 2, and between them floor is the truncation a cast makes.
inline std::pair<int, double> grid_cell(double p, double origin, double spacing, int n) {
  const double ratio = (p - origin) / spacing;
  const double u = std::isnan(ratio) ? 0.0 : ratio;
  const double last = static_cast<double>(n - 2);
  const int i = u <= 0 ? 0 : u >= last ? n - 2 : static_cast<int>(u);
  return {i, std::clamp(u - i, 0.0, 1.0)};
}

}  // namespace quadify::detail
