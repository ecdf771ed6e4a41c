// The load generator's parts: its malformed requests against the server's own handler (each must draw the fault it is
// named for, and only for the class it belongs to), the judging of statuses per request class, and the percentiles.
#include "bench.hpp"

#include <gtest/gtest.h>

#include <random>
#include <set>

#include "fixtures.hpp"
#include "rpc.hpp"
#include "service.hpp"

namespace quadify::client {
namespace {

// The server's verdict on a request, with no gRPC in between.
grpc::Status serve(const v1::ConvertRequest& request, v1::ConvertResponse& response) {
  server::ServiceConfig config;
  server::CallState call;
  call.cancelled = [] { return false; };
  call.deadline_passed = [] { return false; };
  return server::handle_convert(v1::ConvertRequest(request), response, config, call);
}

v1::ConvertRequest valid_request(const TriMesh& mesh) {
  ConvertOptions options;
  options.field.source = FieldSource::kGrid;
  options.field.grid = testing::uniform_grid(30);
  return wire::to_proto(mesh, options);
}

grpc::Status with_fault(v1::FaultKind kind) {
  v1::FaultReport report;
  report.set_total(1);
  report.add_faults()->set_kind(kind);
  v1::RpcAny any;
  any.set_type_url("type.googleapis.com/quadify.v1.FaultReport");
  any.set_value(report.SerializeAsString());
  v1::RpcStatus details;
  details.set_code(static_cast<int>(grpc::StatusCode::INVALID_ARGUMENT));
  *details.add_details() = any;
  return {grpc::StatusCode::INVALID_ARGUMENT, "bad mesh", details.SerializeAsString()};
}

TEST(BenchMalformed, EachVariantDrawsTheFaultItIsNamedFor) {
  for (const auto& [mesh_name, mesh] : testing::irregular_meshes()) {
    SCOPED_TRACE(mesh_name);
    const v1::ConvertRequest valid = valid_request(mesh);
    v1::ConvertResponse response;
    ASSERT_TRUE(serve(valid, response).ok());
    EXPECT_TRUE(response_accounts_for_input(response, mesh.triangles.size(), false));

    const std::vector<MalformedRequest> variants = malformed_variants(valid);
    std::set<v1::FaultKind> kinds;
    for (const MalformedRequest& bad : variants) {
      SCOPED_TRACE(bad.name);
      kinds.insert(bad.fault);
      v1::ConvertResponse bad_response;
      const grpc::Status status = serve(bad.request, bad_response);
      ASSERT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << status.error_message();
      v1::FaultReport faults;
      ASSERT_TRUE(faults_of(status, faults));
      ASSERT_GT(faults.faults_size(), 0);
      // The first fault is the one the variant is named for (others may follow from it, such as the edges a
      // duplicated triangle makes non-manifold).
      EXPECT_EQ(faults.faults(0).kind(), bad.fault) << describe(faults.faults(0));
      EXPECT_TRUE(is_expected(RequestClass::kMalformed, status, bad.fault));
      EXPECT_FALSE(is_expected(RequestClass::kValid, status, bad.fault));
    }
    EXPECT_EQ(kinds.size(), variants.size()) << "two variants test the same fault";
  }
}

TEST(BenchJudge, MalformedNeedsItsOwnFault) {
  const grpc::Status zero_area = with_fault(v1::FAULT_ZERO_AREA);
  EXPECT_TRUE(is_expected(RequestClass::kMalformed, zero_area, v1::FAULT_ZERO_AREA));
  EXPECT_FALSE(is_expected(RequestClass::kMalformed, zero_area, v1::FAULT_INDEX_OUT_OF_RANGE));
  // INVALID_ARGUMENT without a fault report, and OK, are not what a malformed request should get.
  EXPECT_FALSE(is_expected(RequestClass::kMalformed, {grpc::StatusCode::INVALID_ARGUMENT, "bad"}, v1::FAULT_ZERO_AREA));
  EXPECT_FALSE(is_expected(RequestClass::kMalformed, grpc::Status::OK, v1::FAULT_ZERO_AREA));
}

TEST(BenchJudge, EachClassExpectsItsOwnCodes) {
  const grpc::Status ok = grpc::Status::OK;
  const grpc::Status deadline{grpc::StatusCode::DEADLINE_EXCEEDED, "Deadline Exceeded"};
  const grpc::Status cancelled{grpc::StatusCode::CANCELLED, "Cancelled"};
  const grpc::Status internal{grpc::StatusCode::INTERNAL, "internal error"};
  const grpc::Status unavailable{grpc::StatusCode::UNAVAILABLE, "connection reset"};
  const grpc::Status too_large{grpc::StatusCode::RESOURCE_EXHAUSTED, "the mesh has 9 triangles; at most 5"};
  const grpc::Status busy{grpc::StatusCode::RESOURCE_EXHAUSTED, "the server is busy: 4 requests queued"};
  const auto f = v1::FAULT_UNSPECIFIED;

  EXPECT_TRUE(is_expected(RequestClass::kValid, ok, f));
  EXPECT_FALSE(is_expected(RequestClass::kValid, deadline, f));
  EXPECT_FALSE(is_expected(RequestClass::kValid, cancelled, f));

  EXPECT_TRUE(is_expected(RequestClass::kDeadline, deadline, f));
  EXPECT_TRUE(is_expected(RequestClass::kDeadline, ok, f));  // finished in time
  EXPECT_FALSE(is_expected(RequestClass::kDeadline, cancelled, f));

  EXPECT_TRUE(is_expected(RequestClass::kCancel, cancelled, f));
  EXPECT_TRUE(is_expected(RequestClass::kCancel, ok, f));  // finished before the cancel
  EXPECT_FALSE(is_expected(RequestClass::kCancel, deadline, f));

  for (const RequestClass c :
       {RequestClass::kValid, RequestClass::kMalformed, RequestClass::kDeadline, RequestClass::kCancel}) {
    SCOPED_TRACE(class_name(c));
    EXPECT_FALSE(is_expected(c, internal, f));
    EXPECT_FALSE(is_expected(c, unavailable, f));
    EXPECT_FALSE(is_expected(c, too_large, f));
    EXPECT_TRUE(is_expected(c, busy, f));  // admission control may refuse any call
  }
  // An OK that does not account for the input is wrong whatever the class.
  EXPECT_FALSE(is_expected(RequestClass::kValid, ok, f, /*response_consistent=*/false));
  EXPECT_FALSE(is_expected(RequestClass::kCancel, ok, f, /*response_consistent=*/false));
}

TEST(BenchJudge, BusyIsToldApartFromOtherExhaustion) {
  EXPECT_EQ(outcome_label({grpc::StatusCode::RESOURCE_EXHAUSTED, "server busy"}), "RESOURCE_EXHAUSTED:busy");
  EXPECT_EQ(outcome_label({grpc::StatusCode::RESOURCE_EXHAUSTED, "too many triangles"}), "RESOURCE_EXHAUSTED");
  EXPECT_EQ(outcome_label(grpc::Status::OK), "OK");
  EXPECT_EQ(outcome_label({grpc::StatusCode::DEADLINE_EXCEEDED, ""}), "DEADLINE_EXCEEDED");
}

// The wire-level count of quads and triangles (what bench/small_client checks each response by) against the parsed
// message's sizes: values of every varint length, the other fields in between (negative sources are 10-byte varints),
// the bytes cut into slices at odd places (a packed field's bytes then arrive in pieces), and a truncated message.
TEST(BenchResponse, CountsQuadsAndTrianglesFromTheWireBytes) {
  std::mt19937 rng(12);
  for (int round = 0; round < 20; ++round) {
    v1::ConvertResponse response;
    const int quads = std::uniform_int_distribution<int>(0, 500)(rng), triangles = round % 3 == 0 ? 0 : 3 * round;
    for (int i = 0; i < quads; ++i) response.add_quads(static_cast<uint32_t>(rng() >> (rng() % 32)));
    for (int i = 0; i < triangles; ++i) response.add_triangles(static_cast<uint32_t>(rng() >> (rng() % 32)));
    for (int i = 0; i < quads / 2; ++i) response.add_quad_sources(i % 3 == 0 ? -1 : i);
    for (int i = 0; i < 40; ++i) response.add_coordinates(0.25 * i);
    response.add_warnings("a warning");
    response.mutable_metrics()->set_mean_e_g(0.5);
    response.set_request_id("17");
    const std::string bytes = response.SerializeAsString();
    const size_t piece = 1 + static_cast<size_t>(round) * 7;
    std::vector<grpc::Slice> slices;
    for (size_t at = 0; at < bytes.size(); at += piece) slices.emplace_back(bytes.substr(at, piece));
    grpc::ByteBuffer buffer(slices.data(), slices.size());
    uint64_t quad_values = 99, triangle_values = 99;
    ASSERT_TRUE(count_output_values(buffer, quad_values, triangle_values)) << "round " << round;
    EXPECT_EQ(quad_values, static_cast<uint64_t>(response.quads_size())) << "round " << round;
    EXPECT_EQ(triangle_values, static_cast<uint64_t>(response.triangles_size())) << "round " << round;

    if (quads == 0) continue;
    const grpc::Slice truncated(bytes.substr(0, bytes.size() / 2));
    grpc::ByteBuffer cut(&truncated, 1);
    EXPECT_FALSE(count_output_values(cut, quad_values, triangle_values)) << "round " << round;
  }
}

TEST(BenchResponse, AccountsForEveryInputTriangleOnce) {
  // Triangles 0..4: quads of (0, 3) and (4, 1), triangle 2 left over.
  v1::ConvertResponse response;
  for (int i = 0; i < 8; ++i) response.add_quads(0);
  for (const int32_t source : {0, 3, 4, 1}) response.add_quad_sources(source);
  for (int i = 0; i < 3; ++i) response.add_triangles(0);
  response.add_triangle_sources(2);
  EXPECT_TRUE(response_accounts_for_input(response, 5, false));
  EXPECT_FALSE(response_accounts_for_input(response, 6, false));  // triangle 5 missing
  EXPECT_FALSE(response_accounts_for_input(response, 4, false));  // a source out of range

  v1::ConvertResponse twice = response;
  twice.set_triangle_sources(0, 3);  // 3 twice, 2 never
  EXPECT_FALSE(response_accounts_for_input(twice, 5, false));

  v1::ConvertResponse ragged = response;
  ragged.add_quad_sources(2);
  EXPECT_FALSE(response_accounts_for_input(ragged, 5, false));

  // All-quad: triangle 2 split into quads whose second source is −1; each triangle named at least once.
  v1::ConvertResponse all_quad = response;
  all_quad.clear_triangles();
  all_quad.clear_triangle_sources();
  for (int i = 0; i < 12; ++i) all_quad.add_quads(0);
  for (int i = 0; i < 3; ++i) {
    all_quad.add_quad_sources(2);
    all_quad.add_quad_sources(-1);
  }
  EXPECT_TRUE(response_accounts_for_input(all_quad, 5, true));
  EXPECT_FALSE(response_accounts_for_input(all_quad, 5, false));  // −1 only with the split
}

TEST(BenchPercentile, NearestRank) {
  std::vector<double> one_to_ten;
  for (int i = 1; i <= 10; ++i) one_to_ten.push_back(i);
  EXPECT_EQ(percentile(one_to_ten, 50), 5);   // rank ⌈5⌉
  EXPECT_EQ(percentile(one_to_ten, 51), 6);   // rank ⌈5.1⌉
  EXPECT_EQ(percentile(one_to_ten, 95), 10);  // rank ⌈9.5⌉
  EXPECT_EQ(percentile(one_to_ten, 10), 1);
  EXPECT_EQ(percentile(one_to_ten, 100), 10);
  EXPECT_EQ(percentile({7.5}, 99), 7.5);
  EXPECT_EQ(percentile({}, 50), 0);
}

}  // namespace
}  // namespace quadify::client
