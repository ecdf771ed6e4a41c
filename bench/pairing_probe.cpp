// The core's conversion of one mesh file with each pairing strategy, without the server: for comparing
// strategies by hand on gmsh meshes. Prints, per strategy, triangles left, mean e_g and e_d, the minimum scaled
// Jacobian, and the pairing stage's and the whole conversion's time, then each stage's time.
// QUADIFY_THREADS sets the core's thread count (default: all cores); QUADIFY_SMOOTH=N smooths N iterations,
// QUADIFY_SMOOTHING=laplacian|guarded (default guarded) says how. QUADIFY_SERVER_MEMORY=1 runs with the memory settings
// of quadify-server (process_memory.hpp: freed memory kept for reuse, huge pages), so that the conversions after the
// first are timed as a warm server runs them; without it, each conversion pays for fresh pages again.
// Run: build/bench/pairing_probe MESH [FIELD_SPEC] [WEIGHT] [STRATEGIES, e.g. greedy,repair,optimal]
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>

#include "mesh_case.hpp"
#include "quadify/process_memory.hpp"

using namespace quadify;

int main(int argc, char** argv) {
  if (const char* server = std::getenv("QUADIFY_SERVER_MEMORY"); server && std::string(server) == "1")
    quadify::proto::tune_process_memory(argv);
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s MESH [FIELD_SPEC] [WEIGHT] [greedy,repair,optimal]\n", argv[0]);
    return 2;
  }
  const std::string spec_text = argc > 2 ? argv[2] : "boundary";
  const double weight = argc > 3 ? std::stod(argv[3]) : 0.5;
  const std::string strategies = argc > 4 ? argv[4] : "greedy,repair";
  TriMesh mesh;
  ConvertOptions options;
  if (const int failed = bench::load_mesh_case(argv[1], spec_text, mesh, options.field)) return failed;
  options.weight = weight;
  if (const char* threads = std::getenv("QUADIFY_THREADS")) options.threads = std::atoi(threads);
  if (const char* smooth = std::getenv("QUADIFY_SMOOTH")) options.smoothing_iterations = std::atoi(smooth);
  if (const char* method = std::getenv("QUADIFY_SMOOTHING"))
    options.smoothing = std::string(method) == "laplacian" ? SmoothingMethod::kLaplacian : SmoothingMethod::kGuarded;
  std::printf("%s: %zu triangles, field %s, a = %g\n", argv[1], mesh.triangles.size(), spec_text.c_str(), weight);
  std::printf("%-8s %8s %8s %8s %8s %8s %10s %10s\n", "pairing", "left", "left%", "e_g", "e_d", "min_sj", "pair_ms",
              "total_ms");
  std::stringstream list(strategies);
  for (std::string name; std::getline(list, name, ',');) {
    options.pairing = name == "optimal"  ? PairingStrategy::kOptimal
                      : name == "repair" ? PairingStrategy::kRepair
                                         : PairingStrategy::kGreedy;
    const ConvertResult r = convert(mesh, options);
    if (!r.status.is_ok()) {
      std::fprintf(stderr, "%s: %s\n", name.c_str(), r.status.message().c_str());
      continue;
    }
    for (const auto& w : r.warnings) std::printf("  warning: %s\n", w.c_str());
    const double left = static_cast<double>(r.metrics.triangles);
    std::printf("%-8s %8zu %8.3f %8.4f %8.4f %8.4f %10.1f %10.1f\n", name.c_str(), r.metrics.triangles,
                100.0 * left / static_cast<double>(mesh.triangles.size()), r.metrics.mean_e_g, r.metrics.mean_e_d,
                r.metrics.min_scaled_jacobian, r.stage_ms[static_cast<size_t>(Stage::kPairing)], r.total_ms);
    std::printf("        ");
    for (size_t s = 0; s < kStageCount; ++s)
      if (r.stage_ms[s] > 0) std::printf(" %s %.1f", stage_name(static_cast<Stage>(s)).data(), r.stage_ms[s]);
    std::printf("\n");
  }
  return 0;
}
