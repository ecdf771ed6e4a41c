// Admission control: which calls may wait for a worker, decided the moment they arrive, so that a burst is refused
// at once (RESOURCE_EXHAUSTED "server busy") instead of queueing until memory or deadlines run out.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>

namespace quadify::server {

// The largest request a server accepts unless told otherwise (--max-triangles): about 3.7 GB of server memory at
// 230 bytes a triangle (docs/PERFORMANCE.md), and a request and a response of about 280 MB each (17 bytes a triangle).
constexpr uint64_t kDefaultMaxTriangles = 16'000'000;

struct AdmissionLimits {
  size_t workers = 1;                             // calls that run at once
  size_t max_queue = 2;                           // calls that may wait behind the running ones
  uint64_t max_triangles = kDefaultMaxTriangles;  // one request
  uint64_t max_inflight_triangles = 0;            // running and waiting together (a memory budget); 0: no budget
};

// Why a call was not admitted, and the message its client sees.
struct Refusal {
  enum class Reason {
    kTooLarge,      // over max_triangles or the whole budget: it can never fit
    kBusy,          // the queue or the budget is full now: it may fit later
    kShuttingDown,  // draining
  };
  Reason reason;
  std::string message;
};

class Admission {
 public:
  explicit Admission(AdmissionLimits limits) : limits_(limits) {}

  // A call is admitted in two steps. admit_call() takes a place the moment the call arrives, before its request is
  // read (so that a busy server refuses a large upload at once, not after receiving it); admit_triangles() then
  // weighs the request, once read, against --max-triangles and the triangle budget, and the call converts.
  // answered() gives the place back when the call's answer (its response, or why not) goes to gRPC: the call then
  // waits for nothing of ours, and its client may call again at once and find the place free. Its triangles stay in
  // the budget until release(), when gRPC is done with the call: its response is held until then.
  std::optional<Refusal> admit_call();
  std::optional<Refusal> admit_triangles(uint64_t triangles);
  std::optional<Refusal> admit(uint64_t triangles);  // both steps at once (a refusal takes no place)
  void answered(bool weighed);                       // the call (admit_triangles()'d or not: `weighed`) is answered
  void release(uint64_t triangles);  // gRPC is done with a call answered after admit_triangles(triangles)

  // From now on every new call is refused ("shutting down"). Returns once every admitted call was answered, or
  // once no conversion has run for `grace`: the calls left then wait only on their peers (a request not sent yet),
  // and from then on a request that arrives is refused rather than converted. Returns how many calls are left.
  // (An answer its client has not read yet is gRPC's to deliver: grpc::Server::Shutdown's deadline.)
  size_t drain(std::chrono::steady_clock::duration grace);

  size_t in_flight() const;  // calls admitted and not yet answered
  const AdmissionLimits& limits() const { return limits_; }

 private:
  const AdmissionLimits limits_;
  mutable std::mutex mutex_;
  std::condition_variable answered_;
  size_t calls_ = 0;        // admitted and not yet answered
  size_t converting_ = 0;   // of calls_, those weighed
  uint64_t triangles_ = 0;  // of the calls weighed and not yet released
  bool draining_ = false;
  bool closed_ = false;  // drain() returned: not even an admitted call converts any more
};

}  // namespace quadify::server
