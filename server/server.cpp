#include "server.hpp"

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/grpcpp.h>
#include <grpcpp/health_check_service_interface.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <thread>

namespace quadify::server {
namespace {

int milliseconds(double seconds) { return static_cast<int>(std::min(seconds * 1000.0, double{INT32_MAX})); }

void add_connection_arguments(const ServerOptions& options, grpc::ServerBuilder& builder) {
  builder.AddChannelArgument(GRPC_ARG_KEEPALIVE_TIME_MS, milliseconds(options.keepalive_time_s));
  builder.AddChannelArgument(GRPC_ARG_KEEPALIVE_TIMEOUT_MS, milliseconds(options.keepalive_timeout_s));
  builder.AddChannelArgument(GRPC_ARG_HTTP2_MIN_RECV_PING_INTERVAL_WITHOUT_DATA_MS, 10'000);  // clients may ping
  if (options.max_connection_age_s > 0) {
    builder.AddChannelArgument(GRPC_ARG_MAX_CONNECTION_AGE_MS, milliseconds(options.max_connection_age_s));
    builder.AddChannelArgument(GRPC_ARG_MAX_CONNECTION_AGE_GRACE_MS, milliseconds(options.max_connection_age_grace_s));
  }
}

}  // namespace

std::unique_ptr<QuadifyServer> QuadifyServer::start(const ServerOptions& options, std::string& error,
                                                    ConvertFunction run, WarmUpFunction warm_up) {
  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();

  ServiceConfig config;
  config.worker_threads =
      options.worker_threads != 0 ? options.worker_threads : std::max(1u, std::thread::hardware_concurrency());
  config.max_triangles = options.max_triangles;
  config.max_response_bytes = std::min<size_t>(options.max_message_bytes, INT32_MAX);
  // 0 (all cores) resolved once here: the core would ask glibc, which reads /sys (three system calls), on every call.
  config.core_threads = options.core_threads != 0 ? options.core_threads
                                                  : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  config.max_queue = options.max_queue != 0 ? options.max_queue : 2 * config.worker_threads;
  config.max_inflight_triangles = options.max_inflight_triangles;
  config.worker_nice = options.worker_nice;
  config.inline_max_triangles = options.inline_max_triangles;

  const std::optional<ServerSecurity> security = make_server_security(options.security, error);
  if (!security) return nullptr;
  config.tokens = security->tokens;

  std::unique_ptr<QuadifyServer> server(new QuadifyServer());
  server->service_ = std::make_unique<ConverterService>(config, std::move(run));
  server->shutdown_grace_ = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(options.shutdown_grace_s));

  grpc::ServerBuilder builder;
  builder.AddListeningPort(options.listen, security->credentials, &server->port_);
  builder.AddChannelArgument(GRPC_ARG_ALLOW_REUSEPORT, 0);  // a port in use is an error, not a shared port
  add_connection_arguments(options, builder);
  const int max_bytes = static_cast<int>(std::min<size_t>(options.max_message_bytes, INT32_MAX));
  builder.SetMaxReceiveMessageSize(max_bytes);
  builder.SetMaxSendMessageSize(max_bytes);
  builder.RegisterService(server->service_.get());
  server->server_ = builder.BuildAndStart();
  if (!server->server_ || server->port_ == 0) {
    error = "cannot listen on " + options.listen + " (address in use, or not host:port?)";
    return nullptr;  // the destructor shuts down a server that started on port 0
  }
  if (warm_up) {
    server->set_serving(false);  // gRPC's default health service answers SERVING for "" until told otherwise
    // After Shutdown() the health service ignores SetServingStatus: a server stopped while warming up stays
    // NOT_SERVING.
    server->warm_up_ = std::thread([raw = server.get(), warm_up = std::move(warm_up)] {
      warm_up();
      raw->set_serving(true);
    });
  } else {
    server->set_serving(true);
  }
  spdlog::info(
      "listening on port {} ({}; {} workers at nice +{}, queue {}, max {} triangles, {} in flight, inline up to {} "
      "triangles, max message {} MiB)",
      server->port_, describe_security(options.security), config.worker_threads, config.worker_nice, config.max_queue,
      config.max_triangles, config.max_inflight_triangles > 0 ? std::to_string(config.max_inflight_triangles) : "any",
      config.inline_max_triangles, max_bytes >> 20);
  return server;
}

void QuadifyServer::set_serving(bool serving) {
  grpc::HealthCheckServiceInterface* health = server_->GetHealthCheckService();
  health->SetServingStatus("", serving);
  health->SetServingStatus(v1::MeshConverter::service_full_name(), serving);
}

void QuadifyServer::wait_until_serving() {
  if (warm_up_.joinable()) warm_up_.join();
}

void QuadifyServer::shutdown() {
  if (stopped_ || !server_) return;
  stopped_ = true;
  server_->GetHealthCheckService()->Shutdown();             // every service NOT_SERVING from now on
  wait_until_serving();                                     // a warm-up is bounded: let it end
  const size_t stalled = service_->drain(shutdown_grace_);  // admitted conversions finish and are answered
  if (stalled > 0) spdlog::warn("shutdown: {} calls still wait on their peers after the grace; closing them", stalled);
  // The answers are written, not yet read: closing a connection now would reset it under a client still reading
  // (the kernel drops what it has not delivered). gRPC has sent GOAWAY; clients hang up once they have read, and
  // whatever is still open after the grace is closed.
  server_->Shutdown(std::chrono::system_clock::now() +
                    std::chrono::duration_cast<std::chrono::system_clock::duration>(shutdown_grace_));
  server_->Wait();
}

QuadifyServer::~QuadifyServer() { shutdown(); }

}  // namespace quadify::server
