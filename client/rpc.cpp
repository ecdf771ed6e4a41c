#include "rpc.hpp"

#include <algorithm>

#include "channel.hpp"
#include "quadify/packed.hpp"

namespace quadify::client {

std::shared_ptr<grpc::Channel> make_channel(const std::string& target) {
  ConnectionOptions options;
  options.server = target;
  std::string error;
  return connect(options, error)->channel;  // no file to read: cannot fail
}

v1::ConvertRequest make_request(const TriMesh& mesh, const ConvertOptions& options) {
  v1::ConvertRequest request;
  v1::Mesh& m = *request.mutable_mesh();
  // 2D unless some z is not 0: a surface, or a planar mesh off the plane z = 0, whose z comes back exactly.
  const bool in_xy_plane =
      std::all_of(mesh.vertices.begin(), mesh.vertices.end(), [](const Point3& p) { return p.z() == 0; });
  const int dimension = in_xy_plane ? 2 : 3;
  m.set_dimension(static_cast<uint32_t>(dimension));
  proto::append_points(mesh.vertices, dimension, *m.mutable_coordinates());
  proto::append_packed(mesh.triangles, *m.mutable_triangles());
  m.mutable_regions()->Add(mesh.regions.begin(), mesh.regions.end());
  for (const TaggedEdge& e : mesh.tagged_edges) {
    m.add_tagged_edges(e.v0);
    m.add_tagged_edges(e.v1);
    m.add_tagged_edge_tags(e.tag);
  }

  const FieldOptions& fo = options.field;
  v1::Field& field = *request.mutable_field();
  field.set_weight(options.weight);
  field.set_averaging(fo.averaging == Averaging::kPaper ? v1::AVERAGING_PAPER : v1::AVERAGING_CROSS);
  field.set_max_grid_points_per_axis(static_cast<uint32_t>(fo.max_grid_points_per_axis));
  switch (fo.source) {
    case FieldSource::kBoundary:
      field.mutable_boundary();
      break;
    case FieldSource::kBoundaryIdw:
      field.mutable_boundary()->set_method(v1::BoundaryField::METHOD_IDW);
      break;
    case FieldSource::kBoundaryLaplace:
      field.mutable_boundary()->set_method(v1::BoundaryField::METHOD_LAPLACE);
      break;
    case FieldSource::kSamples: {
      v1::FieldSamples& samples = *field.mutable_samples();
      const bool space = !fo.samples.z.empty();
      if (space) samples.set_dimension(3);
      for (size_t i = 0; i < fo.samples.points.size(); ++i) {
        samples.add_points(fo.samples.points[i].x());
        samples.add_points(fo.samples.points[i].y());
        if (space) samples.add_points(fo.samples.z[i][0]);
        samples.add_directions(fo.samples.directions[i].x());
        samples.add_directions(fo.samples.directions[i].y());
        if (space) samples.add_directions(fo.samples.z[i][1]);
      }
      samples.set_max_samples_per_cell(static_cast<uint32_t>(fo.max_samples_per_cell));
      break;
    }
    case FieldSource::kGrid: {
      v1::FieldGrid& grid = *field.mutable_grid();
      grid.set_origin_x(fo.grid.spec.origin.x());
      grid.set_origin_y(fo.grid.spec.origin.y());
      grid.set_spacing_x(fo.grid.spec.spacing.x());
      grid.set_spacing_y(fo.grid.spec.spacing.y());
      grid.set_nx(static_cast<uint32_t>(fo.grid.spec.nx));
      grid.set_ny(static_cast<uint32_t>(fo.grid.spec.ny));
      grid.mutable_directions()->Reserve(static_cast<int>(2 * fo.grid.directions.size()));
      for (const Point2& d : fo.grid.directions) {
        grid.mutable_directions()->AddAlreadyReserved(d.x());
        grid.mutable_directions()->AddAlreadyReserved(d.y());
      }
      break;
    }
    case FieldSource::kAttached: {
      const AttachedField& a = fo.attached;
      v1::AttachedField& attached = *field.mutable_attached();
      attached.set_location(a.at == AttachedField::At::kTriangle ? v1::AttachedField::LOCATION_TRIANGLE
                                                                 : v1::AttachedField::LOCATION_VERTEX);
      attached.set_kind(a.kind == AttachedField::Kind::kTensor ? v1::AttachedField::KIND_TENSOR
                                                               : v1::AttachedField::KIND_VECTOR);
      attached.set_components(static_cast<uint32_t>(a.components));
      attached.mutable_values()->Add(a.values.begin(), a.values.end());
      attached.set_name(a.name);
      break;
    }
    case FieldSource::kDirection: {
      v1::UniformField& uniform = *field.mutable_uniform();
      uniform.set_x(fo.direction.x());
      uniform.set_y(fo.direction.y());
      uniform.set_z(fo.direction.z());
      break;
    }
  }

  v1::Options& o = *request.mutable_options();
  switch (options.pairing) {
    case PairingStrategy::kGreedy:
      o.set_pairing(v1::PAIRING_GREEDY);
      break;
    case PairingStrategy::kRepair:
      o.set_pairing(v1::PAIRING_REPAIR);
      break;
    case PairingStrategy::kOptimal:
      o.set_pairing(v1::PAIRING_OPTIMAL);
      break;
  }
  o.set_all_quad(options.all_quad);
  o.set_repair_max_path_cost(options.repair_max_path_cost);
  o.set_max_dihedral_deg(options.max_dihedral_deg);
  o.set_smoothing_iterations(static_cast<uint32_t>(options.smoothing_iterations));
  o.set_smoothing(options.smoothing == SmoothingMethod::kGuarded ? v1::SMOOTHING_GUARDED : v1::SMOOTHING_LAPLACIAN);
  return request;
}

bool read_response(const v1::ConvertResponse& response, QuadMesh& mesh, Report& report, std::string& error) {
  const uint32_t dimension = response.dimension() == 0 ? 2 : response.dimension();
  if ((dimension != 2 && dimension != 3) || response.coordinates_size() % dimension != 0 ||
      response.quads_size() % 4 != 0 || response.triangles_size() % 3 != 0 ||
      response.quad_sources_size() != (response.quads_size() / 4) * 2 ||
      response.triangle_sources_size() != response.triangles_size() / 3) {
    error = "the server's response is malformed (array lengths do not fit)";
    return false;
  }
  mesh = {};
  const size_t vertex_count = static_cast<size_t>(response.coordinates_size()) / dimension;
  proto::assign_points(response.coordinates(), static_cast<int>(dimension), mesh.vertices);
  for (const uint32_t v : response.quads()) {
    if (v >= vertex_count) {
      error = "the server's response is malformed (quad index out of range)";
      return false;
    }
  }
  for (const uint32_t v : response.triangles()) {
    if (v >= vertex_count) {
      error = "the server's response is malformed (triangle index out of range)";
      return false;
    }
  }
  proto::assign_packed(response.quads(), mesh.quads);
  proto::assign_packed(response.quad_sources(), mesh.quad_sources);
  proto::assign_packed(response.triangles(), mesh.triangles);
  mesh.triangle_sources.assign(response.triangle_sources().begin(), response.triangle_sources().end());
  if (static_cast<size_t>(response.quad_regions_size()) == mesh.quads.size() &&
      static_cast<size_t>(response.triangle_regions_size()) == mesh.triangles.size()) {
    mesh.quad_regions.assign(response.quad_regions().begin(), response.quad_regions().end());
    mesh.triangle_regions.assign(response.triangle_regions().begin(), response.triangle_regions().end());
  }
  if (response.tagged_edges_size() == 2 * response.tagged_edge_tags_size()) {
    for (int e = 0; e < response.tagged_edge_tags_size(); ++e) {
      const uint32_t a = response.tagged_edges(2 * e), b = response.tagged_edges(2 * e + 1);
      if (a < vertex_count && b < vertex_count) mesh.tagged_edges.push_back({a, b, response.tagged_edge_tags(e)});
    }
  }

  const v1::Metrics& m = response.metrics();
  report = {};
  report.metrics.quads = m.quads();
  report.metrics.triangles = m.triangles();
  report.metrics.vertices = m.vertices();
  report.metrics.mean_e_g = m.mean_e_g();
  report.metrics.mean_e_d = m.mean_e_d();
  report.metrics.e_t = m.e_t();
  report.metrics.e_t_interior = m.e_t_interior();
  report.metrics.max_e_g = m.max_e_g();
  report.metrics.max_warp_deg = m.max_warp_deg();
  report.metrics.max_aspect_ratio = m.max_aspect_ratio();
  report.metrics.min_scaled_jacobian = m.min_scaled_jacobian();
  report.metrics.inverted_elements = m.inverted_elements();
  report.metrics.unmeasured_elements = m.unmeasured_elements();
  for (const v1::StageTiming& timing : response.stage_timings())
    report.timings_ms.emplace_back(timing.stage(), timing.ms());
  report.total_ms = response.total_ms();
  report.warnings.assign(response.warnings().begin(), response.warnings().end());
  return true;
}

bool faults_of(const grpc::Status& status, v1::FaultReport& faults) {
  v1::RpcStatus details;
  if (status.error_details().empty() || !details.ParseFromString(status.error_details())) return false;
  for (const v1::RpcAny& any : details.details()) {
    if (any.type_url() == "type.googleapis.com/quadify.v1.FaultReport" && faults.ParseFromString(any.value())) {
      return true;
    }
  }
  return false;
}

std::string describe(const v1::Fault& fault) {
  std::string kind = v1::FaultKind_Name(fault.kind());
  if (kind.rfind("FAULT_", 0) == 0) kind.erase(0, 6);
  if (kind.empty()) kind = "FAULT " + std::to_string(static_cast<int>(fault.kind()));
  std::string text = kind;
  if (fault.index() >= 0) text += " at " + std::to_string(fault.index());
  return text + ": " + fault.message();
}

}  // namespace quadify::client
