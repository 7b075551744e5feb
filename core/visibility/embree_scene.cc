#include "core/visibility/embree_scene.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>

#include "absl/strings/str_cat.h"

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
    self->first_error_ = absl::StrCat("Embree error ", static_cast<int>(code), ": ",
                                      message != nullptr ? message : "(no message)");
  }
}

absl::Status EmbreeDevice::TakeError(const std::string& what) {
  if (device_ == nullptr) {
    return absl::InternalError(absl::StrCat(what, ": rtcNewDevice failed (error ",
                                            static_cast<int>(rtcGetDeviceError(nullptr)), ")"));
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (first_error_.empty()) return absl::OkStatus();
  std::string message = std::move(first_error_);
  first_error_.clear();
  return absl::InternalError(absl::StrCat(what, ": ", message));
}

absl::Status ValidateMesh(const TriangleMesh& mesh) {
  const int64_t vertex_count = static_cast<int64_t>(mesh.vertices.size());
  for (int64_t v = 0; v < vertex_count; ++v) {
    if (!IsFinite(mesh.vertices[v])) {
      return absl::InvalidArgumentError(absl::StrCat("vertex ", v, " has a non-finite coordinate"));
    }
  }
  // Embree indexes with 32-bit unsigned integers; TriangleMesh already uses int32 indices.
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int32_t v = mesh.faces[f][k];
      if (v < 0 || v >= vertex_count) {
        return absl::InvalidArgumentError(absl::StrCat("face ", f, " has vertex index ", v,
                                                       " outside 0..", vertex_count - 1));
      }
    }
  }
  return absl::OkStatus();
}

bool AttachPlainTriangles(RTCDevice device, RTCScene scene, const TriangleMesh& mesh) {
  RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  if (geom == nullptr) return false;
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
      geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float),
      std::max<size_t>(mesh.vertices.size(), 1)));
  auto* indices = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(
      geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(uint32_t), mesh.faces.size()));
  if (vertices == nullptr || indices == nullptr) {
    rtcReleaseGeometry(geom);
    return false;
  }
  for (size_t v = 0; v < mesh.vertices.size(); ++v) {
    for (int k = 0; k < 3; ++k) vertices[3 * v + k] = static_cast<float>(mesh.vertices[v][k]);
  }
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    for (int k = 0; k < 3; ++k) indices[3 * f + k] = static_cast<uint32_t>(mesh.faces[f][k]);
  }
  rtcCommitGeometry(geom);
  rtcAttachGeometry(scene, geom);
  rtcReleaseGeometry(geom);
  return true;
}

