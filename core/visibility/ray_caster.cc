#include "core/visibility/ray_caster.h"

#include <cmath>
#include <new>

#include "core/common/status_macros.h"
#include "core/visibility/embree_scene.h"

namespace sp {

using visibility_internal::EmbreeDevice;
using visibility_internal::EmbreeScene;
using visibility_internal::MakeRay;

struct RayCaster::Impl {
  EmbreeDevice device;
  std::unique_ptr<EmbreeScene> scene;
};

RayCaster::RayCaster(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
RayCaster::~RayCaster() = default;

absl::StatusOr<std::unique_ptr<RayCaster>> RayCaster::Build(const TriangleMesh& mesh) {
  SP_RETURN_IF_ERROR(visibility_internal::ValidateMesh(mesh));
  try {
    auto impl = std::make_unique<Impl>();
    SP_RETURN_IF_ERROR(impl->device.TakeError("RayCaster"));
    impl->scene = std::make_unique<EmbreeScene>(impl->device.get());
    if (!mesh.faces.empty() &&
        !visibility_internal::AttachPlainTriangles(impl->device.get(), impl->scene->get(), mesh)) {
      SP_RETURN_IF_ERROR(impl->device.TakeError("RayCaster: triangles"));
      return absl::ResourceExhaustedError("RayCaster: could not allocate the triangle buffers");
    }
    rtcCommitScene(impl->scene->get());
    SP_RETURN_IF_ERROR(impl->device.TakeError("RayCaster: commit"));
    return std::unique_ptr<RayCaster>(new RayCaster(std::move(impl)));
  } catch (const std::bad_alloc&) {
    return absl::ResourceExhaustedError("RayCaster: out of memory building the scene");
  }
}

std::optional<RayHit> RayCaster::Intersect(const Vec3& origin, const Vec3& direction, double t_near,
                                           double t_far) const {
  const Vec3 d = Normalized(direction);
  if (SquaredNorm(d) == 0.0 || !IsFinite(origin) || !(t_far >= t_near)) return std::nullopt;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rayhit;
  rayhit.ray = MakeRay(origin, d, static_cast<float>(t_near), static_cast<float>(t_far));
  rayhit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rayhit.hit.primID = RTC_INVALID_GEOMETRY_ID;
  rayhit.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->scene->get(), &context, &rayhit);
  if (rayhit.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
  return RayHit{static_cast<double>(rayhit.ray.tfar), static_cast<int32_t>(rayhit.hit.primID)};
}

bool RayCaster::Occluded(const Vec3& origin, const Vec3& direction, double t_near, double t_far) const {
  const Vec3 d = Normalized(direction);
  if (SquaredNorm(d) == 0.0 || !IsFinite(origin) || !(t_far >= t_near)) return false;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRay ray = MakeRay(origin, d, static_cast<float>(t_near), static_cast<float>(t_far));
  rtcOccluded1(impl_->scene->get(), &context, &ray);
  return ray.tfar == -std::numeric_limits<float>::infinity();  // rtcOccluded1's hit signal
}

}  // namespace sp
