// The stages of issue 9's speed figure that differ between a surface and a planar mesh of the same numbering
// (curved_speed's flat sheet and saddle), one at a time on one thread, so that CPU time is the stage's work.
// Run: build/bench/surface_stages --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
//   (args: triangles, shape 0 flat / 1 saddle, field 0 direction (cos 30°, sin 30°, 0) / 1 boundary, and for
//   scoring whether it keeps the candidates' e_g and e_d for the metrics, for the metrics what they take from
//   scoring and pairing). With the
//   memory settings quadify-server and quadify run with (process_memory.hpp), as curved_speed's `reuse`: the
//   stages' arrays are not page-faulted in afresh by every iteration.
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <memory>
#include <tuple>

#include "curved_shapes.hpp"
#include "fixtures.hpp"
#include "quadify/field/field_options.hpp"
#include "quadify/metrics.hpp"
#include "quadify/pairing.hpp"
#include "quadify/process_memory.hpp"
#include "quadify/repair.hpp"
#include "quadify/surface.hpp"
#include "quadify/validation.hpp"

namespace quadify {
namespace {

// The mesh validated, its field, its sorted candidates, the greedy pairing and its quad mesh, as the pipeline has
// them (in the input's numbering: the pipeline's planar path runs in spatial order instead).
struct Prepared {
  TriMesh given, mesh;
  TriAdjacency adjacency;
  MeshField field;
  std::unique_ptr<FieldView> view;
  std::vector<Candidate> sorted;
  Pairing greedy;
  QuadMesh dominant;
  std::vector<QuadFigures> scored;  // of dominant's quads, kept by scoring (the pipeline's metrics read them)
};

const Prepared& prepared(int64_t triangles, bool curved, bool boundary_field) {
  static std::map<std::tuple<int64_t, bool, bool>, std::unique_ptr<Prepared>> cache;
  auto& slot = cache[{triangles, curved, boundary_field}];
  if (slot) return *slot;
  slot = std::make_unique<Prepared>();
  Prepared& p = *slot;
  const int side = static_cast<int>(std::lround(std::sqrt(triangles / 2.0)));
  p.given = testing::perturbed_grid(side, side, 0.2, 1);
  if (curved) p.given = bench::saddle(p.given, side);
  p.mesh = p.given;
  MeshCheck check = validate_and_orient(p.mesh);
  p.adjacency = std::move(check.adjacency);
  if (!check.planar) {
    const auto features = feature_edges(p.adjacency, triangle_normals(p.mesh), 30);
    p.mesh.tagged_edges.insert(p.mesh.tagged_edges.end(), features.begin(), features.end());
  }
  FieldOptions options;
  if (!boundary_field) {
    options.source = FieldSource::kDirection;
    options.direction = Point3(std::cos(M_PI / 6), std::sin(M_PI / 6), 0);
  }
  if (!build_field(p.mesh, p.adjacency, options, {}, 1, p.field).is_ok()) std::abort();
  p.view = std::make_unique<FieldView>(p.field, p.mesh, 1);
  std::vector<QuadFigures> by_edge;
  score_candidates(p.mesh, p.adjacency, *p.view, 0.5, p.sorted, {}, 1, 30, {}, &by_edge);
  sort_candidates(p.sorted);
  p.greedy = pair_greedy(p.mesh.triangles.size(), p.sorted);
  p.dominant = assemble(p.mesh, p.adjacency, p.greedy, {}, 1);
  p.scored = quad_figures(p.dominant, p.adjacency, by_edge, 1);
  return p;
}

void label(benchmark::State& state) {
  state.SetLabel(std::string(state.range(1) ? "saddle" : "flat") + ", " + (state.range(2) ? "boundary" : "direction"));
}

void BM_Validate(benchmark::State& state) {
  const Prepared& p = prepared(state.range(0), state.range(1), state.range(2));
  for (auto _ : state) {
    state.PauseTiming();
    TriMesh copy = p.given;
    state.ResumeTiming();
    benchmark::DoNotOptimize(validate_and_orient(copy, {}, 1));
  }
  label(state);
}

// The field stage as the pipeline runs it on the mesh (the boundary field: §4.4's samples, eq. 9 at the vertices on a
// surface, on the planar grid on the flat sheet), and the FieldView over it.
void BM_Field(benchmark::State& state) {
  const Prepared& p = prepared(state.range(0), state.range(1), state.range(2));
  FieldOptions options;
  if (!state.range(2)) {
    options.source = FieldSource::kDirection;
    options.direction = Point3(std::cos(M_PI / 6), std::sin(M_PI / 6), 0);
  }
  std::vector<uint8_t> features;
  if (state.range(1)) features = feature_edge_flags(p.adjacency.topology, triangle_normals(p.mesh), 30);
  const SurfaceFieldContext context{30, nullptr, state.range(1) ? &features : nullptr};
  for (auto _ : state) {
    MeshField field;
    if (!build_field(p.mesh, p.adjacency, options, {}, 1, field, context).is_ok()) std::abort();
    const FieldView view(field, p.mesh, 1);
    benchmark::DoNotOptimize(&view);
  }
  label(state);
}

// Scoring with and without keeping each candidate's e_g and e_d for the metrics (figures 1 / 0).
void BM_Scoring(benchmark::State& state) {
  const Prepared& p = prepared(state.range(0), state.range(1), state.range(2));
  std::vector<Candidate> candidates;
  std::vector<QuadFigures> by_edge;
  for (auto _ : state) {
    score_candidates(p.mesh, p.adjacency, *p.view, 0.5, candidates, {}, 1, 30, {}, state.range(3) ? &by_edge : nullptr);
    benchmark::DoNotOptimize(candidates.data());
  }
  label(state);
}

// The metrics computing every figure (known 0); taking the quads' e_g and e_d from scoring (known 1); and also the
// node degrees from the pairing (known 2, paired_node_degrees timed with them: the pipeline's path for the quads it
// scored).
void BM_Metrics(benchmark::State& state) {
  const Prepared& p = prepared(state.range(0), state.range(1), state.range(2));
  for (auto _ : state) {
    if (state.range(3) == 2) {
      const NodeDegrees degrees = paired_node_degrees(p.mesh, p.adjacency, p.greedy.mate);
      benchmark::DoNotOptimize(compute_metrics(p.dominant, *p.view, 1, {}, {p.scored, &degrees}));
    } else {
      const FromPairing known{state.range(3) ? std::span<const QuadFigures>(p.scored) : std::span<const QuadFigures>()};
      benchmark::DoNotOptimize(compute_metrics(p.dominant, *p.view, 1, {}, known));
    }
  }
  label(state);
}

// Greedy's leftovers paired as the pipeline's surface path does (repair renumbers the triangles into Z order).
void BM_Repair(benchmark::State& state) {
  const Prepared& p = prepared(state.range(0), state.range(1), state.range(2));
  for (auto _ : state) {
    benchmark::DoNotOptimize(repair_pairing(p.mesh, p.adjacency, p.sorted, p.greedy, {}, {}, 1, false));
  }
  label(state);
}

#define CASES                                         \
  ->ArgsProduct({{1'000'000}, {0, 1}, {0, 1}})        \
      ->ArgNames({"triangles", "saddle", "boundary"}) \
      ->Unit(benchmark::kMillisecond)
BENCHMARK(BM_Validate)->Args({1'000'000, 0, 0})->Args({1'000'000, 1, 0})->Unit(benchmark::kMillisecond);
#define CASES_WITH_FIGURES                                       \
  ->ArgsProduct({{1'000'000}, {0, 1}, {0, 1}, {0, 1}})           \
      ->ArgNames({"triangles", "saddle", "boundary", "figures"}) \
      ->Unit(benchmark::kMillisecond)
BENCHMARK(BM_Field) CASES;
BENCHMARK(BM_Scoring) CASES_WITH_FIGURES;
BENCHMARK(BM_Metrics)
    ->ArgsProduct({{1'000'000}, {0, 1}, {0, 1}, {0, 1, 2}})
    ->ArgNames({"triangles", "saddle", "boundary", "known"})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Repair) CASES;

}  // namespace
}  // namespace quadify

int main(int argc, char** argv) {
  quadify::proto::tune_process_memory(argv);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
