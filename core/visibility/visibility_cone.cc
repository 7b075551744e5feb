#include "core/visibility/visibility_cone.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numeric>

#include "absl/strings/str_cat.h"
#include "core/common/parallel_for.h"
#include "core/common/status_macros.h"

namespace sp {
namespace {

SphericalPolygon EmptyRegion() {
  // No unit vector has all three coordinates zero.
  return SphericalPolygon::FromHalfspaces({{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}});
}

// The cut excluding b around axis a, tilted by `tilt` radians past b: h . b = -sin(tilt) < 0.
Vec3 CutNormal(const Vec3& a, const Vec3& b, double tilt) {
  Vec3 h = a - b * Dot(a, b);
  if (SquaredNorm(h) < 1e-24) h = a;  // b = -a: the hemisphere of a excludes it
  h = Normalized(h);
  return Normalized(h * std::cos(tilt) - b * std::sin(tilt));
}

bool InsideAll(const std::vector<Vec3>& cuts, const Vec3& d) {
  for (const Vec3& h : cuts) {
    if (Dot(h, d) < 0.0) return false;
  }
  return true;
}

// Hemisphere(n) plus one cut per blocked direction still inside, visited nearest to `axis`
// first. Each cut passes through b (tilted 1e-9 rad past it); it is perpendicular to the arc
// from the axis to b, or with `local` the best (most accessible directions kept) of that and
// the cuts perpendicular to the arcs from b's nearest accessible directions, which follow thin
// accessible bands (a tool tilting along a slot) instead of cutting across them.
std::vector<Vec3> GreedyCuts(const Vec3& axis, const Vec3& n, const std::vector<Vec3>& accessible,
                             const std::vector<Vec3>& blocked, bool local) {
  constexpr double kTilt = 1e-9;
  constexpr int kLocalCandidates = 4;
  std::vector<int> order(blocked.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int x, int y) { return Dot(axis, blocked[x]) > Dot(axis, blocked[y]); });
  std::vector<Vec3> cuts{n};
  std::vector<std::pair<double, int>> near;
  for (int i : order) {
    const Vec3& b = blocked[i];
    if (!InsideAll(cuts, b)) continue;
    Vec3 best_cut = CutNormal(axis, b, kTilt);
    if (local) {
      near.clear();
      for (size_t k = 0; k < accessible.size(); ++k) {
        near.emplace_back(-Dot(accessible[k], b), static_cast<int>(k));
      }
      const int m = std::min<int>(kLocalCandidates, static_cast<int>(near.size()));
      std::partial_sort(near.begin(), near.begin() + m, near.end());
      int64_t best_kept = -1;
      for (int c = -1; c < m; ++c) {
        const Vec3 h = c < 0 ? best_cut : CutNormal(accessible[near[c].second], b, kTilt);
        if (c >= 0 && !(Dot(h, axis) > 1e-9)) continue;
        int64_t kept = 0;
        for (const Vec3& d : accessible) kept += Dot(h, d) >= 0.0;
        if (kept > best_kept) {
          best_kept = kept;
          best_cut = h;
        }
      }
    }
    cuts.push_back(best_cut);
  }
  return cuts;
}

}  // namespace

namespace visibility_internal {

Vec3 ClearestAccessibleDirection(const std::vector<Vec3>& accessible, const std::vector<Vec3>& blocked, const Vec3& n) {
  double best = -1.0;
  Vec3 axis = accessible.front();
  for (const Vec3& d : accessible) {
    // The clearance min(angle to the nearest blocked direction, elevation) cannot beat `best`
    // when the elevation does not: then neither the O(#blocked) scan nor its acos is needed.
    // (A NaN elevation is not skipped, so the answer is that of the full computation.)
    const double elevation = std::asin(std::clamp(Dot(d, n), -1.0, 1.0));
    if (elevation <= best) continue;
    double nearest_cos = -1.0;
    for (const Vec3& b : blocked) nearest_cos = std::max(nearest_cos, Dot(d, b));
    const double clearance = std::min(std::acos(std::clamp(nearest_cos, -1.0, 1.0)), elevation);
    if (clearance > best) {
      best = clearance;
      axis = d;
    }
  }
  return axis;
}

}  // namespace visibility_internal

