// How the client reaches a server: the address, the transport's security, the bearer token. Every channel the
// client opens is made by connect(), from one ConnectionOptions.
#pragma once

#include <grpcpp/grpcpp.h>

#include <chrono>
#include <memory>
#include <optional>
#include <string>

namespace CLI {
class App;
}

namespace quadify::client {

// $QUADIFY_SERVER, else 127.0.0.1:50051.
std::string default_server_address();
// What --server takes.
inline constexpr const char* kServerHelp =
    "server host:port, or a gRPC target: dns:///HOST:PORT (every address HOST resolves to) or "
    "ipv4:IP:PORT,IP:PORT,... (replicas; round-robin, a call retried on another when one is unavailable); "
    "default $QUADIFY_SERVER, else 127.0.0.1:50051";

struct ConnectionOptions {
  std::string server = default_server_address();  // host:port or a gRPC target URI (target.hpp)
  bool tls = false;                               // TLS trusting the system's roots (implied by any tls_* file)
  std::string tls_ca;                             // PEM CAs to trust instead of the system's ($QUADIFY_TLS_CA)
  std::string tls_cert, tls_key;  // PEM client certificate and key, for mTLS ($QUADIFY_TLS_CERT, $QUADIFY_TLS_KEY)
  std::string token_file;         // first token line is sent as "authorization: Bearer TOKEN" (else $QUADIFY_TOKEN)
};

// --server, --tls, --tls-ca, --tls-cert, --tls-key, --token-file on a subcommand that talks to a server.
void add_connection_options(CLI::App& command, ConnectionOptions& options);

// A channel and what each call on it carries.
struct Connection {
  std::shared_ptr<grpc::Channel> channel;
  std::string token;  // empty: none

  void prepare(grpc::ClientContext& context) const;  // adds the bearer token, if any
};

// The options with $QUADIFY_TLS_CA, $QUADIFY_TLS_CERT and $QUADIFY_TLS_KEY where no flag gave them.
ConnectionOptions with_environment(ConnectionOptions options);

// The connection the options describe: TLS if asked, the token from token_file else $QUADIFY_TOKEN, and a channel
// balanced round-robin over the target's addresses with retries on UNAVAILABLE, whose messages may be as large as
// the server allows (a 1M-triangle mesh is ~30 MB). nullopt and `error` naming the flag and the file when a file
// cannot be read or holds nothing usable, or when a certificate lacks its key.
std::optional<Connection> connect(const ConnectionOptions& options, std::string& error);

// Waits until the channel is connected: true then; false at `deadline` or as soon as the channel fails to connect
// (nothing listens, a refused handshake; with several addresses, when every one has failed), so that an unreachable
// server is reported at once rather than after the whole wait.
bool wait_connected(grpc::Channel& channel, std::chrono::system_clock::time_point deadline);

}  // namespace quadify::client
