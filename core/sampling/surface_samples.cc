#include "core/sampling/surface_samples.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <random>

#include "absl/strings/str_cat.h"
#include "core/common/parallel_for.h"
#include "core/common/status_macros.h"

namespace sp {
namespace {

// Uniform double in [0, 1) from the top 53 bits: std::uniform_real_distribution is not specified
// bit-for-bit across standard libraries, this is, so samples match on every platform.
double UnitDouble(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0); }

}  // namespace

absl::StatusOr<SurfaceSamples> SampleSurface(const TriangleMesh& mesh, const std::vector<bool>& valid_faces,
                                             const SamplingOptions& options, const StopToken& stop) {
  const int64_t face_count = static_cast<int64_t>(mesh.faces.size());
  if (!valid_faces.empty() && static_cast<int64_t>(valid_faces.size()) != face_count) {
    return absl::InvalidArgumentError(
        absl::StrCat("valid_faces has ", valid_faces.size(), " entries but the mesh has ", face_count, " faces"));
  }
  if (options.samples < 0) {
    return absl::InvalidArgumentError(absl::StrCat("SamplingOptions.samples is ", options.samples, "; expected >= 0"));
  }
  const int64_t vertex_count = static_cast<int64_t>(mesh.vertices.size());
  auto bad_vertex = [&](int64_t f) {
    for (int k = 0; k < 3; ++k) {
      const int32_t v = mesh.faces[f][k];
      if (v < 0 || v >= vertex_count) return k;
    }
    return -1;
  };
  // Face areas in parallel (0 for faces left out); the first face with a bad vertex index is the
  // smallest any chunk found, as a scan in face order would report.
  std::vector<double> face_area(face_count, 0.0);
  std::atomic<int64_t> first_bad{face_count};
  SP_RETURN_IF_ERROR(ParallelForChunks(face_count, 16384, stop, [&](size_t begin, size_t end) {
    for (size_t f = begin; f < end; ++f) {
      if (bad_vertex(static_cast<int64_t>(f)) >= 0) {
        int64_t seen = first_bad.load();
        while (static_cast<int64_t>(f) < seen && !first_bad.compare_exchange_weak(seen, static_cast<int64_t>(f))) {
        }
        return;
      }
      if (!valid_faces.empty() && !valid_faces[f]) continue;
      face_area[f] = FaceArea(mesh, static_cast<int32_t>(f));
    }
  }));
  if (first_bad.load() < face_count) {
    const int64_t f = first_bad.load();
    const int32_t v = mesh.faces[f][bad_vertex(f)];
    return absl::InvalidArgumentError(
        absl::StrCat("face ", f, " has vertex index ", v, " outside 0..", vertex_count - 1));
  }
  std::vector<int32_t> usable;
  std::vector<double> areas;
  for (int64_t f = 0; f < face_count; ++f) {
    const double area = face_area[f];
    if (!(area > 0.0) || !std::isfinite(area)) continue;
    usable.push_back(static_cast<int32_t>(f));
    areas.push_back(area);
  }

  SurfaceSamples out;
  if (options.samples == 0) {
    out.points.reserve(usable.size());
    for (size_t i = 0; i < usable.size(); ++i) {
      if ((i & 0xFFFF) == 0) SP_RETURN_IF_ERROR(stop.Check());
      out.points.push_back(FaceCentroid(mesh, usable[i]));
      out.normals.push_back(FaceNormal(mesh, usable[i]));
      out.faces.push_back(usable[i]);
      out.weights.push_back(areas[i]);
    }
    return out;
  }
  if (usable.empty()) return out;

  // Cumulative areas: face i owns [cumulative[i], cumulative[i + 1]).
  std::vector<double> cumulative(usable.size() + 1, 0.0);
  for (size_t i = 0; i < usable.size(); ++i) cumulative[i + 1] = cumulative[i] + areas[i];
  const double total = cumulative.back();
  std::mt19937_64 rng(options.seed);
  struct Draw {
    size_t face_slot;
    int64_t order;
    Vec3 point;
  };
  std::vector<Draw> draws;
  draws.reserve(options.samples);
  for (int64_t s = 0; s < options.samples; ++s) {
    if ((s & 0xFFFF) == 0) SP_RETURN_IF_ERROR(stop.Check());
    const double u = UnitDouble(rng) * total;
    size_t slot =
        static_cast<size_t>(std::upper_bound(cumulative.begin(), cumulative.end(), u) - cumulative.begin() - 1);
    slot = std::min(slot, usable.size() - 1);
    // Uniform point on the triangle by the square-root warp (Osada et al. 2002).
    const double r1 = std::sqrt(UnitDouble(rng));
    const double r2 = UnitDouble(rng);
    const Face& t = mesh.faces[usable[slot]];
    const Vec3& a = mesh.vertices[t[0]];
    const Vec3& b = mesh.vertices[t[1]];
    const Vec3& c = mesh.vertices[t[2]];
    draws.push_back({slot, s, a * (1.0 - r1) + b * (r1 * (1.0 - r2)) + c * (r1 * r2)});
  }
  std::stable_sort(draws.begin(), draws.end(), [](const Draw& x, const Draw& y) { return x.face_slot < y.face_slot; });
  const double weight = total / static_cast<double>(options.samples);
  for (const Draw& d : draws) {
    out.points.push_back(d.point);
    out.normals.push_back(FaceNormal(mesh, usable[d.face_slot]));
    out.faces.push_back(usable[d.face_slot]);
    out.weights.push_back(weight);
  }
  return out;
}

}  // namespace sp
