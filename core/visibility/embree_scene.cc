#include "core/visibility/embree_scene.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

#include "absl/strings/str_cat.h"
#include "core/common/parallel_for.h"
#include "core/common/status_macros.h"

namespace sp::visibility_internal {

EmbreeDevice::EmbreeDevice() {
  // No "threads=N": in 3.13.5 it installs a process-wide tbb::global_control (NOTES-deps.md).
  device_ = rtcNewDevice(nullptr);
  if (device_ != nullptr) rtcSetDeviceErrorFunction(device_, &EmbreeDevice::OnError, this);
}

EmbreeDevice::~EmbreeDevice() {
  if (device_ != nullptr) rtcReleaseDevice(device_);
}

void EmbreeDevice::OnError(void* user, RTCError code, const char* message) {
  auto* self = static_cast<EmbreeDevice*>(user);
  std::lock_guard<std::mutex> lock(self->mutex_);
  if (self->first_error_.empty()) {
    self->first_error_ =
        absl::StrCat("Embree error ", static_cast<int>(code), ": ", message != nullptr ? message : "(no message)");
  }
}

absl::Status EmbreeDevice::TakeError(const std::string& what) {
  if (device_ == nullptr) {
    return absl::InternalError(
        absl::StrCat(what, ": rtcNewDevice failed (error ", static_cast<int>(rtcGetDeviceError(nullptr)), ")"));
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (first_error_.empty()) return absl::OkStatus();
  std::string message = std::move(first_error_);
  first_error_.clear();
  return absl::InternalError(absl::StrCat(what, ": ", message));
}

absl::Status ValidateMesh(const TriangleMesh& mesh, const StopToken& stop) {
  // In parallel ranges; each range keeps its first bad element, and the first bad range's is the
  // one reported, as in one pass: vertices first, then faces.
  constexpr size_t kPerRange = 65536;
  const int64_t vertex_count = static_cast<int64_t>(mesh.vertices.size());
  auto first_bad = [&](size_t n, auto&& bad) -> absl::StatusOr<size_t> {
    const size_t ranges = (n + kPerRange - 1) / kPerRange;
    std::vector<size_t> found(ranges, n);
    SP_RETURN_IF_ERROR(ParallelForChunks(ranges, 1, stop, [&](size_t first_range, size_t last_range) {
      for (size_t r = first_range; r < last_range; ++r) {
        const size_t end = std::min(n, (r + 1) * kPerRange);
        for (size_t i = r * kPerRange; i < end; ++i) {
          if (bad(i)) {
            found[r] = i;
            break;
          }
        }
      }
    }));
    for (size_t f : found) {
      if (f != n) return f;
    }
    return n;
  };
  SP_ASSIGN_OR_RETURN(const size_t v,
                      first_bad(mesh.vertices.size(), [&](size_t i) { return !IsFinite(mesh.vertices[i]); }));
  if (v != mesh.vertices.size()) {
    return absl::InvalidArgumentError(absl::StrCat("vertex ", v, " has a non-finite coordinate"));
  }
  // Embree indexes with 32-bit unsigned integers; TriangleMesh already uses int32 indices.
  auto bad_index = [&](int32_t i) { return i < 0 || i >= vertex_count; };
  SP_ASSIGN_OR_RETURN(const size_t f, first_bad(mesh.faces.size(), [&](size_t i) {
                        const Face& t = mesh.faces[i];
                        return bad_index(t[0]) || bad_index(t[1]) || bad_index(t[2]);
                      }));
  if (f != mesh.faces.size()) {
    for (int k = 0; k < 3; ++k) {
      const int32_t index = mesh.faces[f][k];
      if (bad_index(index)) {
        return absl::InvalidArgumentError(
            absl::StrCat("face ", f, " has vertex index ", index, " outside 0..", vertex_count - 1));
      }
    }
  }
  return absl::OkStatus();
}

bool AttachPlainTriangles(RTCDevice device, RTCScene scene, const TriangleMesh& mesh,
                          const PlainTriangleOptions& options, const StopToken& stop) {
  RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  if (geom == nullptr) return false;
  auto* vertices =
      static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                  std::max<size_t>(mesh.vertices.size(), 1)));
  uint32_t* indices = nullptr;
  if (options.share_indices) {
    static_assert(sizeof(Face) == 3 * sizeof(uint32_t), "faces are packed int32 triples");
    rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, mesh.faces.data(), 0, sizeof(Face),
                               mesh.faces.size());
  } else {
    indices = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                             3 * sizeof(uint32_t), mesh.faces.size()));
  }
  if (vertices == nullptr || (indices == nullptr && !options.share_indices)) {
    rtcReleaseGeometry(geom);
    return false;
  }
  // A stop leaves the buffers partly filled; the commit (CommitScene) then returns its status.
  ParallelForChunks(mesh.vertices.size(), 65536, stop, [&](size_t begin, size_t end) {
    for (size_t v = begin; v < end; ++v) {
      for (int k = 0; k < 3; ++k) vertices[3 * v + k] = static_cast<float>(mesh.vertices[v][k]);
    }
  }).IgnoreError();
  if (indices != nullptr) {
    ParallelForChunks(mesh.faces.size(), 65536, stop, [&](size_t begin, size_t end) {
      for (size_t f = begin; f < end; ++f) {
        for (int k = 0; k < 3; ++k) indices[3 * f + k] = static_cast<uint32_t>(mesh.faces[f][k]);
      }
    }).IgnoreError();
  }
  rtcCommitGeometry(geom);
  rtcAttachGeometry(scene, geom);
  rtcReleaseGeometry(geom);
  return true;
}

