#include "core/visibility/visibility_cone.h"

#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <tuple>

#include "core/common/angles.h"
#include "core/mesh/part_generators.h"
#include "core/sampling/sphere_directions.h"
#include "core/sampling/surface_samples.h"
#include "core/visibility/cluster_dual.h"
#include "core/visibility/visibility_map.h"
#include "gtest/gtest.h"

namespace sp {
namespace {

struct Stage {
  TriangleMesh mesh;
  std::unique_ptr<AccessibilityOracle> oracle;
  SurfaceSamples samples;
  std::unique_ptr<DirectionSet> directions;
  std::vector<VisibilityMap> maps;
  std::vector<VisibilityCone> cones;
};

Stage RunStage(const std::string& part, double r, const VisibilityMapOptions& options, double slot_width = 4.0,
               int resolution = 1) {
  Stage s;
  PartOptions po;
  po.resolution = resolution;
  po.slot_width = slot_width;
  auto mesh = MakePart(part, po);
  EXPECT_TRUE(mesh.ok());
  s.mesh = *mesh;
  auto oracle = AccessibilityOracle::Build(s.mesh, ToolSpec{r, 0, 0});
  EXPECT_TRUE(oracle.ok()) << oracle.status();
  s.oracle = std::move(*oracle);
  s.samples = *SampleSurface(s.mesh, {});
  s.directions = std::make_unique<DirectionSet>(options.directions, options.refine_neighbours);
  auto maps = ComputeVisibilityMaps(*s.oracle, s.samples, *s.directions, options);
  EXPECT_TRUE(maps.ok()) << maps.status();
  s.maps = std::move(*maps);
  auto cones = FitVisibilityCones(s.maps, s.samples, *s.directions);
  EXPECT_TRUE(cones.ok()) << cones.status();
  s.cones = std::move(*cones);
  return s;
}

VisibilityMapOptions Options(int directions, int refine_levels) {
  VisibilityMapOptions o;
  o.directions = directions;
  o.refine_levels = refine_levels;
  return o;
}

TEST(VisibilityMap, BitsAreTheOracleAnswersAndRefinementStaysNearTheBoundary) {
  Stage s = RunStage("pocket_box", 2.0, Options(128, 3));
  const auto& dirs = s.directions->directions();
  const double spacing = std::sqrt(4 * kPi / 128);
  int64_t refined = 0;
  for (int64_t i = 0; i < s.samples.size(); i += 3) {
    const Vec3 p = s.samples.points[i], n = s.samples.normals[i];
    for (int k = 0; k < 128; ++k) {
      EXPECT_EQ(s.maps[i].Accessible(k), s.oracle->Accessible(p, n, dirs[k])) << i << " " << k;
    }
    for (size_t k = 0; k < s.maps[i].refined_directions.size(); ++k) {
      const Vec3 d = s.maps[i].refined_directions[k];
      EXPECT_EQ(s.maps[i].refined_accessible[k] != 0, s.oracle->Accessible(p, n, d));
      double nearest = -1;
      for (const Vec3& b : dirs) nearest = std::max(nearest, Dot(b, d));
      EXPECT_LT(std::acos(std::min(1.0, nearest)), 1.5 * spacing);
      ++refined;
    }
  }
  EXPECT_GT(refined, 100);  // the pocket's walls produce boundaries to refine
}

TEST(VisibilityMap, OptionsOutOfRangeAreInvalidArgument) {
  Stage s = RunStage("box", 0.0, Options(16, 0));
  VisibilityMapOptions bad = Options(0, 0);
  EXPECT_EQ(ComputeVisibilityMaps(*s.oracle, s.samples, *s.directions, bad).status().code(),
            absl::StatusCode::kInvalidArgument);
  bad = Options(16, 99);
  auto status = ComputeVisibilityMaps(*s.oracle, s.samples, *s.directions, bad).status();
  EXPECT_NE(std::string(status.message()).find("refine_levels"), std::string::npos);
  bad = Options(32, 0);  // does not match the 16-direction set
  EXPECT_EQ(ComputeVisibilityMaps(*s.oracle, s.samples, *s.directions, bad).status().code(),
            absl::StatusCode::kInvalidArgument);
  StopToken stop;
  stop.RequestStop();
  EXPECT_EQ(ComputeVisibilityMaps(*s.oracle, s.samples, *s.directions, Options(16, 0), stop).status().code(),
            absl::StatusCode::kCancelled);
}

struct ConeCase {
  std::string part;
  double r;
  int refine_levels;
};

class ConeIsConservative : public ::testing::TestWithParam<ConeCase> {};

// The cone of every sample contains only accessible sampled directions, lies in d . n >= 0,
// contains its axis, and is empty exactly for samples accessible from nowhere.
TEST_P(ConeIsConservative, EverySampledDirectionInsideIsAccessible) {
  const ConeCase& c = GetParam();
  Stage s = RunStage(c.part, c.r, Options(160, c.refine_levels));
  const auto& dirs = s.directions->directions();
  int64_t inside = 0, accessible = 0, nonconvex = 0;
  for (int64_t i = 0; i < s.samples.size(); ++i) {
    const VisibilityCone& cone = s.cones[i];
    const VisibilityMap& map = s.maps[i];
    const Vec3 n = s.samples.normals[i];
    EXPECT_EQ(cone.accessible_from_nowhere, map.AccessibleFromNowhere()) << i;
    EXPECT_EQ(cone.region.IsEmpty(), map.AccessibleFromNowhere()) << i;
    if (cone.region.IsEmpty()) continue;
    EXPECT_TRUE(cone.region.Contains(cone.axis)) << i;
    for (const Vec3& v : cone.region.Vertices()) EXPECT_GE(Dot(v, n), -1e-12) << i;
    for (int k = 0; k < 160; ++k) {
      accessible += map.Accessible(k);
      if (!cone.region.Contains(dirs[k])) continue;
      ++inside;
      EXPECT_TRUE(map.Accessible(k)) << "sample " << i << " direction " << k;
    }
    for (size_t k = 0; k < map.refined_directions.size(); ++k) {
      if (cone.region.Contains(map.refined_directions[k])) {
        EXPECT_TRUE(map.refined_accessible[k]) << "sample " << i << " refined " << k;
      }
    }
    nonconvex += cone.cuts > 0;
  }
  // "As large as practical": the cones keep most accessible base directions.
  EXPECT_GE(inside, accessible * 6 / 10) << inside << " of " << accessible;
  RecordProperty("inside", std::to_string(inside));
  RecordProperty("accessible", std::to_string(accessible));
  RecordProperty("cut_cones", std::to_string(nonconvex));
}

INSTANTIATE_TEST_SUITE_P(Parts, ConeIsConservative,
                         ::testing::Values(ConeCase{"pocket_box", 0, 0}, ConeCase{"pocket_box", 3, 2},
                                           ConeCase{"overhang", 1, 0}, ConeCase{"overhang", 1, 3},
                                           ConeCase{"bowl", 2, 2}, ConeCase{"torus", 0, 1}, ConeCase{"slot", 1, 2}),
                         [](const ::testing::TestParamInfo<ConeCase>& info) {
                           return info.param.part + "_r" + std::to_string(static_cast<int>(info.param.r)) + "_refine" +
                                  std::to_string(info.param.refine_levels);
                         });

TEST(VisibilityCone, ConvexPartsGetTheirFullHemisphere) {
  Stage s = RunStage("sphere", 3.0, Options(100, 1));
  for (int64_t i = 0; i < s.samples.size(); ++i) {
    ASSERT_FALSE(s.cones[i].region.IsEmpty());
    EXPECT_EQ(s.cones[i].cuts, 0);
    EXPECT_TRUE(s.cones[i].region.Contains(s.samples.normals[i]));
    EXPECT_FALSE(s.cones[i].region.Contains(-s.samples.normals[i] + s.samples.normals[i] * 1e-3));
  }
}

TEST(VisibilityCone, NarrowSlotFloorIsFlaggedAndWideSlotFloorSeesUp) {
  for (const auto& [width, reachable] : std::vector<std::pair<double, bool>>{{4, false}, {10, true}}) {
    // Dense enough that the thin band of tilts along the slot holds sampled directions.
    Stage s = RunStage("slot", 2.5, Options(1024, 2), width, 2);
    int floors = 0;
    for (int64_t i = 0; i < s.samples.size(); ++i) {
      const Vec3 p = s.samples.points[i], n = s.samples.normals[i];
      if (!(n.z > 0.99 && std::fabs(p.z - 15) < 1e-9)) continue;
      // The ball must fit; away from the open ends the accessible set is one lune of tilts
      // along the slot, near an end it also fans out of the end and may be non-convex.
      if (reachable && (p.x < 25 + 2.5 || p.x > 35 - 2.5 || p.y < 10 || p.y > 30)) continue;
      ++floors;
      EXPECT_EQ(s.cones[i].accessible_from_nowhere, !reachable) << i;
      EXPECT_EQ(s.cones[i].region.Contains({0, 0, 1}), reachable) << i;
    }
    EXPECT_GT(floors, 0);
  }
}

TEST(VisibilityMaps, IdenticalOnOneThreadAndOnMany) {
  const VisibilityMapOptions options = Options(96, 2);
  Stage many = RunStage("torus", 1.0, options);
  std::vector<VisibilityMap> single;
  std::vector<VisibilityCone> single_cones;
  tbb::task_arena arena(1);
  arena.execute([&] {
    single = *ComputeVisibilityMaps(*many.oracle, many.samples, *many.directions, options);
    single_cones = *FitVisibilityCones(single, many.samples, *many.directions);
  });
  ASSERT_EQ(single.size(), many.maps.size());
  for (size_t i = 0; i < single.size(); ++i) {
    EXPECT_EQ(single[i].bits, many.maps[i].bits);
    EXPECT_EQ(single[i].refined_accessible, many.maps[i].refined_accessible);
    ASSERT_EQ(single_cones[i].region.halfspaces().size(), many.cones[i].region.halfspaces().size());
    for (size_t k = 0; k < single_cones[i].region.halfspaces().size(); ++k) {
      EXPECT_EQ(single_cones[i].region.halfspaces()[k], many.cones[i].region.halfspaces()[k]);
    }
  }
}

TEST(ClusterDual, PocketFloorClusterSeesUpAndAnOppositeFaceConflicts) {
  Stage s = RunStage("pocket_box", 2.0, Options(160, 1));
  std::vector<int32_t> floor;
  int32_t bottom = -1;
  for (int64_t i = 0; i < s.samples.size(); ++i) {
    const Vec3 p = s.samples.points[i], n = s.samples.normals[i];
    if (n.z > 0.99 && std::fabs(p.z - 15) < 1e-9 && p.x > 17 && p.x < 43 && p.y > 12 && p.y < 28) {
      floor.push_back(static_cast<int32_t>(i));
    }
    if (n.z < -0.99 && bottom < 0) bottom = static_cast<int32_t>(i);
  }
  ASSERT_GT(floor.size(), 2u);
  ASSERT_GE(bottom, 0);
  const ClusterDual dual = ComputeClusterDual(s.cones, floor);
  EXPECT_FALSE(dual.empty());
  EXPECT_TRUE(dual.region.Contains({0, 0, 1}));
  for (int32_t m : floor) {
    // The dual lies inside every member's cone.
    for (const Vec3& v : dual.region.Vertices()) {
      for (const Vec3& h : s.cones[m].region.halfspaces()) EXPECT_GE(Dot(h, v), -1e-9);
    }
  }
  std::vector<int32_t> mixed = floor;
  mixed.push_back(bottom);
  const ClusterDual split = ComputeClusterDual(s.cones, mixed);
  ASSERT_TRUE(split.empty());
  EXPECT_EQ(split.conflicting, std::vector<int32_t>{bottom});
  EXPECT_TRUE(split.region.Contains({0, 0, 1}));

  // Accessible-from-nowhere members are reported first.
  Stage slot = RunStage("slot", 2.5, Options(64, 0), 4.0, 2);
  std::vector<int32_t> with_nowhere;
  for (int64_t i = 0; i < slot.samples.size() && with_nowhere.size() < 3; ++i) {
    if (slot.cones[i].accessible_from_nowhere) with_nowhere.push_back(static_cast<int32_t>(i));
  }
  ASSERT_EQ(with_nowhere.size(), 3u);
  with_nowhere.insert(with_nowhere.begin(), 0);
  const ClusterDual nowhere = ComputeClusterDual(slot.cones, with_nowhere);
  EXPECT_EQ(nowhere.conflicting, std::vector<int32_t>(with_nowhere.begin() + 1, with_nowhere.end()));
  auto duals = ComputeClusterDuals(s.cones, {floor, mixed});
  ASSERT_TRUE(duals.ok());
  EXPECT_FALSE((*duals)[0].empty());
  EXPECT_TRUE((*duals)[1].empty());
  auto bad = ComputeClusterDuals(s.cones, {{0, 1}, {2, 99999}});
  EXPECT_EQ(bad.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(std::string(bad.status().message()).find("cluster 1 member 1"), std::string::npos);
}

}  // namespace
}  // namespace sp

namespace sp {
namespace {

// The clearance of every accessible direction computed in full (both angles, every blocked
// direction): the definition ClearestAccessibleDirection skips work against.
Vec3 ClearestByFullScan(const std::vector<Vec3>& accessible, const std::vector<Vec3>& blocked, const Vec3& n) {
  double best = -1.0;
  Vec3 axis = accessible.front();
  for (const Vec3& d : accessible) {
    double nearest_cos = -1.0;
    for (const Vec3& b : blocked) nearest_cos = std::max(nearest_cos, Dot(d, b));
    const double clearance =
        std::min(std::acos(std::clamp(nearest_cos, -1.0, 1.0)), std::asin(std::clamp(Dot(d, n), -1.0, 1.0)));
    if (clearance > best) {
      best = clearance;
      axis = d;
    }
  }
  return axis;
}

// Random hemispheres split into accessible and blocked sets, with degenerate members: grazing
// directions (d . n = 0), duplicates (exact ties, first wins), a blocked direction equal to an
// accessible one, the normal itself, and directions below the hemisphere.
TEST(ClearestAccessibleDirection, IsTheFullScanOnRandomAndDegenerateSets) {
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int64_t not_first = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const Vec3 n = trial % 5 == 0 ? Vec3{0, 0, 1} : Normalized(Vec3{unit(rng), unit(rng), unit(rng)});
    const std::vector<Vec3> dirs = SphereDirections(16 + static_cast<int>(rng() % 200));
    std::vector<Vec3> accessible, blocked;
    for (const Vec3& d : dirs) {
      if (Dot(d, n) < 0.0 && rng() % 4 != 0) continue;
      (rng() % 3 == 0 ? blocked : accessible).push_back(d);
    }
    const Vec3 grazing = Normalized(Cross(n, Vec3{unit(rng), unit(rng), unit(rng)}));
    accessible.push_back(grazing);
    if (trial % 2 == 0) accessible.push_back(n);
    if (!accessible.empty() && trial % 3 == 0) accessible.push_back(accessible.front());  // exact tie
    if (trial % 4 == 0) blocked.push_back(accessible.back());
    if (trial % 7 == 0) blocked.clear();
    std::shuffle(accessible.begin(), accessible.end(), rng);
    const Vec3 got = visibility_internal::ClearestAccessibleDirection(accessible, blocked, n);
    const Vec3 want = ClearestByFullScan(accessible, blocked, n);
    ASSERT_EQ(got, want) << "trial " << trial;
    not_first += !(got == accessible.front());
  }
  EXPECT_GT(not_first, 200);  // the answer is usually not the first candidate
}

// ComputeVisibilityMaps (blocks of neighbouring samples, one stream per direction) against
// ComputeVisibilityMap sample by sample: two parts and tool sizes, with refinement, samples in
// random order with a duplicate, a zero normal and a non-finite point.
TEST(VisibilityMaps, AreTheMapsOfEachSampleAlone) {
  std::mt19937_64 rng(31);
  for (const auto& [part_name, radius, refine] :
       {std::tuple<std::string, double, int>{"pocket_box", 2.0, 0}, {"overhang", 1.0, 2}, {"torus", 0.0, 1}}) {
    auto part = MakePart(part_name, {});
    ASSERT_TRUE(part.ok()) << part.status();
    ToolSpec tool;
    tool.radius = radius;
    auto oracle = AccessibilityOracle::Build(*part, tool);
    ASSERT_TRUE(oracle.ok()) << oracle.status();
    SamplingOptions sampling;
    sampling.samples = 300;
    sampling.seed = 5;
    SurfaceSamples samples = *SampleSurface(*part, std::vector<bool>(part->faces.size(), true), sampling, {});
    samples.points.push_back(samples.points[3]);
    samples.normals.push_back(samples.normals[3]);
    samples.normals[7] = {0, 0, 0};
    samples.points[11].x = std::numeric_limits<double>::quiet_NaN();
    std::vector<size_t> shuffle(samples.points.size());
    for (size_t i = 0; i < shuffle.size(); ++i) shuffle[i] = i;
    std::shuffle(shuffle.begin(), shuffle.end(), rng);
    SurfaceSamples shuffled = samples;
    for (size_t i = 0; i < shuffle.size(); ++i) {
      shuffled.points[i] = samples.points[shuffle[i]];
      shuffled.normals[i] = samples.normals[shuffle[i]];
    }
    shuffled.faces.assign(shuffled.points.size(), 0);
    shuffled.weights.assign(shuffled.points.size(), 1.0);
    const DirectionSet directions(96, 6);
    VisibilityMapOptions options;
    options.directions = 96;
    options.refine_levels = refine;
    auto maps = ComputeVisibilityMaps(**oracle, shuffled, directions, options);
    ASSERT_TRUE(maps.ok()) << maps.status();
    int64_t accessible = 0;
    for (size_t i = 0; i < shuffled.points.size(); ++i) {
      const VisibilityMap want =
          ComputeVisibilityMap(**oracle, shuffled.points[i], shuffled.normals[i], directions, options);
      const VisibilityMap& got = (*maps)[i];
      ASSERT_EQ(got.start_clear, want.start_clear) << part_name << " sample " << i;
      ASSERT_EQ(got.bits, want.bits) << part_name << " sample " << i;
      ASSERT_EQ(got.refined_directions, want.refined_directions) << part_name << " sample " << i;
      ASSERT_EQ(got.refined_accessible, want.refined_accessible) << part_name << " sample " << i;
      accessible += got.AccessibleCount();
    }
    EXPECT_GT(accessible, 0) << part_name;
  }
}

// The cuts as first written: every cut re-checked at each blocked direction, std::partial_sort
// of (-d . b, index) pairs for the nearest accessible directions, scalar counts. GreedyCuts
// computes the same with each test made once and vectorised counts.
Vec3 ReferenceCutNormal(const Vec3& a, const Vec3& b, double tilt) {
  Vec3 h = a - b * Dot(a, b);
  if (SquaredNorm(h) < 1e-24) h = a;
  h = Normalized(h);
  return Normalized(h * std::cos(tilt) - b * std::sin(tilt));
}

bool ReferenceInsideAll(const std::vector<Vec3>& cuts, const Vec3& d) {
  for (const Vec3& h : cuts) {
    if (Dot(h, d) < 0.0) return false;
  }
  return true;
}

std::vector<Vec3> ReferenceGreedyCuts(const Vec3& axis, const Vec3& n, const std::vector<Vec3>& accessible,
                                      const std::vector<Vec3>& blocked, bool local) {
  constexpr double kTilt = 1e-9;
  std::vector<int> order(blocked.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::stable_sort(order.begin(), order.end(),
                   [&](int x, int y) { return Dot(axis, blocked[x]) > Dot(axis, blocked[y]); });
  std::vector<Vec3> cuts{n};
  for (int i : order) {
    const Vec3& b = blocked[i];
    if (!ReferenceInsideAll(cuts, b)) continue;
    Vec3 best_cut = ReferenceCutNormal(axis, b, kTilt);
    if (local) {
      std::vector<std::pair<double, int>> near;
      for (size_t k = 0; k < accessible.size(); ++k) near.emplace_back(-Dot(accessible[k], b), static_cast<int>(k));
      const int m = std::min<int>(4, static_cast<int>(near.size()));
      std::partial_sort(near.begin(), near.begin() + m, near.end());
      int64_t best_kept = -1;
      for (int c = -1; c < m; ++c) {
        const Vec3 h = c < 0 ? best_cut : ReferenceCutNormal(accessible[near[c].second], b, kTilt);
        if (c >= 0 && !(Dot(h, axis) > 1e-9)) continue;
        int64_t kept = 0;
        for (const Vec3& d : accessible) kept += Dot(h, d) >= 0.0;
        if (kept > best_kept) {
          best_kept = kept;
          best_cut = h;
        }
      }
    }
    cuts.push_back(best_cut);
  }
  return cuts;
}

// Random hemispheres split into accessible and blocked sets with degenerate members: exact
// duplicates in both sets (ties in the visiting order and among the nearest), a blocked
// direction equal to an accessible one, the antipode of the axis, grazing directions, fewer
// than 4 accessible directions, no blocked direction, and odd and even set sizes.
TEST(GreedyCuts, IsTheFirstWrittenConstructionOnRandomAndDegenerateSets) {
  std::mt19937_64 rng(515);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int64_t cuts_made = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Vec3 n = trial % 5 == 0 ? Vec3{0, 0, 1} : Normalized(Vec3{unit(rng), unit(rng), unit(rng)});
    const std::vector<Vec3> dirs = SphereDirections(8 + static_cast<int>(rng() % 250));
    std::vector<Vec3> accessible, blocked;
    for (const Vec3& d : dirs) {
      if (Dot(d, n) < 0.0 && rng() % 4 != 0) continue;
      (rng() % 3 == 0 ? blocked : accessible).push_back(d);
    }
    if (trial % 6 == 1) accessible.resize(std::min<size_t>(accessible.size(), 1 + rng() % 3));
    if (accessible.empty()) accessible.push_back(n);
    accessible.push_back(Normalized(Cross(n, Vec3{unit(rng), unit(rng), unit(rng)})));  // grazing
    if (trial % 3 == 0) accessible.push_back(accessible.front());
    if (trial % 4 == 0 && !blocked.empty()) blocked.push_back(blocked.front());
    if (trial % 4 == 1) blocked.push_back(accessible.back());
    const Vec3 axis = accessible[rng() % accessible.size()];
    if (trial % 5 == 2) blocked.push_back(axis * -1.0);
    if (trial % 11 == 0) blocked.clear();
    std::shuffle(blocked.begin(), blocked.end(), rng);
    const visibility_internal::DirectionColumns columns(accessible);
    for (bool local : {false, true}) {
      const std::vector<Vec3> got = visibility_internal::GreedyCuts(axis, n, accessible, columns, blocked, local);
      const std::vector<Vec3> want = ReferenceGreedyCuts(axis, n, accessible, blocked, local);
      ASSERT_EQ(got, want) << "trial " << trial << " local " << local;
      int64_t kept = 0;
      for (const Vec3& d : accessible) kept += ReferenceInsideAll(want, d);
      ASSERT_EQ(visibility_internal::CountInsideAll(got, columns), kept) << "trial " << trial;
      cuts_made += static_cast<int64_t>(got.size()) - 1;
    }
    const Vec3 h = Normalized(Vec3{unit(rng), unit(rng), unit(rng)});
    int64_t inside = 0;
    for (const Vec3& d : accessible) inside += Dot(h, d) >= 0.0;
    ASSERT_EQ(visibility_internal::CountInside(h, columns), inside) << "trial " << trial;
  }
  EXPECT_GT(cuts_made, 1000);  // the sets are not trivially settled by the hemisphere
}

}  // namespace
}  // namespace sp
