// The client's half of the wire (rpc.cpp) against the server's (translate.cpp): a mesh must cross both ways
// bit for bit, whichever way each side copies its arrays.
#include "rpc.hpp"

#include <gtest/gtest.h>

#include "fixtures.hpp"
#include "translate.hpp"

namespace quadify::client {
namespace {

void expect_same_edges(const std::vector<TaggedEdge>& a, const std::vector<TaggedEdge>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t e = 0; e < a.size(); ++e) {
    EXPECT_EQ(a[e].v0, b[e].v0) << e;
    EXPECT_EQ(a[e].v1, b[e].v1) << e;
    EXPECT_EQ(a[e].tag, b[e].tag) << e;
  }
}

// A perturbed grid with a region per triangle and a few tagged edges, so every mesh array is non-empty.
TriMesh mesh_with_everything() {
  TriMesh mesh = testing::perturbed_grid(7, 5, 0.2, 11);
  for (size_t t = 0; t < mesh.triangles.size(); ++t) mesh.regions.push_back(t < mesh.triangles.size() / 2 ? 1 : 2);
  mesh.tagged_edges = {{0, 1, 4}, {1, 2, 4}, {2, 3, 9}};
  return mesh;
}

TEST(RpcRoundTrip, RequestCarriesTheMeshExactly) {
  std::vector<testing::NamedMesh> meshes = testing::irregular_meshes();
  meshes.push_back({"grid with regions and tagged edges", mesh_with_everything()});
  for (const auto& [name, mesh] : meshes) {
    SCOPED_TRACE(name);
    ConvertOptions options;
    options.weight = 0.25;
    options.pairing = PairingStrategy::kRepair;
    server::CoreRequest out;
    v1::FaultReport faults;
    server::from_proto(make_request(mesh, options), out, faults);
    ASSERT_EQ(faults.total(), 0u);
    EXPECT_EQ(out.dimension, 2);
    EXPECT_EQ(out.mesh.vertices, mesh.vertices);
    EXPECT_EQ(out.mesh.triangles, mesh.triangles);
    EXPECT_EQ(out.mesh.regions, mesh.regions);
    expect_same_edges(out.mesh.tagged_edges, mesh.tagged_edges);
    EXPECT_EQ(out.options.weight, 0.25);
    EXPECT_EQ(out.options.pairing, PairingStrategy::kRepair);
  }
}

TEST(RpcRoundTrip, SamplesInSpaceAndAttachedFieldsArriveExactly) {
  const TriMesh mesh = testing::structured_grid(2, 1);  // 6 vertices, 4 triangles
  ConvertOptions options;
  options.field.source = FieldSource::kSamples;
  options.field.samples.points = {{0.5, 0.25}, {1, 2}};
  options.field.samples.directions = {{1, 0}, {0, 0}};
  options.field.samples.z = {{3, 0}, {-1, 2}};  // the second direction is along z
  server::CoreRequest out;
  v1::FaultReport faults;
  server::from_proto(make_request(mesh, options), out, faults);
  ASSERT_EQ(faults.total(), 0u);
  EXPECT_EQ(out.options.field.source, FieldSource::kSamples);
  EXPECT_EQ(out.options.field.samples.points, options.field.samples.points);
  EXPECT_EQ(out.options.field.samples.directions, options.field.samples.directions);
  EXPECT_EQ(out.options.field.samples.z, options.field.samples.z);

  for (const auto at : {AttachedField::At::kVertex, AttachedField::At::kTriangle}) {
    for (const auto kind : {AttachedField::Kind::kVector, AttachedField::Kind::kTensor}) {
      options.field = {};
      options.field.source = FieldSource::kAttached;
      AttachedField& attached = options.field.attached;
      attached.at = at;
      attached.kind = kind;
      attached.components = kind == AttachedField::Kind::kVector ? 2 : 6;
      attached.name = "stress";
      const size_t n = at == AttachedField::At::kVertex ? 6 : 4;
      for (size_t k = 0; k < n * attached.components; ++k) attached.values.push_back(0.5 * k - 1);
      server::CoreRequest attached_out;
      server::from_proto(make_request(mesh, options), attached_out, faults);
      ASSERT_EQ(faults.total(), 0u);
      const AttachedField& got = attached_out.options.field.attached;
      EXPECT_EQ(attached_out.options.field.source, FieldSource::kAttached);
      EXPECT_EQ(got.at, at);
      EXPECT_EQ(got.kind, kind);
      EXPECT_EQ(got.components, attached.components);
      EXPECT_EQ(got.values, attached.values);
      EXPECT_EQ(got.name, "stress");
    }
  }
}

TEST(RpcRoundTrip, ASurfaceAndItsUniformDirectionCrossIn3D) {
  TriMesh mesh = mesh_with_everything();
  for (Point3& p : mesh.vertices) p.z() = 0.1 * p.x() * p.y();  // a saddle
  ConvertOptions options;
  options.field.source = FieldSource::kDirection;
  options.field.direction = Point3(0.25, -1, 3);
  options.max_dihedral_deg = 12.5;
  const v1::ConvertRequest request = make_request(mesh, options);
  EXPECT_EQ(request.mesh().dimension(), 3u);
  server::CoreRequest out;
  v1::FaultReport faults;
  server::from_proto(request, out, faults);
  ASSERT_EQ(faults.total(), 0u);
  EXPECT_FALSE(out.planar);
  EXPECT_EQ(out.mesh.vertices, mesh.vertices);
  EXPECT_EQ(out.options.field.source, FieldSource::kDirection);
  EXPECT_EQ(out.options.field.direction, options.field.direction);
  EXPECT_EQ(out.options.max_dihedral_deg, 12.5);
}

TEST(RpcRoundTrip, ResponseCarriesTheQuadMeshExactly) {
  ConvertOptions options;
  options.field.source = FieldSource::kGrid;
  options.field.grid = testing::uniform_grid(30);
  for (const bool all_quad : {false, true}) {
    for (const int dimension : {2, 3}) {
      SCOPED_TRACE(std::to_string(dimension) + (all_quad ? "D, all quad" : "D"));
      options.all_quad = all_quad;
      const ConvertResult result = convert(mesh_with_everything(), options);
      ASSERT_TRUE(result.status.is_ok()) << result.status.message();
      ASSERT_FALSE(result.mesh.quads.empty());
      ASSERT_EQ(result.mesh.triangles.empty(), all_quad);
      server::CoreRequest request;
      request.dimension = dimension;
      request.plane_z = 1.5;
      v1::ConvertResponse response;
      server::to_proto(result, request, response);

      QuadMesh mesh;
      Report report;
      std::string error;
      ASSERT_TRUE(read_response(response, mesh, report, error)) << error;
      const QuadMesh& sent = result.mesh;
      std::vector<Point3> in_plane = sent.vertices;  // the response's z is the request's plane
      for (Point3& p : in_plane) p.z() = dimension == 3 ? request.plane_z : 0.0;
      EXPECT_EQ(mesh.vertices, in_plane);
      EXPECT_EQ(mesh.quads, sent.quads);
      EXPECT_EQ(mesh.triangles, sent.triangles);
      EXPECT_EQ(mesh.quad_sources, sent.quad_sources);
      EXPECT_EQ(mesh.triangle_sources, sent.triangle_sources);
      EXPECT_EQ(mesh.quad_regions, sent.quad_regions);
      EXPECT_EQ(mesh.triangle_regions, sent.triangle_regions);
      expect_same_edges(mesh.tagged_edges, sent.tagged_edges);
      EXPECT_EQ(report.metrics.quads, result.metrics.quads);
      EXPECT_EQ(report.metrics.mean_e_g, result.metrics.mean_e_g);
      EXPECT_EQ(report.total_ms, result.total_ms);
    }
  }
}

TEST(RpcRoundTrip, InconsistentResponsesAreRejected) {
  ConvertResult result;
  result.mesh.vertices = {Point3(0, 0, 0), Point3(1, 0, 0), Point3(1, 1, 0), Point3(0, 1, 0)};
  result.mesh.quads = {{0, 1, 2, 3}};
  result.mesh.quad_sources = {{0, 1}};
  v1::ConvertResponse good;
  server::to_proto(result, server::CoreRequest{}, good);
  struct Case {
    const char* name;
    void (*damage)(v1::ConvertResponse&);
  };
  const Case cases[] = {
      {"index out of range", [](v1::ConvertResponse& r) { r.set_quads(2, 4); }},
      {"partial quad", [](v1::ConvertResponse& r) { r.add_quads(0); }},
      {"odd coordinates", [](v1::ConvertResponse& r) { r.add_coordinates(0.5); }},
      {"missing source", [](v1::ConvertResponse& r) { r.mutable_quad_sources()->RemoveLast(); }},
  };
  for (const Case& c : cases) {
    v1::ConvertResponse response = good;
    c.damage(response);
    QuadMesh mesh;
    Report report;
    std::string error;
    EXPECT_FALSE(read_response(response, mesh, report, error)) << c.name;
    EXPECT_NE(error.find("malformed"), std::string::npos) << c.name;
  }
}

}  // namespace
}  // namespace quadify::client