namespace {

void PutFloat4(float* out, const Vec3& p, double radius) {
  out[0] = static_cast<float>(p.x);
  out[1] = static_cast<float>(p.y);
  out[2] = static_cast<float>(p.z);
  out[3] = static_cast<float>(radius);
}

// User-geometry callbacks (rtcore_geometry.h: RTCBoundsFunction, RTCIntersectFunctionN,
// RTCOccludedFunctionN) for the groups of strips and patches (inflated_pieces.h: PieceGroup).
void GroupBoundsCallback(const RTCBoundsFunctionArguments* args) {
  const auto* pieces = static_cast<const InflatedPieces*>(args->geometryUserPtr);
  const PieceGroup& group = pieces->groups[args->primID];
  RTCBounds* b = args->bounds_o;
  b->lower_x = group.lo[0];
  b->lower_y = group.lo[1];
  b->lower_z = group.lo[2];
  b->upper_x = group.hi[0];
  b->upper_y = group.hi[1];
  b->upper_z = group.hi[2];
}

// The float ray as Embree holds it, widened to double: the roots are computed in double.
inline void ReadRay(RTCRayN* ray, unsigned int n, unsigned int i, Vec3* o, Vec3* d) {
  *o = {RTCRayN_org_x(ray, n, i), RTCRayN_org_y(ray, n, i), RTCRayN_org_z(ray, n, i)};
  *d = {RTCRayN_dir_x(ray, n, i), RTCRayN_dir_y(ray, n, i), RTCRayN_dir_z(ray, n, i)};
}

// The nearest hit of the group's pieces in [t_near, t_far] (any hit when `normal` is null).
// `kind` is 0 for a strip, 1 for a patch.
bool HitGroup(const InflatedPieces& pieces, const PieceGroup& group, const Vec3& o, const Vec3& d, double t_near,
              double t_far, double* t_hit, Vec3* normal, int* kind) {
  bool found = false;
  for (int32_t i = group.strip_begin; i < group.strip_end; ++i) {
    double t = 0.0;
    if (IntersectStrip(pieces, pieces.strips[i], o, d, t_near, t_far, &t, normal)) {
      if (normal == nullptr) return true;
      found = true;
      t_far = *t_hit = t;
      *kind = 0;
    }
  }
  Vec3 patch_normal;
  for (int32_t i = group.patch_begin; i < group.patch_end; ++i) {
    double t = 0.0;
    if (IntersectPatch(pieces, pieces.patches[i], o, d, t_near, t_far, &t, normal ? &patch_normal : nullptr)) {
      if (normal == nullptr) return true;
      found = true;
      t_far = *t_hit = t;
      *normal = patch_normal;
      *kind = 1;
    }
  }
  return found;
}

void GroupIntersectCallback(const RTCIntersectFunctionNArguments* args) {
  const auto* pieces = static_cast<const InflatedPieces*>(args->geometryUserPtr);
  const PieceGroup& group = pieces->groups[args->primID];
  const unsigned int n = args->N;
  RTCRayN* ray = RTCRayHitN_RayN(args->rayhit, n);
  RTCHitN* hit = RTCRayHitN_HitN(args->rayhit, n);
  for (unsigned int i = 0; i < n; ++i) {
    if (args->valid[i] != -1) continue;
    Vec3 o, d, normal;
    ReadRay(ray, n, i, &o, &d);
    double t = 0.0;
    int kind = 0;
    if (!HitGroup(*pieces, group, o, d, RTCRayN_tnear(ray, n, i), RTCRayN_tfar(ray, n, i), &t, &normal, &kind)) {
      continue;
    }
    RTCRayN_tfar(ray, n, i) = static_cast<float>(t);
    RTCHitN_Ng_x(hit, n, i) = static_cast<float>(normal.x);
    RTCHitN_Ng_y(hit, n, i) = static_cast<float>(normal.y);
    RTCHitN_Ng_z(hit, n, i) = static_cast<float>(normal.z);
    RTCHitN_u(hit, n, i) = static_cast<float>(kind);  // 0 strip, 1 patch (tests count both)
    RTCHitN_v(hit, n, i) = 0.0f;
    RTCHitN_primID(hit, n, i) = args->primID;
    RTCHitN_geomID(hit, n, i) = args->geomID;
    RTCHitN_instID(hit, n, i, 0) = args->context->instID[0];
  }
}

void GroupOccludedCallback(const RTCOccludedFunctionNArguments* args) {
  const auto* pieces = static_cast<const InflatedPieces*>(args->geometryUserPtr);
  const PieceGroup& group = pieces->groups[args->primID];
  const unsigned int n = args->N;
  for (unsigned int i = 0; i < n; ++i) {
    if (args->valid[i] != -1) continue;
    Vec3 o, d;
    ReadRay(args->ray, n, i, &o, &d);
    double t = 0.0;
    if (HitGroup(*pieces, group, o, d, RTCRayN_tnear(args->ray, n, i), RTCRayN_tfar(args->ray, n, i), &t, nullptr,
                 nullptr)) {
      RTCRayN_tfar(args->ray, n, i) = -std::numeric_limits<float>::infinity();
    }
  }
}

bool AttachGroups(RTCDevice device, RTCScene scene, const InflatedPieces* pieces) {
  const size_t count = pieces->groups.size();
  if (count == 0) return true;
  RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_USER);
  if (geom == nullptr) return false;
  void* data = const_cast<InflatedPieces*>(pieces);  // Embree's API takes void*; read only
  rtcSetGeometryUserPrimitiveCount(geom, static_cast<unsigned int>(count));
  rtcSetGeometryUserData(geom, data);
  rtcSetGeometryBoundsFunction(geom, &GroupBoundsCallback, data);
  rtcSetGeometryIntersectFunction(geom, &GroupIntersectCallback);
  rtcSetGeometryOccludedFunction(geom, &GroupOccludedCallback);
  rtcCommitGeometry(geom);
  rtcAttachGeometry(scene, geom);
  rtcReleaseGeometry(geom);
  return true;
}

}  // namespace

