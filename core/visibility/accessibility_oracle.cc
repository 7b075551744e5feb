#include "core/visibility/accessibility_oracle.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <new>

#include "absl/strings/str_cat.h"
#include "core/common/bounding_box.h"
#include "core/common/parallel_for.h"
#include "core/common/status_macros.h"
#include "core/mesh/edge_uses.h"
#include "core/visibility/embree_scene.h"
#include "core/visibility/support_plane.h"

namespace sp {

using visibility_internal::EmbreeDevice;
using visibility_internal::EmbreeScene;
using visibility_internal::MakeRay;

namespace {

constexpr float kInfinity = std::numeric_limits<float>::infinity();

// Squared distance from q to triangle abc (Ericson, Real-Time Collision Detection, 5.1.5),
// in double precision: these distances decide the start check exactly as documented.
double SquaredDistanceToTriangle(const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = q - a;
  const double d1 = Dot(ab, ap), d2 = Dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return SquaredNorm(ap);
  const Vec3 bp = q - b;
  const double d3 = Dot(ab, bp), d4 = Dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return SquaredNorm(bp);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double v = d1 / (d1 - d3);
    return SquaredNorm(q - (a + ab * v));
  }
  const Vec3 cp = q - c;
  const double d5 = Dot(ab, cp), d6 = Dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return SquaredNorm(cp);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double w = d2 / (d2 - d6);
    return SquaredNorm(q - (a + ac * w));
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return SquaredNorm(q - (b + (c - b) * w));
  }
  const double denom = va + vb + vc;
  if (!(std::fabs(denom) > 0.0)) {
    // Degenerate triangle: its closest point lies on one of its edges.
    auto seg = [&](const Vec3& s, const Vec3& e) {
      const Vec3 se = e - s;
      const double len2 = SquaredNorm(se);
      const double t = len2 > 0 ? std::clamp(Dot(q - s, se) / len2, 0.0, 1.0) : 0.0;
      return SquaredNorm(q - (s + se * t));
    };
    return std::min({seg(a, b), seg(b, c), seg(c, a)});
  }
  const double v = vb / denom, w = vc / denom;
  return SquaredNorm(q - (a + ab * v + ac * w));
}

// E: the larger of the bounding-box diagonal and the largest absolute coordinate, over every
// vertex (validated finite). Minima and maxima are exact, so the parallel ranges give the serial
// answer.
absl::StatusOr<double> Extent(const TriangleMesh& mesh, const StopToken& stop) {
  struct Range {
    BoundingBox box;
    double max_abs = 0.0;
  };
  constexpr size_t kPerRange = 65536;
  const size_t n = mesh.vertices.size();
  std::vector<Range> ranges((n + kPerRange - 1) / kPerRange);
  SP_RETURN_IF_ERROR(ParallelForChunks(ranges.size(), 1, stop, [&](size_t first_range, size_t last_range) {
    for (size_t r = first_range; r < last_range; ++r) {
      Range& out = ranges[r];
      const size_t end = std::min(n, (r + 1) * kPerRange);
      for (size_t i = r * kPerRange; i < end; ++i) {
        const Vec3& v = mesh.vertices[i];
        out.box.Add(v);
        out.max_abs = std::max({out.max_abs, std::fabs(v.x), std::fabs(v.y), std::fabs(v.z)});
      }
    }
  }));
  Range all;
  for (const Range& r : ranges) {
    all.box.Add(r.box);
    all.max_abs = std::max(all.max_abs, r.max_abs);
  }
  return std::max(all.box.Diagonal(), all.max_abs);
}

// D: twice the largest distance of a vertex from the vertices' mean, at least the diameter of
// the part and of each of its faces, and unchanged when the part is turned or moved (unlike E,
// whose terms follow the file's axes and origin).
double PlacementFreeDiameter(const TriangleMesh& mesh) {
  Vec3 mean{0, 0, 0};
  for (const Vec3& v : mesh.vertices) mean = mean + v;
  mean = mean * (1.0 / static_cast<double>(mesh.vertices.size()));
  double max2 = 0.0;
  for (const Vec3& v : mesh.vertices) max2 = std::max(max2, SquaredNorm(v - mean));
  return 2.0 * std::sqrt(max2);
}

}  // namespace

