#include "core/plan/face_assignment.h"

#include <algorithm>
#include <atomic>
#include <utility>

#include "core/common/parallel_for.h"
#include "core/common/status_macros.h"
#include "core/plan/setup_plan.h"
#include "core/visibility/face_access.h"

namespace sp {
FaceFrame MakeFaceFrame(const TriangleMesh& mesh, const std::vector<bool>& valid) {
  FaceFrame frame;
  const size_t nf = mesh.faces.size();
  frame.centroids.resize(nf);
  frame.normals.resize(nf);
  frame.areas.assign(nf, 0.0);
  frame.valid = valid;
  // Each face is written by one chunk (the token never fires: the caller polls around it).
  (void)ParallelForChunks(nf, 16384, StopToken(), [&](size_t begin, size_t end) {
    for (size_t f = begin; f < end; ++f) {
      const int32_t i = static_cast<int32_t>(f);
      frame.centroids[f] = FaceCentroid(mesh, i);
      if (!valid[f]) continue;
      frame.normals[f] = FaceNormal(mesh, i);
      frame.areas[f] = FaceArea(mesh, i);
    }
  });
  return frame;
}

absl::Status FillFaceRows(const FaceFrame& faces, const AccessibilityOracle& oracle,
                          const std::vector<Vec3>& directions, const StopToken& stop, FaceRowCache* cache,
                          int64_t* rays) {
  std::vector<Vec3> missing;
  for (const Vec3& d : directions) {
    if (std::find(cache->directions.begin(), cache->directions.end(), d) == cache->directions.end() &&
        std::find(missing.begin(), missing.end(), d) == missing.end()) {
      missing.push_back(d);
    }
  }
  if (missing.empty()) return absl::OkStatus();
  SP_ASSIGN_OR_RETURN(std::vector<std::vector<uint8_t>> rows,
                      PointAccessibility(oracle, faces.centroids, faces.normals, missing, stop, rays));
  for (size_t k = 0; k < missing.size(); ++k) {
    cache->directions.push_back(missing[k]);
    cache->rows.push_back(std::move(rows[k]));
  }
  return absl::OkStatus();
}

absl::StatusOr<FaceAssignment> AssignFaces(const FaceFrame& faces, const AccessibilityOracle& oracle,
                                           const std::vector<Vec3>& directions, const StopToken& stop,
                                           FaceRowCache* cache) {
  const size_t nf = faces.centroids.size();
  FaceAssignment out;
  FaceRowCache local;
  if (cache == nullptr) cache = &local;
  SP_RETURN_IF_ERROR(FillFaceRows(faces, oracle, directions, stop, cache, &out.rays));
  std::vector<const std::vector<uint8_t>*> reached;
  for (const Vec3& d : directions) {
    const size_t at = std::find(cache->directions.begin(), cache->directions.end(), d) - cache->directions.begin();
    reached.push_back(&cache->rows[at]);
  }
  out.face_setup.assign(nf, kUnassignedFace);
  for (size_t f = 0; f < nf; ++f) {
    if (!faces.valid[f]) {
      out.face_setup[f] = kInvalidFace;
      continue;
    }
    double best = -1.0;
    for (size_t k = 0; k < directions.size(); ++k) {
      const double alignment = Dot(directions[k], faces.normals[f]);
      if ((*reached[k])[f] && alignment > best) {  // ties keep the lower setup index
        best = alignment;
        out.face_setup[f] = static_cast<int32_t>(k);
      }
    }
    if (out.face_setup[f] < 0) continue;
    out.assigned_area += faces.areas[f];
    // A face reached along a grazing direction (within the tolerance below its plane) serves
    // with quality 0, not a negative amount.
    out.served_quality += faces.areas[f] * std::max(0.0, best);
  }
  return out;
}

absl::StatusOr<std::vector<uint8_t>> ReachableFromAny(const FaceFrame& faces, const AccessibilityOracle& oracle,
                                                      const std::vector<int32_t>& face_ids,
                                                      const std::vector<Vec3>& directions, const StopToken& stop,
                                                      int64_t* rays) {
  std::vector<uint8_t> reachable(face_ids.size(), 0);
  std::atomic<int64_t> cast{0};
  SP_RETURN_IF_ERROR(ParallelForChunks(face_ids.size(), 16, stop, [&](size_t begin, size_t end) {
    std::vector<std::pair<double, size_t>> order;
    std::vector<Vec3> sorted;
    std::vector<uint8_t> bits;
    int64_t local = 0;
    for (size_t i = begin; i != end; ++i) {
      const int32_t f = face_ids[i];
      // Facing directions best aligned with the normal first, in batches of 1, 8, 64, ...: a
      // reachable face usually answers on the first ray; an unreachable one still gets every
      // direction (at most four start checks instead of one).
      order.clear();
      for (size_t k = 0; k < directions.size(); ++k) {
        const double a = Dot(directions[k], faces.normals[f]);
        if (oracle.Facing(directions[k], faces.normals[f])) order.push_back({-a, k});
      }
      std::sort(order.begin(), order.end());
      sorted.clear();
      for (const auto& [a, k] : order) sorted.push_back(directions[k]);
      bits.resize(sorted.size());
      for (size_t at = 0, batch = 1; at < sorted.size() && !reachable[i]; at += batch, batch *= 8) {
        const size_t n = std::min(batch, sorted.size() - at);
        oracle.AccessibleDirections(faces.centroids[f], faces.normals[f], sorted.data() + at, static_cast<int64_t>(n),
                                    bits.data() + at);
        local += static_cast<int64_t>(n);
        for (size_t j = at; j < at + n; ++j) reachable[i] |= bits[j];
      }
    }
    cast += local;
  }));
  *rays += cast.load();
  return reachable;
}

}  // namespace sp
