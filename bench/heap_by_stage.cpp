// Where a conversion's memory goes: the live heap (bytes allocated with new and not yet deleted) at its peak in
// each stage of the core, for one mesh file. Global operator new/delete are replaced to count live bytes; the
// stage is the last one the core reported through RunControl::progress (a stage that allocates before its first
// report is counted in the stage before it, so read the table as "by the time this stage reported"). Aligned new
// (over-aligned types) is not counted; the core has none of its large arrays so.
// Run: build/bench/heap_by_stage MESH [FIELD_SPEC] [greedy|repair|optimal]   (QUADIFY_THREADS as pairing_probe)
#include <malloc.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <string>
#include <utility>

#include "mesh_case.hpp"
#include "quadify/option_names.hpp"

namespace {

std::atomic<long long> live{0};
std::atomic<long long> peak{0};

void* counted(size_t size) {
  void* p = std::malloc(size == 0 ? 1 : size);
  if (p == nullptr) throw std::bad_alloc();
  const long long now =
      live.fetch_add(static_cast<long long>(malloc_usable_size(p))) + static_cast<long long>(malloc_usable_size(p));
  for (long long seen = peak.load(); now > seen && !peak.compare_exchange_weak(seen, now);) {
  }
  return p;
}

void uncounted(void* p) {
  if (p == nullptr) return;
  live.fetch_sub(static_cast<long long>(malloc_usable_size(p)));
  std::free(p);
}

}  // namespace

void* operator new(size_t size) { return counted(size); }
void* operator new[](size_t size) { return counted(size); }
void operator delete(void* p) noexcept { uncounted(p); }
void operator delete[](void* p) noexcept { uncounted(p); }
void operator delete(void* p, size_t) noexcept { uncounted(p); }
void operator delete[](void* p, size_t) noexcept { uncounted(p); }

using namespace quadify;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s MESH [FIELD_SPEC] [greedy|repair|optimal]\n", argv[0]);
    return 2;
  }
  const std::string spec_text = argc > 2 ? argv[2] : "boundary";
  const std::string pairing = argc > 3 ? argv[3] : "repair";
  TriMesh mesh;
  ConvertOptions options;
  if (const int failed = bench::load_mesh_case(argv[1], spec_text, mesh, options.field)) return failed;
  if (const char* threads = std::getenv("QUADIFY_THREADS")) options.threads = std::atoi(threads);
  const auto strategy = parse_option<PairingStrategy>(pairing);
  if (!strategy) {
    std::fprintf(stderr, "unknown pairing '%s'\n", pairing.c_str());
    return 2;
  }
  options.pairing = *strategy;
  const double n = static_cast<double>(mesh.triangles.size());
  const long long before = live.load();

  long long stage_peak[kStageCount] = {};
  RunControl control;
  // The peak between two reports belongs to the stage reported last: reset the running peak at each report.
  control.progress = [&, last = -1](Stage s, double) mutable {
    const long long seen = peak.exchange(live.load());
    if (last >= 0) stage_peak[last] = std::max(stage_peak[last], seen);
    last = static_cast<int>(s);
    stage_peak[last] = std::max(stage_peak[last], live.load());
  };
  peak.store(live.load());
  ConvertResult result = convert(std::move(mesh), options, control);  // as the server does: no copy
  const long long end_peak = peak.load();
  if (!result.status.is_ok()) {
    std::fprintf(stderr, "conversion failed: %s\n", result.status.message().c_str());
    return 1;
  }
  std::printf("%s: %.0f triangles, field %s, pairing %s; the input mesh alone: %.0f B/triangle\n", argv[1], n,
              spec_text.c_str(), pairing.c_str(), static_cast<double>(before) / n);
  std::printf("%-10s %14s %10s\n", "stage", "peak live MiB", "B/triangle");
  long long overall = end_peak;
  for (size_t s = 0; s < kStageCount; ++s) {
    if (stage_peak[s] == 0) continue;
    overall = std::max(overall, stage_peak[s]);
    std::printf("%-10s %14.1f %10.0f\n", std::string(stage_name(static_cast<Stage>(s))).c_str(),
                static_cast<double>(stage_peak[s]) / (1 << 20), static_cast<double>(stage_peak[s]) / n);
  }
  std::printf("%-10s %14.1f %10.0f   (after the last report, with the result)\n", "end",
              static_cast<double>(end_peak) / (1 << 20), static_cast<double>(end_peak) / n);
  std::printf("%-10s %14.1f %10.0f   (input mesh included)\n", "overall", static_cast<double>(overall) / (1 << 20),
              static_cast<double>(overall) / n);
  return 0;
}
