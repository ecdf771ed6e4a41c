// Small surface meshes made by formula for the surface field tests: a faceted cylinder patch, a sphere cap, a
// torus, a sheet bent along a crease.
#pragma once

#include <array>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "fixtures.hpp"
#include "quadify/mesh.hpp"

namespace quadify::testing {

using Surface = TriMesh;

inline TriAdjacency adjacency_of(const TriMesh& s) { return build_adjacency(s); }

// A (nu + 1) × (nv + 1) grid of points f(i, j), each cell cut into two triangles counter-clockwise in (i, j);
// `wrap_u`, `wrap_v`: the last row or column is the first again.
template <typename F>
Surface parametric(int nu, int nv, bool wrap_u, bool wrap_v, F f) {
  Surface s;
  const int cu = wrap_u ? nu : nu + 1, cv = wrap_v ? nv : nv + 1;
  for (int j = 0; j < cv; ++j)
    for (int i = 0; i < cu; ++i) s.vertices.push_back(f(i, j));
  auto id = [&](int i, int j) { return static_cast<Index>((j % cv) * cu + (i % cu)); };
  for (int j = 0; j < nv; ++j) {
    for (int i = 0; i < nu; ++i) {
      const Index a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      s.triangles.push_back({a, b, c});
      s.triangles.push_back({a, c, d});
    }
  }
  return s;
}

// Radius r about the z axis, angles 0 … `angle`, heights 0 … `height`: nu × nv rectangles, each planar.
inline Surface cylinder_patch(int nu, int nv, double r, double angle, double height) {
  return parametric(nu, nv, false, false, [&](int i, int j) {
    const double a = angle * i / nu;
    return Point3(r * std::cos(a), r * std::sin(a), height * j / nv);
  });
}

// The part of the sphere of radius r about the origin within `polar` radians of +z: a pole and `rings` rings of
// `around` vertices; normals outward.
inline Surface sphere_cap(int around, int rings, double r, double polar) {
  Surface s;
  s.vertices.emplace_back(0, 0, r);
  for (int k = 1; k <= rings; ++k) {
    const double phi = polar * k / rings;
    for (int i = 0; i < around; ++i) {
      const double a = 2 * M_PI * i / around;
      s.vertices.emplace_back(r * std::sin(phi) * std::cos(a), r * std::sin(phi) * std::sin(a), r * std::cos(phi));
    }
  }
  auto ring = [&](int k, int i) { return static_cast<Index>(1 + (k - 1) * around + (i % around)); };
  for (int i = 0; i < around; ++i) s.triangles.push_back({0, ring(1, i), ring(1, i + 1)});
  for (int k = 1; k < rings; ++k) {
    for (int i = 0; i < around; ++i) {
      s.triangles.push_back({ring(k, i), ring(k + 1, i), ring(k + 1, i + 1)});
      s.triangles.push_back({ring(k, i), ring(k + 1, i + 1), ring(k, i + 1)});
    }
  }
  return s;
}

// A closed torus about the z axis (radii R and r), nu × nv planar trapezoids; normals outward.
inline Surface torus(int nu, int nv, double R, double r) {
  return parametric(nu, nv, true, true, [&](int i, int j) {
    const double u = 2 * M_PI * i / nu, v = 2 * M_PI * j / nv;
    return Point3((R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u), r * std::sin(v));
  });
}

// The unit grid over [0, nx] × [0, ny] (structured_grid's triangles) with the half x > nx/2 turned up by `angle`
// about the crease line x = nx/2 (nx even).
inline Surface bent_sheet(int nx, int ny, double angle) {
  const double crease = nx / 2;
  return parametric(nx, ny, false, false, [&](int i, int j) {
    const double x = i;
    if (x <= crease) return Point3(x, j, 0);
    return Point3(crease + (x - crease) * std::cos(angle), j, (x - crease) * std::sin(angle));
  });
}

// Four surfaces of many scoring chunks and both kinds of curvature: a perturbed 30 × 30 grid bent into a saddle, a
// cylinder patch, a sphere cap and a sheet bent 90° along a crease.
inline std::vector<std::pair<std::string, Surface>> curved_surfaces() {
  Surface saddle = perturbed_grid(30, 30, 0.2, 5);
  for (Point3& p : saddle.vertices) {
    const double u = p.x() / 15 - 1, v = p.y() / 15 - 1;
    p.z() = 7.5 * (u * u - v * v);
  }
  return {{"saddle", saddle},
          {"cylinder", cylinder_patch(24, 10, 3, 2.5, 4)},
          {"sphere cap", sphere_cap(24, 8, 2, 1.2)},
          {"bent sheet", bent_sheet(12, 8, M_PI / 2)}};
}

}  // namespace quadify::testing
