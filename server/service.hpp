// The MeshConverter service: validates the request's size, runs the core on a worker thread, answers.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>

#include "quadify/pipeline.hpp"
#include "quadify/v1/quadify.grpc.pb.h"
#include "worker_pool.hpp"

namespace quadify::server {

struct ServiceConfig {
  size_t worker_threads = 1;
  uint64_t max_triangles = 5'000'000;  // more → RESOURCE_EXHAUSTED
  int core_threads = 0;                // threads one conversion may use (0: all cores)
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

  grpc::ServerUnaryReactor* Convert(grpc::CallbackServerContext* context, const v1::ConvertRequest* request,
                                    v1::ConvertResponse* response) override;

 private:
  ServiceConfig config_;
  ConvertFunction run_;
  std::atomic<uint64_t> next_id_{1};
  WorkerPool workers_;  // last member: joined first, while the rest is still alive
};

}  // namespace quadify::server
