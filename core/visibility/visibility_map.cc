#include "core/visibility/visibility_map.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>

#include "absl/strings/str_cat.h"
#include "core/common/parallel_for.h"
#include "core/common/status_macros.h"
#include "core/sampling/sphere_directions.h"
#include "core/visibility/spatial_order.h"

namespace sp {

DirectionSet::DirectionSet(int count, int neighbours)
    : directions_(SphereDirections(count)), neighbours_(NearestDirections(directions_, neighbours)) {
  units_.reserve(directions_.size());
  for (const Vec3& d : directions_) units_.push_back(Normalized(d));
}

DirectionSet::DirectionSet(int count, int neighbours, const Vec3& x, const Vec3& y, const Vec3& z)
    : DirectionSet(count, neighbours) {
  // Neighbours depend on angles only, which the turn keeps.
  for (size_t i = 0; i < directions_.size(); ++i) {
    const Vec3 l = directions_[i];
    directions_[i] = x * l.x + y * l.y + z * l.z;
    units_[i] = Normalized(directions_[i]);
  }
}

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

namespace {

// The bisection of ComputeVisibilityMap on a map whose base directions are set (`accessible`:
// one byte per base direction).
void RefineMap(const AccessibilityOracle& oracle, const Vec3& point, const Vec3& n, const DirectionSet& directions,
               const VisibilityMapOptions& options, const std::vector<uint8_t>& accessible, VisibilityMap* map) {
  // Bisection on every (accessible, blocked) neighbour pair; pairs whose blocked end is below
  // the tangent plane are skipped because cones take that boundary exactly from Hemisphere(n)
  // (cones stay in d . n >= 0, inside the accessible set, which reaches the grazing slope below).
  struct Pair {
    Vec3 in;   // accessible end
    Vec3 out;  // blocked end
  };
  std::vector<Pair> pairs;
  const auto& dirs = directions.directions();
  const int count = directions.size();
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
      map->refined_directions.push_back(mids[p]);
      map->refined_accessible.push_back(result[p]);
      (result[p] ? pairs[p].in : pairs[p].out) = mids[p];
    }
  }
}

// Samples per block of ComputeVisibilityMaps: the rays of one direction from a block's samples
// are traced together.
constexpr size_t kSamplesPerBlock = 32;

}  // namespace

VisibilityMap ComputeVisibilityMap(const AccessibilityOracle& oracle, const Vec3& point, const Vec3& normal,
                                   const DirectionSet& directions, const VisibilityMapOptions& options) {
  const int count = directions.size();
  const Vec3 n = Normalized(normal);
  VisibilityMap map;
  map.bits.assign((count + 63) / 64, 0);
  std::vector<uint8_t> accessible(count, 0);
  map.start_clear =
      oracle.StartClearAndAccessibleUnitDirections(point, n, directions.units().data(), count, accessible.data());
  if (!map.start_clear) return map;
  for (int i = 0; i < count; ++i) {
    if (accessible[i]) map.bits[i >> 6] |= uint64_t{1} << (i & 63);
  }
  if (options.refine_levels > 0) RefineMap(oracle, point, n, directions, options, accessible, &map);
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
  // ComputeVisibilityMap for every sample, reorganised: the samples in blocks of neighbours
  // (SpatialOrder), and in each block the rays of one direction from all its samples as one
  // stream (AccessibleAlong), which gives each ray the answer it has in the sample's own call.
  std::vector<VisibilityMap> maps(samples.points.size());
  const std::vector<int32_t> order = visibility_internal::SpatialOrder(samples.points);
  const int count = directions.size();
  const size_t blocks = (maps.size() + kSamplesPerBlock - 1) / kSamplesPerBlock;
  SP_RETURN_IF_ERROR(ParallelForChunks(blocks, 1, stop, [&](size_t begin, size_t end) {
    AccessStart starts[kSamplesPerBlock];
    AccessStart* live[kSamplesPerBlock];
    int32_t live_sample[kSamplesPerBlock];
    Vec3 live_n[kSamplesPerBlock];
    const std::vector<int64_t> call_counts(kSamplesPerBlock, count);
    uint8_t out[kSamplesPerBlock];
    std::vector<std::vector<uint8_t>> accessible(kSamplesPerBlock);
    for (size_t block = begin; block != end; ++block) {
      const size_t first = block * kSamplesPerBlock, last = std::min(maps.size(), first + kSamplesPerBlock);
      int64_t m = 0;
      for (size_t at = first; at != last; ++at) {
        const int32_t s = order[at];
        VisibilityMap& map = maps[s];
        map.bits.assign((count + 63) / 64, 0);
        // StartClearAndAccessibleUnitDirections(point, n, ...) of ComputeVisibilityMap.
        const Vec3& point = samples.points[s];
        const Vec3 n = Normalized(samples.normals[s]);
        AccessStart& start = starts[at - first];
        start = oracle.PrepareStart(point, n);
        // False for a non-finite point or normal, as in StartClearAndAccessibleUnitDirections.
        map.start_clear = oracle.StartClearForCall(start, count);
        if (!map.start_clear || !start.usable) continue;
        live[m] = &start;
        live_sample[m] = s;
        live_n[m] = n;
        if (options.refine_levels > 0) accessible[m].assign(count, 0);
        ++m;
      }
      if (m == 0) continue;
      for (int k = 0; k < count; ++k) {
        oracle.AccessibleAlong(live, call_counts.data(), m, directions.units()[k], out);
        for (int64_t i = 0; i < m; ++i) {
          if (!out[i]) continue;
          maps[live_sample[i]].bits[k >> 6] |= uint64_t{1} << (k & 63);
          if (options.refine_levels > 0) accessible[i][k] = 1;
        }
      }
      if (options.refine_levels <= 0) continue;
      for (int64_t i = 0; i < m; ++i) {
        const int32_t s = live_sample[i];
        RefineMap(oracle, samples.points[s], live_n[i], directions, options, accessible[i], &maps[s]);
      }
    }
  }));
  return maps;
}

}  // namespace sp
