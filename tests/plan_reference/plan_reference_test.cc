// The checker is checked: bench/plan's exhaustive pair search (merged per-face table, batched
// oracle calls, pair loop, selection rule) against a direct computation that calls the oracle
// once per face and direction and sums every pair over every face; the table's verdicts against
// the brute-force geometric twin of the oracle; and the generated parts' known answers.
#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "bench/plan/best_pair_search.h"
#include "bench/plan/candidate_directions.h"
#include "bench/plan/face_reach_table.h"
#include "core/mesh/mesh_report.h"
#include "core/mesh/part_generators.h"
#include "core/visibility/accessibility_oracle.h"
#include "gtest/gtest.h"
#include "tests/visibility/brute_force_access.h"

namespace sp::reference {
namespace {

TriangleMesh Part(const std::string& name, int resolution) {
  auto mesh = MakePart(name, {.resolution = resolution});
  EXPECT_TRUE(mesh.ok()) << mesh.status();
  return mesh.ok() ? *mesh : TriangleMesh{};
}

std::unique_ptr<AccessibilityOracle> Oracle(const TriangleMesh& mesh, double radius) {
  auto oracle = AccessibilityOracle::Build(mesh, {.radius = radius});
  EXPECT_TRUE(oracle.ok()) << oracle.status();
  return oracle.ok() ? std::move(*oracle) : nullptr;
}

// A hand-picked set: the six axes and six tilted directions (some reach into the openings at an
// angle, some reach nothing new).
std::vector<Vec3> HandSet() {
  std::vector<Vec3> d = {{1, 0, 0}, {-1, 0, 0},   {0, 1, 0},  {0, -1, 0},  {0, 0, 1},  {0, 0, -1},
                         {1, 1, 1}, {-1, -1, -2}, {0, -1, 1}, {0.2, 0, 1}, {1, 0, -3}, {-0.1, -1, 0.05}};
  for (Vec3& v : d) v = Normalized(v);
  return d;
}

struct DirectScores {
  std::vector<std::vector<Score>> pair;  // pair[i][j], i < j
  double total_area = 0;
};

// Every face, every direction, one oracle call each; every pair summed over every face.
DirectScores Direct(const AccessibilityOracle& oracle, const TriangleMesh& mesh, const std::vector<Vec3>& dirs) {
  const int k = static_cast<int>(dirs.size());
  const int32_t faces = static_cast<int32_t>(mesh.faces.size());
  std::vector<std::vector<double>> value(k, std::vector<double>(faces, -1.0));
  DirectScores out;
  for (int32_t f = 0; f < faces; ++f) {
    const Vec3 n = FaceNormal(mesh, f), c = FaceCentroid(mesh, f);
    out.total_area += FaceArea(mesh, f);
    for (int i = 0; i < k; ++i) {
      if (oracle.Accessible(c, n, dirs[i])) value[i][f] = std::max(0.0, Dot(dirs[i], n));
    }
  }
  out.pair.assign(k, std::vector<Score>(k));
  for (int i = 0; i < k; ++i) {
    for (int j = i + 1; j < k; ++j) {
      for (int32_t f = 0; f < faces; ++f) {
        const double m = std::max(value[i][f], value[j][f]);
        if (m < 0) continue;
        out.pair[i][j].coverage_area += FaceArea(mesh, f);
        out.pair[i][j].q += FaceArea(mesh, f) * m;
      }
    }
  }
  return out;
}

struct PartCase {
  const char* name;
  int resolution;
  double radius;
};

class ReferenceAgainstDirect : public ::testing::TestWithParam<PartCase> {};

TEST_P(ReferenceAgainstDirect, EveryPairAndTheBestPairMatchTheDirectSums) {
  const PartCase& c = GetParam();
  const TriangleMesh mesh = Part(c.name, c.resolution);
  const auto oracle = Oracle(mesh, c.radius);
  ASSERT_NE(oracle, nullptr);
  const std::vector<Vec3> dirs = HandSet();
  // A small chunk size so the merge across chunks is exercised too.
  auto table = BuildFaceReachTable(*oracle, mesh, {}, dirs, 97);
  ASSERT_TRUE(table.ok()) << table.status();
  const DirectScores direct = Direct(*oracle, mesh, dirs);
  EXPECT_NEAR(table->total_area, direct.total_area, 1e-9 * direct.total_area);
  EXPECT_LT(table->area.size(), mesh.faces.size());  // equal rows were merged
  const int k = static_cast<int>(dirs.size());
  const double eps = 1e-6 * direct.total_area;  // the table keeps d . n in float
  for (int i = 0; i < k; ++i) {
    for (int j = i + 1; j < k; ++j) {
      const Score s = ScorePair(*table, i, j);
      const Score t = ScoreSet(*table, {j, i});
      EXPECT_NEAR(s.coverage_area, direct.pair[i][j].coverage_area, 1e-9 * direct.total_area) << i << "," << j;
      EXPECT_NEAR(s.q, direct.pair[i][j].q, eps) << i << "," << j;
      EXPECT_NEAR(t.coverage_area, s.coverage_area, 1e-9 * direct.total_area);
      EXPECT_NEAR(t.q, s.q, eps);
    }
  }
  // The selection rule, applied directly: max coverage, then max Q within 0.25 % of the area.
  double max_cov = 0;
  for (int i = 0; i < k; ++i) {
    for (int j = i + 1; j < k; ++j) max_cov = std::max(max_cov, direct.pair[i][j].coverage_area);
  }
  double best_q = -1;
  for (int i = 0; i < k; ++i) {
    for (int j = i + 1; j < k; ++j) {
      if (direct.pair[i][j].coverage_area >= max_cov - 0.0025 * direct.total_area) {
        best_q = std::max(best_q, direct.pair[i][j].q);
      }
    }
  }
  const BestPair best = SearchBestPair(*table, 0.0025);
  EXPECT_EQ(best.pairs, k * (k - 1) / 2);
  EXPECT_NEAR(best.max_coverage_area, max_cov, 1e-9 * direct.total_area);
  EXPECT_NEAR(best.best.score.q, best_q, eps);
  const Score& chosen = direct.pair[best.best.first][best.best.second];
  EXPECT_GE(chosen.coverage_area, max_cov - 0.0025 * direct.total_area - 1e-9 * direct.total_area);
  EXPECT_NEAR(chosen.q, best_q, eps);
  // The frame pair among the six axes, directly: both tolerances, then the most Q.
  double frame_q = -1;
  for (int i = 0; i < 6; ++i) {
    for (int j = i + 1; j < 6; ++j) {
      const Score& d = direct.pair[i][j];
      if (d.coverage_area >= max_cov - 0.0025 * direct.total_area && d.q >= 0.99 * best_q) {
        frame_q = std::max(frame_q, d.q);
      }
    }
  }
  const PairScore frame = SearchFramePair(*table, best, 6);
  if (frame_q < 0) {
    EXPECT_EQ(frame.first, -1);
  } else {
    ASSERT_GE(frame.first, 0);
    EXPECT_LT(frame.second, 6);
    EXPECT_NEAR(frame.score.q, frame_q, eps);
  }
}

INSTANTIATE_TEST_SUITE_P(GeneratedParts, ReferenceAgainstDirect,
                         ::testing::Values(PartCase{"pocket_hole", 1, 1.0}, PartCase{"double_pocket", 1, 1.0},
                                           PartCase{"overhang", 1, 1.0}, PartCase{"bowl", 1, 0.5},
                                           PartCase{"pocket_box", 1, 0.0}),
                         [](const auto& info) { return std::string(info.param.name); });

// The table's verdicts against the oracle's brute-force twin (double-precision distances to every
// triangle, no Embree); near-tangent ties are excluded and counted.
TEST(FaceReachTable, VerdictsAgreeWithBruteForceGeometry) {
  for (const char* name : {"pocket_hole", "double_pocket"}) {
    const TriangleMesh mesh = Part(name, 1);
    const double radius = 1.5;
    const auto oracle = Oracle(mesh, radius);
    ASSERT_NE(oracle, nullptr);
    const std::vector<Vec3> dirs = HandSet();
    // One face per group: the merge must not change verdicts, so score faces one at a time.
    const sp::testing::BruteForceAccess brute(mesh, {.radius = radius});
    int64_t compared = 0, ties = 0, mismatches = 0;
    for (int32_t f = 0; f < static_cast<int32_t>(mesh.faces.size()); ++f) {
      std::vector<bool> only(mesh.faces.size(), false);
      only[f] = true;
      auto table = BuildFaceReachTable(*oracle, mesh, only, dirs);
      ASSERT_TRUE(table.ok());
      ASSERT_EQ(table->area.size(), 1u);
      for (size_t k = 0; k < dirs.size(); ++k) {
        const auto v = brute.Access(FaceCentroid(mesh, f), FaceNormal(mesh, f), dirs[k]);
        if (v == sp::testing::Verdict::kTie) {
          ++ties;
          continue;
        }
        ++compared;
        mismatches += (v == sp::testing::Verdict::kAccessible) != (table->score[k][0] != kUnreached);
      }
    }
    EXPECT_EQ(mismatches, 0) << name;
    EXPECT_LE(ties, compared / 50) << name;
  }
}

// Parts with answers known by construction (core/mesh/part_generators.h): over the
// default candidate set, the best pair is the two openings' axes, it reaches everything any
// candidate reaches, and every other pair reaches at least 0.25 % of the area less.
struct KnownAnswer {
  const char* name;
  double radius;
  Vec3 a, b;
};

class KnownAnswers : public ::testing::TestWithParam<KnownAnswer> {};

TEST_P(KnownAnswers, BestPairIsTheOpeningsAxesAndUnique) {
  const KnownAnswer& c = GetParam();
  const TriangleMesh mesh = Part(c.name, 1);
  const auto oracle = Oracle(mesh, c.radius);
  ASSERT_NE(oracle, nullptr);
  const std::vector<Vec3> dirs = CandidateDirections(mesh, {}, {.spread = 60});
  auto table = BuildFaceReachTable(*oracle, mesh, {}, dirs);
  ASSERT_TRUE(table.ok());
  const BestPair best = SearchBestPair(*table);
  const Vec3 d1 = dirs[best.best.first], d2 = dirs[best.best.second];
  const bool match =
      (Norm(d1 - c.a) < 1e-12 && Norm(d2 - c.b) < 1e-12) || (Norm(d1 - c.b) < 1e-12 && Norm(d2 - c.a) < 1e-12);
  EXPECT_TRUE(match) << "(" << d1.x << ", " << d1.y << ", " << d1.z << ") (" << d2.x << ", " << d2.y << ", " << d2.z
                     << ")";
  EXPECT_NEAR(best.best.score.coverage_area, table->reachable_area, 1e-9 * table->total_area);
  const int frame = static_cast<int>(FrameDirections(mesh, {}).size());
  EXPECT_EQ(frame, 6);  // the planar normals are the axes
  const PairScore frame_pair = SearchFramePair(*table, best, frame);
  EXPECT_EQ(frame_pair.first, best.best.first);
  EXPECT_EQ(frame_pair.second, best.best.second);
  const int k = static_cast<int>(dirs.size());
  for (int i = 0; i < k; ++i) {
    for (int j = i + 1; j < k; ++j) {
      if (i == best.best.first && j == best.best.second) continue;
      EXPECT_LT(ScorePair(*table, i, j).coverage_area, best.max_coverage_area - 0.0025 * table->total_area)
          << i << "," << j;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(GeneratedParts, KnownAnswers,
                         ::testing::Values(KnownAnswer{"pocket_hole", 0.0, {0, 0, 1}, {0, -1, 0}},
                                           KnownAnswer{"pocket_hole", 1.5, {0, 0, 1}, {0, -1, 0}},
                                           KnownAnswer{"double_pocket", 0.0, {0, 0, 1}, {0, 0, -1}},
                                           KnownAnswer{"double_pocket", 1.5, {0, 0, 1}, {0, 0, -1}}),
                         [](const auto& info) {
                           return std::string(info.param.name) + "_r" +
                                  std::to_string(static_cast<int>(info.param.radius * 10));
                         });

// A turned copy: the candidates include the turned part's planar normals, so the best pair turns
// with the part. A cyclic permutation of the axes is exact in floating point; a general rotation,
// its coordinates rounded to float as a binary STL stores them, makes a wall's grazing d . n = 0 a
// rounding error of either sign, which condition 1's tolerance (docs/ACCESSIBILITY.md) accepts:
// the best pair still reaches everything reachable, as on the unturned part.
TEST(KnownAnswers, BestPairTurnsWithThePart) {
  const double c = std::cos(0.7), s = std::sin(0.7), c2 = std::cos(0.4), s2 = std::sin(0.4);
  const std::vector<std::function<Vec3(const Vec3&)>> turns = {
      [](const Vec3& v) {
        return Vec3{v.z, v.x, v.y};
      },                    // X -> Y -> Z -> X
      [=](const Vec3& v) {  // 0.7 rad about Z, then 0.4 rad about X
        const Vec3 w{c * v.x - s * v.y, s * v.x + c * v.y, v.z};
        return Vec3{w.x, c2 * w.y - s2 * w.z, s2 * w.y + c2 * w.z};
      }};
  for (size_t t = 0; t < turns.size(); ++t) {
    TriangleMesh mesh = Part("pocket_hole", 1);
    for (Vec3& v : mesh.vertices) {
      const Vec3 w = turns[t](v);
      v = {static_cast<float>(w.x), static_cast<float>(w.y), static_cast<float>(w.z)};
    }
    for (const double radius : {0.0, 1.0}) {
      const auto oracle = Oracle(mesh, radius);
      ASSERT_NE(oracle, nullptr);
      const std::vector<Vec3> dirs = CandidateDirections(mesh, {}, {.spread = 60});
      auto table = BuildFaceReachTable(*oracle, mesh, {}, dirs);
      ASSERT_TRUE(table.ok());
      const BestPair best = SearchBestPair(*table);
      const Vec3 up = turns[t]({0, 0, 1}), side = turns[t]({0, -1, 0});
      const Vec3 d1 = dirs[best.best.first], d2 = dirs[best.best.second];
      const double straight = std::max(AngleBetween(d1, up), AngleBetween(d2, side));
      const double crossed = std::max(AngleBetween(d1, side), AngleBetween(d2, up));
      EXPECT_LT(std::min(straight, crossed), 1e-5) << "turn " << t << " r " << radius;
      EXPECT_NEAR(best.best.score.coverage_area, table->reachable_area, 1e-9 * table->total_area)
          << "turn " << t << " r " << radius;
      EXPECT_NEAR(table->reachable_area, table->total_area, 1e-9 * table->total_area);
    }
  }
}

TEST(CandidateDirections, AxesFirstThenPlanarNormalsThenSpreadWithoutDuplicates) {
  const TriangleMesh box = Part("box", 1);
  const std::vector<Vec3> d = CandidateDirections(box, {}, {.spread = 40, .circle_step_deg = 0});
  ASSERT_EQ(d.size(), 46u);  // a box's planar normals are its axes: dropped as duplicates
  EXPECT_EQ(d[0], (Vec3{1, 0, 0}));
  EXPECT_EQ(d[5], (Vec3{0, 0, -1}));
  for (size_t i = 0; i < d.size(); ++i) {
    EXPECT_NEAR(Norm(d[i]), 1.0, 1e-12);
    for (size_t j = 0; j < i; ++j) EXPECT_LT(Dot(d[i], d[j]), 1.0) << i << " " << j;
  }
  TriangleMesh tilted = box;
  for (Vec3& v : tilted.vertices) v = Vec3{v.x, 0.6 * v.y - 0.8 * v.z, 0.8 * v.y + 0.6 * v.z};
  const std::vector<Vec3> t = CandidateDirections(tilted, {}, {.spread = 0, .circle_step_deg = 0});
  // Axes, then four tilted face normals (the +-X faces keep theirs).
  ASSERT_EQ(t.size(), 10u);
  EXPECT_NEAR(AxisAngle(t[6]), std::acos(0.8), 1e-9);
  // Circles: the three coordinate planes every 5 degrees, each holding four axes already listed.
  const std::vector<Vec3> c = CandidateDirections(box, {}, {.spread = 0, .circle_step_deg = 5});
  ASSERT_EQ(c.size(), 6u + 3 * (72 - 4));
  for (size_t i = 6; i < c.size(); ++i) {
    const double smallest = std::min({std::fabs(c[i].x), std::fabs(c[i].y), std::fabs(c[i].z)});
    EXPECT_LT(smallest, 1e-15) << i;        // on a coordinate plane
    EXPECT_GT(AxisAngle(c[i]), 0.08) << i;  // 5 degrees from the axes at least
  }
}

}  // namespace
}  // namespace sp::reference
