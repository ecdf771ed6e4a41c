// Issue 9's figures on curved surface meshes (scripts/make-surface-meshes), each measured here independently of the
// core's own metrics: for every mesh and each of three runs (repair; repair smoothed; repair all-quad smoothed):
//   left     triangles left over / input triangles (repair: at most 0.5 %)
//   span     quads whose two source triangles meet at a feature edge (dihedral > max_dihedral_deg) or a tagged one
//   min SJ   least scaled Jacobian of any corner, against the element's own (Newell) normal; ≤ 0: invalid
//   flips    interior edges that two elements traverse the same way (an element turned over); 0 expected
//   warp     largest angle between the two triangles of either diagonal split of a quad (≤ max_dihedral_deg)
//   dist     smoothed runs: largest distance of an output vertex to the input triangles, over the bounding-box
//            diagonal (≤ 1e-9)
//   e_d      the core's mean e_d (eq. 11, its metrics: no target; to compare changes of the field or the scoring)
// Usage: surface_quality [--smooth N] [--max-dihedral DEG] [--threads N] FILE.msh...   (a Markdown table on stdout)
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <string>
#include <unordered_map>
#include <vector>

#include "quadify/geometry.hpp"
#include "quadify/mesh_io.hpp"
#include "quadify/pipeline.hpp"

namespace {

using namespace quadify;

using Edge = std::pair<Index, Index>;
Edge undirected(Index a, Index b) { return a < b ? Edge{a, b} : Edge{b, a}; }

Point3 triangle_normal(const std::vector<Point3>& v, const std::array<Index, 3>& t) {
  return (v[t[1]] - v[t[0]]).cross(v[t[2]] - v[t[0]]).normalized();
}

// Angle (degrees) between the normals of two triangles sharing edge (a, b), with the second turned to agree with the
// first if both traverse the edge the same way.
double dihedral_deg(const std::vector<Point3>& v, const std::array<Index, 3>& s, const std::array<Index, 3>& t) {
  const auto traverses = [](const std::array<Index, 3>& tri, Index a, Index b) {
    for (int k = 0; k < 3; ++k)
      if (tri[k] == a && tri[(k + 1) % 3] == b) return true;
    return false;
  };
  Index a = 0, b = 0;
  for (int k = 0; k < 3; ++k) {
    const Index p = s[k], q = s[(k + 1) % 3];
    if (std::find(t.begin(), t.end(), p) != t.end() && std::find(t.begin(), t.end(), q) != t.end()) a = p, b = q;
  }
  const double sign = traverses(t, a, b) ? -1.0 : 1.0;  // s traverses (a, b); t should traverse (b, a)
  const double c = std::clamp(sign * triangle_normal(v, s).dot(triangle_normal(v, t)), -1.0, 1.0);
  return std::acos(c) * 180.0 / M_PI;
}

// Distance from p to triangle abc, another way than the core's projection (Ericson's Voronoi regions): the foot of
// p on the triangle's plane if it falls inside (all three edge normals agree), else the nearest of the three edges.
double triangle_distance(const Point3& p, const Point3& a, const Point3& b, const Point3& c) {
  const Point3 n = (b - a).cross(c - a);
  const double area2 = n.squaredNorm();
  if (area2 > 0) {
    const Point3 foot = p - (p - a).dot(n) / area2 * n;
    if ((b - a).cross(foot - a).dot(n) >= 0 && (c - b).cross(foot - b).dot(n) >= 0 &&
        (a - c).cross(foot - c).dot(n) >= 0) {
      return (p - foot).norm();
    }
  }
  return std::sqrt(
      std::min({segment_distance2(p, a, b).first, segment_distance2(p, b, c).first, segment_distance2(p, c, a).first}));
}

// Input triangles hashed into cubic cells by their bounding boxes: the distance of a point near the surface (closer
// than one cell) to the nearest triangle.
class SurfaceDistance {
 public:
  SurfaceDistance(const TriMesh& mesh, double cell) : mesh_(mesh), cell_(cell) {
    for (size_t t = 0; t < mesh.triangles.size(); ++t) {
      Point3 lo = mesh.vertices[mesh.triangles[t][0]], hi = lo;
      for (const Index v : mesh.triangles[t]) lo = lo.cwiseMin(mesh.vertices[v]), hi = hi.cwiseMax(mesh.vertices[v]);
      const auto l = cell_of(lo), h = cell_of(hi);
      for (long i = l[0]; i <= h[0]; ++i)
        for (long j = l[1]; j <= h[1]; ++j)
          for (long k = l[2]; k <= h[2]; ++k) cells_[key({i, j, k})].push_back(static_cast<Index>(t));
    }
  }
  double operator()(const Point3& p) const {
    double best = std::numeric_limits<double>::infinity();
    const auto c = cell_of(p);
    for (long i = -1; i <= 1; ++i)
      for (long j = -1; j <= 1; ++j)
        for (long k = -1; k <= 1; ++k) {
          const auto found = cells_.find(key({c[0] + i, c[1] + j, c[2] + k}));
          if (found == cells_.end()) continue;
          for (const Index t : found->second) {
            const auto& tri = mesh_.triangles[t];
            best = std::min(
                best, triangle_distance(p, mesh_.vertices[tri[0]], mesh_.vertices[tri[1]], mesh_.vertices[tri[2]]));
          }
        }
    return best;
  }