bool IsClosedConsistent(const TriangleMesh& mesh, const std::vector<EdgeUse>& uses, const StopToken& stop) {
  if (uses.empty() || uses.size() % 2 != 0) return false;
  // Each directed edge once and its reverse once: every edge group is one forward and one
  // backward use, i.e. uses come in pairs (2i, 2i + 1) of one edge, traversed both ways, and
  // no use continues a pair's edge. Checked in parallel ranges (a yes-or-no answer).
  std::atomic<bool> closed{true};
  ParallelForChunks(mesh.faces.size(), 65536, stop, [&](size_t begin, size_t end) {
    for (size_t f = begin; f < end && closed.load(std::memory_order_relaxed); ++f) {
      const Face& t = mesh.faces[f];
      if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) closed.store(false, std::memory_order_relaxed);
    }
  }).IgnoreError();  // a stop makes the answer meaningless; the caller checks the token
  ParallelForChunks(uses.size() / 2, 32768, stop, [&](size_t begin, size_t end) {
    for (size_t p = begin; p < end && closed.load(std::memory_order_relaxed); ++p) {
      const EdgeUse &a = uses[2 * p], &b = uses[2 * p + 1];
      const bool same_edge = a.lo == b.lo && a.hi == b.hi;
      const bool continues = 2 * p + 2 < uses.size() && uses[2 * p + 2].lo == a.lo && uses[2 * p + 2].hi == a.hi;
      if (!same_edge || continues || a.forward == b.forward) closed.store(false, std::memory_order_relaxed);
    }
  }).IgnoreError();
  return closed.load();
}

