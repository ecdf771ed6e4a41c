// A lean load generator for small requests (issue 12 item 4; bench/small-requests): CLIENTS chains of Convert calls
// on one channel for SECONDS, each chain one call in flight, its next call started from the callback that ends the
// last (gRPC's callback API: no thread of our own per client, no hand-off to one). The request is serialized once and
// sent as bytes. The first response is parsed in full and must name each input triangle exactly once
// (response_accounts_for_input, as `quadify bench` checks every response); every later one must be OK with the same
// number of quads and of leftover triangles, which are counted in the wire bytes of those two packed fields without
// parsing the rest. Prints one JSON object with the fields of `quadify bench --json` that bench/small-requests reads.
// A call refused as busy (admission control; bench/small-requests admits one call per chain, and a server gives a
// call's place back before its client has the answer, so none is expected) is counted apart and called again at once.
// Exit 0 when every call was OK and as expected or refused as busy, 1 when any was not, 2 for bad usage, 3 for an
// unreadable mesh or field, 4 when the server cannot be reached. usage: small_client HOST:PORT MESH
// [FIELD_SPEC=uniform:30] [CLIENTS=16] [SECONDS=10]
#include <grpcpp/generic/generic_stub.h>
#include <grpcpp/grpcpp.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bench.hpp"
#include "mesh_case.hpp"
#include "quadify/process_memory.hpp"
#include "quadify/v1/quadify.grpc.pb.h"
#include "quadify/wire/convert.hpp"

using namespace quadify;
using Clock = std::chrono::steady_clock;

namespace {

constexpr char kConvertMethod[] = "/quadify.v1.MeshConverter/Convert";

struct Expected {
  uint64_t quad_values = 0, triangle_values = 0;
};

// One chain of calls: its next call starts when its last ends, until the end of the run.
struct Chain {
  grpc::GenericStub* stub;
  const grpc::ByteBuffer* request;
  const Expected* expected;
  Clock::time_point end;
  std::unique_ptr<grpc::ClientContext> context;
  grpc::ByteBuffer response;
  Clock::time_point start;
  std::vector<double> ok_ms;  // latency of each call answered OK as expected
  uint64_t calls = 0, busy = 0, unexpected = 0;
  std::string first_unexpected;
  std::function<void()> on_finished;  // called once, from the chain's last callback

  void start_call() {
    context = std::make_unique<grpc::ClientContext>();
    response.Clear();
    start = Clock::now();
    stub->UnaryCall(context.get(), kConvertMethod, grpc::StubOptions(), request, &response,
                    [this](grpc::Status status) { finished(status); });
  }

  void finished(const grpc::Status& status) {
    const auto now = Clock::now();
    ++calls;
    uint64_t quad_values = 0, triangle_values = 0;
    if (status.ok() && client::count_output_values(response, quad_values, triangle_values) &&
        quad_values == expected->quad_values && triangle_values == expected->triangle_values) {
      ok_ms.push_back(std::chrono::duration<double, std::milli>(now - start).count());
    } else if (client::outcome_label(status) == "RESOURCE_EXHAUSTED:busy") {
      ++busy;  // admission control's refusal, as `quadify bench` expects it too: counted, and called again
    } else if (unexpected++ == 0) {
      first_unexpected = status.ok() ? "OK with " + std::to_string(quad_values / 4) + " quads and " +
                                           std::to_string(triangle_values / 3) + " triangles"
                                     : std::to_string(status.error_code()) + ": " + status.error_message();
    }
    if (now < end) return start_call();
    on_finished();
  }
};

double sorted_percentile(std::vector<double>& ms, double p) {
  std::sort(ms.begin(), ms.end());
  return client::percentile(ms, p);
}

}  // namespace