 private:
  std::array<long, 3> cell_of(const Point3& p) const {
    return {std::lround(std::floor(p.x() / cell_)), std::lround(std::floor(p.y() / cell_)),
            std::lround(std::floor(p.z() / cell_))};
  }
  static uint64_t key(const std::array<long, 3>& c) {
    return (static_cast<uint64_t>(c[0] & 0x1fffff) << 42) | (static_cast<uint64_t>(c[1] & 0x1fffff) << 21) |
           static_cast<uint64_t>(c[2] & 0x1fffff);
  }
  const TriMesh& mesh_;
  double cell_;
  std::unordered_map<uint64_t, std::vector<Index>> cells_;
};

struct Figures {
  size_t quads = 0, left = 0, spans = 0, flips = 0;
  double min_sj = std::numeric_limits<double>::infinity(), max_warp = 0, max_distance = -1, seconds = 0;
};

// Scaled Jacobian of corner `k` of a polygon against normal n: sine of the corner's angle, signed.
template <size_t N>
double corner_sj(const std::vector<Point3>& v, const std::array<Index, N>& e, size_t k, const Point3& n) {
  const Point3 next = v[e[(k + 1) % N]] - v[e[k]], prev = v[e[(k + N - 1) % N]] - v[e[k]];
  return next.cross(prev).dot(n) / (next.norm() * prev.norm());
}

template <size_t N>
Point3 newell_normal(const std::vector<Point3>& v, const std::array<Index, N>& e) {
  Point3 n = Point3::Zero();
  for (size_t k = 0; k < N; ++k) n += v[e[k]].cross(v[e[(k + 1) % N]]);
  return n.normalized();
}

double quad_warp_deg(const std::vector<Point3>& v, const std::array<Index, 4>& q) {
  const auto angle = [&](const std::array<Index, 3>& s, const std::array<Index, 3>& t) {
    return std::acos(std::clamp(triangle_normal(v, s).dot(triangle_normal(v, t)), -1.0, 1.0)) * 180.0 / M_PI;
  };
  return std::max(angle({q[0], q[1], q[2]}, {q[0], q[2], q[3]}), angle({q[1], q[2], q[3]}, {q[1], q[3], q[0]}));
}

Figures measure(const TriMesh& in, const std::map<Edge, bool>& tagged, const ConvertResult& r, double max_dihedral,
                const SurfaceDistance* distance, double size) {
  Figures f;
  const QuadMesh& out = r.mesh;
  f.quads = out.quads.size();
  f.left = out.triangles.size();
  for (const auto& s : out.quad_sources) {
    if (s[0] < 0 || s[1] < 0) continue;
    const auto& a = in.triangles[static_cast<size_t>(s[0])];
    const auto& b = in.triangles[static_cast<size_t>(s[1])];
    for (int k = 0; k < 3; ++k) {
      const Edge e = undirected(a[k], a[(k + 1) % 3]);
      if (std::find(b.begin(), b.end(), e.first) == b.end() || std::find(b.begin(), b.end(), e.second) == b.end())
        continue;
      if (tagged.count(e) || dihedral_deg(in.vertices, a, b) > max_dihedral) ++f.spans;
    }
  }
  std::map<std::pair<Index, Index>, int> directed;
  const auto record = [&](auto& element) {
    for (size_t k = 0; k < element.size(); ++k) ++directed[{element[k], element[(k + 1) % element.size()]}];
  };
  for (const auto& q : out.quads) {
    const Point3 n = newell_normal(out.vertices, q);
    for (size_t k = 0; k < 4; ++k) f.min_sj = std::min(f.min_sj, corner_sj(out.vertices, q, k, n));
    f.max_warp = std::max(f.max_warp, quad_warp_deg(out.vertices, q));
    record(q);
  }
  for (const auto& t : out.triangles) {
    const Point3 n = newell_normal(out.vertices, t);
    for (size_t k = 0; k < 3; ++k) f.min_sj = std::min(f.min_sj, corner_sj(out.vertices, t, k, n) * 2 / std::sqrt(3.0));
    record(t);
  }
  for (const auto& [edge, count] : directed)
    if (count > 1) ++f.flips;
  if (distance != nullptr) {
    f.max_distance = 0;
    for (const Point3& p : out.vertices) f.max_distance = std::max(f.max_distance, (*distance)(p) / size);
  }
  return f;
}

}  // namespace

