// A server on a shop network: TLS and mutual TLS (certificates made at test time by openssl,
// tests/server/test_certificates.h), bearer tokens with rights, revocation and reloading, the
// per-client admission limit, the plaintext probe port, and what the log says about clients. All on
// 127.0.0.1; every wait is for an event (with a generous bound), never a timing assertion.
#include <algorithm>
#include <cctype>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "api/sha256.h"
#include "client/grpc_remote.h"
#include "gmock/gmock.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "grpcpp/grpcpp.h"
#include "gtest/gtest.h"
#include "reflection_wire.pb.h"
#include "server/client_limits.h"
#include "server/server_runner.h"
#include "server/token_auth.h"
#include "tests/server/test_certificates.h"
#include "tests/server/test_server.h"

namespace sp::testing {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using Clock = std::chrono::steady_clock;

// A planner that answers at once, or holds every call of a mesh with `hold_faces` faces until
// released, so a test can keep one client's calls running while another calls.
struct Gate {
  int64_t hold_faces = -1;
  std::mutex mutex;
  std::condition_variable cv;
  bool released = false;
  void Release() {
    std::lock_guard<std::mutex> lock(mutex);
    released = true;
    cv.notify_all();
  }
};

server::PlannerBackend GateBackend(Gate* gate) {
  server::PlannerBackend backend;
  backend.validate = [](const PlanOptions&, const LoadedMesh&) { return absl::OkStatus(); };
  backend.plan = [gate](const LoadedMesh& mesh, const PlanOptions&, const StopToken&,
                        Progress*) -> absl::StatusOr<SetupPlan> {
    const int64_t faces = static_cast<int64_t>(mesh.mesh.faces.size());
    if (faces == gate->hold_faces) {
      std::unique_lock<std::mutex> lock(gate->mutex);
      gate->cv.wait(lock, [gate] { return gate->released; });
    }
    SetupPlan plan;
    Setup setup;
    setup.direction = {0, 0, 1};
    setup.rotation = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    setup.quaternion = {1, 0, 0, 0};
    setup.face_count = faces;
    plan.setups.push_back(setup);
    plan.face_setup.assign(static_cast<size_t>(faces), 0);
    plan.coverage = 1.0;
    plan.stats.faces = faces;
    return plan;
  };
  return backend;
}

// One tetrahedron: 4 faces.
v1::PlanRequest SmallRequest() {
  TriangleMesh mesh;
  mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  mesh.faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  return ArraysRequest(mesh);
}

// The same tetrahedron twice (8 faces): the request the Gate can hold.
v1::PlanRequest HeldRequest() {
  TriangleMesh mesh;
  mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {5, 0, 0}, {6, 0, 0}, {5, 1, 0}, {5, 0, 1}};
  mesh.faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}, {4, 6, 5}, {4, 5, 7}, {4, 7, 6}, {5, 6, 7}};
  return ArraysRequest(mesh);
}

std::string Sha256Hex(const std::string& text) {
  api::Sha256 digest;
  digest.Update(text);
  return api::ToHex(digest.Finish());
}

std::shared_ptr<grpc::ChannelCredentials> TlsClient(const std::string& ca_file, const KeyPair* client = nullptr) {
  grpc::SslCredentialsOptions options;
  options.pem_root_certs = ReadFile(ca_file);
  if (client != nullptr) {
    options.pem_cert_chain = ReadFile(client->cert);
    options.pem_private_key = ReadFile(client->key);
  }
  return grpc::SslCredentials(options);
}

grpc::Status CallPlan(const std::shared_ptr<grpc::Channel>& channel, const v1::PlanRequest& request,
                      const std::string& token = "", const char* method = "Plan") {
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(20));
  if (!token.empty()) context.AddMetadata("authorization", "Bearer " + token);
  auto stub = v1::SetupPlanner::NewStub(channel);
  if (std::string(method) == "SolveMhp") {
    v1::MhpRequest mhp;
    v1::MhpResponse response;
    return stub->SolveMhp(&context, mhp, &response);
  }
  v1::PlanResponse response;
  return stub->Plan(&context, request, &response);
}

