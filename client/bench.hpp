// `quadify bench`: a load generator. N clients share one channel and loop for S seconds: each picks a mesh and a
// request class, sends that class's prebuilt request, and records the latency and the status, judged against what the
// class should get. Malformed, deadline-limited and cancelled calls make the soak's mix of bad traffic. A client
// refused as busy (admission control) waits up to one typical conversion time of that mesh before its next call.
#pragma once

#include <grpcpp/support/byte_buffer.h>
#include <grpcpp/support/status.h>

#include <cstdint>
#include <string>
#include <vector>

#include "commands.hpp"
#include "quadify/v1/quadify.pb.h"

namespace CLI {
class App;
}

namespace quadify::client {

// The conversion settings are convert's (registered by main with convert's options); timeout_seconds, when set, is
// every call's deadline, and a valid call that misses it is unexpected.
struct BenchArgs : ConvertSettings {
  int clients = 4;
  double duration_seconds = 10;
  std::vector<std::string> meshes;
  double malformed_fraction = 0;  // of the requests, broken in one of malformed_variants' ways
  double cancel_fraction = 0;     // of the requests, half with a short deadline and half cancelled mid-call
  uint64_t seed = 1;
  std::string json;
};

// Adds the `bench` subcommand with its own options, filling `args`; run it with run_bench when it was given.
CLI::App* add_bench_command(CLI::App& app, BenchArgs& args);

// Prints the report (and writes --json). Exit 0 when every status was one its request class should get, 1 when any was
// not, 3 for an unreadable mesh, 4 when the server cannot be reached.
int run_bench(const BenchArgs& args);

// ---- the parts run_bench is made of, declared for the tests ----

// What a request is meant to provoke.
enum class RequestClass { kValid, kMalformed, kDeadline, kCancel };
inline constexpr int kRequestClasses = 4;
const char* class_name(RequestClass request_class);  // "valid", "malformed", "deadline", "cancel"

// A valid request broken in one way, and the fault the server must name for it.
struct MalformedRequest {
  std::string name;  // "index out of range", …
  v1::FaultKind fault;
  v1::ConvertRequest request;
};
// One variant per bad-input class, each made from `valid` (whose mesh must have at least two triangles).
std::vector<MalformedRequest> malformed_variants(const v1::ConvertRequest& valid);

// How a call ended, as the tables show it: the code's name ("OK", "INVALID_ARGUMENT", …), with admission control's
// refusal told apart from other RESOURCE_EXHAUSTED as "RESOURCE_EXHAUSTED:busy".
std::string outcome_label(const grpc::Status& status);

// Whether a status is one a request of this class should get. Every class may be refused as busy. valid: OK. malformed:
// INVALID_ARGUMENT whose fault report names `fault`. deadline: DEADLINE_EXCEEDED, or OK when the call finished in
// time. cancel: CANCELLED, or OK when it finished before the cancel. An OK whose response does not account for every
// input triangle (`response_consistent` false) is never expected.
bool is_expected(RequestClass request_class, const grpc::Status& status, v1::FaultKind fault,
                 bool response_consistent = true);

// True when the response's sources name each of the `input_triangles` triangles exactly once (a quad's two, a leftover
// triangle's one), or with the all-quad split at least once (a quad split from one triangle has −1 as its second):
// what every conversion must return, whatever the mesh.
bool response_accounts_for_input(const v1::ConvertResponse& response, uint64_t input_triangles, bool all_quad);

// How many values the packed fields `quads` (3) and `triangles` (4) of a serialized ConvertResponse hold, read from
// its wire bytes without parsing the message (a varint's last byte is its one byte below 0x80; every other field is
// skipped): what bench/small_client checks each response by. False when the bytes are not a well-formed message.
bool count_output_values(grpc::ByteBuffer& bytes, uint64_t& quad_values, uint64_t& triangle_values);

// The p-th percentile (0 < p ≤ 100) of ascending `sorted` by the nearest-rank rule; 0 when empty.
double percentile(const std::vector<double>& sorted, double p);

}  // namespace quadify::client
