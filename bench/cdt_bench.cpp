// The constrained Delaunay triangulation (core/src/retriangulate/cdt.*) on about 500k points, the size remesh
// triangulates for 1M triangles: random points, an axis-aligned lattice (cocircular everywhere: every incircle
// test of its rectangles falls through the filter to the exact arithmetic), and a lattice turned by 30° inside a
// square whose boundary points are joined by segments (what remesh makes of a uniform field: nearly cocircular).
// Built with CGAL (scripts/debian-packages.txt, group [compare]; GPL-3, so never in the product: bench/CMakeLists.txt
// finds it for this benchmark alone), the same inputs through CGAL 5.5's Constrained_Delaunay_triangulation_2
// (exact predicates, inexact constructions) in the same run, for a ratio measured side by side.
// Run: build/bench/cdt_bench --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>

#include "point_sets.hpp"
#include "retriangulate/cdt.hpp"

#ifdef QUADIFY_BENCH_CGAL
#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#endif

namespace quadify::detail {
namespace {

using testing::PointSet;

const PointSet& input_of(int kind, int64_t n) {
  static std::map<std::pair<int, int64_t>, PointSet> cache;
  auto it = cache.find({kind, n});
  if (it == cache.end()) {
    PointSet in = kind == 0   ? testing::random_point_set(n, 1)
                  : kind == 1 ? testing::lattice_point_set(n)
                              : testing::turned_lattice_in_square(n, 30);
    it = cache.emplace(std::make_pair(kind, n), std::move(in)).first;
  }
  return it->second;
}

void BM_ConstrainedDelaunay(benchmark::State& state) {
  const PointSet& in = input_of(static_cast<int>(state.range(0)), state.range(1));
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

#ifdef QUADIFY_BENCH_CGAL
// The points and segments given at once (insert_constraints: CGAL sorts the points spatially itself).
void BM_Cgal(benchmark::State& state) {
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Cdt = CGAL::Constrained_Delaunay_triangulation_2<Kernel, CGAL::Default, CGAL::Exact_predicates_tag>;
  const PointSet& in = input_of(static_cast<int>(state.range(0)), state.range(1));
  std::vector<Kernel::Point_2> points;
  for (const Point2& p : in.points) points.emplace_back(p.x(), p.y());
  std::vector<std::pair<size_t, size_t>> segments;
  for (const auto& s : in.segments) segments.emplace_back(s[0], s[1]);
  size_t triangles = 0;
  for (auto _ : state) {
    Cdt cdt;
    cdt.insert_constraints(points.begin(), points.end(), segments.begin(), segments.end());
    if (segments.empty()) cdt.insert(points.begin(), points.end());
    triangles = cdt.number_of_faces();
    benchmark::DoNotOptimize(triangles);
  }
  state.counters["points"] = static_cast<double>(in.points.size());
  state.counters["triangles"] = static_cast<double>(triangles);
  state.counters["per_point"] =
      benchmark::Counter(static_cast<double>(in.points.size()),
                         benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_Cgal)
    ->ArgNames({"kind", "n"})
    ->ArgsProduct({{0, 1, 2}, {50000, 500000}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
#endif

}  // namespace
}  // namespace quadify::detail

BENCHMARK_MAIN();
