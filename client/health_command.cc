// `setup-planner health --server HOST:PORT [--service NAME] [--timeout S]` (and the TLS options of
// client/server_options.h): asks the standard grpc.health.v1 service. Prints the serving status; exits 0 only for
// SERVING (1 otherwise, 2 for usage), so it serves as the container's HEALTHCHECK.
#include <cstdio>

#include "client/args.h"
#include "client/command.h"
#include "client/grpc_remote.h"
#include "client/server_options.h"

namespace sp::cli {

int RunHealth(const CommandArgs& argv) {
  OptionSpec spec{{"service", "timeout"}, {}};
  spec.with_value.insert(ServerOptionsWithValue().begin(), ServerOptionsWithValue().end());
  auto args = Args::Parse(argv, spec);
  if (!args.ok()) return ReportError("health", args.status());
  if (!args->positional().empty() || !args->Has("server")) {
    return ReportError("health", absl::InvalidArgumentError("usage: setup-planner health --server HOST:PORT "
                                                            "[--service NAME] [--timeout S] [--tls-ca FILE] "
                                                            "[--tls-cert FILE --tls-key FILE] [--token-file FILE]"));
  }
  auto server = ParseServerConnection(*args);
  if (!server.ok()) return ReportError("health", server.status());
  auto timeout = args->GetDouble("timeout", 5.0);
  if (!timeout.ok()) return ReportError("health", timeout.status());
  auto status = grpc_remote::QueryHealth(*server, args->Get("service"), *timeout);
  if (!status.ok()) {
    // Unreachable or unknown service is "not healthy", never a usage error.
    std::fprintf(stderr, "setup-planner health: %s\n", std::string(status.status().message()).c_str());
    return 1;
  }
  std::printf("%s\n", status->c_str());
  return *status == "SERVING" ? 0 : 1;
}

}  // namespace sp::cli
