#include "commands.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>

#include "conversion.hpp"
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

// Prints a failed step's message; returns its exit code.
int complain(const Outcome& outcome) {
  std::cerr << "quadify: " << outcome.message << "\n";
  return outcome.exit_code;
}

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
  if (Outcome checked = check_output_path(args.output, args.binary); !checked.ok()) return complain(checked);
  if (!args.retriangulated.empty()) {
    if (args.retriangulate == "none")
      return complain({kExitUsage, "--write-retriangulated needs --retriangulate flip or remesh"});
    if (Outcome checked = check_output_path(args.retriangulated, args.binary); !checked.ok()) return complain(checked);
  }
  FieldSpec spec;
  if (Outcome parsed = parse_field(args.field, spec); !parsed.ok()) return complain(parsed);

  Stopwatch clock;
  TriMesh mesh;
  std::vector<std::string> notes;
  std::vector<io::DataArray> arrays;
  const Outcome read = read_input(args.input, mesh, notes, &arrays);
  for (const std::string& note : notes) std::cerr << "quadify: note: " << args.input << ": " << note << "\n";
  if (!read.ok()) return complain(read);

  std::vector<std::pair<std::string, double>> client_ms;
  client_ms.emplace_back("read", clock.lap());
  ConvertOptions options;
  std::vector<std::string> warnings;
  if (Outcome made = make_options(args, spec, mesh, options, warnings, arrays); !made.ok()) return complain(made);
  for (const std::string& warning : warnings) std::cerr << "quadify: warning: " << warning << "\n";

  client_ms.emplace_back("field", clock.lap());
  v1::ConvertRequest request = wire::to_proto(mesh, options);
  request.set_faults_in_response(args.all_faults);
  client_ms.emplace_back("request", clock.lap());
  // Connect first (bounded by the timeout, at most 5 s here), so that "rpc" times the call alone; a failed
  // connection is reported by the call itself.
  std::string error;
  const auto connection = connect(with_environment(args.connection), error);
  if (!connection) return complain({kExitUsage, error});
  const auto& channel = connection->channel;
  const double connect_s = args.timeout_seconds > 0 ? std::min(args.timeout_seconds, 5.0) : 5.0;
  wait_connected(*channel,
                 std::chrono::system_clock::now() + std::chrono::duration_cast<std::chrono::system_clock::duration>(
                                                        std::chrono::duration<double>(connect_s)));
  client_ms.emplace_back("connect", clock.lap());
  auto stub = v1::MeshConverter::NewStub(channel);
  v1::ConvertResponse response;
  if (Outcome called = call_convert(*connection, *stub, request, args, response); !called.ok()) return complain(called);
  client_ms.emplace_back("rpc", clock.lap());

  QuadMesh result;
  Report report;
  TriMesh retriangulated;
  if (Outcome decoded = decode_response(response, result, report, &retriangulated); !decoded.ok())
    return complain(decoded);
  if (options.retriangulate != Retriangulation::kNone) report.retriangulate = args.retriangulate;
  client_ms.emplace_back("response", clock.lap());
  for (const std::string& warning : report.warnings) std::cerr << "quadify: warning: " << warning << "\n";
  if (Outcome written = write_output(args.output, result, args.binary); !written.ok()) return complain(written);
  if (!args.retriangulated.empty()) {
    QuadMesh triangulation;
    triangulation.vertices = std::move(retriangulated.vertices);
    triangulation.triangles = std::move(retriangulated.triangles);
    triangulation.triangle_regions = std::move(retriangulated.regions);
    triangulation.tagged_edges = std::move(retriangulated.tagged_edges);
    if (Outcome written = write_output(args.retriangulated, triangulation, args.binary); !written.ok())
      return complain(written);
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
    svg.view = parse_view(args.view).value_or(SvgView::kNormal);  // the name was checked on the command line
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
  FieldSpec spec;
  if (Outcome parsed = parse_field(args.field, spec); !parsed.ok()) return complain(parsed);
  if (!args.field_file.empty() && spec.kind != FieldKind::kAttached) {
    return complain({kExitUsage, "--field-file needs --field point-data:NAME or cell-data:NAME"});
  }
  io::ReadResult input;
  if (!read_or_complain(args.mesh, input)) return kExitBadInput;
  QuadMesh& mesh = input.mesh;
  if (mesh.quads.empty() && mesh.triangles.empty()) {
    std::cerr << "quadify: " << args.mesh << ": the mesh has no elements\n";
    return kExitBadInput;
  }
  // Every finite coordinate reads, but a mesh wider than the largest double cannot be measured: the fields' grids
  // and the scores subtract coordinates. Said here rather than measured as NaN or left to a grid of infinite cells.
  Point3 lo = Point3::Constant(INFINITY), hi = Point3::Constant(-INFINITY);
  for (const Point3& p : mesh.vertices) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  if (!(hi - lo).allFinite()) {
    std::cerr << "quadify: " << args.mesh << ": the coordinates span more than a double can hold (from (" << lo.x()
              << ", " << lo.y() << ", " << lo.z() << ") to (" << hi.x() << ", " << hi.y() << ", " << hi.z()
              << ")); scale the mesh down\n";
    return kExitBadInput;
  }
  const auto start = std::chrono::steady_clock::now();
  const Averaging averaging = averaging_of(args.averaging);
  Report report;
  std::vector<ElementFigures> elements;
  std::vector<ElementFigures>* per_element = args.elements_csv.empty() ? nullptr : &elements;
  if (is_planar(mesh.vertices) && spec.kind != FieldKind::kAttached) {  // a field of the plane, read at (x, y)
    DirectionField field;
    std::string error;
    if (!build_field_for_mesh(mesh, spec, averaging, field, error, &report.warnings)) {
      std::cerr << "quadify: " << error << "\n";
      return kExitBadInput;
    }
    report.metrics = compute_metrics(mesh, field, 0, {}, {}, per_element);
  } else {  // a field on the mesh's triangles (each quad cut in two), read on each quad's two as convert reads it
    const TriMesh cut = cut_into_triangles(mesh);
    FieldOptions options;
    if (spec.kind == FieldKind::kAttached) {
      // Cell data has a row per triangle of the file; a file with quads has none for them.
      if (spec.attached.location == io::DataLocation::kTriangle && !mesh.quads.empty()) {
        std::cerr << "quadify: --field " << args.field << ": cell data is read per triangle, and " << args.mesh
                  << " has quads; give the field per vertex (point-data:)\n";
        return kExitUsage;
      }
      if (Outcome made = make_attached_field(spec.attached, args.field_file, averaging, mesh.vertices.size(),
                                             mesh.triangles.size(), input.data_arrays, options);
          !made.ok())
        return complain(made);
    } else if (std::string error; !make_field_options(spec, cut, averaging, options, report.warnings, error)) {
      std::cerr << "quadify: " << error << "\n";
      return kExitBadInput;
    }
    MeshField field;
    const Status built =
        build_field_on_cut(cut, mesh.triangles.size(), options, args.max_dihedral, field, report.warnings);
    if (!built.is_ok()) {
      std::cerr << "quadify: --field " << args.field << ": "
                << (built.faults().empty() ? built.message() : built.faults()[0].message) << "\n";
      return kExitBadInput;
    }
    set_cut_sources(mesh);
    report.metrics = compute_metrics(mesh, FieldView(field, cut), 0, {}, {}, per_element);
  }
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
  if (per_element != nullptr) {
    if (const std::string error = write_elements_csv(args.elements_csv, mesh, elements); !error.empty()) {
      std::cerr << "quadify: " << error << "\n";
      return kExitFailure;
    }
  }
  std::cout << summary_line(report) << std::endl;
  return kExitOk;
}

int run_health(const HealthArgs& args) {
  std::string error;
  const auto connection = connect(with_environment(args.connection), error);
  if (!connection) return complain({kExitUsage, error});
  auto stub = grpc::health::v1::Health::NewStub(connection->channel);
  grpc::ClientContext context;
  set_timeout(context, args.timeout_seconds);
  connection->prepare(context);
  grpc::health::v1::HealthCheckRequest request;
  grpc::health::v1::HealthCheckResponse response;
  const grpc::Status status = stub->Check(&context, request, &response);
  if (!status.ok()) return complain(rpc_failure(status, args.connection.server));
  const std::string name = grpc::health::v1::HealthCheckResponse::ServingStatus_Name(response.status());
  std::cout << name << std::endl;
  return response.status() == grpc::health::v1::HealthCheckResponse::SERVING ? kExitOk : kExitFailure;
}

}  // namespace quadify::client
