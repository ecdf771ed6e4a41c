// The service under load, with conversions the test holds at a gate: who waits, who is refused at once and why,
// a deadline that passes while queued, and a drain that answers every admitted call.
#include <grpcpp/generic/generic_stub.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <future>
#include <mutex>
#include <sstream>
#include <thread>

#include "fixtures.hpp"
#include "quadify/v1/quadify.grpc.pb.h"
#include "requests.hpp"
#include "server.hpp"

namespace quadify::server {
namespace {

// Conversions wait here until the test opens the gate; `started` counts those that reached the core.
class Gate {
 public:
  ConvertResult pass(TriMesh mesh, const ConvertOptions& options, const RunControl& control) {
    {
      std::unique_lock lock(mutex_);
      ++started_;
      nices_.push_back(getpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid))));
      changed_.notify_all();
      changed_.wait(lock, [this] { return open_; });
    }
    return convert(std::move(mesh), options, control);
  }
  void open() {
    std::lock_guard lock(mutex_);
    open_ = true;
    changed_.notify_all();
  }
  void wait_started(int n) {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [&] { return started_ >= n; });
  }
  int started() {
    std::lock_guard lock(mutex_);
    return started_;
  }
  std::vector<int> nices() {  // of the threads the conversions ran on, in the order they started
    std::lock_guard lock(mutex_);
    return nices_;
  }

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  int started_ = 0;
  std::vector<int> nices_;
  bool open_ = false;
};

class QueueTest : public ::testing::Test {
 protected:
  void SetUp() override {
    previous_logger_ = spdlog::default_logger();
    spdlog::set_default_logger(
        std::make_shared<spdlog::logger>("test", std::make_shared<spdlog::sinks::ostream_sink_mt>(log_)));
  }
  void TearDown() override {
    gate_.open();  // whatever a failed test left waiting
    server_.reset();
    spdlog::set_default_logger(previous_logger_);
  }

  void start(size_t workers, size_t max_queue, uint64_t max_inflight_triangles = 0, uint64_t inline_max_triangles = 0,
             uint64_t max_triangles = 1000) {
    ServerOptions options;
    options.inline_max_triangles = inline_max_triangles;
    options.listen = "127.0.0.1:0";
    options.worker_threads = workers;
    options.max_queue = max_queue;
    options.max_triangles = max_triangles;
    options.max_inflight_triangles = max_inflight_triangles;
    std::string error;
    server_ = QuadifyServer::start(options, error, [this](TriMesh m, const ConvertOptions& o, const RunControl& c) {
      return gate_.pass(std::move(m), o, c);
    });
    ASSERT_TRUE(server_) << error;
    stub_ = v1::MeshConverter::NewStub(
        grpc::CreateChannel("127.0.0.1:" + std::to_string(server_->port()), grpc::InsecureChannelCredentials()));
  }

  // A call on its own thread; `seconds` bounds it (a bound, not an assert).
  std::future<grpc::Status> call_async(v1::ConvertRequest request, double seconds = 60) {
    return std::async(std::launch::async, [this, request = std::move(request), seconds] {
      grpc::ClientContext context;
      context.set_deadline(
          std::chrono::system_clock::now() +
          std::chrono::duration_cast<std::chrono::system_clock::duration>(std::chrono::duration<double>(seconds)));
      v1::ConvertResponse response;
      return stub_->Convert(&context, request, &response);
    });
  }
  grpc::Status call(const v1::ConvertRequest& request) { return call_async(request).get(); }

