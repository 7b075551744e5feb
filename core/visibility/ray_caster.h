// Closest-hit and any-hit ray queries against the plain triangle mesh, for core/render (images
// of plans) and the benchmarks' plain-Embree baseline. Not part of the paper's method; it lives
// here because core/visibility is the only module that includes Embree.
#ifndef SETUP_PLANNER_CORE_VISIBILITY_RAY_CASTER_H_
#define SETUP_PLANNER_CORE_VISIBILITY_RAY_CASTER_H_

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>

#include "absl/status/statusor.h"
#include "core/common/vec3.h"
#include "core/mesh/triangle_mesh.h"

namespace sp {

struct RayHit {
  double t = 0.0;    // distance along the (normalised) direction, mesh units
  int32_t face = 0;  // index into mesh.faces
};

class RayCaster {
 public:
  // Errors: InvalidArgument for bad indices or non-finite coordinates (naming them); Internal
  // if Embree fails. Degenerate faces are accepted and never hit. The caster keeps no
  // reference to `mesh`.
  static absl::StatusOr<std::unique_ptr<RayCaster>> Build(const TriangleMesh& mesh);
  ~RayCaster();
  RayCaster(const RayCaster&) = delete;
  RayCaster& operator=(const RayCaster&) = delete;

  // First hit with t in [t_near, t_far] along normalize(direction), either side of a face.
  // Thread-safe (any number of concurrent queries). Computed in single precision by Embree.
  std::optional<RayHit> Intersect(const Vec3& origin, const Vec3& direction, double t_near = 0.0,
                                  double t_far = std::numeric_limits<double>::infinity()) const;
  // Whether any face is hit with t in [t_near, t_far] (rtcOccluded1). Thread-safe.
  bool Occluded(const Vec3& origin, const Vec3& direction, double t_near = 0.0,
                double t_far = std::numeric_limits<double>::infinity()) const;

  struct Impl;

 private:
  explicit RayCaster(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace sp

#endif  // SETUP_PLANNER_CORE_VISIBILITY_RAY_CASTER_H_
