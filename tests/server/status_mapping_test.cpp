#include "status_mapping.hpp"

#include <gtest/gtest.h>

#include "quadify/wire/faults.hpp"

namespace quadify::server {
namespace {

TEST(StatusMapping, CodesMapOneToOne) {
  EXPECT_TRUE(to_grpc_status(Status::ok(), false).ok());
  EXPECT_EQ(to_grpc_status(Status::cancelled("x"), false).error_code(), grpc::StatusCode::CANCELLED);
  EXPECT_EQ(to_grpc_status(Status::cancelled("x"), true).error_code(), grpc::StatusCode::DEADLINE_EXCEEDED);
  EXPECT_EQ(to_grpc_status({StatusCode::kResourceExhausted, "big"}, false).error_code(),
            grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_EQ(to_grpc_status({StatusCode::kUnimplemented, "pairing: repair"}, false).error_code(),
            grpc::StatusCode::UNIMPLEMENTED);
  EXPECT_EQ(to_grpc_status({StatusCode::kInternal, "bug"}, false).error_code(), grpc::StatusCode::INTERNAL);
}

TEST(StatusMapping, InvalidArgumentCarriesEveryFault) {
  const Status status = Status::invalid(
      {{FaultKind::kZeroArea, 7, "triangle 7 has zero area"}, {FaultKind::kBadWeight, -1, "weight 2 not in [0, 1]"}},
      2);
  const grpc::Status mapped = to_grpc_status(status, false);
  ASSERT_EQ(mapped.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(mapped.error_message().find("FAULT_ZERO_AREA 7: triangle 7 has zero area"), std::string::npos)
      << mapped.error_message();

  v1::RpcStatus details;
  ASSERT_TRUE(details.ParseFromString(mapped.error_details()));
  EXPECT_EQ(details.code(), static_cast<int>(grpc::StatusCode::INVALID_ARGUMENT));
  ASSERT_EQ(details.details_size(), 1);
  EXPECT_EQ(details.details(0).type_url(), wire::kFaultReportTypeUrl);
  v1::FaultReport report;
  ASSERT_TRUE(report.ParseFromString(details.details(0).value()));
  EXPECT_EQ(report.total(), 2u);
  ASSERT_EQ(report.faults_size(), 2);
  EXPECT_EQ(report.faults(0).kind(), v1::FAULT_ZERO_AREA);
  EXPECT_EQ(report.faults(0).index(), 7);
  EXPECT_EQ(report.faults(1).kind(), v1::FAULT_BAD_WEIGHT);
  EXPECT_EQ(report.faults(1).index(), -1);
}

TEST(StatusMapping, TotalCountsFaultsBeyondTheListed) {
  std::vector<Fault> faults;
  for (int i = 0; i < 100; ++i) faults.push_back({FaultKind::kZeroArea, i, "zero"});
  const grpc::Status mapped = to_grpc_status(Status::invalid(faults, 250), false);
  v1::RpcStatus details;
  ASSERT_TRUE(details.ParseFromString(mapped.error_details()));
  v1::FaultReport report;
  ASSERT_TRUE(report.ParseFromString(details.details(0).value()));
  EXPECT_EQ(report.total(), 250u);
  EXPECT_EQ(report.faults_size(), 100);
  EXPECT_EQ(mapped.error_message().rfind("250 faults", 0), 0u);
}

TEST(StatusMapping, CodeNames) {
  EXPECT_STREQ(code_name(grpc::StatusCode::OK), "OK");
  EXPECT_STREQ(code_name(grpc::StatusCode::INVALID_ARGUMENT), "INVALID_ARGUMENT");
  EXPECT_STREQ(code_name(grpc::StatusCode::DEADLINE_EXCEEDED), "DEADLINE_EXCEEDED");
}

}  // namespace
}  // namespace quadify::server
