// Coverage first, then Q, then the part's frame (docs/MHP.md, "What the planner optimises"), on
// parts whose answer is known by construction. Every test also checks the plan's coverage against
// an exhaustive search inside the test: every pair (or set) of a small candidate set, each scored
// exactly on every face with the accessibility oracle.
#include <algorithm>
#include <cmath>
#include <functional>

#include "core/common/angles.h"
#include "core/plan/plan_setups.h"
#include "core/sampling/sphere_directions.h"
#include "gtest/gtest.h"
#include "tests/plan/plan_test_util.h"

namespace sp {
namespace {

using testing::ExpectConsistentPlan;
using testing::MustPlan;
using testing::Tool;

LoadedMesh Loaded(TriangleMesh mesh) {
  LoadedMesh loaded;
  loaded.mesh = std::move(mesh);
  loaded.report = AnalyzeAndOrient(loaded.mesh);
  return loaded;
}

// Test-only part (not a generator: it exists for the rotation below). A frustum block with a
// pocket in its top, every side drafted by 15 degrees: the 60 x 40 base at
// z = 0, the top 20 higher, a 20 x 16 pocket 8 deep. No face is at 90 degrees to +Z or -Z, so
// after any rotation the turned {+Z, -Z} still reaches every face (grazing faces are decided by
// the rounding of their normals once turned); every other pair loses Q (the sides' tilt terms
// cancel at the symmetric optimum) or coverage.
TriangleMesh DraftedFrustumWithPocket() {
  const double t = std::tan(15 * kDegToRad);
  auto rect = [](double x0, double y0, double x1, double y1, double z) {
    return std::vector<Vec3>{{x0, y0, z}, {x1, y0, z}, {x1, y1, z}, {x0, y1, z}};
  };
  TriangleMesh mesh;
  for (const auto& r : {rect(0, 0, 60, 40, 0), rect(20 * t, 20 * t, 60 - 20 * t, 40 - 20 * t, 20),
                        rect(20, 12, 40, 28, 20), rect(20 + 8 * t, 12 + 8 * t, 40 - 8 * t, 28 - 8 * t, 12)}) {
    mesh.vertices.insert(mesh.vertices.end(), r.begin(), r.end());
  }
  auto quad = [&](int a, int b, int c, int d) {
    mesh.faces.push_back({a, b, c});
    mesh.faces.push_back({a, c, d});
  };
  // Rings 0 (base), 1 (top outline), 2 (pocket opening), 3 (pocket floor), each 4 corners.
  quad(0, 3, 2, 1);  // base
  for (int ring = 0; ring < 3; ++ring) {
    for (int i = 0; i < 4; ++i)
      quad(4 * ring + i, 4 * ring + (i + 1) % 4, 4 * ring + 4 + (i + 1) % 4, 4 * ring + 4 + i);
  }
  quad(12, 13, 14, 15);  // floor
  return mesh;
}

// Rotation about the unit axis u by angle a (Rodrigues).
Vec3 RotateAbout(const Vec3& u, double a, const Vec3& v) {
  return v * std::cos(a) + Cross(u, v) * std::sin(a) + u * (Dot(u, v) * (1 - std::cos(a)));
}

std::vector<Vec3> Axes() { return {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}}; }

// Exact per-face reach of every candidate (the test's own reference, face by face).
struct FaceReach {
  std::vector<double> area;               // #F, 0 for invalid faces
  std::vector<std::vector<uint8_t>> row;  // #candidates x #F
  double total = 0;
};

FaceReach Reach(const LoadedMesh& mesh, const ToolSpec& tool, const std::vector<Vec3>& candidates) {
  FaceReach out;
  auto oracle = AccessibilityOracle::Build(mesh.mesh, tool);
  EXPECT_TRUE(oracle.ok());
  const auto valid = ValidFaceMask(mesh.report);
  const int32_t nf = static_cast<int32_t>(mesh.mesh.faces.size());
  out.area.assign(nf, 0);
  for (int32_t f = 0; f < nf; ++f) {
    if (valid[f]) out.area[f] = FaceArea(mesh.mesh, f);
    out.total += out.area[f];
  }
  for (const Vec3& d : candidates) {
    std::vector<uint8_t> row(nf, 0);
    for (int32_t f = 0; f < nf; ++f) {
      const Vec3 n = FaceNormal(mesh.mesh, f);
      row[f] = valid[f] && Dot(d, n) >= 0 && (*oracle)->Accessible(FaceCentroid(mesh.mesh, f), n, d);
    }
    out.row.push_back(std::move(row));
  }
  return out;
}

double Covered(const FaceReach& r, const std::vector<size_t>& picks) {
  double covered = 0;
  for (size_t f = 0; f < r.area.size(); ++f) {
    bool any = false;
    for (size_t c : picks) any = any || r.row[c][f];
    if (any) covered += r.area[f];
  }
  return covered;
}

// Largest coverage of any `k` candidates (exhaustive over all k-subsets).
double BestCoverage(const FaceReach& r, int k) {
  double best = 0;
  std::vector<size_t> picks;
  std::function<void(size_t)> recurse = [&](size_t from) {
    if (static_cast<int>(picks.size()) == k) {
      best = std::max(best, Covered(r, picks));
      return;
    }
    for (size_t c = from; c < r.row.size(); ++c) {
      picks.push_back(c);
      recurse(c + 1);
      picks.pop_back();
    }
  };
  recurse(0);
  return best;
}

std::vector<Vec3> Candidates(int sphere, const std::vector<Vec3>& extra) {
  std::vector<Vec3> out = SphereDirections(sphere);
  for (const Vec3& a : Axes()) out.push_back(a);
  out.insert(out.end(), extra.begin(), extra.end());
  return out;
}

// The plan's directions match `expected` as a set, each within `tolerance` radians.
void ExpectDirections(const SetupPlan& plan, const std::vector<Vec3>& expected, double tolerance) {
  ASSERT_EQ(plan.setups.size(), expected.size());
  for (const Vec3& e : expected) {
    double nearest = 10;
    for (const sp::Setup& s : plan.setups) nearest = std::min(nearest, AngleBetween(s.direction, e));
    EXPECT_LE(nearest, tolerance) << "no setup along (" << e.x << ", " << e.y << ", " << e.z << ")";
  }
}

// The generated `pocket_hole` block (core/mesh/part_generators.h): a pocket opening at +Z and a
// blind hole opening at -Y. The pocket's walls are reached (at 90 degrees) only from exactly +Z and
// the hole's walls only from exactly -Y, and together they reach every face: the answer is {+Z, -Y}.
TEST(CoverageFirst, BlockWithTopPocketAndSideHoleGetsPlusZAndTheHoleAxis) {
  const LoadedMesh mesh = testing::PartMesh("pocket_hole", 1);
  const PlanOptions options = Tool(1);
  const SetupPlan plan = MustPlan(mesh, options);
  ExpectConsistentPlan(mesh, options, plan);
  ExpectDirections(plan, {{0, 0, 1}, {0, -1, 0}}, 1e-12);
  for (const sp::Setup& s : plan.setups) {
    EXPECT_EQ(s.axis_angle, 0.0);
    EXPECT_TRUE(s.frame_direction);
  }
  const FaceReach reach = Reach(mesh, options.tool, Candidates(64, {}));
  const double best = BestCoverage(reach, 2);
  EXPECT_NEAR(best, reach.total, 1e-9 * reach.total);  // the construction: this pair reaches all
  EXPECT_GE(plan.assigned_area, best - kCoverageTolerance * reach.total);
}

// The generated `double_pocket` plate: the same pocket opening at +Z and at -Z. Its walls are
// reached only from exactly +Z and exactly -Z: the answer is {+Z, -Z}.
TEST(CoverageFirst, PlatePocketedOnBothSidesGetsPlusAndMinusZ) {
  const LoadedMesh mesh = testing::PartMesh("double_pocket", 1);
  const PlanOptions options = Tool(1);
  const SetupPlan plan = MustPlan(mesh, options);
  ExpectConsistentPlan(mesh, options, plan);
  ExpectDirections(plan, {{0, 0, 1}, {0, 0, -1}}, 1e-12);
  const FaceReach reach = Reach(mesh, options.tool, Candidates(64, {}));
  EXPECT_GE(plan.assigned_area, BestCoverage(reach, 2) - kCoverageTolerance * reach.total);
}

// The drafted frustum turned by 25 degrees about a skew axis (its top tilts by 24 degrees, more
// than the draft): the answer {+Z, -Z} turns with it
// (the normals of its largest planar regions are candidates), and the input's axes, now 25
// degrees off, never win over it. The unturned part gets the unturned answer, and both are
// square to the part's own frame.
TEST(CoverageFirst, RotatedPartGetsTheRotatedAnswerNotTheInputAxes) {
  const PlanOptions options = Tool(1);
  {
    const LoadedMesh mesh = Loaded(DraftedFrustumWithPocket());
    const SetupPlan plan = MustPlan(mesh, options);
    ExpectConsistentPlan(mesh, options, plan);
    ExpectDirections(plan, {{0, 0, 1}, {0, 0, -1}}, 1e-12);
    EXPECT_DOUBLE_EQ(plan.coverage, 1.0);
  }
  const Vec3 axis = Normalized(Vec3{1, 2, 0.5});
  const double angle = 25 * kDegToRad;
  TriangleMesh rotated = DraftedFrustumWithPocket();
  for (Vec3& p : rotated.vertices) p = RotateAbout(axis, angle, p);
  const LoadedMesh mesh = Loaded(std::move(rotated));
  const SetupPlan plan = MustPlan(mesh, options);
  ExpectConsistentPlan(mesh, options, plan);
  const Vec3 up = RotateAbout(axis, angle, {0, 0, 1});
  ExpectDirections(plan, {up, -up}, 1e-9);
  std::vector<Vec3> turned_axes;
  for (const Vec3& a : Axes()) turned_axes.push_back(RotateAbout(axis, angle, a));
  const FaceReach reach = Reach(mesh, options.tool, Candidates(64, turned_axes));
  EXPECT_GE(plan.assigned_area, BestCoverage(reach, 2) - kCoverageTolerance * reach.total);
  EXPECT_NEAR(plan.assigned_area, reach.total, 1e-9 * reach.total);
  // Every pair of the input's axes covers less than the plan.
  const FaceReach axes_only = Reach(mesh, options.tool, Axes());
  EXPECT_LT(BestCoverage(axes_only, 2), plan.assigned_area - kCoverageTolerance * reach.total);
  // The setups are reported against the part's own frame, which turned with the part: square to
  // it, as on the unturned part.
  for (const sp::Setup& s : plan.setups) EXPECT_NEAR(s.axis_angle, 0.0, 1e-6);
  EXPECT_NEAR(std::abs(Dot(plan.part_frame.z, up)), 1.0, 1e-9);
}

// `--setups auto` on the C-shaped overhang: every face some candidate direction reaches is
// reached, and no smaller set of the test's candidates reaches as much.
TEST(CoverageFirst, AutoSetupsOnTheOverhangReachEverythingReachable) {
  const LoadedMesh mesh = testing::PartMesh("overhang", 1);
  PlanOptions options = Tool(1);
  options.auto_setups = true;
  const SetupPlan plan = MustPlan(mesh, options);
  ExpectConsistentPlan(mesh, options, plan);
  const FaceReach reach = Reach(mesh, options.tool, Candidates(100, {}));
  std::vector<size_t> all(reach.row.size());
  for (size_t c = 0; c < all.size(); ++c) all[c] = c;
  const double reachable = Covered(reach, all);
  EXPECT_GE(plan.assigned_area, reachable - kCoverageTolerance * reach.total);
  EXPECT_GE(plan.assigned_area, plan.reachable_area - kCoverageTolerance * reach.total);
  const int k = static_cast<int>(plan.setups.size());
  ASSERT_GE(k, 2);
  ASSERT_LE(k, 4);
  // Fewer setups of the candidate set cannot reach everything reachable.
  EXPECT_LT(BestCoverage(reach, k - 1), reachable - kCoverageTolerance * reach.total) << k << " setups";
  // The setups beyond the second are there for faces only they reach.
  for (int s = 2; s < k; ++s) EXPECT_GT(plan.setups[s].exclusive_face_count, 0) << "setup " << s;
}

TEST(CoverageFirst, AlternativesAreDistinctRankedAndStartWithThePlan) {
  const LoadedMesh mesh = testing::PartMesh("pocket_hole", 1);
  PlanOptions options = Tool(1);
  options.alternatives = 3;
  const SetupPlan plan = MustPlan(mesh, options);
  ASSERT_GE(plan.alternatives.size(), 2u);
  ASSERT_LE(plan.alternatives.size(), 3u);
  EXPECT_EQ(plan.alternatives[0].coverage, plan.coverage);
  EXPECT_EQ(plan.alternatives[0].served_quality, plan.served_quality);
  for (size_t a = 0; a < plan.alternatives.size(); ++a) {
    const PlanAlternative& alt = plan.alternatives[a];
    ASSERT_EQ(alt.directions.size(), 2u);
    EXPECT_LE(alt.coverage, plan.coverage + 1e-12);
    for (size_t b = 0; b < a; ++b) {
      // Distinct: under both matchings some direction is more than 10 degrees away.
      const auto& p = plan.alternatives[b].directions;
      const auto& q = alt.directions;
      const bool same_order =
          AngleBetween(p[0], q[0]) <= kDistinctPlanAngle && AngleBetween(p[1], q[1]) <= kDistinctPlanAngle;
      const bool swapped =
          AngleBetween(p[0], q[1]) <= kDistinctPlanAngle && AngleBetween(p[1], q[0]) <= kDistinctPlanAngle;
      EXPECT_FALSE(same_order || swapped) << a << " vs " << b;
    }
  }
}

}  // namespace
}  // namespace sp
