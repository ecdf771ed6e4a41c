#include "token_auth.hpp"

#include <grpc/grpc_security_constants.h>
#include <openssl/crypto.h>
#include <openssl/sha.h>
#include <spdlog/spdlog.h>

#include <cerrno>
#include <cstring>
#include <fstream>

namespace quadify::server {
namespace {

constexpr std::string_view kBearer = "Bearer ";
constexpr std::string_view kHealthPrefix = "/grpc.health.v1.Health/";

std::string_view trimmed(std::string_view text) {
  const auto first = text.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  const auto last = text.find_last_not_of(" \t\r");
  return text.substr(first, last - first + 1);
}

std::array<unsigned char, 32> digest_of(std::string_view text) {
  std::array<unsigned char, 32> digest{};
  SHA256(reinterpret_cast<const unsigned char*>(text.data()), text.size(), digest.data());
  return digest;
}

std::string_view view(const grpc::string_ref& ref) { return {ref.data(), ref.size()}; }

}  // namespace

// Who called, as far as the transport knows: the client certificate's names under mTLS, and the transport.
std::string describe_peer(const grpc::AuthContext& context) {
  std::string peer;
  auto add = [&peer](std::string_view label, const grpc::string_ref& value) {
    if (!peer.empty()) peer.push_back(' ');
    peer.append(label).append(view(value));
  };
  for (const auto& name : context.GetPeerIdentity()) add("identity=", name);
  for (const auto& type : context.FindPropertyValues(GRPC_TRANSPORT_SECURITY_TYPE_PROPERTY_NAME))
    add("transport=", type);
  return peer.empty() ? "unknown" : peer;
}

std::optional<std::vector<std::string>> read_token_file(const std::string& path, std::string& error) {
  std::ifstream in(path);
  if (!in) {
    error = "--auth-token-file " + path + ": cannot read: " + std::strerror(errno);
    return std::nullopt;
  }
  std::vector<std::string> tokens;
  for (std::string line; std::getline(in, line);) {
    const std::string_view token = trimmed(line);
    if (!token.empty() && token.front() != '#') tokens.emplace_back(token);
  }
  if (in.bad()) {
    error = "--auth-token-file " + path + ": cannot read: " + std::strerror(errno);
    return std::nullopt;
  }
  if (tokens.empty()) {
    error = "--auth-token-file " + path + ": lists no token (one per line; '#' starts a comment)";
    return std::nullopt;
  }
  return tokens;
}

TokenSet::TokenSet(const std::vector<std::string>& tokens) {
  digests_.reserve(tokens.size());
  for (const std::string& token : tokens) digests_.push_back(digest_of(token));
}

bool TokenSet::accepts(std::string_view token) const {
  const auto presented = digest_of(token);
  bool accepted = false;
  for (const auto& digest : digests_) {  // no early exit: the time does not say which token matched
    accepted |= CRYPTO_memcmp(presented.data(), digest.data(), digest.size()) == 0;
  }
  return accepted;
}

std::optional<grpc::Status> TokenSet::refusal(const grpc::string_ref* authorization, std::string& why) const {
  if (authorization != nullptr) {
    const std::string_view value = view(*authorization);
    if (value.substr(0, kBearer.size()) == kBearer && accepts(value.substr(kBearer.size()))) return std::nullopt;
    why = "a token this server does not accept";
    return grpc::Status(grpc::StatusCode::UNAUTHENTICATED, "the bearer token is not accepted");
  }
  why = "no bearer token";
  return grpc::Status(grpc::StatusCode::UNAUTHENTICATED,
                      "no bearer token: send the metadata 'authorization: Bearer TOKEN'");
}

grpc::Status TokenAuthProcessor::Process(const InputMetadata& auth_metadata, grpc::AuthContext* context,
                                         OutputMetadata* consumed_auth_metadata, OutputMetadata*) {
  std::string_view path;
  if (const auto it = auth_metadata.find(":path"); it != auth_metadata.end()) path = view(it->second);
  if (path.substr(0, kHealthPrefix.size()) == kHealthPrefix || path == kSelfCheckedMethod) return grpc::Status::OK;

  const auto it = auth_metadata.find("authorization");
  std::string why;
  const auto refused = tokens_->refusal(it != auth_metadata.end() ? &it->second : nullptr, why);
  if (!refused) {
    consumed_auth_metadata->insert({std::string(it->first.data(), it->first.size()), std::string(view(it->second))});
    return grpc::Status::OK;
  }
  spdlog::warn("unauthenticated call method={} peer={}: {}", path.empty() ? "?" : std::string(path),
               context != nullptr ? describe_peer(*context) : "unknown", why);
  return *refused;
}

}  // namespace quadify::server
