// quadify-server: the MeshConverter gRPC service. Stops gracefully on SIGINT or SIGTERM.
#include <absl/synchronization/mutex.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <thread>

#include "quadify/process_memory.hpp"
#include "server.hpp"
#include "warm_up.hpp"

int main(int argc, char** argv) {
  quadify::proto::tune_process_memory(argv);
  // Debian's abseil checks every Mutex acquisition against a lock-order graph (a debug aid on by default in its
  // build): gRPC takes several locks per call, and the graph showed in the server's profile under small requests.
  absl::SetMutexDeadlockDetectionMode(absl::OnDeadlockCycle::kIgnore);
  quadify::server::ServerOptions options;
  size_t max_message_mb = options.max_message_bytes >> 20;
  std::string log_level = "info";

  CLI::App app{"quadify-server: converts planar triangle meshes to quad meshes over gRPC (quadify.v1)"};
  app.add_option("--listen", options.listen, "host:port to listen on; port 0 picks a free port")->capture_default_str();
  int worker_threads = 0;
  app.add_option("--threads", worker_threads, "conversion worker threads (0: one per core)")
      ->check(CLI::Range(0, 1024))
      ->capture_default_str();
  app.add_option("--core-threads", options.core_threads, "threads one conversion may use (0: all cores)")
      ->check(CLI::Range(0, 1024))
      ->capture_default_str();
  app.add_option("--max-message-mb", max_message_mb, "largest request or response, in MiB")
      ->check(CLI::Range(size_t{1}, size_t{2047}))
      ->capture_default_str();
  app.add_option("--max-triangles", options.max_triangles, "largest mesh accepted, in triangles")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--max-queue", options.max_queue,
                 "requests that may wait for a worker; more are refused at once with RESOURCE_EXHAUSTED "
                 "(default: twice --threads)")
      ->check(CLI::PositiveNumber);
  app.add_option("--max-inflight-triangles", options.max_inflight_triangles,
                 "triangles converting and queued at once, a memory budget; a request over it is refused at once "
                 "(default: no budget)")
      ->check(CLI::PositiveNumber);
  app.add_option("--worker-nice", options.worker_nice,
                 "run conversions this much lower in scheduling priority (nice) than the threads that answer "
                 "health checks, refuse calls and read requests, so those stay prompt while every core converts "
                 "(0: same priority)")
      ->check(CLI::Range(0, 19))
      ->capture_default_str();
  app.add_option("--inline-max-triangles", options.inline_max_triangles,
                 "a request of at most this many triangles converts at once on the gRPC thread that read it when a "
                 "worker is idle, at that thread's priority, saving the hand-off to the worker; what that thread "
                 "would do next (other calls' reads, refusals, health checks) waits for it (0: every request on a "
                 "worker)")
      ->capture_default_str();
  quadify::server::SecurityOptions& security = options.security;
  app.add_option("--tls-cert", security.tls_cert, "PEM certificate chain: serve TLS only (needs --tls-key)");
  app.add_option("--tls-key", security.tls_key, "PEM private key of --tls-cert");
  app.add_option("--tls-client-ca", security.tls_client_ca,
                 "PEM CA certificates: require a client certificate they signed (mTLS)");
  app.add_option("--auth-token-file", security.auth_token_file,
                 "accepted bearer tokens, one per line ('#' comments): Convert and reflection need "
                 "'authorization: Bearer TOKEN'; health stays open");
  app.add_flag("--allow-insecure-tokens", security.allow_insecure_tokens,
               "allow --auth-token-file without TLS (loopback clients only; for tests)");
  app.add_option("--keepalive-time", options.keepalive_time_s, "ping a connection idle this many seconds")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--keepalive-timeout", options.keepalive_timeout_s, "close it if the ping is unanswered this long")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--max-connection-age", options.max_connection_age_s,
                 "seconds before a connection is asked to reconnect (GOAWAY), so load balancers can rebalance "
                 "(default 0: never)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--max-connection-age-grace", options.max_connection_age_grace_s,
                 "seconds calls on an aged connection may still run")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--shutdown-grace", options.shutdown_grace_s,
                 "on SIGTERM, seconds a client may still take to send a request it began or to read its answer, "
                 "once every admitted conversion has finished")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  size_t prefault_mb = quadify::server::kDefaultPrefaultMb;
  app.add_option("--prefault-mb", prefault_mb,
                 "MiB of heap to fault in before health reports SERVING, so that requests up to about that size do not "
                 "pay for fresh pages (resident from the start; 0: off, SERVING at once)")
      ->check(CLI::Range(size_t{0}, size_t{1} << 20))
      ->capture_default_str();
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error, critical or off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}))
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  options.max_message_bytes = max_message_mb << 20;
  options.worker_threads = static_cast<size_t>(worker_threads);
  // Logs go to stderr; stdout carries only the "listening on port" line scripts read.
  spdlog::set_default_logger(spdlog::stderr_color_mt("quadify-server"));
  spdlog::set_level(spdlog::level::from_str(log_level));

  // Block the stop signals in every thread; the main thread waits for them with sigwait.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

  quadify::server::WarmUpFunction warm_up;
  if (prefault_mb > 0) {
    warm_up = [bytes = prefault_mb << 20] {
      const auto start = std::chrono::steady_clock::now();
      const bool touched = quadify::server::prefault_heap(bytes, std::max(1u, std::thread::hardware_concurrency()));
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
      if (touched) {
        spdlog::info("warmed up: {} MiB of heap faulted in, {:.0f} ms; resident {} MiB; SERVING", bytes >> 20, ms,
                     quadify::server::resident_bytes() >> 20);
      } else {
        spdlog::warn("warm-up: cannot allocate {} MiB (--prefault-mb); SERVING without it", bytes >> 20);
      }
    };
  }
  std::string error;
  auto server = quadify::server::QuadifyServer::start(options, error, &quadify::convert, std::move(warm_up));
  if (!server) {
    spdlog::critical("{}", error);
    return 1;
  }
  server->wait_until_serving();  // health is NOT_SERVING until then; scripts that wait for the line below get SERVING
  // Scripts read the bound port from this line (useful with --listen HOST:0).
  std::printf("quadify-server listening on port %d\n", server->port());
  std::fflush(stdout);

  int signal_number = 0;
  sigwait(&stop_signals, &signal_number);
  spdlog::info("received {}: draining {} in-flight requests", signal_number == SIGINT ? "SIGINT" : "SIGTERM",
               server->in_flight());
  server->shutdown();
  spdlog::info("stopped");
  return 0;
}
