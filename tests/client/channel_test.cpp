// The client's channel (rpc.cpp, target.cpp): target lists shuffled per process, round_robin over them, and
// retries on UNAVAILABLE, against in-process fake servers on port 0 that count the calls they see.
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <map>
#include <set>

#include "quadify/v1/quadify.grpc.pb.h"
#include "rpc.hpp"
#include "target.hpp"

namespace quadify::client {
namespace {

// Answers Convert with `failures_left` UNAVAILABLE (or `failure_code`) statuses, then OK; counts every call.
class CountingConverter final : public v1::MeshConverter::Service {
 public:
  explicit CountingConverter(int failures, grpc::StatusCode failure_code = grpc::StatusCode::UNAVAILABLE)
      : failures_left_(failures), failure_code_(failure_code) {}

  grpc::Status Convert(grpc::ServerContext*, const v1::ConvertRequest*, v1::ConvertResponse*) override {
    calls_.fetch_add(1);
    if (failures_left_.fetch_sub(1) > 0) return {failure_code_, "the fake server fails this attempt"};
    return grpc::Status::OK;
  }
  int calls() const { return calls_.load(); }

 private:
  std::atomic<int> failures_left_;
  const grpc::StatusCode failure_code_;
  std::atomic<int> calls_{0};
};

struct FakeServer {
  explicit FakeServer(int failures, grpc::StatusCode code = grpc::StatusCode::UNAVAILABLE) : service(failures, code) {
    grpc::ServerBuilder builder;
    builder.AddListeningPort("127.0.0.1:0", grpc::InsecureServerCredentials(), &port);
    builder.SetMaxReceiveMessageSize(-1);
    builder.RegisterService(&service);
    server = builder.BuildAndStart();
  }
  ~FakeServer() { server->Shutdown(std::chrono::system_clock::now()); }
  std::string address() const { return "127.0.0.1:" + std::to_string(port); }

  CountingConverter service;
  int port = 0;
  std::unique_ptr<grpc::Server> server;
};

grpc::Status call_once(const std::shared_ptr<grpc::Channel>& channel) {
  auto stub = v1::MeshConverter::NewStub(channel);
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(20));
  v1::ConvertRequest request;
  v1::ConvertResponse response;
  return stub->Convert(&context, request, &response);
}

TEST(ChannelRetries, UnavailableIsRetriedUntilTheFourthAttemptSucceeds) {
  FakeServer server(3);
  ASSERT_GT(server.port, 0);
  const auto channel = make_channel(server.address());
  const grpc::Status status = call_once(channel);
  EXPECT_TRUE(status.ok()) << status.error_message();
  EXPECT_EQ(server.service.calls(), 4);
}

TEST(ChannelRetries, AtMostFourAttempts) {
  FakeServer server(1000);
  const auto channel = make_channel(server.address());
  const grpc::Status status = call_once(channel);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::UNAVAILABLE);
  EXPECT_EQ(server.service.calls(), 4);
}

TEST(ChannelRetries, OtherCodesAreNotRetried) {
  for (const grpc::StatusCode code : {grpc::StatusCode::INVALID_ARGUMENT, grpc::StatusCode::INTERNAL,
                                      grpc::StatusCode::RESOURCE_EXHAUSTED, grpc::StatusCode::DEADLINE_EXCEEDED}) {
    FakeServer server(1000, code);
    const auto channel = make_channel(server.address());
    EXPECT_EQ(call_once(channel).error_code(), code);
    EXPECT_EQ(server.service.calls(), 1) << "code " << static_cast<int>(code);
  }
}

TEST(ChannelRetries, ALargeRequestIsRetriedToo) {
  // Larger than gRPC's default per-call retry buffer (256 KiB), which would commit the call to its first attempt.
  FakeServer server(2);
  const auto channel = make_channel(server.address());
  auto stub = v1::MeshConverter::NewStub(channel);
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(20));
  v1::ConvertRequest request;
  request.mutable_mesh()->mutable_coordinates()->Resize(1 << 20, 0.5);  // 8 MiB
  v1::ConvertResponse response;
  const grpc::Status status = stub->Convert(&context, request, &response);
  EXPECT_TRUE(status.ok()) << status.error_message();
  EXPECT_EQ(server.service.calls(), 3);
}

