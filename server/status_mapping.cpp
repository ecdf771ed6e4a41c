#include "status_mapping.hpp"

#include <algorithm>
#include <string>

#include "quadify/wire/faults.hpp"

namespace quadify::server {
namespace {

std::string fault_kind_label(v1::FaultKind kind) {
  std::string name = v1::FaultKind_Name(kind);
  return name.empty() ? "FAULT_" + std::to_string(static_cast<int>(kind)) : name;
}

// "ZERO_AREA 12: triangle 12: zero area …", cut to a bounded length (a fault's message has no length limit).
std::string fault_line(const v1::Fault& fault) {
  constexpr size_t kMaxLine = 200;
  std::string line = fault_kind_label(fault.kind());
  if (fault.index() >= 0) line.append(" ").append(std::to_string(fault.index()));
  line.append(": ").append(fault.message());
  if (line.size() > kMaxLine) {
    line.resize(kMaxLine - 3);
    line += "...";
  }
  return line;
}

}  // namespace

grpc::Status invalid_argument(const v1::FaultReport& report) {
  const std::string total =
      std::to_string(report.total()) + (report.total() == 1 ? " fault" : " faults") + " in the request";
  // The message: the total and the first faults that fit its budget.
  std::string message = total;
  int listed = 0;
  for (; listed < report.faults_size(); ++listed) {
    const std::string line = fault_line(report.faults(listed));
    if (message.size() + 1 + line.size() > kTrailerMessageBudget) break;
    message.append("\n").append(line);
  }
  if (report.total() > static_cast<uint64_t>(listed)) {
    message += "\n… and " + std::to_string(report.total() - static_cast<uint64_t>(listed)) +
               " more (set ConvertRequest.faults_in_response for the full report)";
  }
  // The details: the first faults that fit their budget, and the total.
  v1::FaultReport first;
  first.set_total(report.total());
  for (const v1::Fault& fault : report.faults()) {
    v1::Fault& copy = *first.add_faults();
    copy.set_kind(fault.kind());
    copy.set_index(fault.index());
    copy.set_message(fault.message().substr(0, 200));
    if (first.ByteSizeLong() > kTrailerDetailsBudget) {
      first.mutable_faults()->RemoveLast();
      break;
    }
  }
  return {grpc::StatusCode::INVALID_ARGUMENT, message, wire::fault_details(total, first)};
}

v1::FaultReport fault_report(const Status& status) {
  v1::FaultReport report = wire::to_proto(status);
  if (report.total() == 0) {  // an invalid status without faults still names its problem
    report.set_total(1);
    report.add_faults()->set_message(status.message());
  }
  return report;
}

grpc::Status to_grpc_status(const Status& status, bool deadline_passed) {
  switch (status.code()) {
    case StatusCode::kOk:
      return grpc::Status::OK;
    case StatusCode::kInvalidArgument:
      return invalid_argument(fault_report(status));
    case StatusCode::kCancelled:
      return deadline_passed
                 ? grpc::Status(grpc::StatusCode::DEADLINE_EXCEEDED, "deadline exceeded: " + status.message())
                 : grpc::Status(grpc::StatusCode::CANCELLED, "cancelled: " + status.message());
    case StatusCode::kResourceExhausted:
      return {grpc::StatusCode::RESOURCE_EXHAUSTED, status.message()};
    case StatusCode::kUnimplemented:
      return {grpc::StatusCode::UNIMPLEMENTED, status.message()};
    case StatusCode::kInternal:
      return {grpc::StatusCode::INTERNAL, "internal error: " + status.message()};
  }
  return {grpc::StatusCode::INTERNAL,
          "internal error: unknown core status " + std::to_string(static_cast<int>(status.code()))};
}

const char* code_name(grpc::StatusCode code) {
  switch (code) {
    case grpc::StatusCode::OK:
      return "OK";
    case grpc::StatusCode::CANCELLED:
      return "CANCELLED";
    case grpc::StatusCode::UNKNOWN:
      return "UNKNOWN";
    case grpc::StatusCode::INVALID_ARGUMENT:
      return "INVALID_ARGUMENT";
    case grpc::StatusCode::DEADLINE_EXCEEDED:
      return "DEADLINE_EXCEEDED";
    case grpc::StatusCode::NOT_FOUND:
      return "NOT_FOUND";
    case grpc::StatusCode::ALREADY_EXISTS:
      return "ALREADY_EXISTS";
    case grpc::StatusCode::PERMISSION_DENIED:
      return "PERMISSION_DENIED";
    case grpc::StatusCode::UNAUTHENTICATED:
      return "UNAUTHENTICATED";
    case grpc::StatusCode::RESOURCE_EXHAUSTED:
      return "RESOURCE_EXHAUSTED";
    case grpc::StatusCode::FAILED_PRECONDITION:
      return "FAILED_PRECONDITION";
    case grpc::StatusCode::ABORTED:
      return "ABORTED";
    case grpc::StatusCode::OUT_OF_RANGE:
      return "OUT_OF_RANGE";
    case grpc::StatusCode::UNIMPLEMENTED:
      return "UNIMPLEMENTED";
    case grpc::StatusCode::INTERNAL:
      return "INTERNAL";
    case grpc::StatusCode::UNAVAILABLE:
      return "UNAVAILABLE";
    case grpc::StatusCode::DATA_LOSS:
      return "DATA_LOSS";
    default:
      return "UNKNOWN";
  }
}

}  // namespace quadify::server