int main(int argc, char** argv) {
  int smooth = 5, threads = 0;
  double max_dihedral = 30;
  std::vector<std::string> files;
  for (int k = 1; k < argc; ++k) {
    const std::string arg = argv[k];
    if (arg == "--smooth" && k + 1 < argc)
      smooth = std::atoi(argv[++k]);
    else if (arg == "--max-dihedral" && k + 1 < argc)
      max_dihedral = std::atof(argv[++k]);
    else if (arg == "--threads" && k + 1 < argc)
      threads = std::atoi(argv[++k]);
    else
      files.push_back(arg);
  }
  if (files.empty()) {
    std::fprintf(stderr, "usage: surface_quality [--smooth N] [--max-dihedral DEG] [--threads N] FILE.msh...\n");
    return 2;
  }
  std::printf("| mesh | triangles | run | quads | left | span | min SJ | flips | warp° | dist/size | e_d | s | ok |\n");
  std::printf("|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|\n");
  bool all_ok = true;
  for (const std::string& file : files) {
    const io::ReadResult read = io::read_mesh(file);
    TriMesh mesh;
    std::string error;
    if (!read.ok || !io::to_tri_mesh(read.mesh, mesh, error)) {
      std::fprintf(stderr, "%s: %s\n", file.c_str(), read.ok ? error.c_str() : read.error.c_str());
      return 1;
    }
    std::map<Edge, std::vector<Index>> edge_triangles;
    for (size_t t = 0; t < mesh.triangles.size(); ++t)
      for (int k = 0; k < 3; ++k)
        edge_triangles[undirected(mesh.triangles[t][k], mesh.triangles[t][(k + 1) % 3])].push_back(
            static_cast<Index>(t));
    std::map<Edge, bool> tagged;
    for (const TaggedEdge& e : mesh.tagged_edges) tagged[undirected(e.v0, e.v1)] = true;
    Point3 lo = mesh.vertices[0], hi = lo;
    double edge_sum = 0;
    for (const Point3& p : mesh.vertices) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    for (const auto& [e, ts] : edge_triangles) edge_sum += (mesh.vertices[e.first] - mesh.vertices[e.second]).norm();
    const double size = (hi - lo).norm();
    const SurfaceDistance distance(mesh, 2 * edge_sum / static_cast<double>(edge_triangles.size()));

    struct Run {
      const char* name;
      bool all_quad;
      int smooth;
    };
    const Run runs[] = {
        {"repair", false, 0}, {"repair, smoothed", false, smooth}, {"all-quad, smoothed", true, smooth}};
    std::string name = file.substr(file.find_last_of('/') + 1);
    name = name.substr(0, name.find('.'));
    for (const Run& run : runs) {
      ConvertOptions options;
      options.pairing = PairingStrategy::kRepair;
      options.all_quad = run.all_quad;
      options.smoothing_iterations = run.smooth;
      options.max_dihedral_deg = max_dihedral;
      options.threads = threads;
      const auto start = std::chrono::steady_clock::now();
      const ConvertResult r = convert(mesh, options);
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (!r.status.is_ok()) {
        std::fprintf(stderr, "%s (%s): %s\n", file.c_str(), run.name, r.status.message().c_str());
        return 1;
      }
      Figures f = measure(mesh, tagged, r, max_dihedral, run.smooth > 0 ? &distance : nullptr, size);
      f.seconds = seconds;
      const double left = 100.0 * static_cast<double>(f.left) / static_cast<double>(mesh.triangles.size());
      const bool ok = (run.all_quad || left <= 0.5) && f.spans == 0 && f.min_sj > 0 && f.flips == 0 &&
                      f.max_warp <= max_dihedral && (f.max_distance < 0 || f.max_distance <= 1e-9);
      all_ok = all_ok && ok;
      char dist[32] = "–";
      if (f.max_distance >= 0) std::snprintf(dist, sizeof dist, "%.1e", f.max_distance);
      std::printf("| %s | %zu | %s | %zu | %.3f %% | %zu | %.3f | %zu | %.2f | %s | %.4f | %.2f | %s |\n", name.c_str(),
                  mesh.triangles.size(), run.name, f.quads, left, f.spans, f.min_sj, f.flips, f.max_warp, dist,
                  r.metrics.mean_e_d, f.seconds, ok ? "yes" : "**no**");
      std::fflush(stdout);
    }
  }
  return all_ok ? 0 : 1;
}
