#include "service.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <exception>
#include <functional>
#include <new>
#include <string>
#include <utility>

#include "quadify/pipeline.hpp"
#include "status_mapping.hpp"
#include "translate.hpp"

namespace quadify::server {
namespace {

// INVALID_ARGUMENT with the first faults in the trailers, or, if the request asked for it, OK with every fault in
// the response.
grpc::Status refuse_invalid(const v1::ConvertRequest& request, v1::FaultReport faults, v1::ConvertResponse& response) {
  if (!request.faults_in_response()) return invalid_argument(faults);
  response.Clear();
  *response.mutable_faults() = std::move(faults);
  return grpc::Status::OK;
}

grpc::Status convert_translated(const v1::ConvertRequest& request, v1::ConvertResponse& response,
                                const ServiceConfig& config, const CallState& call, const ConvertFunction& run) {
  const uint64_t triangle_count = static_cast<uint64_t>(request.mesh().triangles_size()) / 3;
  if (triangle_count > config.max_triangles) {
    return {grpc::StatusCode::RESOURCE_EXHAUSTED, "the mesh has " + std::to_string(triangle_count) +
                                                      " triangles; this server accepts at most " +
                                                      std::to_string(config.max_triangles) + " per request"};
  }
  CoreRequest core_request;
  v1::FaultReport faults;
  from_proto(request, core_request, faults);
  if (faults.total() > 0) return refuse_invalid(request, std::move(faults), response);

  core_request.options.threads = config.core_threads;
  RunControl control;
  control.cancelled = call.cancelled;
  ConvertResult result = run(std::move(core_request.mesh), core_request.options, control);
  const bool deadline_passed = call.deadline_passed && call.deadline_passed();
  if (result.status.code() == StatusCode::kInvalidArgument) {
    return refuse_invalid(request, fault_report(result.status), response);
  }
  grpc::Status status = to_grpc_status(result.status, deadline_passed);
  if (status.ok()) to_proto(result, core_request, response);
  return status;
}

// One line per request, key=value, on one line even when the error lists many faults.
void log_request(const std::string& id, const std::string& peer, const v1::ConvertRequest& request,
                 const v1::ConvertResponse& response, double ms, const grpc::Status& status) {
  std::string error;
  if (!status.ok()) {
    error = status.error_message().substr(0, 300);
    for (char& c : error) {
      if (c == '\n') c = ';';
    }
    error = " error=\"" + error + "\"";
  }
  const auto level = status.error_code() == grpc::StatusCode::INTERNAL ? spdlog::level::err : spdlog::level::info;
  if (response.has_faults()) error = " faults_in_response=" + std::to_string(response.faults().total());
  spdlog::log(level, "convert id={} peer={} triangles_in={} quads_out={} triangles_out={} ms={:.1f} status={}{}", id,
              peer, request.mesh().triangles_size() / 3, response.quads_size() / 4, response.triangles_size() / 3, ms,
              code_name(status.error_code()), error);
}

}  // namespace

grpc::Status handle_convert(const v1::ConvertRequest& request, v1::ConvertResponse& response,
                            const ServiceConfig& config, const CallState& call, const ConvertFunction& run) {
  try {
    return convert_translated(request, response, config, call, run);
  } catch (const std::bad_alloc&) {
    response.Clear();
    spdlog::error("convert ran out of memory");
    return {grpc::StatusCode::RESOURCE_EXHAUSTED, "the server ran out of memory for this request"};
  } catch (const std::exception& e) {
    response.Clear();
    spdlog::error("convert failed unexpectedly: {}", e.what());
    return {grpc::StatusCode::INTERNAL, std::string("internal error: ") + e.what()};
  } catch (...) {
    response.Clear();
    spdlog::error("convert failed unexpectedly with a non-standard exception");
    return {grpc::StatusCode::INTERNAL, "internal error"};
  }
}

namespace {

// A reactor that says when gRPC is done with the call (the status sent, or the call cancelled), so that the
// call's place is released only when nothing of it is left.
class ConvertReactor final : public grpc::ServerUnaryReactor {
 public:
  explicit ConvertReactor(std::function<void()> on_done) : on_done_(std::move(on_done)) {}
  void OnDone() override {
    if (on_done_) on_done_();
    delete this;
  }
  void OnCancel() override {}  // the worker polls IsCancelled()

 private:
  std::function<void()> on_done_;
};

AdmissionLimits admission_limits(const ServiceConfig& config) {
  AdmissionLimits limits;
  limits.workers = std::max<size_t>(config.worker_threads, 1);
  limits.max_queue = config.max_queue;
  limits.max_triangles = config.max_triangles;
  limits.max_inflight_triangles = config.max_inflight_triangles;
  return limits;
}

}  // namespace

ConverterService::ConverterService(ServiceConfig config, ConvertFunction run)
    : config_(config), run_(std::move(run)), admission_(admission_limits(config)), workers_(config.worker_threads) {}

grpc::ServerUnaryReactor* ConverterService::Convert(grpc::CallbackServerContext* context,
                                                    const v1::ConvertRequest* request, v1::ConvertResponse* response) {
  const std::string id = std::to_string(next_id_.fetch_add(1));
  const auto start = std::chrono::steady_clock::now();
  auto finish = [context, request, response, id, start](grpc::ServerUnaryReactor* reactor, grpc::Status status) {
    if (status.ok()) response->set_request_id(id);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    try {
      log_request(id, context->peer(), *request, *response, ms, status);
    } catch (...) {  // a log line is never worth a call
    }
    reactor->Finish(status);
  };

  // Refused before it takes any place: over a limit, or the server is busy or stopping.
  const uint64_t triangles = static_cast<uint64_t>(request->mesh().triangles_size()) / 3;
  if (const auto refusal = admission_.admit(triangles)) {
    auto* reactor = new ConvertReactor(nullptr);
    const auto code = refusal->reason == Refusal::Reason::kShuttingDown ? grpc::StatusCode::UNAVAILABLE
                                                                        : grpc::StatusCode::RESOURCE_EXHAUSTED;
    finish(reactor, grpc::Status(code, refusal->message));
    return reactor;
  }
  auto* reactor = new ConvertReactor([this, triangles] { admission_.release(triangles); });
  workers_.submit([this, context, request, response, reactor, id, finish] {
    spdlog::debug("convert id={} started peer={} triangles_in={}", id, context->peer(),
                  request->mesh().triangles_size() / 3);
    const auto deadline = context->deadline();
    CallState call;
    call.deadline_passed = [deadline] { return std::chrono::system_clock::now() >= deadline; };
    call.cancelled = [context, deadline_passed = call.deadline_passed] {
      return context->IsCancelled() || deadline_passed();
    };
    grpc::Status status;
    if (call.cancelled()) {  // waited in the queue past its deadline, or the client gave up: never started
      status = call.deadline_passed()
                   ? grpc::Status(grpc::StatusCode::DEADLINE_EXCEEDED, "deadline exceeded while queued")
                   : grpc::Status(grpc::StatusCode::CANCELLED, "cancelled while queued");
    } else {
      status = handle_convert(*request, *response, config_, call, run_);
    }
    finish(reactor, status);
  });
  return reactor;
}

}  // namespace quadify::server
