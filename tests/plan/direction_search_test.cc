// The direction search against its serial form (the code as it was before the search was made
// parallel, kept here as the reference): the frame directions' planar grouping (a sort instead of
// a map) and the sample-level plans (the branch and bound scored ahead in parallel batches) must
// be identical on random and degenerate inputs. The weighted Gram matrix both use is checked
// against its definition, a sum over the samples for every pair.
#include "core/plan/direction_search.h"

#include <cmath>
#include <cstdint>
#include <map>
#include <numeric>
#include <random>
#include <tuple>
#include <vector>

#include "core/common/angles.h"
#include "core/plan/plan_options.h"
#include "core/plan/plan_ranking.h"
#include "gtest/gtest.h"

namespace sp::plan_internal {
namespace {

// Pairs whose Q is computed beyond those the branch and bound needs, for the alternatives.
constexpr size_t kMaxScoredPairs = 2000;
double Weight(const PlanScene& ctx, size_t i) { return ctx.samples.weights[ctx.reachable[i]]; }

std::vector<Vec3> SerialFrameDirections(const FaceFrame& faces) {
  std::vector<Vec3> out = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  struct Group {
    Vec3 sum;
    double area = 0.0;
  };
  std::map<std::tuple<int64_t, int64_t, int64_t>, Group> groups;
  double total = 0.0;
  for (size_t f = 0; f < faces.areas.size(); ++f) {
    if (!faces.valid[f] || faces.areas[f] <= 0) continue;
    const Vec3& n = faces.normals[f];
    const auto key = std::make_tuple(std::llround(n.x * 1e6), std::llround(n.y * 1e6), std::llround(n.z * 1e6));
    Group& g = groups[key];
    g.sum += faces.areas[f] * n;
    g.area += faces.areas[f];
    total += faces.areas[f];
  }
  std::vector<Group> large;
  for (const auto& [key, g] : groups) {
    if (g.area >= 0.01 * total && Norm(g.sum) > 0) large.push_back(g);
  }
  std::stable_sort(large.begin(), large.end(), [](const Group& a, const Group& b) { return a.area > b.area; });
  if (large.size() > 12) large.resize(12);
  for (const Group& g : large) {
    const Vec3 n = Normalized(g.sum);
    bool repeated = false;
    // Within 1e-6 rad of an axis or an earlier normal: the same fixture direction.
    for (const Vec3& d : out) repeated = repeated || Dot(d, n) >= 1.0 - 5e-13;
    if (!repeated) out.push_back(n);
  }
  return out;
}

std::vector<std::vector<int>> SerialSearchPlans(const PlanScene& ctx, const CandidateDirections& cands, int size,
                                                int distinct, const StopToken& stop) {
  const size_t c_count = cands.directions.size();
  double total = 0.0;
  for (double w : ctx.samples.weights) total += w;
  std::vector<ScoredPlan> scored;
  auto score_of = [&](std::vector<int> picks) {
    ScoredPlan p;
    p.score = plan_internal::ScorePicks(ctx, cands, picks);
    p.picks = std::move(picks);
    return p;
  };
  if (size == 1 || c_count < 2) {
    for (size_t c = 0; c < c_count; ++c) {
      scored.push_back({{static_cast<int>(c)}, {cands.covered[c], cands.quality[c], cands.frame[c]}});
    }
  } else {
    // The pairs and their order of the scan are the production's (checked against their
    // definition by EligiblePairs.AreEveryPairInBoundOrder); the scan below is the serial one.
    absl::StatusOr<PairScan> scan = EligiblePairs(ctx, cands, total, stop);
    if (!scan.ok()) return {};
    const std::vector<CandidatePair>& pairs = scan->pairs;
    const std::vector<size_t>& eligible = scan->eligible;
    auto bound = [&](size_t p) { return QualityBound(cands, pairs[p]); };
    // Branch and bound for the best Q among eligible pairs with at least `frames` frame
    // directions: Q(a, b) <= Q(a) + Q(b), so the scan stops once the bound cannot beat the best.
    std::vector<uint8_t> done(pairs.size(), 0);
    auto add_pair = [&](size_t p) {
      if (done[p]) return;
      done[p] = 1;
      scored.push_back(score_of({pairs[p].a, pairs[p].b}));
    };
    for (int frames = 0; frames <= 2; ++frames) {
      double best_q = -1.0;
      for (size_t p : eligible) {
        if (stop.StopRequested()) return {};
        if (cands.frame[pairs[p].a] + cands.frame[pairs[p].b] < frames) continue;
        if (bound(p) <= best_q) break;
        const PlanScore s = plan_internal::ScorePicks(ctx, cands, {pairs[p].a, pairs[p].b});
        if (!done[p]) {
          done[p] = 1;
          scored.push_back({{pairs[p].a, pairs[p].b}, s});
        }
        best_q = std::max(best_q, s.quality);
      }
    }
    // The pair of largest coverage, and every pair of frame directions (few: the axes and the
    // large planar normals), so the best frame-only plan is known exactly.
    size_t widest = 0;
    for (size_t p = 1; p < pairs.size(); ++p) {
      if (pairs[p].covered > pairs[widest].covered) widest = p;
    }
    if (!pairs.empty()) add_pair(widest);
    for (size_t p = 0; p < pairs.size(); ++p) {
      if (cands.frame[pairs[p].a] && cands.frame[pairs[p].b]) add_pair(p);
    }
    if (distinct > 1) {
      size_t extra = 0;
      for (size_t p : eligible) {
        if (extra++ >= kMaxScoredPairs) break;
        add_pair(p);
      }
      std::vector<size_t> by_coverage(pairs.size());
      std::iota(by_coverage.begin(), by_coverage.end(), size_t{0});
      std::stable_sort(by_coverage.begin(), by_coverage.end(),
                       [&](size_t x, size_t y) { return pairs[x].covered > pairs[y].covered; });
      for (size_t p : by_coverage) {
        if (extra++ >= 2 * kMaxScoredPairs) break;
        add_pair(p);
      }
    }
  }
  return PlansFromScored(cands, scored, total, distinct);
}

// Faces with `normals` (made unit) and random areas; every `invalid_every`-th face invalid and
// every `zero_every`-th of zero area (0: none).
FaceFrame Faces(const std::vector<Vec3>& normals, std::mt19937_64& rng, int invalid_every = 0, int zero_every = 0) {
  FaceFrame faces;
  std::uniform_real_distribution<double> area(0.01, 1.0);
  for (size_t f = 0; f < normals.size(); ++f) {
    const bool valid = invalid_every == 0 || f % invalid_every != 1;
    faces.valid.push_back(valid);
    faces.normals.push_back(valid ? Normalized(normals[f]) : Vec3{});
    faces.areas.push_back(!valid || (zero_every > 0 && f % zero_every == 2) ? 0.0 : area(rng));
    faces.centroids.push_back({});
  }
  return faces;
}

Vec3 RandomUnit(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  return Normalized(Vec3{g(rng), g(rng), g(rng)});
}

void ExpectSameFrame(const FaceFrame& faces, const char* what) {
  // The file's axes as the part frame: the serial twin starts from them.
  auto got = FrameDirections(faces, PartFrame{}, StopToken());
  ASSERT_TRUE(got.ok()) << got.status();
  EXPECT_EQ(*got, SerialFrameDirections(faces)) << what;
}

TEST(FrameDirections, MatchTheMapGroupingOnRandomAndDegenerateFaces) {
  std::mt19937_64 rng(15);
  ExpectSameFrame(FaceFrame{}, "no faces");
  // A few normals shared by many faces (several planar groups above 1 %), plus noise: more faces
  // than one chunk of the parallel loops.
  for (int round = 0; round < 4; ++round) {
    std::vector<Vec3> planes;
    for (int k = 0; k < 5 + 6 * round; ++k) planes.push_back(RandomUnit(rng));
    std::vector<Vec3> normals;
    for (int f = 0; f < 60000; ++f) {
      normals.push_back(rng() % 4 == 0 ? RandomUnit(rng) : planes[rng() % planes.size()]);
    }
    ExpectSameFrame(Faces(normals, rng, round % 2 ? 7 : 0, round % 2 ? 0 : 5), "planes and noise");
  }
  // Every normal distinct (a height field): no group is large.
  std::vector<Vec3> distinct;
  for (int f = 0; f < 40000; ++f) distinct.push_back(RandomUnit(rng));
  ExpectSameFrame(Faces(distinct, rng), "all distinct");
  // Normals that differ by less than the 1e-6 rounding, or straddle a rounding boundary; the
  // axes and their negatives (one group each, all repeated by the six axis directions).
  std::vector<Vec3> near;
  for (int f = 0; f < 30000; ++f) {
    const double t = 0.3 + (f % 7) * 0.5e-6 + (f % 3) * 1e-9;
    near.push_back(f % 5 == 0 ? Vec3{0, 0, f % 2 ? 1.0 : -1.0} : Vec3{std::cos(t), std::sin(t), 0.25});
  }
  ExpectSameFrame(Faces(near, rng, 11, 13), "rounding boundaries and axes");
  // More than twelve large groups: the cut to twelve keeps the same ones.
  std::vector<Vec3> many;
  std::vector<Vec3> planes;
  for (int k = 0; k < 30; ++k) planes.push_back(RandomUnit(rng));
  for (int f = 0; f < 30000; ++f) many.push_back(planes[f % planes.size()]);
  ExpectSameFrame(Faces(many, rng), "thirty equal groups");
  // Every face invalid or of zero area.
  ExpectSameFrame(Faces(many, rng, 1, 0), "all invalid");
}

// A search input: `samples` reachable samples with random normals (weights equal or not),
// `c_count` candidates each serving a random subset (dense or sparse), some of them frame
// directions; covered and quality as BuildCandidates sums them.
struct SearchInput {
  PlanScene ctx;
  CandidateDirections cands;
};

SearchInput RandomSearch(std::mt19937_64& rng, size_t samples, size_t c_count, bool equal_weights, double density,
                         bool duplicate_rows, bool two_walls) {
  // two_walls: sample normals on two walls 30 degrees either side of +Z, candidates near +Z or near either
  // wall, every candidate serving nearly every sample. All pairs are eligible, the best pair (one
  // per wall) has a smaller bound Q(a) + Q(b) than the pairs with a +Z candidate, and those bounds
  // are far above any pair's Q: the branch and bound scans hundreds of pairs (many batches).
  std::normal_distribution<double> jitter(0.0, 0.03);
  auto wall = [&](int side) {
    const Vec3 base = side == 0 ? Vec3{0, 0, 1} : Vec3{side * 0.5, 0, 0.866};
    return Normalized(base + Vec3{jitter(rng), jitter(rng), jitter(rng)});
  };
  size_t drawn = 0;
  auto unit = [&] { return two_walls ? wall(static_cast<int>(drawn++ % 3) - 1) : RandomUnit(rng); };
  SearchInput in;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (size_t i = 0; i < samples; ++i) {
    in.ctx.samples.normals.push_back(two_walls ? wall(i % 2 ? 1 : -1) : RandomUnit(rng));
    in.ctx.samples.points.push_back({});
    in.ctx.samples.faces.push_back(static_cast<int32_t>(i));
    in.ctx.samples.weights.push_back(equal_weights ? 0.5 : 0.1 + u(rng));
    in.ctx.reachable.push_back(static_cast<int32_t>(i));
  }
  CandidateDirections& c = in.cands;
  c.words = (samples + 63) / 64;
  c.served.assign(c_count * c.words, 0);
  for (size_t k = 0; k < c_count; ++k) {
    c.directions.push_back(unit());
    c.frame.push_back(u(rng) < 0.2);
    for (size_t i = 0; i < samples; ++i) {
      const bool serve = duplicate_rows && k % 3 == 1
                             ? c.Served(k - 1, i)
                             : u(rng) < density && Dot(c.directions[k], in.ctx.samples.normals[i]) >= 0.0;
      if (serve) c.served[k * c.words + (i >> 6)] |= uint64_t{1} << (i & 63);
    }
  }
  c.covered.assign(c_count, 0.0);
  c.quality.assign(c_count, 0.0);
  for (size_t k = 0; k < c_count; ++k) {
    for (size_t i = 0; i < samples; ++i) {
      if (!c.Served(k, i)) continue;
      c.covered[k] += in.ctx.samples.weights[i];
      c.quality[k] += in.ctx.samples.weights[i] * Dot(c.directions[k], in.ctx.samples.normals[i]);
    }
  }
  return in;
}

TEST(WeightedGram, IsTheWeightOfTheSamplesBothCandidatesServe) {
  std::mt19937_64 rng(2024);
  // Equal weights and unequal ones (merged columns either way), dense, sparse, empty,
  // duplicate rows, and more than 64 samples so that rows span words.
  const struct {
    size_t samples, candidates;
    bool equal_weights;
    double density;
    bool duplicate_rows;
  } shapes[] = {{700, 40, true, 0.9, false}, {700, 40, false, 0.9, false}, {300, 30, false, 0.3, true},
                {65, 12, false, 0.0, false}, {130, 2, true, 1.0, false},   {200, 25, false, 1.0, true}};
  for (const auto& shape : shapes) {
    const SearchInput in =
        RandomSearch(rng, shape.samples, shape.candidates, shape.equal_weights, shape.density, shape.duplicate_rows,
                     /*two_walls=*/false);
    absl::Status status;
    const std::vector<double> gram = WeightedGram(in.ctx, in.cands, StopToken(), &status);
    ASSERT_TRUE(status.ok()) << status;
    const size_t c = in.cands.directions.size();
    ASSERT_EQ(gram.size(), c * c);
    for (size_t a = 0; a < c; ++a) {
      for (size_t b = 0; b < c; ++b) {
        double both = 0.0;
        for (size_t i = 0; a < b && i < shape.samples; ++i) {
          if (in.cands.Served(a, i) && in.cands.Served(b, i)) both += Weight(in.ctx, i);
        }
        // Summed in another order than the definition's: equal to rounding.
        EXPECT_NEAR(gram[a * c + b], both, 1e-12 * (1.0 + both)) << a << ", " << b << " of " << c;
      }
    }
  }
}

// Against the definition: every pair a < b once, in order, with its coverage from the samples
// both serve; the eligible ones exactly those within the tolerance of the best coverage, ordered
// by Q(a) + Q(b) from the highest, ties in pair order.
TEST(EligiblePairs, AreEveryPairInBoundOrder) {
  std::mt19937_64 rng(77);
  for (const auto& [samples, candidates, equal, density, duplicates] :
       {std::tuple<size_t, size_t, bool, double, bool>{300, 30, false, 0.5, false},
        {200, 25, true, 1.0, true},
        {65, 12, false, 0.0, false},
        {130, 2, true, 1.0, false},
        {100, 1, false, 0.7, false}}) {
    const SearchInput in = RandomSearch(rng, samples, candidates, equal, density, duplicates, /*two_walls=*/false);
    double total = 0.0;
    for (double w : in.ctx.samples.weights) total += w;
    absl::StatusOr<PairScan> scan = EligiblePairs(in.ctx, in.cands, total, StopToken());
    ASSERT_TRUE(scan.ok()) << scan.status();
    const CandidateDirections& c = in.cands;
    ASSERT_EQ(scan->pairs.size(), candidates * (candidates - 1) / 2);
    double best = 0.0;
    size_t p = 0;
    for (size_t a = 0; a < candidates; ++a) {
      for (size_t b = a + 1; b < candidates; ++b, ++p) {
        ASSERT_EQ(scan->pairs[p].a, static_cast<int>(a));
        ASSERT_EQ(scan->pairs[p].b, static_cast<int>(b));
        double either = 0.0;
        for (size_t i = 0; i < samples; ++i) {
          if (c.Served(a, i) || c.Served(b, i)) either += Weight(in.ctx, i);
        }
        EXPECT_NEAR(scan->pairs[p].covered, either, 1e-9 * (1.0 + either));
        best = std::max(best, scan->pairs[p].covered);
      }
    }
    std::vector<size_t> want;
    for (size_t q = 0; q < scan->pairs.size(); ++q) {
      if (scan->pairs[q].covered >= best - kCoverageTolerance * total) want.push_back(q);
    }
    auto bound = [&](size_t q) { return c.quality[scan->pairs[q].a] + c.quality[scan->pairs[q].b]; };
    std::stable_sort(want.begin(), want.end(), [&](size_t x, size_t y) { return bound(x) > bound(y); });
    EXPECT_EQ(scan->eligible, want);
    for (size_t k = 1; k < scan->eligible.size(); ++k) {
      EXPECT_GE(bound(scan->eligible[k - 1]), bound(scan->eligible[k]));
    }
  }
  StopToken stopped;
  stopped.RequestStop();
  std::mt19937_64 again(78);
  const SearchInput in = RandomSearch(again, 100, 10, true, 0.5, false, false);
  EXPECT_EQ(EligiblePairs(in.ctx, in.cands, 1.0, stopped).status().code(), absl::StatusCode::kCancelled);
}

TEST(SearchPlans, MatchTheSerialBranchAndBoundOnRandomAndDegenerateCandidates) {
  std::mt19937_64 rng(1515);
  struct Shape {
    size_t samples, candidates;
    bool equal_weights;
    double density;
    bool duplicate_rows;
    bool two_walls = false;
  };
  const Shape shapes[] = {
      {700, 60, true, 0.9, false}, {700, 60, false, 0.9, false},      {300, 90, true, 0.3, false},
      {300, 40, false, 0.5, true}, {130, 2, true, 1.0, false},        {64, 30, true, 0.0, false},
      {200, 25, true, 1.0, true},  {400, 70, true, 1.0, false, true}, {300, 50, false, 0.97, false, true}};
  for (const Shape& shape : shapes) {
    for (int round = 0; round < 3; ++round) {
      const SearchInput in = RandomSearch(rng, shape.samples, shape.candidates, shape.equal_weights, shape.density,
                                          shape.duplicate_rows, shape.two_walls);
      for (int size : {1, 2}) {
        for (int distinct : {1, 3}) {
          EXPECT_EQ(SearchPlans(in.ctx, in.cands, size, distinct, StopToken()),
                    SerialSearchPlans(in.ctx, in.cands, size, distinct, StopToken()))
              << shape.samples << " samples, " << shape.candidates << " candidates, size " << size << ", distinct "
              << distinct;
        }
      }
    }
  }
}

}  // namespace
}  // namespace sp::plan_internal
