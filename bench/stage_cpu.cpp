// The CPU time (all threads) of the planar pipeline's first stages taken apart, on one mesh file: the spatial order,
// the renumbered copy, validation (with its adjacency), scoring and sorting, and the flips of `--retriangulate flip`
// with the adjacency they patch (flip_toward_field, on a copy of the validated mesh, in the pipeline's numbering) and
// the scoring of the flipped mesh that follows them (`rescoring`: score_candidates taking the quads the flips handed
// over where the field is read by point, as the pipeline does), each the least of RUNS runs, with
// quadify-server's memory settings (process_memory.hpp) so that the runs after the first reuse their memory. CPU
// time, not wall time, so that what one change saves shows on a machine others load (docs/PERFORMANCE.md).
// Run: build/bench/stage_cpu MESH [RUNS] [WEIGHT] [FIELD] (default field uniform:30; 2 threads)
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <variant>

#include "mesh_case.hpp"
#include "quadify/field/field_options.hpp"
#include "quadify/pairing.hpp"
#include "quadify/process_memory.hpp"
#include "quadify/retriangulate.hpp"
#include "quadify/validation.hpp"
#include "spatial_order.hpp"

using namespace quadify;

namespace {

double cpu_ms() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

}  // namespace

int main(int argc, char** argv) {
  proto::tune_process_memory(argv);
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s MESH [RUNS] [WEIGHT] [FIELD]\n", argv[0]);
    return 2;
  }
  const int runs = argc > 2 ? std::atoi(argv[2]) : 5;
  const double weight = argc > 3 ? std::atof(argv[3]) : 0.5;
  constexpr int kThreads = 2;
  TriMesh input;
  FieldOptions field_options;
  if (const int failed = bench::load_mesh_case(argv[1], argc > 4 ? argv[4] : "uniform:30", input, field_options))
    return failed;
  enum { kOrder, kRenumber, kValidate, kScoring, kSorting, kFlip, kRescoring, kCount };
  const char* names[kCount] = {"order", "renumber", "validate", "scoring", "sorting", "flip", "rescoring"};
  double least[kCount];
  std::fill(least, least + kCount, 1e300);
  size_t candidate_count = 0, flips = 0;
  for (int run = 0; run < runs; ++run) {
    double ms[kCount];
    double at = cpu_ms();
    const auto lap = [&](int stage) {
      const double now = cpu_ms();
      ms[stage] = now - at;
      at = now;
    };
    const detail::SpatialOrder order = detail::spatial_order(input, kThreads);
    lap(kOrder);
    TriMesh mesh = detail::renumbered(input, order, kThreads);
    lap(kRenumber);
    MeshCheck check = validate_and_orient(mesh, {}, kThreads);
    lap(kValidate);
    if (!check.status.is_ok()) {
      std::fprintf(stderr, "%s\n", check.status.message().c_str());
      return 3;
    }
    MeshField field;
    if (!build_field(mesh, check.adjacency, field_options, {}, kThreads, field, {}).is_ok()) return 3;
    const FieldView view(field, mesh, kThreads);
    std::vector<Candidate> candidates;
    at = cpu_ms();
    score_candidates(mesh, check.adjacency, view, weight, candidates, {}, kThreads, 180, order.triangles.input);
    lap(kScoring);
    sort_candidates(candidates, kThreads, order.triangles.input);
    lap(kSorting);
    candidate_count = candidates.size();
    TriMesh flipped = mesh;
    TriAdjacency adjacency = check.adjacency;
    RetriangulationStats stats;
    RetriangulationContext context{weight, 30, kThreads};
    context.input_triangle = order.triangles.input;
    ScoredSides scored;
    const bool read_by_point = std::holds_alternative<DirectionField>(field);
    at = cpu_ms();
    if (!flip_toward_field(flipped, adjacency, view, context, stats, read_by_point ? &scored : nullptr).is_ok())
      return 3;
    lap(kFlip);
    const FieldView flipped_view(field, flipped, kThreads);  // as the pipeline's (a field not read by point: stale)
    at = cpu_ms();
    score_candidates(flipped, adjacency, flipped_view, weight, candidates, {}, kThreads, 180, order.triangles.input,
                     nullptr, scored.empty() ? nullptr : &scored);
    lap(kRescoring);
    flips = stats.edges_flipped;
    for (int s = 0; s < kCount; ++s) least[s] = std::min(least[s], ms[s]);
  }
  std::printf("%s: %zu triangles, %zu candidates, %zu flips; least CPU ms of %d runs, %d threads:", argv[1],
              input.triangles.size(), candidate_count, flips, runs, kThreads);
  for (int s = 0; s < kCount; ++s) std::printf(" %s %.3f", names[s], least[s]);
  std::printf("\n");
  return 0;
}
