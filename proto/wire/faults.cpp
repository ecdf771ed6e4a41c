#include "quadify/wire/faults.hpp"

#include <algorithm>

#include "quadify/wire/enums.hpp"

namespace quadify::wire {

v1::FaultKind to_proto(FaultKind kind) { return to_proto_enum<v1::FaultKind>(kind); }

std::optional<FaultKind> from_proto(v1::FaultKind kind) { return from_proto_enum<FaultKind, v1::FaultKind>(kind); }

v1::FaultReport to_proto(const Status& status) {
  v1::FaultReport report;
  for (const Fault& fault : status.faults()) {
    v1::Fault* out = report.add_faults();
    out->set_kind(to_proto(fault.kind));
    out->set_index(fault.index);
    out->set_message(fault.message);
  }
  report.set_total(std::max<uint64_t>(status.fault_count(), static_cast<uint64_t>(status.faults().size())));
  return report;
}

std::string fault_details(const std::string& message, const v1::FaultReport& report) {
  constexpr int kInvalidArgument = 3;  // google.rpc.Code.INVALID_ARGUMENT, as grpc::StatusCode
  v1::RpcStatus details;
  details.set_code(kInvalidArgument);
  details.set_message(message);
  v1::RpcAny* any = details.add_details();
  any->set_type_url(kFaultReportTypeUrl);
  any->set_value(report.SerializeAsString());
  return details.SerializeAsString();
}

bool faults_of_details(const std::string& details, v1::FaultReport& report) {
  v1::RpcStatus status;
  if (details.empty() || !status.ParseFromString(details)) return false;
  for (const v1::RpcAny& any : status.details()) {
    if (any.type_url() == kFaultReportTypeUrl && report.ParseFromString(any.value())) return true;
  }
  return false;
}

}  // namespace quadify::wire
