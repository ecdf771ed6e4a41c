// The service on a real in-process server bound to port 0, driven through a real channel.
#include <grpcpp/generic/generic_stub.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <new>
#include <set>
#include <sstream>
#include <stdexcept>

#include "fixtures.hpp"
#include "grpc/health/v1/health.grpc.pb.h"
#include "quadify/v1/quadify.grpc.pb.h"
#include "requests.hpp"
#include "server.hpp"
#include "service.hpp"
#include "status_mapping.hpp"

namespace quadify::server {
namespace {

// Shoelace area of the response's elements, computed here from the raw arrays.
double response_area(const v1::ConvertResponse& r) {
  auto at = [&](uint32_t v) { return Point2(r.coordinates(2 * v), r.coordinates(2 * v + 1)); };
  auto polygon = [&](const auto& indices, int first, int n) {
    double twice = 0;
    for (int k = 0; k < n; ++k) {
      const Point2 a = at(indices[first + k]), b = at(indices[first + (k + 1) % n]);
      twice += a.x() * b.y() - a.y() * b.x();
    }
    return twice / 2;
  };
  double area = 0;
  for (int q = 0; q < r.quads_size(); q += 4) area += polygon(r.quads(), q, 4);
  for (int t = 0; t < r.triangles_size(); t += 3) area += polygon(r.triangles(), t, 3);
  return area;
}

class ServiceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ServerOptions options;
    options.listen = "127.0.0.1:0";
    options.worker_threads = 2;
    options.max_triangles = 1000;
    std::string error;
    server_ = QuadifyServer::start(options, error);
    ASSERT_TRUE(server_) << error;
    ASSERT_GT(server_->port(), 0);
    channel_ = grpc::CreateChannel("127.0.0.1:" + std::to_string(server_->port()), grpc::InsecureChannelCredentials());
    stub_ = v1::MeshConverter::NewStub(channel_);
  }

  grpc::Status call(const v1::ConvertRequest& request, v1::ConvertResponse& response) {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));  // a bound, not an assert
    return stub_->Convert(&context, request, &response);
  }

  std::unique_ptr<QuadifyServer> server_;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::MeshConverter::Stub> stub_;
};

TEST_F(ServiceTest, ConvertsAGridKeepingAreaAndUsingEveryTriangleOnce) {
  const TriMesh mesh = testing::perturbed_grid(8, 6, 0.2, 11);
  v1::ConvertResponse response;
  const grpc::Status status = call(request_for(mesh), response);
  ASSERT_TRUE(status.ok()) << status.error_message();

  EXPECT_NEAR(response_area(response), testing::area(mesh), 1e-9);
  EXPECT_EQ(response.metrics().quads(), static_cast<uint64_t>(response.quads_size() / 4));
  EXPECT_EQ(response.metrics().triangles(), static_cast<uint64_t>(response.triangles_size() / 3));
  EXPECT_GT(response.quads_size(), 0);
  std::multiset<int32_t> used(response.quad_sources().begin(), response.quad_sources().end());
  used.insert(response.triangle_sources().begin(), response.triangle_sources().end());
  used.erase(-1);
  ASSERT_EQ(used.size(), mesh.triangles.size());
  for (int32_t t = 0; t < static_cast<int32_t>(mesh.triangles.size()); ++t) EXPECT_EQ(used.count(t), 1u) << t;
  EXPECT_EQ(response.stage_timings_size(), static_cast<int>(kStageCount));
  EXPECT_FALSE(response.request_id().empty());
}

TEST_F(ServiceTest, AllQuadLeavesNoTriangles) {
  v1::ConvertRequest request = request_for(testing::structured_grid(5, 5));
  request.mutable_options()->set_all_quad(true);
  v1::ConvertResponse response;
  ASSERT_TRUE(call(request, response).ok());
  EXPECT_EQ(response.triangles_size(), 0);
  EXPECT_NEAR(response_area(response), 25.0, 1e-9);
}

