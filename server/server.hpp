// The quadify gRPC server: MeshConverter, the standard health service and reflection, on one port.
#pragma once

#include <grpcpp/server.h>

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <thread>

#include "credentials.hpp"
#include "service.hpp"

namespace quadify::server {

struct ServerOptions {
  std::string listen = "127.0.0.1:50051";  // host:port; port 0 picks a free one
  size_t worker_threads = 0;               // 0: one per core
  size_t max_message_bytes = 512u << 20;   // both directions; a 1M-triangle request and reply are ~17 MB each
  uint64_t max_triangles = kDefaultMaxTriangles;
  int core_threads = 0;                 // threads one conversion may use; 0: all cores
  size_t max_queue = 0;                 // calls that may wait for a worker; 0: twice the workers
  uint64_t max_inflight_triangles = 0;  // triangles running and queued at once; 0: no budget
  int worker_nice = 10;                 // conversions run at this nice value above gRPC's threads (0–19)
  uint64_t inline_max_triangles = kDefaultInlineMaxTriangles;  // ServiceConfig's
  SecurityOptions security;

  // Connections (seconds). Keepalive pings find dead peers; a maximum age makes clients reconnect now and then,
  // so that a load balancer can spread them again. 0: no maximum age.
  double keepalive_time_s = 60;             // ping a connection idle this long
  double keepalive_timeout_s = 20;          // close it when the ping is not answered this fast
  double max_connection_age_s = 0;          // then GOAWAY: new calls go to a new connection
  double max_connection_age_grace_s = 300;  // calls still running on an aged connection get this long
  // On shutdown, a peer that holds up a call (its request not sent, its answer not read) gets this long, and then
  // clients this long again to read what they were sent and hang up.
  double shutdown_grace_s = 5;
};

// What the server does after it starts listening and before it reports SERVING (warm_up.hpp has quadify-server's).
using WarmUpFunction = std::function<void()>;

class QuadifyServer {
 public:
  // Starts listening; nullptr and `error` set if the address cannot be bound or a security file is refused.
  // `run` is the conversion (tests pass one they can hold). With a `warm_up`, health answers NOT_SERVING (for the
  // server and the service) while it runs on a thread of its own, then SERVING; calls that arrive meanwhile are
  // served. Without one the server is SERVING at once.
  static std::unique_ptr<QuadifyServer> start(const ServerOptions& options, std::string& error,
                                              ConvertFunction run = &quadify::convert, WarmUpFunction warm_up = {});
  ~QuadifyServer();

  // Returns once the warm-up is done and health reports SERVING (at once without a warm-up, or after shutdown).
  void wait_until_serving();
  int port() const { return port_; }
  size_t in_flight() const { return service_->in_flight(); }  // Convert calls admitted and not yet answered
  // Health turns NOT_SERVING, new Convert calls are refused (UNAVAILABLE), admitted ones convert and are answered;
  // clients get the shutdown grace to send a request they owe and to read their answers. Then whatever is still
  // open (idle connections, health watches, a stalled peer's call) is closed, and it returns.
  void shutdown();

 private:
  QuadifyServer() = default;
  void set_serving(bool serving);

  std::unique_ptr<ConverterService> service_;
  std::unique_ptr<grpc::Server> server_;  // declared after the service: destroyed before it
  std::thread warm_up_;                   // joined by wait_until_serving and shutdown
  int port_ = 0;
  std::chrono::steady_clock::duration shutdown_grace_{};
  bool stopped_ = false;
};

}  // namespace quadify::server
