#include "core/plan/mhp_stage.h"

#include <algorithm>
#include <numeric>

#include "absl/strings/str_cat.h"
#include "core/common/status_macros.h"
#include "core/gauss_image/gauss_image.h"
#include "core/mhp/duplicate_normals.h"
#include "core/mhp/mhp.h"
#include "core/plan/plan_options.h"
#include "core/visibility/cluster_dual.h"

namespace sp::plan_internal {
namespace {

// Clusters whose dual is empty are split: the members that emptied the running intersection
// move to a new cluster, whose dual is computed the same way, until every dual is non-empty.
struct DualClusters {
  std::vector<std::vector<int32_t>> members;  // sample indices
  std::vector<SphericalPolygon> duals;
  int64_t splits = 0;
};

absl::StatusOr<DualClusters> SplitUntilDualsAreNonEmpty(const PlanScene& ctx,
                                                        std::vector<std::vector<int32_t>> clusters,
                                                        const StopToken& stop) {
  DualClusters out;
  while (!clusters.empty()) {
    SP_ASSIGN_OR_RETURN(std::vector<ClusterDual> duals, ComputeClusterDuals(ctx.cones, clusters, stop));
    std::vector<std::vector<int32_t>> pending;
    for (size_t c = 0; c < clusters.size(); ++c) {
      std::vector<int32_t> kept;
      if (duals[c].conflicting.empty()) {
        kept = clusters[c];
      } else {
        std::vector<int32_t> conflicting = duals[c].conflicting;
        std::sort(conflicting.begin(), conflicting.end());
        for (int32_t s : clusters[c]) {
          if (!std::binary_search(conflicting.begin(), conflicting.end(), s)) kept.push_back(s);
        }
        pending.push_back(duals[c].conflicting);
        ++out.splits;
      }
      if (kept.empty()) continue;
      out.members.push_back(std::move(kept));
      out.duals.push_back(std::move(duals[c].region));
    }
    clusters = std::move(pending);
  }
  return out;
}

Vec3 WeightedMeanNormal(const PlanScene& ctx, const std::vector<int32_t>& members) {
  Vec3 sum;
  for (int32_t s : members) sum += ctx.samples.weights[s] * ctx.samples.normals[s];
  return Norm(sum) > 0 ? Normalized(sum) : ctx.samples.normals[members.front()];
}

}  // namespace

absl::StatusOr<MhpStageResult> SolveTwoSetups(const PlanScene& ctx, const std::vector<int32_t>& subset,
                                              const PlanOptions& options, const StopToken& stop) {
  MhpStageResult out;
  std::vector<Vec3> normals;
  std::vector<double> weights;
  for (int32_t s : subset) {
    normals.push_back(ctx.samples.normals[s]);
    weights.push_back(ctx.samples.weights[s]);
  }
  GaussImageOptions gauss;
  gauss.method = options.cluster_method == ClusterMethod::kKMeans ? GaussImageMethod::kSphericalKMeans
                                                                  : GaussImageMethod::kGeodesicGrid;
  gauss.clusters = EffectiveClusters(options);
  gauss.seed = options.seed;
  SP_ASSIGN_OR_RETURN(GaussImage image, BuildGaussImage(normals, weights, gauss, stop));
  std::vector<std::vector<int32_t>> clusters(image.normals.size());
  for (size_t i = 0; i < subset.size(); ++i) clusters[image.sample_cluster[i]].push_back(subset[i]);
  SP_ASSIGN_OR_RETURN(DualClusters dual_clusters, SplitUntilDualsAreNonEmpty(ctx, clusters, stop));
  out.splits = dual_clusters.splits;

  std::vector<Vec3> cluster_normal(dual_clusters.members.size());
  std::vector<double> cluster_weight(dual_clusters.members.size(), 0.0);
  for (size_t c = 0; c < cluster_normal.size(); ++c) {
    for (int32_t s : dual_clusters.members[c]) cluster_weight[c] += ctx.samples.weights[s];
    cluster_normal[c] = WeightedMeanNormal(ctx, dual_clusters.members[c]);
  }
  MergedNormals merged = MergeDuplicateNormals(cluster_normal, cluster_weight, dual_clusters.duals);
  for (size_t c = 0; c < merged.entry.size(); ++c) {
    if (merged.entry[c] < 0) out.set_aside += static_cast<int64_t>(dual_clusters.members[c].size());
  }
  const MhpInstance& instance = merged.instance;
  auto solve = [&](const MhpInstance& i) {
    return options.algorithm == MhpAlgorithm::kSweep ? SolveMhpSweep(i, stop) : SolveMhpBruteForce(i, stop);
  };
  absl::StatusOr<MhpSolution> solution = solve(instance);
  if (!solution.ok()) return solution.status();
  if (!solution->feasible) {
    // No split keeps every cluster inside its dual: real parts with pockets and undercuts rarely
    // allow one. Keep the visibility duals of the heaviest clusters and relax the others to the
    // convex-part dual (the hemisphere of their normal, which contains their visibility dual),
    // with the largest prefix that is feasible. Feasibility only shrinks as duals are added, so
    // the prefix is found by bisection; k = 0 (all hemispheres) is always feasible. Coverage is
    // then put first by the direction search, which scores every candidate on the samples' exact
    // visibility maps.
    std::vector<size_t> by_weight(instance.normals.size());
    std::iota(by_weight.begin(), by_weight.end(), size_t{0});
    std::stable_sort(by_weight.begin(), by_weight.end(),
                     [&](size_t a, size_t b) { return instance.weights[a] > instance.weights[b]; });
    auto with_prefix = [&](size_t k) {
      MhpInstance relaxed = instance;
      for (size_t i = k; i < by_weight.size(); ++i) {
        relaxed.duals[by_weight[i]] = SphericalPolygon::Hemisphere(instance.normals[by_weight[i]]);
      }
      return relaxed;
    };
    size_t lo = 0, hi = by_weight.size();  // lo feasible, hi infeasible
    absl::StatusOr<MhpSolution> best = solve(with_prefix(0));
    if (!best.ok()) return best.status();
    SP_CHECK(best->feasible);
    for (int side = 0; side < 2; ++side) out.more_directions.push_back(best->sides[side].direction);
    while (hi - lo > 1) {
      const size_t mid = lo + (hi - lo) / 2;
      absl::StatusOr<MhpSolution> trial = solve(with_prefix(mid));
      if (!trial.ok()) return trial.status();
      if (trial->feasible) {
        lo = mid;
        best = std::move(trial);
      } else {
        hi = mid;
      }
    }
    double constrained_weight = 0, total_weight = 0;
    for (size_t i = 0; i < by_weight.size(); ++i) {
      total_weight += instance.weights[by_weight[i]];
      if (i < lo) constrained_weight += instance.weights[by_weight[i]];
    }
    out.note = absl::StrCat("no great-circle split keeps every cluster inside its dual; the duals of the ", lo,
                            " heaviest of ", by_weight.size(), " clusters (",
                            static_cast<int>(100 * constrained_weight / std::max(total_weight, 1e-300)),
                            "% of the area) were kept and the rest relaxed to hemispheres");
    solution = std::move(best);
  } else {
    out.feasible = true;
  }
  if (!solution->proven_optimal) {
    // Only a circle carrying very many general-dual normals exhausts the on-circle node budget.
    absl::StrAppend(&out.note, out.note.empty() ? "" : "; ",
                    "the MHP on-circle search ran out of its node budget: this split is the best found, "
                    "not proven optimal (docs/MHP.md)");
  }
  out.objective = solution->objective;
  for (int side = 0; side < 2; ++side) out.directions[side] = solution->sides[side].direction;
  out.clusters.resize(instance.normals.size());
  for (size_t c = 0; c < instance.normals.size(); ++c) {
    out.clusters[c] = {Normalized(instance.normals[c]), instance.weights[c], -1};
  }
  for (int side = 0; side < 2; ++side) {
    for (int c : solution->sides[side].members) out.clusters[c].setup = side;
  }
  out.duals = instance.duals;
  SP_RETURN_IF_ERROR(stop.Check());
  return out;
}

double ClusterObjective(const std::vector<SphericalPolygon>& duals, const std::vector<Vec3>& directions,
                        std::vector<GaussCluster>* clusters) {
  double objective = 0.0;
  for (size_t c = 0; c < clusters->size(); ++c) {
    GaussCluster& g = (*clusters)[c];
    g.setup = -1;
    double best = 0.0;
    for (size_t k = 0; k < directions.size(); ++k) {
      const double a = g.weight * Dot(directions[k], g.normal);
      if ((g.setup < 0 || a > best) && duals[c].Contains(directions[k])) {
        best = a;
        g.setup = static_cast<int32_t>(k);
      }
    }
    if (g.setup >= 0) objective += best;
  }
  return objective;
}

}  // namespace sp::plan_internal
