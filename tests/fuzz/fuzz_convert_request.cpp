// libFuzzer target: the server's request path. The input is a serialized ConvertRequest; it goes through the same
// handler a Convert call runs (size limit, translation, the core, the response or the fault report), with small
// limits so that one run stays fast: at most 64 triangles, 4 smoothing iterations, 64 grid points per axis and
// one core thread. The answer must be well formed: an OK response the client can read, or a refusal with a code
// the proto promises (never INTERNAL, the last-resort catch) whose faults the client can decode.
#include <spdlog/spdlog.h>

#include <algorithm>

#include "fuzz_support.hpp"
#include "rpc.hpp"
#include "service.hpp"
#include "status_mapping.hpp"

namespace {

// The request as the harness runs it: limits that would only make a run slow are lowered, values the core must
// refuse are kept so that their checks are tried.
void lower_limits(quadify::v1::ConvertRequest& request) {
  auto& options = *request.mutable_options();
  if (options.smoothing_iterations() <= 10000)
    options.set_smoothing_iterations(std::min(options.smoothing_iterations(), 4u));
  auto& field = *request.mutable_field();
  const uint32_t grid_points = field.max_grid_points_per_axis();
  if (grid_points == 0 || (grid_points > 64 && grid_points <= 4096)) field.set_max_grid_points_per_axis(64);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using quadify::fuzz::require;
  using namespace quadify;
  static const bool quiet = [] {
    spdlog::set_level(spdlog::level::off);
    return true;
  }();
  (void)quiet;

  v1::ConvertRequest request;
  if (!request.ParseFromArray(data, static_cast<int>(size))) return 0;  // gRPC would refuse it before the handler
  lower_limits(request);
  server::ServiceConfig config;
  config.max_triangles = 64;
  config.core_threads = 1;
  server::CallState call;
  call.cancelled = [] { return false; };
  call.deadline_passed = [] { return false; };
  v1::ConvertResponse response;
  const bool faults_in_response = request.faults_in_response();
  const grpc::Status status = server::handle_convert(std::move(request), response, config, call);

  switch (status.error_code()) {
    case grpc::StatusCode::OK: {
      if (response.has_faults()) {  // an invalid request that asked for faults_in_response: every fault, no mesh
        require(faults_in_response, "faults in the response of a request that did not ask for them");
        require(response.faults().faults_size() > 0 &&
                    response.faults().total() == static_cast<uint64_t>(response.faults().faults_size()),
                "faults_in_response without the full fault list");
        require(response.quads_size() + response.triangles_size() == 0, "a fault report with a mesh");
        break;
      }
      ConvertResult result;
      const Status read = wire::from_proto(response, result);
      require(read.is_ok(), "an OK response the client cannot read: " + read.message());
      require(result.mesh.quads.size() + result.mesh.triangles.size() > 0, "an OK response without elements");
      break;
    }
    case grpc::StatusCode::INVALID_ARGUMENT: {
      v1::FaultReport faults;
      require(client::faults_of(status, faults), "INVALID_ARGUMENT without a fault report");
      require(faults.faults_size() > 0 && faults.total() >= static_cast<uint64_t>(faults.faults_size()),
              "a fault report without faults");
      require(!status.error_message().empty(), "INVALID_ARGUMENT without a message");
      break;
    }
    case grpc::StatusCode::RESOURCE_EXHAUSTED:
      require(!status.error_message().empty(), "RESOURCE_EXHAUSTED without a message");
      break;
    default:
      require(false, std::string("unexpected status ") + server::code_name(status.error_code()) + ": " +
                         status.error_message());
  }
  return 0;
}
