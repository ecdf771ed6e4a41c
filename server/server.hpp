// The quadify gRPC server: MeshConverter, the standard health service and reflection, on one port.
#pragma once

#include <grpcpp/server.h>

#include <cstdint>
#include <memory>
#include <string>

#include "service.hpp"

namespace quadify::server {

struct ServerOptions {
  std::string listen = "127.0.0.1:50051";  // host:port; port 0 picks a free one
  size_t worker_threads = 0;               // 0: one per core
  size_t max_message_bytes = 512u << 20;   // both directions; a 1M-triangle request and reply are ~30 MB each
  uint64_t max_triangles = 5'000'000;
  int core_threads = 0;  // threads one conversion may use; 0: all cores
};

class QuadifyServer {
 public:
  // Starts listening; nullptr and `error` set if the address cannot be bound.
  static std::unique_ptr<QuadifyServer> start(const ServerOptions& options, std::string& error);
  ~QuadifyServer();

  int port() const { return port_; }
  // Health turns NOT_SERVING, new calls are refused, in-flight calls finish; then returns.
  void shutdown();

 private:
  QuadifyServer() = default;

  std::unique_ptr<ConverterService> service_;
  std::unique_ptr<grpc::Server> server_;  // declared after the service: destroyed before it
  int port_ = 0;
  bool stopped_ = false;
};

}  // namespace quadify::server
