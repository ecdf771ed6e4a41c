// Bad input never crashes, hangs or yields a wrong mesh: random meshes with every kind of fault, seeded.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "fixtures.hpp"
#include "quadify/pipeline.hpp"
#include "quadify/quality.hpp"

namespace quadify {
namespace {

// A small valid grid, then damaged at random: indices out of range, repeated vertices, NaN and infinite
// coordinates, collinear points, duplicated and flipped triangles, extra triangles glued to random edges.
TriMesh damaged_mesh(std::mt19937& rng) {
  TriMesh mesh = testing::perturbed_grid(1 + rng() % 6, 1 + rng() % 6, 0.2, rng());
  const auto nv = static_cast<uint32_t>(mesh.vertices.size());
  const int damage = static_cast<int>(rng() % 4);
  for (int d = 0; d < damage; ++d) {
    auto& t = mesh.triangles[rng() % mesh.triangles.size()];
    switch (rng() % 8) {
      case 0:
        t[rng() % 3] = nv + rng() % 5;
        break;
      case 1:
        t[1] = t[0];
        break;
      case 2:
        mesh.vertices[rng() % nv].x() = NAN;
        break;
      case 3:
        mesh.vertices[rng() % nv].y() = INFINITY;
        break;
      case 4:  // collinear corners (if an earlier damage left the indices in range)
        if (t[0] < nv && t[1] < nv && t[2] < nv) mesh.vertices[t[2]] = (mesh.vertices[t[0]] + mesh.vertices[t[1]]) / 2;
        break;
      case 5: {
        const auto copy = mesh.triangles[rng() % mesh.triangles.size()];  // push_back may reallocate
        mesh.triangles.push_back(copy);
        break;
      }
      case 6:
        std::swap(t[0], t[1]);
        break;
      case 7:
        mesh.triangles.push_back({t[0], t[1], static_cast<Index>(rng() % nv)});
        break;
    }
  }
  if (rng() % 5 == 0) mesh.regions.assign(mesh.triangles.size() + rng() % 2, static_cast<int32_t>(rng() % 3));
  return mesh;
}

TEST(Robustness, RandomlyDamagedMeshesGetAStatusAndValidOutput) {
  std::mt19937 rng(2026);
  size_t rejected = 0, converted = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const TriMesh mesh = damaged_mesh(rng);
    ConvertOptions options;
    options.pairing = static_cast<PairingStrategy>(trial % 3);
    options.all_quad = trial % 2 == 0;
    options.smoothing_iterations = trial % 4;
    options.field.source = static_cast<FieldSource>(trial % 3 == 0 ? 0 : 1);
    options.field.samples.points = {Point2(0.5, 0.5)};
    options.field.samples.directions = {trial % 7 == 0 ? Point2(0, 0) : Point2(1, 2)};
    const ConvertResult r = convert(mesh, options);
    if (!r.status.is_ok()) {
      ASSERT_EQ(r.status.code(), StatusCode::kInvalidArgument) << trial << ": " << r.status.message();
      ASSERT_FALSE(r.status.faults().empty()) << trial;
      ASSERT_TRUE(r.mesh.quads.empty() && r.mesh.triangles.empty()) << trial;
      ++rejected;
      continue;
    }
    ++converted;
    // Accepted: the output covers the input exactly (clockwise triangles count once reoriented) and every
    // element is valid.
    double area = 0;
    for (const auto& t : mesh.triangles)
      area += std::abs(triangle_signed_area(xy(mesh.vertices[t[0]]), xy(mesh.vertices[t[1]]), xy(mesh.vertices[t[2]])));
    ASSERT_NEAR(testing::area(r.mesh), area, 1e-9 * std::abs(area)) << trial;
    ASSERT_EQ(r.metrics.inverted_elements, 0u) << trial;
  }
  EXPECT_GT(rejected, 50u);   // the damage really produced faults …
  EXPECT_GT(converted, 50u);  // … and undamaged or repaired (reoriented) meshes still converted
}

}  // namespace
}  // namespace quadify
