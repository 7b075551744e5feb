#include "core/plan/direction_search.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <tuple>

#include "core/common/angles.h"
#include "core/common/parallel_for.h"
#include "core/common/status_macros.h"
#include "core/plan/plan_options.h"
#include "tbb/parallel_sort.h"

namespace sp::plan_internal {
namespace {

// Pairs whose Q is computed beyond those the branch and bound needs, for the alternatives.
constexpr size_t kMaxScoredPairs = 2000;
// The Gram matrix is summed in this many fixed chunks of samples (deterministic at any thread
// count: each chunk has its own matrix, added in chunk order).
constexpr size_t kGramChunks = 4;
// Extra candidate directions traced per ServeSamples call in BuildCandidates.
constexpr size_t kExtraPerBatch = 32;

int FrameCount(const CandidateDirections& cands, const std::vector<int>& picks) {
  int n = 0;
  for (int c : picks) n += cands.frame[c];
  return n;
}

double Weight(const PlanScene& ctx, size_t i) { return ctx.samples.weights[ctx.reachable[i]]; }

// Set bits of a & b over `words` words. Built twice, with the POPCNT instruction and without,
// the loader picking one for the CPU: a baseline x86-64 build otherwise calls libgcc's popcount.
// Not under ThreadSanitizer: it instruments the clones' resolver, which the loader runs before
// TSan's runtime is set up, so every binary linking core/plan crashed at start.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_THREAD__)
__attribute__((target_clones("popcnt", "default")))
#endif
int64_t
AndPopcount(const uint64_t* a, const uint64_t* b, size_t words) {
  int64_t count = 0;
  for (size_t k = 0; k < words; ++k) count += __builtin_popcountll(a[k] & b[k]);
  return count;
}

// Whether every reachable sample has the same weight (area-weighted sampling).
bool EqualWeights(const PlanScene& ctx) {
  const size_t w = ctx.reachable.size();
  bool equal = w > 0;
  for (size_t i = 1; i < w && equal; ++i) equal = Weight(ctx, i) == Weight(ctx, 0);
  return equal;
}

}  // namespace

std::vector<double> WeightedGram(const PlanScene& ctx, const CandidateDirections& cands, const StopToken& stop,
                                 absl::Status* status) {
  const size_t c_count = cands.directions.size();
  const size_t w = ctx.reachable.size();
  std::vector<double> gram(c_count * c_count, 0.0);
  // Samples served by exactly the same candidates are merged first (weights summed), then each
  // distinct column adds its weight to every pair of its set bits.
  const size_t cw = (c_count + 63) / 64;
  std::vector<uint64_t> columns(w * cw, 0);
  *status = ParallelForChunks(w, 1024, stop, [&](size_t begin, size_t end) {
    for (size_t c = 0; c < c_count; ++c) {
      for (size_t i = begin; i < end; ++i) {
        if (cands.Served(c, i)) columns[i * cw + (c >> 6)] |= uint64_t{1} << (c & 63);
      }
    }
  });
  if (!status->ok()) return gram;
  std::vector<size_t> order(w);
  std::iota(order.begin(), order.end(), size_t{0});
  std::sort(order.begin(), order.end(), [&](size_t x, size_t y) {
    for (size_t k = 0; k < cw; ++k) {
      if (columns[x * cw + k] != columns[y * cw + k]) return columns[x * cw + k] < columns[y * cw + k];
    }
    return x < y;
  });
  std::vector<size_t> unique;
  std::vector<double> unique_weight;
  for (size_t k = 0; k < w; ++k) {
    const size_t i = order[k];
    if (k > 0 && std::equal(&columns[i * cw], &columns[i * cw] + cw, &columns[order[k - 1] * cw])) {
      unique_weight.back() += Weight(ctx, i);
      continue;
    }
    unique.push_back(i);
    unique_weight.push_back(Weight(ctx, i));
  }
  std::vector<std::vector<double>> partial(kGramChunks);
  const size_t u = unique.size();
  *status = ParallelForChunks(kGramChunks, 1, stop, [&](size_t begin, size_t end) {
    std::vector<int> bits;
    for (size_t chunk = begin; chunk < end; ++chunk) {
      std::vector<double>& g = partial[chunk];
      g.assign(c_count * c_count, 0.0);
      for (size_t k = u * chunk / kGramChunks; k < u * (chunk + 1) / kGramChunks; ++k) {
        bits.clear();
        const uint64_t* col = &columns[unique[k] * cw];
        for (size_t word = 0; word < cw; ++word) {
          for (uint64_t m = col[word]; m != 0; m &= m - 1)
            bits.push_back(static_cast<int>(word * 64 + __builtin_ctzll(m)));
        }
        const double weight = unique_weight[k];
        for (size_t x = 0; x < bits.size(); ++x) {
          double* row = &g[static_cast<size_t>(bits[x]) * c_count];
          for (size_t y = x + 1; y < bits.size(); ++y) row[bits[y]] += weight;
        }
      }
    }
  });
  if (!status->ok()) return gram;
  for (size_t chunk = 0; chunk < kGramChunks; ++chunk) {
    for (size_t k = 0; k < gram.size(); ++k) gram[k] += partial[chunk][k];
  }
  return gram;
}

namespace {

// The planar grouping key of a unit normal: each component rounded to 1e-6, packed so that the
// integer order is the lexicographic order of the three rounded components (each lies in
// [-1e6, 1e6] for a unit normal; 21 bits with the offset; the clamp only guards the packing).
constexpr int64_t kKeyOffset = int64_t{1} << 20;
constexpr uint64_t kNoPlanarKey = ~uint64_t{0};  // faces left out of the grouping sort last
uint64_t PlanarKey(const Vec3& n) {
  auto part = [](double c) {
    return static_cast<uint64_t>(std::clamp<int64_t>(std::llround(c * 1e6), -kKeyOffset + 1, kKeyOffset - 1) +
                                 kKeyOffset);
  };
  return part(n.x) << 42 | part(n.y) << 21 | part(n.z);
}

struct KeyedFace {
  uint64_t key;
  uint32_t face;
  bool operator<(const KeyedFace& o) const { return key != o.key ? key < o.key : face < o.face; }
};

struct PlanarGroup {
  Vec3 sum;
  double area = 0.0;
};

}  // namespace

std::vector<Vec3> AxisCircleDirections(const FaceFrame& faces, const PartFrame& part_frame) {
  // Area of the faces whose normal is +-axis (to kAxisCircleFaceAngle).
  const Vec3 axes[3] = {part_frame.x, part_frame.y, part_frame.z};
  const double cos_along = std::cos(kAxisCircleFaceAngle);
  double along[3] = {0, 0, 0}, total = 0;
  for (size_t f = 0; f < faces.areas.size(); ++f) {
    if (!faces.valid[f]) continue;
    const Vec3& n = faces.normals[f];
    for (int axis = 0; axis < 3; ++axis) {
      if (std::abs(Dot(n, axes[axis])) >= cos_along) along[axis] += faces.areas[f];
    }
    total += faces.areas[f];
  }
  std::vector<Vec3> out;
  for (int axis = 0; axis < 3; ++axis) {
    if (along[axis] < 0.01 * total) continue;
    for (int k = 0; k < kAxisCircleSteps; ++k) {
      if (k % (kAxisCircleSteps / 4) == 0) continue;  // the axes themselves are frame directions
      const double t = 2 * kPi * k / kAxisCircleSteps;
      const double c = std::cos(t), s = std::sin(t);
      // No component along `axis` (exactly none on the file's axes): walls whose normal is that
      // axis stay grazing, within the accessibility tolerance.
      const Vec3& u = axes[(axis + 1) % 3];
      const Vec3& v = axes[(axis + 2) % 3];
      out.push_back(u * c + v * s);
    }
  }
  return out;
}

absl::StatusOr<std::vector<Vec3>> FrameDirections(const FaceFrame& faces, const PartFrame& part_frame,
                                                  const StopToken& stop) {
  std::vector<Vec3> out = FrameAxisDirections(part_frame);
  const size_t nf = faces.areas.size();
  auto grouped = [&](size_t f) { return faces.valid[f] && faces.areas[f] > 0; };
  // Faces sorted by (key, index): each group is one run, the runs in key order and the faces of
  // a run in index order, so every sum below adds the same terms in the same order as a map
  // from key to group filled face by face would.
  std::vector<KeyedFace> keyed(nf);
  SP_RETURN_IF_ERROR(ParallelForChunks(nf, 16384, stop, [&](size_t begin, size_t end) {
    for (size_t f = begin; f < end; ++f) {
      keyed[f] = {grouped(f) ? PlanarKey(faces.normals[f]) : kNoPlanarKey, static_cast<uint32_t>(f)};
    }
  }));
  tbb::parallel_sort(keyed.begin(), keyed.end());
  SP_RETURN_IF_ERROR(stop.Check());
  double total = 0.0;
  for (size_t f = 0; f < nf; ++f) {
    if (grouped(f)) total += faces.areas[f];
  }
  size_t grouped_count = 0;
  while (grouped_count < nf && keyed[grouped_count].key != kNoPlanarKey) ++grouped_count;
  // Each chunk sums the runs that start in it (to their end, past the chunk if need be).
  constexpr size_t kChunks = 64;
  std::vector<std::vector<PlanarGroup>> large_of(kChunks);
  SP_RETURN_IF_ERROR(ParallelForChunks(kChunks, 1, stop, [&](size_t begin, size_t end) {
    for (size_t chunk = begin; chunk < end; ++chunk) {
      size_t k = grouped_count * chunk / kChunks;
      const size_t stop_at = grouped_count * (chunk + 1) / kChunks;
      while (k > 0 && k < stop_at && keyed[k].key == keyed[k - 1].key) ++k;  // a run begun before
      while (k < stop_at) {
        PlanarGroup g;
        const uint64_t key = keyed[k].key;
        for (; k < grouped_count && keyed[k].key == key; ++k) {
          const uint32_t f = keyed[k].face;
          g.sum += faces.areas[f] * faces.normals[f];
          g.area += faces.areas[f];
        }
        if (g.area >= 0.01 * total && Norm(g.sum) > 0) large_of[chunk].push_back(g);
      }
    }
  }));
  std::vector<PlanarGroup> large;
  for (const auto& part : large_of) large.insert(large.end(), part.begin(), part.end());
  std::stable_sort(large.begin(), large.end(),
                   [](const PlanarGroup& a, const PlanarGroup& b) { return a.area > b.area; });
  if (large.size() > 12) large.resize(12);
  for (const PlanarGroup& g : large) {
    const Vec3 n = Normalized(g.sum);
    bool repeated = false;
    // Within 1e-6 rad of an axis or an earlier normal: the same fixture direction.
    for (const Vec3& d : out) repeated = repeated || Dot(d, n) >= 1.0 - 5e-13;
    if (!repeated) out.push_back(n);
  }
  return out;
}

absl::StatusOr<CandidateDirections> BuildCandidates(const PlanScene& ctx, PlanCache& cache,
                                                    const std::vector<Vec3>& frame, const std::vector<Vec3>& engine,
                                                    const StopToken& stop) {
  CandidateDirections out;
  const size_t w = ctx.reachable.size();
  out.words = (w + 63) / 64;
  out.directions = ctx.directions;
  out.frame.assign(ctx.directions.size(), 0);
  std::vector<Vec3> extra;
  std::vector<uint8_t> extra_frame;
  auto add = [&](const Vec3& d, uint8_t is_frame) {
    const Vec3 unit = Normalized(d);
    for (size_t c = 0; c < out.directions.size(); ++c) {
      if (out.directions[c] == unit) {
        out.frame[c] |= is_frame;
        return;
      }
    }
    out.directions.push_back(unit);
    out.frame.push_back(is_frame);
    extra.push_back(unit);
  };
  for (const Vec3& d : frame) add(d, 1);
  for (const Vec3& d : engine) add(d, 0);
  for (const Vec3& d : AxisCircleDirections(ctx.faces, ctx.part_frame)) add(d, 0);
  const size_t d_count = ctx.directions.size();
  out.served.assign(out.directions.size() * out.words, 0);
  // Parallel over words of 64 samples: each word is written by one chunk.
  SP_RETURN_IF_ERROR(ParallelForChunks(out.words, 4, stop, [&](size_t begin, size_t end) {
    for (size_t i = begin * 64; i < std::min(w, end * 64); ++i) {
      const int32_t s = ctx.reachable[i];
      const VisibilityMap& map = ctx.maps[s];
      for (size_t j = 0; j < d_count; ++j) {
        if (map.Accessible(static_cast<int>(j))) {
          out.served[j * out.words + (i >> 6)] |= uint64_t{1} << (i & 63);
        }
      }
    }
  }));
  // The extra directions are traced a batch at a time, each batch's byte rows packed into `served`
  // before the next: the rows of all of them at once were the plan's peak memory.
  for (size_t first = 0; first < extra.size(); first += kExtraPerBatch) {
    const std::vector<Vec3> batch(extra.begin() + first,
                                  extra.begin() + std::min(extra.size(), first + kExtraPerBatch));
    SP_ASSIGN_OR_RETURN(std::vector<std::vector<uint8_t>> rows, ServeSamples(ctx, cache, batch, stop));
    SP_RETURN_IF_ERROR(ParallelForChunks(batch.size(), 1, stop, [&](size_t begin, size_t end) {
      for (size_t k = begin; k < end; ++k) {
        const size_t c = d_count + first + k;
        for (size_t i = 0; i < w; ++i) {
          if (rows[k][i]) {
            out.served[c * out.words + (i >> 6)] |= uint64_t{1} << (i & 63);
          }
        }
      }
    }));
  }
  out.covered.assign(out.directions.size(), 0.0);
  out.quality.assign(out.directions.size(), 0.0);
  // Each candidate's sums run over its served samples in index order (set bits low to high).
  SP_RETURN_IF_ERROR(ParallelForChunks(out.directions.size(), 1, stop, [&](size_t begin, size_t end) {
    for (size_t c = begin; c < end; ++c) {
      const uint64_t* row = &out.served[c * out.words];
      for (size_t word = 0; word < out.words; ++word) {
        for (uint64_t m = row[word]; m != 0; m &= m - 1) {
          const int32_t s = ctx.reachable[word * 64 + __builtin_ctzll(m)];
          out.covered[c] += ctx.samples.weights[s];
          out.quality[c] += ctx.samples.weights[s] * std::max(0.0, Dot(out.directions[c], ctx.samples.normals[s]));
        }
      }
    }
  }));
  return out;
}

PlanScore ScorePicks(const PlanScene& ctx, const CandidateDirections& cands, const std::vector<int>& picks) {
  PlanScore score;
  score.frame_directions = FrameCount(cands, picks);
  for (size_t i = 0; i < ctx.reachable.size(); ++i) {
    const int32_t s = ctx.reachable[i];
    double best = -2.0;  // as ScoreSamples: grazing service covers with quality 0
    for (int c : picks) {
      if (cands.Served(c, i)) best = std::max(best, Dot(cands.directions[c], ctx.samples.normals[s]));
    }
    if (best < -1.0) continue;
    score.covered += ctx.samples.weights[s];
    score.quality += ctx.samples.weights[s] * std::max(0.0, best);
  }
  return score;
}

std::vector<std::vector<int>> PlansFromScored(const CandidateDirections& cands, const std::vector<ScoredPlan>& scored,
                                              double total, int distinct) {
  std::vector<PlanScore> scores;
  for (const ScoredPlan& p : scored) scores.push_back(p.score);
  const std::vector<size_t> order = RankPlans(scores, total);
  std::vector<std::vector<int>> out;
  std::vector<std::vector<Vec3>> chosen_dirs;
  auto directions_of = [&](const std::vector<int>& picks) {
    std::vector<Vec3> d;
    for (int c : picks) d.push_back(cands.directions[c]);
    return d;
  };
  for (size_t k : order) {
    if (static_cast<int>(out.size()) >= std::max(1, distinct)) break;
    const std::vector<Vec3> d = directions_of(scored[k].picks);
    bool is_distinct = true;
    for (const auto& other : chosen_dirs) is_distinct = is_distinct && DistinctPlans(d, other);
    if (!is_distinct) continue;
    out.push_back(scored[k].picks);
    chosen_dirs.push_back(d);
  }
  // The widest plan and the best frame-only plan, for the exact face-level check.
  size_t widest = 0;
  for (size_t k = 1; k < scored.size(); ++k) {
    if (scored[k].score.covered > scored[widest].score.covered) widest = k;
  }
  auto listed = [&](const std::vector<int>& picks) { return std::find(out.begin(), out.end(), picks) != out.end(); };
  if (!scored.empty() && !listed(scored[widest].picks)) out.push_back(scored[widest].picks);
  for (size_t k : order) {
    if (scored[k].score.frame_directions == static_cast<int>(scored[k].picks.size())) {
      if (!listed(scored[k].picks)) out.push_back(scored[k].picks);
      break;
    }
  }
  return out;
}

absl::StatusOr<PairScan> EligiblePairs(const PlanScene& ctx, const CandidateDirections& cands, double total,
                                       const StopToken& stop) {
  const size_t c_count = cands.directions.size();
  PairScan scan;
  std::vector<CandidatePair>& pairs = scan.pairs;
  pairs.resize(c_count > 1 ? c_count * (c_count - 1) / 2 : 0);
  // Pairs (a, b) in order: those of a start after the a * (2 C - a - 1) / 2 pairs of 0 .. a - 1.
  auto fill_rows = [&](auto&& shared) {
    return ParallelForChunks(c_count, 4, stop, [&](size_t begin, size_t end) {
      for (size_t a = begin; a < end; ++a) {
        if (a + 1 >= c_count) continue;  // the last candidate starts no pair
        CandidatePair* pair = &pairs[a * (2 * c_count - a - 1) / 2];
        for (size_t b = a + 1; b < c_count; ++b, ++pair) {
          *pair = {static_cast<int>(a), static_cast<int>(b), cands.covered[a] + cands.covered[b] - shared(a, b)};
        }
      }
    });
  };
  if (EqualWeights(ctx)) {
    // One weight: G[a, b] is it times a popcount, computed where it is used instead of held as a
    // C x C matrix beside the pairs.
    const double weight = Weight(ctx, 0);
    SP_RETURN_IF_ERROR(fill_rows([&](size_t a, size_t b) {
      const uint64_t *ra = &cands.served[a * cands.words], *rb = &cands.served[b * cands.words];
      return weight * static_cast<double>(AndPopcount(ra, rb, cands.words));
    }));
  } else {
    absl::Status status;
    const std::vector<double> gram = WeightedGram(ctx, cands, stop, &status);
    SP_RETURN_IF_ERROR(status);
    SP_RETURN_IF_ERROR(fill_rows([&](size_t a, size_t b) { return gram[a * c_count + b]; }));
  }
  double best_covered = 0.0;
  for (const CandidatePair& pair : pairs) best_covered = std::max(best_covered, pair.covered);
  const double floor = best_covered - kCoverageTolerance * total;
  for (size_t p = 0; p < pairs.size(); ++p) {
    if (pairs[p].covered >= floor) scan.eligible.push_back(p);
  }
  auto bound = [&](size_t p) { return QualityBound(cands, pairs[p]); };
  std::stable_sort(scan.eligible.begin(), scan.eligible.end(), [&](size_t x, size_t y) { return bound(x) > bound(y); });
  return scan;
}

std::vector<std::vector<int>> SearchPlans(const PlanScene& ctx, const CandidateDirections& cands, int size,
                                          int distinct, const StopToken& stop) {
  const size_t c_count = cands.directions.size();
  double total = 0.0;
  for (double w : ctx.samples.weights) total += w;
  std::vector<ScoredPlan> scored;
  if (size == 1 || c_count < 2) {
    for (size_t c = 0; c < c_count; ++c) {
      scored.push_back({{static_cast<int>(c)}, {cands.covered[c], cands.quality[c], cands.frame[c]}});
    }
  } else {
    absl::StatusOr<PairScan> scan = EligiblePairs(ctx, cands, total, stop);
    if (!scan.ok()) return {};
    const std::vector<CandidatePair>& pairs = scan->pairs;
    const std::vector<size_t>& eligible = scan->eligible;
    auto bound = [&](size_t p) { return QualityBound(cands, pairs[p]); };
    // Pair scores are computed ahead in parallel batches (a pair's score does not depend on the
    // scan) and cached; the scans below read them in the same order as if scored one by one.
    // Few pairs are ever scored: a pair's score sits in `scores` at its slot (-1: not scored).
    std::vector<int32_t> slot(pairs.size(), -1);
    std::vector<PlanScore> scores;
    auto have = [&](size_t p) { return slot[p] >= 0; };
    auto pair_score = [&](size_t p) -> const PlanScore& { return scores[slot[p]]; };
    auto score_pairs = [&](const std::vector<size_t>& ps) {
      const size_t first = scores.size();
      scores.resize(first + ps.size());
      const absl::Status status = ParallelForChunks(ps.size(), 1, stop, [&](size_t begin, size_t end) {
        for (size_t k = begin; k < end; ++k)
          scores[first + k] = ScorePicks(ctx, cands, {pairs[ps[k]].a, pairs[ps[k]].b});
      });
      if (!status.ok()) return false;
      for (size_t k = 0; k < ps.size(); ++k) slot[ps[k]] = static_cast<int32_t>(first + k);
      return true;
    };
    std::vector<uint8_t> done(pairs.size(), 0);
    // Adds the pairs of `ps` not yet listed, in order.
    auto add_pairs = [&](const std::vector<size_t>& ps) {
      std::vector<size_t> fresh, unscored;
      for (size_t p : ps) {
        if (done[p]) continue;
        done[p] = 1;
        fresh.push_back(p);
        if (!have(p)) unscored.push_back(p);
      }
      if (!score_pairs(unscored)) return false;
      for (size_t p : fresh) scored.push_back({{pairs[p].a, pairs[p].b}, pair_score(p)});
      return true;
    };
    // Branch and bound for the best Q among eligible pairs with at least `frames` frame
    // directions: Q(a, b) <= Q(a) + Q(b), so the scan stops once the bound cannot beat the best.
    constexpr size_t kMaxBatch = 512;
    for (int frames = 0; frames <= 2; ++frames) {
      double best_q = -1.0;
      bool ended = false;
      size_t batch = 8;
      for (size_t k = 0; k < eligible.size() && !ended;) {
        if (stop.StopRequested()) return {};
        // The next `batch` pairs the scan may reach (those past the bound as it stands now are
        // not: the best Q only grows).
        std::vector<size_t> ahead;
        for (size_t j = k; j < eligible.size() && ahead.size() < batch; ++j) {
          const size_t p = eligible[j];
          if (cands.frame[pairs[p].a] + cands.frame[pairs[p].b] < frames) continue;
          if (bound(p) <= best_q) break;
          if (!have(p)) ahead.push_back(p);
        }
        if (!score_pairs(ahead)) return {};
        batch = std::min(2 * batch, kMaxBatch);
        for (; k < eligible.size(); ++k) {
          const size_t p = eligible[k];
          if (cands.frame[pairs[p].a] + cands.frame[pairs[p].b] < frames) continue;
          if (bound(p) <= best_q) {
            ended = true;
            break;
          }
          if (!have(p)) break;  // past the batch scored ahead
          const PlanScore& sc = pair_score(p);
          if (!done[p]) {
            done[p] = 1;
            scored.push_back({{pairs[p].a, pairs[p].b}, sc});
          }
          best_q = std::max(best_q, sc.quality);
        }
      }
    }
    // The pair of largest coverage, and every pair of frame directions (few: the axes and the
    // large planar normals), so the best frame-only plan is known exactly.
    size_t widest = 0;
    for (size_t p = 1; p < pairs.size(); ++p) {
      if (pairs[p].covered > pairs[widest].covered) widest = p;
    }
    std::vector<size_t> listed_pairs;
    if (!pairs.empty()) listed_pairs.push_back(widest);
    for (size_t p = 0; p < pairs.size(); ++p) {
      if (cands.frame[pairs[p].a] && cands.frame[pairs[p].b]) listed_pairs.push_back(p);
    }
    if (distinct > 1) {
      size_t extra = 0;
      for (size_t p : eligible) {
        if (extra++ >= kMaxScoredPairs) break;
        listed_pairs.push_back(p);
      }
      // The first pairs by decreasing coverage, ties in pair order (a stable sort's order), as
      // many as the budget left: only those are sorted.
      const size_t wanted = std::min(pairs.size(), 2 * kMaxScoredPairs - std::min(extra, 2 * kMaxScoredPairs));
      std::vector<size_t> by_coverage(pairs.size());
      std::iota(by_coverage.begin(), by_coverage.end(), size_t{0});
      const auto wider = [&](size_t x, size_t y) {
        return pairs[x].covered != pairs[y].covered ? pairs[x].covered > pairs[y].covered : x < y;
      };
      std::partial_sort(by_coverage.begin(), by_coverage.begin() + wanted, by_coverage.end(), wider);
      by_coverage.resize(wanted);
      listed_pairs.insert(listed_pairs.end(), by_coverage.begin(), by_coverage.end());
    }
    if (!add_pairs(listed_pairs)) return {};
  }
  return PlansFromScored(cands, scored, total, distinct);
}

std::vector<uint64_t> ServedMask(const CandidateDirections& cands, const std::vector<int>& picks) {
  std::vector<uint64_t> mask(cands.words, 0);
  for (int c : picks) {
    for (size_t k = 0; k < cands.words; ++k) mask[k] |= cands.served[c * cands.words + k];
  }
  return mask;
}

SampleService ServiceOf(const CandidateDirections& cands, const std::vector<int>& picks, size_t w) {
  SampleService service;
  for (int c : picks) {
    std::vector<uint8_t> row;
    row.reserve(w);
    for (size_t i = 0; i < w; ++i) row.push_back(cands.Served(c, i));
    service.served.push_back(std::move(row));
  }
  return service;
}

}  // namespace sp::plan_internal
