#include "service.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <exception>
#include <functional>
#include <new>
#include <optional>
#include <string>
#include <utility>

#include "quadify/pipeline.hpp"
#include "quadify/wire/convert.hpp"
#include "status_mapping.hpp"

namespace quadify::server {
namespace {

// INVALID_ARGUMENT with the first faults in the trailers, or, if the request asked for it, OK with every fault in
// the response.
grpc::Status refuse_invalid(bool faults_in_response, v1::FaultReport faults, v1::ConvertResponse& response) {
  if (!faults_in_response) return invalid_argument(faults);
  response.Clear();
  *response.mutable_faults() = std::move(faults);
  return grpc::Status::OK;
}

grpc::Status convert_translated(v1::ConvertRequest& request, v1::ConvertResponse& response, const ServiceConfig& config,
                                const CallState& call, const ConvertFunction& run) {
  const uint64_t triangle_count = static_cast<uint64_t>(request.mesh().triangles_size()) / 3;
  if (triangle_count > config.max_triangles) {
    return {grpc::StatusCode::RESOURCE_EXHAUSTED, "the mesh has " + std::to_string(triangle_count) +
                                                      " triangles; this server accepts at most " +
                                                      std::to_string(config.max_triangles) + " per request"};
  }
  wire::CoreRequest core_request;
  v1::FaultReport faults;
  wire::from_proto(request, core_request, faults);
  const bool faults_in_response = request.faults_in_response();
  request.Clear();  // the core has its own copy: a large request is not held twice while it converts
  if (faults.total() > 0) return refuse_invalid(faults_in_response, std::move(faults), response);

  core_request.options.threads = config.core_threads;
  RunControl control;
  control.cancelled = call.cancelled;
  ConvertResult result = run(std::move(core_request.mesh), core_request.options, control);
  const bool deadline_passed = call.deadline_passed && call.deadline_passed();
  if (result.status.code() == StatusCode::kInvalidArgument) {
    return refuse_invalid(faults_in_response, fault_report(result.status), response);
  }
  grpc::Status status = to_grpc_status(result.status, deadline_passed);
  if (!status.ok()) return status;
  wire::to_proto(result, core_request, response);
  // gRPC would fail the call with "Sent message larger than max", which the client would take for its request's.
  // The call adds its request id after this (kResponseReserve).
  if (const size_t bytes = response.ByteSizeLong(); bytes + kResponseReserve > config.max_response_bytes) {
    const size_t quads = static_cast<size_t>(response.quads_size()) / 4;
    response.Clear();
    return {grpc::StatusCode::RESOURCE_EXHAUSTED,
            "the response (" + std::to_string(quads) + " quads) would be " + std::to_string(bytes >> 20) +
                " MiB, over this server's message limit of " + std::to_string(config.max_response_bytes >> 20) +
                " MiB (--max-message-mb; gRPC's own is 2 GiB): convert the mesh in parts" +
                (core_request.options.all_quad ? ", or without all_quad (it makes four times the quads)" : "")};
  }
  return status;
}

// One line per request, key=value, on one line even when the error lists many faults. A call refused before its
// request was read (`triangles_in` empty) logs triangles_in=-.
void log_request(const std::string& id, const grpc::CallbackServerContext& context,
                 std::optional<uint64_t> triangles_in, const v1::ConvertResponse& response, double ms,
                 const grpc::Status& status) {
  const auto level = status.error_code() == grpc::StatusCode::INTERNAL ? spdlog::level::err : spdlog::level::info;
  if (!spdlog::should_log(level)) return;
  std::string error;
  if (!status.ok()) {
    error = status.error_message().substr(0, 300);
    for (char& c : error) {
      if (c == '\n') c = ';';
    }
    error = " error=\"" + error + "\"";
  }
  if (response.has_faults()) error = " faults_in_response=" + std::to_string(response.faults().total());
  spdlog::log(level, "convert id={} peer={} triangles_in={} quads_out={} triangles_out={} ms={:.1f} status={}{}", id,
              context.peer(), triangles_in ? std::to_string(*triangles_in) : "-", response.quads_size() / 4,
              response.triangles_size() / 3, ms, code_name(status.error_code()), error);
}

}  // namespace

grpc::Status handle_convert(v1::ConvertRequest&& request, v1::ConvertResponse& response, const ServiceConfig& config,
                            const CallState& call, const ConvertFunction& run) {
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

AdmissionLimits admission_limits(const ServiceConfig& config) {
  AdmissionLimits limits;
  limits.workers = std::max<size_t>(config.worker_threads, 1);
  limits.max_queue = config.max_queue;
  limits.max_triangles = config.max_triangles;
  limits.max_inflight_triangles = config.max_inflight_triangles;
  return limits;
}

grpc::Status refusal_status(const Refusal& refusal) {
  const auto code = refusal.reason == Refusal::Reason::kShuttingDown ? grpc::StatusCode::UNAVAILABLE
                                                                     : grpc::StatusCode::RESOURCE_EXHAUSTED;
  return {code, refusal.message};
}

}  // namespace

// One Convert call. Its constructor runs when the call's metadata has arrived: the token and the call's place are
// checked there, and only an admitted call reads its request (OnReadDone), is weighed, and goes to a worker. The
// call's place is given back when it is answered (finish), before its client can have the answer and call again; its
// triangles leave the budget in OnDone, when gRPC is done with the call (status sent, or the call cancelled).
class ConverterService::Call final : public grpc::ServerBidiReactor<v1::ConvertRequest, v1::ConvertResponse> {
 public:
  Call(ConverterService& service, grpc::CallbackServerContext* context)
      : service_(service),
        context_(context),
        id_(std::to_string(service.next_id_.fetch_add(1))),
        start_(std::chrono::steady_clock::now()) {
    if (auto refused = token_refusal()) {
      finish(*std::move(refused));
    } else if (const auto refusal = service_.admission_.admit_call()) {
      finish(refusal_status(*refusal));
    } else {
      admitted_ = true;
      StartRead(&request_);
    }
  }

