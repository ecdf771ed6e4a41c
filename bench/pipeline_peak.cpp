// One conversion of a generated mesh, reporting wall time per stage and the process's peak memory.
// Usage: pipeline_peak TRIANGLES [grid|boundary] [RUNS]   (reports the last of RUNS conversions, default 1)
#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fixtures.hpp"
#include "quadify/pipeline.hpp"

namespace {

long peak_rss_kib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace quadify;
  const long triangles = argc > 1 ? std::atol(argv[1]) : 1'000'000;
  const std::string field = argc > 2 ? argv[2] : "grid";
  const int runs = argc > 3 ? std::max(1, std::atoi(argv[3])) : 1;
  const int side = static_cast<int>(std::lround(std::sqrt(triangles / 2.0)));
  TriMesh mesh = testing::perturbed_grid(side, side, 0.2, 1);
  const size_t n = mesh.triangles.size();
  const long before = peak_rss_kib();

  ConvertOptions options;
  if (field == "grid") {
    options.field.source = FieldSource::kGrid;
    options.field.grid = testing::uniform_grid(30);
  }
  ConvertResult r;
  for (int run = 0; run < runs; ++run) r = convert(mesh, options);
  if (!r.status.is_ok()) {
    std::fprintf(stderr, "conversion failed: %s\n", r.status.message().c_str());
    return 1;
  }
  const long peak = peak_rss_kib();
  std::printf("triangles %zu  field %s  quads %zu  leftover %zu\n", n, field.c_str(), r.metrics.quads,
              r.metrics.triangles);
  for (size_t s = 0; s < kStageCount; ++s) {
    if (r.stage_ms[s] > 0)
      std::printf("  %-10s %8.1f ms\n", std::string(stage_name(static_cast<Stage>(s))).c_str(), r.stage_ms[s]);
  }
  std::printf("  total      %8.1f ms\n", r.total_ms);
  std::printf("peak RSS %.1f MiB (%.0f bytes/triangle); before converting %.1f MiB\n", peak / 1024.0,
              peak * 1024.0 / static_cast<double>(n), before / 1024.0);
  return 0;
}