TEST_F(ServiceTest, InvalidMeshListsFaultsAndServerKeepsServing) {
  TriMesh mesh = testing::structured_grid(3, 3);
  mesh.triangles[4] = {0, 1, 99};  // out of range
  mesh.vertices.push_back(Point3(10, 10, 0));
  mesh.vertices.push_back(Point3(11, 11, 0));
  mesh.vertices.push_back(Point3(12, 12, 0));
  const Index n = static_cast<Index>(mesh.vertices.size());
  mesh.triangles.push_back({n - 3, n - 2, n - 1});  // collinear: zero area
  v1::ConvertResponse response;
  const grpc::Status status = call(request_for(mesh), response);
  ASSERT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  const v1::FaultReport report = faults_of(status);
  bool out_of_range = false, zero_area = false;
  for (const v1::Fault& fault : report.faults()) {
    out_of_range |= fault.kind() == v1::FAULT_INDEX_OUT_OF_RANGE && fault.index() == 4;
    zero_area |=
        fault.kind() == v1::FAULT_ZERO_AREA && fault.index() == static_cast<int64_t>(mesh.triangles.size() - 1);
  }
  EXPECT_TRUE(out_of_range) << status.error_message();
  EXPECT_TRUE(zero_area) << status.error_message();

  v1::ConvertResponse good;
  EXPECT_TRUE(call(request_for(testing::structured_grid(2, 2)), good).ok());
}

TEST_F(ServiceTest, MalformedRequestIsInvalidArgument) {
  v1::ConvertRequest request = request_for(testing::structured_grid(2, 2));
  request.mutable_mesh()->add_triangles(1);
  v1::ConvertResponse response;
  const grpc::Status status = call(request, response);
  ASSERT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  ASSERT_EQ(faults_of(status).faults_size(), 1);
  EXPECT_EQ(faults_of(status).faults(0).kind(), v1::FAULT_MALFORMED_REQUEST);
}

TEST_F(ServiceTest, BadWeightIsInvalidArgument) {
  v1::ConvertRequest request = request_for(testing::structured_grid(2, 2));
  request.mutable_field()->set_weight(1.5);
  v1::ConvertResponse response;
  const grpc::Status status = call(request, response);
  ASSERT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  ASSERT_GE(faults_of(status).faults_size(), 1);
  EXPECT_EQ(faults_of(status).faults(0).kind(), v1::FAULT_BAD_WEIGHT);
}

TEST_F(ServiceTest, TooManyTrianglesIsResourceExhausted) {
  v1::ConvertResponse response;
  const grpc::Status status = call(request_for(testing::structured_grid(30, 30)), response);  // 1800 > 1000
  EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_NE(status.error_message().find("1800"), std::string::npos);
}

// Repair and optimal pairing keep every triangle exactly once and never leave more triangles than greedy.
TEST_F(ServiceTest, PairingStrategiesLeaveNoMoreTrianglesThanGreedy) {
  const TriMesh mesh = testing::perturbed_grid(12, 9, 0.3, 5);
  v1::ConvertRequest request = request_for(mesh);
  v1::ConvertResponse greedy;
  ASSERT_TRUE(call(request, greedy).ok());
  for (const v1::PairingStrategy pairing : {v1::PAIRING_REPAIR, v1::PAIRING_OPTIMAL}) {
    request.mutable_options()->set_pairing(pairing);
    v1::ConvertResponse response;
    const grpc::Status status = call(request, response);
    ASSERT_TRUE(status.ok()) << pairing << ": " << status.error_message();
    EXPECT_LE(response.triangles_size(), greedy.triangles_size()) << pairing;
    EXPECT_NEAR(response_area(response), testing::area(mesh), 1e-9) << pairing;
    std::multiset<int32_t> used(response.quad_sources().begin(), response.quad_sources().end());
    used.insert(response.triangle_sources().begin(), response.triangle_sources().end());
    used.erase(-1);
    EXPECT_EQ(used.size(), mesh.triangles.size()) << pairing;
    EXPECT_EQ(std::set<int32_t>(used.begin(), used.end()).size(), mesh.triangles.size()) << pairing;
  }
}

