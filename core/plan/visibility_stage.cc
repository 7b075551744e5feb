#include "core/plan/visibility_stage.h"

#include <algorithm>

#include "core/common/status_macros.h"
#include "core/plan/plan_options.h"
#include "core/visibility/visibility_map.h"

namespace sp::plan_internal {
namespace {

// Visibility maps and cones of every sample, in chunks so progress can be reported and the stop
// token is honoured between chunks as well as inside them.
absl::Status ComputeCones(PlanScene& ctx, const DirectionSet& directions, int direction_count, StageClock& clock,
                          const StopToken& stop) {
  const int64_t n = ctx.samples.size();
  const int64_t chunk = std::max<int64_t>(1024, n / 20);
  ctx.cones.clear();
  ctx.cones.reserve(n);
  ctx.maps.clear();
  ctx.maps.reserve(n);
  ctx.directions = directions.directions();
  VisibilityMapOptions map_options;
  map_options.directions = direction_count;
  for (int64_t begin = 0; begin < n; begin += chunk) {
    const int64_t end = std::min(n, begin + chunk);
    SurfaceSamples part;
    part.points.assign(ctx.samples.points.begin() + begin, ctx.samples.points.begin() + end);
    part.normals.assign(ctx.samples.normals.begin() + begin, ctx.samples.normals.begin() + end);
    part.faces.assign(ctx.samples.faces.begin() + begin, ctx.samples.faces.begin() + end);
    part.weights.assign(ctx.samples.weights.begin() + begin, ctx.samples.weights.begin() + end);
    SP_ASSIGN_OR_RETURN(std::vector<VisibilityMap> maps,
                        ComputeVisibilityMaps(*ctx.oracle, part, directions, map_options, stop));
    // A map casts one ray per base direction in the sample's hemisphere, none when the start
    // ball already overlaps the part.
    for (size_t s = 0; s < maps.size(); ++s) {
      if (!maps[s].start_clear) continue;
      for (const Vec3& d : directions.directions()) ctx.visibility_rays += ctx.oracle->Facing(d, part.normals[s]);
    }
    SP_ASSIGN_OR_RETURN(std::vector<VisibilityCone> cones, FitVisibilityCones(maps, part, directions, stop));
    for (auto& c : cones) ctx.cones.push_back(std::move(c));
    for (auto& m : maps) ctx.maps.push_back(std::move(m));
    clock.Report(static_cast<double>(end) / static_cast<double>(n));
  }
  ctx.reachable.clear();
  for (int64_t s = 0; s < n; ++s) {
    if (!ctx.cones[s].accessible_from_nowhere) ctx.reachable.push_back(static_cast<int32_t>(s));
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<PlanScene> RunVisibilityStage(const LoadedMesh& loaded, const PlanOptions& options,
                                             const StopToken& stop, StageClock& clock) {
  PlanScene scene;
  const std::vector<bool> valid = ValidFaceMask(loaded.report);
  clock.Begin("sample");
  scene.faces = MakeFaceFrame(loaded.mesh, valid);
  scene.part_frame = ComputePartFrame(scene.faces);
  const int64_t valid_faces = std::count(valid.begin(), valid.end(), true);
  SamplingOptions sampling;
  sampling.seed = options.seed;
  sampling.samples = options.samples > 0 ? options.samples : (valid_faces > kAutoSampleLimit ? kAutoSampleLimit : 0);
  SP_ASSIGN_OR_RETURN(scene.samples, SampleSurface(loaded.mesh, valid, sampling, stop));
  clock.End();

  clock.Begin("scene");
  // PlanSetups drops the oracle before it returns, so the oracle can read the loaded mesh instead
  // of keeping its own copy (a non-owning pointer).
  const std::shared_ptr<const TriangleMesh> mesh(std::shared_ptr<void>(), &loaded.mesh);
  SP_ASSIGN_OR_RETURN(scene.oracle,
                      AccessibilityOracle::Build(mesh, options.tool, AccessTolerance{}, AccessSceneOptions{}, stop));
  clock.End();

  clock.Begin("visibility");
  const int direction_count = EffectiveDirections(options);
  // The sampled directions in the part's own frame, so that a turned part gets turned candidates.
  const PartFrame& frame = scene.part_frame;
  const DirectionSet directions(direction_count, 6, frame.x, frame.y, frame.z);
  SP_RETURN_IF_ERROR(ComputeCones(scene, directions, direction_count, clock, stop));
  clock.End();
  return scene;
}

}  // namespace sp::plan_internal