  void OnReadDone(bool ok) override {
    if (!ok) {  // the client half-closed without a request, or gRPC ended the call and answered it already
      return finish({grpc::StatusCode::INVALID_ARGUMENT,
                     "no ConvertRequest read: the call ended without one, was cancelled, or its request passed "
                     "--max-message-mb"});
    }
    const uint64_t triangles = static_cast<uint64_t>(request_.mesh().triangles_size()) / 3;
    triangles_read_ = triangles;
    if (const auto refusal = service_.admission_.admit_triangles(triangles)) return finish(refusal_status(*refusal));
    weighed_ = true;
    triangles_ = triangles;
    auto convert = [this] { finish(run()); };
    if (triangles <= service_.config_.inline_max_triangles) {
      service_.workers_.run_here_or_submit(std::move(convert));
    } else {
      service_.workers_.submit(std::move(convert));
    }
  }

  void OnWriteDone(bool) override {}
  void OnCancel() override {}  // the worker polls IsCancelled()
  void OnDone() override {
    if (weighed_) service_.admission_.release(triangles_);
    delete this;
  }

 private:
  // With tokens required: UNAUTHENTICATED unless the call carries an accepted one, logged with the peer's address.
  std::optional<grpc::Status> token_refusal() const {
    if (!service_.config_.tokens) return std::nullopt;
    const auto& metadata = context_->client_metadata();
    const auto it = metadata.find("authorization");
    std::string why;
    auto refused = service_.config_.tokens->refusal(it != metadata.end() ? &it->second : nullptr, why);
    if (refused) {
      const auto auth = context_->auth_context();
      spdlog::warn("unauthenticated call method={} peer={} {}: {}", TokenAuthProcessor::kSelfCheckedMethod,
                   context_->peer(), auth ? describe_peer(*auth) : "unknown", why);
    }
    return refused;
  }

  // On a worker: the conversion, unless the call waited past its deadline or was cancelled while queued.
  grpc::Status run() {
    if (spdlog::should_log(spdlog::level::debug)) {  // peer() builds a string: not for a line nobody reads
      spdlog::debug("convert id={} started peer={} triangles_in={}", id_, context_->peer(), triangles_);
    }
    const auto deadline = context_->deadline();
    CallState call;
    call.deadline_passed = [deadline] { return std::chrono::system_clock::now() >= deadline; };
    call.cancelled = [this, deadline_passed = call.deadline_passed] {
      return context_->IsCancelled() || deadline_passed();
    };
    if (call.cancelled()) {  // never started
      return call.deadline_passed()
                 ? grpc::Status(grpc::StatusCode::DEADLINE_EXCEEDED, "deadline exceeded while queued")
                 : grpc::Status(grpc::StatusCode::CANCELLED, "cancelled while queued");
    }
    return handle_convert(std::move(request_), response_, service_.config_, call, service_.run_);
  }

  // Logs the call, gives its place back, and ends it: OK with the response (a unary caller needs exactly one), anything
  // else without. Called once per call.
  void finish(grpc::Status status) {
    if (status.ok()) response_.set_request_id(id_);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_).count();
    try {
      log_request(id_, *context_, triangles_read_, response_, ms, status);
    } catch (...) {  // a log line is never worth a call
    }
    if (admitted_) service_.admission_.answered(weighed_);
    if (status.ok()) {
      StartWriteAndFinish(&response_, grpc::WriteOptions(), status);
    } else {
      Finish(status);
    }
  }

  ConverterService& service_;
  grpc::CallbackServerContext* const context_;
  const std::string id_;
  const std::chrono::steady_clock::time_point start_;
  v1::ConvertRequest request_;
  v1::ConvertResponse response_;
  bool admitted_ = false;                   // took a place in admission_ (given back by finish)
  bool weighed_ = false;                    // its triangles_ are in admission_'s budget (until OnDone)
  std::optional<uint64_t> triangles_read_;  // the request's, once read (the request is released once translated)
  uint64_t triangles_ = 0;
};

ConverterService::ConverterService(ServiceConfig config, ConvertFunction run)
    : config_(std::move(config)),
      run_(std::move(run)),
      admission_(admission_limits(config_)),
      workers_(config_.worker_threads, config_.worker_nice) {
  // Method 0 is Convert; streamed, its handler starts at the call's metadata (see the class comment).
  MarkMethodStreamed(0, new grpc::internal::CallbackBidiHandler<v1::ConvertRequest, v1::ConvertResponse>(
                            [this](grpc::CallbackServerContext* context) { return new Call(*this, context); }));
}

}  // namespace quadify::server
