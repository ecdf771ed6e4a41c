// Where the client sends its calls: gRPC target URIs, and the service config that balances and retries over them.
#pragma once

#include <random>
#include <string>

namespace quadify::client {

// round_robin over every address the target resolves to, and Convert and Health retried on UNAVAILABLE (both are
// idempotent): at most 4 attempts, waiting a random 0–0.2 s, 0–0.4 s, 0–0.8 s before the second, third and fourth.
extern const char* const kServiceConfigJson;

// The target gRPC is given for `target` ("host:port", "dns:///host:port", "ipv4:a:p,b:p,…", "ipv6:[a]:p,…", …):
// an ipv4: or ipv6: list with its addresses shuffled by `random`, anything else unchanged. gRPC 1.51's round_robin
// starts every new picker at the same place, so a fresh channel's first call goes to one of the first addresses to
// connect, on equal links the first ones listed: a script that runs one process per call would otherwise load the
// first replica with most calls.
std::string shuffled_target(const std::string& target, std::mt19937_64& random);

// shuffled_target seeded from std::random_device: a different order in every process.
std::string shuffled_target(const std::string& target);

}  // namespace quadify::client
