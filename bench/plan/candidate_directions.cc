#include "bench/plan/candidate_directions.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

#include "core/common/angles.h"
#include "core/sampling/sphere_directions.h"

namespace sp::reference {
namespace {

bool IsValid(const std::vector<bool>& valid, size_t f) { return valid.empty() || valid[f]; }

// Unit normals grouped by rounding to a 1e-6 grid (so equal normals of one plane, or of parallel
// planes, fall together), with their total area. A group is represented by the normal of its
// largest face (the first in face order among equals): an actual face normal, bit for bit.
std::vector<std::pair<double, Vec3>> PlanarNormals(const TriangleMesh& mesh, const std::vector<bool>& valid) {
  struct Group {
    double area = 0, largest = -1;
    Vec3 normal;
  };
  std::map<std::tuple<int64_t, int64_t, int64_t>, Group> groups;
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    if (!IsValid(valid, f)) continue;
    const double area = FaceArea(mesh, static_cast<int32_t>(f));
    if (!(area > 0)) continue;
    const Vec3 n = FaceNormal(mesh, static_cast<int32_t>(f));
    Group& g = groups[std::make_tuple(std::llround(n.x * 1e6), std::llround(n.y * 1e6), std::llround(n.z * 1e6))];
    g.area += area;
    if (area > g.largest) {
      g.largest = area;
      g.normal = n;
    }
  }
  std::vector<std::pair<double, Vec3>> out;
  for (const auto& [key, g] : groups) out.push_back({g.area, g.normal});
  // Largest area first; the map's key order breaks ties, so the order is deterministic.
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  return out;
}

}  // namespace

namespace {

// Appends the directions of `raw` not within the duplicate angle of one already in `out`.
void AppendDistinct(const std::vector<Vec3>& raw, double duplicate_angle_rad, std::vector<Vec3>& out) {
  const double cos_duplicate = std::cos(duplicate_angle_rad);
  for (const Vec3& d : raw) {
    const bool duplicate =
        std::any_of(out.begin(), out.end(), [&](const Vec3& e) { return Dot(d, e) >= cos_duplicate; });
    if (!duplicate) out.push_back(d);
  }
}

}  // namespace

std::vector<Vec3> FrameDirections(const TriangleMesh& mesh, const std::vector<bool>& valid,
                                  const CandidateOptions& options) {
  std::vector<Vec3> raw = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  double total = 0;
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    if (IsValid(valid, f)) total += FaceArea(mesh, static_cast<int32_t>(f));
  }
  int planar = 0;
  for (const auto& [area, n] : PlanarNormals(mesh, valid)) {
    if (planar >= options.max_planar || area < options.planar_area_fraction * total) break;
    raw.push_back(n);
    ++planar;
  }
  std::vector<Vec3> out;
  AppendDistinct(raw, options.duplicate_angle_rad, out);
  return out;
}

std::vector<Vec3> CandidateDirections(const TriangleMesh& mesh, const std::vector<bool>& valid,
                                      const CandidateOptions& options) {
  const std::vector<Vec3> frame = FrameDirections(mesh, valid, options);
  std::vector<Vec3> out = frame;
  if (options.circle_step_deg > 0) {
    const int steps = std::max(1, static_cast<int>(std::lround(360.0 / options.circle_step_deg)));
    std::vector<Vec3> axes_done;
    for (const Vec3& a : frame) {
      const bool done = std::any_of(axes_done.begin(), axes_done.end(),
                                    [&](const Vec3& b) { return std::fabs(Dot(a, b)) >= 1.0 - 1e-12; });
      if (done) continue;
      axes_done.push_back(a);
      // Basis of the plane perpendicular to a, from the coordinate axis least aligned with a.
      const int least = std::fabs(a.x) <= std::fabs(a.y) && std::fabs(a.x) <= std::fabs(a.z)
                            ? 0
                            : (std::fabs(a.y) <= std::fabs(a.z) ? 1 : 2);
      Vec3 e{0, 0, 0};
      e[least] = 1;
      const Vec3 u = Normalized(Cross(a, e)), v = Cross(a, u);
      std::vector<Vec3> circle;
      for (int i = 0; i < steps; ++i) {
        const double t = 2 * kPi * i / steps;
        circle.push_back(Normalized(u * std::cos(t) + v * std::sin(t)));
      }
      AppendDistinct(circle, options.duplicate_angle_rad, out);
    }
  }
  AppendDistinct(SphereDirections(options.spread), options.duplicate_angle_rad, out);
  return out;
}

double AxisAngle(const Vec3& d) {
  const double m = std::max({std::fabs(d.x), std::fabs(d.y), std::fabs(d.z)});
  return std::acos(std::min(1.0, m / Norm(d)));
}

}  // namespace sp::reference
