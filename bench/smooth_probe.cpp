// Where the all-quad + smoothing meshes keep their parents' e_g (issue 13, the mesh 1B recipe): the quad-dominant mesh
// of `--pairing repair --retriangulate remesh`, its all-quad split unsmoothed, and the split smoothed 5 times by each
// smoothing method, side by side in one process; the split's quads grouped by what their parent was.
//
// Run: build/bench/smooth_probe MESH FIELD_SPEC [--no-remesh] [--iterations N]
// Prints one JSON object: per conversion the mean e_g and e_d, the smallest scaled Jacobian, the elements with one
// ≤ 0 and the smoothing stage's time; and for the split meshes the mean e_g of the children of the dominant mesh's
// quads by the parent's e_g (below 0.05, 0.05–0.1, 0.1–0.2, above 0.2), of its leftover triangles, and of the
// children with a corner on the boundary (which never moves) against those without, each with its share of the sum.
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "mesh_case.hpp"
#include "quadify/option_names.hpp"
#include "quadify/pipeline.hpp"
#include "quadify/quality.hpp"

using namespace quadify;

namespace {

std::vector<double> quad_e_g(const QuadMesh& mesh) {
  std::vector<double> e(mesh.quads.size());
  for (size_t f = 0; f < mesh.quads.size(); ++f) e[f] = geometric_irregularity(corners(mesh.vertices, mesh.quads[f]));
  return e;
}

struct Group {
  const char* name;
  double sum = 0;
  size_t count = 0;
};

// The split's quads grouped: by the parent's e_g (quads of the dominant mesh come first, four each), the children of
// leftover triangles, and (a second grouping) whether a corner lies on the boundary.
void print_groups(const QuadMesh& dominant, const QuadMesh& split, bool last) {
  const std::vector<double> parent = quad_e_g(dominant), child = quad_e_g(split);
  Group by_parent[5] = {{"parent<0.05"}, {"parent0.05-0.1"}, {"parent0.1-0.2"}, {"parent>0.2"}, {"of_triangles"}};
  Group by_place[2] = {{"boundary"}, {"interior"}};
  const EdgeTopology topo = build_edge_topology(split.vertices.size(), split.quads, split.triangles);
  const std::vector<uint8_t> on_boundary = boundary_vertices(split.vertices.size(), topo);
  double total = 0;
  for (size_t f = 0; f < split.quads.size(); ++f) {
    total += child[f];
    const size_t p = f / 4;
    const int g = p >= parent.size() ? 4 : parent[p] < 0.05 ? 0 : parent[p] < 0.1 ? 1 : parent[p] < 0.2 ? 2 : 3;
    by_parent[g].sum += child[f];
    ++by_parent[g].count;
    bool boundary = false;
    for (Index v : split.quads[f]) boundary = boundary || on_boundary[v];
    by_place[boundary ? 0 : 1].sum += child[f];
    ++by_place[boundary ? 0 : 1].count;
  }
  std::printf("    \"groups\": {");
  bool first = true;
  for (const Group* groups : {static_cast<const Group*>(by_parent), static_cast<const Group*>(by_place)}) {
    const int n = groups == by_parent ? 5 : 2;
    for (int g = 0; g < n; ++g) {
      const Group& x = groups[g];
      std::printf("%s\"%s\": {\"quads\": %zu, \"mean_e_g\": %.4f, \"share\": %.3f}", first ? "" : ", ", x.name, x.count,
                  x.count ? x.sum / x.count : 0.0, total > 0 ? x.sum / total : 0.0);
      first = false;
    }
  }
  std::printf("}}%s\n", last ? "" : ",");
}

void print_row(const char* name, const ConvertResult& r) {
  const Metrics& m = r.metrics;
  std::printf(
      "  \"%s\": {\"quads\": %zu, \"triangles\": %zu, \"e_g\": %.4f, \"e_d\": %.4f, \"min_sj\": %.4f, "
      "\"inverted\": %zu, \"smoothing_ms\": %.1f",
      name, m.quads, m.triangles, m.mean_e_g, m.mean_e_d, m.min_scaled_jacobian, m.inverted_elements,
      r.stage_ms[static_cast<size_t>(Stage::kSmoothing)]);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: smooth_probe MESH FIELD_SPEC [--no-remesh] [--iterations N]\n");
    return 2;
  }
  TriMesh mesh;
  ConvertOptions options;
  if (const int failed = bench::load_mesh_case(argv[1], argv[2], mesh, options.field)) return failed;
  options.retriangulate = Retriangulation::kRemesh;
  int iterations = 5;
  for (int i = 3; i < argc; ++i) {
    if (std::strcmp(argv[i], "--no-remesh") == 0) options.retriangulate = Retriangulation::kNone;
    if (std::strcmp(argv[i], "--iterations") == 0 && i + 1 < argc) iterations = std::atoi(argv[++i]);
  }
  const ConvertResult dominant = convert(mesh, options);
  options.all_quad = true;
  const ConvertResult split = convert(mesh, options);
  options.smoothing_iterations = iterations;
  std::vector<std::pair<const char*, ConvertResult>> smoothed;
  for (const auto& [name, method] : option_names<SmoothingMethod>()) {
    options.smoothing = method;
    smoothed.emplace_back(name.data(), convert(mesh, options));
  }
  for (const ConvertResult* r : {&dominant, &split}) {
    if (!r->status.is_ok()) {
      std::fprintf(stderr, "%s\n", r->status.message().c_str());
      return 3;
    }
  }
  std::printf("{\n  \"triangles_in\": %zu, \"iterations\": %d,\n", mesh.triangles.size(), iterations);
  print_row("dominant", dominant);
  std::printf("},\n");
  print_row("split", split);
  std::printf(",\n");
  print_groups(dominant.mesh, split.mesh, smoothed.empty());
  for (size_t i = 0; i < smoothed.size(); ++i) {
    print_row(smoothed[i].first, smoothed[i].second);
    std::printf(",\n");
    print_groups(dominant.mesh, smoothed[i].second.mesh, i + 1 == smoothed.size());
  }
  std::printf("}\n");
  return 0;
}
