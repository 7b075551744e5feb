// Placement does not change the answer: a part turned by a general rotation, its coordinates
// rounded to float as a binary STL stores them, gets the plan of the part on its own axes, turned
// with it (docs/MHP.md, "The part's frame"; docs/ACCESSIBILITY.md, condition 1). Turned about the
// origin only: a translation changes the tolerance's extent term (docs/QUALITY.md, "Turned
// copies"), and the parts that do not meet these bounds yet are listed in docs/QUALITY.md,
// "Known limits of the measure".
#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "core/plan/plan_setups.h"
#include "gtest/gtest.h"
#include "tests/plan/plan_test_util.h"

namespace sp {
namespace {

using testing::ExpectConsistentPlan;
using testing::MustPlan;
using testing::PartMesh;
using testing::Tool;

struct Placement {
  Vec3 rows[3];
  Vec3 shift;
  Vec3 Turn(const Vec3& v) const { return {Dot(rows[0], v), Dot(rows[1], v), Dot(rows[2], v)}; }
};

// Three fixed general rotations (unit quaternions from a fixed seed).
std::vector<Placement> FixedPlacements() {
  std::mt19937_64 rng(20261225);
  std::normal_distribution<double> g;
  std::vector<Placement> out;
  for (int k = 0; k < 3; ++k) {
    double w = g(rng), x = g(rng), y = g(rng), z = g(rng);
    const double n = std::sqrt(w * w + x * x + y * y + z * z);
    w /= n, x /= n, y /= n, z /= n;
    Placement p;
    p.rows[0] = {1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)};
    p.rows[1] = {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)};
    p.rows[2] = {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)};
    p.shift = Vec3{0, 0, 0};
    out.push_back(p);
  }
  return out;
}

LoadedMesh Placed(const LoadedMesh& part, const Placement& p) {
  LoadedMesh out;
  out.mesh = part.mesh;
  for (Vec3& v : out.mesh.vertices) {
    const Vec3 w = p.Turn(v) + p.shift;
    v = {static_cast<float>(w.x), static_cast<float>(w.y), static_cast<float>(w.z)};
  }
  out.report = AnalyzeAndOrient(out.mesh);
  return out;
}

struct PlacementCase {
  const char* part;
  double radius;
};

class PlacementInvariance : public ::testing::TestWithParam<PlacementCase> {};

Vec3 InFrame(const PartFrame& f, const Vec3& d) { return {Dot(d, f.x), Dot(d, f.y), Dot(d, f.z)}; }

// Coverage within 0.1 points, Q within 0.5 %, every direction within 0.5 degrees of the turned
// original's (setups matched one to one), and the same part-axis names. Directions are compared
// in each plan's own part frame: a part with equal planar regions (these test parts are
// symmetric) may get any of its symmetric frames, and the same plan in that frame is the turned
// original up to that symmetry. The frame itself must be the turned one up to a signed
// permutation of its axes.
TEST_P(PlacementInvariance, ATurnedPartGetsTheTurnedPlan) {
  const std::string name = GetParam().part;
  LoadedMesh part;
  if (name.find('.') != std::string::npos) {
    LoadOptions load;
    load.weld.relative_tolerance = 1e-6;  // CAD exports with cracks
    auto loaded = LoadMeshFile(std::string(SP_SOURCE_DIR) + "/examples/" + name, load);
    ASSERT_TRUE(loaded.ok()) << loaded.status();
    part = *std::move(loaded);
  } else {
    part = PartMesh(name);
  }
  const PlanOptions options = Tool(GetParam().radius);
  const SetupPlan base = MustPlan(part, options);
  ASSERT_EQ(base.setups.size(), 2u);
  ASSERT_TRUE(base.part_frame.from_planar_faces);
  for (const Placement& p : FixedPlacements()) {
    const LoadedMesh placed = Placed(part, p);
    const SetupPlan plan = MustPlan(placed, options);
    ExpectConsistentPlan(placed, options, plan);
    ASSERT_EQ(plan.setups.size(), 2u);
    EXPECT_NEAR(plan.coverage, base.coverage, 1e-3);
    EXPECT_NEAR(plan.served_quality, base.served_quality, 5e-3 * base.served_quality);
    for (const Vec3& axis : {plan.part_frame.x, plan.part_frame.y, plan.part_frame.z}) {
      const Vec3 a = InFrame(base.part_frame, Vec3{Dot(axis, {p.rows[0].x, p.rows[1].x, p.rows[2].x}),
                                                   Dot(axis, {p.rows[0].y, p.rows[1].y, p.rows[2].y}),
                                                   Dot(axis, {p.rows[0].z, p.rows[1].z, p.rows[2].z})});
      EXPECT_GT(std::max({std::abs(a.x), std::abs(a.y), std::abs(a.z)}), std::cos(1e-4));
    }
    const Vec3 got0 = InFrame(plan.part_frame, plan.setups[0].direction);
    const Vec3 got1 = InFrame(plan.part_frame, plan.setups[1].direction);
    const Vec3 want0 = InFrame(base.part_frame, base.setups[0].direction);
    const Vec3 want1 = InFrame(base.part_frame, base.setups[1].direction);
    const double straight = std::max(AngleBetween(got0, want0), AngleBetween(got1, want1));
    const double crossed = std::max(AngleBetween(got0, want1), AngleBetween(got1, want0));
    EXPECT_LT(std::min(straight, crossed), 0.5 * kDegToRad);
    for (size_t k = 0; k < 2; ++k) {
      const sp::Setup& s = plan.setups[k];
      const sp::Setup& o = base.setups[straight <= crossed ? k : 1 - k];
      EXPECT_EQ(s.nearest_axis, o.nearest_axis);
      EXPECT_NEAR(s.axis_angle, o.axis_angle, 0.5 * kDegToRad);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Parts, PlacementInvariance, ::testing::Values(PlacementCase{"bracket_idler_riser.stl", 0.03}),
                         [](const auto& info) {
                           std::string n = info.param.part;
                           return n.substr(0, n.find('.'));
                         });

}  // namespace
}  // namespace sp
