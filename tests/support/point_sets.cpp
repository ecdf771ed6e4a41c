#include "point_sets.hpp"

#include <cmath>
#include <random>

namespace quadify::testing {

PointSet random_point_set(size_t n, uint32_t seed) {
  std::mt19937 rng(seed);
  // Doubles from the engine's integers directly: std::uniform_real_distribution's results differ by library.
  auto unit = [&] { return static_cast<double>(rng()) / 4294967296.0; };
  PointSet set;
  for (size_t i = 0; i < n; ++i) {
    const double x = unit();
    set.points.emplace_back(x, unit());
  }
  return set;
}

PointSet lattice_point_set(size_t n) {
  const int side = static_cast<int>(std::lround(std::sqrt(static_cast<double>(n))));
  PointSet set;
  for (int j = 0; j < side; ++j)
    for (int i = 0; i < side; ++i) set.points.emplace_back(i / double(side), j / double(side));
  return set;
}

PointSet turned_lattice_in_square(size_t n, double degrees) {
  const double h = 1.0 / std::sqrt(static_cast<double>(n));
  const int m = static_cast<int>(std::lround(1 / h));
  const Point2 corners[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  PointSet set;
  for (int side = 0; side < 4; ++side)
    for (int i = 0; i < m; ++i)
      set.points.push_back(corners[side] + (i / double(m)) * (corners[(side + 1) % 4] - corners[side]));
  const Index boundary = static_cast<Index>(set.points.size());
  for (Index i = 0; i < boundary; ++i) set.segments.push_back({i, (i + 1) % boundary});
  const double c = std::cos(degrees * M_PI / 180), s = std::sin(degrees * M_PI / 180);
  const int reach = static_cast<int>(std::ceil(1.5 / h));
  for (int j = -reach; j <= reach; ++j)
    for (int i = -reach; i <= reach; ++i) {
      const Point2 p(0.5 + h * (c * i - s * j), 0.5 + h * (s * i + c * j));
      if (p.x() > h / 2 && p.x() < 1 - h / 2 && p.y() > h / 2 && p.y() < 1 - h / 2) set.points.push_back(p);
    }
  return set;
}

}  // namespace quadify::testing
