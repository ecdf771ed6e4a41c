// What secures the listening port: TLS or mTLS from PEM files, and bearer tokens. Every file is read and checked
// here, before the server starts, so that a bad one stops the start with a message naming it: the server never
// runs half-secured.
#pragma once

#include <grpcpp/security/server_credentials.h>

#include <memory>
#include <optional>
#include <string>

#include "token_auth.hpp"

namespace quadify::server {

struct SecurityOptions {
  std::string tls_cert;                // PEM certificate chain of the server; with tls_key, the port speaks TLS only
  std::string tls_key;                 // PEM private key of tls_cert
  std::string tls_client_ca;           // PEM CAs; a client must present a certificate they signed (mTLS). Needs TLS.
  std::string auth_token_file;         // one accepted token per line, '#' comments; Convert and reflection need one
  bool allow_insecure_tokens = false;  // tokens over plaintext (loopback clients only); refused otherwise
};

// What start-up makes of SecurityOptions: the port's credentials (the token gate attached when tokens are required)
// and the accepted tokens, which the Convert handler checks itself (see TokenAuthProcessor).
struct ServerSecurity {
  std::shared_ptr<grpc::ServerCredentials> credentials;
  std::shared_ptr<const TokenSet> tokens;  // nullptr: no token required
};

// nullopt and `error` naming the file or flag at fault when a file is missing, unreadable, malformed, or the key
// does not belong to the certificate.
std::optional<ServerSecurity> make_server_security(const SecurityOptions& options, std::string& error);

// One line for the start-up log: "plaintext", "TLS", "mTLS", each with ", tokens" when they are required.
std::string describe_security(const SecurityOptions& options);

}  // namespace quadify::server
