// What a converted planar mesh's e_g is made of (docs/QUALITY.md, "What the graded squares' and airfoils' e_g is made
// of"): per quad, the core's e_g (eq. 6) and three departures from a square, each with the e_g the core gives a quad
// that has that departure alone:
//   skew    the largest |corner angle − 90°|; alone: the unit rhombus of that skew
//   aspect  (sum of one pair of opposite sides) / (sum of the other pair), ≥ 1; alone: the rectangle of that aspect
//   taper   the larger ratio of two opposite sides, ≥ 1; alone: the isosceles trapezoid of height 1, sides 1 and taper
// Prints per file the mean e_g, what the quads of e_g < 0.25 ("mild") carry of its sum, their median skew, aspect and
// taper and the mean e_g of each departure alone, then the quads and the share of the e_g sum by skew, and by the
// distance of each quad's centre from the mesh's boundary (the edges of one face) in bands of h, the mean side of its
// quads (docs/QUALITY.md's tables of e_g by distance from the boundary; brute force over the boundary's edges, so
// skipped above kMaxDistancePairs quad-edge pairs).
// Usage: quad_shape FILE...   (the quads of each file: a `quadify convert` output, .msh or .vtk)
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <vector>

#include "quadify/geometry.hpp"
#include "quadify/mesh_io.hpp"
#include "quadify/quality.hpp"