TEST_F(ServiceTest, HealthReportsServingForTheServerAndTheService) {
  auto health = grpc::health::v1::Health::NewStub(channel_);
  for (const std::string service : {"", "quadify.v1.MeshConverter"}) {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(30));
    grpc::health::v1::HealthCheckRequest request;
    request.set_service(service);
    grpc::health::v1::HealthCheckResponse response;
    ASSERT_TRUE(health->Check(&context, request, &response).ok()) << service;
    EXPECT_EQ(response.status(), grpc::health::v1::HealthCheckResponse::SERVING) << service;
  }
}

// Server reflection, spoken at the byte level (the reflection proto is not installed): list_services.
TEST_F(ServiceTest, ReflectionListsTheServices) {
  grpc::CompletionQueue queue;
  grpc::GenericStub stub(channel_);
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(30));
  auto call = stub.PrepareCall(&context, "/grpc.reflection.v1alpha.ServerReflection/ServerReflectionInfo", &queue);
  auto step = [&](auto start) {
    void* tag = nullptr;
    bool ok = false;
    start(reinterpret_cast<void*>(1));
    return queue.Next(&tag, &ok) && ok;
  };
  ASSERT_TRUE(step([&](void* tag) { call->StartCall(tag); }));
  const std::string list_services("\x3a\x00", 2);  // field 7 (list_services), empty string
  grpc::Slice slice(list_services);
  grpc::ByteBuffer request(&slice, 1);
  ASSERT_TRUE(step([&](void* tag) { call->Write(request, tag); }));
  ASSERT_TRUE(step([&](void* tag) { call->WritesDone(tag); }));
  grpc::ByteBuffer response;
  ASSERT_TRUE(step([&](void* tag) { call->Read(&response, tag); }));
  grpc::Status status;
  ASSERT_TRUE(step([&](void* tag) { call->Finish(&status, tag); }));
  EXPECT_TRUE(status.ok()) << status.error_message();
  std::vector<grpc::Slice> slices;
  ASSERT_TRUE(response.Dump(&slices).ok());
  std::string bytes;
  for (const grpc::Slice& s : slices) bytes.append(reinterpret_cast<const char*>(s.begin()), s.size());
  EXPECT_NE(bytes.find("quadify.v1.MeshConverter"), std::string::npos);
  EXPECT_NE(bytes.find("grpc.health.v1.Health"), std::string::npos);
  queue.Shutdown();
  void* tag = nullptr;
  bool ok = false;
  while (queue.Next(&tag, &ok)) {
  }
}

