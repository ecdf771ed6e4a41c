// The MeshConverter service: checks the caller's token and admits or refuses each call the moment it arrives,
// before its request is read; then weighs the request, runs the core on a worker thread, answers.
#pragma once

#include <atomic>
#include <climits>
#include <cstdint>
#include <functional>
#include <memory>

#include "admission.hpp"
#include "quadify/pipeline.hpp"
#include "quadify/v1/quadify.grpc.pb.h"
#include "token_auth.hpp"
#include "worker_pool.hpp"

namespace quadify::server {

// Small requests convert on gRPC's callback thread that read them, without the hand-off to a worker and back (a few
// thread wake-ups, a large part of a small request's CPU: docs/PERFORMANCE.md, "Small requests through the server").
// What gRPC would run on that thread next (other calls' arrivals and reads, refusals, health checks) waits for the
// conversion: the bound keeps each such hold short, though under a saturating load of small requests the holds add
// up (the same section). A call's place in admission does not wait for them: it is given back when the call is
// answered. Keep it below 32768 triangles: there the core starts no threads of its own, which would inherit gRPC's
// priority instead of the workers'.
constexpr uint64_t kDefaultInlineMaxTriangles = 4096;

struct ServiceConfig {
  size_t worker_threads = 1;
  uint64_t max_triangles = kDefaultMaxTriangles;  // more → RESOURCE_EXHAUSTED
  size_t max_response_bytes = INT32_MAX;  // a larger response → RESOURCE_EXHAUSTED (gRPC's limit, at most 2 GiB)
  int core_threads = 0;                   // threads one conversion may use (0: all cores)
  size_t max_queue = 2;                   // calls that may wait for a worker; more → RESOURCE_EXHAUSTED at once
  uint64_t max_inflight_triangles = 0;    // triangles running and waiting at once; 0: no budget
  int worker_nice = 10;                   // the workers run this much lower than gRPC's threads (WorkerPool)
  // A request of at most this many triangles converts on gRPC's thread when a worker is idle, at that thread's
  // priority (WorkerPool::run_here_or_submit: the hand-off costs more than a small conversion gains by it); 0: none.
  uint64_t inline_max_triangles = kDefaultInlineMaxTriangles;
  std::shared_ptr<const TokenSet> tokens;  // the bearer tokens a call must carry; nullptr: none
};

// Bytes of a response left for what the call adds after handle_convert (its request id).
constexpr size_t kResponseReserve = 256;

// What a call can tell the handler about itself while the core runs.
struct CallState {
  std::function<bool()> cancelled;        // the client cancelled or the deadline passed
  std::function<bool()> deadline_passed;  // the deadline passed (decides DEADLINE_EXCEEDED over CANCELLED)
};

// The conversion a call runs: the core's convert(), which never throws. Tests pass one that does, to reach the
// last-resort catch that guards against a bug anywhere between the request and the response.
using ConvertFunction = std::function<ConvertResult(TriMesh, const ConvertOptions&, const RunControl&)>;

// One Convert call without gRPC's context: translation, size limit, core, mapping. Never throws: std::bad_alloc
// becomes RESOURCE_EXHAUSTED, any other exception INTERNAL, each with a log line. The request is consumed: it is
// released once translated, so that a large one is not held twice (proto and core copy) while it converts.
grpc::Status handle_convert(v1::ConvertRequest&& request, v1::ConvertResponse& response, const ServiceConfig& config,
                            const CallState& call, const ConvertFunction& run = &quadify::convert);

// Convert is unary on the wire, but its handler is registered as a (one read, one write) stream, as gRPC's
// "streamed unary" methods are: gRPC then starts it when the call's metadata arrives instead of after the whole
// request. A call without an accepted token (UNAUTHENTICATED) or one the server is too busy for (RESOURCE_EXHAUSTED)
// is refused before a byte of its request is read, so a refused client learns it at once instead of after its
// upload, and a burst of large requests costs no memory. An admitted call reads its request, is weighed against
// the triangle limits, and runs on a worker unless its deadline passed or its client cancelled while it waited.
class ConverterService final : public v1::MeshConverter::CallbackService {
 public:
  explicit ConverterService(ServiceConfig config, ConvertFunction run = &quadify::convert);

  // Refuses every new call (UNAVAILABLE); returns once every admitted call has been answered, or once only calls
  // waiting on their peers are left after `grace` (Admission::drain), with how many.
  size_t drain(std::chrono::steady_clock::duration grace) { return admission_.drain(grace); }
  size_t in_flight() const { return admission_.in_flight(); }  // admitted calls not yet answered

 private:
  class Call;  // one Convert call, from its metadata to its status

  ServiceConfig config_;
  ConvertFunction run_;
  std::atomic<uint64_t> next_id_{1};
  Admission admission_;
  WorkerPool workers_;  // last member: joined first, while the rest is still alive
};

}  // namespace quadify::server
