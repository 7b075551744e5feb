#include "core/visibility/face_access.h"

#include <algorithm>
#include <atomic>

#include "absl/strings/str_cat.h"
#include "core/common/parallel_for.h"
#include "core/common/status_macros.h"

namespace sp {

absl::StatusOr<std::vector<std::vector<uint8_t>>> PointAccessibility(
    const AccessibilityOracle& oracle, const std::vector<Vec3>& points, const std::vector<Vec3>& normals,
    const std::vector<Vec3>& directions, const StopToken& stop, int64_t* rays, std::vector<AccessStart>* starts) {
  for (size_t k = 0; k < directions.size(); ++k) {
    if (!IsFinite(directions[k]) || SquaredNorm(directions[k]) == 0.0) {
      return absl::InvalidArgumentError(absl::StrCat("direction ", k, " is zero or not finite"));
    }
  }
  if (points.size() != normals.size()) {
    return absl::InvalidArgumentError(absl::StrCat(points.size(), " points but ", normals.size(), " normals"));
  }
  if (starts != nullptr && !starts->empty() && starts->size() != points.size()) {
    return absl::InvalidArgumentError(absl::StrCat(points.size(), " points but ", starts->size(), " kept starts"));
  }
  std::vector<Vec3> unit(directions.size()), ray_unit(directions.size());
  for (size_t k = 0; k < directions.size(); ++k) {
    unit[k] = Normalized(directions[k]);
    ray_unit[k] = Normalized(unit[k]);  // what the oracle would compute from unit[k]
  }
  const bool fill_starts = starts != nullptr && starts->empty();
  if (fill_starts) {
    starts->resize(points.size());
    SP_RETURN_IF_ERROR(ParallelForChunks(points.size(), 4096, stop, [&](size_t begin, size_t end) {
      for (size_t p = begin; p != end; ++p) (*starts)[p] = oracle.PrepareStart(points[p], normals[p]);
    }));
  }
  std::vector<std::vector<uint8_t>> rows(directions.size(), std::vector<uint8_t>(points.size(), 0));
  std::atomic<int64_t> traced{0};
  // Each point's call, AccessibleUnitDirections over its facing directions, reorganised: the
  // points in blocks of consecutive ones (the plan's samples and faces come in face order, so a
  // block's points are near each other), and in each block the rays of one direction from all
  // its points as one stream (AccessibleAlong, given each point's call size).
  constexpr size_t kPointsPerBlock = 32;
  const size_t blocks = (points.size() + kPointsPerBlock - 1) / kPointsPerBlock;
  SP_RETURN_IF_ERROR(ParallelForChunks(blocks, 8, stop, [&](size_t begin, size_t end) {
    AccessStart local_starts[kPointsPerBlock];
    AccessStart* block_starts[kPointsPerBlock];
    int64_t calls[kPointsPerBlock];
    int32_t block_points[kPointsPerBlock];
    Vec3 block_normals[kPointsPerBlock];  // unit, as the oracle compares them
    AccessStart* live[kPointsPerBlock];
    int64_t live_calls[kPointsPerBlock];
    int32_t live_points[kPointsPerBlock];
    uint8_t out[kPointsPerBlock];
    int64_t local = 0;
    for (size_t block = begin; block != end; ++block) {
      const size_t first = block * kPointsPerBlock, last = std::min(points.size(), first + kPointsPerBlock);
      int64_t m = 0;
      for (size_t at = first; at != last; ++at) {
        const int32_t p = static_cast<int32_t>(at);
        if (SquaredNorm(normals[p]) == 0.0) continue;
        const Vec3 n = Normalized(normals[p]);
        int64_t facing = 0;
        for (size_t k = 0; k < unit.size(); ++k) facing += oracle.Facing(ray_unit[k], n);
        if (facing == 0) continue;
        block_starts[m] = starts != nullptr ? &(*starts)[p]
                                            : &(local_starts[at - first] = oracle.PrepareStart(points[p], normals[p]));
        calls[m] = facing;
        block_points[m] = p;
        block_normals[m] = n;
        local += facing;
        ++m;
      }
      for (size_t k = 0; k < unit.size() && m > 0; ++k) {
        int64_t q = 0;
        for (int64_t i = 0; i < m; ++i) {
          if (!oracle.Facing(ray_unit[k], block_normals[i])) continue;
          live[q] = block_starts[i];
          live_calls[q] = calls[i];
          live_points[q] = block_points[i];
          ++q;
        }
        if (q == 0) continue;
        oracle.AccessibleAlong(live, live_calls, q, ray_unit[k], out);
        for (int64_t i = 0; i < q; ++i) rows[k][live_points[i]] = out[i];
      }
    }
    traced += local;
  }));
  if (rays != nullptr) *rays += traced.load();
  return rows;
}

absl::StatusOr<std::vector<std::vector<uint8_t>>> FaceAccessibility(const AccessibilityOracle& oracle,
                                                                    const TriangleMesh& mesh,
                                                                    const std::vector<Vec3>& directions,
                                                                    const StopToken& stop) {
  const int32_t faces = static_cast<int32_t>(mesh.faces.size());
  std::vector<Vec3> centroids(faces), normals(faces);
  for (int32_t f = 0; f < faces; ++f) {
    centroids[f] = FaceCentroid(mesh, f);
    normals[f] = FaceNormal(mesh, f);  // zero for a degenerate face: never accessible
  }
  return PointAccessibility(oracle, centroids, normals, directions, stop);
}

}  // namespace sp