TEST(ServerLimits, MessageOverTheSizeLimitIsResourceExhausted) {
  ServerOptions options;
  options.listen = "127.0.0.1:0";
  options.max_message_bytes = 1u << 20;
  std::string error;
  auto server = QuadifyServer::start(options, error);
  ASSERT_TRUE(server) << error;
  grpc::ChannelArguments args;
  args.SetMaxSendMessageSize(-1);
  auto stub = v1::MeshConverter::NewStub(grpc::CreateCustomChannel("127.0.0.1:" + std::to_string(server->port()),
                                                                   grpc::InsecureChannelCredentials(), args));
  const v1::ConvertRequest request = request_for(testing::structured_grid(250, 250));  // 125 000 triangles, ~1.9 MB
  ASSERT_GT(request.ByteSizeLong(), size_t{1} << 20);
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
  v1::ConvertResponse response;
  EXPECT_EQ(stub->Convert(&context, request, &response).error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
}

// 10 000 zero-area triangles along a line: far more faults than trailers could list. A client with gRPC's default
// settings (8 KiB of metadata) still gets INVALID_ARGUMENT with the first faults and the total; asking for the
// faults in the response brings every fault: each of the 10 000 triangles named once as zero-area.
TEST(ServerFaults, TenThousandFaultsFitTheTrailersAndTheFullReportComesInTheResponse) {
  constexpr uint32_t kFaulty = 10'000;
  v1::ConvertRequest request;
  for (uint32_t i = 0; i < kFaulty + 2; ++i) {
    request.mutable_mesh()->add_coordinates(i);
    request.mutable_mesh()->add_coordinates(0);
  }
  for (uint32_t t = 0; t < kFaulty; ++t) {
    for (uint32_t k = 0; k < 3; ++k) request.mutable_mesh()->add_triangles(t + k);
  }
  ServerOptions options;
  options.listen = "127.0.0.1:0";
  options.worker_threads = 1;
  std::string error;
  auto server = QuadifyServer::start(options, error);
  ASSERT_TRUE(server) << error;
  auto stub = v1::MeshConverter::NewStub(
      grpc::CreateChannel("127.0.0.1:" + std::to_string(server->port()), grpc::InsecureChannelCredentials()));
  auto call = [&](v1::ConvertResponse& response) {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));  // a bound, not an assert
    return stub->Convert(&context, request, &response);
  };

  v1::ConvertResponse response;
  const grpc::Status status = call(response);
  ASSERT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << status.error_message().substr(0, 300);
  // Well under gRPC's 8 KiB default (which clients enforce with some probability past it): at most half, with the
  // details counted as sent, base64-encoded.
  const size_t trailer_bytes = status.error_message().size() + (status.error_details().size() + 2) / 3 * 4;
  EXPECT_LE(trailer_bytes, size_t{4096});
  const v1::FaultReport first = faults_of(status);
  EXPECT_GE(first.total(), kFaulty);
  ASSERT_GT(first.faults_size(), 0);
  EXPECT_EQ(first.faults(0).kind(), v1::FAULT_ZERO_AREA);
  EXPECT_EQ(first.faults(0).index(), 0);
  EXPECT_NE(status.error_message().find(std::to_string(first.total()) + " faults"), std::string::npos);

  request.set_faults_in_response(true);
  const grpc::Status in_response = call(response);
  ASSERT_TRUE(in_response.ok()) << in_response.error_message();
  ASSERT_TRUE(response.has_faults());
  EXPECT_EQ(response.faults().total(), first.total());
  EXPECT_EQ(response.faults().faults_size(), static_cast<int>(first.total()));
  std::vector<int> zero_area_hits(kFaulty, 0);
  for (const v1::Fault& fault : response.faults().faults()) {
    if (fault.kind() != v1::FAULT_ZERO_AREA) continue;
    ASSERT_GE(fault.index(), 0);
    ASSERT_LT(fault.index(), kFaulty);
    ++zero_area_hits[static_cast<size_t>(fault.index())];
  }
  EXPECT_EQ(std::count(zero_area_hits.begin(), zero_area_hits.end(), 1), kFaulty);
  EXPECT_EQ(response.quads_size(), 0);
  for (int i = 0; i < first.faults_size(); ++i) {  // the trailers' faults are the report's first ones
    EXPECT_EQ(response.faults().faults(i).index(), first.faults(i).index());
  }

  request = request_for(testing::structured_grid(2, 2));  // a valid request converts as usual
  request.set_faults_in_response(true);
  ASSERT_TRUE(call(response).ok());
  EXPECT_FALSE(response.has_faults());
  EXPECT_GT(response.quads_size(), 0);
}

TEST(ServerLimits, TakenPortIsAnError) {
  ServerOptions options;
  options.listen = "127.0.0.1:0";
  std::string error;
  auto first = QuadifyServer::start(options, error);
  ASSERT_TRUE(first) << error;
  options.listen = "127.0.0.1:" + std::to_string(first->port());
  EXPECT_EQ(QuadifyServer::start(options, error), nullptr);
  EXPECT_NE(error.find("cannot listen"), std::string::npos);
}

