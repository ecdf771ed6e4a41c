#include "credentials.hpp"

#include <grpcpp/security/server_credentials.h>

#include "pem.hpp"
#include "token_auth.hpp"

namespace quadify::server {
namespace {

bool uses_tls(const SecurityOptions& options) { return !options.tls_cert.empty() || !options.tls_key.empty(); }

// TLS credentials from checked files; nullptr and `error` naming the file at fault.
std::shared_ptr<grpc::ServerCredentials> tls_credentials(const SecurityOptions& options, std::string& error) {
  if (options.tls_cert.empty() || options.tls_key.empty()) {
    error = options.tls_cert.empty() ? "--tls-key needs --tls-cert (the certificate the key belongs to)"
                                     : "--tls-cert needs --tls-key (the certificate's private key)";
    return nullptr;
  }
  const auto cert = read_pem_file("--tls-cert", options.tls_cert, error);
  if (!cert || !check_certificates(*cert, "--tls-cert", options.tls_cert, error)) return nullptr;
  const auto key = read_pem_file("--tls-key", options.tls_key, error);
  if (!key || !check_key_pair(*cert, options.tls_cert, *key, options.tls_key, error)) return nullptr;

  grpc::SslServerCredentialsOptions ssl(GRPC_SSL_DONT_REQUEST_CLIENT_CERTIFICATE);
  ssl.pem_key_cert_pairs.push_back({*key, *cert});
  if (!options.tls_client_ca.empty()) {
    const auto ca = read_pem_file("--tls-client-ca", options.tls_client_ca, error);
    if (!ca || !check_certificates(*ca, "--tls-client-ca", options.tls_client_ca, error)) return nullptr;
    ssl.pem_root_certs = *ca;
    ssl.client_certificate_request = GRPC_SSL_REQUEST_AND_REQUIRE_CLIENT_CERTIFICATE_AND_VERIFY;
  }
  return grpc::SslServerCredentials(ssl);
}

}  // namespace

std::optional<ServerSecurity> make_server_security(const SecurityOptions& options, std::string& error) {
  if (!options.tls_client_ca.empty() && !uses_tls(options)) {
    error = "--tls-client-ca needs --tls-cert and --tls-key (client certificates are checked over TLS only)";
    return std::nullopt;
  }
  std::optional<std::vector<std::string>> tokens;
  if (!options.auth_token_file.empty()) {
    if (!uses_tls(options) && !options.allow_insecure_tokens) {
      error =
          "--auth-token-file over plaintext would send tokens in the clear: add --tls-cert and --tls-key, or "
          "--allow-insecure-tokens for loopback tests";
      return std::nullopt;
    }
    tokens = read_token_file(options.auth_token_file, error);
    if (!tokens) return std::nullopt;
  }

  std::shared_ptr<grpc::ServerCredentials> credentials;
  if (uses_tls(options)) {
    credentials = tls_credentials(options, error);
  } else if (tokens) {
    // Plaintext with tokens: local credentials are plaintext on the wire, accept loopback peers only, and (unlike
    // insecure ones) run an AuthMetadataProcessor.
    credentials = grpc::experimental::LocalServerCredentials(LOCAL_TCP);
  } else {
    credentials = grpc::InsecureServerCredentials();
  }
  if (!credentials) return std::nullopt;
  ServerSecurity security{credentials, nullptr};
  if (tokens) {
    security.tokens = std::make_shared<const TokenSet>(*tokens);
    credentials->SetAuthMetadataProcessor(std::make_shared<TokenAuthProcessor>(security.tokens));
  }
  return security;
}

std::string describe_security(const SecurityOptions& options) {
  std::string text = !uses_tls(options) ? "plaintext" : options.tls_client_ca.empty() ? "TLS" : "mTLS";
  if (!options.auth_token_file.empty()) text += ", bearer tokens";
  return text;
}

}  // namespace quadify::server
