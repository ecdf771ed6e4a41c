// Bearer tokens: the file that lists them, and the check gRPC runs on every call before any handler sees it.
#pragma once

#include <grpcpp/security/auth_metadata_processor.h>

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace quadify::server {

// The tokens a file lists: one per line, surrounding blanks trimmed, blank lines and lines starting with '#'
// skipped. nullopt and `error` naming the file when it cannot be read or lists no token.
std::optional<std::vector<std::string>> read_token_file(const std::string& path, std::string& error);

// The accepted tokens, kept as SHA-256 digests so that a comparison takes the same time whatever it is given.
class TokenSet {
 public:
  explicit TokenSet(const std::vector<std::string>& tokens);
  bool accepts(std::string_view token) const;  // compares against every token, in constant time per token

 private:
  std::vector<std::array<unsigned char, 32>> digests_;
};

// Calls to the standard health service pass; every other call (Convert, reflection) needs the metadata
// `authorization: Bearer TOKEN` with an accepted token, else it ends UNAUTHENTICATED before reaching a handler.
// A refusal is logged with the method and the peer, never with what was presented.
class TokenAuthProcessor final : public grpc::AuthMetadataProcessor {
 public:
  explicit TokenAuthProcessor(TokenSet tokens) : tokens_(std::move(tokens)) {}
  bool IsBlocking() const override { return false; }  // a hash and a few compares: run inline
  grpc::Status Process(const InputMetadata& auth_metadata, grpc::AuthContext* context,
                       OutputMetadata* consumed_auth_metadata, OutputMetadata* response_metadata) override;

 private:
  TokenSet tokens_;
};

}  // namespace quadify::server
