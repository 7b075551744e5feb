// Exhaustive best pair of setup directions over a candidate set, scored exactly on every face
// (face_reach_table.h): the reference that docs/QUALITY.md compares `setup-planner plan` against.
// The order of docs/QUALITY.md: (1) the most area machined, (2) then Q among the pairs within a tolerance of
// that area. It shares no code with core/plan's search.
#ifndef SETUP_PLANNER_BENCH_PLAN_BEST_PAIR_SEARCH_H_
#define SETUP_PLANNER_BENCH_PLAN_BEST_PAIR_SEARCH_H_

#include "bench/plan/face_reach_table.h"

namespace sp::reference {

struct PairScore {
  int first = -1, second = -1;  // candidate indices, first < second
  Score score;
};

struct BestPair {
  double max_coverage_area = 0;  // the largest coverage of any pair
  PairScore best;                // max Q among pairs with coverage >= max - tolerance * total area
  PairScore most_covering;       // max coverage, then max Q
  int64_t pairs = 0;             // pairs scored
};

// Scores every pair (i, j), i < j < candidates (the first `candidates` directions of the table;
// -1 = all). Ties go to the smaller (i, j) in lexicographic order; each pair is summed in group
// order, so the answer is the same for any thread count. Needs at least two candidates.
BestPair SearchBestPair(const FaceReachTable& table, double coverage_tolerance = 0.0025, int candidates = -1);

// The third criterion of docs/QUALITY.md ("frame pair"): among the pairs of the first `frame` candidates (the part's
// axes and planar normals, FrameDirections), those that meet the first two within their tolerances — coverage >=
// best.max_coverage_area - coverage_tolerance * total area and Q >= q_fraction * best.best.score.q — and of those the
// one with the most Q (ties: first in (i, j) order). first = -1 when no frame pair meets them.
PairScore SearchFramePair(const FaceReachTable& table, const BestPair& best, int frame,
                          double coverage_tolerance = 0.0025, double q_fraction = 0.99);

// The score of one pair, the same sums as ScoreSet(table, {i, j}) in a loop over two rows.
Score ScorePair(const FaceReachTable& table, int i, int j);

}  // namespace sp::reference

#endif  // SETUP_PLANNER_BENCH_PLAN_BEST_PAIR_SEARCH_H_
