// TLS, mTLS and bearer tokens on a real server, with certificates made for the test run by make_test_certs.sh.
#include <grpcpp/generic/generic_stub.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "fixtures.hpp"
#include "grpc/health/v1/health.grpc.pb.h"
#include "pem.hpp"
#include "quadify/v1/quadify.grpc.pb.h"
#include "requests.hpp"
#include "server.hpp"
#include "token_auth.hpp"

namespace quadify::server {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void write(const fs::path& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

class SecurityTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    char pattern[] = "/tmp/quadify-certs-XXXXXX";
    ASSERT_NE(mkdtemp(pattern), nullptr);
    dir_ = pattern;
    const std::string command = std::string("bash ") + QUADIFY_MAKE_TEST_CERTS + " " + dir_.string();
    ASSERT_EQ(std::system(command.c_str()), 0) << command;
    write(dir_ / "tokens.txt", "# accepted tokens\n\n  alpha-token  \nbeta-token\n");
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  void SetUp() override {
    previous_logger_ = spdlog::default_logger();
    spdlog::set_default_logger(
        std::make_shared<spdlog::logger>("test", std::make_shared<spdlog::sinks::ostream_sink_mt>(log_)));
  }
  void TearDown() override {
    server_.reset();
    spdlog::set_default_logger(previous_logger_);
  }

  static std::string file(const std::string& name) { return (dir_ / name).string(); }

  SecurityOptions tls(bool mutual, bool tokens) {
    SecurityOptions s;
    s.tls_cert = file("server.pem");
    s.tls_key = file("server.key");
    if (mutual) s.tls_client_ca = file("ca.pem");
    if (tokens) s.auth_token_file = file("tokens.txt");
    return s;
  }

  // Starts a server; empty when it started, else its error.
  std::string start(const SecurityOptions& security) {
    ServerOptions options;
    options.listen = "127.0.0.1:0";
    options.worker_threads = 1;
    options.security = security;
    std::string error;
    server_ = QuadifyServer::start(options, error);
    if (server_) address_ = "127.0.0.1:" + std::to_string(server_->port());
    return server_ ? "" : error;
  }

  static std::shared_ptr<grpc::ChannelCredentials> client_tls(const std::string& ca, const std::string& cert = "",
                                                              const std::string& key = "") {
    grpc::SslCredentialsOptions ssl;
    ssl.pem_root_certs = slurp(dir_ / ca);
    if (!cert.empty()) {
      ssl.pem_cert_chain = slurp(dir_ / cert);
      ssl.pem_private_key = slurp(dir_ / key);
    }
    return grpc::SslCredentials(ssl);
  }

  static void bound(grpc::ClientContext& context) {
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(20));  // a bound, not an assert
  }

  grpc::Status health(const std::shared_ptr<grpc::ChannelCredentials>& credentials) {
    auto stub = grpc::health::v1::Health::NewStub(grpc::CreateChannel(address_, credentials));
    grpc::ClientContext context;
    bound(context);
    grpc::health::v1::HealthCheckRequest request;
    grpc::health::v1::HealthCheckResponse response;
    grpc::Status status = stub->Check(&context, request, &response);
    if (status.ok() && response.status() != grpc::health::v1::HealthCheckResponse::SERVING) {
      return {grpc::StatusCode::UNKNOWN, "not SERVING"};
    }
    return status;
  }

  grpc::Status convert(const std::shared_ptr<grpc::ChannelCredentials>& credentials, const std::string& token) {
    auto stub = v1::MeshConverter::NewStub(grpc::CreateChannel(address_, credentials));
    grpc::ClientContext context;
    bound(context);
    if (!token.empty()) context.AddMetadata("authorization", "Bearer " + token);
    v1::ConvertResponse response;
    return stub->Convert(&context, request_for(testing::structured_grid(3, 2)), &response);
  }

  // Opens the reflection stream and ends it at once: its status says whether the call was let in.
  grpc::Status reflection(const std::shared_ptr<grpc::ChannelCredentials>& credentials) {
    grpc::CompletionQueue queue;
    grpc::GenericStub stub(grpc::CreateChannel(address_, credentials));
    grpc::ClientContext context;
    bound(context);
    auto call = stub.PrepareCall(&context, "/grpc.reflection.v1alpha.ServerReflection/ServerReflectionInfo", &queue);
    void* tag = nullptr;
    bool ok = false;
    call->StartCall(reinterpret_cast<void*>(1));
    queue.Next(&tag, &ok);
    call->WritesDone(reinterpret_cast<void*>(2));
    queue.Next(&tag, &ok);
    grpc::Status status;
    call->Finish(&status, reinterpret_cast<void*>(3));
    queue.Next(&tag, &ok);
    queue.Shutdown();
    while (queue.Next(&tag, &ok)) {
    }
    return status;
  }

