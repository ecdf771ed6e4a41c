// Core status → gRPC status: the one place that decides which code a client sees.
#pragma once

#include <grpcpp/support/status.h>

#include <cstddef>

#include "quadify/status.hpp"
#include "quadify/v1/quadify.pb.h"

namespace quadify::server {

// kInvalidArgument → INVALID_ARGUMENT (faults listed in the message and the details), kResourceExhausted →
// RESOURCE_EXHAUSTED, kCancelled → DEADLINE_EXCEEDED if the call's deadline has passed else CANCELLED,
// kUnimplemented → UNIMPLEMENTED, kInternal → INTERNAL.
grpc::Status to_grpc_status(const Status& status, bool deadline_passed);

// What an INVALID_ARGUMENT status may carry, in bytes: the status goes out in the trailers, which gRPC limits to
// 8 KiB by default (the details base64-encoded), so a report of any size must be cut to the first faults.
inline constexpr size_t kTrailerMessageBudget = 1024;  // grpc-message
inline constexpr size_t kTrailerDetailsBudget = 2048;  // grpc-status-details-bin, before base64

// INVALID_ARGUMENT whose message gives the total and the first faults, one per line, and whose details carry a
// FaultReport of the first faults (each message cut to 200 characters) with the total; both within the budgets.
grpc::Status invalid_argument(const v1::FaultReport& report);

// The faults of an invalid core status (one naming the status's message if it lists none).
v1::FaultReport fault_report(const Status& status);

// The short name of a gRPC code, as logged ("OK", "INVALID_ARGUMENT", …).
const char* code_name(grpc::StatusCode code);

}  // namespace quadify::server
