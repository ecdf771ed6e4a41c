// A burst of concurrent Convert calls from one C++ process, for bench/admission_burst.py: COUNT threads, each with its
// own connection, released together, each sending the same serialized ConvertRequest once (as bytes, serialized
// once up front, as the Python client of the script sends them). Prints one JSON object:
// {"results": [[STATUS_CODE, MS], ...]}: gRPC's numeric status code, and MS from the call's start to its status, as
// the client sees it (the script names the codes with grpcio's own table).
// usage: burst_client HOST:PORT REQUEST_FILE COUNT
#include <grpcpp/generic/generic_stub.h>
#include <grpcpp/grpcpp.h>

#include <barrier>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include "quadify/v1/quadify.grpc.pb.h"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: burst_client HOST:PORT REQUEST_FILE COUNT\n");
    return 2;
  }
  std::ifstream in(argv[2], std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  quadify::v1::ConvertRequest request;
  if (!in || !request.ParseFromString(bytes)) {
    std::fprintf(stderr, "burst_client: %s is not a serialized ConvertRequest\n", argv[2]);
    return 2;
  }
  const int count = std::stoi(argv[3]);

  const grpc::Slice slice(bytes);
  const grpc::ByteBuffer payload(&slice, 1);  // shared by every call: its slices are reference-counted
  std::vector<std::unique_ptr<grpc::GenericStub>> stubs;
  for (int k = 0; k < count; ++k) {
    grpc::ChannelArguments args;
    args.SetInt(GRPC_ARG_USE_LOCAL_SUBCHANNEL_POOL, 1);  // a connection of its own
    args.SetMaxSendMessageSize(-1);
    args.SetMaxReceiveMessageSize(-1);
    auto channel = grpc::CreateCustomChannel(argv[1], grpc::InsecureChannelCredentials(), args);
    if (!channel->WaitForConnected(std::chrono::system_clock::now() + std::chrono::seconds(30))) {
      std::fprintf(stderr, "burst_client: cannot connect to %s\n", argv[1]);
      return 4;
    }
    stubs.push_back(std::make_unique<grpc::GenericStub>(channel));
  }

  std::vector<std::pair<grpc::StatusCode, double>> results(count);
  std::barrier go(count);
  std::vector<std::thread> threads;
  for (int k = 0; k < count; ++k) {
    threads.emplace_back([&, k] {
      grpc::ClientContext context;
      context.set_deadline(std::chrono::system_clock::now() + std::chrono::minutes(10));
      grpc::CompletionQueue queue;
      grpc::ByteBuffer response;
      grpc::Status status;
      go.arrive_and_wait();
      const auto start = std::chrono::steady_clock::now();
      auto call = stubs[k]->PrepareUnaryCall(&context, "/quadify.v1.MeshConverter/Convert", payload, &queue);
      call->StartCall();
      call->Finish(&response, &status, &queue);
      void* tag = nullptr;
      bool ok = false;
      queue.Next(&tag, &ok);
      results[k] = {status.error_code(),
                    std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count()};
      queue.Shutdown();
      while (queue.Next(&tag, &ok)) {
      }
    });
  }
  for (auto& thread : threads) thread.join();
  std::printf("{\"results\": [");
  for (int k = 0; k < count; ++k) {
    std::printf("%s[%d, %.3f]", k ? ", " : "", static_cast<int>(results[k].first), results[k].second);
  }
  std::printf("]}\n");
  return 0;
}