struct AccessibilityOracle::Impl {
  ToolSpec tool;
  double delta = 0.0;
  double clearance = 0.0;         // r_s
  double holder_clearance = 0.0;  // R_s
  double offset = 0.0;            // h
  double grazing_slope = 0.0;     // delta / D: condition 1 is d . n >= -grazing_slope
  AccessSceneStats stats;
  // The mesh in double for the point-query callback: a copy, or the caller's (Build's overloads).
  std::shared_ptr<const TriangleMesh> mesh;
  EmbreeDevice device;
  std::unique_ptr<EmbreeScene> plain;                               // triangles: point queries, and rays when r_s = 0
  std::unique_ptr<EmbreeScene> tool_scene;                          // inflated by r_s (null when r_s = 0)
  std::unique_ptr<EmbreeScene> holder_scene;                        // inflated by R_s (null without a holder)
  std::unique_ptr<visibility_internal::VertexBoxTree> vertex_tree;  // null: no culling

  // n unit. See BelowTangentPlane().
  bool BelowPlane(const Vec3& point, const Vec3& n) const {
    return vertex_tree != nullptr && vertex_tree->AllBelow(point, n, offset - clearance);
  }
  // The same for a kept start, asked at most once (the answer kept in `start`).
  bool BelowPlane(AccessStart& start) const {
    if (start.below_plane < 0) start.below_plane = BelowPlane(start.point, start.n) ? 1 : 0;
    return start.below_plane != 0;
  }

  RTCScene ToolScene() const { return tool_scene ? tool_scene->get() : plain->get(); }
  RTCScene HolderScene() const { return holder_scene ? holder_scene->get() : plain->get(); }
  bool HasHolder() const { return tool.length > 0.0 && tool.holder_radius > 0.0; }

  // The steps of Build() after the tolerances are set. The plain triangles (for the start
  // checks) over `mesh` (this->mesh, whose faces Embree shares), committed.
  absl::Status BuildPlainScene(const StopToken& stop);
  // The edge table, then the tool's (and the holder's) inflated scenes over `mesh`, committed;
  // sets stats.
  absl::Status BuildInflatedScenes(const TriangleMesh& mesh, double extent, const AccessSceneOptions& scene,
                                   const StopToken& stop);

  // True if some triangle is closer than `radius` to q (exact in double).
  bool Overlaps(const Vec3& q, double radius) const;
  // The two halves of AccessibleDirections() for a unit n and centre = point + offset n. First:
  // for calls with enough directions, the tangent-plane test; when it succeeds `out` is filled
  // (every facing direction, the holder still checked) and the answer is true. Second, for a start
  // known to be clear: the rays.
  // `unit`: the directions are already Normalized(direction) of the caller's directions.
  void FillSettled(const Vec3& n, const Vec3& centre, const Vec3* directions, int64_t count, bool unit,
                   uint8_t* out) const;
  bool SettledByPlane(const Vec3& point, const Vec3& n, const Vec3& centre, const Vec3* directions, int64_t count,
                      bool unit, uint8_t* out) const;
  bool StartClearAndAccessible(const Vec3& point, const Vec3& normal, const Vec3* directions, int64_t count, bool unit,
                               uint8_t* out) const;
  void TraceFromClearStart(const Vec3& n, const Vec3& centre, const Vec3* directions, int64_t count, bool unit,
                           uint8_t* out) const;
  // Directions the definition considers at all: non-zero, finite and d . n >= -grazing_slope
  // (condition 1; unit d out).
  bool Facing(const Vec3& direction, const Vec3& n, Vec3* d) const {
    *d = Normalized(direction);
    return FacingUnit(*d, n);
  }
  bool FacingUnit(const Vec3& d, const Vec3& n) const {
    return SquaredNorm(d) != 0.0 && IsFinite(d) && Dot(d, n) >= -grazing_slope;
  }
  // The tool is clear along d; a holder, if any, decides.
  uint8_t Accept(const Vec3& centre, const Vec3& d) const { return !HasHolder() || HolderClear(centre, d) ? 1 : 0; }
  bool HolderClear(const Vec3& centre, const Vec3& d) const;
};

