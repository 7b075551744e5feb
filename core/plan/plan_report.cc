#include "core/plan/plan_report.h"

#include <algorithm>
#include <cmath>

#include "core/common/parallel_for.h"
#include "core/common/status_macros.h"
#include "core/plan/setup_geometry.h"

namespace sp::plan_internal {

absl::Status FillSetups(const LoadedMesh& loaded, const FaceFrame& faces, const PlanOptions& options,
                        const std::vector<Vec3>& directions, const std::vector<uint8_t>& frame,
                        const FaceRowCache& rows, const StopToken& stop, SetupPlan& plan) {
  const size_t nf = faces.areas.size();
  plan.setups.assign(directions.size(), Setup{});
  std::vector<double> angle_sum(directions.size(), 0.0);
  if (options.stepover > 0) plan.face_scallop_height.assign(nf, 0.0);
  // Faces exactly one setup reaches (its row, and no other direction's).
  std::vector<const std::vector<uint8_t>*> reach;
  for (const Vec3& d : directions) {
    const size_t at = std::find(rows.directions.begin(), rows.directions.end(), d) - rows.directions.begin();
    reach.push_back(at < rows.rows.size() ? &rows.rows[at] : nullptr);
  }
  // Blocks of faces: the per-face angles and the only setup reaching each face are found in
  // parallel, then added up in face order (the sums are those of one loop over the faces).
  constexpr size_t kBlock = size_t{1} << 16;
  std::vector<double> angle(std::min(nf, kBlock));
  std::vector<int32_t> only(std::min(nf, kBlock));
  for (size_t block = 0; block < nf; block += kBlock) {
    const size_t end = std::min(nf, block + kBlock);
    SP_RETURN_IF_ERROR(ParallelForChunks(end - block, 4096, stop, [&](size_t begin, size_t stop_at) {
      for (size_t f = block + begin; f < block + stop_at; ++f) {
        const int32_t s = plan.face_setup[f];
        if (s >= 0) {
          const double cos_theta = std::clamp(Dot(directions[s], faces.normals[f]), -1.0, 1.0);
          angle[f - block] = std::acos(cos_theta);
          if (options.stepover > 0) {
            plan.face_scallop_height[f] = ScallopHeight(options.tool.radius, options.stepover, cos_theta);
          }
        }
        int32_t one = -1, count = 0;
        if (faces.valid[f]) {
          for (size_t k = 0; k < directions.size(); ++k) {
            if (reach[k] != nullptr && (*reach[k])[f]) {
              one = static_cast<int32_t>(k);
              ++count;
            }
          }
        }
        only[f - block] = count == 1 ? one : -1;
      }
    }));
    for (size_t f = block; f < end; ++f) {
      const int32_t s = plan.face_setup[f];
      if (s < 0) continue;
      Setup& setup = plan.setups[s];
      ++setup.face_count;
      setup.area += faces.areas[f];
      angle_sum[s] += faces.areas[f] * angle[f - block];
      setup.max_angle = std::max(setup.max_angle, angle[f - block]);
      if (options.stepover > 0)
        setup.max_scallop_height = std::max(setup.max_scallop_height, plan.face_scallop_height[f]);
    }
    for (size_t f = block; f < end; ++f) {
      if (only[f - block] < 0) continue;
      Setup& setup = plan.setups[only[f - block]];
      ++setup.exclusive_face_count;
      setup.exclusive_area += faces.areas[f];
      setup.exclusive_faces.push_back(static_cast<int32_t>(f));
    }
  }
  SP_ASSIGN_OR_RETURN(
      std::vector<std::vector<Patch>> patches,
      SetupPatches(loaded.mesh, faces.areas, plan.face_setup, static_cast<int32_t>(directions.size()), stop));
  for (size_t s = 0; s < directions.size(); ++s) {
    Setup& setup = plan.setups[s];
    setup.direction = directions[s];
    setup.rotation = RotationToPlusZ(directions[s]);
    setup.quaternion = QuaternionFromRotation(setup.rotation);
    setup.mean_angle = setup.area > 0 ? angle_sum[s] / setup.area : 0.0;
    setup.patches = std::move(patches[s]);
    setup.axis_angle = NearestFrameAxis(plan.part_frame, directions[s], &setup.nearest_axis);
    setup.frame_direction = frame[s] != 0;
  }
  return absl::OkStatus();
}

PlanAlternative MakeAlternative(const PartFrame& part_frame, const std::vector<Vec3>& directions,
                                const std::vector<uint8_t>& frame, const FaceAssignment& assignment,
                                double total_area) {
  PlanAlternative out;
  out.directions = directions;
  for (size_t k = 0; k < directions.size(); ++k) {
    std::string name;
    out.axis_angles.push_back(NearestFrameAxis(part_frame, directions[k], &name));
    out.nearest_axes.push_back(name);
    out.frame_directions += frame[k] != 0;
  }
  out.assigned_area = assignment.assigned_area;
  out.coverage = total_area > 0 ? assignment.assigned_area / total_area : 0.0;
  out.served_quality = assignment.served_quality;
  return out;
}

}  // namespace sp::plan_internal
