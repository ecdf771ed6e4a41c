// Issue 9's speed figure: one mesh's connectivity and numbering converted flat and bent (a cylinder, a saddle), runs
// interleaved (flat, cylinder, saddle, flat, …) so that the machine's noise falls on all three alike; the median of
// each core stage and of the whole conversion, and each shape's total over the flat one's.
// Usage: curved_speed [TRIANGLES] [RUNS] [greedy|repair|optimal] [direction|boundary] [reuse|fresh] [THREADS]
//   (defaults 1000000, 5, repair, direction: one constant direction (cos 30°, sin 30°, 0), projected on a surface;
//   reuse: the memory settings quadify-server and quadify run with (process_memory.hpp: freed memory is kept and
//   reused, huge pages), so that the runs after the first page-fault nothing in; fresh: glibc's defaults, every
//   large array mapped afresh and page-faulted in by each conversion; THREADS 0: all cores)
// The last row is a digest of each shape's whole result (the output mesh's bits and every metric): two binaries
// that print the same digests computed the same pairs, leftovers and figures.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "curved_shapes.hpp"
#include "fixtures.hpp"
#include "quadify/option_names.hpp"
#include "quadify/pipeline.hpp"
#include "quadify/process_memory.hpp"

namespace {

using namespace quadify;

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

// FNV-1a over the bytes of the output mesh and of every metric.
struct Digest {
  uint64_t h = 14695981039346656037ull;
  void bytes(const void* data, size_t size) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < size; ++i) h = (h ^ p[i]) * 1099511628211ull;
  }
  template <typename T>
  void values(const std::vector<T>& v) {
    const size_t n = v.size();
    bytes(&n, sizeof n);
    if (n > 0) bytes(v.data(), n * sizeof(T));
  }
};

uint64_t result_digest(const ConvertResult& r) {
  Digest d;
  d.values(r.mesh.vertices);
  d.values(r.mesh.quads);
  d.values(r.mesh.triangles);
  d.values(r.mesh.quad_sources);
  d.values(r.mesh.triangle_sources);
  d.values(r.mesh.quad_regions);
  d.values(r.mesh.triangle_regions);
  for (const TaggedEdge& e : r.mesh.tagged_edges) d.bytes(&e, sizeof e);
  const Metrics& m = r.metrics;
  for (size_t count : {m.quads, m.triangles, m.vertices, m.inverted_elements, m.unmeasured_elements})
    d.bytes(&count, sizeof count);
  for (double x : {m.mean_e_g, m.mean_e_d, m.e_t, m.e_t_interior, m.max_e_g, m.min_scaled_jacobian, m.max_warp_deg,
                   m.max_aspect_ratio})
    d.bytes(&x, sizeof x);
  return d.h;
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
  options.threads = argc > 6 ? std::atoi(argv[6]) : 0;
  const int side = static_cast<int>(std::lround(std::sqrt(triangles / 2.0)));
  const TriMesh flat = testing::perturbed_grid(side, side, 0.2, 1);
  const double width = side;  // perturbed_grid: unit cells
  const std::array<TriMesh, 3> meshes{flat, bench::cylinder(flat, width), bench::saddle(flat, width)};
  const std::array<const char*, 3> names{"flat", "cylinder", "saddle"};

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
  std::printf("%zu triangles, pairing %s, field %s, memory %s, threads %d, %d interleaved runs each, medians in ms\n\n",
              flat.triangles.size(), std::string(option_name(options.pairing)).c_str(), field.c_str(), memory.c_str(),
              options.threads, runs);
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
  std::printf("| digest | %016llx | %016llx | %016llx |\n", static_cast<unsigned long long>(result_digest(last[0])),
              static_cast<unsigned long long>(result_digest(last[1])),
              static_cast<unsigned long long>(result_digest(last[2])));
  return 0;
}
