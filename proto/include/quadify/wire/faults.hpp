// The core's faults in proto terms and back, and the FaultReport an INVALID_ARGUMENT status carries in its details
// (google.rpc.Status, mirrored as RpcStatus): packed by the server, unpacked by the client.
#pragma once

#include <optional>
#include <string>

#include "quadify/status.hpp"
#include "quadify/v1/quadify.pb.h"

namespace quadify::wire {

inline constexpr char kFaultReportTypeUrl[] = "type.googleapis.com/quadify.v1.FaultReport";

// By name (enums.hpp): FaultKind::kZeroArea is FAULT_ZERO_AREA.
v1::FaultKind to_proto(FaultKind kind);
// Nothing for FAULT_UNSPECIFIED, FAULT_MALFORMED_REQUEST (the wire's own: no core fault) and unknown values.
std::optional<FaultKind> from_proto(v1::FaultKind kind);

// The status's faults, and their total (at least the number listed).
v1::FaultReport to_proto(const Status& status);

// A serialized RpcStatus (code INVALID_ARGUMENT, `message`) whose one detail is `report`: a gRPC status's details.
std::string fault_details(const std::string& message, const v1::FaultReport& report);
// The FaultReport in a gRPC status's serialized details; false if they carry none.
bool faults_of_details(const std::string& details, v1::FaultReport& report);

}  // namespace quadify::wire
