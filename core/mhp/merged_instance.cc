#include "core/mhp/merged_instance.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "absl/strings/str_cat.h"
#include "core/common/status_macros.h"
#include "core/spherical/exact_predicates.h"

namespace sp {

absl::Status ValidateMhpInstance(const MhpInstance& instance) {
  const size_t m = instance.normals.size();
  if (!instance.weights.empty() && instance.weights.size() != m) {
    return absl::InvalidArgumentError(
        absl::StrCat("weights: length ", instance.weights.size(), " differs from normals length ", m));
  }
  if (!instance.duals.empty() && instance.duals.size() != m) {
    return absl::InvalidArgumentError(
        absl::StrCat("duals: length ", instance.duals.size(), " differs from normals length ", m));
  }
  for (size_t i = 0; i < m; ++i) {
    const Vec3& n = instance.normals[i];
    if (!IsFinite(n)) return absl::InvalidArgumentError(absl::StrCat("normals[", i, "]: not finite"));
    if (n.x == 0.0 && n.y == 0.0 && n.z == 0.0) {
      return absl::InvalidArgumentError(absl::StrCat("normals[", i, "]: zero vector"));
    }
    if (!IsFinite(Normalized(n)) || Norm(n) == 0.0) {
      return absl::InvalidArgumentError(absl::StrCat("normals[", i, "]: cannot be normalised"));
    }
  }
  for (size_t i = 0; i < instance.weights.size(); ++i) {
    const double w = instance.weights[i];
    if (!std::isfinite(w)) return absl::InvalidArgumentError(absl::StrCat("weights[", i, "]: not finite"));
    if (w < 0.0) return absl::InvalidArgumentError(absl::StrCat("weights[", i, "]: negative (", w, ")"));
  }
  for (size_t i = 0; i < instance.duals.size(); ++i) {
    for (size_t k = 0; k < instance.duals[i].halfspaces().size(); ++k) {
      if (!IsFinite(instance.duals[i].halfspaces()[k])) {
        return absl::InvalidArgumentError(absl::StrCat("duals[", i, "][", k, "]: not finite"));
      }
    }
  }
  return absl::OkStatus();
}

double MhpObjective(const MhpInstance& instance, const std::array<MhpSide, 2>& sides) {
  double e = 0.0;
  for (const MhpSide& side : sides) {
    for (int i : side.members) {
      const double w = instance.weights.empty() ? 1.0 : instance.weights[i];
      e += w * Dot(side.direction, Normalized(instance.normals[i]));
    }
  }
  return e;
}

namespace mhp_internal {

absl::StatusOr<MergedInstance> MergeInstance(const MhpInstance& instance) {
  SP_RETURN_IF_ERROR(ValidateMhpInstance(instance));
  MergedInstance merged;
  const int m = static_cast<int>(instance.normals.size());
  for (int i = 0; i < m; ++i) {
    const Vec3 n = Normalized(instance.normals[i]);
    const double w = instance.weights.empty() ? 1.0 : instance.weights[i];
    int found = -1;
    for (int j = 0; j < static_cast<int>(merged.dirs.size()) && found < 0; ++j) {
      if (SameDirection(merged.dirs[j], n)) found = j;
    }
    // A dual that is the hemisphere of the normal as given (the planner's relaxed duals) means
    // the convex-part dual, exactly what empty `duals` means: it becomes the hemisphere of the
    // unit vector the solvers use. (Normalising rounds, so H(normal) and H(unit) can differ by
    // an ulp; keeping the two apart would cost the separable on-circle search, docs/MHP.md.)
    const Vec3& unit = found < 0 ? n : merged.dirs[found];
    SphericalPolygon dual = instance.duals.empty() ? SphericalPolygon::Hemisphere(unit) : instance.duals[i];
    if (!instance.duals.empty() && !dual.IsEmpty() && dual.halfspaces().size() == 1) {
      // The pole is the normal: the same direction exactly, or (a caller that normalised the
      // normal but not the pole, like the instance JSON reader) normalising to the very same
      // doubles. No tolerance is involved.
      const Vec3& pole = dual.halfspaces()[0];
      if (SameDirection(pole, instance.normals[i]) || Normalized(pole) == instance.normals[i] ||
          Normalized(pole) == n) {
        dual = SphericalPolygon::Hemisphere(unit);
      }
    }
    if (found < 0) {
      merged.dirs.push_back(n);
      merged.weighted.push_back(w * n);
      merged.weight.push_back(w);
      merged.duals.push_back(dual);
      merged.members.push_back({i});
    } else {
      // Same direction: the first copy's unit vector stands for all (exactly parallel anyway).
      merged.weighted[found] += w * merged.dirs[found];
      merged.weight[found] += w;
      merged.duals[found] = merged.duals[found].Intersect(dual);
      merged.members[found].push_back(i);
    }
  }
  const int u = static_cast<int>(merged.dirs.size());
  merged.antipode.assign(u, -1);
  merged.hemisphere_dual.assign(u, false);
  for (int j = 0; j < u; ++j) {
    if (merged.duals[j].IsEmpty()) merged.any_empty_dual = true;
    // Exact: a hemisphere keeps its single pole as given (SphericalPolygon's contract).
    const std::vector<Vec3>& hs = merged.duals[j].halfspaces();
    merged.hemisphere_dual[j] = !merged.duals[j].IsEmpty() && hs.size() == 1 && SameDirection(hs[0], merged.dirs[j]);
    for (int k = j + 1; k < u; ++k) {
      if (OppositeDirection(merged.dirs[j], merged.dirs[k])) {
        merged.antipode[j] = k;
        merged.antipode[k] = j;
      }
    }
  }
  return merged;
}

void Best::Publish() {
  if (shared == nullptr) return;
  double seen = shared->load(std::memory_order_relaxed);
  while (objective > seen && !shared->compare_exchange_weak(seen, objective, std::memory_order_relaxed)) {
  }
}

bool SideOptimum(const SphericalPolygon& c, const Vec3& t, double* value, Vec3* direction) {
  const std::optional<Vec3> n = c.ClosestPoint(t);
  if (!n) return false;
  *value = Dot(t, *n);
  *direction = *n;
  return true;
}

int SideOf(const MergedInstance& merged, int a, int b, int j) {
  if (b < 0) return 0;
  return OrientationSign(merged.dirs[a], merged.dirs[b], merged.dirs[j]);
}

MhpSolution MakeSolution(const MhpInstance& instance, const MergedInstance& merged, const Best& best,
                         const MhpStats& stats) {
  MhpSolution solution;
  solution.stats = stats;
  if (!best.feasible) {
    solution.feasible = false;
    solution.reason = merged.any_empty_dual ? "some normal's dual (or the intersection of a duplicate group's "
                                              "duals) is empty"
                                            : "no great-circle split has a non-empty dual intersection on both sides";
    return solution;
  }
  solution.feasible = true;
  const int u = static_cast<int>(merged.dirs.size());
  std::vector<int> side(u, 0);
  for (int j = 0; j < u; ++j) {
    const int s = best.split.a < 0 ? 0 : SideOf(merged, best.split.a, best.split.b, j);
    side[j] = s > 0 ? 0 : 1;
  }
  for (size_t i = 0; i < best.split.on_circle.size(); ++i) {
    side[best.split.on_circle[i]] = best.split.on_side1[i] ? 0 : 1;
  }
  for (int j = 0; j < u; ++j) {
    for (int i : merged.members[j]) solution.sides[side[j]].members.push_back(i);
  }
  for (MhpSide& s : solution.sides) std::sort(s.members.begin(), s.members.end());
  solution.sides[0].direction = best.n1;
  solution.sides[1].direction = best.n2;
  if (solution.sides[0].members.empty() && solution.sides[1].members.empty()) {
    solution.sides[0].direction = {0, 0, 1};
    solution.sides[1].direction = {0, 0, -1};
  } else if (solution.sides[0].members.empty()) {
    solution.sides[0].direction = -best.n2;
  } else if (solution.sides[1].members.empty()) {
    solution.sides[1].direction = -best.n1;
  }
  solution.objective = MhpObjective(instance, solution.sides);
  return solution;
}

}  // namespace mhp_internal
}  // namespace sp
