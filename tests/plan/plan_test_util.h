// Shared checks for plan tests: build a LoadedMesh from a generated part and verify every
// invariant of a SetupPlan against an independently built accessibility oracle.
#ifndef SETUP_PLANNER_TESTS_PLAN_PLAN_TEST_UTIL_H_
#define SETUP_PLANNER_TESTS_PLAN_PLAN_TEST_UTIL_H_

#include <cmath>
#include <set>
#include <string>

#include "core/mesh/load_mesh.h"
#include "core/mesh/part_generators.h"
#include "core/plan/plan_options.h"
#include "core/plan/plan_setups.h"
#include "core/plan/setup_plan.h"
#include "core/visibility/accessibility_oracle.h"
#include "gtest/gtest.h"

namespace sp::testing {

// Default options with this ball radius.
inline PlanOptions Tool(double radius) {
  PlanOptions o;
  o.tool.radius = radius;
  return o;
}

// The plan, or an empty one after a test failure naming the status.
inline SetupPlan MustPlan(const LoadedMesh& mesh, const PlanOptions& options) {
  auto plan = PlanSetups(mesh, options);
  EXPECT_TRUE(plan.ok()) << plan.status();
  return plan.ok() ? *plan : SetupPlan{};
}

inline LoadedMesh PartMesh(const std::string& name, int resolution = 1, double slot_width = 4.0) {
  auto part = MakePart(name, {.resolution = resolution, .slot_width = slot_width});
  EXPECT_TRUE(part.ok()) << part.status();
  LoadedMesh loaded;
  loaded.mesh = *part;
  loaded.report = AnalyzeAndOrient(loaded.mesh);
  return loaded;
}

// Every invariant the plan promises, checked from scratch.
inline void ExpectConsistentPlan(const LoadedMesh& loaded, const PlanOptions& options, const SetupPlan& plan) {
  const TriangleMesh& mesh = loaded.mesh;
  const int32_t nf = static_cast<int32_t>(mesh.faces.size());
  ASSERT_EQ(plan.face_setup.size(), mesh.faces.size());
  if (options.auto_setups) {
    ASSERT_GE(plan.setups.size(), 1u);
    ASSERT_LE(static_cast<int>(plan.setups.size()), kMaxSetups);
  } else {
    ASSERT_EQ(static_cast<int>(plan.setups.size()), options.setups);
  }
  auto oracle = AccessibilityOracle::Build(mesh, options.tool);
  ASSERT_TRUE(oracle.ok()) << oracle.status();
  const auto valid = ValidFaceMask(loaded.report);
  double total = 0, assigned = 0, quality = 0;
  std::vector<int64_t> count(plan.setups.size(), 0);
  for (int32_t f = 0; f < nf; ++f) {
    if (!valid[f]) {
      EXPECT_EQ(plan.face_setup[f], kInvalidFace) << "face " << f;
      continue;
    }
    const Vec3 c = FaceCentroid(mesh, f), n = FaceNormal(mesh, f);
    const double area = FaceArea(mesh, f);
    total += area;
    const int32_t s = plan.face_setup[f];
    ASSERT_GE(s, kUnassignedFace);
    ASSERT_LT(s, static_cast<int32_t>(plan.setups.size()));
    double best = -2;
    int32_t best_setup = kUnassignedFace;
    for (size_t k = 0; k < plan.setups.size(); ++k) {
      const Vec3 d = plan.setups[k].direction;
      if ((*oracle)->Accessible(c, n, d) && Dot(d, n) > best) {
        best = Dot(d, n);
        best_setup = static_cast<int32_t>(k);
      }
    }
    if (s == kUnassignedFace) {
      EXPECT_EQ(best_setup, kUnassignedFace) << "face " << f << " is reachable but unassigned";
      continue;
    }
    EXPECT_NE(best_setup, kUnassignedFace) << "face " << f << " is assigned but not reachable";
    if (best_setup >= 0) {
      EXPECT_NEAR(Dot(plan.setups[s].direction, n), best, 1e-12) << "face " << f;
    }
    assigned += area;
    quality += area * std::max(0.0, Dot(plan.setups[s].direction, n));  // grazing: quality 0
    ++count[s];
  }
  EXPECT_NEAR(plan.total_area, total, 1e-9 * total);
  EXPECT_NEAR(plan.assigned_area, assigned, 1e-9 * total);
  EXPECT_NEAR(plan.served_quality, quality, 1e-9 * total);
  EXPECT_NEAR(plan.coverage, assigned / total, 1e-12);
  EXPECT_GE(plan.served_quality + 1e-9 * total, plan.unrefined_served_quality);
  EXPECT_GE(plan.coverage + 1e-12, plan.unrefined_coverage);
  // The paper's objective, recomputed from the clusters and the final directions.
  double objective = 0;
  for (const GaussCluster& g : plan.clusters) {
    if (g.setup >= 0) objective += g.weight * Dot(plan.setups[g.setup].direction, g.normal);
  }
  EXPECT_NEAR(plan.objective, objective, 1e-9 * std::max(1.0, std::abs(objective)));
  for (size_t k = 0; k < plan.setups.size(); ++k) {
    const Setup& setup = plan.setups[k];
    EXPECT_EQ(setup.face_count, count[k]);
    EXPECT_NEAR(Norm(setup.direction), 1.0, 1e-12);
    int64_t in_patches = 0;
    std::set<int32_t> seen;
    for (const Patch& p : setup.patches) {
      in_patches += p.face_count;
      for (int32_t f : p.faces) {
        EXPECT_EQ(plan.face_setup[f], static_cast<int32_t>(k));
        EXPECT_TRUE(seen.insert(f).second);
      }
    }
    EXPECT_EQ(in_patches, setup.face_count);
    // The nearest axis of the part's frame and the angle to it.
    const double c[3] = {Dot(setup.direction, plan.part_frame.x), Dot(setup.direction, plan.part_frame.y),
                         Dot(setup.direction, plan.part_frame.z)};
    double largest = 0;
    for (double x : c) largest = std::max(largest, std::abs(x));
    EXPECT_NEAR(std::cos(setup.axis_angle), largest, 1e-9) << "setup " << k;
    EXPECT_NEAR(Dot(Cross(plan.part_frame.x, plan.part_frame.y), plan.part_frame.z), 1.0, 1e-12);
    ASSERT_EQ(setup.nearest_axis.size(), 2u);
    const int axis = setup.nearest_axis[1] - 'X';
    EXPECT_EQ(std::abs(c[axis]), largest);
    EXPECT_EQ(setup.nearest_axis[0] == '-', c[axis] < 0);
    // Exclusive faces: reached by this setup and no other.
    for (int32_t f : setup.exclusive_faces) {
      const Vec3 fc = FaceCentroid(mesh, f), fn = FaceNormal(mesh, f);
      EXPECT_TRUE((*oracle)->Accessible(fc, fn, setup.direction)) << "face " << f;
      for (size_t o = 0; o < plan.setups.size(); ++o) {
        if (o != k) {
          EXPECT_FALSE((*oracle)->Accessible(fc, fn, plan.setups[o].direction)) << "face " << f;
        }
      }
    }
    EXPECT_EQ(setup.exclusive_face_count, static_cast<int64_t>(setup.exclusive_faces.size()));
  }
  EXPECT_NEAR(plan.reachable_area, plan.total_area - plan.unreachable_area, 1e-9 * plan.total_area);
  for (int32_t f : plan.unreachable_faces) EXPECT_EQ(plan.face_setup[f], kUnassignedFace);
}

}  // namespace sp::testing

#endif  // SETUP_PLANNER_TESTS_PLAN_PLAN_TEST_UTIL_H_
