// Where and how the CLI reaches a setup-planner-server: the address, TLS and the bearer token
// (client/server_options.h parses them from the flags; client/grpc_remote.h makes the calls).
#ifndef SETUP_PLANNER_CLIENT_SERVER_CONNECTION_H_
#define SETUP_PLANNER_CLIENT_SERVER_CONNECTION_H_

#include <string>
#include <utility>

namespace sp::cli {

// How to reach a server (`--server`, `--tls-ca`, `--tls-cert`, `--tls-key`, `--token-file`;
// docs/USAGE.md "Through a server"). File contents are read when the call is made.
struct ServerConnection {
  ServerConnection() = default;
  // Plaintext, no token: `{address}` where a connection is expected.
  ServerConnection(std::string address) : address(std::move(address)) {}  // NOLINT(runtime/explicit)

  // host:port.
  std::string address;
  // PEM CA certificate(s) that signed the server's certificate: TLS on. For a certificate from a
  // public CA, the system bundle (/etc/ssl/certs/ca-certificates.crt). Empty, with no tls_cert_file:
  // plaintext.
  std::string tls_ca_file;
  // PEM certificate and key of this client for a server that requires client certificates
  // (mutual TLS); both or neither. Either one alone also turns TLS on (system CA bundle).
  std::string tls_cert_file;
  std::string tls_key_file;
  // A file whose first line is the bearer token; it is sent as `authorization: Bearer TOKEN`.
  std::string token_file;

  bool tls() const { return !tls_ca_file.empty() || !tls_cert_file.empty(); }
};

}  // namespace sp::cli

#endif  // SETUP_PLANNER_CLIENT_SERVER_CONNECTION_H_
