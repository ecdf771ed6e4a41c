// The client's side of quadify.v1: requests from core types, meshes from responses, faults from statuses.
#pragma once

#include <grpcpp/grpcpp.h>

#include <memory>
#include <string>

#include "quadify/pipeline.hpp"
#include "quadify/v1/quadify.pb.h"
#include "report.hpp"

namespace quadify::client {

// A plaintext channel to `target` (host:port or a gRPC target URI such as dns:///host:port or ipv4:a:p,b:p),
// made by connect() (channel.hpp) with no TLS and no token.
std::shared_ptr<grpc::Channel> make_channel(const std::string& target);

v1::ConvertRequest make_request(const TriMesh& mesh, const ConvertOptions& options);

// The response's mesh and report; false with `error` when the response is inconsistent (lengths, indices).
bool read_response(const v1::ConvertResponse& response, QuadMesh& mesh, Report& report, std::string& error);

// The faults an INVALID_ARGUMENT status carries in its details; false if it carries none.
bool faults_of(const grpc::Status& status, v1::FaultReport& faults);

// "INDEX_OUT_OF_RANGE at 12: triangle 12 uses vertex 40 of 30" (the kind without its FAULT_ prefix).
std::string describe(const v1::Fault& fault);

}  // namespace quadify::client
