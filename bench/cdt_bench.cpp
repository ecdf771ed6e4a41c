// The constrained Delaunay triangulation (core/src/retriangulate/cdt.*) on about 500k points, the size remesh
// triangulates for 1M triangles: random points, an axis-aligned lattice (cocircular everywhere: every incircle
// test of its rectangles falls through the filter to the exact arithmetic), and a lattice turned by 30° inside a
// square whose boundary points are joined by segments (what remesh makes of a uniform field: nearly cocircular).
// Run: build/bench/cdt_bench --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <random>

#include "retriangulate/cdt.hpp"

namespace quadify::detail {
namespace {

struct Input {
  std::vector<Point2> points;
  std::vector<std::array<Index, 2>> segments;
};

Input random_points(size_t n) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(0, 1);
  Input in;
  for (size_t i = 0; i < n; ++i) in.points.emplace_back(u(rng), u(rng));
  return in;
}

Input lattice(size_t n) {
  const int side = static_cast<int>(std::lround(std::sqrt(static_cast<double>(n))));
  Input in;
  for (int j = 0; j < side; ++j)
    for (int i = 0; i < side; ++i) in.points.emplace_back(i / double(side), j / double(side));
  return in;
}

// A unit square's boundary at spacing h (segments between neighbours), and inside it a lattice of spacing h turned
// by 30°, kept h/2 away from the boundary.
Input turned_lattice(size_t n) {
  const double h = 1.0 / std::sqrt(static_cast<double>(n));
  const int m = static_cast<int>(std::lround(1 / h));
  Input in;
  for (int side = 0; side < 4; ++side)
    for (int i = 0; i < m; ++i) {
      const double t = i / double(m);
      const Point2 corners[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
      in.points.push_back(corners[side] + t * (corners[(side + 1) % 4] - corners[side]));
    }
  const Index boundary = static_cast<Index>(in.points.size());
  for (Index i = 0; i < boundary; ++i) in.segments.push_back({i, (i + 1) % boundary});
  const double c = std::cos(M_PI / 6), s = std::sin(M_PI / 6);
  const int reach = static_cast<int>(1.5 / h);
  for (int j = -reach; j <= reach; ++j)
    for (int i = -reach; i <= reach; ++i) {
      const Point2 p(0.5 + h * (c * i - s * j), 0.5 + h * (s * i + c * j));
      if (p.x() > h / 2 && p.x() < 1 - h / 2 && p.y() > h / 2 && p.y() < 1 - h / 2) in.points.push_back(p);
    }
  return in;
}

const Input& input_of(int kind, int64_t n) {
  static std::map<std::pair<int, int64_t>, Input> cache;
  auto it = cache.find({kind, n});
  if (it == cache.end()) {
    Input in = kind == 0 ? random_points(n) : kind == 1 ? lattice(n) : turned_lattice(n);
    it = cache.emplace(std::make_pair(kind, n), std::move(in)).first;
  }
  return it->second;
}

void BM_ConstrainedDelaunay(benchmark::State& state) {
  const Input& in = input_of(static_cast<int>(state.range(0)), state.range(1));
  size_t triangles = 0;
  for (auto _ : state) {
    Triangulation tri;
    const Status status = constrained_delaunay(in.points, in.segments, nullptr, tri);
    if (!status.is_ok()) state.SkipWithError(status.message().c_str());
    triangles = tri.triangles.size();
    benchmark::DoNotOptimize(tri);
  }
  state.counters["points"] = static_cast<double>(in.points.size());
  state.counters["triangles"] = static_cast<double>(triangles);
  state.counters["per_point"] =
      benchmark::Counter(static_cast<double>(in.points.size()),
                         benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
// kind: 0 random, 1 lattice, 2 turned lattice with a segment boundary.
BENCHMARK(BM_ConstrainedDelaunay)
    ->ArgNames({"kind", "n"})
    ->ArgsProduct({{0, 1, 2}, {50000, 500000}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace quadify::detail

BENCHMARK_MAIN();