absl::Status CommitScene(EmbreeDevice& device, RTCScene scene, const StopToken& stop, const std::string& what) {
  SP_RETURN_IF_ERROR(stop.Check());
  rtcSetSceneProgressMonitorFunction(
      scene, [](void* token, double) { return !static_cast<const StopToken*>(token)->StopRequested(); },
      const_cast<StopToken*>(&stop));  // Embree's API takes void*; read only
  rtcCommitScene(scene);
  rtcSetSceneProgressMonitorFunction(scene, nullptr, nullptr);
  if (stop.StopRequested()) {
    device.TakeError(what).IgnoreError();  // RTC_ERROR_CANCELLED
    return stop.Check();
  }
  return device.TakeError(what);
}

namespace {

// Work units of the parallel buffer fills: polled for the stop token every few milliseconds.
constexpr size_t kFacesPerChunk = 32768;

// Fills the vertex and index buffers of the offset faces: unshared vertices, 3 per triangle, in
// face order (side 0 at +radius, then side 1 at -radius), skipping degenerate faces. `first[c]`
// is the number of live faces before chunk c.
absl::Status FillOffsetFaces(const TriangleMesh& mesh, double radius, int sides, const std::vector<size_t>& first,
                             size_t live_count, const StopToken& stop, float* vertices, uint32_t* indices) {
  const size_t chunks = first.size() - 1;
  return ParallelForChunks(chunks * sides, 1, stop, [&](size_t begin, size_t end) {
    for (size_t job = begin; job < end; ++job) {
      const int side = static_cast<int>(job / chunks);
      const size_t chunk = job % chunks;
      const double s = side == 0 ? radius : -radius;
      size_t t = side * live_count + first[chunk];
      const size_t face_end = std::min(mesh.faces.size(), (chunk + 1) * kFacesPerChunk);
      for (size_t f = chunk * kFacesPerChunk; f < face_end; ++f) {
        const Vec3 n = FaceNormal(mesh, static_cast<int32_t>(f));
        if (SquaredNorm(n) == 0.0) continue;  // degenerate: its edges' capsules cover it
        const Face& face = mesh.faces[f];
        for (int k = 0; k < 3; ++k) {
          const Vec3 p = mesh.vertices[face[k]] + n * s;
          vertices[9 * t + 3 * k + 0] = static_cast<float>(p.x);
          vertices[9 * t + 3 * k + 1] = static_cast<float>(p.y);
          vertices[9 * t + 3 * k + 2] = static_cast<float>(p.z);
          indices[3 * t + k] = static_cast<uint32_t>(3 * t + k);
        }
        ++t;
      }
    }
  });
}

absl::Status AllocationFailure(EmbreeDevice& device, RTCGeometry geom, const std::string& what) {
  if (geom != nullptr) rtcReleaseGeometry(geom);
  SP_RETURN_IF_ERROR(device.TakeError(what));
  return absl::ResourceExhaustedError(absl::StrCat(what, ": could not allocate the buffers"));
}

}  // namespace

