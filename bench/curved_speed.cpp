// Issue 9's speed figure: one mesh's connectivity and numbering converted flat and bent (a cylinder, a saddle), runs
// interleaved (flat, cylinder, saddle, flat, …) so that the machine's noise falls on all three alike; the median of
// each core stage and of the whole conversion, and each shape's total over the flat one's.
// Usage: curved_speed [TRIANGLES] [RUNS] [greedy|repair|optimal] [direction|boundary] [reuse|fresh] [cpu]
//   (defaults 1000000, 5, repair, direction: one constant direction (cos 30°, sin 30°, 0), projected on a surface;
//   reuse: the memory settings quadify-server and quadify run with (process_memory.hpp: freed memory is kept and
//   reused, huge pages), so that the runs after the first page-fault nothing in; fresh: glibc's defaults, every
//   large array mapped afresh and page-faulted in by each conversion); cpu: instead of the pipeline, the field and
//   scoring stages alone (build_field, FieldView, score_candidates on each shape as given, the flat one in the grid's
//   numbering), timed in the process's CPU time (all threads), the least of the runs: steadier than wall time on a
//   loaded machine)
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <limits>
#include <string>
#include <vector>

#include "fixtures.hpp"
#include "quadify/field/field_options.hpp"
#include "quadify/option_names.hpp"
#include "quadify/pairing.hpp"
#include "quadify/pipeline.hpp"
#include "quadify/process_memory.hpp"

namespace {

using namespace quadify;

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

// (x, y) of the flat sheet wrapped isometrically a quarter turn around a cylinder along y.
TriMesh cylinder(TriMesh mesh, double width) {
  const double radius = width / (M_PI / 2);
  for (Point3& p : mesh.vertices) {
    const double angle = p.x() / radius;
    p = Point3(radius * std::sin(angle), p.y(), radius * (1 - std::cos(angle)));
  }
  return mesh;
}

// z = h·(u² − v²) over the sheet, u and v in [−1, 1], h a quarter of the width.
TriMesh saddle(TriMesh mesh, double width) {
  for (Point3& p : mesh.vertices) {
    const double u = 2 * p.x() / width - 1, v = 2 * p.y() / width - 1;
    p.z() = 0.25 * width * (u * u - v * v);
  }
  return mesh;
}

// The process's CPU time in ms (all its threads).
double cpu_ms() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
}