int main(int argc, char** argv) {
  proto::tune_process_memory(argv);  // as the quadify client: freed memory reused, not faulted in again per call
  if (argc < 3 || argc > 6) {
    std::fprintf(stderr, "usage: small_client HOST:PORT MESH [FIELD_SPEC=uniform:30] [CLIENTS=16] [SECONDS=10]\n");
    return 2;
  }
  const std::string field_spec = argc > 3 ? argv[3] : "uniform:30";
  const int clients = argc > 4 ? std::atoi(argv[4]) : 16;
  const double seconds = argc > 5 ? std::atof(argv[5]) : 10;
  if (clients < 1 || !(seconds > 0)) {
    std::fprintf(stderr, "small_client: CLIENTS must be at least 1 and SECONDS above 0\n");
    return 2;
  }
  TriMesh mesh;
  ConvertOptions options;  // the CLI's defaults: repair
  if (const int failed = bench::load_mesh_case(argv[2], field_spec, mesh, options.field)) return failed;
  const std::string bytes = wire::to_proto(mesh, options).SerializeAsString();
  grpc::Slice slice(bytes);
  const grpc::ByteBuffer request(&slice, 1);  // shared by every call: its slices are reference-counted

  grpc::ChannelArguments channel_args;
  channel_args.SetMaxReceiveMessageSize(-1);
  channel_args.SetMaxSendMessageSize(-1);
  const auto channel = grpc::CreateCustomChannel(argv[1], grpc::InsecureChannelCredentials(), channel_args);
  if (!channel->WaitForConnected(std::chrono::system_clock::now() + std::chrono::seconds(10))) {
    std::fprintf(stderr, "small_client: cannot connect to %s\n", argv[1]);
    return 4;
  }
  grpc::GenericStub stub(channel);

  // The first response, checked in full: what every later one must match.
  Expected expected;
  {
    grpc::ClientContext context;
    grpc::ByteBuffer response;
    std::mutex mutex;
    std::condition_variable done_changed;
    bool done = false;
    grpc::Status status;
    stub.UnaryCall(&context, kConvertMethod, grpc::StubOptions(), &request, &response, [&](grpc::Status s) {
      std::lock_guard lock(mutex);
      status = std::move(s);
      done = true;
      done_changed.notify_one();
    });
    std::unique_lock lock(mutex);
    done_changed.wait(lock, [&] { return done; });
    v1::ConvertResponse parsed;
    if (!status.ok()) {
      std::fprintf(stderr, "small_client: the first call failed: %s\n", status.error_message().c_str());
      return status.error_code() == grpc::StatusCode::UNAVAILABLE ? 4 : 1;
    }
    if (!grpc::SerializationTraits<v1::ConvertResponse>::Deserialize(&response, &parsed).ok() ||
        !client::response_accounts_for_input(parsed, mesh.triangles.size(), options.all_quad)) {
      std::fprintf(stderr, "small_client: the first response does not account for the %zu input triangles\n",
                   mesh.triangles.size());
      return 1;
    }
    expected = {static_cast<uint64_t>(parsed.quads_size()), static_cast<uint64_t>(parsed.triangles_size())};
  }

  std::vector<Chain> chains(static_cast<size_t>(clients));
  std::mutex mutex;
  std::condition_variable all_finished;
  int running = clients;
  const auto run_start = Clock::now();
  const auto end = run_start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  for (Chain& chain : chains) {
    chain.stub = &stub;
    chain.request = &request;
    chain.expected = &expected;
    chain.end = end;
    chain.on_finished = [&] {
      std::lock_guard lock(mutex);
      if (--running == 0) all_finished.notify_one();
    };
  }
  for (Chain& chain : chains) chain.start_call();
  {
    std::unique_lock lock(mutex);
    all_finished.wait(lock, [&] { return running == 0; });
  }
  const double elapsed = std::chrono::duration<double>(Clock::now() - run_start).count();

  std::vector<double> ms;
  uint64_t calls = 0, busy = 0, unexpected = 0;
  std::string first_unexpected;
  for (Chain& chain : chains) {
    ms.insert(ms.end(), chain.ok_ms.begin(), chain.ok_ms.end());
    calls += chain.calls;
    busy += chain.busy;
    unexpected += chain.unexpected;
    if (first_unexpected.empty()) first_unexpected = chain.first_unexpected;
  }
  const nlohmann::json report = {
      {"clients", clients},
      {"elapsed_s", elapsed},
      {"requests", calls},
      {"conversions", ms.size()},
      {"conversions_per_s", static_cast<double>(ms.size()) / elapsed},
      {"refused_busy", busy},
      {"unexpected", unexpected},
      {"first_unexpected", first_unexpected},
      {"latency_ms",
       {{"p50", sorted_percentile(ms, 50)}, {"p95", sorted_percentile(ms, 95)}, {"p99", sorted_percentile(ms, 99)}}},
      {"meshes", {{{"file", argv[2]}, {"triangles", mesh.triangles.size()}, {"quads", expected.quad_values / 4}}}}};
  std::printf("%s\n", report.dump().c_str());
  return unexpected == 0 ? 0 : 1;
}
