// Repair on a mesh as it is against repair on the same mesh after flip_toward_field (issue 13 item 2), side by side in
// one process: the figures of docs/QUALITY.md's "Flipping toward the field" before the pipeline ran the flips itself.
//
// Run: build/bench/flip_probe MESH FIELD_SPEC [WEIGHT [FLIP_WEIGHT]]  (WEIGHT: a of eq. 8 for the conversions, 0.5;
// FLIP_WEIGHT: the a the flips score quads with, WEIGHT unless given)
// Prints one JSON object: the flips made and their time, and for each of `repair` and `flip+repair` the quads,
// triangles left, mean e_g and e_d, the smallest scaled Jacobian and the conversion's time (ms, the core's own).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "mesh_case.hpp"
#include "quadify/pipeline.hpp"
#include "quadify/retriangulate.hpp"
#include "quadify/validation.hpp"

using namespace quadify;

namespace {

void print_row(const char* name, const ConvertResult& r, bool last) {
  const Metrics& m = r.metrics;
  std::printf(
      "  \"%s\": {\"quads\": %zu, \"triangles\": %zu, \"e_g\": %.4f, \"e_d\": %.4f, \"min_sj\": %.4f, "
      "\"inverted\": %zu, \"ms\": %.1f}%s\n",
      name, m.quads, m.triangles, m.mean_e_g, m.mean_e_d, m.min_scaled_jacobian, m.inverted_elements, r.total_ms,
      last ? "" : ",");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: flip_probe MESH FIELD_SPEC [WEIGHT [FLIP_WEIGHT]]\n");
    return 2;
  }
  TriMesh mesh;
  ConvertOptions options;
  if (const int failed = bench::load_mesh_case(argv[1], argv[2], mesh, options.field)) return failed;
  if (argc > 3) options.weight = std::atof(argv[3]);
  const ConvertResult before = convert(mesh, options);
  if (!before.status.is_ok()) {
    std::fprintf(stderr, "%s\n", before.status.message().c_str());
    return 3;
  }
  MeshCheck check = validate_and_orient(mesh);
  MeshField field;
  if (const Status s = build_field(mesh, check.adjacency, options.field, {}, 0, field); !s.is_ok()) {
    std::fprintf(stderr, "%s\n", s.message().c_str());
    return 3;
  }
  const FieldView view(field, mesh, 0);
  TriMesh flipped = mesh;
  RetriangulationStats stats;
  RetriangulationContext context;
  context.weight = argc > 4 ? std::atof(argv[4]) : options.weight;
  const auto start = std::chrono::steady_clock::now();
  const Status flip_status = flip_toward_field(flipped, check.adjacency, view, context, stats);
  const double flip_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  if (!flip_status.is_ok()) {
    std::fprintf(stderr, "%s\n", flip_status.message().c_str());
    return 3;
  }
  const ConvertResult after = convert(flipped, options);
  if (!after.status.is_ok()) {
    std::fprintf(stderr, "%s\n", after.status.message().c_str());
    return 3;
  }
  std::printf("{\n  \"triangles_in\": %zu, \"flips\": %zu, \"flip_ms\": %.1f,\n", mesh.triangles.size(),
              stats.edges_flipped, flip_ms);
  print_row("repair", before, false);
  print_row("flip+repair", after, true);
  std::printf("}\n");
  return 0;
}
