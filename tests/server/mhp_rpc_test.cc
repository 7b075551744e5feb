// SolveMhp through a server with the production binding equals the in-process solvers
// (core/mhp/mhp.h) on random instances with fixed seeds, and bad instances are INVALID_ARGUMENT
// naming the field and index.
#include <random>

#include "core/mhp/mhp.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "server/production_backend.h"
#include "tests/server/test_server.h"

namespace sp::testing {
namespace {

Vec3 RandomUnit(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  return Normalized(Vec3{g(rng), g(rng), g(rng)});
}

void ToProto(const Vec3& v, v1::Vec3* out) {
  out->set_x(v.x);
  out->set_y(v.y);
  out->set_z(v.z);
}

// m normals with weights and, when `with_duals`, duals made of the hemisphere of each normal
// clipped by one or two random half-spaces that keep the normal inside.
void RandomInstance(std::mt19937_64& rng, int m, bool with_duals, MhpInstance* instance, v1::MhpRequest* request) {
  std::uniform_real_distribution<double> w(0.1, 5.0);
  for (int i = 0; i < m; ++i) {
    const Vec3 n = RandomUnit(rng);
    instance->normals.push_back(n);
    instance->weights.push_back(w(rng));
    ToProto(n, request->add_normals());
    request->add_weights(instance->weights.back());
    if (!with_duals) continue;
    std::vector<Vec3> halfspaces = {n};
    for (int k = static_cast<int>(rng() % 3); k > 0; --k) {
      Vec3 h = RandomUnit(rng);
      if (Dot(h, n) < 0) h = -h;
      halfspaces.push_back(h);
    }
    v1::SphericalPolygon* dual = request->add_duals();
    for (const Vec3& h : halfspaces) ToProto(h, dual->add_halfspaces());
    instance->duals.push_back(SphericalPolygon::FromHalfspaces(halfspaces));
  }
}

TEST(SolveMhpRpc, EqualsTheInProcessSolversOnRandomInstances) {
  TestServer server(server::ProductionBackend());
  ASSERT_TRUE(server.ok());
  auto stub = server.Stub();
  std::mt19937_64 rng(4242);
  for (int trial = 0; trial < 24; ++trial) {
    MhpInstance instance;
    v1::MhpRequest request;
    const bool brute = trial % 4 == 3;
    RandomInstance(rng, 3 + trial % 9, trial % 2 == 1, &instance, &request);
    request.set_algorithm(brute ? v1::MHP_ALGORITHM_BRUTE_FORCE : v1::MHP_ALGORITHM_SWEEP);
    auto expected = brute ? SolveMhpBruteForce(instance) : SolveMhpSweep(instance);
    ASSERT_TRUE(expected.ok()) << expected.status();
    grpc::ClientContext context;
    v1::MhpResponse response;
    const grpc::Status status = stub->SolveMhp(&context, request, &response);
    ASSERT_TRUE(status.ok()) << status.error_message();
    EXPECT_EQ(response.feasible(), expected->feasible);
    EXPECT_EQ(response.objective(), expected->objective);
    ASSERT_EQ(response.sides_size(), 2);
    for (int s = 0; s < 2; ++s) {
      const MhpSide& side = expected->sides[s];
      EXPECT_EQ(response.sides(s).direction().x(), side.direction.x);
      EXPECT_EQ(response.sides(s).direction().y(), side.direction.y);
      EXPECT_EQ(response.sides(s).direction().z(), side.direction.z);
      EXPECT_EQ(std::vector<int>(response.sides(s).members().begin(), response.sides(s).members().end()), side.members);
    }
    EXPECT_EQ(response.stats().circles(), expected->stats.circles);
  }
}

TEST(SolveMhpRpc, BadInstancesAreInvalidArgumentNamingTheField) {
  TestServer server(server::ProductionBackend());
  ASSERT_TRUE(server.ok());
  auto stub = server.Stub();
  auto call = [&](const v1::MhpRequest& request) {
    grpc::ClientContext context;
    v1::MhpResponse response;
    return stub->SolveMhp(&context, request, &response);
  };
  v1::MhpRequest zero;
  ToProto({1, 0, 0}, zero.add_normals());
  ToProto({0, 0, 0}, zero.add_normals());
  grpc::Status status = call(zero);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), ::testing::HasSubstr("normals[1]"));

  v1::MhpRequest weights = zero;
  weights.mutable_normals(1)->set_y(1);
  weights.add_weights(1.0);
  status = call(weights);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), ::testing::HasSubstr("weights"));

  v1::MhpRequest dual = zero;
  dual.mutable_normals(1)->set_y(1);
  dual.add_duals();
  ToProto({0, std::nan(""), 0}, dual.add_duals()->add_halfspaces());
  status = call(dual);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), ::testing::HasSubstr("duals[1].halfspaces[0]"));

  v1::MhpRequest algorithm = dual;
  algorithm.mutable_duals(1)->mutable_halfspaces(0)->set_y(1);
  algorithm.set_algorithm(static_cast<v1::MhpAlgorithm>(9));
  status = call(algorithm);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), ::testing::HasSubstr("algorithm"));
}

}  // namespace
}  // namespace sp::testing
