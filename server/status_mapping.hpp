// Core status → gRPC status: the one place that decides which code a client sees.
#pragma once

#include <grpcpp/support/status.h>

#include "quadify/status.hpp"
#include "quadify/v1/quadify.pb.h"

namespace quadify::server {

// Type URL of the FaultReport inside the status details (a google.rpc.Status, grpc-status-details-bin).
inline constexpr char kFaultReportTypeUrl[] = "type.googleapis.com/quadify.v1.FaultReport";

// kInvalidArgument → INVALID_ARGUMENT (faults listed in the message and the details), kResourceExhausted →
// RESOURCE_EXHAUSTED, kCancelled → DEADLINE_EXCEEDED if the call's deadline has passed else CANCELLED,
// kUnimplemented → UNIMPLEMENTED, kInternal → INTERNAL.
grpc::Status to_grpc_status(const Status& status, bool deadline_passed);

// INVALID_ARGUMENT whose message lists the faults one per line and whose details carry the report.
grpc::Status invalid_argument(const v1::FaultReport& report);

// The short name of a gRPC code, as logged ("OK", "INVALID_ARGUMENT", …).
const char* code_name(grpc::StatusCode code);

}  // namespace quadify::server
