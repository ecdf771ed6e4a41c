#include "rpc.hpp"

#include "channel.hpp"
#include "quadify/wire/faults.hpp"

namespace quadify::client {

std::shared_ptr<grpc::Channel> make_channel(const std::string& target) {
  ConnectionOptions options;
  options.server = target;
  std::string error;
  return connect(options, error)->channel;  // no file to read: cannot fail
}

bool faults_of(const grpc::Status& status, v1::FaultReport& faults) {
  return wire::faults_of_details(status.error_details(), faults);
}

std::string describe(const v1::Fault& fault) {
  std::string kind = v1::FaultKind_Name(fault.kind());
  if (kind.rfind("FAULT_", 0) == 0) kind.erase(0, 6);
  if (kind.empty()) kind = "FAULT " + std::to_string(static_cast<int>(fault.kind()));
  std::string text = kind;
  if (fault.index() >= 0) text += " at " + std::to_string(fault.index());
  return text + ": " + fault.message();
}

}  // namespace quadify::client
