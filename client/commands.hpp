// The client's subcommands, each returning the process's exit code.
#pragma once

#include <optional>
#include <string>

namespace quadify::client {

enum ExitCode : int {
  kExitOk = 0,
  kExitFailure = 1,      // anything else: the server failed internally, the output could not be written
  kExitUsage = 2,        // bad command line, field SPEC, or an option the server does not implement
  kExitBadInput = 3,     // unreadable mesh or samples file, or the server rejected the mesh (faults printed)
  kExitUnreachable = 4,  // no server at the address, or the call timed out
};

// $QUADIFY_SERVER, else 127.0.0.1:50051.
std::string default_server_address();
// What --server takes.
inline constexpr const char* kServerHelp =
    "server host:port, or a gRPC target: dns:///HOST:PORT (every address HOST resolves to) or "
    "ipv4:IP:PORT,IP:PORT,... (replicas; round-robin, a call retried on another when one is unavailable); "
    "default $QUADIFY_SERVER, else 127.0.0.1:50051";

// What a conversion is asked for and where it is sent: the options `convert` and `convert-batch` share.
struct ConvertSettings {
  std::string server = default_server_address();
  std::string field = "boundary";
  double weight = 0.5;
  std::string pairing = "greedy";
  double repair_max_cost = 0;  // 0: the core's default
  bool all_quad = false;
  int smooth = 0;
  std::string smoothing = "guarded";
  std::string averaging = "cross";
  double timeout_seconds = 0;  // 0: no deadline
};

struct ConvertArgs : ConvertSettings {
  std::string input, output;
  std::string metrics_json, svg;
};
int run_convert(const ConvertArgs& args);

struct MetricsArgs {
  std::string mesh;
  std::string field = "boundary";
  std::string averaging = "cross";
  std::string metrics_json;
};
int run_metrics(const MetricsArgs& args);

struct HealthArgs {
  std::string server = default_server_address();
  double timeout_seconds = 5;
};
int run_health(const HealthArgs& args);

}  // namespace quadify::client
