#include "core/plan/more_setups.h"

#include <algorithm>

#include "core/common/parallel_for.h"
#include "core/common/status_macros.h"
#include "core/plan/plan_options.h"
#include "core/visibility/face_access.h"

namespace sp::plan_internal {

double ServableWeight(const PlanScene& ctx, const CandidateDirections& cands) {
  std::vector<int> all(cands.directions.size());
  for (size_t c = 0; c < all.size(); ++c) all[c] = static_cast<int>(c);
  const std::vector<uint64_t> mask = ServedMask(cands, all);
  double weight = 0.0;
  for (size_t i = 0; i < ctx.reachable.size(); ++i) {
    if ((mask[i >> 6] >> (i & 63)) & 1u) weight += ctx.samples.weights[ctx.reachable[i]];
  }
  return weight;
}

std::vector<int> AddSetups(const PlanScene& ctx, const CandidateDirections& cands, std::vector<int> picks, int target,
                           bool until_reached, const StopToken& stop) {
  const size_t w = ctx.reachable.size();
  double total = 0.0;
  for (double x : ctx.samples.weights) total += x;
  const double servable = ServableWeight(ctx, cands);
  // Best N . n each sample gets from the picks (-1: not served; a grazing direction, within the
  // accessibility tolerance below the sample's plane, serves with 0).
  std::vector<double> align(w, -1.0);
  double covered = 0.0;
  auto take = [&](int c) {
    for (size_t i = 0; i < w; ++i) {
      if (!cands.Served(c, i)) continue;
      const int32_t s = ctx.reachable[i];
      if (align[i] < 0.0) covered += ctx.samples.weights[s];
      align[i] = std::max(align[i], std::max(0.0, Dot(cands.directions[c], ctx.samples.normals[s])));
    }
  };
  for (int c : picks) take(c);
  while (static_cast<int>(picks.size()) < target && !stop.StopRequested()) {
    if (until_reached && servable - covered <= kCoverageTolerance * total) break;
    std::vector<double> gain(cands.directions.size(), 0.0), gain_q(cands.directions.size(), 0.0);
    // Each candidate's gains are summed over its served samples in index order (set bits low to
    // high), one candidate per index of the parallel loop.
    const absl::Status status = ParallelForChunks(cands.directions.size(), 1, stop, [&](size_t begin, size_t end) {
      for (size_t c = begin; c < end; ++c) {
        if (std::find(picks.begin(), picks.end(), static_cast<int>(c)) != picks.end()) continue;
        const uint64_t* row = &cands.served[c * cands.words];
        for (size_t word = 0; word < cands.words; ++word) {
          for (uint64_t m = row[word]; m != 0; m &= m - 1) {
            const size_t i = word * 64 + __builtin_ctzll(m);
            const int32_t s = ctx.reachable[i];
            const double a = std::max(0.0, Dot(cands.directions[c], ctx.samples.normals[s]));
            if (align[i] < 0.0) {
              gain[c] += ctx.samples.weights[s];
              gain_q[c] += ctx.samples.weights[s] * a;
            } else if (a > align[i]) {
              gain_q[c] += ctx.samples.weights[s] * (a - align[i]);
            }
          }
        }
      }
    });
    if (!status.ok()) break;  // the caller returns the token's status
    double best_gain = 0.0;
    for (size_t c = 0; c < cands.directions.size(); ++c) best_gain = std::max(best_gain, gain[c]);
    if (until_reached && best_gain <= 0.0) break;
    const double floor = best_gain - kCoverageTolerance * total / kMaxSetups;
    int pick = -1;
    for (size_t c = 0; c < cands.directions.size(); ++c) {
      if (std::find(picks.begin(), picks.end(), static_cast<int>(c)) != picks.end() || gain[c] < floor) continue;
      if (pick < 0 || gain_q[c] > gain_q[pick] || (gain_q[c] == gain_q[pick] && cands.frame[c] > cands.frame[pick])) {
        pick = static_cast<int>(c);
      }
    }
    if (pick < 0) break;
    picks.push_back(pick);
    take(pick);
  }
  return picks;
}

absl::StatusOr<std::vector<int>> CoverLeftoverFaces(const PlanScene& ctx, PlanCache& cache,
                                                    const CandidateDirections& cands, const std::vector<int32_t>& faces,
                                                    size_t picks_count, size_t max_count, double tolerance_area,
                                                    const StopToken& stop, double* left_reachable_area) {
  std::vector<Vec3> points, normals;
  for (int32_t f : faces) {
    points.push_back(ctx.faces.centroids[f]);
    normals.push_back(ctx.faces.normals[f]);
  }
  SP_ASSIGN_OR_RETURN(std::vector<std::vector<uint8_t>> rows,
                      PointAccessibility(*ctx.oracle, points, normals, cands.directions, stop, &cache.rays));
  std::vector<uint8_t> open(faces.size(), 0);  // reachable by some candidate, not yet by a pick
  double left = 0.0;
  for (size_t i = 0; i < faces.size(); ++i) {
    for (size_t c = 0; c < rows.size() && !open[i]; ++c) open[i] = rows[c][i];
    if (open[i]) left += ctx.faces.areas[faces[i]];
  }
  std::vector<int> added;
  while (left > tolerance_area && picks_count + added.size() < max_count) {
    // Each candidate's gain is summed over the faces in order, one candidate per index.
    std::vector<double> gains(rows.size(), 0.0);
    SP_RETURN_IF_ERROR(ParallelForChunks(rows.size(), 1, stop, [&](size_t begin, size_t end) {
      for (size_t c = begin; c < end; ++c) {
        for (size_t i = 0; i < faces.size(); ++i) {
          if (open[i] && rows[c][i]) gains[c] += ctx.faces.areas[faces[i]];
        }
      }
    }));
    int pick = -1;
    double best = 0.0;
    for (size_t c = 0; c < rows.size(); ++c) {
      if (gains[c] > best) {
        best = gains[c];
        pick = static_cast<int>(c);
      }
    }
    if (pick < 0) break;
    added.push_back(pick);
    for (size_t i = 0; i < faces.size(); ++i) {
      if (open[i] && rows[pick][i]) {
        open[i] = 0;
        left -= ctx.faces.areas[faces[i]];
      }
    }
  }
  *left_reachable_area = std::max(0.0, left);
  return added;
}

}  // namespace sp::plan_internal
