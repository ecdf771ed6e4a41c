// Core -> proto -> core, both ways: what the client writes the server reads back exactly, and what the server
// answers the client reads back exactly, on the fixtures and on a 3D surface with an attached field.
#include <gtest/gtest.h>

#include "fixtures.hpp"
#include "quadify/mesh_io.hpp"
#include "quadify/option_names.hpp"
#include "quadify/wire/convert.hpp"

namespace quadify::wire {
namespace {

void expect_same_edges(const std::vector<TaggedEdge>& a, const std::vector<TaggedEdge>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t e = 0; e < a.size(); ++e) {
    EXPECT_EQ(a[e].v0, b[e].v0) << e;
    EXPECT_EQ(a[e].v1, b[e].v1) << e;
    EXPECT_EQ(a[e].tag, b[e].tag) << e;
  }
}

void expect_same_metrics(const Metrics& a, const Metrics& b) {
  EXPECT_EQ(a.quads, b.quads);
  EXPECT_EQ(a.triangles, b.triangles);
  EXPECT_EQ(a.vertices, b.vertices);
  EXPECT_EQ(a.mean_e_g, b.mean_e_g);
  EXPECT_EQ(a.mean_e_d, b.mean_e_d);
  EXPECT_EQ(a.e_t, b.e_t);
  EXPECT_EQ(a.e_t_interior, b.e_t_interior);
  EXPECT_EQ(a.max_e_g, b.max_e_g);
  EXPECT_EQ(a.max_warp_deg, b.max_warp_deg);
  EXPECT_EQ(a.max_aspect_ratio, b.max_aspect_ratio);
  EXPECT_EQ(a.min_scaled_jacobian, b.min_scaled_jacobian);
  EXPECT_EQ(a.inverted_elements, b.inverted_elements);
  EXPECT_EQ(a.unmeasured_elements, b.unmeasured_elements);
}

// Every option the wire carries, field apart.
void expect_same_options(const ConvertOptions& a, const ConvertOptions& b) {
  EXPECT_EQ(a.weight, b.weight);
  EXPECT_EQ(a.pairing, b.pairing);
  EXPECT_EQ(a.repair_max_path_cost, b.repair_max_path_cost);
  EXPECT_EQ(a.all_quad, b.all_quad);
  EXPECT_EQ(a.smoothing_iterations, b.smoothing_iterations);
  EXPECT_EQ(a.smoothing, b.smoothing);
  EXPECT_EQ(a.retriangulate, b.retriangulate);
  EXPECT_EQ(a.max_dihedral_deg, b.max_dihedral_deg);
  EXPECT_EQ(a.field.source, b.field.source);
  EXPECT_EQ(a.field.averaging, b.field.averaging);
  EXPECT_EQ(a.field.max_grid_points_per_axis, b.field.max_grid_points_per_axis);
}

// A perturbed grid with a region per triangle and a few tagged edges, so every mesh array is non-empty.
TriMesh mesh_with_everything() {
  TriMesh mesh = testing::perturbed_grid(7, 5, 0.2, 11);
  for (size_t t = 0; t < mesh.triangles.size(); ++t) mesh.regions.push_back(t < mesh.triangles.size() / 2 ? 1 : 2);
  mesh.tagged_edges = {{0, 1, 4}, {1, 2, 4}, {2, 3, 9}};
  return mesh;
}

TEST(WireRoundTrip, RequestCarriesTheMeshExactly) {
  std::vector<testing::NamedMesh> meshes = testing::irregular_meshes();
  meshes.push_back({"grid with regions and tagged edges", mesh_with_everything()});
  for (const auto& [name, mesh] : meshes) {
    SCOPED_TRACE(name);
    ConvertOptions options;
    options.weight = 0.25;
    options.pairing = PairingStrategy::kRepair;
    CoreRequest out;
    v1::FaultReport faults;
    from_proto(to_proto(mesh, options), out, faults);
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

TEST(WireRoundTrip, SamplesInSpaceAndAttachedFieldsArriveExactly) {
  const TriMesh mesh = testing::structured_grid(2, 1);  // 6 vertices, 4 triangles
  ConvertOptions options;
  options.field.source = FieldSource::kSamples;
  options.field.samples.points = {{0.5, 0.25}, {1, 2}};
  options.field.samples.directions = {{1, 0}, {0, 0}};
  options.field.samples.z = {{3, 0}, {-1, 2}};  // the second direction is along z
  CoreRequest out;
  v1::FaultReport faults;
  from_proto(to_proto(mesh, options), out, faults);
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
      CoreRequest attached_out;
      from_proto(to_proto(mesh, options), attached_out, faults);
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

TEST(WireRoundTrip, ASurfaceAndItsUniformDirectionCrossIn3D) {
  TriMesh mesh = mesh_with_everything();
  for (Point3& p : mesh.vertices) p.z() = 0.1 * p.x() * p.y();  // a saddle
  ConvertOptions options;
  options.field.source = FieldSource::kDirection;
  options.field.direction = Point3(0.25, -1, 3);
  options.max_dihedral_deg = 12.5;
  const v1::ConvertRequest request = to_proto(mesh, options);
  EXPECT_EQ(request.mesh().dimension(), 3u);
  CoreRequest out;
  v1::FaultReport faults;
  from_proto(request, out, faults);
  ASSERT_EQ(faults.total(), 0u);
  EXPECT_FALSE(out.planar);
  EXPECT_EQ(out.mesh.vertices, mesh.vertices);
  EXPECT_EQ(out.options.field.source, FieldSource::kDirection);
  EXPECT_EQ(out.options.field.direction, options.field.direction);
  EXPECT_EQ(out.options.max_dihedral_deg, 12.5);
}

TEST(WireRoundTrip, ResponseCarriesTheQuadMeshExactly) {
  ConvertOptions options;
  options.field.source = FieldSource::kGrid;
  options.field.grid = testing::uniform_grid(30);
  for (const bool all_quad : {false, true}) {
    for (const int dimension : {2, 3}) {
      SCOPED_TRACE(std::to_string(dimension) + (all_quad ? "D, all quad" : "D"));
      options.all_quad = all_quad;
      ConvertResult result = convert(mesh_with_everything(), options);
      ASSERT_TRUE(result.status.is_ok()) << result.status.message();
      // What a retriangulation would carry (the wire does not look at what it is): a mesh of its own, and counts.
      result.retriangulated = mesh_with_everything();
      result.retriangulation = {.edges_flipped = 12, .vertices_added = 34};
      ASSERT_FALSE(result.mesh.quads.empty());
      ASSERT_EQ(result.mesh.triangles.empty(), all_quad);
      CoreRequest request;
      request.dimension = dimension;
      request.plane_z = 1.5;
      v1::ConvertResponse response;
      to_proto(result, request, response);

      ConvertResult back;
      const Status read = from_proto(response, back);
      ASSERT_TRUE(read.is_ok()) << read.message();
      const QuadMesh& mesh = back.mesh;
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
      expect_same_metrics(back.metrics, result.metrics);
      EXPECT_EQ(back.stage_ms, result.stage_ms);
      EXPECT_EQ(back.total_ms, result.total_ms);
      EXPECT_EQ(back.warnings, result.warnings);
      std::vector<Point3> retriangulated_in_plane = result.retriangulated.vertices;
      for (Point3& p : retriangulated_in_plane) p.z() = dimension == 3 ? request.plane_z : 0.0;
      EXPECT_EQ(back.retriangulated.vertices, retriangulated_in_plane);
      EXPECT_EQ(back.retriangulated.triangles, result.retriangulated.triangles);
      EXPECT_EQ(back.retriangulated.regions, result.retriangulated.regions);
      expect_same_edges(back.retriangulated.tagged_edges, result.retriangulated.tagged_edges);
      EXPECT_EQ(back.retriangulation.edges_flipped, 12u);
      EXPECT_EQ(back.retriangulation.vertices_added, 34u);
    }
  }
}

TEST(WireRoundTrip, InconsistentResponsesAreRejected) {
  ConvertResult result;
  result.mesh.vertices = {Point3(0, 0, 0), Point3(1, 0, 0), Point3(1, 1, 0), Point3(0, 1, 0)};
  result.mesh.quads = {{0, 1, 2, 3}};
  result.mesh.quad_sources = {{0, 1}};
  result.retriangulated.vertices = result.mesh.vertices;
  result.retriangulated.triangles = {{0, 1, 3}, {1, 2, 3}};
  v1::ConvertResponse good;
  to_proto(result, CoreRequest{}, good);
  struct Case {
    const char* name;
    void (*damage)(v1::ConvertResponse&);
  };
  const Case cases[] = {
      {"index out of range", [](v1::ConvertResponse& r) { r.set_quads(2, 4); }},
      {"partial quad", [](v1::ConvertResponse& r) { r.add_quads(0); }},
      {"odd coordinates", [](v1::ConvertResponse& r) { r.add_coordinates(0.5); }},
      {"missing source", [](v1::ConvertResponse& r) { r.mutable_quad_sources()->RemoveLast(); }},
      {"regions for some quads", [](v1::ConvertResponse& r) { r.add_quad_regions(1), r.add_quad_regions(2); }},
      {"tags for some tagged edges", [](v1::ConvertResponse& r) { r.add_tagged_edge_tags(1); }},
      {"tagged edge out of range", [](v1::ConvertResponse& r) { r.add_tagged_edges(0), r.add_tagged_edges(9); }},
      {"retriangulated index out of range",
       [](v1::ConvertResponse& r) { r.mutable_retriangulated()->mutable_mesh()->set_triangles(0, 4); }},
      {"retriangulated partial triangle",
       [](v1::ConvertResponse& r) { r.mutable_retriangulated()->mutable_mesh()->add_triangles(0); }},
  };
  for (const Case& c : cases) {
    v1::ConvertResponse response = good;
    c.damage(response);
    ConvertResult back;
    const Status read = from_proto(response, back);
    EXPECT_EQ(read.code(), StatusCode::kInvalidArgument) << c.name;
    EXPECT_NE(read.message().find("malformed"), std::string::npos) << c.name;
    EXPECT_TRUE(back.mesh.vertices.empty()) << c.name;
  }
}

TEST(WireRoundTrip, EveryValueOfEveryOptionCrosses) {
  const TriMesh mesh = testing::structured_grid(2, 2);
  ConvertOptions options;
  options.weight = 0.75;
  options.repair_max_path_cost = std::numeric_limits<double>::infinity();
  options.all_quad = true;
  options.smoothing_iterations = 7;
  options.max_dihedral_deg = 44.5;
  options.field.max_grid_points_per_axis = 33;
  const auto crosses = [&](const char* what) {
    SCOPED_TRACE(what);
    CoreRequest out;
    v1::FaultReport faults;
    from_proto(to_proto(mesh, options), out, faults);
    ASSERT_EQ(faults.total(), 0u) << faults.DebugString();
    expect_same_options(out.options, options);
  };
  for (const auto& entry : option_names<PairingStrategy>()) options.pairing = entry.value, crosses(entry.name.data());
  for (const auto& entry : option_names<SmoothingMethod>()) options.smoothing = entry.value, crosses(entry.name.data());
  for (const auto& entry : option_names<Averaging>()) options.field.averaging = entry.value, crosses(entry.name.data());
  for (const auto& entry : option_names<Retriangulation>())
    options.retriangulate = entry.value, crosses(entry.name.data());
  // The field sources whose data is a value or nothing (samples, grid and attached fields: the tests above).
  for (const FieldSource source :
       {FieldSource::kBoundary, FieldSource::kBoundaryIdw, FieldSource::kBoundaryLaplace, FieldSource::kDirection}) {
    options.field.source = source;
    crosses(option_name(source).data());
  }
}

// A gmsh surface (tests/data/surfaces) with a per-vertex tensor and a per-triangle vector, both ways: the request
// the server reads is the client's mesh and field exactly, and the server's quad mesh of it reaches the client
// exactly, z and feature edges included.
TEST(WireRoundTrip, ASurfaceWithAttachedFieldsCrossesBothWays) {
  const io::ReadResult read = io::read_mesh(testing::data_dir() / "surfaces" / "hood.msh");
  ASSERT_TRUE(read.ok) << read.error;
  TriMesh mesh;
  std::string error;
  ASSERT_TRUE(io::to_tri_mesh(read.mesh, mesh, error)) << error;
  ASSERT_GT(mesh.triangles.size(), 500u);
  for (const bool per_vertex : {true, false}) {
    SCOPED_TRACE(per_vertex ? "tensor per vertex" : "vector per triangle");
    ConvertOptions options;
    options.field.source = FieldSource::kAttached;
    AttachedField& attached = options.field.attached;
    attached.at = per_vertex ? AttachedField::At::kVertex : AttachedField::At::kTriangle;
    attached.kind = per_vertex ? AttachedField::Kind::kTensor : AttachedField::Kind::kVector;
    attached.components = per_vertex ? 6 : 3;
    attached.name = per_vertex ? "stress" : "direction";
    const size_t n = per_vertex ? mesh.vertices.size() : mesh.triangles.size();
    for (size_t k = 0; k < n; ++k) {
      const Point3& p = mesh.vertices[per_vertex ? k : mesh.triangles[k][0]];
      if (per_vertex) {
        attached.values.insert(attached.values.end(), {1 + p.x(), 0.5, p.z(), 0.1 * p.y(), 0, -0.25});
      } else {
        attached.values.insert(attached.values.end(), {1.0, p.x() * p.y(), p.z()});
      }
    }
    options.max_dihedral_deg = 20;

    const v1::ConvertRequest request = to_proto(mesh, options);
    EXPECT_EQ(request.mesh().dimension(), 3u);
    CoreRequest in;
    v1::FaultReport faults;
    from_proto(request, in, faults);
    ASSERT_EQ(faults.total(), 0u) << faults.DebugString();
    EXPECT_FALSE(in.planar);
    EXPECT_EQ(in.mesh.vertices, mesh.vertices);
    EXPECT_EQ(in.mesh.triangles, mesh.triangles);
    EXPECT_EQ(in.mesh.regions, mesh.regions);
    expect_same_edges(in.mesh.tagged_edges, mesh.tagged_edges);
    expect_same_options(in.options, options);
    EXPECT_EQ(in.options.field.attached.at, attached.at);
    EXPECT_EQ(in.options.field.attached.kind, attached.kind);
    EXPECT_EQ(in.options.field.attached.components, attached.components);
    EXPECT_EQ(in.options.field.attached.values, attached.values);
    EXPECT_EQ(in.options.field.attached.name, attached.name);

    const ConvertResult result = convert(in.mesh, in.options);
    ASSERT_TRUE(result.status.is_ok()) << result.status.message();
    v1::ConvertResponse response;
    to_proto(result, in, response);
    ConvertResult back;
    const Status status = from_proto(response, back);
    ASSERT_TRUE(status.is_ok()) << status.message();
    EXPECT_EQ(back.mesh.vertices, result.mesh.vertices);
    EXPECT_EQ(back.mesh.quads, result.mesh.quads);
    EXPECT_EQ(back.mesh.triangles, result.mesh.triangles);
    EXPECT_EQ(back.mesh.quad_sources, result.mesh.quad_sources);
    EXPECT_EQ(back.mesh.triangle_sources, result.mesh.triangle_sources);
    expect_same_edges(back.mesh.tagged_edges, result.mesh.tagged_edges);
    expect_same_metrics(back.metrics, result.metrics);
    EXPECT_EQ(back.stage_ms, result.stage_ms);
    EXPECT_EQ(back.warnings, result.warnings);
  }
}

}  // namespace
}  // namespace quadify::wire
