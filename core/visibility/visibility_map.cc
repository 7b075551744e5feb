#include "core/visibility/visibility_map.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <atomic>

#include "absl/strings/str_cat.h"
#include "core/common/parallel_for.h"
#include "core/common/status_macros.h"
#include "core/sampling/sphere_directions.h"

namespace sp {

DirectionSet::DirectionSet(int count, int neighbours)
    : directions_(SphereDirections(count)), neighbours_(NearestDirections(directions_, neighbours)) {}

int64_t VisibilityMap::AccessibleCount() const {
  int64_t count = 0;
  for (uint64_t w : bits) count += __builtin_popcountll(w);
  for (uint8_t a : refined_accessible) count += a;
  return count;
}

absl::Status ValidateVisibilityMapOptions(const VisibilityMapOptions& options) {
  if (options.directions < 1 || options.directions > (1 << 20)) {
    return absl::InvalidArgumentError(
        absl::StrCat("VisibilityMapOptions.directions is ", options.directions, "; expected 1..1048576"));
  }
  if (options.refine_levels < 0 || options.refine_levels > 16) {
    return absl::InvalidArgumentError(
        absl::StrCat("VisibilityMapOptions.refine_levels is ", options.refine_levels, "; expected 0..16"));
  }
  if (options.refine_neighbours < 1 || options.refine_neighbours > 32) {
    return absl::InvalidArgumentError(
        absl::StrCat("VisibilityMapOptions.refine_neighbours is ", options.refine_neighbours, "; expected 1..32"));
  }
  return absl::OkStatus();
}

VisibilityMap ComputeVisibilityMap(const AccessibilityOracle& oracle, const Vec3& point, const Vec3& normal,
                                   const DirectionSet& directions, const VisibilityMapOptions& options) {
  const int count = directions.size();
  const Vec3 n = Normalized(normal);
  VisibilityMap map;
  map.bits.assign((count + 63) / 64, 0);
  std::vector<uint8_t> accessible(count, 0);
  map.start_clear =
      oracle.StartClearAndAccessibleDirections(point, n, directions.directions().data(), count, accessible.data());
  if (!map.start_clear) return map;
  for (int i = 0; i < count; ++i) {
    if (accessible[i]) map.bits[i >> 6] |= uint64_t{1} << (i & 63);
  }
  if (options.refine_levels <= 0) return map;

  // Bisection on every (accessible, blocked) neighbour pair; pairs blocked only by d . n < 0
  // are skipped because cones take that boundary exactly from Hemisphere(n).
  struct Pair {
    Vec3 in;   // accessible end
    Vec3 out;  // blocked end
  };
  std::vector<Pair> pairs;
  const auto& dirs = directions.directions();
  for (int i = 0; i < count; ++i) {
    if (!accessible[i]) continue;
    const auto& nb = directions.neighbours()[i];
    const int k = std::min<int>(options.refine_neighbours, static_cast<int>(nb.size()));
    for (int m = 0; m < k; ++m) {
      const int j = nb[m];
      if (accessible[j] || Dot(dirs[j], n) < 0.0) continue;
      pairs.push_back({dirs[i], dirs[j]});
    }
  }
  std::vector<Vec3> mids(pairs.size());
  std::vector<uint8_t> result(pairs.size());
  for (int level = 0; level < options.refine_levels && !pairs.empty(); ++level) {
    for (size_t p = 0; p < pairs.size(); ++p) mids[p] = Normalized(pairs[p].in + pairs[p].out);
    oracle.AccessibleDirections(point, n, mids.data(), static_cast<int64_t>(pairs.size()), result.data());
    for (size_t p = 0; p < pairs.size(); ++p) {
      map.refined_directions.push_back(mids[p]);
      map.refined_accessible.push_back(result[p]);
      (result[p] ? pairs[p].in : pairs[p].out) = mids[p];
    }
  }
  return map;
}

absl::StatusOr<std::vector<VisibilityMap>> ComputeVisibilityMaps(const AccessibilityOracle& oracle,
                                                                 const SurfaceSamples& samples,
                                                                 const DirectionSet& directions,
                                                                 const VisibilityMapOptions& options,
                                                                 const StopToken& stop) {
  SP_RETURN_IF_ERROR(ValidateVisibilityMapOptions(options));
  if (directions.size() != options.directions) {
    return absl::InvalidArgumentError(absl::StrCat("the DirectionSet has ", directions.size(),
                                                   " directions but VisibilityMapOptions.directions is ",
                                                   options.directions));
  }
  std::vector<VisibilityMap> maps(samples.points.size());
  SP_RETURN_IF_ERROR(ParallelForChunks(maps.size(), 16, stop, [&](size_t begin, size_t end) {
    for (size_t s = begin; s != end; ++s) {
      maps[s] = ComputeVisibilityMap(oracle, samples.points[s], samples.normals[s], directions, options);
    }
  }));
  return maps;
}

}  // namespace sp
