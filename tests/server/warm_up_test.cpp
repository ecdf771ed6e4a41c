// quadify-server's warm-up: the pages it touches are reused without faults, health is NOT_SERVING until it is
// done, and the first call after it converts exactly as on a server without one.
#include "warm_up.hpp"

#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <chrono>
#include <cstdlib>
#include <future>
#include <string>

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>

#include "fixtures.hpp"
#include "grpc/health/v1/health.grpc.pb.h"
#include "quadify/process_memory.hpp"
#include "quadify/v1/quadify.grpc.pb.h"
#include "requests.hpp"
#include "server.hpp"

// Sanitizers bring their own allocator (a freed block waits in a quarantine), which mallopt does not reach.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define QUADIFY_OWN_ALLOCATOR 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
#define QUADIFY_OWN_ALLOCATOR 1
#endif
#endif

namespace quadify::server {
namespace {

long minor_faults() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_minflt;
}

// Minor faults while writing one byte to each page of a new block of `bytes` (returned, to be freed by the caller).
long faults_touching(size_t bytes, char*& block) {
  const long before = minor_faults();
  block = static_cast<char*>(std::malloc(bytes));
  volatile char* const touch = block;
  for (size_t at = 0; at < bytes; at += 4096) touch[at] = 1;
  return minor_faults() - before;
}

TEST(PrefaultHeap, LaterAllocationsReuseItsPagesAndFreshOnesFault) {
#ifdef QUADIFY_OWN_ALLOCATOR
  GTEST_SKIP() << "a sanitizer's allocator does not reuse freed memory as glibc's does";
#endif
  proto::keep_freed_memory();  // what quadify-server sets first thing (the test process has no other use for the
                               // default)
  constexpr size_t kMiB = size_t{1} << 20;
  const size_t resident_before = resident_bytes();
  ASSERT_TRUE(prefault_heap(64 * kMiB, 2));
  EXPECT_GE(resident_bytes(), resident_before + 60 * kMiB);  // the pages stayed after the block was freed

  char* reused = nullptr;
  const long reused_faults = faults_touching(32 * kMiB, reused);  // fits in the prefaulted pages
  char* fresh = nullptr;
  const long fresh_faults = faults_touching(64 * kMiB, fresh);  // only 32 MiB of them are left: the heap grows
  std::free(fresh);
  std::free(reused);
  // 4 KiB pages: about 8192 fresh faults against none; with huge pages for malloc (GLIBC_TUNABLES) about 16 to 0.
  EXPECT_GT(fresh_faults, 0);
  EXPECT_LE(4 * reused_faults, fresh_faults) << reused_faults << " faults in prefaulted memory";
}

TEST(PrefaultHeap, NothingToTouchIsDone) { EXPECT_TRUE(prefault_heap(0, 2)); }

grpc::health::v1::HealthCheckResponse::ServingStatus health(grpc::Channel& channel, const std::string& service) {
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(30));
  grpc::health::v1::HealthCheckRequest request;
  request.set_service(service);
  grpc::health::v1::HealthCheckResponse response;
  const grpc::Status status =
      grpc::health::v1::Health::NewStub(std::shared_ptr<grpc::Channel>(&channel, [](grpc::Channel*) {
      }))->Check(&context, request, &response);
  EXPECT_TRUE(status.ok()) << service << ": " << status.error_message();
  return response.status();
}

ServerOptions loopback() {
  ServerOptions options;
  options.listen = "127.0.0.1:0";
  options.worker_threads = 1;
  return options;
}

std::shared_ptr<grpc::Channel> channel_to(const QuadifyServer& server) {
  return grpc::CreateChannel("127.0.0.1:" + std::to_string(server.port()), grpc::InsecureChannelCredentials());
}

TEST(ServerWarmUp, HealthIsNotServingUntilTheWarmUpIsDone) {
  std::promise<void> release;
  std::shared_future<void> released = release.get_future().share();
  std::promise<void> begun;
  std::string error;
  auto server = QuadifyServer::start(loopback(), error, &quadify::convert, [&] {
    begun.set_value();
    released.wait();
  });
  ASSERT_TRUE(server) << error;
  begun.get_future().wait();
  auto channel = channel_to(*server);
  using grpc::health::v1::HealthCheckResponse;
  for (const std::string service : {"", "quadify.v1.MeshConverter"}) {
    EXPECT_EQ(health(*channel, service), HealthCheckResponse::NOT_SERVING) << "during the warm-up: " << service;
  }
  release.set_value();
  server->wait_until_serving();
  for (const std::string service : {"", "quadify.v1.MeshConverter"}) {
    EXPECT_EQ(health(*channel, service), HealthCheckResponse::SERVING) << "after the warm-up: " << service;
  }
}

// Every field of the response but the id and the timings, which differ from call to call.
std::string without_id_and_timings(v1::ConvertResponse response) {
  response.clear_request_id();
  response.clear_stage_timings();
  response.clear_total_ms();
  std::string bytes;
  google::protobuf::io::StringOutputStream stream(&bytes);
  google::protobuf::io::CodedOutputStream coded(&stream);
  coded.SetSerializationDeterministic(true);
  response.SerializeToCodedStream(&coded);
  return bytes;
}

TEST(ServerWarmUp, TheFirstCallAfterAPrefaultConvertsAsWithoutOne) {
  const v1::ConvertRequest request = request_for(testing::perturbed_grid(24, 20, 0.25, 5));
  std::string responses[2];
  for (const bool warm : {false, true}) {
    std::string error;
    WarmUpFunction warm_up;
    if (warm) warm_up = [] { prefault_heap(size_t{16} << 20, 2); };
    auto server = QuadifyServer::start(loopback(), error, &quadify::convert, warm_up);
    ASSERT_TRUE(server) << error;
    server->wait_until_serving();
    auto stub = v1::MeshConverter::NewStub(channel_to(*server));
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
    v1::ConvertResponse response;
    const grpc::Status status = stub->Convert(&context, request, &response);
    ASSERT_TRUE(status.ok()) << status.error_message();
    ASSERT_GT(response.quads_size(), 0);
    responses[warm] = without_id_and_timings(response);
  }
  EXPECT_EQ(responses[1], responses[0]);
}

}  // namespace
}  // namespace quadify::server
