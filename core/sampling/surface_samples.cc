#include "core/sampling/surface_samples.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <random>

#include "absl/strings/str_cat.h"
#include "core/common/parallel_for.h"
#include "core/common/status_macros.h"
#include "tbb/parallel_sort.h"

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
  // The faces that can be sampled, in face order.
  constexpr size_t kFacesPerRange = 16384;
  SP_ASSIGN_OR_RETURN(const std::vector<int32_t> usable,
                      ParallelSelect(static_cast<size_t>(face_count), kFacesPerRange, stop,
                                     [&](size_t f) { return face_area[f] > 0.0 && std::isfinite(face_area[f]); }));

  SurfaceSamples out;
  if (options.samples == 0) {
    const size_t n = usable.size();
    out.points.resize(n);
    out.normals.resize(n);
    out.faces = usable;
    out.weights.resize(n);
    SP_RETURN_IF_ERROR(ParallelForChunks(n, kFacesPerRange, stop, [&](size_t begin, size_t end) {
      for (size_t i = begin; i < end; ++i) {
        out.points[i] = FaceCentroid(mesh, usable[i]);
        out.normals[i] = FaceNormal(mesh, usable[i]);
        out.weights[i] = face_area[usable[i]];
      }
    }));
    return out;
  }
  if (usable.empty()) return out;

  // Cumulative areas: face i owns [cumulative[i], cumulative[i + 1]) (summed in order).
  std::vector<double> cumulative(usable.size() + 1, 0.0);
  for (size_t i = 0; i < usable.size(); ++i) cumulative[i + 1] = cumulative[i] + face_area[usable[i]];
  const double total = cumulative.back();
  std::mt19937_64 rng(options.seed);
  struct Draw {
    size_t face_slot;
    int64_t order;
    Vec3 point;
  };
  // Draw s takes the generator's numbers 3 s, 3 s + 1 and 3 s + 2 (the face, then the two warp
  // coordinates): drawn in order, a batch at a time, and turned into points in parallel.
  std::vector<Draw> draws(options.samples);
  constexpr int64_t kDrawsPerBatch = 65536;
  std::vector<double> numbers;
  for (int64_t batch = 0; batch < options.samples; batch += kDrawsPerBatch) {
    SP_RETURN_IF_ERROR(stop.Check());
    const int64_t count = std::min(kDrawsPerBatch, options.samples - batch);
    numbers.resize(3 * count);
    for (double& x : numbers) x = UnitDouble(rng);
    SP_RETURN_IF_ERROR(ParallelForChunks(count, 4096, stop, [&](size_t begin, size_t end) {
      for (size_t i = begin; i < end; ++i) {
        const double u = numbers[3 * i] * total;
        size_t slot =
            static_cast<size_t>(std::upper_bound(cumulative.begin(), cumulative.end(), u) - cumulative.begin() - 1);
        slot = std::min(slot, usable.size() - 1);
        // Uniform point on the triangle by the square-root warp (Osada et al. 2002).
        const double r1 = std::sqrt(numbers[3 * i + 1]);
        const double r2 = numbers[3 * i + 2];
        const Face& t = mesh.faces[usable[slot]];
        const Vec3& a = mesh.vertices[t[0]];
        const Vec3& b = mesh.vertices[t[1]];
        const Vec3& c = mesh.vertices[t[2]];
        const int64_t s = batch + static_cast<int64_t>(i);
        draws[s] = {slot, s, a * (1.0 - r1) + b * (r1 * (1.0 - r2)) + c * (r1 * r2)};
      }
    }));
  }
  // By face, then in draw order (each (face, order) pair is distinct, so any sort gives this one).
  tbb::parallel_sort(draws.begin(), draws.end(), [](const Draw& x, const Draw& y) {
    return x.face_slot != y.face_slot ? x.face_slot < y.face_slot : x.order < y.order;
  });
  const double weight = total / static_cast<double>(options.samples);
  const size_t n = draws.size();
  out.points.resize(n);
  out.normals.resize(n);
  out.faces.resize(n);
  out.weights.assign(n, weight);
  SP_RETURN_IF_ERROR(ParallelForChunks(n, 4096, stop, [&](size_t begin, size_t end) {
    for (size_t i = begin; i < end; ++i) {
      const Draw& d = draws[i];
      out.points[i] = d.point;
      out.normals[i] = FaceNormal(mesh, usable[d.face_slot]);
      out.faces[i] = usable[d.face_slot];
    }
  }));
  return out;
}

}  // namespace sp
