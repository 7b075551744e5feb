#include "bench/plan/face_reach_table.h"

#include <algorithm>
#include <cstring>
#include <unordered_map>

#include "absl/strings/str_cat.h"
#include "core/common/status_macros.h"
#include "core/visibility/face_access.h"

namespace sp::reference {
namespace {

uint64_t HashColumn(const float* column, size_t k) {
  uint64_t h = 1469598103934665603ull;  // FNV-1a over the bytes
  const auto* bytes = reinterpret_cast<const unsigned char*>(column);
  for (size_t i = 0; i < k * sizeof(float); ++i) h = (h ^ bytes[i]) * 1099511628211ull;
  return h;
}

}  // namespace

absl::StatusOr<FaceReachTable> BuildFaceReachTable(const AccessibilityOracle& oracle, const TriangleMesh& mesh,
                                                   const std::vector<bool>& valid, const std::vector<Vec3>& directions,
                                                   int64_t chunk_faces) {
  if (directions.empty()) return absl::InvalidArgumentError("no directions to score");
  if (!valid.empty() && valid.size() != mesh.faces.size()) {
    return absl::InvalidArgumentError(absl::StrCat(valid.size(), " face flags for ", mesh.faces.size(), " faces"));
  }
  FaceReachTable table;
  const size_t k_count = directions.size();
  for (const Vec3& d : directions) table.directions.push_back(Normalized(d));
  std::vector<int32_t> faces;
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    if (valid.empty() || valid[f]) faces.push_back(static_cast<int32_t>(f));
  }
  table.faces = static_cast<int64_t>(faces.size());
  // Merged columns, group-major while building (columns[u * K + k]), transposed at the end.
  std::vector<float> columns;
  std::unordered_map<uint64_t, std::vector<int32_t>> buckets;
  std::vector<float> column(k_count);
  const size_t chunk = static_cast<size_t>(std::max<int64_t>(1, chunk_faces));
  for (size_t begin = 0; begin < faces.size(); begin += chunk) {
    const size_t end = std::min(faces.size(), begin + chunk);
    std::vector<Vec3> points, normals;
    for (size_t i = begin; i < end; ++i) {
      points.push_back(FaceCentroid(mesh, faces[i]));
      normals.push_back(FaceNormal(mesh, faces[i]));  // zero for a degenerate face: never reached
    }
    SP_ASSIGN_OR_RETURN(const auto rows, PointAccessibility(oracle, points, normals, table.directions));
    for (size_t i = 0; i < points.size(); ++i) {
      const double area = FaceArea(mesh, faces[begin + i]);
      table.total_area += area;
      bool reached = false;
      for (size_t k = 0; k < k_count; ++k) {
        column[k] = rows[k][i] ? static_cast<float>(std::max(0.0, Dot(table.directions[k], normals[i]))) : kUnreached;
        reached |= rows[k][i] != 0;
      }
      if (reached) table.reachable_area += area;
      std::vector<int32_t>& bucket = buckets[HashColumn(column.data(), k_count)];
      int32_t group = -1;
      for (int32_t u : bucket) {
        if (std::memcmp(&columns[static_cast<size_t>(u) * k_count], column.data(), k_count * sizeof(float)) == 0) {
          group = u;
          break;
        }
      }
      if (group < 0) {
        group = static_cast<int32_t>(table.area.size());
        bucket.push_back(group);
        columns.insert(columns.end(), column.begin(), column.end());
        table.area.push_back(0.0);
      }
      table.area[group] += area;
    }
  }
  const size_t groups = table.area.size();
  table.score.assign(k_count, std::vector<float>(groups));
  for (size_t u = 0; u < groups; ++u) {
    for (size_t k = 0; k < k_count; ++k) table.score[k][u] = columns[u * k_count + k];
  }
  return table;
}

Score ScoreSet(const FaceReachTable& table, const std::vector<int>& set) {
  Score s;
  for (size_t u = 0; u < table.area.size(); ++u) {
    float best = kUnreached;
    for (int k : set) best = std::max(best, table.score[k][u]);
    if (best == kUnreached) continue;
    s.coverage_area += table.area[u];
    s.q += table.area[u] * best;
  }
  return s;
}

}  // namespace sp::reference