// The field and scoring stages alone on each mesh, `runs` times interleaved: the least CPU time of each.
int field_and_scoring_cpu(const std::array<TriMesh, 3>& meshes, const std::array<const char*, 3>& names,
                          const ConvertOptions& options, int runs) {
  std::array<std::array<double, 2>, 3> best;
  for (auto& b : best) b.fill(std::numeric_limits<double>::infinity());
  for (int run = 0; run < runs; ++run) {
    for (size_t m = 0; m < meshes.size(); ++m) {
      const TriAdjacency adjacency = build_adjacency(meshes[m], options.threads);
      MeshField field;
      const double start = cpu_ms();
      const Status status = build_field(meshes[m], adjacency, options.field, {}, options.threads, field);
      const FieldView view(field, meshes[m], options.threads);
      const double built = cpu_ms();
      std::vector<Candidate> candidates;
      score_candidates(meshes[m], adjacency, view, options.weight, candidates, {}, options.threads,
                       options.max_dihedral_deg);
      const double scored = cpu_ms();
      if (!status.is_ok()) {
        std::fprintf(stderr, "%s: %s\n", names[m], status.message().c_str());
        return 1;
      }
      best[m] = {std::min(best[m][0], built - start), std::min(best[m][1], scored - built)};
    }
  }
  std::printf("%zu triangles, field %s, %d interleaved runs each, least CPU ms (all threads)\n\n",
              meshes[0].triangles.size(), std::string(option_name(options.field.source)).c_str(), runs);
  std::printf("| stage | %s | %s | %s |\n|---|---:|---:|---:|\n", names[0], names[1], names[2]);
  std::printf("| field | %.0f | %.0f | %.0f |\n", best[0][0], best[1][0], best[2][0]);
  std::printf("| scoring | %.0f | %.0f | %.0f |\n", best[0][1], best[1][1], best[2][1]);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string memory = argc > 5 ? argv[5] : "reuse";
  if (memory == "reuse") {
    proto::tune_process_memory(argv);
  } else if (memory != "fresh") {
    std::fprintf(stderr, "memory: reuse or fresh\n");
    return 2;
  }
  const long triangles = argc > 1 ? std::atol(argv[1]) : 1'000'000;
  const int runs = argc > 2 ? std::max(1, std::atoi(argv[2])) : 5;
  ConvertOptions options;
  if (argc > 3 && !parse_option(argv[3], options.pairing).is_ok()) {
    std::fprintf(stderr, "pairing: %s\n", parse_option(argv[3], options.pairing).message().c_str());
    return 2;
  }
  const std::string field = argc > 4 ? argv[4] : "direction";
  if (field == "direction") {
    options.field.source = FieldSource::kDirection;
    options.field.direction = Point3(std::cos(M_PI / 6), std::sin(M_PI / 6), 0);
  } else if (field != "boundary") {
    std::fprintf(stderr, "field: direction or boundary\n");
    return 2;
  }
  const int side = static_cast<int>(std::lround(std::sqrt(triangles / 2.0)));
  const TriMesh flat = testing::perturbed_grid(side, side, 0.2, 1);
  const double width = side;  // perturbed_grid: unit cells
  const std::array<TriMesh, 3> meshes{flat, cylinder(flat, width), saddle(flat, width)};
  const std::array<const char*, 3> names{"flat", "cylinder", "saddle"};
  if (argc > 6) {
    if (std::string(argv[6]) != "cpu") {
      std::fprintf(stderr, "sixth argument: cpu or nothing\n");
      return 2;
    }
    return field_and_scoring_cpu(meshes, names, options, runs);
  }

  std::array<std::vector<double>, 3> totals;
  std::array<std::array<std::vector<double>, kStageCount>, 3> stages;
  std::array<ConvertResult, 3> last;
  for (int run = 0; run < runs; ++run) {
    for (size_t m = 0; m < meshes.size(); ++m) {
      ConvertResult r = convert(meshes[m], options);
      if (!r.status.is_ok()) {
        std::fprintf(stderr, "%s: %s\n", names[m], r.status.message().c_str());
        return 1;
      }
      totals[m].push_back(r.total_ms);
      for (size_t s = 0; s < kStageCount; ++s) stages[m][s].push_back(r.stage_ms[s]);
      last[m] = std::move(r);
    }
  }
  std::printf("%zu triangles, pairing %s, field %s, memory %s, %d interleaved runs each, medians in ms\n\n",
              flat.triangles.size(), std::string(option_name(options.pairing)).c_str(), field.c_str(), memory.c_str(),
              runs);
  std::printf("| stage | flat | cylinder | saddle |\n|---|---:|---:|---:|\n");
  for (size_t s = 0; s < kStageCount; ++s) {
    if (median(stages[0][s]) == 0 && median(stages[1][s]) == 0) continue;
    std::printf("| %s | %.0f | %.0f | %.0f |\n", std::string(stage_name(static_cast<Stage>(s))).c_str(),
                median(stages[0][s]), median(stages[1][s]), median(stages[2][s]));
  }
  std::printf("| **total** | **%.0f** | **%.0f** | **%.0f** |\n", median(totals[0]), median(totals[1]),
              median(totals[2]));
  std::printf("| total / flat | 1 | %.2f | %.2f |\n", median(totals[1]) / median(totals[0]),
              median(totals[2]) / median(totals[0]));
  std::printf("| quads (left) | %zu (%zu) | %zu (%zu) | %zu (%zu) |\n", last[0].metrics.quads,
              last[0].metrics.triangles, last[1].metrics.quads, last[1].metrics.triangles, last[2].metrics.quads,
              last[2].metrics.triangles);
  return 0;
}
