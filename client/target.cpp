#include "target.hpp"

#include <algorithm>
#include <vector>

namespace quadify::client {

const char* const kServiceConfigJson = R"json({
  "loadBalancingConfig": [{"round_robin": {}}],
  "methodConfig": [{
    "name": [{"service": "quadify.v1.MeshConverter"}, {"service": "grpc.health.v1.Health"}],
    "retryPolicy": {
      "maxAttempts": 4,
      "initialBackoff": "0.2s",
      "maxBackoff": "2s",
      "backoffMultiplier": 2,
      "retryableStatusCodes": ["UNAVAILABLE"]
    }
  }]
})json";

std::string shuffled_target(const std::string& target, std::mt19937_64& random) {
  const size_t colon = target.find(':');
  if (colon == std::string::npos) return target;
  const std::string scheme = target.substr(0, colon);
  if (scheme != "ipv4" && scheme != "ipv6") return target;
  std::vector<std::string> addresses;
  for (size_t begin = colon + 1;;) {
    const size_t comma = target.find(',', begin);
    addresses.push_back(target.substr(begin, comma == std::string::npos ? std::string::npos : comma - begin));
    if (comma == std::string::npos) break;
    begin = comma + 1;
  }
  std::shuffle(addresses.begin(), addresses.end(), random);
  std::string shuffled = scheme + ":";
  for (size_t i = 0; i < addresses.size(); ++i) shuffled += (i == 0 ? "" : ",") + addresses[i];
  return shuffled;
}

std::string shuffled_target(const std::string& target) {
  std::random_device device;
  std::mt19937_64 random((static_cast<uint64_t>(device()) << 32) | device());
  return shuffled_target(target, random);
}

}  // namespace quadify::client