absl::Status AttachInflated(EmbreeDevice& device_owner, EmbreeScene* scene_owner, const TriangleMesh& mesh,
                            const std::vector<EdgeUse>& uses, double radius, double extent, bool two_sided,
                            bool full_capsules, const StopToken& stop, InflatedCounts* counts) {
  *counts = {};
  RTCDevice device = device_owner.get();
  RTCScene scene = scene_owner->get();
  const std::string what = "AccessibilityOracle: inflated scene";
  // Offset faces: the live (non-degenerate) faces counted per chunk, so that every chunk knows
  // where its triangles go.
  const size_t chunks = std::max<size_t>(1, (mesh.faces.size() + kFacesPerChunk - 1) / kFacesPerChunk);
  std::vector<size_t> first(chunks + 1, 0);
  SP_RETURN_IF_ERROR(ParallelForChunks(chunks, 1, stop, [&](size_t begin, size_t end) {
    for (size_t c = begin; c < end; ++c) {
      const size_t face_end = std::min(mesh.faces.size(), (c + 1) * kFacesPerChunk);
      for (size_t f = c * kFacesPerChunk; f < face_end; ++f) {
        first[c + 1] += SquaredNorm(FaceNormal(mesh, static_cast<int32_t>(f))) != 0.0;
      }
    }
  }));
  for (size_t c = 0; c < chunks; ++c) first[c + 1] += first[c];
  const size_t live_count = first.back();
  const int sides = two_sided ? 2 : 1;
  const size_t tri_count = live_count * sides;
  if (tri_count > 0) {
    RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    if (geom == nullptr) return AllocationFailure(device_owner, geom, what);
    auto* vertices = static_cast<float*>(
        rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), 3 * tri_count));
    auto* indices = static_cast<uint32_t*>(
        rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(uint32_t), tri_count));
    if (vertices == nullptr || indices == nullptr) return AllocationFailure(device_owner, geom, what);
    const absl::Status filled = FillOffsetFaces(mesh, radius, sides, first, live_count, stop, vertices, indices);
    if (!filled.ok()) {
      rtcReleaseGeometry(geom);
      return filled;
    }
    rtcCommitGeometry(geom);
    rtcAttachGeometry(scene, geom);
    rtcReleaseGeometry(geom);
    counts->triangles = static_cast<int64_t>(tri_count);
  }

  SP_ASSIGN_OR_RETURN(InflatedPieces built,
                      BuildInflatedPieces(mesh, uses, radius, extent, two_sided, full_capsules, stop));
  const InflatedPieces* pieces = scene_owner->Keep(std::move(built));
  const auto& edges = pieces->capsules;
  if (!edges.empty()) {
    RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_ROUND_LINEAR_CURVE);
    if (geom == nullptr) return AllocationFailure(device_owner, geom, what);
    auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4,
                                                                 4 * sizeof(float), 2 * edges.size()));
    auto* indices = static_cast<uint32_t*>(
        rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT, sizeof(uint32_t), edges.size()));
    // Without flags, consecutive segments are treated as one curve and clipped against each
    // other; zero flags make every segment an independent capsule with spherical ends
    // (NOTES-deps.md). Those ends are the vertex balls of the Minkowski sum, so a vertex with a
    // capsule edge needs no sphere or patch (tested by
    // PassingAConvexCornerIsDecidedByTheVertexAlone).
    auto* flags = static_cast<uint8_t*>(
        rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_FLAGS, 0, RTC_FORMAT_UCHAR, sizeof(uint8_t), edges.size()));
    if (vertices == nullptr || indices == nullptr || flags == nullptr) {
      return AllocationFailure(device_owner, geom, what);
    }
    const absl::Status filled = ParallelForChunks(edges.size(), kFacesPerChunk, stop, [&](size_t begin, size_t end) {
      for (size_t e = begin; e < end; ++e) {
        PutFloat4(vertices + 8 * e, mesh.vertices[edges[e].first], radius);
        PutFloat4(vertices + 8 * e + 4, mesh.vertices[edges[e].second], radius);
        indices[e] = static_cast<uint32_t>(2 * e);
        flags[e] = 0;
      }
    });
    if (!filled.ok()) {
      rtcReleaseGeometry(geom);
      return filled;
    }
    rtcCommitGeometry(geom);
    rtcAttachGeometry(scene, geom);
    rtcReleaseGeometry(geom);
    counts->capsules = static_cast<int64_t>(edges.size());
  }

  const auto& spheres = pieces->spheres;
  if (!spheres.empty()) {
    RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_SPHERE_POINT);
    if (geom == nullptr) return AllocationFailure(device_owner, geom, what);
    auto* vertices = static_cast<float*>(
        rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, 4 * sizeof(float), spheres.size()));
    if (vertices == nullptr) return AllocationFailure(device_owner, geom, what);
    for (size_t i = 0; i < spheres.size(); ++i) {
      PutFloat4(vertices + 4 * i, mesh.vertices[spheres[i]], radius);
    }
    rtcCommitGeometry(geom);
    rtcAttachGeometry(scene, geom);
    rtcReleaseGeometry(geom);
    counts->spheres = static_cast<int64_t>(spheres.size());
  }
  if (!AttachGroups(device, scene, pieces)) {
    return AllocationFailure(device_owner, nullptr, what);
  }
  counts->strips = static_cast<int64_t>(pieces->strips.size());
  counts->patches = static_cast<int64_t>(pieces->patches.size());
  counts->culled_edges = pieces->culled_edges;
  counts->culled_vertices = pieces->culled_vertices;
  return absl::OkStatus();
}

}  // namespace sp::visibility_internal
