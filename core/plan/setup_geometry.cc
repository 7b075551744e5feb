#include "core/plan/setup_geometry.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace sp {

std::array<double, 9> RotationToPlusZ(const Vec3& d) {
  const Vec3 z{0, 0, 1};
  const double c = Dot(d, z);
  if (c < -1.0 + 1e-15) return {1, 0, 0, 0, -1, 0, 0, 0, -1};  // half turn about +X
  // Rodrigues' formula for the rotation about v = d x z by the angle between d and z:
  // R = I + [v]x + [v]x^2 / (1 + c).
  const Vec3 v = Cross(d, z);
  const double k = 1.0 / (1.0 + c);
  return {1 - k * (v.y * v.y + v.z * v.z), -v.z + k * v.x * v.y,           v.y + k * v.x * v.z,
          v.z + k * v.x * v.y,             1 - k * (v.x * v.x + v.z * v.z), -v.x + k * v.y * v.z,
          -v.y + k * v.x * v.z,            v.x + k * v.y * v.z,             1 - k * (v.x * v.x + v.y * v.y)};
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

std::vector<Patch> SetupPatches(const TriangleMesh& mesh, const std::vector<double>& face_area,
                                const std::vector<int32_t>& face_setup, int32_t setup) {
  const int32_t nf = static_cast<int32_t>(mesh.faces.size());
  // Union-find over the setup's faces, joined across shared undirected edges.
  std::vector<int32_t> parent(nf);
  for (int32_t f = 0; f < nf; ++f) parent[f] = f;
  auto find = [&](int32_t f) {
    while (parent[f] != f) f = parent[f] = parent[parent[f]];
    return f;
  };
  std::unordered_map<uint64_t, int32_t> edge_owner;
  for (int32_t f = 0; f < nf; ++f) {
    if (face_setup[f] != setup) continue;
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = static_cast<uint32_t>(mesh.faces[f][k]);
      const uint32_t b = static_cast<uint32_t>(mesh.faces[f][(k + 1) % 3]);
      const uint64_t key = (static_cast<uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
      auto [it, inserted] = edge_owner.emplace(key, f);
      if (!inserted) {
        const int32_t ra = find(it->second), rb = find(f);
        if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);
      }
    }
  }
  std::unordered_map<int32_t, size_t> patch_of_root;
  std::vector<Patch> patches;
  for (int32_t f = 0; f < nf; ++f) {
    if (face_setup[f] != setup) continue;
    auto [it, inserted] = patch_of_root.emplace(find(f), patches.size());
    if (inserted) patches.emplace_back();
    Patch& p = patches[it->second];
    p.faces.push_back(f);
    ++p.face_count;
    p.area += face_area[f];
  }
  std::stable_sort(patches.begin(), patches.end(),
                   [](const Patch& a, const Patch& b) { return a.area > b.area; });
  return patches;
}

double ScallopHeight(double tool_radius, double stepover, double cos_theta) {
  if (stepover <= 0) return 0.0;
  if (cos_theta <= 0) return tool_radius;
  const double half = stepover / (2 * cos_theta);
  if (half >= tool_radius) return tool_radius;
  return tool_radius - std::sqrt(tool_radius * tool_radius - half * half);
}

}  // namespace sp
