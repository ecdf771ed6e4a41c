// The steps of one file's conversion that `convert` and `convert-batch` share, each returning why it failed.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "channel.hpp"
#include "commands.hpp"
#include "field_spec.hpp"
#include "quadify/pipeline.hpp"
#include "quadify/v1/quadify.grpc.pb.h"
#include "report.hpp"

namespace quadify::client {

// A step's result: kExitOk, or the process's exit code for the failure and what to tell the user (without the
// "quadify: " prefix; a fault list spans several lines).
struct Outcome {
  int exit_code = kExitOk;
  std::string message;
  bool ok() const { return exit_code == kExitOk; }
};

// kExitUsage unless OUTPUT ends in .msh, .vtk or .obj (.msh or .vtk when `binary`).
Outcome check_output_path(const std::filesystem::path& output, bool binary);

// kExitUsage when `text` is not a field SPEC.
Outcome parse_field(const std::string& text, FieldSpec& spec);

// The triangles of a mesh file; what the reader skipped goes to `notes`; its data arrays to `arrays` if given.
Outcome read_input(const std::filesystem::path& path, TriMesh& mesh, std::vector<std::string>& notes,
                   std::vector<io::DataArray>* arrays = nullptr);

// The core options `settings` ask for, with the field built from `spec` for `mesh`; warnings about the field (an
// analytic grid that misses its tolerance) go to `warnings`. A data array field (point-data:/cell-data:) comes
// as make_attached_field reads it.
Outcome make_options(const ConvertSettings& settings, const FieldSpec& spec, const TriMesh& mesh,
                     ConvertOptions& options, std::vector<std::string>& warnings,
                     const std::vector<io::DataArray>& input_arrays = {});

// The attached field of a point-data:/cell-data: spec on a mesh of these counts: the array from `input_arrays`
// (the input file's), or from `field_file` when given, whose mesh must have the same vertex count (and, for
// cell-data, the same triangle count).
Outcome make_attached_field(const AttachedSpec& spec, const std::string& field_file, Averaging averaging,
                            size_t vertex_count, size_t triangle_count, const std::vector<io::DataArray>& input_arrays,
                            FieldOptions& field);

// Whether a request of `bytes` bytes for `triangles` triangles can be sent at all: protobuf and gRPC carry a message
// of less than 2 GiB (`limit`), about 100 million triangles. kExitBadInput saying so, before anything is sent.
Outcome check_request_size(size_t bytes, uint64_t triangles, size_t limit = size_t{INT32_MAX});

// One Convert call on a stub of connection.channel, carrying the connection's token, bounded by
// settings.timeout_seconds, after check_request_size. The faults of a rejected mesh fail it with kExitBadInput, whether
// they came in the status or (settings.all_faults) in the response.
Outcome call_convert(const Connection& connection, v1::MeshConverter::StubInterface& stub,
                     const v1::ConvertRequest& request, const ConvertSettings& settings, v1::ConvertResponse& response);

// The response's mesh and report (kExitFailure when the response is inconsistent); `retriangulated`, if given, gets
// the triangulation that was converted (empty without a retriangulation).
Outcome decode_response(const v1::ConvertResponse& response, QuadMesh& mesh, Report& report,
                        TriMesh* retriangulated = nullptr);

// The mesh written to OUTPUT in the format its extension names, binary when asked.
Outcome write_output(const std::filesystem::path& output, const QuadMesh& mesh, bool binary);

// "the server rejected the input (N faults):" and one line per fault listed; `complete`: the server's full report
// (else the first faults from the status, with a hint at --all-faults).
std::string describe_faults(const v1::FaultReport& faults, bool complete);

// Why a call to `server` failed, and the exit code for it.
Outcome rpc_failure(const grpc::Status& status, const std::string& server);

// "paper" or "cross" (the CLI checks the name).
Averaging averaging_of(const std::string& name);

// Sets a deadline SECONDS from now; none for 0.
void set_timeout(grpc::ClientContext& context, double seconds);

}  // namespace quadify::client
