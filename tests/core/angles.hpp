// Directions made from, and compared by, angles in degrees: shared by the field and quality tests.
#pragma once

#include <algorithm>
#include <cmath>

#include "quadify/geometry.hpp"

namespace quadify {

// The unit direction at `deg` degrees from the x axis.
inline Point2 at_degrees(double deg) {
  const double r = deg * M_PI / 180;
  return {std::cos(r), std::sin(r)};
}

// How far apart two directions in space are as crosses (modulo 90°): 0 … 45 degrees.
inline double cross_gap_degrees(const Point3& a, const Point3& b) {
  const double angle = std::atan2(a.cross(b).norm(), a.dot(b)) * 180 / M_PI;  // 0 … 180
  const double d = std::fmod(angle, 90.0);
  return std::min(d, 90.0 - d);
}

}  // namespace quadify