TEST(ChannelBalancing, RoundRobinReachesEveryAddressOfAnIpv4List) {
  FakeServer a(0), b(0), c(0);
  const auto channel = make_channel("ipv4:" + a.address() + "," + b.address() + "," + c.address());
  // pick_first (gRPC's default) would send every call to one address; round_robin reaches each once it is connected.
  for (int i = 0; i < 300 && (a.service.calls() == 0 || b.service.calls() == 0 || c.service.calls() == 0); ++i) {
    ASSERT_TRUE(call_once(channel).ok());
  }
  EXPECT_GT(a.service.calls(), 0);
  EXPECT_GT(b.service.calls(), 0);
  EXPECT_GT(c.service.calls(), 0);
}

TEST(ChannelBalancing, ADeadAddressInTheListIsSkipped) {
  FakeServer live(0);
  int dead_port = 0;
  {
    FakeServer gone(0);  // bound, then shut down: nothing listens on its port now
    dead_port = gone.port;
  }
  const auto channel = make_channel("ipv4:127.0.0.1:" + std::to_string(dead_port) + "," + live.address());
  for (int i = 0; i < 20; ++i) {
    const grpc::Status status = call_once(channel);
    ASSERT_TRUE(status.ok()) << "call " << i << ": " << status.error_message();
  }
  EXPECT_EQ(live.service.calls(), 20);
}

// --- shuffled_target

std::multiset<std::string> addresses_of(const std::string& list) {
  std::multiset<std::string> addresses;
  size_t begin = list.find(':') + 1;
  for (size_t comma; (comma = list.find(',', begin)) != std::string::npos; begin = comma + 1) {
    addresses.insert(list.substr(begin, comma - begin));
  }
  addresses.insert(list.substr(begin));
  return addresses;
}

TEST(ShuffledTarget, KeepsEveryAddressOfAList) {
  for (const std::string list : {"ipv4:127.0.0.1:1,127.0.0.1:2,127.0.0.1:3,127.0.0.1:2",
                                 "ipv6:[::1]:50051,[::1]:50052,[fe80::1]:7", "ipv4:10.0.0.1:50051"}) {
    std::mt19937_64 random(7);
    for (int i = 0; i < 20; ++i) {
      const std::string shuffled = shuffled_target(list, random);
      EXPECT_EQ(shuffled.substr(0, 5), list.substr(0, 5));
      EXPECT_EQ(addresses_of(shuffled), addresses_of(list)) << shuffled;
    }
  }
}

TEST(ShuffledTarget, LeavesOtherTargetsAlone) {
  std::mt19937_64 random(7);
  for (const std::string target : {"127.0.0.1:50051", "localhost:50051", "dns:///quadify.example:50051",
                                   "dns://8.8.8.8/quadify.example:50051", "unix:/run/quadify.sock", "[::1]:50051"}) {
    EXPECT_EQ(shuffled_target(target, random), target);
  }
}

TEST(ShuffledTarget, EveryAddressComesFirstInAFairShareOfOrders) {
  const std::string list = "ipv4:127.0.0.1:1,127.0.0.1:2,127.0.0.1:3";
  std::map<std::string, int> first;
  for (uint64_t seed = 0; seed < 300; ++seed) {
    std::mt19937_64 random(seed);
    const std::string shuffled = shuffled_target(list, random);
    first[shuffled.substr(5, shuffled.find(',') - 5)] += 1;
  }
  ASSERT_EQ(first.size(), 3u);
  for (const auto& [address, count] : first) EXPECT_GE(count, 70) << address;  // 100 expected of each
}

TEST(ShuffledTarget, SeedsItselfDifferentlyEachTime) {
  // Six addresses have 720 orders: 20 independently seeded shuffles that all agree would mean a fixed seed.
  const std::string list = "ipv4:127.0.0.1:1,127.0.0.1:2,127.0.0.1:3,127.0.0.1:4,127.0.0.1:5,127.0.0.1:6";
  std::set<std::string> orders;
  for (int i = 0; i < 20; ++i) orders.insert(shuffled_target(list));
  EXPECT_GT(orders.size(), 1u);
}

}  // namespace
}  // namespace quadify::client
