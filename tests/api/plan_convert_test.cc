// The proto <-> core conversion is lossless (random plans, fixed seed) and the status conversion
// keeps every canonical code.
#include "api/plan_convert.h"

#include <random>

#include "api/status_convert.h"
#include "core/common/field_error.h"
#include "gtest/gtest.h"

namespace sp::testing {
namespace {

namespace v1 = ::setupplanner::v1;

SetupPlan RandomPlan(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1e3, 1e3);
  std::uniform_int_distribution<int> n(0, 6);
  SetupPlan plan;
  const int setups = n(rng);
  for (int k = 0; k < setups; ++k) {
    Setup s;
    s.direction = {u(rng), u(rng), u(rng)};
    for (double& v : s.rotation) v = u(rng);
    for (double& v : s.quaternion) v = u(rng);
    s.face_count = static_cast<int64_t>(rng() >> 20);
    s.area = u(rng);
    s.mean_angle = u(rng);
    s.max_angle = u(rng);
    s.max_scallop_height = u(rng);
    for (int p = n(rng); p > 0; --p) {
      Patch patch{static_cast<int64_t>(rng() % 100), u(rng), {}};
      for (int f = n(rng); f > 0; --f) patch.faces.push_back(static_cast<int32_t>(rng() % 1000));
      s.patches.push_back(patch);
    }
    s.nearest_axis = rng() % 2 ? "+Z" : "-X";
    s.axis_angle = u(rng);
    s.frame_direction = rng() % 2;
    s.exclusive_face_count = static_cast<int64_t>(rng() >> 20);
    s.exclusive_area = u(rng);
    for (int f = n(rng); f > 0; --f) s.exclusive_faces.push_back(static_cast<int32_t>(rng() % 1000));
    plan.setups.push_back(s);
  }
  for (int f = n(rng) * 10; f > 0; --f) {
    plan.face_setup.push_back(static_cast<int32_t>(rng() % 5) - 2);
    plan.face_scallop_height.push_back(u(rng));
  }
  plan.objective = u(rng);
  plan.served_quality = u(rng);
  plan.total_area = u(rng);
  plan.assigned_area = u(rng);
  plan.coverage = u(rng);
  plan.unreachable_area = u(rng);
  for (int f = n(rng); f > 0; --f) plan.unreachable_faces.push_back(static_cast<int32_t>(rng()));
  for (int d = n(rng); d > 0; --d) plan.unrefined_directions.push_back({u(rng), u(rng), u(rng)});
  plan.unrefined_served_quality = u(rng);
  plan.part_frame = {{u(rng), u(rng), u(rng)}, {u(rng), u(rng), u(rng)}, {u(rng), u(rng), u(rng)}, rng() % 2 == 0};
  plan.unrefined_coverage = u(rng);
  plan.mhp_feasible = rng() % 2;
  plan.mhp_note = plan.mhp_feasible ? "" : "no split with non-empty duals";
  for (int c = n(rng); c > 0; --c) {
    plan.clusters.push_back({{u(rng), u(rng), u(rng)}, u(rng), static_cast<int32_t>(rng() % 3) - 1});
  }
  plan.reachable_area = u(rng);
  plan.selection_note = rng() % 2 ? "" : "coverage first";
  for (int a = n(rng); a > 0; --a) {
    PlanAlternative alt;
    for (int d = n(rng); d > 0; --d) {
      alt.directions.push_back({u(rng), u(rng), u(rng)});
      alt.nearest_axes.push_back("+Y");
      alt.axis_angles.push_back(u(rng));
    }
    alt.frame_directions = static_cast<int>(rng() % 3);
    alt.assigned_area = u(rng);
    alt.coverage = u(rng);
    alt.served_quality = u(rng);
    plan.alternatives.push_back(alt);
  }
  plan.stats = {static_cast<int64_t>(rng() >> 1), 2, 3, 4, 5, static_cast<int64_t>(rng() >> 1), {}};
  for (int t = n(rng); t > 0; --t) plan.stats.timings.push_back({"stage" + std::to_string(t), u(rng)});
  return plan;
}

void ExpectSame(const SetupPlan& a, const SetupPlan& b) {
  ASSERT_EQ(a.setups.size(), b.setups.size());
  for (size_t k = 0; k < a.setups.size(); ++k) {
    const Setup& x = a.setups[k];
    const Setup& y = b.setups[k];
    EXPECT_EQ(x.direction, y.direction);
    EXPECT_EQ(x.rotation, y.rotation);
    EXPECT_EQ(x.quaternion, y.quaternion);
    EXPECT_EQ(x.face_count, y.face_count);
    EXPECT_EQ(x.area, y.area);
    EXPECT_EQ(x.mean_angle, y.mean_angle);
    EXPECT_EQ(x.max_angle, y.max_angle);
    EXPECT_EQ(x.max_scallop_height, y.max_scallop_height);
    ASSERT_EQ(x.patches.size(), y.patches.size());
    for (size_t p = 0; p < x.patches.size(); ++p) {
      EXPECT_EQ(x.patches[p].face_count, y.patches[p].face_count);
      EXPECT_EQ(x.patches[p].area, y.patches[p].area);
      EXPECT_EQ(x.patches[p].faces, y.patches[p].faces);
    }
    EXPECT_EQ(x.nearest_axis, y.nearest_axis);
    EXPECT_EQ(x.axis_angle, y.axis_angle);
    EXPECT_EQ(x.frame_direction, y.frame_direction);
    EXPECT_EQ(x.exclusive_face_count, y.exclusive_face_count);
    EXPECT_EQ(x.exclusive_area, y.exclusive_area);
    EXPECT_EQ(x.exclusive_faces, y.exclusive_faces);
  }
  EXPECT_EQ(a.face_setup, b.face_setup);
  EXPECT_EQ(a.face_scallop_height, b.face_scallop_height);
  EXPECT_EQ(a.objective, b.objective);
  EXPECT_EQ(a.served_quality, b.served_quality);
  EXPECT_EQ(a.total_area, b.total_area);
  EXPECT_EQ(a.assigned_area, b.assigned_area);
  EXPECT_EQ(a.coverage, b.coverage);
  EXPECT_EQ(a.unreachable_area, b.unreachable_area);
  EXPECT_EQ(a.unreachable_faces, b.unreachable_faces);
  EXPECT_EQ(a.unrefined_directions, b.unrefined_directions);
  EXPECT_EQ(a.unrefined_served_quality, b.unrefined_served_quality);
  EXPECT_EQ(a.part_frame.x, b.part_frame.x);
  EXPECT_EQ(a.part_frame.y, b.part_frame.y);
  EXPECT_EQ(a.part_frame.z, b.part_frame.z);
  EXPECT_EQ(a.part_frame.from_planar_faces, b.part_frame.from_planar_faces);
  EXPECT_EQ(a.unrefined_coverage, b.unrefined_coverage);
  EXPECT_EQ(a.mhp_feasible, b.mhp_feasible);
  EXPECT_EQ(a.mhp_note, b.mhp_note);
  ASSERT_EQ(a.clusters.size(), b.clusters.size());
  for (size_t c = 0; c < a.clusters.size(); ++c) {
    EXPECT_EQ(a.clusters[c].normal, b.clusters[c].normal);
    EXPECT_EQ(a.clusters[c].weight, b.clusters[c].weight);
    EXPECT_EQ(a.clusters[c].setup, b.clusters[c].setup);
  }
  EXPECT_EQ(a.reachable_area, b.reachable_area);
  EXPECT_EQ(a.selection_note, b.selection_note);
  ASSERT_EQ(a.alternatives.size(), b.alternatives.size());
  for (size_t k = 0; k < a.alternatives.size(); ++k) {
    const PlanAlternative& x = a.alternatives[k];
    const PlanAlternative& y = b.alternatives[k];
    EXPECT_EQ(x.directions, y.directions);
    EXPECT_EQ(x.nearest_axes, y.nearest_axes);
    EXPECT_EQ(x.axis_angles, y.axis_angles);
    EXPECT_EQ(x.frame_directions, y.frame_directions);
    EXPECT_EQ(x.assigned_area, y.assigned_area);
    EXPECT_EQ(x.coverage, y.coverage);
    EXPECT_EQ(x.served_quality, y.served_quality);
  }
  EXPECT_EQ(a.stats.faces, b.stats.faces);
  EXPECT_EQ(a.stats.valid_faces, b.stats.valid_faces);
  EXPECT_EQ(a.stats.samples, b.stats.samples);
  EXPECT_EQ(a.stats.clusters, b.stats.clusters);
  EXPECT_EQ(a.stats.directions, b.stats.directions);
  EXPECT_EQ(a.stats.rays, b.stats.rays);
  ASSERT_EQ(a.stats.timings.size(), b.stats.timings.size());
  for (size_t t = 0; t < a.stats.timings.size(); ++t) {
    EXPECT_EQ(a.stats.timings[t].stage, b.stats.timings[t].stage);
    EXPECT_EQ(a.stats.timings[t].seconds, b.stats.timings[t].seconds);
  }
}

TEST(PlanConvert, RandomPlansSurviveTheWireBitForBit) {
  std::mt19937_64 rng(20240601);
  for (int trial = 0; trial < 200; ++trial) {
    const SetupPlan plan = RandomPlan(rng);
    v1::SetupPlan message;
    api::SetupPlanToProto(plan, &message);
    v1::SetupPlan parsed;
    ASSERT_TRUE(parsed.ParseFromString(message.SerializeAsString()));
    auto back = api::SetupPlanFromProto(parsed);
    ASSERT_TRUE(back.ok()) << back.status();
    ExpectSame(plan, *back);
  }
}

TEST(PlanConvert, WrongRotationLengthIsNamed) {
  v1::SetupPlan message;
  v1::Setup* s = message.add_setups();
  for (int i = 0; i < 4; ++i) s->add_quaternion(0);
  for (int i = 0; i < 9; ++i) s->add_rotation(0);
  message.add_setups()->add_rotation(1);
  auto back = api::SetupPlanFromProto(message);
  EXPECT_EQ(back.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(back.status().message(), "plan.setups[1].rotation has 1 values, expected 9");
}

TEST(PlanConvert, OptionsRoundTripAndUnsetFieldsMeanCoreDefaults) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 100; ++trial) {
    PlanOptions o;
    o.tool = {double(rng() % 100) / 7, double(rng() % 100) / 3, double(rng() % 10)};
    o.setups = static_cast<int>(rng() % 5) + 1;
    o.clusters = static_cast<int>(rng() % 300);
    o.cluster_method = rng() % 2 ? ClusterMethod::kKMeans : ClusterMethod::kGeodesicGrid;
    o.directions = static_cast<int>(rng() % 5000);
    o.samples = static_cast<int>(rng() % 5000);
    o.seed = rng();
    o.stepover = double(rng() % 100) / 11;
    o.refine = rng() % 2;
    o.algorithm = rng() % 2 ? MhpAlgorithm::kSweep : MhpAlgorithm::kBruteForce;
    o.auto_setups = rng() % 2;
    o.alternatives = static_cast<int>(rng() % 17);
    v1::Tool tool;
    v1::PlanOptions message;
    api::PlanOptionsToProto(o, &tool, &message);
    auto back = api::PlanOptionsFromProto(tool, message);
    ASSERT_TRUE(back.ok());
    EXPECT_EQ(back->tool.radius, o.tool.radius);
    EXPECT_EQ(back->tool.length, o.tool.length);
    EXPECT_EQ(back->tool.holder_radius, o.tool.holder_radius);
    EXPECT_EQ(back->setups, o.setups);
    EXPECT_EQ(back->clusters, o.clusters);
    EXPECT_EQ(back->cluster_method, o.cluster_method);
    EXPECT_EQ(back->directions, o.directions);
    EXPECT_EQ(back->samples, o.samples);
    EXPECT_EQ(back->seed, o.seed);
    EXPECT_EQ(back->stepover, o.stepover);
    EXPECT_EQ(back->refine, o.refine);
    EXPECT_EQ(back->algorithm, o.algorithm);
    EXPECT_EQ(back->auto_setups, o.auto_setups);
    EXPECT_EQ(back->alternatives, o.alternatives);
  }
  auto defaults = api::PlanOptionsFromProto(v1::Tool(), v1::PlanOptions());
  ASSERT_TRUE(defaults.ok());
  const PlanOptions core;
  EXPECT_EQ(defaults->setups, core.setups);
  EXPECT_EQ(defaults->seed, core.seed);
  EXPECT_EQ(defaults->refine, core.refine);
  EXPECT_EQ(defaults->cluster_method, core.cluster_method);
  EXPECT_EQ(defaults->algorithm, core.algorithm);
  EXPECT_EQ(defaults->auto_setups, core.auto_setups);
  EXPECT_EQ(defaults->alternatives, core.alternatives);
}