namespace {

struct PointQueryData {
  const TriangleMesh* mesh;
  Vec3 q;
  double radius2;
  bool found;
};

bool PointQueryCallback(RTCPointQueryFunctionArguments* args) {
  auto* data = static_cast<PointQueryData*>(args->userPtr);
  const Face& t = data->mesh->faces[args->primID];
  const double d2 = SquaredDistanceToTriangle(data->q, data->mesh->vertices[t[0]], data->mesh->vertices[t[1]],
                                              data->mesh->vertices[t[2]]);
  if (d2 < data->radius2) {
    data->found = true;
    args->query->radius = 0.0f;  // one overlap decides: shrink the search to stop traversal
    return true;
  }
  return false;
}

}  // namespace

bool AccessibilityOracle::Impl::Overlaps(const Vec3& q, double radius) const {
  if (!(radius > 0.0)) return false;
  PointQueryData data{mesh.get(), q, radius * radius, false};
  RTCPointQuery query;
  query.x = static_cast<float>(q.x);
  query.y = static_cast<float>(q.y);
  query.z = static_cast<float>(q.z);
  query.time = 0.0f;
  // Enlarged so float rounding of the query never culls a triangle within `radius`; the
  // callback decides in double.
  query.radius = static_cast<float>(radius * (1.0 + 1e-5) + 1e-6 * delta);
  RTCPointQueryContext context;
  rtcInitPointQueryContext(&context);
  rtcPointQuery(plain->get(), &query, &context, &PointQueryCallback, &data);
  return data.found;
}

bool AccessibilityOracle::Impl::HolderClear(const Vec3& centre, const Vec3& d) const {
  const Vec3 start = centre + d * tool.length;
  if (Overlaps(start, holder_clearance)) return false;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRay ray = MakeRay(start, d, 0.0f, kInfinity);
  rtcOccluded1(HolderScene(), &context, &ray);
  return ray.tfar != -kInfinity;
}

absl::Status AccessibilityOracle::Impl::BuildPlainScene(const StopToken& stop) {
  RTCDevice rtc_device = device.get();
  plain = std::make_unique<EmbreeScene>(rtc_device);
  // When the tool and the holder have inflated scenes of their own, the plain triangles answer
  // only point queries, whose callback decides in double: the compact layout (indices instead of
  // copied vertices) changes which nodes are visited, never an answer, and holds about 11 bytes
  // less per face. When rays use this scene (r_s = 0, or R_s = 0 with a holder) it keeps the
  // default layout, whose float intersection they were checked with.
  const bool rays_here = clearance == 0.0 || (HasHolder() && holder_clearance == 0.0);
  if (!rays_here) rtcSetSceneFlags(plain->get(), RTC_SCENE_FLAG_COMPACT);
  // Indices shared with the oracle's mesh (the oracle keeps it alive).
  visibility_internal::PlainTriangleOptions plain_options;
  plain_options.share_indices = true;
  if (!visibility_internal::AttachPlainTriangles(rtc_device, plain->get(), *mesh, plain_options, stop)) {
    SP_RETURN_IF_ERROR(device.TakeError("AccessibilityOracle: triangles"));
    return absl::ResourceExhaustedError("AccessibilityOracle: could not allocate triangles");
  }
  return visibility_internal::CommitScene(device, plain->get(), stop, "AccessibilityOracle: plain scene");
}