  std::string log() {
    spdlog::default_logger()->flush();
    return log_.str();
  }

  static inline fs::path dir_;
  std::ostringstream log_;
  std::shared_ptr<spdlog::logger> previous_logger_;
  std::unique_ptr<QuadifyServer> server_;
  std::string address_;
};

TEST_F(SecurityTest, PlaintextClientCannotTalkToATlsServer) {
  ASSERT_EQ(start(tls(false, false)), "");
  EXPECT_TRUE(health(client_tls("ca.pem")).ok());
  EXPECT_EQ(health(grpc::InsecureChannelCredentials()).error_code(), grpc::StatusCode::UNAVAILABLE);
  EXPECT_EQ(convert(grpc::InsecureChannelCredentials(), "").error_code(), grpc::StatusCode::UNAVAILABLE);
  EXPECT_TRUE(convert(client_tls("ca.pem"), "").ok());
}

TEST_F(SecurityTest, ClientThatDoesNotTrustTheServersCaIsRefused) {
  ASSERT_EQ(start(tls(false, false)), "");
  EXPECT_EQ(health(client_tls("other_ca.pem")).error_code(), grpc::StatusCode::UNAVAILABLE);
}

TEST_F(SecurityTest, MutualTlsRefusesClientsWithoutACertificateFromItsCa) {
  ASSERT_EQ(start(tls(true, false)), "");
  EXPECT_TRUE(health(client_tls("ca.pem", "client.pem", "client.key")).ok());
  EXPECT_TRUE(convert(client_tls("ca.pem", "client.pem", "client.key"), "").ok());
  EXPECT_EQ(health(client_tls("ca.pem")).error_code(), grpc::StatusCode::UNAVAILABLE);
  EXPECT_EQ(convert(client_tls("ca.pem"), "").error_code(), grpc::StatusCode::UNAVAILABLE);
  EXPECT_EQ(health(client_tls("ca.pem", "other_client.pem", "other_client.key")).error_code(),
            grpc::StatusCode::UNAVAILABLE);
}

