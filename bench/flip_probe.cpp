// Repair on a mesh as it is against the same conversion with --retriangulate flip (issue 13 item 2), side by side in
// one process: the figures of docs/QUALITY.md's "Flipping toward the field: the criterion".
//
// Run: build/bench/flip_probe MESH FIELD_SPEC [WEIGHT]  (WEIGHT: a of eq. 8, 0.5)
// Prints one JSON object: the flips made and their time (the retriangulate stage), and for each of `repair` and
// `flip+repair` the quads, triangles left, mean e_g and e_d, the smallest scaled Jacobian, the elements with one
// ≤ 0, the conversion's time (timings total, ms) and its stages' (both passes' summed for flip+repair).
#include <cstdio>
#include <cstdlib>
#include <string>

#include "mesh_case.hpp"
#include "quadify/pipeline.hpp"

using namespace quadify;

namespace {

void print_row(const char* name, const ConvertResult& r, bool last) {
  const Metrics& m = r.metrics;
  std::printf(
      "  \"%s\": {\"quads\": %zu, \"triangles\": %zu, \"e_g\": %.4f, \"e_d\": %.4f, \"min_sj\": %.4f, "
      "\"inverted\": %zu, \"ms\": %.1f, \"stage_ms\": {",
      name, m.quads, m.triangles, m.mean_e_g, m.mean_e_d, m.min_scaled_jacobian, m.inverted_elements, r.total_ms);
  for (size_t s = 0; s < kStageCount; ++s)
    std::printf("%s\"%s\": %.1f", s > 0 ? ", " : "", std::string(stage_name(static_cast<Stage>(s))).c_str(),
                r.stage_ms[s]);
  std::printf("}}%s\n", last ? "" : ",");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: flip_probe MESH FIELD_SPEC [WEIGHT]\n");
    return 2;
  }
  TriMesh mesh;
  ConvertOptions options;
  if (const int failed = bench::load_mesh_case(argv[1], argv[2], mesh, options.field)) return failed;
  if (argc > 3) options.weight = std::atof(argv[3]);
  const ConvertResult before = convert(mesh, options);
  options.retriangulate = Retriangulation::kFlip;
  const ConvertResult after = convert(mesh, options);
  for (const ConvertResult* r : {&before, &after}) {
    if (!r->status.is_ok()) {
      std::fprintf(stderr, "%s\n", r->status.message().c_str());
      return 3;
    }
  }
  std::printf("{\n  \"triangles_in\": %zu, \"flips\": %zu, \"flip_ms\": %.1f,\n", mesh.triangles.size(),
              after.retriangulation.edges_flipped, after.stage_ms[static_cast<size_t>(Stage::kRetriangulate)]);
  print_row("repair", before, false);
  print_row("flip+repair", after, true);
  std::printf("}\n");
  return 0;
}