  // Waits until n calls are admitted; fails (instead of hanging the suite) if that takes a minute.
  void wait_in_flight(size_t n) {
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::minutes(1);
    while (server_->in_flight() < n) {
      ASSERT_LT(std::chrono::steady_clock::now(), give_up)
          << "only " << server_->in_flight() << " of " << n << " calls admitted";
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }

  // With one worker and one queue place: a call held at the gate on the worker, and a second queued behind it.
  std::pair<std::future<grpc::Status>, std::future<grpc::Status>> hold_worker_and_queue(
      const v1::ConvertRequest& request) {
    auto running = call_async(request);
    gate_.wait_started(1);
    auto queued = call_async(request);
    wait_in_flight(2);
    return {std::move(running), std::move(queued)};
  }

  static void expect_busy(const grpc::Status& refused) {
    EXPECT_EQ(refused.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
    EXPECT_EQ(refused.error_message().rfind("server busy", 0), 0u) << refused.error_message();
  }

  std::string log() {
    spdlog::default_logger()->flush();
    return log_.str();
  }
  // Waits until the log has `text`; fails (instead of hanging the suite) if that takes a minute.
  void wait_logged(const std::string& text) {
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::minutes(1);
    while (log().find(text) == std::string::npos) {
      ASSERT_LT(std::chrono::steady_clock::now(), give_up) << "not logged: " << text << "\n" << log();
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }

  Gate gate_;
  std::ostringstream log_;
  std::shared_ptr<spdlog::logger> previous_logger_;
  std::unique_ptr<QuadifyServer> server_;
  std::unique_ptr<v1::MeshConverter::Stub> stub_;
};

const v1::ConvertRequest kSmall = request_for(testing::structured_grid(3, 3));  // 18 triangles

// One worker held, one call queued: the third call is refused while the other two still wait. Were it queued,
// it would wait for the gate, which opens only after it returned: it would end DEADLINE_EXCEEDED instead.
TEST_F(QueueTest, CallBeyondTheQueueIsRefusedAtOnceAsBusy) {
  start(1, 1);
  auto [running, queued] = hold_worker_and_queue(kSmall);
  expect_busy(call(kSmall));
  EXPECT_EQ(gate_.started(), 1);
  gate_.open();
  EXPECT_TRUE(running.get().ok());
  EXPECT_TRUE(queued.get().ok());
  EXPECT_TRUE(call(kSmall).ok());  // the places are free again
}

// The same with --inline-max-triangles: the first call converts on the gRPC thread that read it (the worker is
// idle), and holds the only place; the second waits for it rather than convert beside it; the third is refused at
// once though a gRPC thread is held converting; and all answer once the gate opens.
TEST_F(QueueTest, InlineConversionsKeepTheWorkersLimitAndTheQueue) {
  start(1, 1, 0, 1000);
  auto [running, queued] = hold_worker_and_queue(kSmall);
  expect_busy(call(kSmall));
  EXPECT_EQ(gate_.started(), 1) << "a second conversion started beside the first";
  gate_.open();
  EXPECT_TRUE(running.get().ok());
  EXPECT_TRUE(queued.get().ok());
  EXPECT_TRUE(call(kSmall).ok());
  const std::vector<int> nices = gate_.nices();
  ASSERT_EQ(nices.size(), 3u);
  const int ours = getpriority(PRIO_PROCESS, 0);
  EXPECT_EQ(nices[0], ours) << "the first ran on a worker (--worker-nice 10), not on gRPC's thread";
  EXPECT_EQ(nices[1], std::min(ours + 10, 19)) << "the queued one waits for a worker";
}

// By default a small request converts on gRPC's thread (at its priority) and a larger one on a worker (--worker-nice
// 10 lower); the gate records the priority of the thread each conversion ran on.
TEST_F(QueueTest, DefaultServerConvertsSmallRequestsOnGrpcsThreadAndLargerOnesOnAWorker) {
  start(1, 1, 0, ServerOptions().inline_max_triangles, 10'000);
  gate_.open();
  const uint64_t bound = ServerOptions().inline_max_triangles;
  ASSERT_GT(bound, 18u) << "the default converts every request on a worker";
  ASSERT_LT(bound, 5000u);
  EXPECT_TRUE(call(kSmall).ok());                                         // 18 triangles
  EXPECT_TRUE(call(request_for(testing::structured_grid(50, 50))).ok());  // 5000
  const std::vector<int> nices = gate_.nices();
  ASSERT_EQ(nices.size(), 2u);
  const int ours = getpriority(PRIO_PROCESS, 0);
  EXPECT_EQ(nices[0], ours) << "the small request waited for a worker";
  EXPECT_EQ(nices[1], std::min(ours + 10, 19)) << "the larger request held gRPC's thread";
}

// A call's place is given back when it is answered, not when gRPC is done with it: two calls whose clients send
// their requests and never read the answers (larger than the 64 KiB a stream may have unread) fill neither place.
// Were the places held until gRPC is done with those calls, which waits for the answers to be read, the third
// call would be refused as busy.
TEST_F(QueueTest, AnsweredCallsHoldNoPlaceWhileTheirAnswersAreUnread) {
  start(1, 1, 0, 0, 100'000);
  gate_.open();
  const v1::ConvertRequest large = request_for(testing::structured_grid(100, 100));  // 20 000 triangles
  const std::string bytes = large.SerializeAsString();
  grpc::ChannelArguments arguments;
  arguments.SetInt(GRPC_ARG_HTTP2_BDP_PROBE, 0);  // no larger window than the initial 64 KiB
  grpc::GenericStub generic(grpc::CreateCustomChannel("127.0.0.1:" + std::to_string(server_->port()),
                                                      grpc::InsecureChannelCredentials(), arguments));
  grpc::CompletionQueue queue;
  std::vector<std::unique_ptr<grpc::ClientContext>> contexts;
  std::vector<std::unique_ptr<grpc::GenericClientAsyncReaderWriter>> streams;
  for (int i = 0; i < 2; ++i) {
    contexts.push_back(std::make_unique<grpc::ClientContext>());
    streams.push_back(generic.PrepareCall(contexts.back().get(), "/quadify.v1.MeshConverter/Convert", &queue));
    void* tag = nullptr;
    bool ok = false;
    streams.back()->StartCall(nullptr);
    ASSERT_TRUE(queue.Next(&tag, &ok) && ok);
    grpc::Slice slice(bytes);
    streams.back()->WriteLast(grpc::ByteBuffer(&slice, 1), grpc::WriteOptions(), nullptr);
    ASSERT_TRUE(queue.Next(&tag, &ok) && ok);
    wait_logged("convert id=" + std::to_string(i + 1) + " peer=");  // converted: logged just before it is answered
  }
  // Answered a moment after the log line; 10 s bounds the wait for a place that is never given back.
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (server_->in_flight() > 0 && std::chrono::steady_clock::now() < give_up) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  EXPECT_EQ(server_->in_flight(), 0u);
  EXPECT_TRUE(call(kSmall).ok()) << "an unread answer held a place";
  for (auto& context : contexts) context->TryCancel();
  queue.Shutdown();
  void* tag = nullptr;
  bool ok = false;
  while (queue.Next(&tag, &ok)) {
  }
}

// Over --max-triangles is refused without waiting for the busy worker.
// The refusal comes from the call's metadata alone: this call opens Convert and never sends its request. A server
// that read the request before deciding (as gRPC does for a unary handler) would wait for it until the deadline,
// and a large upload would be received in full only to be refused.
TEST_F(QueueTest, BusyServerRefusesBeforeTheRequestIsSent) {
  start(1, 1);
  auto running = call_async(kSmall);
  gate_.wait_started(1);
  auto queued = call_async(kSmall);
  wait_in_flight(2);

  grpc::CompletionQueue queue;
  grpc::GenericStub generic(
      grpc::CreateChannel("127.0.0.1:" + std::to_string(server_->port()), grpc::InsecureChannelCredentials()));
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(30));
  auto stream = generic.PrepareCall(&context, "/quadify.v1.MeshConverter/Convert", &queue);
  void* tag = nullptr;
  bool ok = false;
  stream->StartCall(reinterpret_cast<void*>(1));
  ASSERT_TRUE(queue.Next(&tag, &ok));
  grpc::Status status;
  stream->Finish(&status, reinterpret_cast<void*>(2));
  ASSERT_TRUE(queue.Next(&tag, &ok));
  EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << status.error_message();
  EXPECT_EQ(status.error_message().rfind("server busy", 0), 0u) << status.error_message();
  EXPECT_NE(log().find("triangles_in=- "), std::string::npos) << "logged as refused unread: " << log();
  queue.Shutdown();
  while (queue.Next(&tag, &ok)) {
  }
  gate_.open();
  EXPECT_TRUE(running.get().ok());
  EXPECT_TRUE(queued.get().ok());
}

TEST_F(QueueTest, TooManyTrianglesIsRefusedBeforeQueueing) {
  start(1, 4);
  auto running = call_async(kSmall);
  gate_.wait_started(1);
  const grpc::Status refused = call(request_for(testing::structured_grid(30, 30)));  // 1800 > 1000
  EXPECT_EQ(refused.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_NE(refused.error_message().find("--max-triangles"), std::string::npos) << refused.error_message();
  EXPECT_EQ(gate_.started(), 1);
  gate_.open();
  EXPECT_TRUE(running.get().ok());
}

// The budget counts the triangles of every admitted call; a call that would pass it is refused as busy.
TEST_F(QueueTest, TriangleBudgetRefusesWhatWouldPassIt) {
  start(2, 4, 600);
  auto first = call_async(request_for(testing::structured_grid(20, 10)));  // 400 triangles
  gate_.wait_started(1);
  const grpc::Status refused = call(request_for(testing::structured_grid(15, 10)));  // 300: 700 > 600
  EXPECT_EQ(refused.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_NE(refused.error_message().find("--max-inflight-triangles 600"), std::string::npos) << refused.error_message();
  auto fits = call_async(request_for(testing::structured_grid(10, 10)));  // 200: 600 fits
  gate_.wait_started(2);
  gate_.open();
  EXPECT_TRUE(first.get().ok());
  EXPECT_TRUE(fits.get().ok());
}

// A request whose deadline passes while it waits is answered without reaching the core. The client sees
// DEADLINE_EXCEEDED from its own clock either way; the server's log line and the gate's count show its path.
TEST_F(QueueTest, DeadlinePassedWhileQueuedIsNeverStarted) {
  start(1, 4);
  auto running = call_async(kSmall);
  gate_.wait_started(1);
  // Long enough to reach the queue on a loaded or sanitized machine, and it still passes while the worker is held.
  auto late = call_async(kSmall, 1.0);
  wait_in_flight(2);
  EXPECT_EQ(late.get().error_code(), grpc::StatusCode::DEADLINE_EXCEEDED);
  // The server's copy of the deadline was set when the call arrived, a little after the client's: let it pass too
  // before the worker is freed, or the worker could still find the call in time.
  std::this_thread::sleep_for(std::chrono::seconds(1));
  gate_.open();
  EXPECT_TRUE(running.get().ok());
  while (server_->in_flight() > 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  EXPECT_EQ(gate_.started(), 1);
  EXPECT_NE(log().find("convert id=2 "), std::string::npos) << log();
  EXPECT_NE(log().find("status=DEADLINE_EXCEEDED error=\"deadline exceeded while queued\""), std::string::npos)
      << log();
}

// shutdown() answers the admitted calls (the running one converts, the queued one too) and refuses new ones.
TEST_F(QueueTest, ShutdownAnswersEveryAdmittedCallAndRefusesNewOnes) {
  start(1, 1);  // full: until draining begins, a new call is refused as busy
  auto running = call_async(kSmall);
  gate_.wait_started(1);
  auto queued = call_async(kSmall);
  wait_in_flight(2);
  std::atomic<bool> stopped{false};
  std::thread stopper([&] {
    server_->shutdown();
    stopped = true;
  });
  // Draining has begun once a new call is refused (by the service, or by gRPC once it shut down).
  grpc::Status refused;
  do {
    refused = call(kSmall);
  } while (refused.error_code() == grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_EQ(refused.error_code(), grpc::StatusCode::UNAVAILABLE) << refused.error_message();
  EXPECT_FALSE(stopped.load());  // two admitted calls are still unanswered
  gate_.open();
  EXPECT_TRUE(running.get().ok());
  EXPECT_TRUE(queued.get().ok());
  stopper.join();
  EXPECT_TRUE(stopped.load());
  EXPECT_EQ(gate_.started(), 2);
}

}  // namespace
}  // namespace quadify::server