namespace {

std::vector<std::pair<int32_t, int32_t>> UniqueEdges(const TriangleMesh& mesh) {
  std::vector<std::pair<int32_t, int32_t>> edges;
  edges.reserve(mesh.faces.size() * 3);
  for (const Face& t : mesh.faces) {
    for (int k = 0; k < 3; ++k) {
      const int32_t a = t[k], b = t[(k + 1) % 3];
      if (a != b) edges.push_back(std::minmax(a, b));
    }
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  return edges;
}

void PutFloat4(float* out, const Vec3& p, double radius) {
  out[0] = static_cast<float>(p.x);
  out[1] = static_cast<float>(p.y);
  out[2] = static_cast<float>(p.z);
  out[3] = static_cast<float>(radius);
}

}  // namespace

bool IsClosedConsistent(const TriangleMesh& mesh) {
  std::vector<std::pair<int32_t, int32_t>> directed;
  directed.reserve(mesh.faces.size() * 3);
  for (const Face& t : mesh.faces) {
    for (int k = 0; k < 3; ++k) directed.emplace_back(t[k], t[(k + 1) % 3]);
  }
  std::sort(directed.begin(), directed.end());
  for (size_t i = 0; i < directed.size(); ++i) {
    if (i + 1 < directed.size() && directed[i] == directed[i + 1]) return false;
    const auto& [a, b] = directed[i];
    if (a == b) return false;
    // The opposite edge must exist exactly once (uniqueness was checked above).
    if (!std::binary_search(directed.begin(), directed.end(), std::make_pair(b, a))) return false;
  }
  return !directed.empty();
}

bool AttachInflated(RTCDevice device, RTCScene scene, const TriangleMesh& mesh, double radius,
                    bool two_sided, InflatedCounts* counts) {
  *counts = {};
  // Offset faces: unshared vertices, 3 per triangle.
  std::vector<int32_t> live;
  std::vector<Vec3> normals;
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    const Vec3 n = FaceNormal(mesh, static_cast<int32_t>(f));
    if (SquaredNorm(n) == 0.0) continue;  // degenerate: its edges' capsules cover it
    live.push_back(static_cast<int32_t>(f));
    normals.push_back(n);
  }
  const int sides = two_sided ? 2 : 1;
  const size_t tri_count = live.size() * sides;
  if (tri_count > 0) {
    RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    if (geom == nullptr) return false;
    auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), 3 * tri_count));
    auto* indices = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(uint32_t), tri_count));
    if (vertices == nullptr || indices == nullptr) {
      rtcReleaseGeometry(geom);
      return false;
    }
    size_t t = 0;
    for (int side = 0; side < sides; ++side) {
      const double s = side == 0 ? radius : -radius;
      for (size_t i = 0; i < live.size(); ++i, ++t) {
        const Face& face = mesh.faces[live[i]];
        for (int k = 0; k < 3; ++k) {
          const Vec3 p = mesh.vertices[face[k]] + normals[i] * s;
          vertices[9 * t + 3 * k + 0] = static_cast<float>(p.x);
          vertices[9 * t + 3 * k + 1] = static_cast<float>(p.y);
          vertices[9 * t + 3 * k + 2] = static_cast<float>(p.z);
          indices[3 * t + k] = static_cast<uint32_t>(3 * t + k);
        }
      }
    }
    rtcCommitGeometry(geom);
    rtcAttachGeometry(scene, geom);
    rtcReleaseGeometry(geom);
    counts->triangles = static_cast<int64_t>(tri_count);
  }

  const auto edges = UniqueEdges(mesh);
  if (!edges.empty()) {
    RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_ROUND_LINEAR_CURVE);
    if (geom == nullptr) return false;
    auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, 4 * sizeof(float), 2 * edges.size()));
    auto* indices = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT, sizeof(uint32_t), edges.size()));
    // Without flags, consecutive segments are treated as one curve and clipped against each
    // other; zero flags make every segment an independent capsule with spherical ends
    // (NOTES-deps.md). Those ends are the vertex balls of the Minkowski sum (a vertex without
    // an edge gets a sphere below), so no sphere geometry is needed: a ball at a vertex lies inside
    // the capsule of any incident edge (tested by PassingAConvexCornerIsDecidedByTheVertexAlone).
    auto* flags = static_cast<uint8_t*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_FLAGS, 0, RTC_FORMAT_UCHAR, sizeof(uint8_t), edges.size()));
    if (vertices == nullptr || indices == nullptr || flags == nullptr) {
      rtcReleaseGeometry(geom);
      return false;
    }
    for (size_t e = 0; e < edges.size(); ++e) {
      PutFloat4(vertices + 8 * e, mesh.vertices[edges[e].first], radius);
      PutFloat4(vertices + 8 * e + 4, mesh.vertices[edges[e].second], radius);
      indices[e] = static_cast<uint32_t>(2 * e);
      flags[e] = 0;
    }
    rtcCommitGeometry(geom);
    rtcAttachGeometry(scene, geom);
    rtcReleaseGeometry(geom);
    counts->capsules = static_cast<int64_t>(edges.size());
  }

  // A face whose three indices coincide is a point with no edge: its ball needs a sphere.
  std::vector<char> in_edge(mesh.vertices.size(), 0);
  for (const auto& [a, b] : edges) in_edge[a] = in_edge[b] = 1;
  std::vector<int32_t> isolated;
  for (const Face& t : mesh.faces) {
    if (!in_edge[t[0]]) {
      isolated.push_back(t[0]);
      in_edge[t[0]] = 1;
    }
  }
  if (!isolated.empty()) {
    RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_SPHERE_POINT);
    if (geom == nullptr) return false;
    auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, 4 * sizeof(float), isolated.size()));
    if (vertices == nullptr) {
      rtcReleaseGeometry(geom);
      return false;
    }
    for (size_t i = 0; i < isolated.size(); ++i) {
      PutFloat4(vertices + 4 * i, mesh.vertices[isolated[i]], radius);
    }
    rtcCommitGeometry(geom);
    rtcAttachGeometry(scene, geom);
    rtcReleaseGeometry(geom);
    counts->spheres = static_cast<int64_t>(isolated.size());
  }
  return true;
}

}  // namespace sp::visibility_internal
