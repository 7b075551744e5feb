// setup-planner-server: serves setupplanner.v1.SetupPlanner, grpc.health.v1.Health and server
// reflection (docs/DEPLOY.md). SIGTERM or SIGINT shuts down gracefully: health turns NOT_SERVING,
// new calls are refused, running plans get --shutdown-grace-seconds to finish and are then
// cancelled. SIGHUP is acknowledged: TLS files and the token file are watched for changes.
#include <pthread.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <string>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/flags/usage.h"
#include "server/flag_spelling.h"
#include "server/production_backend.h"
#include "server/server_runner.h"
#include "server/worker_pool.h"

ABSL_FLAG(std::string, listen, "127.0.0.1:50051",
          "host:port to listen on (port 0 picks a free one); loopback unless told otherwise, "
          "0.0.0.0:50051 for every interface");
ABSL_FLAG(std::string, tls_cert, "", "PEM certificate chain of the server: TLS on --listen (with --tls-key)");
ABSL_FLAG(std::string, tls_key, "", "PEM private key of the server (with --tls-cert)");
ABSL_FLAG(std::string, tls_client_ca, "",
          "PEM CA certificate(s): mutual TLS, only clients with a certificate signed by them get in");
ABSL_FLAG(int, tls_reload_seconds, 10,
          "how often the TLS files are checked for a change; a rotated certificate is served to new "
          "connections");
ABSL_FLAG(std::string, probe_listen, "",
          "with TLS, a plaintext host:port serving only health and reflection (for probes without TLS)");
ABSL_FLAG(std::string, auth_tokens, "",
          "file of hashed bearer tokens and their rights (docs/DEPLOY.md); every planner call then "
          "needs one. Read again when it changes");
ABSL_FLAG(int, max_message_mb, 64,
          "largest single request message in MiB (Plan, StreamPlan, SolveMhp, one UploadPlan message); "
          "large meshes travel in chunks with UploadPlan");
ABSL_FLAG(int, max_upload_mb, 1024, "largest mesh one UploadPlan call may stream, in MiB");
ABSL_FLAG(int, max_concurrent, 8,
          "plans (and MHP solves) admitted at once, running or waiting for a worker; one more "
          "gets RESOURCE_EXHAUSTED");
ABSL_FLAG(int, max_concurrent_per_client, 0,
          "calls admitted at once for one token or client certificate (0 = half of --max-concurrent, "
          "rounded up)");
ABSL_FLAG(int64_t, max_faces, 5'000'000, "largest mesh accepted, in faces (0 = no limit)");
ABSL_FLAG(double, step_timeout, 120.0,
          "wall-clock seconds one STEP file may take to read and tessellate (in a child process)");
ABSL_FLAG(int64_t, step_memory_mb, 4096, "address-space limit of the child process that reads a STEP file, MiB");
ABSL_FLAG(int, workers, 0, "worker threads for the computations (0 = one per hardware thread)");
ABSL_FLAG(double, shutdown_grace_seconds, 10.0,
          "on SIGTERM/SIGINT, time running calls get to finish before they are cancelled");

