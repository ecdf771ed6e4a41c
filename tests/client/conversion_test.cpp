// The CLI's conversion steps that need no server: what it refuses to send.
#include "conversion.hpp"

#include <gtest/gtest.h>

namespace quadify::client {
namespace {

// A request over the limit is refused before sending, naming its size and triangles; at the limit it goes. The
// limit stands in for gRPC's 2 GiB, which a test cannot afford to build.
TEST(RequestSize, OverTheMessageLimitIsRefusedNamingItsSizeAtTheLimitItGoes) {
  v1::ConvertRequest request;  // 400 triangles (the indices need not make a mesh: only the size counts)
  for (int i = 0; i < 1200; ++i) request.mutable_mesh()->add_triangles(i);
  for (int i = 0; i < 2400; ++i) request.mutable_mesh()->add_coordinates(0.5 * i);
  const size_t bytes = request.ByteSizeLong();
  ASSERT_GT(bytes, 400u * 3);  // at least a byte per index

  EXPECT_TRUE(check_request_size(bytes, 400, bytes).ok());
  const Outcome refused = check_request_size(bytes, 400, bytes - 1);
  EXPECT_EQ(refused.exit_code, kExitBadInput);
  EXPECT_NE(refused.message.find("400 triangles"), std::string::npos) << refused.message;
  EXPECT_NE(refused.message.find("2 GiB"), std::string::npos) << refused.message;

  // The size is said in GiB: 3 GiB against the real limit.
  const Outcome three = check_request_size(size_t{3} << 30, 150'000'000);
  EXPECT_NE(three.message.find("3.00 GiB"), std::string::npos) << three.message;
  EXPECT_TRUE(check_request_size(size_t{INT32_MAX}, 1).ok());
}

}  // namespace
}  // namespace quadify::client
