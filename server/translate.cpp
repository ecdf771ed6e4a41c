#include "translate.hpp"

#include <climits>
#include <cmath>
#include <string>

#include "quadify/packed.hpp"
#include "quadify/surface.hpp"

namespace quadify::server {
namespace {

void add_fault(v1::FaultReport& report, v1::FaultKind kind, int64_t index, std::string message) {
  report.set_total(report.total() + 1);
  v1::Fault* fault = report.add_faults();
  fault->set_kind(kind);
  fault->set_index(index);
  fault->set_message(std::move(message));
}

void malformed(v1::FaultReport& report, std::string message, int64_t index = -1) {
  add_fault(report, v1::FAULT_MALFORMED_REQUEST, index, std::move(message));
}

// Proto counts are unsigned 32-bit; the core's are int. Values beyond int stay out of range for the core.
int to_int(uint32_t value) { return value > static_cast<uint32_t>(INT_MAX) ? INT_MAX : static_cast<int>(value); }

void read_mesh(const v1::Mesh& in, CoreRequest& out, v1::FaultReport& faults) {
  const uint32_t dimension = in.dimension() == 0 ? 2 : in.dimension();
  if (dimension != 2 && dimension != 3) {
    malformed(faults, "mesh.dimension is " + std::to_string(in.dimension()) + "; expected 2 or 3");
    return;
  }
  out.dimension = static_cast<int>(dimension);
  const auto& coordinates = in.coordinates();
  if (coordinates.size() % dimension != 0) {
    malformed(faults, "mesh.coordinates has " + std::to_string(coordinates.size()) +
                          " values, not a multiple of the dimension " + std::to_string(dimension));
    return;
  }
  proto::assign_points(coordinates, out.dimension, out.mesh.vertices);
  out.planar = is_planar(out.mesh.vertices);
  out.plane_z = out.planar && !out.mesh.vertices.empty() ? out.mesh.vertices[0].z() : 0.0;

  const auto& indices = in.triangles();
  if (indices.size() % 3 != 0) {
    malformed(faults, "mesh.triangles has " + std::to_string(indices.size()) + " indices, not a multiple of 3");
    return;
  }
  proto::assign_packed(indices, out.mesh.triangles);
  out.mesh.regions.assign(in.regions().begin(), in.regions().end());

  const auto& edges = in.tagged_edges();
  if (edges.size() % 2 != 0) {
    malformed(faults, "mesh.tagged_edges has " + std::to_string(edges.size()) + " indices, not a multiple of 2");
    return;
  }
  const size_t edge_count = static_cast<size_t>(edges.size()) / 2;
  if (in.tagged_edge_tags_size() != 0 && static_cast<size_t>(in.tagged_edge_tags_size()) != edge_count) {
    malformed(faults, "mesh.tagged_edge_tags has " + std::to_string(in.tagged_edge_tags_size()) + " values for " +
                          std::to_string(edge_count) + " tagged edges");
    return;
  }
  out.mesh.tagged_edges.resize(edge_count);
  for (size_t e = 0; e < edge_count; ++e) {
    out.mesh.tagged_edges[e] = {edges[2 * e], edges[2 * e + 1],
                                in.tagged_edge_tags_size() == 0 ? 0 : in.tagged_edge_tags(static_cast<int>(e))};
  }
}

void read_points(const google::protobuf::RepeatedField<double>& values, std::vector<Point2>& out) {
  out.resize(static_cast<size_t>(values.size()) / 2);
  for (size_t i = 0; i < out.size(); ++i) out[i] = Point2(values[2 * i], values[2 * i + 1]);
}

void read_field(const v1::Field& in, FieldOptions& out, v1::FaultReport& faults) {
  switch (in.averaging()) {
    case v1::AVERAGING_UNSPECIFIED:
    case v1::AVERAGING_CROSS:
      out.averaging = Averaging::kCross;
      break;
    case v1::AVERAGING_PAPER:
      out.averaging = Averaging::kPaper;
      break;
    default:
      add_fault(faults, v1::FAULT_BAD_OPTION, -1,
                "field.averaging has unknown value " + std::to_string(in.averaging()));
  }
  if (in.max_grid_points_per_axis() != 0) out.max_grid_points_per_axis = to_int(in.max_grid_points_per_axis());

  switch (in.source_case()) {
    case v1::Field::SOURCE_NOT_SET:
      out.source = FieldSource::kBoundary;
      break;
    case v1::Field::kBoundary:
      switch (in.boundary().method()) {
        case v1::BoundaryField::METHOD_UNSPECIFIED:
          out.source = FieldSource::kBoundary;
          break;
        case v1::BoundaryField::METHOD_IDW:
          out.source = FieldSource::kBoundaryIdw;
          break;
        case v1::BoundaryField::METHOD_LAPLACE:
          out.source = FieldSource::kBoundaryLaplace;
          break;
        default:
          add_fault(faults, v1::FAULT_BAD_OPTION, -1,
                    "field.boundary.method has unknown value " + std::to_string(in.boundary().method()));
      }
      break;
    case v1::Field::kSamples: {
      const v1::FieldSamples& samples = in.samples();
      out.source = FieldSource::kSamples;
      const int dimension = samples.dimension() == 0 ? 2 : static_cast<int>(std::min(samples.dimension(), 4u));
      if (dimension != 2 && dimension != 3) {
        malformed(faults, "field.samples.dimension is " + std::to_string(samples.dimension()) + "; expected 2 or 3");
        return;
      }
      if (samples.points_size() % dimension != 0 || samples.directions_size() != samples.points_size()) {
        malformed(faults, "field.samples has " + std::to_string(samples.points_size()) + " point values and " +
                              std::to_string(samples.directions_size()) +
                              " direction values; expected the same multiple of " + std::to_string(dimension));
        return;
      }
      const size_t n = static_cast<size_t>(samples.points_size() / dimension);
      for (size_t k = 0; k < n; ++k) {
        const int at = static_cast<int>(k) * dimension;
        out.samples.points.emplace_back(samples.points(at), samples.points(at + 1));
        out.samples.directions.emplace_back(samples.directions(at), samples.directions(at + 1));
        if (dimension == 3) out.samples.z.push_back({samples.points(at + 2), samples.directions(at + 2)});
      }
      out.max_samples_per_cell = to_int(samples.max_samples_per_cell());
      break;
    }
    case v1::Field::kGrid: {
      const v1::FieldGrid& grid = in.grid();
      out.source = FieldSource::kGrid;
      const uint64_t expected = 2ull * grid.nx() * grid.ny();
      if (static_cast<uint64_t>(grid.directions_size()) != expected) {
        malformed(faults, "field.grid has " + std::to_string(grid.directions_size()) + " direction values; " +
                              std::to_string(grid.nx()) + "×" + std::to_string(grid.ny()) + " points need " +
                              std::to_string(expected));
        return;
      }
      out.grid.spec.origin = Point2(grid.origin_x(), grid.origin_y());
      out.grid.spec.spacing = Point2(grid.spacing_x(), grid.spacing_y());
      out.grid.spec.nx = to_int(grid.nx());
      out.grid.spec.ny = to_int(grid.ny());
      read_points(grid.directions(), out.grid.directions);
      break;
    }
    case v1::Field::kAttached: {
      const v1::AttachedField& attached = in.attached();
      out.source = FieldSource::kAttached;
      switch (attached.location()) {
        case v1::AttachedField::LOCATION_UNSPECIFIED:
        case v1::AttachedField::LOCATION_VERTEX:
          out.attached.at = AttachedField::At::kVertex;
          break;
        case v1::AttachedField::LOCATION_TRIANGLE:
          out.attached.at = AttachedField::At::kTriangle;
          break;
        default:
          add_fault(faults, v1::FAULT_BAD_OPTION, -1,
                    "field.attached.location has unknown value " + std::to_string(attached.location()));
      }
      switch (attached.kind()) {
        case v1::AttachedField::KIND_UNSPECIFIED:
        case v1::AttachedField::KIND_VECTOR:
          out.attached.kind = AttachedField::Kind::kVector;
          break;
        case v1::AttachedField::KIND_TENSOR:
          out.attached.kind = AttachedField::Kind::kTensor;
          break;
        default:
          add_fault(faults, v1::FAULT_BAD_OPTION, -1,
                    "field.attached.kind has unknown value " + std::to_string(attached.kind()));
      }
      out.attached.components = to_int(attached.components());
      out.attached.values.assign(attached.values().begin(), attached.values().end());
      out.attached.name = attached.name();
      break;
    }
    case v1::Field::kUniform:
      out.source = FieldSource::kDirection;
      out.direction = Point3(in.uniform().x(), in.uniform().y(), in.uniform().z());
      break;
  }
}

void read_options(const v1::Options& in, ConvertOptions& out, v1::FaultReport& faults) {
  switch (in.pairing()) {
    case v1::PAIRING_UNSPECIFIED:
      out.pairing = kDefaultPairing;
      break;
    case v1::PAIRING_GREEDY:
      out.pairing = PairingStrategy::kGreedy;
      break;
    case v1::PAIRING_REPAIR:
      out.pairing = PairingStrategy::kRepair;
      break;
    case v1::PAIRING_OPTIMAL:
      out.pairing = PairingStrategy::kOptimal;
      break;
    default:
      add_fault(faults, v1::FAULT_BAD_OPTION, -1, "options.pairing has unknown value " + std::to_string(in.pairing()));
  }
  switch (in.smoothing()) {
    case v1::SMOOTHING_LAPLACIAN:
      out.smoothing = SmoothingMethod::kLaplacian;
      break;
    case v1::SMOOTHING_UNSPECIFIED:
    case v1::SMOOTHING_GUARDED:
      out.smoothing = SmoothingMethod::kGuarded;
      break;
    default:
      add_fault(faults, v1::FAULT_BAD_OPTION, -1,
                "options.smoothing has unknown value " + std::to_string(in.smoothing()));
  }
  out.all_quad = in.all_quad();
  out.smoothing_iterations = to_int(in.smoothing_iterations());
  if (in.repair_max_path_cost() != 0) out.repair_max_path_cost = in.repair_max_path_cost();  // 0: the default
  if (in.has_max_dihedral_deg()) out.max_dihedral_deg = in.max_dihedral_deg();
}

}  // namespace

void from_proto(const v1::ConvertRequest& request, CoreRequest& out, v1::FaultReport& faults) {
  read_mesh(request.mesh(), out, faults);
  read_field(request.field(), out.options.field, faults);
  out.options.weight = request.field().has_weight() ? request.field().weight() : 0.5;
  read_options(request.options(), out.options, faults);
}

void to_proto(const ConvertResult& result, const CoreRequest& request, v1::ConvertResponse& response) {
  const QuadMesh& mesh = result.mesh;
  response.set_dimension(static_cast<uint32_t>(request.dimension));
  auto& coordinates = *response.mutable_coordinates();
  proto::append_points(mesh.vertices, request.dimension, coordinates);
  if (request.dimension == 3 && request.planar) {
    // A planar mesh's own plane exactly (the split's and smoothing's new vertices average z, which rounds).
    for (int i = 2; i < coordinates.size(); i += 3) coordinates[i] = request.plane_z;
  }
  proto::append_packed(mesh.quads, *response.mutable_quads());
  proto::append_packed(mesh.triangles, *response.mutable_triangles());
  proto::append_packed(mesh.quad_sources, *response.mutable_quad_sources());
  response.mutable_triangle_sources()->Add(mesh.triangle_sources.begin(), mesh.triangle_sources.end());
  response.mutable_quad_regions()->Add(mesh.quad_regions.begin(), mesh.quad_regions.end());
  response.mutable_triangle_regions()->Add(mesh.triangle_regions.begin(), mesh.triangle_regions.end());
  for (const TaggedEdge& edge : mesh.tagged_edges) {
    response.add_tagged_edges(edge.v0);
    response.add_tagged_edges(edge.v1);
    response.add_tagged_edge_tags(edge.tag);
  }

  const Metrics& m = result.metrics;
  v1::Metrics& metrics = *response.mutable_metrics();
  metrics.set_quads(m.quads);
  metrics.set_triangles(m.triangles);
  metrics.set_vertices(m.vertices);
  metrics.set_mean_e_g(m.mean_e_g);
  metrics.set_mean_e_d(m.mean_e_d);
  metrics.set_e_t(m.e_t);
  metrics.set_e_t_interior(m.e_t_interior);
  metrics.set_max_e_g(m.max_e_g);
  metrics.set_max_warp_deg(m.max_warp_deg);
  metrics.set_max_aspect_ratio(m.max_aspect_ratio);
  metrics.set_min_scaled_jacobian(m.min_scaled_jacobian);
  metrics.set_inverted_elements(m.inverted_elements);
  metrics.set_unmeasured_elements(m.unmeasured_elements);

  for (size_t s = 0; s < kStageCount; ++s) {
    v1::StageTiming* timing = response.add_stage_timings();
    timing->set_stage(std::string(stage_name(static_cast<Stage>(s))));
    timing->set_ms(result.stage_ms[s]);
  }
  response.set_total_ms(result.total_ms);
  for (const std::string& warning : result.warnings) response.add_warnings(warning);
}

v1::FaultKind to_proto(FaultKind kind) {
  switch (kind) {
    case FaultKind::kEmptyMesh:
      return v1::FAULT_EMPTY_MESH;
    case FaultKind::kNonFiniteCoordinate:
      return v1::FAULT_NON_FINITE_COORDINATE;
    case FaultKind::kIndexOutOfRange:
      return v1::FAULT_INDEX_OUT_OF_RANGE;
    case FaultKind::kRepeatedVertex:
      return v1::FAULT_REPEATED_VERTEX;
    case FaultKind::kZeroArea:
      return v1::FAULT_ZERO_AREA;
    case FaultKind::kDuplicateTriangle:
      return v1::FAULT_DUPLICATE_TRIANGLE;
    case FaultKind::kNonManifoldEdge:
      return v1::FAULT_NON_MANIFOLD_EDGE;
    case FaultKind::kOverlappingTriangles:
      return v1::FAULT_OVERLAPPING_TRIANGLES;
    case FaultKind::kBadWeight:
      return v1::FAULT_BAD_WEIGHT;
    case FaultKind::kNonFiniteFieldVector:
      return v1::FAULT_NON_FINITE_FIELD_VECTOR;
    case FaultKind::kZeroFieldVector:
      return v1::FAULT_ZERO_FIELD_VECTOR;
    case FaultKind::kNonFiniteSamplePoint:
      return v1::FAULT_NON_FINITE_SAMPLE_POINT;
    case FaultKind::kMalformedGrid:
      return v1::FAULT_MALFORMED_GRID;
    case FaultKind::kBadOption:
      return v1::FAULT_BAD_OPTION;
    case FaultKind::kBadRegion:
      return v1::FAULT_BAD_REGION;
    case FaultKind::kBadConstrainedEdge:
      return v1::FAULT_BAD_CONSTRAINED_EDGE;
    case FaultKind::kCoordinateRange:
      return v1::FAULT_COORDINATE_RANGE;
    case FaultKind::kNonOrientable:
      return v1::FAULT_NON_ORIENTABLE;
    case FaultKind::kPlanarFieldOnSurface:
      return v1::FAULT_PLANAR_FIELD_ON_SURFACE;
  }
  return v1::FAULT_UNSPECIFIED;
}

v1::FaultReport to_proto(const Status& status) {
  v1::FaultReport report;
  for (const Fault& fault : status.faults()) {
    v1::Fault* out = report.add_faults();
    out->set_kind(to_proto(fault.kind));
    out->set_index(fault.index);
    out->set_message(fault.message);
  }
  report.set_total(std::max<uint64_t>(status.fault_count(), static_cast<uint64_t>(status.faults().size())));
  return report;
}

}  // namespace quadify::server