// The last-resort catch, reached through a real server: a conversion that throws, on purpose, whatever the test
// asks of it next; then the real one, to show the server still serves.
class FailingConversionTest : public ::testing::Test {
 protected:
  enum class Next { kConvert, kThrowRuntimeError, kThrowBadAlloc, kThrowNonStandard };

  void SetUp() override {
    // Log lines into a string, to check the failure is logged; the default logger is restored after.
    previous_logger_ = spdlog::default_logger();
    spdlog::set_default_logger(
        std::make_shared<spdlog::logger>("test", std::make_shared<spdlog::sinks::ostream_sink_mt>(log_)));
    ServiceConfig config;
    config.worker_threads = 1;
    service_ = std::make_unique<ConverterService>(
        config, [this](TriMesh mesh, const ConvertOptions& options, const RunControl& control) {
          switch (next_.load()) {
            case Next::kThrowRuntimeError:
              throw std::runtime_error("injected failure");
            case Next::kThrowBadAlloc:
              throw std::bad_alloc();
            case Next::kThrowNonStandard:
              throw 42;
            case Next::kConvert:
              break;
          }
          return convert(std::move(mesh), options, control);
        });
    grpc::ServerBuilder builder;
    builder.AddListeningPort("127.0.0.1:0", grpc::InsecureServerCredentials(), &port_);
    builder.RegisterService(service_.get());
    server_ = builder.BuildAndStart();
    ASSERT_TRUE(server_);
    ASSERT_GT(port_, 0);
    stub_ = v1::MeshConverter::NewStub(
        grpc::CreateChannel("127.0.0.1:" + std::to_string(port_), grpc::InsecureChannelCredentials()));
  }

  void TearDown() override {
    if (server_) server_->Shutdown();
    spdlog::set_default_logger(previous_logger_);
  }

  grpc::Status call(Next next, v1::ConvertResponse& response) {
    next_ = next;
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));  // a bound, not an assert
    return stub_->Convert(&context, request_for(testing::structured_grid(3, 2)), &response);
  }

  std::string log() {
    spdlog::default_logger()->flush();
    return log_.str();
  }

  std::atomic<Next> next_{Next::kConvert};
  std::ostringstream log_;
  std::shared_ptr<spdlog::logger> previous_logger_;
  std::unique_ptr<ConverterService> service_;
  std::unique_ptr<grpc::Server> server_;  // declared after the service: destroyed before it
  int port_ = 0;
  std::unique_ptr<v1::MeshConverter::Stub> stub_;
};

TEST_F(FailingConversionTest, ExceptionIsInternalWithAMessageAndALogLineAndTheServerKeepsServing) {
  v1::ConvertResponse failed;
  const grpc::Status status = call(Next::kThrowRuntimeError, failed);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INTERNAL);
  EXPECT_NE(status.error_message().find("injected failure"), std::string::npos) << status.error_message();
  EXPECT_EQ(failed.quads_size(), 0);
  EXPECT_NE(log().find("convert failed unexpectedly: injected failure"), std::string::npos) << log();
  EXPECT_NE(log().find("status=INTERNAL"), std::string::npos) << log();

  // The next call converts: the 3 × 2 grid's 12 triangles come back as quads and triangles of the same area.
  v1::ConvertResponse response;
  const grpc::Status again = call(Next::kConvert, response);
  ASSERT_TRUE(again.ok()) << again.error_message();
  EXPECT_GT(response.quads_size(), 0);
  EXPECT_NEAR(response_area(response), 6.0, 1e-12);
}

TEST_F(FailingConversionTest, NonStandardExceptionIsInternalToo) {
  v1::ConvertResponse response;
  const grpc::Status status = call(Next::kThrowNonStandard, response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INTERNAL);
  EXPECT_FALSE(status.error_message().empty());
  EXPECT_NE(log().find("non-standard exception"), std::string::npos) << log();
  EXPECT_TRUE(call(Next::kConvert, response).ok());
}

