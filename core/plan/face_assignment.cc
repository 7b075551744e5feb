#include "core/plan/face_assignment.h"

#include <atomic>

#include "core/common/parallel_for.h"
#include "core/common/status_macros.h"
#include "core/plan/setup_plan.h"

namespace sp {
namespace {

constexpr size_t kGrain = 256;

}  // namespace

FaceFrame MakeFaceFrame(const TriangleMesh& mesh, const std::vector<bool>& valid) {
  FaceFrame frame;
  const size_t nf = mesh.faces.size();
  frame.centroids.resize(nf);
  frame.normals.resize(nf);
  frame.areas.assign(nf, 0.0);
  frame.valid = valid;
  for (size_t f = 0; f < nf; ++f) {
    const int32_t i = static_cast<int32_t>(f);
    frame.centroids[f] = FaceCentroid(mesh, i);
    if (!valid[f]) continue;
    frame.normals[f] = FaceNormal(mesh, i);
    frame.areas[f] = FaceArea(mesh, i);
  }
  return frame;
}

absl::StatusOr<FaceAssignment> AssignFaces(const FaceFrame& faces, const AccessibilityOracle& oracle,
                                           const std::vector<Vec3>& directions, const StopToken& stop) {
  const size_t nf = faces.centroids.size();
  FaceAssignment out;
  out.face_setup.assign(nf, kUnassignedFace);
  std::atomic<int64_t> cast{0};
  SP_RETURN_IF_ERROR(ParallelForChunks(nf, kGrain, stop, [&](size_t begin, size_t end) {
    int64_t local_casts = 0;
    std::vector<Vec3> candidates;
    std::vector<int32_t> candidate_setup;
    std::vector<uint8_t> reached;
    for (size_t f = begin; f != end; ++f) {
      if (!faces.valid[f]) {
        out.face_setup[f] = kInvalidFace;
        continue;
      }
      // Only directions in the face's hemisphere can reach it; one call checks the start ball
      // once and streams the rays of all of them.
      candidates.clear();
      candidate_setup.clear();
      for (size_t k = 0; k < directions.size(); ++k) {
        if (Dot(directions[k], faces.normals[f]) >= 0.0) {
          candidates.push_back(directions[k]);
          candidate_setup.push_back(static_cast<int32_t>(k));
        }
      }
      if (candidates.empty()) continue;
      reached.resize(candidates.size());
      oracle.AccessibleDirections(faces.centroids[f], faces.normals[f], candidates.data(),
                                  static_cast<int64_t>(candidates.size()), reached.data());
      local_casts += static_cast<int64_t>(candidates.size());
      double best = -1.0;
      for (size_t i = 0; i < candidates.size(); ++i) {
        const double alignment = Dot(candidates[i], faces.normals[f]);
        if (reached[i] && alignment > best) {  // ties keep the lower setup index
          best = alignment;
          out.face_setup[f] = candidate_setup[i];
        }
      }
    }
    cast += local_casts;
  }));
  out.rays = cast.load();
  for (size_t f = 0; f < nf; ++f) {
    const int32_t s = out.face_setup[f];
    if (s < 0) continue;
    out.assigned_area += faces.areas[f];
    out.served_quality += faces.areas[f] * Dot(directions[s], faces.normals[f]);
  }
  return out;
}

absl::StatusOr<std::vector<uint8_t>> ReachableFromAny(const FaceFrame& faces,
                                                      const AccessibilityOracle& oracle,
                                                      const std::vector<int32_t>& face_ids,
                                                      const std::vector<Vec3>& directions,
                                                      const StopToken& stop, int64_t* rays) {
  std::vector<uint8_t> reachable(face_ids.size(), 0);
  std::atomic<int64_t> cast{0};
  SP_RETURN_IF_ERROR(ParallelForChunks(face_ids.size(), 16, stop, [&](size_t begin, size_t end) {
    std::vector<uint8_t> bits(directions.size());
    for (size_t i = begin; i != end; ++i) {
      const int32_t f = face_ids[i];
      oracle.AccessibleDirections(faces.centroids[f], faces.normals[f], directions.data(),
                                  static_cast<int64_t>(directions.size()), bits.data());
      cast += static_cast<int64_t>(directions.size());
      for (uint8_t b : bits) reachable[i] |= b;
    }
  }));
  *rays += cast.load();
  return reachable;
}

}  // namespace sp