TEST_F(SecurityTest, ConvertAndReflectionNeedAnAcceptedTokenHealthDoesNot) {
  ASSERT_EQ(start(tls(true, true)), "");
  const auto credentials = client_tls("ca.pem", "client.pem", "client.key");
  EXPECT_TRUE(health(credentials).ok());
  EXPECT_EQ(convert(credentials, "").error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(convert(credentials, "alpha-token-but-longer").error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(convert(credentials, "alpha").error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(reflection(credentials).error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_TRUE(convert(credentials, "alpha-token").ok());
  EXPECT_TRUE(convert(credentials, "beta-token").ok());
  EXPECT_EQ(convert(credentials, "# accepted tokens").error_code(), grpc::StatusCode::UNAUTHENTICATED);

  // Refusals are logged with the method and who called (for Convert, the address and port too), never with what was
  // presented.
  const std::string text = log();
  EXPECT_NE(text.find("unauthenticated call method=/quadify.v1.MeshConverter/Convert peer=ipv4:127.0.0.1:"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("identity=quadify-test-client"), std::string::npos) << text;
  EXPECT_NE(text.find("method=/grpc.reflection.v1alpha.ServerReflection/ServerReflectionInfo"), std::string::npos)
      << text;
  EXPECT_EQ(text.find("alpha-token-but-longer"), std::string::npos) << text;
  EXPECT_EQ(text.find("alpha-token"), std::string::npos) << text;
}

TEST_F(SecurityTest, TokensOverPlaintextNeedTheExplicitFlagAndThenWorkOnLoopback) {
  SecurityOptions plaintext;
  plaintext.auth_token_file = file("tokens.txt");
  const std::string refused = start(plaintext);
  EXPECT_NE(refused.find("--allow-insecure-tokens"), std::string::npos) << refused;
  EXPECT_EQ(server_, nullptr);

  plaintext.allow_insecure_tokens = true;
  ASSERT_EQ(start(plaintext), "");
  EXPECT_TRUE(health(grpc::InsecureChannelCredentials()).ok());
  EXPECT_EQ(convert(grpc::InsecureChannelCredentials(), "").error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(convert(grpc::InsecureChannelCredentials(), "gamma").error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_TRUE(convert(grpc::InsecureChannelCredentials(), "beta-token").ok());
}

// Each bad file stops the start with a message naming the flag and the file; no server runs.
TEST_F(SecurityTest, BadSecurityFilesAreRefusedAtStartNamingTheFile) {
  write(dir_ / "garbage.pem", "-----BEGIN CERTIFICATE-----\nbm90IGEgY2VydGlmaWNhdGU=\n-----END CERTIFICATE-----\n");
  write(dir_ / "empty.txt", "# only a comment\n\n");
  struct Case {
    std::string what;
    SecurityOptions options;
    std::string expected;  // in the error, besides the file's name
  };
  std::vector<Case> cases;
  auto with = [&](const std::string& what, auto change, const std::string& named, const std::string& expected) {
    SecurityOptions o = tls(true, true);
    change(o);
    cases.push_back({what + " (" + named + ")", o, expected});
  };
  with(
      "missing certificate", [&](SecurityOptions& o) { o.tls_cert = file("absent.pem"); }, "absent.pem", "--tls-cert");
  with(
      "missing key", [&](SecurityOptions& o) { o.tls_key = file("absent.key"); }, "absent.key", "--tls-key");
  with(
      "malformed certificate", [&](SecurityOptions& o) { o.tls_cert = file("garbage.pem"); }, "garbage.pem",
      "not a PEM certificate");
  with(
      "key that is a certificate", [&](SecurityOptions& o) { o.tls_key = file("ca.pem"); }, "ca.pem",
      "not a PEM private key");
  with(
      "key of another certificate", [&](SecurityOptions& o) { o.tls_key = file("client.key"); }, "client.key",
      "does not belong");
  with(
      "malformed client CA", [&](SecurityOptions& o) { o.tls_client_ca = file("tokens.txt"); }, "tokens.txt",
      "--tls-client-ca");
  with(
      "missing token file", [&](SecurityOptions& o) { o.auth_token_file = file("absent.txt"); }, "absent.txt",
      "--auth-token-file");
  with(
      "token file without tokens", [&](SecurityOptions& o) { o.auth_token_file = file("empty.txt"); }, "empty.txt",
      "no token");
  with(
      "certificate without key", [&](SecurityOptions& o) { o.tls_key.clear(); }, "--tls-key", "--tls-cert");
  for (const Case& c : cases) {
    const std::string error = start(c.options);
    EXPECT_EQ(server_, nullptr) << c.what;
    EXPECT_NE(error.find(c.expected), std::string::npos) << c.what << ": " << error;
    const std::string named = c.what.substr(c.what.find('(') + 1, c.what.size() - c.what.find('(') - 2);
    EXPECT_NE(error.find(named), std::string::npos) << c.what << ": " << error;
  }
  SecurityOptions ca_without_tls;
  ca_without_tls.tls_client_ca = file("ca.pem");
  EXPECT_NE(start(ca_without_tls).find("--tls-client-ca needs"), std::string::npos);
}

TEST(TokenFile, SkipsCommentsAndBlankLinesAndTrimsTokens) {
  char pattern[] = "/tmp/quadify-tokens-XXXXXX";
  const int fd = mkstemp(pattern);
  ASSERT_GE(fd, 0);
  close(fd);
  write(pattern, "# comment\n\n\t one \r\ntwo\n   # indented comment\n");
  std::string error;
  const auto tokens = read_token_file(pattern, error);
  fs::remove(pattern);
  ASSERT_TRUE(tokens) << error;
  EXPECT_EQ(*tokens, (std::vector<std::string>{"one", "two"}));
  const TokenSet set(*tokens);
  EXPECT_TRUE(set.accepts("one"));
  EXPECT_TRUE(set.accepts("two"));
  EXPECT_FALSE(set.accepts("on"));
  EXPECT_FALSE(set.accepts("one "));
  EXPECT_FALSE(set.accepts(""));
}

}  // namespace
}  // namespace quadify::server
