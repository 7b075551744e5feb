// Surface samples: the points whose accessibility the visibility stage computes (the "structured
// points" approximating the surface F in Tang & Liu 2005, §3.1). Pipeline stage
// Mesh -> SurfaceSamples, used by core/visibility and core/plan.
//
// By default one sample per valid face at its centroid; optionally W samples distributed by area,
// each remembering its face. Every sample carries its face's outward unit normal and an area
// weight (the weighted Gaussian image of Tang & Liu 2005, §3.1, sums these weights).
#ifndef SETUP_PLANNER_CORE_SAMPLING_SURFACE_SAMPLES_H_
#define SETUP_PLANNER_CORE_SAMPLING_SURFACE_SAMPLES_H_

#include <cstdint>
#include <vector>

#include "absl/status/statusor.h"
#include "core/common/stop_token.h"
#include "core/common/vec3.h"
#include "core/mesh/triangle_mesh.h"

namespace sp {

struct SamplingOptions {
  int64_t samples = 0;  // W > 0: area-weighted random samples; 0: one per valid face at its centroid
  uint64_t seed = 1;    // seeds the area-weighted sampler; same seed, same samples
};

// Structure of arrays, all of length #S (number of samples).
struct SurfaceSamples {
  std::vector<Vec3> points;     // #S positions on the surface (mesh units)
  std::vector<Vec3> normals;    // #S outward unit normals of the sample's face
  std::vector<int32_t> faces;   // #S index of the face each sample lies on
  std::vector<double> weights;  // #S area represented by the sample (sums to the valid area)

  int64_t size() const { return static_cast<int64_t>(points.size()); }
};

// Samples the faces f with valid_faces[f] (and non-zero area; zero-area faces are skipped
// silently). `valid_faces` has #F entries, or is empty meaning "every face".
// Centroid mode: sample i of the result is the i-th valid face in index order, weight = its area.
// Weighted mode: W samples, the face chosen with probability proportional to area and the point
// uniform on it; each weight is total_area / W. Samples are ordered by face, then by draw order,
// so results are deterministic for a seed.
// Errors: InvalidArgument if valid_faces has the wrong length, a face index is out of range,
// or options.samples < 0; Cancelled/DeadlineExceeded from `stop`.
absl::StatusOr<SurfaceSamples> SampleSurface(const TriangleMesh& mesh, const std::vector<bool>& valid_faces,
                                             const SamplingOptions& options = {}, const StopToken& stop = {});

}  // namespace sp

#endif  // SETUP_PLANNER_CORE_SAMPLING_SURFACE_SAMPLES_H_
