#include "server.hpp"

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/grpcpp.h>
#include <grpcpp/health_check_service_interface.h>
#include <spdlog/spdlog.h>

#include <thread>

namespace quadify::server {

std::unique_ptr<QuadifyServer> QuadifyServer::start(const ServerOptions& options, std::string& error) {
  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();

  ServiceConfig config;
  config.worker_threads =
      options.worker_threads != 0 ? options.worker_threads : std::max(1u, std::thread::hardware_concurrency());
  config.max_triangles = options.max_triangles;
  config.core_threads = options.core_threads;

  std::unique_ptr<QuadifyServer> server(new QuadifyServer());
  server->service_ = std::make_unique<ConverterService>(config);

  grpc::ServerBuilder builder;
  builder.AddListeningPort(options.listen, grpc::InsecureServerCredentials(), &server->port_);
  builder.AddChannelArgument(GRPC_ARG_ALLOW_REUSEPORT, 0);  // a port in use is an error, not a shared port
  const int max_bytes = static_cast<int>(std::min<size_t>(options.max_message_bytes, INT32_MAX));
  builder.SetMaxReceiveMessageSize(max_bytes);
  builder.SetMaxSendMessageSize(max_bytes);
  builder.RegisterService(server->service_.get());
  server->server_ = builder.BuildAndStart();
  if (!server->server_ || server->port_ == 0) {
    error = "cannot listen on " + options.listen + " (address in use, or not host:port?)";
    return nullptr;  // the destructor shuts down a server that started on port 0
  }
  grpc::HealthCheckServiceInterface* health = server->server_->GetHealthCheckService();
  health->SetServingStatus("", true);
  health->SetServingStatus(v1::MeshConverter::service_full_name(), true);
  spdlog::info("listening on port {} ({} workers, max {} triangles, max message {} MiB)", server->port_,
               config.worker_threads, config.max_triangles, max_bytes >> 20);
  return server;
}

void QuadifyServer::shutdown() {
  if (stopped_ || !server_) return;
  stopped_ = true;
  server_->GetHealthCheckService()->Shutdown();  // every service NOT_SERVING from now on
  server_->Shutdown();                           // no deadline: in-flight calls finish
  server_->Wait();
}

QuadifyServer::~QuadifyServer() { shutdown(); }

}  // namespace quadify::server