// Out of memory is a limit of this server for this request, not a bug: RESOURCE_EXHAUSTED, as the proto says.
TEST_F(FailingConversionTest, OutOfMemoryIsResourceExhaustedAndTheServerKeepsServing) {
  v1::ConvertResponse failed;
  const grpc::Status status = call(Next::kThrowBadAlloc, failed);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_NE(status.error_message().find("memory"), std::string::npos) << status.error_message();
  EXPECT_NE(log().find("ran out of memory"), std::string::npos) << log();
  v1::ConvertResponse response;
  EXPECT_TRUE(call(Next::kConvert, response).ok());
  EXPECT_NEAR(response_area(response), 6.0, 1e-12);
}

TEST(HandleConvert, CancellationStopsTheCore) {
  ServiceConfig config;
  const v1::ConvertRequest request = request_for(testing::structured_grid(4, 4));
  v1::ConvertResponse response;
  CallState cancelled_by_client{[] { return true; }, [] { return false; }};
  EXPECT_EQ(handle_convert(v1::ConvertRequest(request), response, config, cancelled_by_client).error_code(),
            grpc::StatusCode::CANCELLED);
  CallState deadline{[] { return true; }, [] { return true; }};
  EXPECT_EQ(handle_convert(v1::ConvertRequest(request), response, config, deadline).error_code(),
            grpc::StatusCode::DEADLINE_EXCEEDED);
  EXPECT_EQ(response.quads_size(), 0);
}

// gRPC would fail a response over its send limit with "Sent message larger than max" and the client would blame
// its request: the handler measures the response and refuses it, naming it, at the first byte too many.
TEST(HandleConvert, AResponseOverTheMessageLimitIsRefusedNamingTheResponse) {
  const v1::ConvertRequest request = request_for(testing::structured_grid(6, 6));
  v1::ConvertResponse unlimited;
  ASSERT_TRUE(handle_convert(v1::ConvertRequest(request), unlimited, ServiceConfig{}, CallState{}).ok());
  const size_t bytes = unlimited.ByteSizeLong();  // the same conversion's response, measured by protobuf

  ServiceConfig config;
  config.max_response_bytes = bytes + kResponseReserve;
  v1::ConvertResponse fits;
  EXPECT_TRUE(handle_convert(v1::ConvertRequest(request), fits, config, CallState{}).ok());
  EXPECT_EQ(fits.quads_size(), unlimited.quads_size());

  config.max_response_bytes = bytes + kResponseReserve - 1;
  v1::ConvertResponse refused;
  const grpc::Status status = handle_convert(v1::ConvertRequest(request), refused, config, CallState{});
  EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_EQ(status.error_message().rfind("the response (36 quads)", 0), 0u) << status.error_message();
  EXPECT_EQ(refused.quads_size(), 0);  // nothing half-sent
}

TEST(HandleConvert, ThreeDimensionalPlanarMeshComesBackInItsPlane) {
  const TriMesh mesh = testing::structured_grid(2, 2);
  v1::ConvertRequest request;
  request.mutable_mesh()->set_dimension(3);
  for (const Point3& p : mesh.vertices) {
    request.mutable_mesh()->add_coordinates(p.x());
    request.mutable_mesh()->add_coordinates(p.y());
    request.mutable_mesh()->add_coordinates(2.5);
  }
  for (const auto& t : mesh.triangles) {
    for (const Index v : t) request.mutable_mesh()->add_triangles(v);
  }
  v1::ConvertResponse response;
  ASSERT_TRUE(handle_convert(std::move(request), response, ServiceConfig{}, CallState{}).ok());
  EXPECT_EQ(response.dimension(), 3u);
  ASSERT_EQ(response.coordinates_size() % 3, 0);
  for (int v = 0; v < response.coordinates_size() / 3; ++v) EXPECT_EQ(response.coordinates(3 * v + 2), 2.5);
}

}  // namespace
}  // namespace quadify::server
