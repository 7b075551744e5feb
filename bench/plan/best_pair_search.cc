#include "bench/plan/best_pair_search.h"

#include <algorithm>

#include "core/common/parallel_for.h"
#include "core/common/status_macros.h"

namespace sp::reference {

Score ScorePair(const FaceReachTable& table, int i, int j) {
  const float* a = table.score[i].data();
  const float* b = table.score[j].data();
  const double* w = table.area.data();
  Score s;
  for (size_t u = 0, n = table.area.size(); u < n; ++u) {
    const float m = std::max(a[u], b[u]);
    if (m == kUnreached) continue;
    s.coverage_area += w[u];
    s.q += w[u] * m;
  }
  return s;
}

BestPair SearchBestPair(const FaceReachTable& table, double coverage_tolerance, int candidates) {
  const int k = candidates < 0 ? static_cast<int>(table.directions.size()) : candidates;
  SP_CHECK(k >= 2 && k <= static_cast<int>(table.directions.size()));
  // Row i holds the pairs (i, j > i); each row is written by one task only.
  std::vector<std::vector<Score>> rows(k);
  const absl::Status done = ParallelForChunks(k, 1, StopToken(), [&](size_t begin, size_t end) {
    for (size_t i = begin; i < end; ++i) {
      rows[i].resize(k - i - 1);
      for (int j = static_cast<int>(i) + 1; j < k; ++j) rows[i][j - i - 1] = ScorePair(table, static_cast<int>(i), j);
    }
  });
  SP_CHECK(done.ok());  // no stop token: the loop always completes
  BestPair out;
  out.pairs = static_cast<int64_t>(k) * (k - 1) / 2;
  auto visit = [&](auto&& f) {
    for (int i = 0; i < k; ++i) {
      for (int j = i + 1; j < k; ++j) f(PairScore{i, j, rows[i][j - i - 1]});
    }
  };
  // Strict comparisons keep the first pair in (i, j) order among equals.
  visit([&](const PairScore& p) {
    const Score& s = p.score;
    const Score& m = out.most_covering.score;
    if (out.most_covering.first < 0 || s.coverage_area > m.coverage_area ||
        (s.coverage_area == m.coverage_area && s.q > m.q)) {
      out.most_covering = p;
    }
  });
  out.max_coverage_area = out.most_covering.score.coverage_area;
  const double threshold = out.max_coverage_area - coverage_tolerance * table.total_area;
  visit([&](const PairScore& p) {
    if (p.score.coverage_area < threshold) return;
    if (out.best.first < 0 || p.score.q > out.best.score.q) out.best = p;
  });
  return out;
}

PairScore SearchFramePair(const FaceReachTable& table, const BestPair& best, int frame, double coverage_tolerance,
                          double q_fraction) {
  SP_CHECK(frame >= 0 && frame <= static_cast<int>(table.directions.size()));
  const double min_coverage = best.max_coverage_area - coverage_tolerance * table.total_area;
  const double min_q = q_fraction * best.best.score.q;
  PairScore out;
  for (int i = 0; i < frame; ++i) {
    for (int j = i + 1; j < frame; ++j) {
      const Score s = ScorePair(table, i, j);
      if (s.coverage_area < min_coverage || s.q < min_q) continue;
      if (out.first < 0 || s.q > out.score.q) out = PairScore{i, j, s};
    }
  }
  return out;
}

}  // namespace sp::reference
