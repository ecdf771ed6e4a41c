#include "commands.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>

#include "field_spec.hpp"
#include "grpc/health/v1/health.grpc.pb.h"
#include "quadify/mesh_io.hpp"
#include "quadify/v1/quadify.grpc.pb.h"
#include "report.hpp"
#include "rpc.hpp"
#include "svg.hpp"

namespace quadify::client {
namespace {

// Milliseconds since the previous lap (or construction).
class Stopwatch {
 public:
  double lap() {
    const auto now = std::chrono::steady_clock::now();
    const double ms = std::chrono::duration<double, std::milli>(now - last_).count();
    last_ = now;
    return ms;
  }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

void set_timeout(grpc::ClientContext& context, double seconds) {
  if (seconds <= 0) return;
  context.set_deadline(
      std::chrono::system_clock::now() +
      std::chrono::duration_cast<std::chrono::system_clock::duration>(std::chrono::duration<double>(seconds)));
}

// Prints the faults the server found in the input; returns the exit code for it.
int report_faults(const v1::FaultReport& faults, bool complete) {
  std::cerr << "quadify: the server rejected the input (" << faults.total()
            << (faults.total() == 1 ? " fault" : " faults") << "):\n";
  for (const v1::Fault& fault : faults.faults()) std::cerr << "  " << describe(fault) << "\n";
  if (faults.total() > static_cast<uint64_t>(faults.faults_size())) {
    std::cerr << "  … and " << faults.total() - static_cast<uint64_t>(faults.faults_size()) << " more"
              << (complete ? "" : " (--all-faults lists up to 100)") << "\n";
  }
  return kExitBadInput;
}

// Prints why a call failed and returns the exit code for it.
int report_rpc_failure(const grpc::Status& status, const std::string& server) {
  switch (status.error_code()) {
    case grpc::StatusCode::INVALID_ARGUMENT: {
      v1::FaultReport faults;
      if (faults_of(status, faults)) {
        report_faults(faults, false);
      } else {
        std::cerr << "quadify: the server rejected the input: " << status.error_message() << "\n";
      }
      return kExitBadInput;
    }
    case grpc::StatusCode::RESOURCE_EXHAUSTED:
      if (status.error_message().rfind("server busy", 0) == 0) {
        std::cerr << "quadify: " << status.error_message() << "\n";
        return kExitUnreachable;
      }
      std::cerr << "quadify: the input is too large for the server: " << status.error_message() << "\n";
      return kExitBadInput;
    case grpc::StatusCode::UNIMPLEMENTED:
      std::cerr << "quadify: not supported by the server: " << status.error_message() << "\n";
      return kExitUsage;
    case grpc::StatusCode::UNAUTHENTICATED:
      std::cerr << "quadify: the server at " << server << " refused the call: " << status.error_message()
                << " (give --token-file FILE or $QUADIFY_TOKEN)\n";
      return kExitFailure;
    case grpc::StatusCode::UNAVAILABLE:
      std::cerr << "quadify: cannot reach the server at " << server << ": " << status.error_message() << "\n";
      return kExitUnreachable;
    case grpc::StatusCode::DEADLINE_EXCEEDED:
      std::cerr << "quadify: timed out waiting for the server at " << server << "\n";
      return kExitUnreachable;
    case grpc::StatusCode::CANCELLED:
      std::cerr << "quadify: the call was cancelled: " << status.error_message() << "\n";
      return kExitUnreachable;
    default:
      std::cerr << "quadify: the server failed (" << static_cast<int>(status.error_code())
                << "): " << status.error_message() << "\n";
      return kExitFailure;
  }
}

std::optional<FieldSpec> field_spec_or_complain(const std::string& text) {
  std::string error;
  auto spec = parse_field_spec(text, error);
  if (!spec) std::cerr << "quadify: --field: " << error << "\n";
  return spec;
}

Averaging averaging_of(const std::string& name) { return name == "paper" ? Averaging::kPaper : Averaging::kCross; }

// Reads a mesh file; prints the error and returns false on failure.
bool read_or_complain(const std::string& path, io::ReadResult& result) {
  result = io::read_mesh(path);
  if (!result.ok) {
    std::cerr << "quadify: " << result.error << "\n";
    return false;
  }
  for (const std::string& note : result.notes) std::cerr << "quadify: note: " << path << ": " << note << "\n";
  return true;
}

}  // namespace

int run_convert(const ConvertArgs& args) {
  const auto output_format = io::format_from_path(args.output);
  if (!output_format || (*output_format != io::MeshFormat::kMsh && *output_format != io::MeshFormat::kVtk &&
                         *output_format != io::MeshFormat::kObj)) {
    std::cerr << "quadify: -o " << args.output << ": the output must end in .msh, .vtk or .obj\n";
    return kExitUsage;
  }
  const auto spec = field_spec_or_complain(args.field);
  if (!spec) return kExitUsage;

  Stopwatch clock;
  io::ReadResult input;
  if (!read_or_complain(args.input, input)) return kExitBadInput;
  TriMesh mesh;
  std::string error;
  if (!io::to_tri_mesh(input.mesh, mesh, error)) {
    std::cerr << "quadify: " << args.input << ": " << error << "\n";
    return kExitBadInput;
  }

  std::vector<std::pair<std::string, double>> client_ms;
  client_ms.emplace_back("read", clock.lap());
  ConvertOptions options;
  options.weight = args.weight;
  options.pairing = args.pairing == "repair"    ? PairingStrategy::kRepair
                    : args.pairing == "optimal" ? PairingStrategy::kOptimal
                                                : PairingStrategy::kGreedy;
  if (args.repair_max_cost > 0) options.repair_max_path_cost = args.repair_max_cost;
  options.all_quad = args.all_quad;
  options.smoothing_iterations = args.smooth;
  options.smoothing = args.smoothing == "laplacian" ? SmoothingMethod::kLaplacian : SmoothingMethod::kGuarded;
  std::vector<std::string> notes;
  if (!make_field_options(*spec, mesh, averaging_of(args.averaging), options.field, notes, error)) {
    std::cerr << "quadify: " << error << "\n";
    return kExitBadInput;
  }
  for (const std::string& note : notes) std::cerr << "quadify: warning: " << note << "\n";

  client_ms.emplace_back("field", clock.lap());
  v1::ConvertRequest request = make_request(mesh, options);
  request.set_faults_in_response(args.all_faults);
  client_ms.emplace_back("request", clock.lap());
  // Connect first (bounded by the timeout, at most 5 s here), so that "rpc" times the call alone; a failed
  // connection is reported by the call itself.
  const auto connection = connect(args.connection, error);
  if (!connection) {
    std::cerr << "quadify: " << error << "\n";
    return kExitUsage;
  }
  const auto& channel = connection->channel;
  const double connect_s = args.timeout_seconds > 0 ? std::min(args.timeout_seconds, 5.0) : 5.0;
  channel->WaitForConnected(
      std::chrono::system_clock::now() +
      std::chrono::duration_cast<std::chrono::system_clock::duration>(std::chrono::duration<double>(connect_s)));
  client_ms.emplace_back("connect", clock.lap());
  auto stub = v1::MeshConverter::NewStub(channel);
  grpc::ClientContext context;
  set_timeout(context, args.timeout_seconds);
  connection->prepare(context);
  v1::ConvertResponse response;
  const grpc::Status status = stub->Convert(&context, request, &response);
  if (!status.ok()) return report_rpc_failure(status, args.connection.server);
  if (response.has_faults()) return report_faults(response.faults(), true);
  client_ms.emplace_back("rpc", clock.lap());

  QuadMesh result;
  Report report;
  if (!read_response(response, result, report, error)) {
    std::cerr << "quadify: " << error << "\n";
    return kExitFailure;
  }
  client_ms.emplace_back("response", clock.lap());
  for (const std::string& warning : report.warnings) std::cerr << "quadify: warning: " << warning << "\n";
  if (const std::string write_error = io::write_mesh(args.output, result); !write_error.empty()) {
    std::cerr << "quadify: " << write_error << "\n";
    return kExitFailure;
  }
  client_ms.emplace_back("write", clock.lap());
  report.client_ms = std::move(client_ms);
  if (!args.metrics_json.empty()) {
    if (const std::string json_error = write_json(args.metrics_json, to_json(report)); !json_error.empty()) {
      std::cerr << "quadify: " << json_error << "\n";
      return kExitFailure;
    }
  }
  if (!args.svg.empty()) {
    SvgOptions svg;
    svg.title = std::filesystem::path(args.input).filename().string() + "\nfield " + args.field;
    const DirectionField field = build_field(mesh, options.field);
    if (const std::string svg_error = write_svg(args.svg, result, field, report.metrics, svg); !svg_error.empty()) {
      std::cerr << "quadify: " << svg_error << "\n";
      return kExitFailure;
    }
  }
  std::cout << summary_line(report) << std::endl;
  return kExitOk;
}

int run_metrics(const MetricsArgs& args) {
  const auto spec = field_spec_or_complain(args.field);
  if (!spec) return kExitUsage;
  io::ReadResult input;
  if (!read_or_complain(args.mesh, input)) return kExitBadInput;
  if (input.mesh.quads.empty() && input.mesh.triangles.empty()) {
    std::cerr << "quadify: " << args.mesh << ": the mesh has no elements\n";
    return kExitBadInput;
  }
  // Every finite coordinate reads, but a mesh wider than the largest double cannot be measured: the fields' grids
  // and the scores subtract coordinates. Said here rather than measured as NaN or left to a grid of infinite cells.
  Point lo = Point::Constant(INFINITY), hi = Point::Constant(-INFINITY);
  for (const Point& p : input.mesh.vertices) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  if (!(hi - lo).allFinite()) {
    std::cerr << "quadify: " << args.mesh << ": the coordinates span more than a double can hold (from (" << lo.x()
              << ", " << lo.y() << ") to (" << hi.x() << ", " << hi.y() << ")); scale the mesh down\n";
    return kExitBadInput;
  }
  const auto start = std::chrono::steady_clock::now();
  DirectionField field;
  std::string error;
  Report report;
  if (!build_field_for_mesh(input.mesh, *spec, averaging_of(args.averaging), field, error, &report.warnings)) {
    std::cerr << "quadify: " << error << "\n";
    return kExitBadInput;
  }
  report.metrics = compute_metrics(input.mesh, field);
  report.total_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  report.timings_ms.emplace_back("metrics", report.total_ms);
  if (const size_t unmeasured = report.metrics.unmeasured_elements; unmeasured > 0) {
    report.warnings.push_back(std::to_string(unmeasured) + " of " +
                              std::to_string(report.metrics.quads + report.metrics.triangles) +
                              " elements could not be measured (a score is not a number: coordinates too far apart "
                              "for double precision?); the figures leave them out");
  }
  for (const std::string& warning : report.warnings) std::cerr << "quadify: warning: " << warning << "\n";
  if (!args.metrics_json.empty()) {
    if (const std::string json_error = write_json(args.metrics_json, to_json(report)); !json_error.empty()) {
      std::cerr << "quadify: " << json_error << "\n";
      return kExitFailure;
    }
  }
  std::cout << summary_line(report) << std::endl;
  return kExitOk;
}

int run_health(const HealthArgs& args) {
  std::string error;
  const auto connection = connect(args.connection, error);
  if (!connection) {
    std::cerr << "quadify: " << error << "\n";
    return kExitUsage;
  }
  auto stub = grpc::health::v1::Health::NewStub(connection->channel);
  grpc::ClientContext context;
  set_timeout(context, args.timeout_seconds);
  connection->prepare(context);
  grpc::health::v1::HealthCheckRequest request;
  grpc::health::v1::HealthCheckResponse response;
  const grpc::Status status = stub->Check(&context, request, &response);
  if (!status.ok()) return report_rpc_failure(status, args.connection.server);
  const std::string name = grpc::health::v1::HealthCheckResponse::ServingStatus_Name(response.status());
  std::cout << name << std::endl;
  return response.status() == grpc::health::v1::HealthCheckResponse::SERVING ? kExitOk : kExitFailure;
}

}  // namespace quadify::client
