#include "core/visibility/visibility_cone.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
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

}  // namespace

namespace visibility_internal {

DirectionColumns::DirectionColumns(const std::vector<Vec3>& directions) { Assign(directions); }

void DirectionColumns::Assign(const std::vector<Vec3>& directions) {
  x.resize(directions.size());
  y.resize(directions.size());
  z.resize(directions.size());
  for (size_t i = 0; i < directions.size(); ++i) {
    x[i] = directions[i].x;
    y[i] = directions[i].y;
    z[i] = directions[i].z;
  }
}

// Two lanes of doubles (GCC and Clang vector extensions; SSE2 on x86-64). Each lane computes
// Dot(h, d) = h.x d.x + h.y d.y + h.z d.z in that order, as Dot does, so every comparison sees
// the same double as the scalar code would.
using Lanes = double __attribute__((vector_size(16)));
using LaneMask = int64_t __attribute__((vector_size(16)));

inline Lanes LoadLanes(const double* p) {
  Lanes v;
  std::memcpy(&v, p, sizeof(v));
  return v;
}

int64_t CountInside(const Vec3& h, const DirectionColumns& d) {
  const size_t count = d.size();
  const double* x = d.x.data();
  const double* y = d.y.data();
  const double* z = d.z.data();
  const Lanes hx = {h.x, h.x}, hy = {h.y, h.y}, hz = {h.z, h.z}, zero = {0.0, 0.0};
  LaneMask lanes = {0, 0};
  size_t i = 0;
  for (; i + 2 <= count; i += 2) {
    const Lanes dot = hx * LoadLanes(x + i) + hy * LoadLanes(y + i) + hz * LoadLanes(z + i);
    lanes -= dot >= zero;  // -1 per lane that holds
  }
  int64_t kept = lanes[0] + lanes[1];
  for (; i < count; ++i) kept += (h.x * x[i] + h.y * y[i] + h.z * z[i]) >= 0.0;
  return kept;
}

void KeepInside(const Vec3& h, const DirectionColumns& d, size_t begin, uint8_t* inside) {
  const size_t count = d.size();
  const double* x = d.x.data();
  const double* y = d.y.data();
  const double* z = d.z.data();
  for (size_t i = begin; i < count; ++i) inside[i] &= (h.x * x[i] + h.y * y[i] + h.z * z[i]) >= 0.0;
}

int64_t CountInsideAll(const std::vector<Vec3>& cuts, const DirectionColumns& d) {
  std::vector<uint8_t> inside(d.size(), 1);
  for (const Vec3& h : cuts) KeepInside(h, d, 0, inside.data());
  int64_t kept = 0;
  for (uint8_t k : inside) kept += k;
  return kept;
}

std::vector<Vec3> GreedyCuts(const Vec3& axis, const Vec3& n, const std::vector<Vec3>& accessible,
                             const DirectionColumns& accessible_columns, const std::vector<Vec3>& blocked, bool local) {
  constexpr double kTilt = 1e-9;
  constexpr int kLocalCandidates = 4;
  std::vector<double> key(blocked.size());
  for (size_t i = 0; i < blocked.size(); ++i) key[i] = Dot(axis, blocked[i]);
  std::vector<int> order(blocked.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int x, int y) { return key[x] > key[y]; });
  // inside[k]: the k-th blocked direction in visiting order is inside every cut made so far.
  // A cut is made only at a direction still inside, and then tested against those after it:
  // the same tests as checking every cut at each direction, each made once.
  std::vector<Vec3> ordered(blocked.size());
  for (size_t k = 0; k < order.size(); ++k) ordered[k] = blocked[order[k]];
  const DirectionColumns ordered_columns(ordered);
  std::vector<uint8_t> inside(ordered.size(), 1);
  KeepInside(n, ordered_columns, 0, inside.data());
  std::vector<Vec3> cuts{n};
  std::vector<double> away;  // -Dot(accessible[k], b)
  if (local) away.resize(accessible.size());
  for (size_t k = 0; k < ordered.size(); ++k) {
    if (!inside[k]) continue;
    const Vec3& b = ordered[k];
    Vec3 best_cut = CutNormal(axis, b, kTilt);
    if (local) {
      const double* x = accessible_columns.x.data();
      const double* y = accessible_columns.y.data();
      const double* z = accessible_columns.z.data();
      for (size_t a = 0; a < accessible.size(); ++a) away[a] = -(x[a] * b.x + y[a] * b.y + z[a] * b.z);
      // The kLocalCandidates smallest (away, index) pairs in increasing order: what
      // std::partial_sort of the pairs yields (the pairs are distinct, so there are no ties).
      int nearest[kLocalCandidates];
      int m = 0;
      for (int a = 0; a < static_cast<int>(accessible.size()); ++a) {
        if (m == kLocalCandidates && !(away[a] < away[nearest[m - 1]])) continue;
        int at = m < kLocalCandidates ? m++ : m - 1;
        while (at > 0 && away[a] < away[nearest[at - 1]]) {
          nearest[at] = nearest[at - 1];
          --at;
        }
        nearest[at] = a;
      }
      int64_t best_kept = -1;
      for (int c = -1; c < m; ++c) {
        const Vec3 h = c < 0 ? best_cut : CutNormal(accessible[nearest[c]], b, kTilt);
        if (c >= 0 && !(Dot(h, axis) > 1e-9)) continue;
        const int64_t kept = CountInside(h, accessible_columns);
        if (kept > best_kept) {
          best_kept = kept;
          best_cut = h;
        }
      }
    }
    cuts.push_back(best_cut);
    KeepInside(best_cut, ordered_columns, k + 1, inside.data());
  }
  return cuts;
}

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
    accessible.reserve(dirs.size() + map.refined_directions.size());
    blocked.reserve(dirs.size() + map.refined_directions.size());
    // The cone stays in d . n >= 0: accessible directions of the grazing band below the tangent
    // plane (docs/ACCESSIBILITY.md, condition 1) are left out, neither axis nor obstacle.
    for (int i = 0; i < directions.size(); ++i) {
      if (!(Dot(dirs[i], n) >= 0.0)) continue;
      (map.Accessible(i) ? accessible : blocked).push_back(dirs[i]);
    }
    for (size_t i = 0; i < map.refined_directions.size(); ++i) {
      const Vec3& d = map.refined_directions[i];
      if (!(Dot(d, n) >= 0.0)) continue;
      (map.refined_accessible[i] ? accessible : blocked).push_back(d);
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
  const visibility_internal::DirectionColumns accessible_columns(accessible);
  std::vector<Vec3> cuts;
  int64_t best_kept = -1;
  for (const Vec3& axis : {clear_axis, normal_axis}) {
    for (bool local : {false, true}) {
      std::vector<Vec3> candidate =
          visibility_internal::GreedyCuts(axis, n, accessible, accessible_columns, blocked, local);
      const int64_t kept = visibility_internal::CountInsideAll(candidate, accessible_columns);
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
