// Exhaustive best pair of setup directions over a candidate set, scored exactly on every face
// (face_reach_table.h): the reference that docs/QUALITY.md compares `setup-planner plan` against.
// Issue 13's order: (1) the most area machined, (2) then Q among the pairs within a tolerance of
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

// The score of one pair, the same sums as ScoreSet(table, {i, j}) in a loop over two rows.
Score ScorePair(const FaceReachTable& table, int i, int j);

}  // namespace sp::reference

#endif  // SETUP_PLANNER_BENCH_PLAN_BEST_PAIR_SEARCH_H_
