#include "core/visibility/face_access.h"

#include "absl/strings/str_cat.h"
#include "core/common/status_macros.h"

namespace sp {

absl::StatusOr<std::vector<std::vector<uint8_t>>> FaceAccessibility(
    const AccessibilityOracle& oracle, const TriangleMesh& mesh, const std::vector<Vec3>& directions,
    const StopToken& stop) {
  for (size_t k = 0; k < directions.size(); ++k) {
    if (!IsFinite(directions[k]) || SquaredNorm(directions[k]) == 0.0) {
      return absl::InvalidArgumentError(
          absl::StrCat("direction ", k, " is zero or not finite"));
    }
  }
  const int64_t faces = static_cast<int64_t>(mesh.faces.size());
  std::vector<AccessQuery> queries(faces);
  std::vector<char> degenerate(faces, 0);
  for (int64_t f = 0; f < faces; ++f) {
    const Vec3 n = FaceNormal(mesh, static_cast<int32_t>(f));
    degenerate[f] = SquaredNorm(n) == 0.0;
    queries[f] = {FaceCentroid(mesh, static_cast<int32_t>(f)), n, Vec3{}};
  }
  std::vector<std::vector<uint8_t>> rows;
  rows.reserve(directions.size());
  for (const Vec3& d : directions) {
    for (AccessQuery& q : queries) q.direction = d;
    std::vector<uint8_t> row;
    SP_RETURN_IF_ERROR(oracle.AccessibleBatch(queries, &row, stop));
    for (int64_t f = 0; f < faces; ++f) {
      if (degenerate[f]) row[f] = 0;
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

}  // namespace sp
