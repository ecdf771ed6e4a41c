#include "conversion.hpp"

#include <chrono>
#include <cstdio>

#include "quadify/mesh_io.hpp"
#include "quadify/option_names.hpp"
#include "rpc.hpp"

namespace quadify::client {

// The names were checked against the same tables when the command line was parsed (main.cpp).
Averaging averaging_of(const std::string& name) { return parse_option<Averaging>(name).value_or(Averaging::kCross); }

Outcome check_output_path(const std::filesystem::path& output, bool binary) {
  const auto format = io::format_from_path(output);
  if (!format ||
      (*format != io::MeshFormat::kMsh && *format != io::MeshFormat::kVtk && *format != io::MeshFormat::kObj)) {
    return {kExitUsage, "-o " + output.string() + ": the output must end in .msh, .vtk or .obj"};
  }
  if (binary && *format == io::MeshFormat::kObj) {
    return {kExitUsage, "-o " + output.string() + ": --binary writes .msh or .vtk; .obj has no binary form"};
  }
  return {};
}

Outcome parse_field(const std::string& text, FieldSpec& spec) {
  std::string error;
  auto parsed = parse_field_spec(text, error);
  if (!parsed) return {kExitUsage, "--field: " + error};
  spec = *parsed;
  return {};
}

Outcome read_input(const std::filesystem::path& path, TriMesh& mesh, std::vector<std::string>& notes,
                   std::vector<io::DataArray>* arrays) {
  io::ReadResult input = io::read_mesh(path);
  if (!input.ok) return {kExitBadInput, input.error};
  notes.insert(notes.end(), input.notes.begin(), input.notes.end());
  if (arrays) *arrays = std::move(input.data_arrays);
  std::string error;
  if (!io::to_tri_mesh(input.mesh, mesh, error)) return {kExitBadInput, path.string() + ": " + error};
  return {};
}

Outcome make_attached_field(const AttachedSpec& spec, const std::string& field_file, Averaging averaging,
                            size_t vertex_count, size_t triangle_count, const std::vector<io::DataArray>& input_arrays,
                            FieldOptions& field) {
  field = {};
  field.source = FieldSource::kAttached;
  field.averaging = averaging;
  std::string file = "the input";
  io::ReadResult other;
  const std::vector<io::DataArray>* arrays = &input_arrays;
  if (!field_file.empty()) {
    file = field_file;
    other = io::read_mesh(field_file);
    if (!other.ok) return {kExitBadInput, "--field-file: " + other.error};
    // Rows are per vertex or per triangle: the counts of the array's kind must be the input's.
    const size_t vertices = other.mesh.vertices.size(), triangles = other.mesh.triangles.size();
    const bool per_triangle = spec.location == io::DataLocation::kTriangle;
    if (vertices != vertex_count || (per_triangle && triangles != triangle_count)) {
      return {kExitBadInput, "--field-file " + file + " has " + std::to_string(vertices) + " vertices" +
                                 (per_triangle ? " and " + std::to_string(triangles) + " triangles" : "") +
                                 ", the input " + std::to_string(vertex_count) +
                                 (per_triangle ? " and " + std::to_string(triangle_count) : "") +
                                 ": it must be the same mesh"};
    }
    arrays = &other.data_arrays;
  }
  const Status status = attached_from_arrays(*arrays, spec, file, vertex_count, triangle_count, field.attached);
  if (!status.is_ok())
    return {kExitBadInput, "--field: " + (status.faults().empty() ? status.message() : status.faults()[0].message)};
  return {};
}

Outcome make_options(const ConvertSettings& settings, const FieldSpec& spec, const TriMesh& mesh,
                     ConvertOptions& options, std::vector<std::string>& warnings,
                     const std::vector<io::DataArray>& input_arrays) {
  options = {};
  options.weight = settings.weight;
  options.pairing = parse_option<PairingStrategy>(settings.pairing).value_or(kDefaultPairing);
  if (settings.repair_max_cost > 0) options.repair_max_path_cost = settings.repair_max_cost;
  options.max_dihedral_deg = settings.max_dihedral;
  options.all_quad = settings.all_quad;
  options.smoothing_iterations = settings.smooth;
  options.smoothing = parse_option<SmoothingMethod>(settings.smoothing).value_or(SmoothingMethod::kGuarded);
  options.retriangulate = parse_option<Retriangulation>(settings.retriangulate).value_or(Retriangulation::kNone);
  std::string error;
  if (spec.kind == FieldKind::kAttached) {
    return make_attached_field(spec.attached, settings.field_file, averaging_of(settings.averaging),
                               mesh.vertices.size(), mesh.triangles.size(), input_arrays, options.field);
  }
  if (!settings.field_file.empty()) return {kExitUsage, "--field-file needs --field point-data:NAME or cell-data:NAME"};
  if (!make_field_options(spec, mesh, averaging_of(settings.averaging), options.field, warnings, error)) {
    return {kExitBadInput, error};
  }
  return {};
}

void set_timeout(grpc::ClientContext& context, double seconds) {
  if (seconds <= 0) return;
  context.set_deadline(
      std::chrono::system_clock::now() +
      std::chrono::duration_cast<std::chrono::system_clock::duration>(std::chrono::duration<double>(seconds)));
}

Outcome check_request_size(size_t bytes, uint64_t triangles, size_t limit) {
  if (bytes <= limit) return {};
  char size[32];
  std::snprintf(size, sizeof size, "%.2f GiB", static_cast<double>(bytes) / (1u << 30));
  return {kExitBadInput, "the request for " + std::to_string(triangles) + " triangles would be " + size +
                             ", and a gRPC message must stay under 2 GiB (about 100 million triangles): split the "
                             "mesh and convert the parts"};
}

Outcome call_convert(const Connection& connection, v1::MeshConverter::StubInterface& stub,
                     const v1::ConvertRequest& request, const ConvertSettings& settings,
                     v1::ConvertResponse& response) {
  const uint64_t triangles = static_cast<uint64_t>(request.mesh().triangles_size()) / 3;
  if (Outcome too_large = check_request_size(request.ByteSizeLong(), triangles); !too_large.ok()) {
    return too_large;
  }
  grpc::ClientContext context;
  set_timeout(context, settings.timeout_seconds);
  connection.prepare(context);
  const grpc::Status status = stub.Convert(&context, request, &response);
  if (!status.ok()) return rpc_failure(status, settings.connection.server);
  if (response.has_faults()) return {kExitBadInput, describe_faults(response.faults(), true)};
  return {};
}

Outcome decode_response(const v1::ConvertResponse& response, QuadMesh& mesh, Report& report, TriMesh* retriangulated) {
  ConvertResult result;
  if (const Status read = wire::from_proto(response, result); !read.is_ok()) return {kExitFailure, read.message()};
  mesh = std::move(result.mesh);
  report = report_of(result);
  if (retriangulated) *retriangulated = std::move(result.retriangulated);
  return {};
}

Outcome write_output(const std::filesystem::path& output, const QuadMesh& mesh, bool binary) {
  if (std::string error = io::write_mesh(output, mesh, {.binary = binary}); !error.empty()) {
    return {kExitFailure, std::move(error)};
  }
  return {};
}

std::string describe_faults(const v1::FaultReport& faults, bool complete) {
  std::string message = "the server rejected the input (" + std::to_string(faults.total()) +
                        (faults.total() == 1 ? " fault" : " faults") + "):";
  for (const v1::Fault& fault : faults.faults()) message += "\n  " + describe(fault);
  if (faults.total() > static_cast<uint64_t>(faults.faults_size())) {
    message += "\n  … and " + std::to_string(faults.total() - static_cast<uint64_t>(faults.faults_size())) + " more";
    if (!complete) message += " (--all-faults lists them all)";
  }
  return message;
}

Outcome rpc_failure(const grpc::Status& status, const std::string& server) {
  switch (status.error_code()) {
    case grpc::StatusCode::INVALID_ARGUMENT: {
      v1::FaultReport faults;
      if (!faults_of(status, faults))
        return {kExitBadInput, "the server rejected the input: " + status.error_message()};
      return {kExitBadInput, describe_faults(faults, false)};
    }
    case grpc::StatusCode::RESOURCE_EXHAUSTED:
      if (status.error_message().rfind("server busy", 0) == 0) return {kExitUnreachable, status.error_message()};
      if (status.error_message().find("larger than max") != std::string::npos) {
        return {kExitBadInput, "the input is too large for the server: " + status.error_message() +
                                   " bytes (the server's --max-message-mb)"};
      }
      if (status.error_message().rfind("the response", 0) == 0) return {kExitBadInput, status.error_message()};
      return {kExitBadInput, "the input is too large for the server: " + status.error_message()};
    case grpc::StatusCode::UNAUTHENTICATED:
      return {kExitFailure, "the server at " + server + " refused the call: " + status.error_message() +
                                " (give --token-file FILE or $QUADIFY_TOKEN)"};
    case grpc::StatusCode::UNIMPLEMENTED:
      return {kExitUsage, "not supported by the server: " + status.error_message()};
    case grpc::StatusCode::UNAVAILABLE:
      return {kExitUnreachable, "cannot reach the server at " + server + ": " + status.error_message()};
    case grpc::StatusCode::DEADLINE_EXCEEDED:
      return {kExitUnreachable, "timed out waiting for the server at " + server};
    case grpc::StatusCode::CANCELLED:
      return {kExitUnreachable, "the call was cancelled: " + status.error_message()};
    default:
      return {kExitFailure, "the server failed (" + std::to_string(static_cast<int>(status.error_code())) +
                                "): " + status.error_message()};
  }
}

}  // namespace quadify::client
