#include "core/plan/plan_setups.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <numeric>

#include "absl/strings/str_cat.h"
#include "core/common/status_macros.h"
#include "core/gauss_image/gauss_image.h"
#include "core/mhp/mhp.h"
#include "core/plan/face_assignment.h"
#include "core/plan/plan_context.h"
#include "core/plan/setup_geometry.h"
#include "core/sampling/surface_samples.h"
#include "core/spherical/exact_predicates.h"
#include "core/visibility/cluster_dual.h"
#include "core/visibility/visibility_map.h"

namespace sp {
namespace {

using plan_internal::PlanContext;
using plan_internal::SampleService;
using plan_internal::ScoreSamples;
using plan_internal::ServeSamples;

class StageClock {
 public:
  StageClock(PlanStats* stats, Progress* progress) : stats_(stats), progress_(progress) {}
  void Begin(const std::string& stage) {
    stage_ = stage;
    start_ = std::chrono::steady_clock::now();
    Report(0.0);
  }
  void Report(double fraction) {
    if (progress_ != nullptr) progress_->Report(stage_, fraction);
  }
  void End() {
    Report(1.0);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    stats_->timings.push_back({stage_, s});
  }

 private:
  PlanStats* stats_;
  Progress* progress_;
  std::string stage_;
  std::chrono::steady_clock::time_point start_;
};

int EffectiveClusters(const PlanOptions& o) { return o.clusters > 0 ? o.clusters : kDefaultClusters; }
int EffectiveDirections(const PlanOptions& o) { return o.directions > 0 ? o.directions : kDefaultDirections; }

// Visibility maps and cones of every sample, in chunks so progress can be reported and the stop
// token is honoured between chunks as well as inside them.
absl::Status ComputeCones(PlanContext& ctx, const DirectionSet& directions, int direction_count, StageClock& clock,
                          const StopToken& stop) {
  const int64_t n = ctx.samples.size();
  const int64_t chunk = std::max<int64_t>(1024, n / 20);
  ctx.cones.clear();
  ctx.cones.reserve(n);
  ctx.maps.clear();
  ctx.maps.reserve(n);
  ctx.directions = directions.directions();
  VisibilityMapOptions map_options;
  map_options.directions = direction_count;
  for (int64_t begin = 0; begin < n; begin += chunk) {
    const int64_t end = std::min(n, begin + chunk);
    SurfaceSamples part;
    part.points.assign(ctx.samples.points.begin() + begin, ctx.samples.points.begin() + end);
    part.normals.assign(ctx.samples.normals.begin() + begin, ctx.samples.normals.begin() + end);
    part.faces.assign(ctx.samples.faces.begin() + begin, ctx.samples.faces.begin() + end);
    part.weights.assign(ctx.samples.weights.begin() + begin, ctx.samples.weights.begin() + end);
    SP_ASSIGN_OR_RETURN(std::vector<VisibilityMap> maps,
                        ComputeVisibilityMaps(*ctx.oracle, part, directions, map_options, stop));
    // A map casts one ray per base direction in the sample's hemisphere, none when the start
    // ball already overlaps the part.
    for (size_t s = 0; s < maps.size(); ++s) {
      if (!maps[s].start_clear) continue;
      for (const Vec3& d : directions.directions()) ctx.rays += Dot(d, part.normals[s]) >= 0.0;
    }
    SP_ASSIGN_OR_RETURN(std::vector<VisibilityCone> cones, FitVisibilityCones(maps, part, directions, stop));
    for (auto& c : cones) ctx.cones.push_back(std::move(c));
    for (auto& m : maps) ctx.maps.push_back(std::move(m));
    clock.Report(static_cast<double>(end) / static_cast<double>(n));
  }
  ctx.reachable.clear();
  for (int64_t s = 0; s < n; ++s) {
    if (!ctx.cones[s].accessible_from_nowhere) ctx.reachable.push_back(static_cast<int32_t>(s));
  }
  return absl::OkStatus();
}

// Clusters whose dual is empty are split: the members that emptied the running intersection
// move to a new cluster, whose dual is computed the same way, until every dual is non-empty.
struct DualClusters {
  std::vector<std::vector<int32_t>> members;  // sample indices
  std::vector<SphericalPolygon> duals;
  int64_t splits = 0;
};

absl::StatusOr<DualClusters> SplitUntilDualsAreNonEmpty(const PlanContext& ctx,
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

struct TwoSetups {
  std::array<Vec3, 2> directions;
  bool feasible = false;
  std::string note;
  double objective = 0.0;
  std::vector<GaussCluster> clusters;
  int64_t splits = 0;
  int64_t set_aside = 0;  // samples left out of the MHP instance (see SolveTwoSetups)
};

Vec3 WeightedMeanNormal(const PlanContext& ctx, const std::vector<int32_t>& members) {
  Vec3 sum;
  for (int32_t s : members) sum += ctx.samples.weights[s] * ctx.samples.normals[s];
  return Norm(sum) > 0 ? Normalized(sum) : ctx.samples.normals[members.front()];
}

// Seed sections 3-4 on the given reachable samples: weighted Gauss image, duals, exact MHP.
absl::StatusOr<TwoSetups> SolveTwoSetups(PlanContext& ctx, const std::vector<int32_t>& subset,
                                         const PlanOptions& options, const StopToken& stop) {
  TwoSetups out;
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

  // MHP merges identical normals and intersects their duals. A split cluster of a planar
  // region has exactly its parent's normal, so clusters sharing a normal are merged here,
  // heaviest first; one whose dual would empty the merged dual is left out of the MHP instance
  // (its samples still get the exact per-face assignment).
  std::vector<size_t> order(dual_clusters.members.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::vector<double> cluster_weight(order.size(), 0.0);
  std::vector<Vec3> cluster_normal(order.size());
  for (size_t c = 0; c < order.size(); ++c) {
    for (int32_t s : dual_clusters.members[c]) cluster_weight[c] += ctx.samples.weights[s];
    cluster_normal[c] = WeightedMeanNormal(ctx, dual_clusters.members[c]);
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return cluster_weight[a] > cluster_weight[b]; });
  MhpInstance instance;
  for (size_t c : order) {
    size_t same = instance.normals.size();
    // The same exact test and normalisation MHP applies when it merges duplicates.
    const Vec3 unit = Normalized(cluster_normal[c]);
    for (size_t i = 0; i < instance.normals.size() && same == instance.normals.size(); ++i) {
      if (SameDirection(Normalized(instance.normals[i]), unit)) same = i;
    }
    if (same == instance.normals.size()) {
      instance.normals.push_back(cluster_normal[c]);
      instance.weights.push_back(cluster_weight[c]);
      instance.duals.push_back(dual_clusters.duals[c]);
      continue;
    }
    SphericalPolygon merged = instance.duals[same].Intersect(dual_clusters.duals[c]);
    if (merged.IsEmpty()) {
      out.set_aside += static_cast<int64_t>(dual_clusters.members[c].size());
      continue;
    }
    instance.duals[same] = std::move(merged);
    instance.weights[same] += cluster_weight[c];
  }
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
    // the prefix is found by bisection; k = 0 (all hemispheres) is always feasible. The exact
    // per-face assignment then decides what each direction really reaches.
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
    const MhpSolution all_hemispheres = *best;  // compared with the bisection's answer below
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
    // The conservative cones can pull the directions away from what the tool really reaches:
    // compare the prefix answer with the all-hemisphere answer exactly on the samples and keep
    // the one with the higher served quality.
    if (lo > 0) {
      double q[2];
      const MhpSolution* candidates[2] = {&*best, &all_hemispheres};
      std::vector<Vec3> all_dirs;
      for (int c = 0; c < 2; ++c) {
        for (int side = 0; side < 2; ++side) all_dirs.push_back(candidates[c]->sides[side].direction);
      }
      SP_ASSIGN_OR_RETURN(std::vector<std::vector<uint8_t>> rows, ServeSamples(ctx, all_dirs, stop));
      for (int c = 0; c < 2; ++c) {
        SampleService service;
        service.served = {std::move(rows[2 * c]), std::move(rows[2 * c + 1])};
        q[c] = ScoreSamples(ctx, {all_dirs[2 * c], all_dirs[2 * c + 1]}, service).quality;
      }
      if (q[1] > q[0]) {
        best = all_hemispheres;
        absl::StrAppend(&out.note, "; the all-hemisphere split served the samples better (Q ", q[1], " vs ", q[0],
                        ") and was used");
        lo = 0;
      }
    }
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
    out.clusters[c] = {instance.normals[c], instance.weights[c], -1};
  }
  for (int side = 0; side < 2; ++side) {
    for (int c : solution->sides[side].members) out.clusters[c].setup = side;
  }
  return out;
}

// Per reachable sample, the best N . n among the directions other than `skip_a` and `skip_b`
// that serve it (-1: none does).
std::vector<double> AlignmentFromOthers(const PlanContext& ctx, const std::vector<Vec3>& directions,
                                        const SampleService& service, size_t skip_a, size_t skip_b) {
  std::vector<double> best(ctx.reachable.size(), -1.0);
  for (size_t i = 0; i < best.size(); ++i) {
    const Vec3& n = ctx.samples.normals[ctx.reachable[i]];
    for (size_t o = 0; o < directions.size(); ++o) {
      if (o != skip_a && o != skip_b && service.served[o][i]) best[i] = std::max(best[i], Dot(directions[o], n));
    }
  }
  return best;
}

// The reachable samples served worst by `directions`: those no direction serves, or else the
// worst-aligned 30% by weight (seed section 6 recurses on the region left over).
std::vector<int32_t> WorstServedSamples(const PlanContext& ctx, const std::vector<Vec3>& directions,
                                        const SampleService& service) {
  std::vector<int32_t> unserved;
  std::vector<std::pair<double, int32_t>> alignment;
  const std::vector<double> best = AlignmentFromOthers(ctx, directions, service, SIZE_MAX, SIZE_MAX);
  for (size_t i = 0; i < ctx.reachable.size(); ++i) {
    const int32_t s = ctx.reachable[i];
    if (best[i] < 0.0) unserved.push_back(s);
    alignment.push_back({best[i], s});
  }
  if (!unserved.empty()) return unserved;
  std::sort(alignment.begin(), alignment.end());
  double total = 0.0;
  for (const auto& a : alignment) total += ctx.samples.weights[a.second];
  std::vector<int32_t> worst;
  double taken = 0.0;
  for (const auto& a : alignment) {
    if (taken >= 0.3 * total) break;
    worst.push_back(a.second);
    taken += ctx.samples.weights[a.second];
  }
  std::sort(worst.begin(), worst.end());
  return worst;
}

// Replaces one direction at a time by the best of the D sampled directions, scored exactly on the
// samples through their visibility maps (no new rays: the maps hold the oracle's answer for every
// sampled direction). A replacement is kept when the sample-level Q rises and the served weight
// does not fall. O(K D W) per round; at most three rounds.
void SwapWithSampledDirections(const PlanContext& ctx, std::vector<Vec3>& directions, SampleService& service) {
  const size_t w = ctx.reachable.size();
  const size_t d = ctx.directions.size();
  plan_internal::SampleScore current = ScoreSamples(ctx, directions, service);
  for (int round = 0; round < 3; ++round) {
    bool improved = false;
    for (size_t k = 0; k < directions.size(); ++k) {
      // Best alignment each sample gets from the other directions (-1: none serves it).
      const std::vector<double> others = AlignmentFromOthers(ctx, directions, service, k, k);
      double best_q = current.quality * (1 + 1e-12);
      double best_cov = current.covered;
      int64_t best_j = -1;
      for (size_t j = 0; j < d; ++j) {
        const Vec3& dir = ctx.directions[j];
        double q = 0.0, cov = 0.0;
        for (size_t i = 0; i < w; ++i) {
          const int32_t s = ctx.reachable[i];
          double a = others[i];
          if (ctx.maps[s].Accessible(static_cast<int>(j))) a = std::max(a, Dot(dir, ctx.samples.normals[s]));
          if (a < 0.0) continue;
          q += ctx.samples.weights[s] * a;
          cov += ctx.samples.weights[s];
        }
        if (q > best_q && cov >= best_cov) {
          best_q = q;
          best_cov = cov;
          best_j = static_cast<int64_t>(j);
        }
      }
      if (best_j < 0) continue;
      directions[k] = ctx.directions[best_j];
      for (size_t i = 0; i < w; ++i)
        service.served[k][i] = ctx.maps[ctx.reachable[i]].Accessible(static_cast<int>(best_j));
      current = {best_q, best_cov};
      improved = true;
    }
    if (!improved) break;
  }
}

// Single swaps move one direction at a time and stall where the better answer needs two to move
// together (a box corner pair under an overhang). So: the M sampled directions with the best
// served quality on their own, and every pair of them in place of every pair of current
// directions, scored exactly on the samples through the maps; the best pair is kept when Q rises
// and the served weight does not fall. O(D W + C(K,2) M^2 W). Returns whether it moved.
bool SwapPairsWithSampledDirections(const PlanContext& ctx, std::vector<Vec3>& directions, SampleService& service) {
  constexpr size_t kCandidates = 40;
  const size_t w = ctx.reachable.size();
  const size_t d = ctx.directions.size();
  if (directions.size() < 2 || d < 2 || w == 0) return false;
  // align[j][i]: N_j . n_i where direction j serves reachable sample i, else -1.
  std::vector<std::vector<float>> align(d, std::vector<float>(w, -1.0f));
  std::vector<std::pair<double, size_t>> solo(d);
  for (size_t j = 0; j < d; ++j) {
    double q = 0.0;
    for (size_t i = 0; i < w; ++i) {
      const int32_t s = ctx.reachable[i];
      if (!ctx.maps[s].Accessible(static_cast<int>(j))) continue;
      const double a = Dot(ctx.directions[j], ctx.samples.normals[s]);
      if (a < 0.0) continue;
      align[j][i] = static_cast<float>(a);
      q += ctx.samples.weights[s] * a;
    }
    solo[j] = {-q, j};
  }
  std::sort(solo.begin(), solo.end());
  const size_t m = std::min(kCandidates, d);
  const plan_internal::SampleScore current = ScoreSamples(ctx, directions, service);
  double best_q = current.quality * (1 + 1e-12);
  double best_cov = current.covered;
  size_t best_k1 = 0, best_k2 = 0, best_a = 0, best_b = 0;
  bool found = false;
  for (size_t k1 = 0; k1 < directions.size(); ++k1) {
    for (size_t k2 = k1 + 1; k2 < directions.size(); ++k2) {
      const std::vector<double> others = AlignmentFromOthers(ctx, directions, service, k1, k2);
      for (size_t x = 0; x < m; ++x) {
        for (size_t y = x + 1; y < m; ++y) {
          const std::vector<float>& ax = align[solo[x].second];
          const std::vector<float>& ay = align[solo[y].second];
          double q = 0.0, cov = 0.0;
          for (size_t i = 0; i < w; ++i) {
            const double a = std::max(others[i], static_cast<double>(std::max(ax[i], ay[i])));
            if (a < 0.0) continue;
            const double weight = ctx.samples.weights[ctx.reachable[i]];
            q += weight * a;
            cov += weight;
          }
          if (q > best_q && cov >= best_cov) {
            best_q = q;
            best_cov = cov;
            best_k1 = k1;
            best_k2 = k2;
            best_a = solo[x].second;
            best_b = solo[y].second;
            found = true;
          }
        }
      }
    }
  }
  if (!found) return false;
  // The float alignments only chose the pair; the exact score is recomputed before keeping it.
  std::vector<Vec3> trial = directions;
  trial[best_k1] = ctx.directions[best_a];
  trial[best_k2] = ctx.directions[best_b];
  SampleService trial_service = service;
  for (size_t i = 0; i < w; ++i) {
    trial_service.served[best_k1][i] = ctx.maps[ctx.reachable[i]].Accessible(static_cast<int>(best_a));
    trial_service.served[best_k2][i] = ctx.maps[ctx.reachable[i]].Accessible(static_cast<int>(best_b));
  }
  const plan_internal::SampleScore score = ScoreSamples(ctx, trial, trial_service);
  if (!(score.quality > current.quality * (1 + 1e-12) && score.covered >= current.covered)) return false;
  directions = std::move(trial);
  service = std::move(trial_service);
  return true;
}

Vec3 Tilt(const Vec3& d, double angle, double azimuth) {
  const Vec3 u = AnyOrthogonal(d);
  const Vec3 v = Cross(d, u);
  const Vec3 t = u * std::cos(azimuth) + v * std::sin(azimuth);
  return Normalized(d * std::cos(angle) + t * std::sin(angle));
}

// Pattern search on the sphere: tilt one direction at a time by 4, 2, 1, 0.5 degrees in six
// azimuths and keep the best of the six when the sample-level Q rises and the served sample weight
// does not fall. The six candidates are cast together, so each sample's start ball is checked
// once per batch rather than once per candidate. The caller re-checks the final answer exactly
// on the faces.
absl::Status RefineDirections(PlanContext& ctx, std::vector<Vec3>& directions, SampleService& service,
                              const StopToken& stop, StageClock& clock) {
  constexpr double kPi = 3.14159265358979323846;
  constexpr double kDeg = kPi / 180.0;
  constexpr int kAzimuths = 6;
  constexpr int kMaxTrials = 48;
  plan_internal::SampleScore best = ScoreSamples(ctx, directions, service);
  int trials = 0;
  const double steps[] = {4 * kDeg, 2 * kDeg, 1 * kDeg, 0.5 * kDeg};
  for (size_t step = 0; step < 4 && trials < kMaxTrials; ++step) {
    bool improved = true;
    while (improved && trials < kMaxTrials) {
      improved = false;
      for (size_t k = 0; k < directions.size() && trials < kMaxTrials; ++k) {
        std::vector<Vec3> candidates;
        for (int a = 0; a < kAzimuths; ++a) candidates.push_back(Tilt(directions[k], steps[step], a * kPi / 3));
        trials += kAzimuths;
        SP_ASSIGN_OR_RETURN(std::vector<std::vector<uint8_t>> served, ServeSamples(ctx, candidates, stop));
        int pick = -1;
        for (int a = 0; a < kAzimuths; ++a) {
          std::vector<Vec3> trial_dirs = directions;
          trial_dirs[k] = candidates[a];
          std::swap(service.served[k], served[a]);
          const plan_internal::SampleScore score = ScoreSamples(ctx, trial_dirs, service);
          std::swap(service.served[k], served[a]);
          if (score.quality > best.quality * (1 + 1e-12) && score.covered >= best.covered) {
            best = score;
            pick = a;
          }
        }
        if (pick >= 0) {
          directions[k] = candidates[pick];
          service.served[k] = std::move(served[pick]);
          improved = true;
        }
      }
      clock.Report(std::min(1.0, trials / static_cast<double>(kMaxTrials)));
    }
  }
  return absl::OkStatus();
}

void FillSetups(const LoadedMesh& loaded, const FaceFrame& faces, const PlanOptions& options,
                const std::vector<Vec3>& directions, SetupPlan& plan) {
  const size_t nf = faces.areas.size();
  plan.setups.assign(directions.size(), Setup{});
  std::vector<double> angle_sum(directions.size(), 0.0);
  if (options.stepover > 0) plan.face_scallop_height.assign(nf, 0.0);
  for (size_t f = 0; f < nf; ++f) {
    const int32_t s = plan.face_setup[f];
    if (s < 0) continue;
    Setup& setup = plan.setups[s];
    const double cos_theta = std::clamp(Dot(directions[s], faces.normals[f]), -1.0, 1.0);
    const double angle = std::acos(cos_theta);
    ++setup.face_count;
    setup.area += faces.areas[f];
    angle_sum[s] += faces.areas[f] * angle;
    setup.max_angle = std::max(setup.max_angle, angle);
    if (options.stepover > 0) {
      const double h = ScallopHeight(options.tool.radius, options.stepover, cos_theta);
      plan.face_scallop_height[f] = h;
      setup.max_scallop_height = std::max(setup.max_scallop_height, h);
    }
  }
  std::vector<std::vector<Patch>> patches =
      SetupPatches(loaded.mesh, faces.areas, plan.face_setup, static_cast<int32_t>(directions.size()));
  for (size_t s = 0; s < directions.size(); ++s) {
    Setup& setup = plan.setups[s];
    setup.direction = directions[s];
    setup.rotation = RotationToPlusZ(directions[s]);
    setup.quaternion = QuaternionFromRotation(setup.rotation);
    setup.mean_angle = setup.area > 0 ? angle_sum[s] / setup.area : 0.0;
    setup.patches = std::move(patches[s]);
  }
}

}  // namespace

absl::Status ValidatePlanOptions(const PlanOptions& o, const LoadedMesh& mesh) {
  const double diagonal = mesh.report.bbox_diagonal;
  auto bad = [](const std::string& field, const std::string& why) {
    return absl::InvalidArgumentError(absl::StrCat(field, ": ", why));
  };
  if (!std::isfinite(o.tool.radius) || o.tool.radius < 0) return bad("tool.radius", "must be a finite number >= 0");
  if (o.tool.radius > kMaxToolRadiusPerDiagonal * diagonal) {
    return bad("tool.radius", absl::StrCat(o.tool.radius, " is more than ", kMaxToolRadiusPerDiagonal,
                                           " times the part's bounding-box diagonal (", diagonal, ")"));
  }
  if (!std::isfinite(o.tool.length) || o.tool.length < 0)
    return bad("tool.length", "must be a finite number >= 0 (0 = unlimited)");
  if (!std::isfinite(o.tool.holder_radius) || o.tool.holder_radius < 0)
    return bad("tool.holder_radius", "must be a finite number >= 0");
  if (o.tool.holder_radius > 0 && o.tool.length == 0)
    return bad("tool.holder_radius", "needs tool.length > 0 (the holder starts at the end of the tool)");
  if (o.setups < 1 || o.setups > kMaxSetups)
    return bad("setups", absl::StrCat(o.setups, " is outside 1..", kMaxSetups));
  if (o.clusters < 0 || o.clusters > kMaxClusters)
    return bad("clusters", absl::StrCat(o.clusters, " is outside 0..", kMaxClusters, " (0 = default)"));
  if (o.directions != 0 && (o.directions < kMinDirections || o.directions > kMaxDirections)) {
    return bad("directions",
               absl::StrCat(o.directions, " is outside ", kMinDirections, "..", kMaxDirections, " (0 = default)"));
  }
  if (o.samples < 0 || o.samples > kMaxSamples)
    return bad("samples", absl::StrCat(o.samples, " is outside 0..", kMaxSamples, " (0 = auto)"));
  if (!std::isfinite(o.stepover) || o.stepover < 0) return bad("stepover", "must be a finite number >= 0");
  if (o.stepover > 0 && o.tool.radius == 0) return bad("stepover", "a scallop height needs tool.radius > 0");
  if (mesh.report.face_count == 0) return absl::InvalidArgumentError("mesh: no faces");
  const auto valid = ValidFaceMask(mesh.report);
  if (std::none_of(valid.begin(), valid.end(), [](bool v) { return v; })) {
    return absl::InvalidArgumentError("mesh: every face is degenerate or a duplicate");
  }
  return absl::OkStatus();
}

absl::StatusOr<SetupPlan> PlanSetups(const LoadedMesh& loaded, const PlanOptions& options, const StopToken& stop,
                                     Progress* progress) {
  SP_RETURN_IF_ERROR(ValidatePlanOptions(options, loaded));
  SP_RETURN_IF_ERROR(stop.Check());
  SetupPlan plan;
  StageClock clock(&plan.stats, progress);
  PlanContext ctx;
  const std::vector<bool> valid = ValidFaceMask(loaded.report);
  const int direction_count = EffectiveDirections(options);

  clock.Begin("sample");
  ctx.faces = MakeFaceFrame(loaded.mesh, valid);
  const int64_t valid_faces = std::count(valid.begin(), valid.end(), true);
  SamplingOptions sampling;
  sampling.seed = options.seed;
  sampling.samples = options.samples > 0 ? options.samples : (valid_faces > kAutoSampleLimit ? kAutoSampleLimit : 0);
  SP_ASSIGN_OR_RETURN(ctx.samples, SampleSurface(loaded.mesh, valid, sampling, stop));
  clock.End();

  clock.Begin("scene");
  SP_ASSIGN_OR_RETURN(ctx.oracle, AccessibilityOracle::Build(loaded.mesh, options.tool, {}, stop));
  clock.End();

  clock.Begin("visibility");
  const DirectionSet directions(direction_count, 6);
  SP_RETURN_IF_ERROR(ComputeCones(ctx, directions, direction_count, clock, stop));
  clock.End();

  plan.face_setup.assign(loaded.mesh.faces.size(), kUnassignedFace);
  plan.stats.faces = static_cast<int64_t>(loaded.mesh.faces.size());
  plan.stats.valid_faces = valid_faces;
  plan.stats.samples = ctx.samples.size();
  plan.stats.directions = direction_count;
  for (size_t f = 0; f < valid.size(); ++f) {
    if (valid[f]) plan.total_area += ctx.faces.areas[f];
  }

  std::vector<Vec3> chosen;
  SampleService service;
  if (!ctx.reachable.empty()) {
    clock.Begin("mhp");
    SP_ASSIGN_OR_RETURN(TwoSetups top, SolveTwoSetups(ctx, ctx.reachable, options, stop));
    plan.objective = top.objective;
    plan.mhp_feasible = top.feasible;
    plan.mhp_note = top.note;
    plan.clusters = top.clusters;
    plan.stats.clusters = static_cast<int64_t>(top.clusters.size());
    chosen = {top.directions[0], top.directions[1]};
    SP_ASSIGN_OR_RETURN(service.served, ServeSamples(ctx, chosen, stop));
    if (options.setups == 1) {
      // One setup: keep the MHP direction that serves the samples better on its own.
      const double q0 = ScoreSamples(ctx, {chosen[0]}, {{service.served[0]}}).quality;
      const double q1 = ScoreSamples(ctx, {chosen[1]}, {{service.served[1]}}).quality;
      const int keep = q1 > q0 ? 1 : 0;
      for (auto& c : plan.clusters) c.setup = c.setup == keep ? 0 : -1;
      chosen = {chosen[keep]};
      service.served = {service.served[keep]};
      plan.objective = 0;
      for (const auto& c : plan.clusters) {
        if (c.setup == 0) plan.objective += c.weight * Dot(chosen[0], c.normal);
      }
    }
    clock.End();

    if (options.setups > 2) {
      clock.Begin("more_setups");
      while (static_cast<int>(chosen.size()) < options.setups) {
        const std::vector<int32_t> region = WorstServedSamples(ctx, chosen, service);
        if (region.empty()) break;
        SP_ASSIGN_OR_RETURN(TwoSetups more, SolveTwoSetups(ctx, region, options, stop));
        SP_ASSIGN_OR_RETURN(std::vector<std::vector<uint8_t>> served,
                            ServeSamples(ctx, std::vector<Vec3>{more.directions[0], more.directions[1]}, stop));
        const int room = options.setups - static_cast<int>(chosen.size());
        if (room >= 2) {
          for (int side = 0; side < 2; ++side) {
            chosen.push_back(more.directions[side]);
            service.served.push_back(std::move(served[side]));
          }
        } else {
          // One slot left: the side that raises the sample-level Q more.
          double best_q = -1;
          int best_side = 0;
          for (int side = 0; side < 2; ++side) {
            auto dirs = chosen;
            dirs.push_back(more.directions[side]);
            SampleService trial = service;
            trial.served.push_back(served[side]);
            const double q = ScoreSamples(ctx, dirs, trial).quality;
            if (q > best_q) {
              best_q = q;
              best_side = side;
            }
          }
          chosen.push_back(more.directions[best_side]);
          service.served.push_back(std::move(served[best_side]));
        }
        clock.Report(static_cast<double>(chosen.size()) / options.setups);
      }
      clock.End();
    }
  } else {
    plan.mhp_feasible = false;
    plan.mhp_note = "no sample is accessible from any sampled direction with this tool";
  }

  // Unrefined answer, exactly on the faces.
  // The refinement works on the samples only; its directions are known before any face is
  // checked, so the exact face rows of the unrefined and the refined directions are traced in one
  // pass (one start check per face) and both answers are assigned from them.
  std::vector<Vec3> refined = chosen;
  if (options.refine && !chosen.empty()) {
    clock.Begin("refine");
    SwapWithSampledDirections(ctx, refined, service);
    if (SwapPairsWithSampledDirections(ctx, refined, service)) SwapWithSampledDirections(ctx, refined, service);
    SP_RETURN_IF_ERROR(RefineDirections(ctx, refined, service, stop, clock));
    clock.End();
  }

  clock.Begin("assign");
  FaceAssignment unrefined;
  FaceAssignment final_assignment;
  std::vector<Vec3> final_directions = chosen;
  if (!chosen.empty()) {
    FaceRowCache face_rows;
    std::vector<Vec3> all = chosen;
    for (const Vec3& d : refined) {
      if (std::find(all.begin(), all.end(), d) == all.end()) all.push_back(d);
    }
    SP_RETURN_IF_ERROR(FillFaceRows(ctx.faces, *ctx.oracle, all, stop, &face_rows, &ctx.rays));
    SP_ASSIGN_OR_RETURN(unrefined, AssignFaces(ctx.faces, *ctx.oracle, chosen, stop, &face_rows));
    final_assignment = unrefined;
    if (refined != chosen) {
      SP_ASSIGN_OR_RETURN(FaceAssignment candidate, AssignFaces(ctx.faces, *ctx.oracle, refined, stop, &face_rows));
      // Keep the refinement only if the exact face-level answer is better and covers no less.
      if (candidate.served_quality > unrefined.served_quality && candidate.assigned_area >= unrefined.assigned_area) {
        final_assignment = std::move(candidate);
        final_directions = refined;
      }
    }
  } else {
    unrefined.face_setup = plan.face_setup;
    for (size_t f = 0; f < valid.size(); ++f) {
      if (!valid[f]) unrefined.face_setup[f] = kInvalidFace;
    }
    final_assignment = unrefined;
  }
  clock.End();
  plan.unrefined_directions = chosen;
  plan.unrefined_served_quality = unrefined.served_quality;
  plan.unrefined_coverage = plan.total_area > 0 ? unrefined.assigned_area / plan.total_area : 0.0;

  clock.Begin("report");
  plan.face_setup = final_assignment.face_setup;
  plan.served_quality = final_assignment.served_quality;
  plan.assigned_area = final_assignment.assigned_area;
  plan.coverage = plan.total_area > 0 ? plan.assigned_area / plan.total_area : 0.0;
  // Unassigned faces: reachable from some sampled direction (just not the chosen ones), or from
  // none: only these need their whole visibility map.
  std::vector<int32_t> unassigned;
  for (size_t f = 0; f < plan.face_setup.size(); ++f) {
    if (plan.face_setup[f] == kUnassignedFace) unassigned.push_back(static_cast<int32_t>(f));
  }
  SP_ASSIGN_OR_RETURN(std::vector<uint8_t> reachable,
                      ReachableFromAny(ctx.faces, *ctx.oracle, unassigned, directions.directions(), stop, &ctx.rays));
  for (size_t i = 0; i < unassigned.size(); ++i) {
    if (reachable[i]) continue;
    plan.unreachable_faces.push_back(unassigned[i]);
    plan.unreachable_area += ctx.faces.areas[unassigned[i]];
  }
  // FillSetups takes no token: the report stage polls before and after it.
  SP_RETURN_IF_ERROR(stop.Check());
  FillSetups(loaded, ctx.faces, options, final_directions, plan);
  SP_RETURN_IF_ERROR(stop.Check());
  plan.stats.rays = ctx.rays;
  clock.End();
  return plan;
}

}  // namespace sp
