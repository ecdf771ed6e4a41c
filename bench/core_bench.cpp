// Per-stage cost of the core on generated perturbed grids of about 10k, 100k and 1M triangles.
// Run: build/bench/core_bench --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>

#include "fixtures.hpp"
#include "planar_overlap.hpp"
#include "quadify/pipeline.hpp"
#include "quadify/split.hpp"
#include "quadify/validation.hpp"

namespace quadify {
namespace {

// A perturbed grid with about `triangles` triangles, made once per size.
const TriMesh& mesh_of(int64_t triangles) {
  static std::map<int64_t, TriMesh> cache;
  auto it = cache.find(triangles);
  if (it == cache.end()) {
    const int side = static_cast<int>(std::lround(std::sqrt(triangles / 2.0)));
    it = cache.emplace(triangles, testing::perturbed_grid(side, side, 0.2, 1)).first;
  }
  return it->second;
}

// Time per triangle, printed with an SI prefix ("52n" is 52 ns); from wall time, as the benchmarks use real time.
void per_triangle(benchmark::State& state, size_t triangles) {
  state.counters["per_tri"] = benchmark::Counter(
      static_cast<double>(triangles), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

struct Prepared {
  TriMesh mesh;
  TriAdjacency adjacency;
  DirectionField field;
  std::vector<Candidate> sorted;
  Pairing pairing;
  QuadMesh dominant;
};

const Prepared& prepared(int64_t triangles) {
  static std::map<int64_t, Prepared> cache;
  auto it = cache.find(triangles);
  if (it != cache.end()) return it->second;
  Prepared p;
  p.mesh = mesh_of(triangles);
  p.adjacency = validate_and_orient(p.mesh).adjacency;
  p.field = DirectionField::from_grid(testing::uniform_grid(30), Averaging::kCross);
  score_candidates(p.mesh, p.adjacency, p.field, 0.5, p.sorted);
  sort_candidates(p.sorted);
  p.pairing = pair_greedy(p.mesh.triangles.size(), p.sorted);
  p.dominant = assemble(p.mesh, p.adjacency, p.pairing);
  return cache.emplace(triangles, std::move(p)).first->second;
}

void BM_Validate(benchmark::State& state) {
  const TriMesh& mesh = mesh_of(state.range(0));
  for (auto _ : state) {
    TriMesh copy = mesh;
    benchmark::DoNotOptimize(validate_and_orient(copy));
  }
  per_triangle(state, mesh.triangles.size());
}

// Validation's overlap check alone (planar_overlap.hpp), with the convex-loop shortcut (second argument 1: a grid's
// outline is one convex loop) or the triangulation every mesh else takes (0).
void BM_PlanarOverlap(benchmark::State& state) {
  const Prepared& p = prepared(state.range(0));
  const auto shortcut = state.range(1) ? detail::ConvexLoopShortcut::kTake : detail::ConvexLoopShortcut::kSkip;
  for (auto _ : state)
    benchmark::DoNotOptimize(detail::check_planar_overlap(p.mesh, p.adjacency.topology, {}, shortcut));
  per_triangle(state, p.mesh.triangles.size());
}

void BM_Adjacency(benchmark::State& state) {
  const TriMesh& mesh = mesh_of(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(build_adjacency(mesh));
  per_triangle(state, mesh.triangles.size());
}

void BM_BoundaryField(benchmark::State& state) {
  const Prepared& p = prepared(state.range(0));
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        DirectionField::from_samples(boundary_samples(p.mesh, p.adjacency), choose_grid(p.mesh), Averaging::kCross));
  }
  per_triangle(state, p.mesh.triangles.size());
}

void BM_Scoring(benchmark::State& state) {
  const Prepared& p = prepared(state.range(0));
  std::vector<Candidate> candidates;
  for (auto _ : state) score_candidates(p.mesh, p.adjacency, p.field, 0.5, candidates);
  per_triangle(state, p.mesh.triangles.size());
}

void BM_Sort(benchmark::State& state) {
  const Prepared& p = prepared(state.range(0));
  std::vector<Candidate> unsorted;
  score_candidates(p.mesh, p.adjacency, p.field, 0.5, unsorted);
  for (auto _ : state) {
    state.PauseTiming();
    std::vector<Candidate> c = unsorted;
    state.ResumeTiming();
    sort_candidates(c);
  }
  per_triangle(state, p.mesh.triangles.size());
}

void BM_PairGreedy(benchmark::State& state) {
  const Prepared& p = prepared(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(pair_greedy(p.mesh.triangles.size(), p.sorted));
  per_triangle(state, p.mesh.triangles.size());
}

void BM_Assemble(benchmark::State& state) {
  const Prepared& p = prepared(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(assemble(p.mesh, p.adjacency, p.pairing));
  per_triangle(state, p.mesh.triangles.size());
}

void BM_AllQuad(benchmark::State& state) {
  const Prepared& p = prepared(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(split_to_all_quads(p.dominant));
  per_triangle(state, p.mesh.triangles.size());
}

// The whole core pipeline: greedy, no smoothing, a uniform grid field, metrics included.
void BM_ConvertGrid(benchmark::State& state) {
  const TriMesh& mesh = mesh_of(state.range(0));
  ConvertOptions options;
  options.field.source = FieldSource::kGrid;
  options.field.grid = testing::uniform_grid(30);
  for (auto _ : state) benchmark::DoNotOptimize(convert(mesh, options));
  per_triangle(state, mesh.triangles.size());
}

// The same with the default boundary-aligned field.
void BM_ConvertBoundary(benchmark::State& state) {
  const TriMesh& mesh = mesh_of(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(convert(mesh, {}));
  per_triangle(state, mesh.triangles.size());
}

// Wall time is what counts for the threaded stages (scoring, field, validation, metrics, convert).
#define SIZES ->Arg(10'000)->Arg(100'000)->Arg(1'000'000)->Unit(benchmark::kMillisecond)->UseRealTime()
BENCHMARK(BM_Validate) SIZES;
BENCHMARK(BM_Adjacency) SIZES;
BENCHMARK(BM_PlanarOverlap)->ArgsProduct({{2'000, 100'000}, {0, 1}})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_BoundaryField) SIZES;
BENCHMARK(BM_Scoring) SIZES;
BENCHMARK(BM_Sort) SIZES;
BENCHMARK(BM_PairGreedy) SIZES;
BENCHMARK(BM_Assemble) SIZES;
BENCHMARK(BM_AllQuad) SIZES;
BENCHMARK(BM_ConvertGrid) SIZES;
BENCHMARK(BM_ConvertBoundary) SIZES;

}  // namespace
}  // namespace quadify

BENCHMARK_MAIN();
