#include "server/tls_credentials.h"

#include <fstream>
#include <sstream>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "grpc/grpc_security_constants.h"
#include "grpcpp/security/tls_certificate_provider.h"
#include "grpcpp/security/tls_credentials_options.h"

namespace sp::server {
namespace {

absl::Status CheckPemFile(const char* flag, const std::string& path, bool want_key) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return absl::InvalidArgumentError(absl::StrCat(flag, ": cannot read ", path));
  std::ostringstream text;
  text << in.rdbuf();
  const std::string pem = text.str();
  // "-----BEGIN PRIVATE KEY-----", "BEGIN RSA PRIVATE KEY", "BEGIN EC PRIVATE KEY" are all keys.
  const bool found =
      want_key ? absl::StrContains(pem, "PRIVATE KEY-----") : absl::StrContains(pem, "-----BEGIN CERTIFICATE-----");
  if (!found) {
    return absl::InvalidArgumentError(
        absl::StrCat(flag, ": ", path, " holds no PEM ", want_key ? "private key" : "certificate"));
  }
  return absl::OkStatus();
}

std::string FirstProperty(const grpc::AuthContext& auth, const char* name) {
  const std::vector<grpc::string_ref> values = auth.FindPropertyValues(name);
  return values.empty() ? std::string() : std::string(values.front().data(), values.front().size());
}

}  // namespace

absl::Status CheckTlsFiles(const TlsFiles& files) {
  if (!files.enabled()) {
    if (!files.client_ca_file.empty()) {
      return absl::InvalidArgumentError("--tls-client-ca needs --tls-cert and --tls-key (mutual TLS is TLS first)");
    }
    return absl::OkStatus();
  }
  if (files.cert_file.empty() || files.key_file.empty()) {
    return absl::InvalidArgumentError("--tls-cert and --tls-key go together");
  }
  if (files.reload_seconds < 1) {
    return absl::InvalidArgumentError(absl::StrCat("--tls-reload-seconds: ", files.reload_seconds, " must be >= 1"));
  }
  if (absl::Status s = CheckPemFile("--tls-cert", files.cert_file, false); !s.ok()) return s;
  if (absl::Status s = CheckPemFile("--tls-key", files.key_file, true); !s.ok()) return s;
  if (!files.client_ca_file.empty()) return CheckPemFile("--tls-client-ca", files.client_ca_file, false);
  return absl::OkStatus();
}

std::shared_ptr<grpc::ServerCredentials> ServerCredentialsFor(const TlsFiles& files) {
  if (!files.enabled()) return grpc::InsecureServerCredentials();
  // grpcpp/security/tls_certificate_provider.h: the provider re-reads the files every
  // refresh_interval_sec and hands changed ones to the handshaker of new connections.
  auto provider =
      files.client_ca_file.empty()
          ? std::make_shared<grpc::experimental::FileWatcherCertificateProvider>(
                files.key_file, files.cert_file, static_cast<unsigned>(files.reload_seconds))
          : std::make_shared<grpc::experimental::FileWatcherCertificateProvider>(
                files.key_file, files.cert_file, files.client_ca_file, static_cast<unsigned>(files.reload_seconds));
  grpc::experimental::TlsServerCredentialsOptions options(provider);
  options.watch_identity_key_cert_pairs();
  if (!files.client_ca_file.empty()) {
    options.watch_root_certs();
    options.set_cert_request_type(GRPC_SSL_REQUEST_AND_REQUIRE_CLIENT_CERTIFICATE_AND_VERIFY);
  } else {
    options.set_cert_request_type(GRPC_SSL_DONT_REQUEST_CLIENT_CERTIFICATE);
  }
  return grpc::experimental::TlsServerCredentials(options);
}

bool IsTlsConnection(const grpc::AuthContext& auth) {
  return FirstProperty(auth, GRPC_TRANSPORT_SECURITY_LEVEL_PROPERTY_NAME) == "TSI_PRIVACY_AND_INTEGRITY";
}

std::string ClientCertificateSubject(const grpc::AuthContext& auth) {
  if (!auth.IsPeerAuthenticated()) return "";
  std::string subject = FirstProperty(auth, GRPC_X509_SUBJECT_PROPERTY_NAME);
  if (subject.empty()) subject = FirstProperty(auth, GRPC_X509_CN_PROPERTY_NAME);
  return subject;
}

}  // namespace sp::server