TEST(PlanConvert, LoadOptionsRoundTrip) {
  LoadOptions load;
  load.weld.relative_tolerance = 1e-6;
  load.orient.repair = false;
  v1::LoadOptions message;
  api::LoadOptionsToProto(load, &message);
  auto back = api::LoadOptionsFromProto(message);
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back->weld.relative_tolerance, 1e-6);
  EXPECT_FALSE(back->orient.repair);
  EXPECT_TRUE(api::LoadOptionsFromProto(v1::LoadOptions())->orient.repair);
  message.set_weld_relative_tolerance(std::nan(""));
  EXPECT_EQ(api::LoadOptionsFromProto(message).status().code(), absl::StatusCode::kInvalidArgument);
}

TEST(PlanConvert, MeshFormatsMapBothWays) {
  for (MeshFormat f : {MeshFormat::kStl, MeshFormat::kObj, MeshFormat::kPly, MeshFormat::kOff}) {
    auto back = api::MeshFormatFromProto(api::MeshFormatToProto(f), "f");
    ASSERT_TRUE(back.ok());
    EXPECT_EQ(*back, f);
  }
  EXPECT_FALSE(api::MeshFormatFromProto(v1::MESH_FORMAT_UNSPECIFIED, "f").ok());
  EXPECT_FALSE(api::MeshFormatFromProto(99, "f").ok());
}

