// The MeshConverter service: validates the request's size, runs the core on a worker thread, answers.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>

#include "admission.hpp"
#include "quadify/pipeline.hpp"
#include "quadify/v1/quadify.grpc.pb.h"
#include "worker_pool.hpp"

namespace quadify::server {

struct ServiceConfig {
  size_t worker_threads = 1;
  uint64_t max_triangles = 5'000'000;   // more → RESOURCE_EXHAUSTED
  int core_threads = 0;                 // threads one conversion may use (0: all cores)
  size_t max_queue = 2;                 // calls that may wait for a worker; more → RESOURCE_EXHAUSTED at once
  uint64_t max_inflight_triangles = 0;  // triangles running and waiting at once; 0: no budget
};

// What a call can tell the handler about itself while the core runs.
struct CallState {
  std::function<bool()> cancelled;        // the client cancelled or the deadline passed
  std::function<bool()> deadline_passed;  // the deadline passed (decides DEADLINE_EXCEEDED over CANCELLED)
};

// The conversion a call runs: the core's convert(), which never throws. Tests pass one that does, to reach the
// last-resort catch that guards against a bug anywhere between the request and the response.
using ConvertFunction = std::function<ConvertResult(TriMesh, const ConvertOptions&, const RunControl&)>;

// One Convert call without gRPC's context: translation, size limit, core, mapping. Never throws: std::bad_alloc
// becomes RESOURCE_EXHAUSTED, any other exception INTERNAL, each with a log line.
grpc::Status handle_convert(const v1::ConvertRequest& request, v1::ConvertResponse& response,
                            const ServiceConfig& config, const CallState& call,
                            const ConvertFunction& run = &quadify::convert);

class ConverterService final : public v1::MeshConverter::CallbackService {
 public:
  explicit ConverterService(ServiceConfig config, ConvertFunction run = &quadify::convert);

  // Admits the call or refuses it at once (see Admission); an admitted call runs on a worker unless its deadline
  // passed or its client cancelled while it waited.
  grpc::ServerUnaryReactor* Convert(grpc::CallbackServerContext* context, const v1::ConvertRequest* request,
                                    v1::ConvertResponse* response) override;

  // Refuses every new call (UNAVAILABLE) and returns once every admitted call has been answered.
  void drain() { admission_.drain(); }
  size_t in_flight() const { return admission_.in_flight(); }  // admitted calls not yet answered

 private:
  ServiceConfig config_;
  ConvertFunction run_;
  std::atomic<uint64_t> next_id_{1};
  Admission admission_;
  WorkerPool workers_;  // last member: joined first, while the rest is still alive
};

}  // namespace quadify::server
