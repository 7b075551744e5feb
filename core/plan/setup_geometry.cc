#include "core/plan/setup_geometry.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/common/status_macros.h"
#include "core/mesh/edge_uses.h"

namespace sp {

std::array<double, 9> RotationToPlusZ(const Vec3& d) {
  const Vec3 z{0, 0, 1};
  const double c = Dot(d, z);
  if (c < -1.0 + 1e-15) return {1, 0, 0, 0, -1, 0, 0, 0, -1};  // half turn about +X
  // Rodrigues' formula for the rotation about v = d x z by the angle between d and z:
  // R = I + [v]x + [v]x^2 / (1 + c).
  const Vec3 v = Cross(d, z);
  const double k = 1.0 / (1.0 + c);
  return {1 - k * (v.y * v.y + v.z * v.z), -v.z + k * v.x * v.y, v.y + k * v.x * v.z,  v.z + k * v.x * v.y,
          1 - k * (v.x * v.x + v.z * v.z), -v.x + k * v.y * v.z, -v.y + k * v.x * v.z, v.x + k * v.y * v.z,
          1 - k * (v.x * v.x + v.y * v.y)};
}

std::array<double, 4> QuaternionFromRotation(const std::array<double, 9>& r) {
  // Shepperd's method: pick the largest of w, x, y, z to divide by for stability.
  const double trace = r[0] + r[4] + r[8];
  double w, x, y, z;
  if (trace > 0) {
    const double s = 2 * std::sqrt(1 + trace);
    w = s / 4;
    x = (r[7] - r[5]) / s;
    y = (r[2] - r[6]) / s;
    z = (r[3] - r[1]) / s;
  } else if (r[0] > r[4] && r[0] > r[8]) {
    const double s = 2 * std::sqrt(1 + r[0] - r[4] - r[8]);
    w = (r[7] - r[5]) / s;
    x = s / 4;
    y = (r[1] + r[3]) / s;
    z = (r[2] + r[6]) / s;
  } else if (r[4] > r[8]) {
    const double s = 2 * std::sqrt(1 + r[4] - r[0] - r[8]);
    w = (r[2] - r[6]) / s;
    x = (r[1] + r[3]) / s;
    y = s / 4;
    z = (r[5] + r[7]) / s;
  } else {
    const double s = 2 * std::sqrt(1 + r[8] - r[0] - r[4]);
    w = (r[3] - r[1]) / s;
    x = (r[2] + r[6]) / s;
    y = (r[5] + r[7]) / s;
    z = s / 4;
  }
  if (w < 0) {  // canonical sign
    w = -w;
    x = -x;
    y = -y;
    z = -z;
  }
  return {w, x, y, z};
}

Vec3 Rotate(const std::array<double, 9>& r, const Vec3& v) {
  return {r[0] * v.x + r[1] * v.y + r[2] * v.z, r[3] * v.x + r[4] * v.y + r[5] * v.z,
          r[6] * v.x + r[7] * v.y + r[8] * v.z};
}

absl::StatusOr<std::vector<std::vector<Patch>>> SetupPatches(const TriangleMesh& mesh,
                                                             const std::vector<double>& face_area,
                                                             const std::vector<int32_t>& face_setup,
                                                             int32_t setup_count, const StopToken& stop) {
  constexpr size_t kPollEvery = 8192;
  const int32_t nf = static_cast<int32_t>(mesh.faces.size());
  // Faces of the same setup on one edge are joined (non-manifold edges too).
  std::vector<bool> in_setup(nf);
  for (int32_t f = 0; f < nf; ++f) in_setup[f] = face_setup[f] >= 0 && face_setup[f] < setup_count;
  SP_ASSIGN_OR_RETURN(const std::vector<EdgeUse> edges, SortedEdgeUses(mesh, in_setup, stop));
  std::vector<int32_t> parent(nf);
  for (int32_t f = 0; f < nf; ++f) parent[f] = f;
  auto find = [&](int32_t f) {
    while (parent[f] != f) f = parent[f] = parent[parent[f]];
    return f;
  };
  for (size_t begin = 0, end = 0, polled = 0; begin < edges.size(); begin = end) {
    if (begin >= polled) {
      SP_RETURN_IF_ERROR(stop.Check());
      polled = begin + kPollEvery;
    }
    end = EdgeGroupEnd(edges, begin);
    for (size_t i = begin + 1; i < end; ++i) {
      for (size_t j = begin; j < i; ++j) {  // join to the first earlier face of the same setup
        if (face_setup[edges[j].face] != face_setup[edges[i].face]) continue;
        const int32_t ra = find(edges[i].face), rb = find(edges[j].face);
        if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);
        break;
      }
    }
  }
  // Roots are each component's smallest face, so scanning faces in order creates patches in
  // order of their first face and fills each patch's face list in ascending order.
  std::vector<std::vector<Patch>> patches(std::max(setup_count, 0));
  std::vector<int32_t> patch_of_root(nf, -1);
  for (int32_t f = 0; f < nf; ++f) {
    if (f % kPollEvery == 0) SP_RETURN_IF_ERROR(stop.Check());
    const int32_t s = face_setup[f];
    if (s < 0 || s >= setup_count) continue;
    const int32_t root = find(f);
    if (patch_of_root[root] < 0) {
      patch_of_root[root] = static_cast<int32_t>(patches[s].size());
      patches[s].emplace_back();
    }
    Patch& p = patches[s][patch_of_root[root]];
    p.faces.push_back(f);
    ++p.face_count;
    p.area += face_area[f];
  }
  for (auto& list : patches) {
    std::stable_sort(list.begin(), list.end(), [](const Patch& a, const Patch& b) { return a.area > b.area; });
  }
  return patches;
}

std::vector<std::vector<Patch>> SetupPatches(const TriangleMesh& mesh, const std::vector<double>& face_area,
                                             const std::vector<int32_t>& face_setup, int32_t setup_count) {
  return *SetupPatches(mesh, face_area, face_setup, setup_count, StopToken());
}

double ScallopHeight(double tool_radius, double stepover, double cos_theta) {
  if (stepover <= 0) return 0.0;
  if (cos_theta <= 0) return tool_radius;
  const double half = stepover / (2 * cos_theta);
  if (half >= tool_radius) return tool_radius;
  return tool_radius - std::sqrt(tool_radius * tool_radius - half * half);
}

}  // namespace sp