TEST(StatusConvert, EveryCanonicalCodeAndMessageSurvivesBothWays) {
  for (int code = 0; code <= 16; ++code) {
    const absl::Status status(static_cast<absl::StatusCode>(code), code == 0 ? "" : "why");
    const grpc::Status g = api::ToGrpcStatus(status);
    EXPECT_EQ(static_cast<int>(g.error_code()), code);
    EXPECT_EQ(api::FromGrpcStatus(g), status);
  }
  EXPECT_EQ(api::ToGrpcStatus(absl::Status(static_cast<absl::StatusCode>(99), "x")).error_code(),
            grpc::StatusCode::UNKNOWN);
  EXPECT_EQ(api::ToGrpcStatus(absl::InvalidArgumentError("tool.radius: negative")).error_message(),
            "tool.radius: negative");
}

TEST(StatusConvert, OptionsTheCoreNamesAreSpelledAsTheRequestsFields) {
  const absl::Status solid = PrefixMessage(FieldMessage()
                                               .Text("pick ")
                                               .Field("step.solid")
                                               .Text(" or ")
                                               .Field("step.all_solids")
                                               .Text(" (step.solid)")
                                               .Status(),
                                           "part.stp: ");
  // Only the recorded names are spelled: the same words in free text stay as they are.
  EXPECT_EQ(api::ToGrpcStatus(solid).error_message(),
            "part.stp: pick load.step_solid or load.step_all_solids (step.solid)");
  EXPECT_EQ(api::ToGrpcStatus(FieldError("step.deflection", "-1 must be > 0")).error_message(),
            "load.step_deflection: -1 must be > 0");
  EXPECT_EQ(api::ToGrpcStatus(FieldError("step_worker.seconds", "x")).error_message(), "--step-timeout: x");
  // Names the request spells alike are kept.
  EXPECT_EQ(api::ToGrpcStatus(FieldError("tool.radius", "negative")).error_message(), "tool.radius: negative");
  EXPECT_EQ(api::ToGrpcStatus(FieldError("tool.radius", "negative")).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
}

}  // namespace
}  // namespace sp::testing
