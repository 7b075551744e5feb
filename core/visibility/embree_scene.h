// Private to core/visibility (included only here and by its tests): the Embree device with its
// error callback, and builders for the scenes of accessibility_oracle.cc and ray_caster.cc.
// Embree reports errors through the device callback instead of exceptions (rtcore_device.h:
// rtcSetDeviceErrorFunction); the callback records the first message so Build() can return it
// as an absl::Status.
#ifndef SETUP_PLANNER_CORE_VISIBILITY_EMBREE_SCENE_H_
#define SETUP_PLANNER_CORE_VISIBILITY_EMBREE_SCENE_H_

#include <embree3/rtcore.h>

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "core/common/stop_token.h"
#include "core/mesh/edge_uses.h"
#include "core/mesh/triangle_mesh.h"
#include "core/visibility/inflated_pieces.h"

namespace sp::visibility_internal {

// Owns one RTCDevice (one per oracle / ray caster: no process-wide device). Not copyable.
class EmbreeDevice {
 public:
  EmbreeDevice();
  ~EmbreeDevice();
  EmbreeDevice(const EmbreeDevice&) = delete;
  EmbreeDevice& operator=(const EmbreeDevice&) = delete;

  RTCDevice get() const { return device_; }
  // OK, or Internal with the first message Embree reported (and clears it).
  absl::Status TakeError(const std::string& what);

 private:
  static void OnError(void* user, RTCError code, const char* message);
  RTCDevice device_ = nullptr;
  std::mutex mutex_;
  std::string first_error_;
};

// RAII for a committed scene, and the owner of the data its user geometries point to (released
// after the scene: members are destroyed after the destructor's body).
class EmbreeScene {
 public:
  explicit EmbreeScene(RTCDevice device) : scene_(rtcNewScene(device)) {}
  ~EmbreeScene() {
    if (scene_ != nullptr) rtcReleaseScene(scene_);
  }
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;
  RTCScene get() const { return scene_; }

  // Keeps `pieces` alive as long as the scene; returns a stable pointer to it.
  const InflatedPieces* Keep(InflatedPieces pieces) {
    pieces_ = std::make_unique<InflatedPieces>(std::move(pieces));
    return pieces_.get();
  }
  const InflatedPieces* pieces() const { return pieces_.get(); }

 private:
  RTCScene scene_;
  std::unique_ptr<InflatedPieces> pieces_;
};

// Checks indices and coordinates: InvalidArgument naming the face or vertex (the first one, as
// in one pass); Cancelled / DeadlineExceeded from `stop`, polled between parallel ranges.
absl::Status ValidateMesh(const TriangleMesh& mesh, const StopToken& stop = {});

// How the plain triangles are built. `share_indices`: Embree reads the index buffer from
// mesh.faces (#F x 3 int32, validated) instead of a copy; the mesh must then outlive the scene.
struct PlainTriangleOptions {
  bool share_indices = false;
};

// Attaches the mesh's triangles (primID == face index; degenerate faces are kept, Embree skips
// them) to `scene`, filling the buffers in parallel ranges. Returns false if Embree could not
// allocate the buffers. Once `stop` fires the buffers are left partly filled; CommitScene with the
// same token then returns its status.
bool AttachPlainTriangles(RTCDevice device, RTCScene scene, const TriangleMesh& mesh,
                          const PlainTriangleOptions& options = {}, const StopToken& stop = {});

struct InflatedCounts {
  int64_t triangles = 0;
  int64_t capsules = 0;
  int64_t spheres = 0;  // vertices of point-like faces and vertices whose cone is not a cap
  int64_t strips = 0;
  int64_t patches = 0;
  int64_t culled_edges = 0;
  int64_t culled_vertices = 0;
};

// Commits `scene`. Embree calls the build's progress monitor (rtcore_scene.h:
// rtcSetSceneProgressMonitorFunction) from its build threads; it polls `stop`, and returning false
// cancels the build (RTC_ERROR_CANCELLED). Returns the token's status then (the scene is unusable),
// Internal for another Embree error, else OK.
absl::Status CommitScene(EmbreeDevice& device, RTCScene scene, const StopToken& stop, const std::string& what);

// Attaches the boundary pieces of the Minkowski sum of the surface with a ball of `radius` > 0
// (inflated_pieces.h): the faces offset by +radius * n (and by -radius * n when `two_sided`),
// native capsules (round linear curve segments, flags 0 so each is an independent capsule whose
// spherical ends are the vertex balls), native sphere points, and the strips and patches as one
// user geometry of piece groups (a primitive per PieceGroup; a closest hit's u is 0 for a strip,
// 1 for a patch) whose data `scene` keeps. With `full_capsules`, one capsule per unique edge instead
// of strips and patches (the earlier construction). `extent` is the oracle's E; `uses` is
// SortedEdgeUses(mesh). Does not commit. ResourceExhausted if Embree could not allocate a buffer
// (Internal with Embree's message if it reported one); Cancelled / DeadlineExceeded from `stop`.
absl::Status AttachInflated(EmbreeDevice& device, EmbreeScene* scene, const TriangleMesh& mesh,
                            const std::vector<EdgeUse>& uses, double radius, double extent, bool two_sided,
                            bool full_capsules, const StopToken& stop, InflatedCounts* counts);

// True if every undirected edge has exactly two faces that traverse it in opposite directions and
// no face repeats a vertex. `uses` is SortedEdgeUses(mesh). Once `stop` fires (polled between
// parallel ranges) the answer is meaningless: callers check the token after the call.
bool IsClosedConsistent(const TriangleMesh& mesh, const std::vector<EdgeUse>& uses, const StopToken& stop = {});

inline RTCRay MakeRay(const Vec3& origin, const Vec3& direction, float tnear, float tfar) {
  RTCRay ray;
  ray.org_x = static_cast<float>(origin.x);
  ray.org_y = static_cast<float>(origin.y);
  ray.org_z = static_cast<float>(origin.z);
  ray.tnear = tnear;
  ray.dir_x = static_cast<float>(direction.x);
  ray.dir_y = static_cast<float>(direction.y);
  ray.dir_z = static_cast<float>(direction.z);
  ray.time = 0.0f;
  ray.tfar = tfar;
  ray.mask = 0xFFFFFFFFu;  // RAY_MASK is compiled into Debian's Embree: 0 would hit nothing
  ray.id = 0;
  ray.flags = 0;
  return ray;
}

}  // namespace sp::visibility_internal

#endif  // SETUP_PLANNER_CORE_VISIBILITY_EMBREE_SCENE_H_