int main(int argc, char** argv) {
  absl::SetProgramUsageMessage(
      "setup-planner-server [--listen ADDR] [--tls-cert FILE --tls-key FILE [--tls-client-ca FILE]] "
      "[--tls-reload-seconds S] [--probe-listen ADDR] [--auth-tokens FILE] [--max-message-mb N] [--max-upload-mb N] "
      "[--max-concurrent N] [--max-concurrent-per-client N] [--max-faces N] [--workers N] [--shutdown-grace-seconds S] "
      "[--step-timeout S] "
      "[--step-memory-mb N]\n"
      "(flag names may also be written with underscores: --max_message_mb)");
  // The documented spelling is --max-message-mb; Abseil's flag names are max_message_mb.
  std::vector<std::string> args = sp::server::UnderscoreFlagNames(std::vector<std::string>(argv, argv + argc));
  std::vector<char*> arg_pointers;
  for (std::string& arg : args) arg_pointers.push_back(arg.data());
  arg_pointers.push_back(nullptr);
  absl::ParseCommandLine(static_cast<int>(args.size()), arg_pointers.data());

  // Block the signals in every thread (gRPC's and the workers inherit this mask) and take them
  // synchronously below, so no handler runs in the middle of gRPC code.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGHUP);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  sp::server::ServerConfig config;
  config.listen = absl::GetFlag(FLAGS_listen);
  config.max_message_bytes = int64_t{absl::GetFlag(FLAGS_max_message_mb)} << 20;
  config.tls.cert_file = absl::GetFlag(FLAGS_tls_cert);
  config.tls.key_file = absl::GetFlag(FLAGS_tls_key);
  config.tls.client_ca_file = absl::GetFlag(FLAGS_tls_client_ca);
  config.tls.reload_seconds = absl::GetFlag(FLAGS_tls_reload_seconds);
  config.probe_listen = absl::GetFlag(FLAGS_probe_listen);
  config.service.auth_tokens_file = absl::GetFlag(FLAGS_auth_tokens);
  config.service.max_concurrent = absl::GetFlag(FLAGS_max_concurrent);
  config.service.max_concurrent_per_client = absl::GetFlag(FLAGS_max_concurrent_per_client);
  config.service.max_faces = absl::GetFlag(FLAGS_max_faces);
  config.service.max_upload_bytes = int64_t{absl::GetFlag(FLAGS_max_upload_mb)} << 20;
  config.service.worker_threads = absl::GetFlag(FLAGS_workers);
  config.service.step_worker.seconds = absl::GetFlag(FLAGS_step_timeout);
  config.service.step_worker.memory_mb = absl::GetFlag(FLAGS_step_memory_mb);
  if (!(config.service.step_worker.seconds > 0) || config.service.step_worker.memory_mb < 64) {
    std::fprintf(stderr, "setup-planner-server: --step-timeout must be > 0 and --step-memory-mb >= 64\n");
    return 2;
  }
  const double grace_seconds = absl::GetFlag(FLAGS_shutdown_grace_seconds);
  if (absl::GetFlag(FLAGS_max_message_mb) < 1 || absl::GetFlag(FLAGS_max_message_mb) > 2047) {
    std::fprintf(stderr, "setup-planner-server: --max-message-mb must be in 1 .. 2047\n");
    return 2;
  }
  if (absl::GetFlag(FLAGS_max_upload_mb) < 1 || absl::GetFlag(FLAGS_max_upload_mb) > 65535) {
    std::fprintf(stderr, "setup-planner-server: --max-upload-mb must be in 1 .. 65535\n");
    return 2;
  }
  if (config.service.worker_threads < 0 || !(grace_seconds >= 0.0)) {
    std::fprintf(stderr, "setup-planner-server: --workers and --shutdown-grace-seconds must be >= 0\n");
    return 2;
  }

  // Before listening, so the warning stands above everything the server says later.
  if (!config.tls.enabled() && !sp::server::IsLoopbackAddress(config.listen)) {
    std::fprintf(stderr,
                 "setup-planner-server: WARNING: listening on %s without TLS: part files, plans and tokens "
                 "cross the network in plaintext; use --tls-cert and --tls-key (docs/DEPLOY.md, \"TLS and "
                 "client authentication\")\n",
                 config.listen.c_str());
  }
  auto server = sp::server::RunningServer::Start(config, sp::server::ProductionBackend());
  if (!server.ok()) {
    std::fprintf(stderr, "setup-planner-server: %s\n", std::string(server.status().message()).c_str());
    return server.status().code() == absl::StatusCode::kInvalidArgument ? 2 : 1;
  }
  const int workers =
      config.service.worker_threads > 0 ? config.service.worker_threads : sp::server::WorkerPool::DefaultSize();
  // Tests and scripts read the port from this line.
  std::fprintf(
      stderr,
      "setup-planner-server: listening on port %d (max message %d MiB, max upload %d MiB, max "
      "concurrent %d (%d per client), max faces %lld, %d workers, shutdown grace %g s, step timeout %g s, step memory "
      "%lld MiB)\n",
      (*server)->port(), absl::GetFlag(FLAGS_max_message_mb), absl::GetFlag(FLAGS_max_upload_mb),
      config.service.max_concurrent, sp::server::PerClientLimit(config.service),
      static_cast<long long>(config.service.max_faces), workers, grace_seconds, config.service.step_worker.seconds,
      static_cast<long long>(config.service.step_worker.memory_mb));

  if (config.tls.enabled() || !config.service.auth_tokens_file.empty()) {
    std::fprintf(stderr,
                 "setup-planner-server: TLS %s, tokens %s, probe port %d (health and reflection need neither)\n",
                 !config.tls.enabled()               ? "off"
                 : config.tls.client_ca_file.empty() ? "on"
                                                     : "mutual (client certificates required)",
                 config.service.auth_tokens_file.empty() ? "off" : config.service.auth_tokens_file.c_str(),
                 (*server)->probe_port());
  }

  // SIGHUP conventionally means "reload": everything that can change on disk is already watched,
  // so it is acknowledged instead of ending the process (its default action).
  int signal_number = 0;
  while (sigwait(&signals, &signal_number) == 0 && signal_number == SIGHUP) {
    std::fprintf(stderr,
                 "setup-planner-server: SIGHUP: the TLS files are checked every %d s and the token file at every "
                 "call; nothing else to reload\n",
                 config.tls.reload_seconds);
  }
  std::fprintf(stderr, "setup-planner-server: %s received, shutting down\n",
               signal_number == SIGTERM ? "SIGTERM" : "SIGINT");
  (*server)->Shutdown(std::chrono::milliseconds(static_cast<int64_t>(grace_seconds * 1000.0)));
  std::fprintf(stderr, "setup-planner-server: stopped\n");
  return 0;
}
