#include "core/visibility/face_access.h"

#include <atomic>

#include "absl/strings/str_cat.h"
#include "core/common/parallel_for.h"
#include "core/common/status_macros.h"

namespace sp {

absl::StatusOr<std::vector<std::vector<uint8_t>>> PointAccessibility(const AccessibilityOracle& oracle,
                                                                     const std::vector<Vec3>& points,
                                                                     const std::vector<Vec3>& normals,
                                                                     const std::vector<Vec3>& directions,
                                                                     const StopToken& stop, int64_t* rays) {
  for (size_t k = 0; k < directions.size(); ++k) {
    if (!IsFinite(directions[k]) || SquaredNorm(directions[k]) == 0.0) {
      return absl::InvalidArgumentError(absl::StrCat("direction ", k, " is zero or not finite"));
    }
  }
  if (points.size() != normals.size()) {
    return absl::InvalidArgumentError(absl::StrCat(points.size(), " points but ", normals.size(), " normals"));
  }
  std::vector<Vec3> unit(directions.size());
  for (size_t k = 0; k < directions.size(); ++k) unit[k] = Normalized(directions[k]);
  std::vector<std::vector<uint8_t>> rows(directions.size(), std::vector<uint8_t>(points.size(), 0));
  std::atomic<int64_t> traced{0};
  SP_RETURN_IF_ERROR(ParallelForChunks(points.size(), 256, stop, [&](size_t begin, size_t end) {
    std::vector<Vec3> facing;
    std::vector<size_t> index;
    std::vector<uint8_t> reached;
    int64_t local = 0;
    for (size_t p = begin; p != end; ++p) {
      if (SquaredNorm(normals[p]) == 0.0) continue;
      facing.clear();
      index.clear();
      for (size_t k = 0; k < unit.size(); ++k) {
        if (Dot(unit[k], normals[p]) >= 0.0) {
          facing.push_back(unit[k]);
          index.push_back(k);
        }
      }
      if (facing.empty()) continue;
      reached.resize(facing.size());
      oracle.AccessibleDirections(points[p], normals[p], facing.data(), static_cast<int64_t>(facing.size()),
                                  reached.data());
      local += static_cast<int64_t>(facing.size());
      for (size_t i = 0; i < facing.size(); ++i) rows[index[i]][p] = reached[i];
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
