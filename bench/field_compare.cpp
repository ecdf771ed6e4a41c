// The two boundary fields side by side: quality of the conversion of every triangle mesh in tests/data with
// the §4.4 inverse-square field and with the harmonic one; and, with --time, the cost of each on a generated mesh.
// Usage: field_compare                  (the table)
//        field_compare --time TRIANGLES (solve times: Cholesky; CG and multigrid CG, from zero and from IDW)
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>

#include "fixtures.hpp"
#include "quadify/field/harmonic.hpp"
#include "quadify/pipeline.hpp"
#include "quadify/validation.hpp"

namespace {

using namespace quadify;
using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// CPU time of this process, so that figures on a busy machine mean something.
double cpu_ms() { return 1e3 * static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

int table() {
  std::printf("%-26s %-8s %9s %9s %9s %8s %7s %9s %9s\n", "mesh", "field", "mean e_d", "mean e_g", "e_t", "leftover",
              "quads", "field ms", "e_d(L)");
  for (const auto& [name, mesh] : testing::irregular_meshes()) {
    if (!name.ends_with(".msh")) continue;
    ConvertResult results[2];
    const FieldSource sources[2] = {FieldSource::kBoundaryIdw, FieldSource::kBoundaryLaplace};
    for (int k = 0; k < 2; ++k) {
      ConvertOptions options;
      options.weight = 0.5;
      options.field.source = sources[k];
      results[k] = convert(mesh, options);
      if (!results[k].status.is_ok()) {
        std::fprintf(stderr, "%s: %s\n", name.c_str(), results[k].status.message().c_str());
        return 1;
      }
    }
    // e_d(L): each output measured against the harmonic field, so both columns use one reference.
    TriMesh oriented = mesh;
    const MeshCheck check = validate_and_orient(oriented);
    DirectionField laplace;
    if (!boundary_harmonic_field(oriented, check.adjacency, {}, {}, {}, laplace).is_ok()) return 1;
    for (int k = 0; k < 2; ++k) {
      const ConvertResult& r = results[k];
      const Metrics against_laplace = compute_metrics(r.mesh, laplace);
      std::printf("%-26s %-8s %9.4f %9.4f %9.4f %8zu %7zu %9.2f %9.4f\n", name.c_str(), k == 0 ? "idw" : "laplace",
                  r.metrics.mean_e_d, r.metrics.mean_e_g, r.metrics.e_t, r.metrics.triangles, r.metrics.quads,
                  r.stage_ms[static_cast<size_t>(Stage::kField)], against_laplace.mean_e_d);
    }
  }
  return 0;
}

int timing(long triangles) {
  const int side = static_cast<int>(std::lround(std::sqrt(triangles / 2.0)));
  // A perturbed grid bent onto a sector of the annulus 1 ≤ r ≤ 2, 0 ≤ φ ≤ 0.6 (no seam): a field that is
  // not constant, tangent to the circles.
  TriMesh mesh = testing::perturbed_grid(side, side, 0.2, 1);
  for (Point3& p : mesh.vertices) {
    const double r = 1 + p.x() / side, phi = 0.6 * p.y() / side;
    p = Point3(r * std::cos(phi), r * std::sin(phi), 0);
  }
  MeshCheck check = validate_and_orient(mesh);
  if (!check.status.is_ok()) return 1;
  const TriAdjacency& adjacency = check.adjacency;
  std::printf("triangles %zu  vertices %zu\n", mesh.triangles.size(), mesh.vertices.size());

  auto start = Clock::now();
  double cpu = cpu_ms();
  const DirectionField idw =
      DirectionField::from_samples(boundary_samples(mesh, adjacency), choose_grid(mesh), Averaging::kCross);
  std::printf("  idw field (eq. 9 on the grid)             %9.1f ms wall %9.1f ms cpu\n", ms_since(start),
              cpu_ms() - cpu);

  start = Clock::now();
  cpu = cpu_ms();
  DirectionField laplace;
  if (!boundary_harmonic_field(mesh, adjacency, {}, {}, {}, laplace).is_ok()) return 1;
  std::printf("  laplace field, default solver (all steps) %9.1f ms wall %9.1f ms cpu\n", ms_since(start),
              cpu_ms() - cpu);

  // The solve alone, with held values as boundary_harmonic_field sets them (the interior unknown).
  const std::vector<uint8_t> fixed = boundary_vertices(mesh.vertices.size(), adjacency.topology);
  std::vector<Point2> held(mesh.vertices.size(), Point2::Zero());
  for (size_t v = 0; v < held.size(); ++v)
    if (fixed[v]) held[v] = laplace.encoded_values()[v];
  // FIELD_COMPARE_SOLVERS, e.g. "056": which of the variants below to run (default: all).
  const char* chosen = std::getenv("FIELD_COMPARE_SOLVERS");
  for (int variant = 0; variant < 7; ++variant) {
    if (chosen && !std::strchr(chosen, '0' + variant)) continue;
    std::vector<Point2> values = held;
    HarmonicOptions options;
    options.solver = variant == 0   ? HarmonicSolver::kCholesky
                     : variant <= 2 ? HarmonicSolver::kConjugateGradient
                     : variant <= 4 ? HarmonicSolver::kConjugateGradientDiagonal
                                    : HarmonicSolver::kMultigrid;
    if (variant == 2 || variant == 4 || variant == 6) {
      for (size_t v = 0; v < values.size(); ++v)
        if (!fixed[v]) values[v] = encode_direction(idw.direction_at(xy(mesh.vertices[v])), Averaging::kCross);
    }
    HarmonicStats stats;
    start = Clock::now();
    cpu = cpu_ms();
    const Status status = solve_harmonic(mesh, adjacency.topology, fixed, values, {}, options, {}, &stats);
    const double ms = ms_since(start), ms_cpu = cpu_ms() - cpu;
    double worst = 0;
    for (size_t v = 0; v < values.size(); ++v)
      worst = std::max(worst, (values[v] - laplace.encoded_values()[v]).norm());
    const char* what[] = {"Cholesky",
                          "CG (IC), zero start",
                          "CG (IC), IDW start",
                          "CG (diag), zero start",
                          "CG (diag), IDW start",
                          "AMG-CG, zero start",
                          "AMG-CG, IDW start"};
    std::printf(
        "  solve_harmonic %-22s %9.1f ms wall %9.1f ms cpu  %s  unknowns %zu  nonzeros %zu  iterations %d  levels %zu  "
        "max |z − z_field| "
        "%.2e\n",
        what[variant], ms, ms_cpu, status.is_ok() ? "ok" : status.message().c_str(), stats.unknowns, stats.nonzeros,
        stats.iterations, stats.levels, worst);
  }

  std::vector<Point2> centroids;
  centroids.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles)
    centroids.push_back((xy(mesh.vertices[t[0]]) + xy(mesh.vertices[t[1]]) + xy(mesh.vertices[t[2]])) / 3);
  for (const DirectionField* field : {&idw, static_cast<const DirectionField*>(&laplace)}) {
    start = Clock::now();
    Point2 sum = Point2::Zero();
    for (const Point2& p : centroids) sum += field->direction_at(p);
    const double ms = ms_since(start);
    std::printf("  direction_at %-8s %zu queries %8.1f ms (%.0f ns each; checksum %.3f)\n",
                field == &idw ? "idw" : "laplace", centroids.size(), ms, 1e6 * ms / centroids.size(), sum.norm());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 2 && std::strcmp(argv[1], "--time") == 0) return timing(std::atol(argv[2]));
  return table();
}
