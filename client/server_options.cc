#include "client/server_options.h"

#include "absl/strings/str_cat.h"

namespace sp::cli {

const std::set<std::string>& ServerOptionsWithValue() {
  static const std::set<std::string> kNames = {"server", "tls-ca", "tls-cert", "tls-key", "token-file"};
  return kNames;
}

absl::StatusOr<ServerConnection> ParseServerConnection(const Args& args) {
  ServerConnection server;
  server.address = args.Get("server");
  server.tls_ca_file = args.Get("tls-ca");
  server.tls_cert_file = args.Get("tls-cert");
  server.tls_key_file = args.Get("tls-key");
  server.token_file = args.Get("token-file");
  for (const char* name : {"tls-ca", "tls-cert", "tls-key", "token-file"}) {
    if (args.Has(name) && args.Get(name).empty()) {
      return absl::InvalidArgumentError(absl::StrCat("--", name, " needs a file name"));
    }
    if (args.Has(name) && !args.Has("server")) {
      return absl::InvalidArgumentError(absl::StrCat("--", name, " needs --server: it says how to reach a server"));
    }
  }
  if (args.Has("server") && server.address.empty()) return absl::InvalidArgumentError("--server needs HOST:PORT");
  if (server.tls_cert_file.empty() != server.tls_key_file.empty()) {
    return absl::InvalidArgumentError("--tls-cert and --tls-key go together (this client's certificate and its key)");
  }
  return server;
}

}  // namespace sp::cli
