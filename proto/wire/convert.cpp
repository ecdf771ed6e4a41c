#include "quadify/wire/convert.hpp"

#include <algorithm>
#include <climits>
#include <string>
#include <string_view>

#include "quadify/packed.hpp"
#include "quadify/surface.hpp"
#include "quadify/wire/enums.hpp"
#include "quadify/wire/faults.hpp"

namespace quadify::wire {
namespace {

using google::protobuf::RepeatedField;

// ---- Arrays both messages carry (a request's Mesh, a response's quad mesh)

// "" when `count` values are whole elements of `width`, else what is wrong with array `what`.
std::string whole_elements(int count, uint32_t width, std::string_view what, std::string_view unit) {
  if (static_cast<uint32_t>(count) % width == 0) return {};
  return std::string(what) + " has " + std::to_string(count) + " " + std::string(unit) + ", not a multiple of " +
         std::to_string(width);
}

// 0 means 2 (proto3's unset).
uint32_t dimension_of(uint32_t dimension) { return dimension == 0 ? 2 : dimension; }

// The coordinates of `dimension` components each into `out`; else what is wrong.
std::string read_coordinates(const RepeatedField<double>& values, uint32_t dimension, std::string_view what,
                             std::vector<Point3>& out) {
  if (dimension != 2 && dimension != 3) {
    return std::string(what) + ".dimension is " + std::to_string(dimension) + "; expected 2 or 3";
  }
  std::string error = whole_elements(values.size(), dimension, std::string(what) + ".coordinates", "values");
  if (error.empty()) proto::assign_points(values, static_cast<int>(dimension), out);
  return error;
}

void append_tagged_edges(const std::vector<TaggedEdge>& edges, RepeatedField<uint32_t>& pairs,
                         RepeatedField<int32_t>& tags) {
  pairs.Reserve(pairs.size() + 2 * static_cast<int>(edges.size()));
  tags.Reserve(tags.size() + static_cast<int>(edges.size()));
  for (const TaggedEdge& e : edges) {
    pairs.AddAlreadyReserved(e.v0);
    pairs.AddAlreadyReserved(e.v1);
    tags.AddAlreadyReserved(e.tag);
  }
}

// Tagged edges from their vertex pairs and tags (none: every tag 0); else what is wrong.
std::string read_tagged_edges(const RepeatedField<uint32_t>& pairs, const RepeatedField<int32_t>& tags,
                              std::string_view what, std::vector<TaggedEdge>& out) {
  if (std::string error = whole_elements(pairs.size(), 2, std::string(what) + "tagged_edges", "indices");
      !error.empty()) {
    return error;
  }
  const int count = pairs.size() / 2;
  if (!tags.empty() && tags.size() != count) {
    return std::string(what) + "tagged_edge_tags has " + std::to_string(tags.size()) + " values for " +
           std::to_string(count) + " tagged edges";
  }
  out.resize(static_cast<size_t>(count));
  for (int e = 0; e < count; ++e)
    out[static_cast<size_t>(e)] = {pairs[2 * e], pairs[2 * e + 1], tags.empty() ? 0 : tags[e]};
  return {};
}

// ---- Requests

// Proto counts are unsigned 32-bit; the core's are int. Values beyond int stay out of range for the core.
int to_int(uint32_t value) { return value > static_cast<uint32_t>(INT_MAX) ? INT_MAX : static_cast<int>(value); }

void add_fault(v1::FaultReport& report, v1::FaultKind kind, std::string message) {
  report.set_total(report.total() + 1);
  v1::Fault* fault = report.add_faults();
  fault->set_kind(kind);
  fault->set_index(-1);
  fault->set_message(std::move(message));
}

// A fault of the request's shape (FAULT_MALFORMED_REQUEST) when `error` says one; true if it did.
bool malformed(v1::FaultReport& report, std::string error) {
  if (error.empty()) return false;
  add_fault(report, v1::FAULT_MALFORMED_REQUEST, std::move(error));
  return true;
}

// `out` set from a proto enum value (unspecified: left as it is, the core's default); an unknown value is a
// FAULT_BAD_OPTION naming `what` and the values there are.
template <typename Enum, typename ProtoEnum>
void read_enum(ProtoEnum value, std::string_view what, Enum& out, v1::FaultReport& faults) {
  if (value == 0) return;
  if (const std::optional<Enum> core = from_proto_enum<Enum, ProtoEnum>(value)) {
    out = *core;
    return;
  }
  add_fault(faults, v1::FAULT_BAD_OPTION,
            std::string(what) + " has unknown value " + std::to_string(static_cast<int>(value)) + "; the " +
                std::string(option_title<Enum>()) + " is one of " + proto_enum_names_text<Enum, ProtoEnum>());
}

// `plane_z`: a planar mesh's z, written exactly for every vertex (3D only; the split's and smoothing's new vertices
// average z, which rounds); null: each vertex's own.
void append_coordinates(const std::vector<Point3>& vertices, int dimension, const double* plane_z,
                        google::protobuf::RepeatedField<double>& coordinates) {
  proto::append_points(vertices, dimension, coordinates);
  if (dimension == 3 && plane_z)
    for (int i = 2; i < coordinates.size(); i += 3) coordinates[i] = *plane_z;
}

void write_mesh(const TriMesh& mesh, int dimension, const double* plane_z, v1::Mesh& out) {
  out.set_dimension(static_cast<uint32_t>(dimension));
  append_coordinates(mesh.vertices, dimension, plane_z, *out.mutable_coordinates());
  proto::append_packed(mesh.triangles, *out.mutable_triangles());
  out.mutable_regions()->Add(mesh.regions.begin(), mesh.regions.end());
  append_tagged_edges(mesh.tagged_edges, *out.mutable_tagged_edges(), *out.mutable_tagged_edge_tags());
}
void write_mesh(const TriMesh& mesh, v1::Mesh& out) {
  // 2D unless some z is not 0: a surface, or a planar mesh off the plane z = 0, whose z comes back exactly.
  const bool in_xy_plane =
      std::all_of(mesh.vertices.begin(), mesh.vertices.end(), [](const Point3& p) { return p.z() == 0; });
  write_mesh(mesh, in_xy_plane ? 2 : 3, nullptr, out);
}

void read_mesh(const v1::Mesh& in, CoreRequest& out, v1::FaultReport& faults) {
  const uint32_t dimension = dimension_of(in.dimension());
  if (malformed(faults, read_coordinates(in.coordinates(), dimension, "mesh", out.mesh.vertices))) return;
  out.dimension = static_cast<int>(dimension);
  out.planar = dimension == 2 || is_planar(out.mesh.vertices);  // 2D: every z is 0
  out.plane_z = out.planar && !out.mesh.vertices.empty() ? out.mesh.vertices[0].z() : 0.0;
  if (malformed(faults, whole_elements(in.triangles_size(), 3, "mesh.triangles", "indices"))) return;
  proto::assign_packed(in.triangles(), out.mesh.triangles);
  out.mesh.regions.assign(in.regions().begin(), in.regions().end());
  malformed(faults, read_tagged_edges(in.tagged_edges(), in.tagged_edge_tags(), "mesh.", out.mesh.tagged_edges));
}

// (x, y) pairs; callers check the length first.
template <typename Values>
void append_xy(const std::vector<Point2>& points, Values& out) {
  out.Reserve(out.size() + 2 * static_cast<int>(points.size()));
  for (const Point2& p : points) {
    out.AddAlreadyReserved(p.x());
    out.AddAlreadyReserved(p.y());
  }
}

void write_field(const FieldOptions& in, double weight, v1::Field& out) {
  out.set_weight(weight);
  out.set_averaging(to_proto_enum<v1::Averaging>(in.averaging));
  out.set_max_grid_points_per_axis(static_cast<uint32_t>(in.max_grid_points_per_axis));
  switch (in.source) {
    case FieldSource::kBoundary:
      out.mutable_boundary();
      break;
    case FieldSource::kBoundaryIdw:
      out.mutable_boundary()->set_method(v1::BoundaryField::METHOD_IDW);
      break;
    case FieldSource::kBoundaryLaplace:
      out.mutable_boundary()->set_method(v1::BoundaryField::METHOD_LAPLACE);
      break;
    case FieldSource::kSamples: {
      v1::FieldSamples& samples = *out.mutable_samples();
      const bool space = !in.samples.z.empty();
      if (space) samples.set_dimension(3);
      for (size_t i = 0; i < in.samples.points.size(); ++i) {
        samples.add_points(in.samples.points[i].x());
        samples.add_points(in.samples.points[i].y());
        if (space) samples.add_points(in.samples.z[i][0]);
        samples.add_directions(in.samples.directions[i].x());
        samples.add_directions(in.samples.directions[i].y());
        if (space) samples.add_directions(in.samples.z[i][1]);
      }
      samples.set_max_samples_per_cell(static_cast<uint32_t>(in.max_samples_per_cell));
      break;
    }
    case FieldSource::kGrid: {
      v1::FieldGrid& grid = *out.mutable_grid();
      grid.set_origin_x(in.grid.spec.origin.x());
      grid.set_origin_y(in.grid.spec.origin.y());
      grid.set_spacing_x(in.grid.spec.spacing.x());
      grid.set_spacing_y(in.grid.spec.spacing.y());
      grid.set_nx(static_cast<uint32_t>(in.grid.spec.nx));
      grid.set_ny(static_cast<uint32_t>(in.grid.spec.ny));
      append_xy(in.grid.directions, *grid.mutable_directions());
      break;
    }
    case FieldSource::kAttached: {
      v1::AttachedField& attached = *out.mutable_attached();
      attached.set_location(to_proto_enum<v1::AttachedField::Location>(in.attached.at));
      attached.set_kind(to_proto_enum<v1::AttachedField::Kind>(in.attached.kind));
      attached.set_components(static_cast<uint32_t>(in.attached.components));
      attached.mutable_values()->Add(in.attached.values.begin(), in.attached.values.end());
      attached.set_name(in.attached.name);
      break;
    }
    case FieldSource::kDirection: {
      v1::UniformField& uniform = *out.mutable_uniform();
      uniform.set_x(in.direction.x());
      uniform.set_y(in.direction.y());
      uniform.set_z(in.direction.z());
      break;
    }
  }
}

void read_samples(const v1::FieldSamples& in, FieldOptions& out, v1::FaultReport& faults) {
  const uint32_t dimension = dimension_of(in.dimension());
  if (dimension != 2 && dimension != 3) {
    malformed(faults, "field.samples.dimension is " + std::to_string(in.dimension()) + "; expected 2 or 3");
    return;
  }
  if (in.points_size() % dimension != 0 || in.directions_size() != in.points_size()) {
    malformed(faults, "field.samples has " + std::to_string(in.points_size()) + " point values and " +
                          std::to_string(in.directions_size()) + " direction values; expected the same multiple of " +
                          std::to_string(dimension));
    return;
  }
  const int n = in.points_size() / static_cast<int>(dimension);
  for (int k = 0; k < n; ++k) {
    const int at = k * static_cast<int>(dimension);
    out.samples.points.emplace_back(in.points(at), in.points(at + 1));
    out.samples.directions.emplace_back(in.directions(at), in.directions(at + 1));
    if (dimension == 3) out.samples.z.push_back({in.points(at + 2), in.directions(at + 2)});
  }
  out.max_samples_per_cell = to_int(in.max_samples_per_cell());
}

void read_grid(const v1::FieldGrid& in, FieldOptions& out, v1::FaultReport& faults) {
  const uint64_t expected = 2ull * in.nx() * in.ny();
  if (static_cast<uint64_t>(in.directions_size()) != expected) {
    malformed(faults, "field.grid has " + std::to_string(in.directions_size()) + " direction values; " +
                          std::to_string(in.nx()) + "×" + std::to_string(in.ny()) + " points need " +
                          std::to_string(expected));
    return;
  }
  out.grid.spec.origin = Point2(in.origin_x(), in.origin_y());
  out.grid.spec.spacing = Point2(in.spacing_x(), in.spacing_y());
  out.grid.spec.nx = to_int(in.nx());
  out.grid.spec.ny = to_int(in.ny());
  out.grid.directions.resize(static_cast<size_t>(in.directions_size() / 2));
  for (size_t i = 0; i < out.grid.directions.size(); ++i) {
    out.grid.directions[i] = Point2(in.directions(static_cast<int>(2 * i)), in.directions(static_cast<int>(2 * i + 1)));
  }
}

void read_field(const v1::Field& in, FieldOptions& out, v1::FaultReport& faults) {
  read_enum(in.averaging(), "field.averaging", out.averaging, faults);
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
          add_fault(faults, v1::FAULT_BAD_OPTION,
                    "field.boundary.method has unknown value " + std::to_string(in.boundary().method()) +
                        "; expected METHOD_IDW or METHOD_LAPLACE");
      }
      break;
    case v1::Field::kSamples:
      out.source = FieldSource::kSamples;
      read_samples(in.samples(), out, faults);
      break;
    case v1::Field::kGrid:
      out.source = FieldSource::kGrid;
      read_grid(in.grid(), out, faults);
      break;
    case v1::Field::kAttached: {
      const v1::AttachedField& attached = in.attached();
      out.source = FieldSource::kAttached;
      read_enum(attached.location(), "field.attached.location", out.attached.at, faults);
      read_enum(attached.kind(), "field.attached.kind", out.attached.kind, faults);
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

void write_options(const ConvertOptions& in, v1::Options& out) {
  out.set_pairing(to_proto_enum<v1::PairingStrategy>(in.pairing));
  out.set_all_quad(in.all_quad);
  out.set_repair_max_path_cost(in.repair_max_path_cost);
  out.set_max_dihedral_deg(in.max_dihedral_deg);
  out.set_smoothing_iterations(static_cast<uint32_t>(in.smoothing_iterations));
  out.set_smoothing(to_proto_enum<v1::SmoothingMethod>(in.smoothing));
  out.set_retriangulate(to_proto_enum<v1::Retriangulation>(in.retriangulate));
}

void read_options(const v1::Options& in, ConvertOptions& out, v1::FaultReport& faults) {
  read_enum(in.pairing(), "options.pairing", out.pairing, faults);
  read_enum(in.smoothing(), "options.smoothing", out.smoothing, faults);
  read_enum(in.retriangulate(), "options.retriangulate", out.retriangulate, faults);
  out.all_quad = in.all_quad();
  out.smoothing_iterations = to_int(in.smoothing_iterations());
  if (in.repair_max_path_cost() != 0) out.repair_max_path_cost = in.repair_max_path_cost();  // 0: the default
  if (in.has_max_dihedral_deg()) out.max_dihedral_deg = in.max_dihedral_deg();
}

}  // namespace

v1::ConvertRequest to_proto(const TriMesh& mesh, const ConvertOptions& options) {
  v1::ConvertRequest request;
  write_mesh(mesh, *request.mutable_mesh());
  write_field(options.field, options.weight, *request.mutable_field());
  write_options(options, *request.mutable_options());
  return request;
}

void from_proto(const v1::ConvertRequest& request, CoreRequest& out, v1::FaultReport& faults) {
  out = {};
  read_mesh(request.mesh(), out, faults);
  read_field(request.field(), out.options.field, faults);
  if (request.field().has_weight()) out.options.weight = request.field().weight();
  read_options(request.options(), out.options, faults);
}

// ---- Responses

void to_proto(const Metrics& m, v1::Metrics& out) {
  out.set_quads(m.quads);
  out.set_triangles(m.triangles);
  out.set_vertices(m.vertices);
  out.set_mean_e_g(m.mean_e_g);
  out.set_mean_e_d(m.mean_e_d);
  out.set_e_t(m.e_t);
  out.set_e_t_interior(m.e_t_interior);
  out.set_max_e_g(m.max_e_g);
  out.set_max_warp_deg(m.max_warp_deg);
  out.set_max_aspect_ratio(m.max_aspect_ratio);
  out.set_min_scaled_jacobian(m.min_scaled_jacobian);
  out.set_inverted_elements(m.inverted_elements);
  out.set_unmeasured_elements(m.unmeasured_elements);
}

Metrics from_proto(const v1::Metrics& m) {
  Metrics out;
  out.quads = m.quads();
  out.triangles = m.triangles();
  out.vertices = m.vertices();
  out.mean_e_g = m.mean_e_g();
  out.mean_e_d = m.mean_e_d();
  out.e_t = m.e_t();
  out.e_t_interior = m.e_t_interior();
  out.max_e_g = m.max_e_g();
  out.max_warp_deg = m.max_warp_deg();
  out.max_aspect_ratio = m.max_aspect_ratio();
  out.min_scaled_jacobian = m.min_scaled_jacobian();
  out.inverted_elements = m.inverted_elements();
  out.unmeasured_elements = m.unmeasured_elements();
  return out;
}

void to_proto(const ConvertResult& result, const CoreRequest& request, v1::ConvertResponse& response) {
  const QuadMesh& mesh = result.mesh;
  const double* plane_z = request.planar ? &request.plane_z : nullptr;
  response.set_dimension(static_cast<uint32_t>(request.dimension));
  append_coordinates(mesh.vertices, request.dimension, plane_z, *response.mutable_coordinates());
  proto::append_packed(mesh.quads, *response.mutable_quads());
  proto::append_packed(mesh.triangles, *response.mutable_triangles());
  proto::append_packed(mesh.quad_sources, *response.mutable_quad_sources());
  response.mutable_triangle_sources()->Add(mesh.triangle_sources.begin(), mesh.triangle_sources.end());
  response.mutable_quad_regions()->Add(mesh.quad_regions.begin(), mesh.quad_regions.end());
  response.mutable_triangle_regions()->Add(mesh.triangle_regions.begin(), mesh.triangle_regions.end());
  append_tagged_edges(mesh.tagged_edges, *response.mutable_tagged_edges(), *response.mutable_tagged_edge_tags());
  to_proto(result.metrics, *response.mutable_metrics());
  for (size_t s = 0; s < kStageCount; ++s) {
    v1::StageTiming* timing = response.add_stage_timings();
    timing->set_stage(std::string(stage_name(static_cast<Stage>(s))));
    timing->set_ms(result.stage_ms[s]);
  }
  response.set_total_ms(result.total_ms);
  for (const std::string& warning : result.warnings) response.add_warnings(warning);
  if (!result.retriangulated.triangles.empty()) {
    v1::Retriangulated& retriangulated = *response.mutable_retriangulated();
    retriangulated.set_edges_flipped(result.retriangulation.edges_flipped);
    retriangulated.set_vertices_added(result.retriangulation.vertices_added);
    write_mesh(result.retriangulated, request.dimension, plane_z, *retriangulated.mutable_mesh());
  }
}

Status from_proto(const v1::ConvertResponse& response, ConvertResult& out) {
  out = {};
  QuadMesh& mesh = out.mesh;
  const auto malformed_response = [](const std::string& error) {
    return Status(StatusCode::kInvalidArgument, "the server's response is malformed: " + error);
  };
  std::string error =
      read_coordinates(response.coordinates(), dimension_of(response.dimension()), "response", mesh.vertices);
  if (error.empty()) error = whole_elements(response.quads_size(), 4, "quads", "indices");
  if (error.empty()) error = whole_elements(response.triangles_size(), 3, "triangles", "indices");
  const int quads = response.quads_size() / 4, triangles = response.triangles_size() / 3;
  // "" when an array has `have` values for `elements` elements that need `per` each (`optional`: or none at all).
  const auto per_element = [&](std::string_view what, int have, int elements, int per, std::string_view unit,
                               bool optional) -> std::string {
    if (!error.empty() || have == elements * per || (optional && have == 0)) return error;
    return std::string(what) + " has " + std::to_string(have) + " values for " + std::to_string(elements) + " " +
           std::string(unit);
  };
  error = per_element("quad_sources", response.quad_sources_size(), quads, 2, "quads", false);
  error = per_element("triangle_sources", response.triangle_sources_size(), triangles, 1, "triangles", false);
  error = per_element("quad_regions", response.quad_regions_size(), quads, 1, "quads", true);
  error = per_element("triangle_regions", response.triangle_regions_size(), triangles, 1, "triangles", true);
  if (error.empty())
    error = read_tagged_edges(response.tagged_edges(), response.tagged_edge_tags(), "", mesh.tagged_edges);
  const size_t vertex_count = mesh.vertices.size();
  const auto out_of_range = [](const RepeatedField<uint32_t>& indices, size_t count) {
    return std::any_of(indices.begin(), indices.end(), [&](uint32_t v) { return v >= count; });
  };
  if (error.empty()) {
    if (out_of_range(response.quads(), vertex_count))
      error = "a quad's vertex index is out of range";
    else if (out_of_range(response.triangles(), vertex_count))
      error = "a triangle's vertex index is out of range";
    else if (out_of_range(response.tagged_edges(), vertex_count))
      error = "a tagged edge's vertex index is out of range";
  }
  CoreRequest retriangulated;
  if (error.empty() && response.has_retriangulated()) {
    v1::FaultReport faults;
    read_mesh(response.retriangulated().mesh(), retriangulated, faults);
    const size_t count = retriangulated.mesh.vertices.size();
    if (faults.faults_size() > 0)
      error = "retriangulated." + faults.faults(0).message();
    else if (out_of_range(response.retriangulated().mesh().triangles(), count))
      error = "a retriangulated triangle's vertex index is out of range";
  }
  if (!error.empty()) {
    out = {};
    return malformed_response(error);
  }
  out.retriangulated = std::move(retriangulated.mesh);
  out.retriangulation.edges_flipped = response.retriangulated().edges_flipped();
  out.retriangulation.vertices_added = response.retriangulated().vertices_added();
  proto::assign_packed(response.quads(), mesh.quads);
  proto::assign_packed(response.quad_sources(), mesh.quad_sources);
  proto::assign_packed(response.triangles(), mesh.triangles);
  mesh.triangle_sources.assign(response.triangle_sources().begin(), response.triangle_sources().end());
  mesh.quad_regions.assign(response.quad_regions().begin(), response.quad_regions().end());
  mesh.triangle_regions.assign(response.triangle_regions().begin(), response.triangle_regions().end());

  out.metrics = from_proto(response.metrics());
  for (const v1::StageTiming& timing : response.stage_timings()) {
    for (size_t s = 0; s < kStageCount; ++s)
      if (stage_name(static_cast<Stage>(s)) == timing.stage()) out.stage_ms[s] = timing.ms();
  }
  out.total_ms = response.total_ms();
  out.warnings.assign(response.warnings().begin(), response.warnings().end());
  return Status::ok();
}

}  // namespace quadify::wire