VisibilityCone FitVisibilityCone(const VisibilityMap& map, const DirectionSet& directions, const Vec3& normal) {
  VisibilityCone cone;
  const Vec3 n = Normalized(normal);
  std::vector<Vec3> accessible, blocked;
  const auto& dirs = directions.directions();
  if (map.start_clear) {
    for (int i = 0; i < directions.size(); ++i) {
      if (map.Accessible(i)) {
        accessible.push_back(dirs[i]);
      } else if (Dot(dirs[i], n) >= 0.0) {
        blocked.push_back(dirs[i]);
      }
    }
    for (size_t i = 0; i < map.refined_directions.size(); ++i) {
      const Vec3& d = map.refined_directions[i];
      if (map.refined_accessible[i]) {
        accessible.push_back(d);
      } else if (Dot(d, n) >= 0.0) {
        blocked.push_back(d);
      }
    }
  }
  if (accessible.empty() || SquaredNorm(n) == 0.0) {
    cone.region = EmptyRegion();
    cone.axis = n;
    cone.accessible_from_nowhere = true;
    return cone;
  }
  if (blocked.empty()) {
    cone.region = SphericalPolygon::Hemisphere(n);
    cone.axis = n;
    return cone;
  }

  // Candidate axes: the accessible direction with the largest angular clearance from blocked
  // directions and from d . n = 0, and the accessible direction nearest the normal (first index
  // on ties). Non-convex accessible sets (a slot open at one end) have several convex parts;
  // trying both and keeping the larger cone avoids settling for a small one.
  const Vec3 clear_axis = visibility_internal::ClearestAccessibleDirection(accessible, blocked, n);
  Vec3 normal_axis = accessible.front();
  for (const Vec3& d : accessible) {
    if (Dot(d, n) > Dot(normal_axis, n)) normal_axis = d;
  }
  std::vector<Vec3> cuts;
  int64_t best_kept = -1;
  for (const Vec3& axis : {clear_axis, normal_axis}) {
    for (bool local : {false, true}) {
      std::vector<Vec3> candidate = GreedyCuts(axis, n, accessible, blocked, local);
      int64_t kept = 0;
      for (const Vec3& d : accessible) kept += InsideAll(candidate, d);
      if (kept > best_kept) {
        best_kept = kept;
        cuts = std::move(candidate);
        cone.axis = axis;
      }
    }
    if (clear_axis == normal_axis) break;
  }
  const Vec3 axis = cone.axis;
  // Re-check with the exact predicate; rounding can only matter within ~1e-16 of a cut.
  for (double tilt = 1e-7; tilt <= 1e-3; tilt *= 100.0) {
    cone.region = SphericalPolygon::FromHalfspaces(cuts);
    bool clean = true;
    for (const Vec3& b : blocked) {
      if (cone.region.Contains(b)) {
        cuts.push_back(CutNormal(axis, b, tilt));
        clean = false;
      }
    }
    if (clean) {
      cone.cuts = static_cast<int>(cuts.size()) - 1;
      return cone;
    }
  }
  // Unreachable in practice; stay conservative rather than report a wrong cone.
  cone.region = EmptyRegion();
  cone.accessible_from_nowhere = false;
  cone.cuts = static_cast<int>(cuts.size()) - 1;
  return cone;
}

absl::StatusOr<std::vector<VisibilityCone>> FitVisibilityCones(const std::vector<VisibilityMap>& maps,
                                                               const SurfaceSamples& samples,
                                                               const DirectionSet& directions, const StopToken& stop) {
  if (static_cast<int64_t>(maps.size()) != samples.size()) {
    return absl::InvalidArgumentError(
        absl::StrCat("FitVisibilityCones: ", maps.size(), " maps for ", samples.size(), " samples"));
  }
  std::vector<VisibilityCone> cones(maps.size());
  SP_RETURN_IF_ERROR(ParallelForChunks(maps.size(), 64, stop, [&](size_t begin, size_t end) {
    for (size_t s = begin; s != end; ++s) {
      cones[s] = FitVisibilityCone(maps[s], directions, samples.normals[s]);
    }
  }));
  return cones;
}

}  // namespace sp
