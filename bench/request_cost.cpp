// The core's CPU per conversion and per triangle, one mesh converted many times in one process: the fixed cost of a
// small request against the per-triangle rate of a large one, measured the same way (issue 12 item 4).
// Prints the process CPU (user + system, from getrusage) and wall time per conversion over CONVERSIONS conversions
// after one warm-up conversion, and the mean stage times the core reported.
// Run: build/bench/request_cost MESH [FIELD_SPEC=uniform:30] [PAIRING=repair] [THREADS=1] [CONVERSIONS=1000]
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "mesh_case.hpp"
#include "quadify/option_names.hpp"

using namespace quadify;

namespace {

double cpu_seconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  const auto seconds = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * t.tv_usec; };
  return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s MESH [FIELD_SPEC] [greedy|repair|optimal] [THREADS] [CONVERSIONS]\n", argv[0]);
    return 2;
  }
  const std::string spec_text = argc > 2 ? argv[2] : "uniform:30";
  const std::string pairing = argc > 3 ? argv[3] : "repair";
  const int threads = argc > 4 ? std::atoi(argv[4]) : 1;
  const long conversions = argc > 5 ? std::atol(argv[5]) : 1000;
  TriMesh mesh;
  ConvertOptions options;
  if (const int failed = bench::load_mesh_case(argv[1], spec_text, mesh, options.field)) return failed;
  options.threads = threads;
  const auto strategy = parse_option<PairingStrategy>(pairing);
  if (!strategy) {
    std::fprintf(stderr, "unknown pairing '%s'\n", pairing.c_str());
    return 2;
  }
  options.pairing = *strategy;
  if (const ConvertResult warm = convert(mesh, options); !warm.status.is_ok()) {
    std::fprintf(stderr, "%s\n", warm.status.message().c_str());
    return 3;
  }
  std::array<double, kStageCount> stage_ms{};
  const double cpu_start = cpu_seconds();
  const auto wall_start = std::chrono::steady_clock::now();
  for (long i = 0; i < conversions; ++i) {
    const ConvertResult r = convert(mesh, options);
    for (size_t s = 0; s < kStageCount; ++s) stage_ms[s] += r.stage_ms[s];
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  const double cpu = cpu_seconds() - cpu_start;
  const double n = static_cast<double>(conversions), triangles = static_cast<double>(mesh.triangles.size());
  std::printf(
      "%s: %zu triangles, field %s, %s, threads %d, %ld conversions: CPU %.3f ms per conversion "
      "(%.1f ns per triangle), wall %.3f ms per conversion\n",
      argv[1], mesh.triangles.size(), spec_text.c_str(), pairing.c_str(), threads, conversions, 1e3 * cpu / n,
      1e9 * cpu / (n * triangles), 1e3 * wall / n);
  std::printf("  mean stage ms:");
  for (size_t s = 0; s < kStageCount; ++s)
    if (stage_ms[s] > 0) std::printf(" %s %.4f", stage_name(static_cast<Stage>(s)).data(), stage_ms[s] / n);
  std::printf("\n");
  return 0;
}
