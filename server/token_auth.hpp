// Bearer tokens: the file that lists them, the check of one call's metadata, and the gate gRPC runs before any
// handler (for every call the Convert handler does not check itself).
#pragma once

#include <grpcpp/security/auth_metadata_processor.h>

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace quadify::server {

// Who called, as far as the transport knows: "identity=NAME…" (the client certificate's names under mTLS) and
// "transport=TYPE"; "unknown" when it knows nothing.
std::string describe_peer(const grpc::AuthContext& context);

// The tokens a file lists: one per line, surrounding blanks trimmed, blank lines and lines starting with '#'
// skipped. nullopt and `error` naming the file when it cannot be read or lists no token.
std::optional<std::vector<std::string>> read_token_file(const std::string& path, std::string& error);

// The accepted tokens, kept as SHA-256 digests so that a comparison takes the same time whatever it is given.
class TokenSet {
 public:
  explicit TokenSet(const std::vector<std::string>& tokens);
  bool accepts(std::string_view token) const;  // compares against every token, in constant time per token

  // The check of a call's `authorization` metadata (nullptr: none sent): nullopt when it is `Bearer TOKEN` with an
  // accepted token, else the UNAUTHENTICATED status to answer and, in `why`, what to log (never the token).
  std::optional<grpc::Status> refusal(const grpc::string_ref* authorization, std::string& why) const;

 private:
  std::vector<std::array<unsigned char, 32>> digests_;
};

// The gate before the handlers. Calls to the standard health service pass (probes need no token), and so do
// Convert calls: the Convert handler checks them itself (TokenSet::refusal), where the peer's address is known for
// the log line. Every other call (reflection) needs `authorization: Bearer TOKEN` with an accepted token, else it
// ends UNAUTHENTICATED before reaching a handler, logged with the method and what the transport knows of the peer.
class TokenAuthProcessor final : public grpc::AuthMetadataProcessor {
 public:
  // The method whose handler checks its own calls.
  static constexpr std::string_view kSelfCheckedMethod = "/quadify.v1.MeshConverter/Convert";

  explicit TokenAuthProcessor(std::shared_ptr<const TokenSet> tokens) : tokens_(std::move(tokens)) {}
  bool IsBlocking() const override { return false; }  // a hash and a few compares: run inline
  grpc::Status Process(const InputMetadata& auth_metadata, grpc::AuthContext* context,
                       OutputMetadata* consumed_auth_metadata, OutputMetadata* response_metadata) override;

 private:
  std::shared_ptr<const TokenSet> tokens_;
};

}  // namespace quadify::server
