// Pairing strategies compared on perturbed grids of about 10k, 100k and 1M triangles (boundary field, a = 0.5):
// the pairing stage alone (greedy; greedy + repair; optimal) and the whole conversion with each strategy.
// Run: build/bench/pairing_bench --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>

#include "fixtures.hpp"
#include "quadify/matching.hpp"
#include "quadify/pipeline.hpp"
#include "quadify/repair.hpp"
#include "quadify/validation.hpp"

namespace quadify {
namespace {

struct Prepared {
  TriMesh mesh;
  TriAdjacency adjacency;
  std::vector<Candidate> sorted;
};

// A perturbed grid with about `triangles` triangles and its sorted candidates, made once per size.
const Prepared& prepared(int64_t triangles) {
  static std::map<int64_t, Prepared> cache;
  auto it = cache.find(triangles);
  if (it != cache.end()) return it->second;
  Prepared p;
  const int side = static_cast<int>(std::lround(std::sqrt(triangles / 2.0)));
  p.mesh = testing::perturbed_grid(side, side, 0.2, 1);
  p.adjacency = validate_and_orient(p.mesh).adjacency;
  const DirectionField field =
      DirectionField::from_samples(boundary_samples(p.mesh, p.adjacency), choose_grid(p.mesh), Averaging::kCross);
  score_candidates(p.mesh, p.adjacency, field, 0.5, p.sorted);
  sort_candidates(p.sorted);
  return cache.emplace(triangles, std::move(p)).first->second;
}

void report(benchmark::State& state, size_t triangles, const Pairing& pairing) {
  state.counters["ns_per_tri"] =
      benchmark::Counter(static_cast<double>(triangles) * 1e-9,
                         benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["leftover_pct"] = 100.0 * static_cast<double>(triangles - 2 * pairing.pairs) / triangles;
}

void BM_PairingGreedy(benchmark::State& state) {
  const Prepared& p = prepared(state.range(0));
  Pairing pairing;
  for (auto _ : state) benchmark::DoNotOptimize(pairing = pair_greedy(p.mesh.triangles.size(), p.sorted));
  report(state, p.mesh.triangles.size(), pairing);
}

void BM_PairingRepair(benchmark::State& state) {  // greedy included: this is what --pairing repair runs
  const Prepared& p = prepared(state.range(0));
  Pairing pairing;
  for (auto _ : state) {
    pairing = repair_pairing(p.mesh, p.adjacency, p.sorted, pair_greedy(p.mesh.triangles.size(), p.sorted));
    benchmark::DoNotOptimize(pairing);
  }
  report(state, p.mesh.triangles.size(), pairing);
}

void BM_PairingOptimal(benchmark::State& state) {
  const Prepared& p = prepared(state.range(0));
  Pairing pairing;
  for (auto _ : state) benchmark::DoNotOptimize(pairing = optimal_pairing(p.mesh.triangles.size(), p.sorted));
  report(state, p.mesh.triangles.size(), pairing);
}

// The whole conversion (default boundary field, no smoothing) with each strategy.
void BM_Convert(benchmark::State& state, PairingStrategy strategy) {
  const Prepared& p = prepared(state.range(0));
  ConvertOptions options;
  options.pairing = strategy;
  size_t leftovers = 0;
  for (auto _ : state) {
    const ConvertResult r = convert(p.mesh, options);
    leftovers = r.mesh.triangles.size();
    benchmark::DoNotOptimize(r);
  }
  Pairing as_pairing;
  as_pairing.pairs = (p.mesh.triangles.size() - leftovers) / 2;
  report(state, p.mesh.triangles.size(), as_pairing);
}

#define SIZES ->Arg(10'000)->Arg(100'000)->Arg(1'000'000)->Unit(benchmark::kMillisecond)
// Optimal stops at 100k: LEMON's blossom is far from linear on real meshes (these grids pair perfectly almost
// at once, but a 94k-triangle gmsh plate takes 1.2–1.9 s and a 938k one 65 s of CPU), so 1M is impractical.
#define OPTIMAL_SIZES ->Arg(10'000)->Arg(100'000)->Unit(benchmark::kMillisecond)
BENCHMARK(BM_PairingGreedy) SIZES;
BENCHMARK(BM_PairingRepair) SIZES;
BENCHMARK(BM_PairingOptimal) OPTIMAL_SIZES;
BENCHMARK_CAPTURE(BM_Convert, greedy, PairingStrategy::kGreedy) SIZES;
BENCHMARK_CAPTURE(BM_Convert, repair, PairingStrategy::kRepair) SIZES;
BENCHMARK_CAPTURE(BM_Convert, optimal, PairingStrategy::kOptimal) OPTIMAL_SIZES;

}  // namespace
}  // namespace quadify

BENCHMARK_MAIN();
