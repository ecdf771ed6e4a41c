// Requests as a client other than ours may send them: fields unset, lengths wrong, values unknown.
#include <gtest/gtest.h>

#include <limits>

#include "fixtures.hpp"
#include "quadify/wire/convert.hpp"
#include "quadify/wire/faults.hpp"
#include "requests.hpp"

namespace quadify::wire {
namespace {

using server::request_for;  // coordinates and triangles flattened by hand, not by the library under test

TEST(WireRequest, ReadsMeshAndDefaults) {
  const TriMesh mesh = testing::structured_grid(3, 2);
  CoreRequest out;
  v1::FaultReport faults;
  from_proto(request_for(mesh), out, faults);
  EXPECT_EQ(faults.total(), 0u);
  ASSERT_EQ(out.mesh.vertices.size(), mesh.vertices.size());
  ASSERT_EQ(out.mesh.triangles.size(), mesh.triangles.size());
  for (size_t v = 0; v < mesh.vertices.size(); ++v) EXPECT_EQ(out.mesh.vertices[v], mesh.vertices[v]);
  for (size_t t = 0; t < mesh.triangles.size(); ++t) EXPECT_EQ(out.mesh.triangles[t], mesh.triangles[t]);
  EXPECT_EQ(out.options.weight, 0.5);  // unset weight
  EXPECT_EQ(out.options.field.source, FieldSource::kBoundary);
  EXPECT_EQ(out.options.field.averaging, Averaging::kCross);
  EXPECT_EQ(out.options.pairing, PairingStrategy::kRepair);  // unset pairing: repair, the default (issue 13)
}

TEST(WireRequest, UniformFieldAndMaxDihedralReachTheCore) {
  v1::ConvertRequest request = request_for(testing::structured_grid(1, 1));
  CoreRequest unset;
  v1::FaultReport faults;
  from_proto(request, unset, faults);
  EXPECT_EQ(unset.options.max_dihedral_deg, 30.0);  // unset: the core's default
  v1::UniformField& uniform = *request.mutable_field()->mutable_uniform();
  uniform.set_x(0.5);
  uniform.set_y(-1);
  uniform.set_z(2);
  request.mutable_options()->set_max_dihedral_deg(75);
  CoreRequest out;
  from_proto(request, out, faults);
  EXPECT_EQ(faults.total(), 0u);
  EXPECT_EQ(out.options.field.source, FieldSource::kDirection);
  EXPECT_EQ(out.options.field.direction, Point3(0.5, -1, 2));
  EXPECT_EQ(out.options.max_dihedral_deg, 75.0);
}

TEST(WireRequest, RepairMaxPathCostUnsetIsTheDefaultAndInfinityPassesThrough) {
  v1::ConvertRequest request = request_for(testing::structured_grid(1, 1));
  CoreRequest out;
  v1::FaultReport faults;
  from_proto(request, out, faults);
  EXPECT_EQ(out.options.repair_max_path_cost, RepairLimits{}.max_path_cost);
  request.mutable_options()->set_repair_max_path_cost(std::numeric_limits<double>::infinity());
  from_proto(request, out, faults);
  EXPECT_EQ(out.options.repair_max_path_cost, std::numeric_limits<double>::infinity());
  // A negative bound reaches the core, whose option check names it (pipeline_test).
  request.mutable_options()->set_repair_max_path_cost(-1);
  from_proto(request, out, faults);
  EXPECT_EQ(out.options.repair_max_path_cost, -1);
}

TEST(WireRequest, ZeroWeightIsKept) {
  v1::ConvertRequest request = request_for(testing::structured_grid(1, 1));
  request.mutable_field()->set_weight(0.0);
  CoreRequest out;
  v1::FaultReport faults;
  from_proto(request, out, faults);
  EXPECT_EQ(out.options.weight, 0.0);
}

TEST(WireRequest, ShapeFaultsAreNamed) {
  struct Case {
    const char* name;
    void (*mutate)(v1::ConvertRequest&);
    v1::FaultKind kind;
    int64_t index;
  };
  const Case cases[] = {
      {"dimension", [](v1::ConvertRequest& r) { r.mutable_mesh()->set_dimension(4); }, v1::FAULT_MALFORMED_REQUEST, -1},
      {"odd coordinates", [](v1::ConvertRequest& r) { r.mutable_mesh()->add_coordinates(1.0); },
       v1::FAULT_MALFORMED_REQUEST, -1},
      {"partial triangle", [](v1::ConvertRequest& r) { r.mutable_mesh()->add_triangles(0); },
       v1::FAULT_MALFORMED_REQUEST, -1},
      {"grid length",
       [](v1::ConvertRequest& r) {
         v1::FieldGrid& g = *r.mutable_field()->mutable_grid();
         g.set_nx(2);
         g.set_ny(2);
         g.add_directions(1.0);
       },
       v1::FAULT_MALFORMED_REQUEST, -1},
      {"samples dimension", [](v1::ConvertRequest& r) { r.mutable_field()->mutable_samples()->set_dimension(4); },
       v1::FAULT_MALFORMED_REQUEST, -1},
      {"samples of 3 components",
       [](v1::ConvertRequest& r) {
         v1::FieldSamples& s = *r.mutable_field()->mutable_samples();
         s.set_dimension(3);
         for (int k = 0; k < 4; ++k) s.add_points(1.0), s.add_directions(1.0);
       },
       v1::FAULT_MALFORMED_REQUEST, -1},
      {"samples length",
       [](v1::ConvertRequest& r) {
         r.mutable_field()->mutable_samples()->add_points(1.0);
         r.mutable_field()->mutable_samples()->add_points(1.0);
       },
       v1::FAULT_MALFORMED_REQUEST, -1},
      {"pairing value",
       [](v1::ConvertRequest& r) { r.mutable_options()->set_pairing(static_cast<v1::PairingStrategy>(77)); },
       v1::FAULT_BAD_OPTION, -1},
      {"averaging value",
       [](v1::ConvertRequest& r) { r.mutable_field()->set_averaging(static_cast<v1::Averaging>(9)); },
       v1::FAULT_BAD_OPTION, -1},
  };
  for (const Case& c : cases) {
    v1::ConvertRequest request = request_for(testing::structured_grid(2, 2));
    c.mutate(request);
    CoreRequest out;
    v1::FaultReport faults;
    from_proto(request, out, faults);
    ASSERT_EQ(faults.total(), 1u) << c.name;
    EXPECT_EQ(faults.faults(0).kind(), c.kind) << c.name;
    EXPECT_EQ(faults.faults(0).index(), c.index) << c.name;
    EXPECT_FALSE(faults.faults(0).message().empty()) << c.name;
  }
}

TEST(WireRequest, ThreeDimensionalMeshKeepsItsZAndSaysWhetherItIsPlanar) {
  v1::ConvertRequest request;
  v1::Mesh& m = *request.mutable_mesh();
  m.set_dimension(3);
  for (const double c : {0.0, 0.0, 5.0, 1.0, 0.0, 5.0, 0.0, 1.0, 5.0, 1.0, 1.0, 5.5}) m.add_coordinates(c);
  for (const uint32_t v : {0u, 1u, 2u, 1u, 3u, 2u}) m.add_triangles(v);
  CoreRequest surface;
  v1::FaultReport faults;
  from_proto(request, surface, faults);
  EXPECT_EQ(faults.total(), 0u);  // a surface: accepted
  EXPECT_FALSE(surface.planar);
  EXPECT_EQ(surface.mesh.vertices[3], Point3(1, 1, 5.5));

  m.set_coordinates(11, 5.0);
  CoreRequest planar;
  v1::FaultReport none;
  from_proto(request, planar, none);
  EXPECT_EQ(none.total(), 0u);
  EXPECT_EQ(planar.dimension, 3);
  EXPECT_TRUE(planar.planar);
  EXPECT_EQ(planar.plane_z, 5.0);
  EXPECT_EQ(planar.mesh.vertices[3], Point3(1, 1, 5));
}

TEST(WireRequest, ResponseCarriesMeshMetricsAndTimings) {
  ConvertResult result;
  result.mesh.vertices = {Point3(0, 0, 0), Point3(1, 0, 0), Point3(1, 1, 0), Point3(0, 1, 0), Point3(2, 0, 0)};
  result.mesh.quads = {{0, 1, 2, 3}};
  result.mesh.quad_sources = {{0, 1}};
  result.mesh.triangles = {{1, 4, 2}};
  result.mesh.triangle_sources = {2};
  result.metrics.quads = 1;
  result.metrics.triangles = 1;
  result.metrics.max_e_g = 0.25;
  result.metrics.unmeasured_elements = 3;
  result.stage_ms[static_cast<size_t>(Stage::kPairing)] = 3.5;
  result.total_ms = 7;
  result.warnings = {"2 clockwise triangles were reoriented"};
  CoreRequest request;
  request.dimension = 3;
  request.plane_z = -2;

  v1::ConvertResponse response;
  to_proto(result, request, response);
  EXPECT_EQ(response.dimension(), 3u);
  ASSERT_EQ(response.coordinates_size(), 15);
  EXPECT_EQ(response.coordinates(3), 1.0);
  EXPECT_EQ(response.coordinates(5), -2.0);
  ASSERT_EQ(response.quads_size(), 4);
  EXPECT_EQ(response.quads(2), 2u);
  ASSERT_EQ(response.quad_sources_size(), 2);
  EXPECT_EQ(response.quad_sources(1), 1);
  ASSERT_EQ(response.triangles_size(), 3);
  EXPECT_EQ(response.triangles(1), 4u);
  EXPECT_EQ(response.triangle_sources(0), 2);
  EXPECT_EQ(response.metrics().max_e_g(), 0.25);
  EXPECT_EQ(response.metrics().unmeasured_elements(), 3u);
  ASSERT_EQ(response.stage_timings_size(), static_cast<int>(kStageCount));
  EXPECT_EQ(response.stage_timings(static_cast<int>(Stage::kPairing)).stage(), "pairing");
  EXPECT_EQ(response.stage_timings(static_cast<int>(Stage::kPairing)).ms(), 3.5);
  EXPECT_EQ(response.total_ms(), 7.0);
  ASSERT_EQ(response.warnings_size(), 1);
}

}  // namespace
}  // namespace quadify::wire