namespace {

using namespace quadify;

constexpr double kMild = 0.25;  // the quads below this e_g: the bulk, away from the seams' and templates' few
constexpr std::array<double, 5> kSkewBins = {3, 6, 10, 15, 1e9};  // degrees: the upper ends
constexpr int kDistanceBands = 8;                                 // of h from the boundary, then the rest
constexpr double kMaxDistancePairs = 2e9;                         // quads × boundary edges, at most

struct Shape {
  double e_g = 0, skew = 0, aspect = 1, taper = 1;
};

double degrees(double radians) { return radians * 180 / std::numbers::pi; }

Shape shape_of(const Quad& q) {
  Shape s;
  s.e_g = geometric_irregularity(q);
  std::array<double, 4> side{};
  for (int k = 0; k < 4; ++k) side[k] = (q[(k + 1) % 4] - q[k]).norm();
  for (int k = 0; k < 4; ++k) {
    const Point2 before = q[(k + 3) % 4] - q[k], after = q[(k + 1) % 4] - q[k];
    const double angle = degrees(std::atan2(std::abs(cross(after, before)), after.dot(before)));
    s.skew = std::max(s.skew, std::abs(angle - 90));
  }
  const double a = (side[0] + side[2]) / (side[1] + side[3]);
  s.aspect = std::max(a, 1 / a);
  s.taper = std::max(std::max(side[0], side[2]) / std::min(side[0], side[2]),
                     std::max(side[1], side[3]) / std::min(side[1], side[3]));
  return s;
}

double rhombus_e_g(double skew_degrees) {
  const double a = (90 - skew_degrees) * std::numbers::pi / 180;
  const Point2 up(std::cos(a), std::sin(a));
  return geometric_irregularity(Quad{Point2(0, 0), Point2(1, 0), Point2(Point2(1, 0) + up), up});
}
double rectangle_e_g(double aspect) {
  return geometric_irregularity(Quad{Point2(0, 0), Point2(aspect, 0), Point2(aspect, 1), Point2(0, 1)});
}
double trapezoid_e_g(double taper) {
  return geometric_irregularity(
      Quad{Point2(0, 0), Point2(1, 0), Point2(0.5 + 0.5 * taper, 1), Point2(0.5 - 0.5 * taper, 1)});
}

// Each quad's centre's distance from the nearest edge of the mesh that only one face uses.
std::vector<double> boundary_distances(const QuadMesh& mesh) {
  const EdgeTopology topology = build_edge_topology(mesh.vertices.size(), mesh.quads, mesh.triangles);
  std::vector<std::array<Point2, 2>> boundary;
  for (size_t e = 0; e < topology.edges.size(); ++e)
    if (topology.edge_face_count[e] == 1)
      boundary.push_back({xy(mesh.vertices[topology.edges[e][0]]), xy(mesh.vertices[topology.edges[e][1]])});
  if (static_cast<double>(mesh.quads.size()) * static_cast<double>(boundary.size()) > kMaxDistancePairs) return {};
  std::vector<double> distance(mesh.quads.size());
  for (size_t f = 0; f < mesh.quads.size(); ++f) {
    Point2 c = Point2::Zero();
    for (Index v : mesh.quads[f]) c += 0.25 * xy(mesh.vertices[v]);
    double nearest2 = std::numeric_limits<double>::infinity();
    for (const auto& [a, b] : boundary) nearest2 = std::min(nearest2, segment_distance2(c, a, b).first);
    distance[f] = std::sqrt(nearest2);
  }
  return distance;
}

double median(std::vector<double> x) {
  if (x.empty()) return 0;
  std::nth_element(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(x.size() / 2), x.end());
  return x[x.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s FILE...\n", argv[0]);
    return 2;
  }
  for (int f = 1; f < argc; ++f) {
    const io::ReadResult read = io::read_mesh(argv[f]);
    if (!read.ok) {
      std::fprintf(stderr, "%s\n", read.error.c_str());
      return 3;
    }
    std::vector<Shape> shapes;
    for (const auto& q : read.mesh.quads) shapes.push_back(shape_of(corners(read.mesh.vertices, q)));
    if (shapes.empty()) {
      std::printf("%s: no quads\n", argv[f]);
      continue;
    }
    double sum = 0, mild_sum = 0, rhombus = 0, rectangle = 0, trapezoid = 0;
    std::vector<double> skew, aspect, taper;
    for (const Shape& s : shapes) {
      sum += s.e_g;
      if (s.e_g >= kMild) continue;
      mild_sum += s.e_g;
      skew.push_back(s.skew), aspect.push_back(s.aspect), taper.push_back(s.taper);
      rhombus += rhombus_e_g(std::min(s.skew, 89.0));
      rectangle += rectangle_e_g(s.aspect);
      trapezoid += trapezoid_e_g(std::min(s.taper, 1e6));
    }
    const double n = static_cast<double>(shapes.size()), mild = static_cast<double>(skew.size());
    std::printf("%s: %zu quads, mean e_g %.4f\n", argv[f], shapes.size(), sum / n);
    std::printf(
        "  e_g < %.2f: %.1f %% of the quads, %.1f %% of the e_g sum, mean e_g %.4f; median skew %.1f deg, "
        "aspect %.3f, taper %.3f; alone: skew %.4f, aspect %.4f, taper %.4f\n",
        kMild, 100 * mild / n, 100 * mild_sum / sum, mild > 0 ? mild_sum / mild : 0.0, median(skew), median(aspect),
        median(taper), mild > 0 ? rhombus / mild : 0.0, mild > 0 ? rectangle / mild : 0.0,
        mild > 0 ? trapezoid / mild : 0.0);
    std::printf("  by skew (deg):");
    double low = 0;
    for (double high : kSkewBins) {
      size_t count = 0;
      double part = 0;
      for (const Shape& s : shapes)
        if (s.skew >= low && s.skew < high) ++count, part += s.e_g;
      if (high < 1e8) {
        std::printf(" [%g, %g) %.1f %% of quads, %.1f %% of e_g;", low, high, 100 * count / n, 100 * part / sum);
      } else {
        std::printf(" >= %g %.1f %% of quads, %.1f %% of e_g\n", low, 100 * count / n, 100 * part / sum);
      }
      low = high;
    }
    const std::vector<double> distance = boundary_distances(read.mesh);
    if (distance.empty()) {
      std::printf("  by distance from the boundary: skipped (more than %g quad-edge pairs)\n", kMaxDistancePairs);
      continue;
    }
    double h = 0;
    for (const auto& q : read.mesh.quads)
      for (int k = 0; k < 4; ++k) h += (xy(read.mesh.vertices[q[(k + 1) % 4]]) - xy(read.mesh.vertices[q[k]])).norm();
    h /= 4 * n;
    std::array<double, kDistanceBands + 1> count{}, part{};
    for (size_t f = 0; f < shapes.size(); ++f) {
      const int band = std::min(kDistanceBands, static_cast<int>(distance[f] / h));
      count[band] += 1, part[band] += shapes[f].e_g;
    }
    std::printf("  by distance from the boundary (h = %.4g, the quads' mean side):", h);
    for (int b = 0; b <= kDistanceBands; ++b) {
      const char* sep = b < kDistanceBands ? ";" : "\n";
      if (b < kDistanceBands)
        std::printf(" [%d, %d) h", b, b + 1);
      else
        std::printf(" >= %d h", b);
      std::printf(" %.1f %% of quads, mean e_g %.3f, %.1f %% of e_g%s", 100 * count[b] / n,
                  count[b] > 0 ? part[b] / count[b] : 0.0, 100 * part[b] / sum, sep);
    }
  }
  return 0;
}