grpc::Status CallHealth(const std::shared_ptr<grpc::Channel>& channel) {
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(20));
  grpc::health::v1::HealthCheckRequest request;
  grpc::health::v1::HealthCheckResponse response;
  return grpc::health::v1::Health::NewStub(channel)->Check(&context, request, &response);
}

// The services reflection lists over `channel` (no token, no metadata at all).
std::vector<std::string> ReflectedServices(const std::shared_ptr<grpc::Channel>& channel) {
  const grpc::internal::RpcMethod method("/grpc.reflection.v1alpha.ServerReflection/ServerReflectionInfo",
                                         grpc::internal::RpcMethod::BIDI_STREAMING, channel);
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(20));
  auto stream = std::unique_ptr<grpc::ClientReaderWriter<sp_test::reflection::ServerReflectionRequest,
                                                         sp_test::reflection::ServerReflectionResponse>>(
      grpc::internal::ClientReaderWriterFactory<sp_test::reflection::ServerReflectionRequest,
                                                sp_test::reflection::ServerReflectionResponse>::Create(channel.get(),
                                                                                                       method,
                                                                                                       &context));
  sp_test::reflection::ServerReflectionRequest list;
  list.set_list_services("");
  std::vector<std::string> names;
  sp_test::reflection::ServerReflectionResponse response;
  if (stream->Write(list) && stream->Read(&response)) {
    for (const auto& s : response.list_services_response().service()) names.push_back(s.name());
  }
  stream->WritesDone();
  stream->Finish();
  return names;
}

// Waits (at most a minute, polling) until `done` holds; true when it did.
template <typename Predicate>
bool Eventually(Predicate done) {
  const auto give_up = Clock::now() + std::chrono::seconds(60);
  while (Clock::now() < give_up) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return done();
}

// A CA, a server certificate for 127.0.0.1, and a server started with it.
struct TlsSetup {
  TempDir dir;
  KeyPair ca = MakeCa(dir, "ca");
  KeyPair server_cert = IssueCertificate(dir, ca, "server", "localhost", true);

  server::ServerConfig Config() const {
    server::ServerConfig config;
    config.tls.cert_file = server_cert.cert;
    config.tls.key_file = server_cert.key;
    config.tls.reload_seconds = 1;
    return config;
  }
};

TEST(TlsServer, PlaintextClientFailsCleanlyAndATlsClientPlans) {
  TlsSetup tls;
  Gate gate;
  TestServer server(GateBackend(&gate), tls.Config());
  ASSERT_TRUE(server.ok());
  const grpc::Status plaintext = CallPlan(server.Channel(), SmallRequest());
  EXPECT_EQ(plaintext.error_code(), grpc::StatusCode::UNAVAILABLE) << plaintext.error_message();
  EXPECT_EQ(CallHealth(server.Channel()).error_code(), grpc::StatusCode::UNAVAILABLE);
  // The server is unharmed by the failed handshakes.
  const grpc::Status secure = CallPlan(server.Channel(TlsClient(tls.ca.cert)), SmallRequest());
  EXPECT_TRUE(secure.ok()) << secure.error_message();
  EXPECT_TRUE(CallHealth(server.Channel(TlsClient(tls.ca.cert))).ok());
  // A client that trusts another CA refuses the server.
  const KeyPair other_ca = MakeCa(tls.dir, "other-ca");
  EXPECT_EQ(CallPlan(server.Channel(TlsClient(other_ca.cert)), SmallRequest()).error_code(),
            grpc::StatusCode::UNAVAILABLE);
}