absl::Status AccessibilityOracle::Impl::BuildInflatedScenes(const TriangleMesh& source, double extent,
                                                            const AccessSceneOptions& scene, const StopToken& stop) {
  SP_ASSIGN_OR_RETURN(std::vector<EdgeUse> uses, SortedEdgeUses(source, {}, stop));
  stats.two_sided = !visibility_internal::IsClosedConsistent(source, uses, stop);
  SP_RETURN_IF_ERROR(stop.Check());
  auto attach = [&](double radius, std::unique_ptr<EmbreeScene>* out,
                    visibility_internal::InflatedCounts* counts) -> absl::Status {
    *out = std::make_unique<EmbreeScene>(device.get());
    return visibility_internal::AttachInflated(device, out->get(), source, uses, radius, extent, stats.two_sided,
                                               scene.full_capsules, stop, counts);
  };
  visibility_internal::InflatedCounts counts;
  if (clearance > 0.0) {
    SP_RETURN_IF_ERROR(attach(clearance, &tool_scene, &counts));
    stats.triangles = counts.triangles;
    stats.capsules = counts.capsules;
    stats.spheres = counts.spheres;
    stats.strips = counts.strips;
    stats.patches = counts.patches;
    stats.culled_edges = counts.culled_edges;
    stats.culled_vertices = counts.culled_vertices;
  } else {
    stats.triangles = static_cast<int64_t>(source.faces.size());
  }
  if (holder_clearance > 0.0) {
    visibility_internal::InflatedCounts holder_counts;
    SP_RETURN_IF_ERROR(attach(holder_clearance, &holder_scene, &holder_counts));
  }
  // The edge table is not needed by the commits, whose BVH builds are the peak of memory.
  std::vector<EdgeUse>().swap(uses);
  for (const std::unique_ptr<EmbreeScene>* inflated : {&tool_scene, &holder_scene}) {
    if (*inflated == nullptr) continue;
    SP_RETURN_IF_ERROR(visibility_internal::CommitScene(device, (*inflated)->get(), stop,
                                                        "AccessibilityOracle: inflated scene commit"));
  }
  return absl::OkStatus();
}

