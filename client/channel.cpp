#include "channel.hpp"

#include <CLI/CLI.hpp>

#include <cerrno>
#include <climits>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "target.hpp"

namespace quadify::client {
namespace {

std::string environment(const char* name) {
  const char* value = std::getenv(name);
  return value != nullptr ? value : "";
}

std::string trimmed(const std::string& text) {
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return {};
  return text.substr(first, text.find_last_not_of(" \t\r\n") - first + 1);
}

std::optional<std::string> read_file(const std::string& flag, const std::string& path, std::string& error) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  if (in) text << in.rdbuf();
  if (!in || in.bad()) {
    error = flag + " " + path + ": cannot read: " + std::strerror(errno);
    return std::nullopt;
  }
  return text.str();
}

std::optional<std::string> read_pem(const std::string& flag, const std::string& path, std::string& error) {
  auto pem = read_file(flag, path, error);
  if (pem && pem->find("-----BEGIN ") == std::string::npos) {
    error = flag + " " + path + ": not a PEM file (no -----BEGIN line)";
    return std::nullopt;
  }
  return pem;
}

// The first line that is neither blank nor a '#' comment, as the server's token file is read.
std::optional<std::string> read_token(const std::string& path, std::string& error) {
  const auto text = read_file("--token-file", path, error);
  if (!text) return std::nullopt;
  std::istringstream lines(*text);
  for (std::string line; std::getline(lines, line);) {
    const std::string token = trimmed(line);
    if (!token.empty() && token.front() != '#') return token;
  }
  error = "--token-file " + path + ": holds no token";
  return std::nullopt;
}

std::shared_ptr<grpc::ChannelCredentials> channel_credentials(const ConnectionOptions& o, std::string& error) {
  if (!o.tls && o.tls_ca.empty() && o.tls_cert.empty() && o.tls_key.empty()) return grpc::InsecureChannelCredentials();
  if (o.tls_cert.empty() != o.tls_key.empty()) {
    error = o.tls_cert.empty() ? "--tls-key needs --tls-cert" : "--tls-cert needs --tls-key";
    return nullptr;
  }
  grpc::SslCredentialsOptions ssl;  // empty roots: the system's
  if (!o.tls_ca.empty()) {
    const auto ca = read_pem("--tls-ca", o.tls_ca, error);
    if (!ca) return nullptr;
    ssl.pem_root_certs = *ca;
  }
  if (!o.tls_cert.empty()) {
    const auto cert = read_pem("--tls-cert", o.tls_cert, error);
    const auto key = cert ? read_pem("--tls-key", o.tls_key, error) : std::nullopt;
    if (!key) return nullptr;
    ssl.pem_cert_chain = *cert;
    ssl.pem_private_key = *key;
  }
  return grpc::SslCredentials(ssl);
}

}  // namespace

std::string default_server_address() {
  const std::string env = environment("QUADIFY_SERVER");
  return env.empty() ? "127.0.0.1:50051" : env;
}

void add_connection_options(CLI::App& command, ConnectionOptions& options) {
  command.add_option("--server", options.server, kServerHelp);
  command.add_flag("--tls", options.tls, "connect with TLS, trusting the system's CA certificates");
  command.add_option("--tls-ca", options.tls_ca,
                     "connect with TLS, trusting the CAs in this PEM file ($QUADIFY_TLS_CA)");
  command.add_option("--tls-cert", options.tls_cert, "client certificate for mTLS, PEM ($QUADIFY_TLS_CERT)");
  command.add_option("--tls-key", options.tls_key, "private key of --tls-cert, PEM ($QUADIFY_TLS_KEY)");
  command.add_option("--token-file", options.token_file,
                     "send the token on this file's first line as 'authorization: Bearer TOKEN' (else $QUADIFY_TOKEN)");
}

void Connection::prepare(grpc::ClientContext& context) const {
  if (!token.empty()) context.AddMetadata("authorization", "Bearer " + token);
}

ConnectionOptions with_environment(ConnectionOptions options) {
  if (options.tls_ca.empty()) options.tls_ca = environment("QUADIFY_TLS_CA");
  if (options.tls_cert.empty()) options.tls_cert = environment("QUADIFY_TLS_CERT");
  if (options.tls_key.empty()) options.tls_key = environment("QUADIFY_TLS_KEY");
  return options;
}

std::optional<Connection> connect(const ConnectionOptions& options, std::string& error) {
  Connection connection;
  if (!options.token_file.empty()) {
    auto token = read_token(options.token_file, error);
    if (!token) return std::nullopt;
    connection.token = std::move(*token);
  } else {
    connection.token = trimmed(environment("QUADIFY_TOKEN"));
  }
  const auto credentials = channel_credentials(options, error);
  if (!credentials) return std::nullopt;
  grpc::ChannelArguments args;
  args.SetMaxReceiveMessageSize(-1);
  args.SetMaxSendMessageSize(-1);
  // Balancing and retries come from our service config alone, not from DNS TXT records.
  args.SetServiceConfigJSON(kServiceConfigJson);
  args.SetInt(GRPC_ARG_SERVICE_CONFIG_DISABLE_RESOLUTION, 1);
  // gRPC retries a call only while its retry buffer holds the whole request (256 KiB by default; a 1M-triangle
  // request is ~30 MB), so no request is too large to retry.
  args.SetInt(GRPC_ARG_PER_RPC_RETRY_BUFFER_SIZE, INT_MAX);
  connection.channel = grpc::CreateCustomChannel(shuffled_target(options.server), credentials, args);
  return connection;
}

bool wait_connected(grpc::Channel& channel, std::chrono::system_clock::time_point deadline) {
  for (grpc_connectivity_state state = channel.GetState(/*try_to_connect=*/true); state != GRPC_CHANNEL_READY;
       state = channel.GetState(/*try_to_connect=*/true)) {
    if (state == GRPC_CHANNEL_TRANSIENT_FAILURE || state == GRPC_CHANNEL_SHUTDOWN) return false;
    if (!channel.WaitForStateChange(state, deadline)) return false;
  }
  return true;
}

}  // namespace quadify::client