TEST(TlsServer, TheCliClientPlansWithACaFileAndReportsAMissingOne) {
  TlsSetup tls;
  Gate gate;
  TestServer server(GateBackend(&gate), tls.Config());
  ASSERT_TRUE(server.ok());
  const std::string mesh = std::string(SP_SOURCE_DIR) + "/examples/torus.stl";
  PlanOptions options;
  options.tool.radius = 0.5;
  cli::ServerConnection connection{server.address()};
  connection.tls_ca_file = tls.ca.cert;
  auto plan = cli::grpc_remote::PlanViaServer(connection, mesh, {}, options, nullptr, 30);
  EXPECT_TRUE(plan.ok()) << plan.status();
  auto health = cli::grpc_remote::QueryHealth(connection, "", 10);
  ASSERT_TRUE(health.ok()) << health.status();
  EXPECT_EQ(*health, "SERVING");
  // Plaintext from the CLI: Unavailable naming the address, no hang, no crash.
  auto plaintext = cli::grpc_remote::PlanViaServer({server.address()}, mesh, {}, options, nullptr, 30);
  EXPECT_EQ(plaintext.status().code(), absl::StatusCode::kUnavailable);
  EXPECT_THAT(std::string(plaintext.status().message()), HasSubstr(server.address()));
  connection.tls_ca_file = tls.dir.File("no-such-ca.crt");
  auto missing = cli::grpc_remote::PlanViaServer(connection, mesh, {}, options, nullptr, 30);
  EXPECT_EQ(missing.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(std::string(missing.status().message()), HasSubstr("--tls-ca"));
}

TEST(MutualTls, OnlyClientsWithACertificateFromTheClientCaGetIn) {
  TlsSetup tls;
  const KeyPair client_ca = MakeCa(tls.dir, "client-ca");
  const KeyPair good = IssueCertificate(tls.dir, client_ca, "cell-3", "cell-3", false);
  const KeyPair stranger_ca = MakeCa(tls.dir, "stranger-ca");
  const KeyPair stranger = IssueCertificate(tls.dir, stranger_ca, "stranger", "cell-3", false);
  server::ServerConfig config = tls.Config();
  config.tls.client_ca_file = client_ca.cert;
  Gate gate;
  TestServer server(GateBackend(&gate), config);
  ASSERT_TRUE(server.ok());

  EXPECT_EQ(CallPlan(server.Channel(TlsClient(tls.ca.cert)), SmallRequest()).error_code(),
            grpc::StatusCode::UNAVAILABLE);
  EXPECT_EQ(CallPlan(server.Channel(TlsClient(tls.ca.cert, &stranger)), SmallRequest()).error_code(),
            grpc::StatusCode::UNAVAILABLE);
  const grpc::Status admitted = CallPlan(server.Channel(TlsClient(tls.ca.cert, &good)), SmallRequest());
  EXPECT_TRUE(admitted.ok()) << admitted.error_message();
  // Refused handshakes never become calls: the one log line is the admitted call, named by the
  // certificate's subject.
  const std::vector<std::string> lines = server.log().Lines();
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_THAT(lines[0], HasSubstr("status=OK"));
  EXPECT_THAT(lines[0], HasSubstr("client=cert:"));
  EXPECT_THAT(lines[0], HasSubstr("cell-3"));

  // The CLI's client with --tls-cert / --tls-key.
  cli::ServerConnection connection{server.address()};
  connection.tls_ca_file = tls.ca.cert;
  connection.tls_cert_file = good.cert;
  connection.tls_key_file = good.key;
  auto health = cli::grpc_remote::QueryHealth(connection, "", 10);
  ASSERT_TRUE(health.ok()) << health.status();
  EXPECT_EQ(*health, "SERVING");
}

TEST(TlsServer, ACertificateRotatedOnDiskIsServedToTheNextConnection) {
  TlsSetup tls;
  Gate gate;
  TestServer server(GateBackend(&gate), tls.Config());
  ASSERT_TRUE(server.ok());
  const KeyPair next_ca = MakeCa(tls.dir, "next-ca");
  const KeyPair next = IssueCertificate(tls.dir, next_ca, "next", "localhost", true);
  ASSERT_TRUE(CallPlan(server.Channel(TlsClient(tls.ca.cert)), SmallRequest()).ok());
  ASSERT_FALSE(CallPlan(server.Channel(TlsClient(next_ca.cert)), SmallRequest()).ok());

  // Key first, then the certificate, each replaced in one rename; gRPC's watcher only hands over a
  // pair it read unchanged.
  WriteFile(tls.server_cert.key, ReadFile(next.key));
  WriteFile(tls.server_cert.cert, ReadFile(next.cert));
  EXPECT_TRUE(Eventually([&] { return CallPlan(server.Channel(TlsClient(next_ca.cert)), SmallRequest()).ok(); }));
  // A new connection trusting only the old CA no longer gets in: the old certificate is gone.
  EXPECT_EQ(CallPlan(server.Channel(TlsClient(tls.ca.cert)), SmallRequest()).error_code(),
            grpc::StatusCode::UNAVAILABLE);
}

// A token file with three tokens: a planner, an MHP-only tool and an administrator.
struct Tokens {
  TempDir dir;
  std::string file = dir.File("tokens");
  const std::string planner = "planner-secret-0123456789";
  const std::string mhp_only = "mhp-secret-abcdefghij";
  const std::string admin = "admin-secret-ZYXWVUT";

  Tokens() { Write(true); }
  void Write(bool with_planner) const {
    std::string text = "# name sha256 rights\n";
    if (with_planner) absl::StrAppend(&text, "cam-office ", Sha256Hex(planner), " plan\n");
    absl::StrAppend(&text, "mhp-tool ", Sha256Hex(mhp_only), " mhp   # solver only\n");
    absl::StrAppend(&text, "admin ", Sha256Hex(admin), " plan,mhp\n");
    WriteFile(file, text);
  }
};

TEST(TokenAuth, MissingWrongAndRevokedTokensAreUnauthenticatedAndAGoodOnePlans) {
  Tokens tokens;
  server::ServerConfig config;
  config.service.auth_tokens_file = tokens.file;
  Gate gate;
  TestServer server(GateBackend(&gate), config);
  ASSERT_TRUE(server.ok());
  auto channel = server.Channel();

  const grpc::Status missing = CallPlan(channel, SmallRequest());
  EXPECT_EQ(missing.error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_THAT(missing.error_message(), HasSubstr("authorization: Bearer"));
  EXPECT_EQ(CallPlan(channel, SmallRequest(), "not-a-token").error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(CallPlan(channel, SmallRequest(), Sha256Hex(tokens.planner)).error_code(),
            grpc::StatusCode::UNAUTHENTICATED);  // the hash is not the token
  const grpc::Status good = CallPlan(channel, SmallRequest(), tokens.planner);
  EXPECT_TRUE(good.ok()) << good.error_message();

  tokens.Write(false);  // revoke cam-office
  const grpc::Status revoked = CallPlan(channel, SmallRequest(), tokens.planner);
  EXPECT_EQ(revoked.error_code(), grpc::StatusCode::UNAUTHENTICATED) << revoked.error_message();
  EXPECT_TRUE(CallPlan(channel, SmallRequest(), tokens.admin).ok());

  // The log names the token of each call and never prints a token.
  const std::vector<std::string> lines = server.log().Lines();
  int good_lines = 0;
  for (const std::string& line : lines) {
    EXPECT_THAT(line, Not(HasSubstr(tokens.planner)));
    EXPECT_THAT(line, Not(HasSubstr(tokens.admin)));
    EXPECT_THAT(line, Not(HasSubstr(Sha256Hex(tokens.planner))));
    if (line.find("status=OK") != std::string::npos) {
      ++good_lines;
      EXPECT_THAT(line, ::testing::AnyOf(HasSubstr("client=token:cam-office"), HasSubstr("client=token:admin")));
    }
  }
  EXPECT_EQ(good_lines, 2);
}

TEST(TokenAuth, AKnownTokenWithoutTheRightIsPermissionDenied) {
  Tokens tokens;
  server::ServerConfig config;
  config.service.auth_tokens_file = tokens.file;
  Gate gate;
  TestServer server(GateBackend(&gate), config);
  ASSERT_TRUE(server.ok());
  auto channel = server.Channel();
  const grpc::Status plan_with_mhp_token = CallPlan(channel, SmallRequest(), tokens.mhp_only);
  EXPECT_EQ(plan_with_mhp_token.error_code(), grpc::StatusCode::PERMISSION_DENIED);
  EXPECT_THAT(plan_with_mhp_token.error_message(), HasSubstr("mhp-tool"));
  EXPECT_THAT(plan_with_mhp_token.error_message(), HasSubstr("'plan'"));
  EXPECT_EQ(CallPlan(channel, SmallRequest(), tokens.planner, "SolveMhp").error_code(),
            grpc::StatusCode::PERMISSION_DENIED);
  // With the right, SolveMhp gets past authentication (this backend has no solver).
  EXPECT_EQ(CallPlan(channel, SmallRequest(), tokens.mhp_only, "SolveMhp").error_code(),
            grpc::StatusCode::UNIMPLEMENTED);
  EXPECT_TRUE(CallPlan(channel, SmallRequest(), tokens.planner).ok());
}

TEST(TokenAuth, HealthAndReflectionStayOpenWithoutAToken) {
  Tokens tokens;
  server::ServerConfig config;
  config.service.auth_tokens_file = tokens.file;
  Gate gate;
  TestServer server(GateBackend(&gate), config);
  ASSERT_TRUE(server.ok());
  EXPECT_TRUE(CallHealth(server.Channel()).ok());
  EXPECT_THAT(ReflectedServices(server.Channel()), ::testing::Contains("setupplanner.v1.SetupPlanner"));
  EXPECT_EQ(CallPlan(server.Channel(), SmallRequest()).error_code(), grpc::StatusCode::UNAUTHENTICATED);
}

TEST(TokenAuth, TheCliClientSendsItsTokenFile) {
  Tokens tokens;
  server::ServerConfig config;
  config.service.auth_tokens_file = tokens.file;
  Gate gate;
  TestServer server(GateBackend(&gate), config);
  ASSERT_TRUE(server.ok());
  const std::string mesh = std::string(SP_SOURCE_DIR) + "/examples/torus.stl";
  PlanOptions options;
  options.tool.radius = 0.5;
  cli::ServerConnection connection{server.address()};
  auto without = cli::grpc_remote::PlanViaServer(connection, mesh, {}, options, nullptr, 30);
  EXPECT_EQ(without.status().code(), absl::StatusCode::kUnauthenticated);
  connection.token_file = tokens.dir.File("my-token");
  WriteFile(connection.token_file, tokens.planner + "\n");
  auto with = cli::grpc_remote::PlanViaServer(connection, mesh, {}, options, nullptr, 30);
  EXPECT_TRUE(with.ok()) << with.status();
  WriteFile(connection.token_file, "\n");
  auto empty = cli::grpc_remote::PlanViaServer(connection, mesh, {}, options, nullptr, 30);
  EXPECT_EQ(empty.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(empty.status().message()), HasSubstr("--token-file"));
}

TEST(ClientLimit, OneTokenAtItsLimitDoesNotBlockAnother) {
  Tokens tokens;
  server::ServerConfig config;
  config.service.auth_tokens_file = tokens.file;
  config.service.max_concurrent = 4;
  config.service.max_concurrent_per_client = 1;
  Gate gate;
  gate.hold_faces = 8;
  TestServer server(GateBackend(&gate), config);
  ASSERT_TRUE(server.ok());
  auto channel = server.Channel();
  grpc::Status held_status;
  std::thread held([&] { held_status = CallPlan(channel, HeldRequest(), tokens.planner); });
  ASSERT_TRUE(Eventually([&] { return server.server().service().admitted() == 1; }));

  const grpc::Status second = CallPlan(channel, SmallRequest(), tokens.planner);
  EXPECT_EQ(second.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_THAT(second.error_message(), HasSubstr("--max-concurrent-per-client 1"));
  EXPECT_THAT(second.error_message(), HasSubstr("token:cam-office"));
  const grpc::Status other = CallPlan(channel, SmallRequest(), tokens.admin);
  EXPECT_TRUE(other.ok()) << other.error_message();

  gate.Release();
  held.join();
  EXPECT_TRUE(held_status.ok()) << held_status.error_message();
  EXPECT_TRUE(CallPlan(channel, SmallRequest(), tokens.planner).ok());
}

TEST(ProbePort, ServesHealthInPlaintextAndRefusesThePlanner) {
  TlsSetup tls;
  server::ServerConfig config = tls.Config();
  config.probe_listen = "127.0.0.1:0";
  Gate gate;
  TestServer server(GateBackend(&gate), config);
  ASSERT_TRUE(server.ok());
  const int probe = server.server().probe_port();
  ASSERT_GT(probe, 0);
  auto plaintext = server.Channel(grpc::InsecureChannelCredentials(), probe);
  EXPECT_TRUE(CallHealth(plaintext).ok());
  const grpc::Status plan = CallPlan(plaintext, SmallRequest());
  EXPECT_EQ(plan.error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_THAT(plan.error_message(), HasSubstr("plaintext"));
  EXPECT_TRUE(CallPlan(server.Channel(TlsClient(tls.ca.cert)), SmallRequest()).ok());
}

TEST(ServerConfigCheck, NamesTheFlagOfABadTlsOrTokenSetting) {
  TlsSetup tls;
  struct Case {
    std::function<void(server::ServerConfig*)> spoil;
    const char* message;
  };
  const std::string nowhere = tls.dir.File("missing.pem");
  const std::vector<Case> cases = {
      {[&](server::ServerConfig* c) { c->tls.key_file.clear(); }, "--tls-cert and --tls-key go together"},
      {[&](server::ServerConfig* c) { c->tls.cert_file = nowhere; }, "--tls-cert: cannot read"},
      {[&](server::ServerConfig* c) { c->tls.key_file = tls.server_cert.cert; }, "--tls-key: "},
      {[&](server::ServerConfig* c) { c->tls.client_ca_file = tls.server_cert.key; }, "--tls-client-ca: "},
      {[&](server::ServerConfig* c) { c->tls.reload_seconds = 0; }, "--tls-reload-seconds"},
      {[&](server::ServerConfig* c) { c->tls = {}, c->tls.client_ca_file = tls.ca.cert; }, "--tls-client-ca needs"},
      {[&](server::ServerConfig* c) { c->tls = {}, c->probe_listen = "127.0.0.1:0"; }, "--probe-listen"},
      {[&](server::ServerConfig* c) { c->service.auth_tokens_file = nowhere; }, "--auth-tokens: cannot read"},
      {[&](server::ServerConfig* c) { c->service.max_concurrent_per_client = 9; }, "max_concurrent_per_client"},
  };
  for (const Case& test_case : cases) {
    server::ServerConfig config = tls.Config();
    test_case.spoil(&config);
    const absl::Status status = server::ValidateServerConfig(config);
    EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << test_case.message;
    EXPECT_THAT(std::string(status.message()), HasSubstr(test_case.message));
  }
  EXPECT_TRUE(server::ValidateServerConfig(tls.Config()).ok());
}

TEST(TokenTable, MalformedLinesNameTheLineAndNeverEchoTheSecret) {
  const std::string hash = Sha256Hex("t");
  struct Case {
    std::string text;
    const char* message;
  };
  const std::vector<Case> cases = {
      {"a " + hash, "line 1: expected NAME SHA256_HEX RIGHTS, found 2 fields"},
      {"\n\nbad/name " + hash + " plan", "line 3: name 'bad/name'"},
      {"a my-plain-token plan", "must be 64 hex digits"},
      {"a " + hash + " plan,read", "right 'read'"},
      {"a " + hash + " plan\nb " + hash + " mhp", "line 2: 'b' has the same token as 'a'"},
      {"a " + hash + " plan\na " + Sha256Hex("u") + " mhp", "name 'a' is already used on line 1"},
  };
  for (const Case& test_case : cases) {
    auto table = server::TokenTable::Parse(test_case.text, "tokens.txt");
    ASSERT_FALSE(table.ok()) << test_case.text;
    EXPECT_EQ(table.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_THAT(std::string(table.status().message()), HasSubstr("tokens.txt: "));
    EXPECT_THAT(std::string(table.status().message()), HasSubstr(test_case.message));
    EXPECT_THAT(std::string(table.status().message()), Not(HasSubstr("my-plain-token")));
  }
}

TEST(TokenTable, AuthorizeChecksTheMetadataTheTokenAndTheRight) {
  std::string upper_hash = Sha256Hex("s3cret");
  for (char& c : upper_hash) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  auto table = server::TokenTable::Parse("# comment only\nshop " + upper_hash + " plan\n\n", "f");
  ASSERT_TRUE(table.ok()) << table.status();
  EXPECT_EQ(table->size(), 1u);
  using V = std::vector<absl::string_view>;
  const std::string huge(1 << 16, 'x');
  EXPECT_EQ(*table->Authorize(V{"Bearer s3cret"}, "UploadPlan"), "shop");
  EXPECT_EQ(*table->Authorize(V{"Bearer s3cret"}, "StreamPlan"), "shop");
  EXPECT_EQ(table->Authorize(V{"Bearer s3cret"}, "SolveMhp").status().code(), absl::StatusCode::kPermissionDenied);
  EXPECT_EQ(table->Authorize(V{"Bearer s3cret"}, "SomeFutureMethod").status().code(),
            absl::StatusCode::kPermissionDenied);
  for (const V& bad : {V{}, V{"Bearer s3cret", "Bearer s3cret"}, V{"s3cret"}, V{"Bearer "}, V{"bearer s3cret"},
                       V{"Bearer s3cret "}, V{huge}}) {
    const auto result = table->Authorize(bad, "Plan");
    EXPECT_EQ(result.status().code(), absl::StatusCode::kUnauthenticated);
    EXPECT_THAT(std::string(result.status().message()), Not(HasSubstr("s3cret")));
  }
}

// ClientLimits against a plain count kept beside it, on random admit/release sequences.
TEST(ClientLimits, MatchesAPlainCountOnRandomSequences) {
  std::mt19937 random(20260101);
  for (int round = 0; round < 50; ++round) {
    const int total = 1 + static_cast<int>(random() % 6);
    const int per_client = 1 + static_cast<int>(random() % total);
    server::ClientLimits limits(total, per_client);
    std::vector<std::string> clients = {"", "token:a", "token:b", "cert:CN=c"};
    std::vector<std::string> running;
    for (int step = 0; step < 200; ++step) {
      if (!running.empty() && random() % 3 == 0) {
        const size_t i = random() % running.size();
        limits.Release(running[i]);
        running.erase(running.begin() + static_cast<std::ptrdiff_t>(i));
        continue;
      }
      const std::string& client = clients[random() % clients.size()];
      const int mine = static_cast<int>(std::count(running.begin(), running.end(), client));
      const bool expected = static_cast<int>(running.size()) < total && (client.empty() || mine < per_client);
      const absl::Status status = limits.TryAdmit(client);
      ASSERT_EQ(status.ok(), expected) << status;
      if (status.ok()) running.push_back(client);
      if (!status.ok()) {
        EXPECT_EQ(status.code(), absl::StatusCode::kResourceExhausted);
      }
      ASSERT_EQ(limits.admitted(), static_cast<int>(running.size()));
    }
  }
}

TEST(ListenAddress, LoopbackIsToldApartFromTheNetwork) {
  for (const char* loopback : {"127.0.0.1:50051", "127.0.0.2:1", "[::1]:50051", "localhost:50051", "unix:/tmp/s"}) {
    EXPECT_TRUE(server::IsLoopbackAddress(loopback)) << loopback;
  }
  for (const char* network : {"0.0.0.0:50051", "[::]:50051", "192.168.1.5:50051", "planner.shop:50051", ":50051"}) {
    EXPECT_FALSE(server::IsLoopbackAddress(network)) << network;
  }
  EXPECT_EQ(server::ServerConfig().listen, "127.0.0.1:50051");
}

}  // namespace
}  // namespace sp::testing
