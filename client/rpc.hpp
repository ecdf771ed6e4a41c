// The client's side of quadify.v1 beyond the wire library (quadify/wire/convert.hpp: requests from core types,
// results from responses): a plaintext channel, faults from statuses.
#pragma once

#include <grpcpp/grpcpp.h>

#include <memory>
#include <string>

#include "quadify/v1/quadify.pb.h"
#include "quadify/wire/convert.hpp"

namespace quadify::client {

// A plaintext channel to `target` (host:port or a gRPC target URI such as dns:///host:port or ipv4:a:p,b:p),
// made by connect() (channel.hpp) with no TLS and no token.
std::shared_ptr<grpc::Channel> make_channel(const std::string& target);

// The faults an INVALID_ARGUMENT status carries in its details; false if it carries none.
bool faults_of(const grpc::Status& status, v1::FaultReport& faults);

// "INDEX_OUT_OF_RANGE at 12: triangle 12 uses vertex 40 of 30" (the kind without its FAULT_ prefix).
std::string describe(const v1::Fault& fault);

}  // namespace quadify::client
