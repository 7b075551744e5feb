// The server's transport credentials (`--tls-cert`, `--tls-key`, `--tls-client-ca`) on gRPC's own
// TLS stack, and what a call's TLS connection says about its client. The files are watched by
// gRPC's FileWatcherCertificateProvider: a certificate rotated on disk (cert-manager, a renewed
// Let's Encrypt or in-house certificate) is served to new connections without a restart.
// Connections already open keep the certificate they were made with.
#ifndef SETUP_PLANNER_SERVER_TLS_CREDENTIALS_H_
#define SETUP_PLANNER_SERVER_TLS_CREDENTIALS_H_

#include <memory>
#include <string>

#include "absl/status/status.h"
#include "grpcpp/security/auth_context.h"
#include "grpcpp/security/server_credentials.h"

namespace sp::server {

struct TlsFiles {
  // PEM certificate chain and private key of the server; both or neither.
  std::string cert_file;
  std::string key_file;
  // PEM CA certificate(s): when set, only clients presenting a certificate signed by one of them
  // complete the handshake (mutual TLS). Needs cert_file.
  std::string client_ca_file;
  // How often the files are checked for a change, in seconds (>= 1).
  int reload_seconds = 10;

  bool enabled() const { return !cert_file.empty() || !key_file.empty(); }
};

// OK, or InvalidArgument naming the flag and the file that is missing, unreadable or holds no PEM
// block of the expected kind (a key for --tls-key, certificates for the others).
absl::Status CheckTlsFiles(const TlsFiles& files);

// Insecure credentials when `files` is not enabled, else TLS (mutual with client_ca_file).
// Precondition: CheckTlsFiles(files) is OK.
std::shared_ptr<grpc::ServerCredentials> ServerCredentialsFor(const TlsFiles& files);

// True when the call's connection is TLS (privacy and integrity), false for plaintext.
bool IsTlsConnection(const grpc::AuthContext& auth);

// The subject of the client's verified certificate ("CN=cell-3,O=Shop"; its common name if gRPC
// reports no subject), or "" when the client presented none.
std::string ClientCertificateSubject(const grpc::AuthContext& auth);

}  // namespace sp::server

#endif  // SETUP_PLANNER_SERVER_TLS_CREDENTIALS_H_