AccessibilityOracle::AccessibilityOracle(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
AccessibilityOracle::~AccessibilityOracle() = default;

const ToolSpec& AccessibilityOracle::tool() const { return impl_->tool; }
double AccessibilityOracle::tolerance() const { return impl_->delta; }
double AccessibilityOracle::clearance_radius() const { return impl_->clearance; }
double AccessibilityOracle::holder_clearance_radius() const { return impl_->holder_clearance; }
double AccessibilityOracle::centre_offset() const { return impl_->offset; }
double AccessibilityOracle::grazing_slope() const { return impl_->grazing_slope; }
bool AccessibilityOracle::Facing(const Vec3& unit_direction, const Vec3& unit_normal) const {
  return Dot(unit_direction, unit_normal) >= -impl_->grazing_slope;
}
const AccessSceneStats& AccessibilityOracle::stats() const { return impl_->stats; }

absl::StatusOr<std::unique_ptr<AccessibilityOracle>> AccessibilityOracle::Build(const TriangleMesh& mesh,
                                                                                const ToolSpec& tool,
                                                                                const AccessTolerance& tolerance,
                                                                                const StopToken& stop) {
  return Build(mesh, tool, tolerance, AccessSceneOptions{}, stop);
}

absl::StatusOr<std::unique_ptr<AccessibilityOracle>> AccessibilityOracle::Build(const TriangleMesh& mesh,
                                                                                const ToolSpec& tool,
                                                                                const AccessTolerance& tolerance,
                                                                                const AccessSceneOptions& scene,
                                                                                const StopToken& stop) {
  // `mesh` is borrowed for the build only; the plain scene's task makes the oracle's copy.
  return BuildShared(std::shared_ptr<const TriangleMesh>(std::shared_ptr<void>(), &mesh), /*copy_mesh=*/true, tool,
                     tolerance, scene, stop);
}

absl::StatusOr<std::unique_ptr<AccessibilityOracle>> AccessibilityOracle::Build(
    std::shared_ptr<const TriangleMesh> shared_mesh, const ToolSpec& tool, const AccessTolerance& tolerance,
    const AccessSceneOptions& scene, const StopToken& stop) {
  return BuildShared(std::move(shared_mesh), /*copy_mesh=*/false, tool, tolerance, scene, stop);
}

absl::StatusOr<std::unique_ptr<AccessibilityOracle>> AccessibilityOracle::BuildShared(
    std::shared_ptr<const TriangleMesh> shared_mesh, bool copy_mesh, const ToolSpec& tool,
    const AccessTolerance& tolerance, const AccessSceneOptions& scene, const StopToken& stop) {
  if (shared_mesh == nullptr) return absl::InvalidArgumentError("AccessibilityOracle: no mesh");
  const TriangleMesh& mesh = *shared_mesh;
  SP_RETURN_IF_ERROR(ValidateToolSpec(tool));
  auto finite_nonneg = [](double v) { return std::isfinite(v) && v >= 0.0; };
  if (!finite_nonneg(tolerance.relative_to_radius) || !finite_nonneg(tolerance.relative_to_extent) ||
      !finite_nonneg(tolerance.absolute) || tolerance.relative_to_radius >= 1.0) {
    return absl::InvalidArgumentError("AccessTolerance: every field must be finite and >= 0, relative_to_radius < 1");
  }
  if (mesh.faces.empty()) return absl::InvalidArgumentError("the mesh has no faces");
  SP_RETURN_IF_ERROR(visibility_internal::ValidateMesh(mesh, stop));
  SP_RETURN_IF_ERROR(stop.Check());

  try {
    auto impl = std::make_unique<Impl>();
    SP_RETURN_IF_ERROR(impl->device.TakeError("AccessibilityOracle"));
    impl->tool = tool;
    SP_ASSIGN_OR_RETURN(const double extent, Extent(mesh, stop));
    impl->delta = std::max(
        {tolerance.relative_to_radius * tool.radius, tolerance.relative_to_extent * extent, tolerance.absolute});
    if (!(impl->delta > 0.0)) {
      // A single point or all-zero tolerances: keep a positive offset so rays never start on
      // their own face.
      impl->delta = std::max(1e-12, 1e-7 * extent);
    }
    impl->clearance = std::max(tool.radius - impl->delta, 0.0);
    impl->offset = std::max(tool.radius, impl->delta);
    impl->holder_clearance = impl->HasHolder() ? std::max(tool.holder_radius - impl->delta, 0.0) : 0.0;
    // Condition 1 within the tolerance (docs/ACCESSIBILITY.md): a tool sloping into its own
    // face by at most delta / D sinks at most delta into it over any travel within the part.
    const double diameter = PlacementFreeDiameter(mesh);
    impl->grazing_slope = diameter > 0.0 ? impl->delta / diameter : 0.0;
    // Three independent builds run concurrently (oneTBB tasks in the caller's arena), so that the
    // serial phases of each (Embree's commits, the concatenations of the pieces) overlap with
    // the others' parallel work. Each writes only its own members of `impl`.
    absl::Status tree_status, plain_status, inflated_status;
    tbb::parallel_invoke(
        [&] {
          if (!scene.support_plane_culling) return;
          absl::StatusOr<std::unique_ptr<visibility_internal::VertexBoxTree>> tree =
              visibility_internal::VertexBoxTree::Create(mesh, stop);
          if (tree.ok()) {
            impl->vertex_tree = *std::move(tree);
          } else {
            tree_status = tree.status();
          }
        },
        [&] {
          impl->mesh = copy_mesh ? std::make_shared<const TriangleMesh>(mesh) : shared_mesh;
          plain_status = impl->BuildPlainScene(stop);
        },
        [&] { inflated_status = impl->BuildInflatedScenes(mesh, extent, scene, stop); });
    SP_RETURN_IF_ERROR(inflated_status);
    SP_RETURN_IF_ERROR(tree_status);
    SP_RETURN_IF_ERROR(plain_status);
    return std::unique_ptr<AccessibilityOracle>(new AccessibilityOracle(std::move(impl)));
  } catch (const std::bad_alloc&) {
    return absl::ResourceExhaustedError("AccessibilityOracle: out of memory building the scenes");
  }
}

bool AccessibilityOracle::StartClear(const Vec3& point, const Vec3& normal) const {
  if (!IsFinite(point) || !IsFinite(normal)) return false;
  // No tangent-plane test here: one point query costs less than the test's tree walk.
  return !impl_->Overlaps(point + Normalized(normal) * impl_->offset, impl_->clearance);
}

bool AccessibilityOracle::BelowTangentPlane(const Vec3& point, const Vec3& normal) const {
  const Vec3 n = Normalized(normal);
  if (!IsFinite(point) || SquaredNorm(n) == 0.0 || !IsFinite(n)) return false;
  return impl_->BelowPlane(point, n);
}

bool AccessibilityOracle::Accessible(const Vec3& point, const Vec3& normal, const Vec3& direction) const {
  uint8_t out = 0;
  AccessibleDirections(point, normal, &direction, 1, &out);
  return out != 0;
}

void AccessibilityOracle::AccessibleDirections(const Vec3& point, const Vec3& normal, const Vec3* directions,
                                               int64_t count, uint8_t* out) const {
  std::fill(out, out + count, uint8_t{0});
  const Vec3 n = Normalized(normal);
  if (!IsFinite(point) || SquaredNorm(n) == 0.0 || !IsFinite(n)) return;
  const Vec3 centre = point + n * impl_->offset;
  if (impl_->SettledByPlane(point, n, centre, directions, count, /*unit=*/false, out)) return;
  if (impl_->Overlaps(centre, impl_->clearance)) return;  // accessible from nowhere
  impl_->TraceFromClearStart(n, centre, directions, count, /*unit=*/false, out);
}

bool AccessibilityOracle::StartClearAndAccessibleDirections(const Vec3& point, const Vec3& normal,
                                                            const Vec3* directions, int64_t count, uint8_t* out) const {
  return impl_->StartClearAndAccessible(point, normal, directions, count, /*unit=*/false, out);
}

bool AccessibilityOracle::StartClearAndAccessibleUnitDirections(const Vec3& point, const Vec3& normal,
                                                                const Vec3* units, int64_t count, uint8_t* out) const {
  return impl_->StartClearAndAccessible(point, normal, units, count, /*unit=*/true, out);
}

bool AccessibilityOracle::Impl::StartClearAndAccessible(const Vec3& point, const Vec3& normal, const Vec3* directions,
                                                        int64_t count, bool unit, uint8_t* out) const {
  std::fill(out, out + count, uint8_t{0});
  // StartClear(point, normal) ...
  if (!IsFinite(point) || !IsFinite(normal)) return false;
  const Vec3 n = Normalized(normal);
  const Vec3 centre = point + n * offset;
  // ... then AccessibleDirections(point, normal, ...) without its start check, which asks the
  // same question about the same centre. A part below the tangent plane keeps the start clear,
  // so when that test is asked and succeeds the point query is not needed.
  const bool usable_n = SquaredNorm(n) != 0.0 && IsFinite(n);
  if (usable_n && SettledByPlane(point, n, centre, directions, count, unit, out)) return true;
  if (Overlaps(centre, clearance)) return false;
  if (!usable_n) return true;
  TraceFromClearStart(n, centre, directions, count, unit, out);
  return true;
}

// The tangent-plane test costs about as much as a few rays when it succeeds
// (BM_TangentPlaneTest), so it runs only for calls with enough directions to pay for it.
constexpr int64_t kMinDirectionsForPlaneTest = 4;

void AccessibilityOracle::Impl::FillSettled(const Vec3& n, const Vec3& centre, const Vec3* directions, int64_t count,
                                            bool unit, uint8_t* out) const {
  // The ball centre moves at height >= offset over a part that stays below offset - r_s, for
  // d . n >= 0. Directions sloping into the face within the grazing slope sink below that
  // height and are traced (the start is clear).
  Vec3 d;
  bool grazing = false;
  for (int64_t i = 0; i < count; ++i) {
    const bool facing = unit ? FacingUnit(d = directions[i], n) : Facing(directions[i], n, &d);
    if (!facing) continue;
    if (Dot(d, n) >= 0.0) {
      out[i] = Accept(centre, d);
    } else {
      grazing = true;
    }
  }
  if (!grazing) return;
  std::vector<Vec3> band;
  std::vector<int64_t> slots;
  for (int64_t i = 0; i < count; ++i) {
    const bool facing = unit ? FacingUnit(d = directions[i], n) : Facing(directions[i], n, &d);
    if (facing && Dot(d, n) < 0.0) {
      band.push_back(d);
      slots.push_back(i);
    }
  }
  std::vector<uint8_t> traced(band.size());
  TraceFromClearStart(n, centre, band.data(), static_cast<int64_t>(band.size()), /*unit=*/true, traced.data());
  for (size_t k = 0; k < band.size(); ++k) out[slots[k]] = traced[k];
}

bool AccessibilityOracle::Impl::SettledByPlane(const Vec3& point, const Vec3& n, const Vec3& centre,
                                               const Vec3* directions, int64_t count, bool unit, uint8_t* out) const {
  if (count < kMinDirectionsForPlaneTest || !BelowPlane(point, n)) return false;
  FillSettled(n, centre, directions, count, unit, out);
  return true;
}

AccessStart AccessibilityOracle::PrepareStart(const Vec3& point, const Vec3& normal) const {
  AccessStart start;
  start.point = point;
  start.n = Normalized(normal);
  start.centre = point + start.n * impl_->offset;
  start.usable = IsFinite(point) && SquaredNorm(start.n) != 0.0 && IsFinite(start.n);
  return start;
}

void AccessibilityOracle::AccessibleUnitDirections(AccessStart& start, const Vec3* units, int64_t count,
                                                   uint8_t* out) const {
  // AccessibleDirections step by step, each test's answer kept in `start`.
  std::fill(out, out + count, uint8_t{0});
  if (!start.usable) return;
  if (count >= kMinDirectionsForPlaneTest) {
    if (impl_->BelowPlane(start)) {
      impl_->FillSettled(start.n, start.centre, units, count, /*unit=*/true, out);
      return;
    }
  }
  if (!StartClear(start)) return;  // accessible from nowhere
  impl_->TraceFromClearStart(start.n, start.centre, units, count, /*unit=*/true, out);
}

bool AccessibilityOracle::StartClear(AccessStart& start) const {
  if (start.start_clear < 0) {
    // As StartClear(point, normal): a non-finite point or normal has no clear start.
    const bool finite = IsFinite(start.point) && IsFinite(start.n);
    start.start_clear = finite && !impl_->Overlaps(start.centre, impl_->clearance) ? 1 : 0;
  }
  return start.start_clear != 0;
}

bool AccessibilityOracle::StartClearForCall(AccessStart& start, int64_t call_count) const {
  if (start.start_clear < 0 && start.usable && call_count >= kMinDirectionsForPlaneTest) {
    if (impl_->BelowPlane(start)) start.start_clear = 1;
  }
  return StartClear(start);
}

void AccessibilityOracle::AccessibleAlong(AccessStart* const* starts, const int64_t* call_counts, int64_t m,
                                          const Vec3& unit, uint8_t* out) const {
  // AccessibleUnitDirections' steps for each start, its rays gathered into streams.
  const float t_far = impl_->tool.length > 0.0 ? static_cast<float>(impl_->tool.length) : kInfinity;
  constexpr int kChunk = 64;
  RTCRay rays[kChunk];
  int64_t slots[kChunk];
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  // FacingUnit(unit, n) with its tests of `unit` alone made once.
  const bool usable_unit = SquaredNorm(unit) != 0.0 && IsFinite(unit);
  int64_t i = 0;
  while (i < m) {
    int k = 0;
    for (; i < m && k < kChunk; ++i) {
      out[i] = 0;
      AccessStart& start = *starts[i];
      if (!start.usable) continue;
      const double along = Dot(unit, start.n);
      const bool facing = usable_unit && along >= -impl_->grazing_slope;
      if (call_counts[i] >= kMinDirectionsForPlaneTest) {
        if (impl_->BelowPlane(start)) {
          // Settled for d . n >= 0; a grazing direction is traced (FillSettled).
          if (facing && along >= 0.0) {
            out[i] = impl_->Accept(start.centre, unit);
            continue;
          }
          if (!facing) continue;
          start.start_clear = 1;  // the part below the tangent plane keeps the start clear
        }
      }
      if (!StartClear(start) || !facing) continue;
      rays[k] = MakeRay(start.centre, unit, 0.0f, t_far);
      slots[k] = i;
      ++k;
    }
    if (k == 0) continue;
    if (k == 1) {
      rtcOccluded1(impl_->ToolScene(), &context, &rays[0]);
    } else {
      rtcOccluded1M(impl_->ToolScene(), &context, rays, k, sizeof(RTCRay));
    }
    for (int j = 0; j < k; ++j) {
      if (rays[j].tfar != -kInfinity) out[slots[j]] = impl_->Accept(starts[slots[j]]->centre, unit);
    }
  }
}

void AccessibilityOracle::Impl::TraceFromClearStart(const Vec3& n, const Vec3& centre, const Vec3* directions,
                                                    int64_t count, bool unit, uint8_t* out) const {
  const float t_far = tool.length > 0.0 ? static_cast<float>(tool.length) : kInfinity;

  // Streams of up to kChunk rays: rtcOccluded1M amortises the per-call cost of single rays.
  constexpr int kChunk = 64;
  RTCRay rays[kChunk];
  int64_t slots[kChunk];
  Vec3 units[kChunk];
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  int64_t i = 0;
  while (i < count) {
    int m = 0;
    Vec3 d;
    for (; i < count && m < kChunk; ++i) {
      if (!(unit ? FacingUnit(d = directions[i], n) : Facing(directions[i], n, &d))) continue;
      rays[m] = MakeRay(centre, d, 0.0f, t_far);
      slots[m] = i;
      units[m] = d;
      ++m;
    }
    if (m == 0) continue;
    if (m == 1) {
      rtcOccluded1(ToolScene(), &context, &rays[0]);
    } else {
      rtcOccluded1M(ToolScene(), &context, rays, m, sizeof(RTCRay));
    }
    for (int k = 0; k < m; ++k) {
      if (rays[k].tfar != -kInfinity) out[slots[k]] = Accept(centre, units[k]);  // -inf: blocked
    }
  }
}

absl::Status AccessibilityOracle::AccessibleBatch(const std::vector<AccessQuery>& queries, std::vector<uint8_t>* out,
                                                  const StopToken& stop) const {
  out->assign(queries.size(), 0);
  return ParallelForChunks(queries.size(), 512, stop, [&](size_t begin, size_t end) {
    for (size_t i = begin; i != end; ++i) {
      const AccessQuery& q = queries[i];
      (*out)[i] = Accessible(q.point, q.normal, q.direction) ? 1 : 0;
    }
  });
}

}  // namespace sp
