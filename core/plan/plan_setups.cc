#include "core/plan/plan_setups.h"

#include <algorithm>
#include <cstdint>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/common/status_macros.h"
#include "core/plan/direction_search.h"
#include "core/plan/face_assignment.h"
#include "core/plan/local_refinement.h"
#include "core/plan/mhp_stage.h"
#include "core/plan/more_setups.h"
#include "core/plan/plan_context.h"
#include "core/plan/plan_ranking.h"
#include "core/plan/plan_report.h"
#include "core/plan/stage_clock.h"
#include "core/plan/visibility_stage.h"

namespace sp {
namespace {

using plan_internal::CandidateDirections;
using plan_internal::PlanCache;
using plan_internal::PlanScene;
using plan_internal::PlanScore;
using plan_internal::StageClock;

// How many of the best sample-level plans the local refinement starts from.
constexpr size_t kRefinedPlans = 1;

// One plan of the face-level short list.
struct Shortlisted {
  std::vector<Vec3> directions;
  std::vector<uint8_t> frame;
  int refined_from = -1;  // index of the plan this one refines, or -1
  FaceAssignment faces;
};

std::vector<uint8_t> FrameFlags(const CandidateDirections& cands, const std::vector<Vec3>& directions) {
  std::vector<uint8_t> out;
  for (const Vec3& d : directions) {
    uint8_t f = 0;
    for (size_t c = 0; c < cands.directions.size(); ++c) {
      if (cands.frame[c] && cands.directions[c] == d) f = 1;
    }
    out.push_back(f);
  }
  return out;
}

Shortlisted FromPicks(const CandidateDirections& cands, const std::vector<int>& picks) {
  Shortlisted s;
  for (int c : picks) {
    s.directions.push_back(cands.directions[c]);
    s.frame.push_back(cands.frame[c]);
  }
  return s;
}

PlanScore FaceScore(const Shortlisted& s) {
  int frames = 0;
  for (uint8_t f : s.frame) frames += f;
  return {s.faces.assigned_area, s.faces.served_quality, frames};
}

// Sample-level plans of one or two setups (with auto: one when one reaches what any candidate
// does within the tolerance, else two), best first; `distinct` of them distinct.
std::vector<std::vector<int>> SamplePlans(const PlanScene& ctx, const CandidateDirections& cands,
                                          const PlanOptions& options, const StopToken& stop) {
  const int distinct = std::max(1, options.alternatives);
  if (options.auto_setups) {
    double total = 0.0;
    for (double w : ctx.samples.weights) total += w;
    const double servable = plan_internal::ServableWeight(ctx, cands);
    std::vector<std::vector<int>> singles = plan_internal::SearchPlans(ctx, cands, 1, distinct, stop);
    if (!singles.empty() &&
        plan_internal::ScorePicks(ctx, cands, singles[0]).covered >= servable - kCoverageTolerance * total) {
      return singles;
    }
    return plan_internal::SearchPlans(ctx, cands, 2, distinct, stop);
  }
  return plan_internal::SearchPlans(ctx, cands, std::min(options.setups, 2), distinct, stop);
}

std::string DescribeDirections(const std::vector<Vec3>& d) {
  std::string out;
  for (const Vec3& v : d) absl::StrAppendFormat(&out, "%s(%.3f, %.3f, %.3f)", out.empty() ? "" : " ", v.x, v.y, v.z);
  return out;
}

// What the search steps leave for the exact check on the faces.
struct Shortlist {
  CandidateDirections cands;
  std::vector<Shortlisted> plans;  // best first by the sample-level search; refinements after
};

// The face-level choice among the short list.
struct Choice {
  std::vector<Shortlisted> plans;  // the short list, each with its face assignment
  Shortlisted chosen;
  std::vector<size_t> ranked_input;  // the short-listed plans that were ranked (indices)
  std::vector<size_t> order;         // ranks of ranked_input, best first
};

// What is planned: the faces, the valid ones and their area.
struct PartCounts {
  int64_t faces = 0;
  int64_t valid_faces = 0;
  double valid_area = 0.0;
};

PartCounts CountPart(const PlanScene& scene) {
  const std::vector<bool>& valid = scene.faces.valid;
  PartCounts out;
  out.faces = static_cast<int64_t>(valid.size());
  out.valid_faces = std::count(valid.begin(), valid.end(), true);
  for (size_t f = 0; f < valid.size(); ++f) {
    if (valid[f]) out.valid_area += scene.faces.areas[f];
  }
  return out;
}

// Tang & Liu 2005, §4-5: the exact MHP of the samples' clusters and their duals. Its directions
// join the candidates; its clusters and duals are reported.
absl::StatusOr<plan_internal::MhpStageResult> SolveMhp(const PlanScene& scene, const PlanOptions& options,
                                                       const StopToken& stop, StageClock& clock) {
  clock.Begin("mhp");
  SP_ASSIGN_OR_RETURN(plan_internal::MhpStageResult mhp, SolveTwoSetups(scene, scene.reachable, options, stop));
  clock.End();
  return mhp;
}

// Coverage first (docs/MHP.md): the candidates and the best sample-level plans over them, grown to
// K setups where asked, then the local refinement of the best.
absl::StatusOr<Shortlist> ShortlistPlans(const PlanScene& scene, PlanCache& cache,
                                         const plan_internal::MhpStageResult& mhp, const PlanOptions& options,
                                         const StopToken& stop, StageClock& clock) {
  Shortlist out;
  clock.Begin("search");
  std::vector<Vec3> engine = {mhp.directions[0], mhp.directions[1]};
  for (const Vec3& d : mhp.more_directions) engine.push_back(d);
  SP_ASSIGN_OR_RETURN(std::vector<Vec3> frame, plan_internal::FrameDirections(scene.faces, scene.part_frame, stop));
  SP_ASSIGN_OR_RETURN(out.cands, plan_internal::BuildCandidates(scene, cache, frame, engine, stop));
  std::vector<std::vector<int>> picks = SamplePlans(scene, out.cands, options, stop);
  SP_RETURN_IF_ERROR(stop.Check());
  clock.End();

  if (options.setups > 2 || options.auto_setups) {
    clock.Begin("more_setups");
    for (size_t k = 0; k < picks.size(); ++k) {
      if (options.auto_setups && picks[k].size() < 2) continue;
      picks[k] = plan_internal::AddSetups(scene, out.cands, picks[k], options.auto_setups ? kMaxSetups : options.setups,
                                          options.auto_setups, stop);
      SP_RETURN_IF_ERROR(stop.Check());
      clock.Report(static_cast<double>(k + 1) / static_cast<double>(picks.size()));
    }
    clock.End();
  }
  for (const auto& p : picks) out.plans.push_back(FromPicks(out.cands, p));

  if (options.refine && !picks.empty()) {
    clock.Begin("refine");
    const size_t sources = std::min<size_t>(kRefinedPlans, picks.size());
    for (size_t k = 0; k < sources; ++k) {
      Shortlisted refined = out.plans[k];
      plan_internal::SampleService service = plan_internal::ServiceOf(out.cands, picks[k], scene.reachable.size());
      SP_ASSIGN_OR_RETURN(refined.directions,
                          RefineDirections(scene, cache, refined.directions, std::move(service), stop, clock));
      if (refined.directions == out.plans[k].directions) continue;
      refined.frame = FrameFlags(out.cands, refined.directions);
      refined.refined_from = static_cast<int>(k);
      out.plans.push_back(std::move(refined));
    }
    clock.End();
  }
  return out;
}

// Every short-listed plan exactly on the faces (the face rows of all their directions traced in
// one pass, one start check per face), ranked (plan_ranking.h). A refinement replaces its source
// only when it covers no less and serves better, exactly. With no plan, every valid face stays
// unassigned.
absl::StatusOr<Choice> ChooseOnFaces(const PlanScene& scene, PlanCache& cache, std::vector<Shortlisted> shortlist,
                                     const SetupPlan& plan, const StopToken& stop, FaceRowCache& face_rows) {
  std::vector<Vec3> all;
  for (const Shortlisted& s : shortlist) all.insert(all.end(), s.directions.begin(), s.directions.end());
  SP_RETURN_IF_ERROR(FillFaceRows(scene.faces, *scene.oracle, all, stop, &face_rows, &cache.rays));
  for (Shortlisted& s : shortlist) {
    SP_ASSIGN_OR_RETURN(s.faces, AssignFaces(scene.faces, *scene.oracle, s.directions, stop, &face_rows));
  }
  Choice out;
  out.plans = std::move(shortlist);
  const std::vector<Shortlisted>& assigned = out.plans;
  for (size_t k = 0; k < assigned.size(); ++k) {
    const Shortlisted& s = assigned[k];
    if (s.refined_from >= 0) {
      const Shortlisted& source = assigned[s.refined_from];
      if (!(s.faces.served_quality > source.faces.served_quality &&
            s.faces.assigned_area >= source.faces.assigned_area)) {
        continue;
      }
    }
    out.ranked_input.push_back(k);
  }
  std::vector<PlanScore> scores;
  for (size_t k : out.ranked_input) scores.push_back(FaceScore(assigned[k]));
  out.order = plan_internal::RankPlans(scores, plan.total_area);
  if (!out.order.empty()) out.chosen = assigned[out.ranked_input[out.order[0]]];
  if (out.chosen.directions.empty()) {
    out.chosen.faces.face_setup = plan.face_setup;
    for (size_t f = 0; f < scene.faces.valid.size(); ++f) {
      if (!scene.faces.valid[f]) out.chosen.faces.face_setup[f] = kInvalidFace;
    }
  }
  return out;
}

std::vector<int32_t> UnassignedFaces(const Shortlisted& plan) {
  std::vector<int32_t> out;
  for (size_t f = 0; f < plan.faces.face_setup.size(); ++f) {
    if (plan.faces.face_setup[f] == kUnassignedFace) out.push_back(static_cast<int32_t>(f));
  }
  return out;
}

// `--setups auto`: faces still unreached that some candidate reaches get more setups (the plan
// is returned as it is when none is added).
absl::StatusOr<Shortlisted> CoverLeftovers(const PlanScene& scene, PlanCache& cache, const CandidateDirections& cands,
                                           Shortlisted chosen, double total_area, const StopToken& stop,
                                           StageClock& clock, FaceRowCache& face_rows) {
  const std::vector<int32_t> unassigned = UnassignedFaces(chosen);
  if (chosen.directions.empty() || unassigned.empty()) return chosen;
  clock.Begin("cover_leftover");
  double left = 0.0;
  SP_ASSIGN_OR_RETURN(std::vector<int> added,
                      plan_internal::CoverLeftoverFaces(scene, cache, cands, unassigned, chosen.directions.size(),
                                                        kMaxSetups, kCoverageTolerance * total_area, stop, &left));
  if (!added.empty()) {
    for (int c : added) {
      chosen.directions.push_back(cands.directions[c]);
      chosen.frame.push_back(cands.frame[c]);
    }
    chosen.refined_from = -1;
    SP_ASSIGN_OR_RETURN(chosen.faces, AssignFaces(scene.faces, *scene.oracle, chosen.directions, stop, &face_rows));
  }
  clock.End();
  return chosen;
}

struct Unreachable {
  std::vector<int32_t> faces;
  double area = 0.0;
};

// The faces no candidate direction reaches (only the unassigned ones need checking), with their
// area.
absl::StatusOr<Unreachable> FindUnreachable(const PlanScene& scene, PlanCache& cache, const CandidateDirections& cands,
                                            const Shortlisted& chosen, const StopToken& stop) {
  const std::vector<int32_t> unassigned = UnassignedFaces(chosen);
  const std::vector<Vec3>& any_directions = cands.directions.empty() ? scene.directions : cands.directions;
  SP_ASSIGN_OR_RETURN(std::vector<uint8_t> reachable,
                      ReachableFromAny(scene.faces, *scene.oracle, unassigned, any_directions, stop, &cache.rays));
  Unreachable out;
  for (size_t i = 0; i < unassigned.size(); ++i) {
    if (reachable[i]) continue;
    out.faces.push_back(unassigned[i]);
    out.area += scene.faces.areas[unassigned[i]];
  }
  return out;
}

// The distinct runners-up of the ranking, up to options.alternatives.
std::vector<PlanAlternative> ListAlternatives(const Choice& choice, const Shortlisted& chosen,
                                              const PlanOptions& options, const PartFrame& part_frame,
                                              double total_area) {
  std::vector<PlanAlternative> out;
  std::vector<std::vector<Vec3>> listed;
  for (size_t k : choice.order) {
    if (static_cast<int>(out.size()) >= options.alternatives) break;
    const Shortlisted& s = k == choice.order[0] ? chosen : choice.plans[choice.ranked_input[k]];
    bool distinct = true;
    for (const auto& other : listed) distinct = distinct && plan_internal::DistinctPlans(s.directions, other);
    if (!distinct) continue;
    listed.push_back(s.directions);
    out.push_back(plan_internal::MakeAlternative(part_frame, s.directions, s.frame, s.faces, total_area));
  }
  return out;
}

std::string SelectionNote(const Shortlist& shortlist, const Choice& choice, const Shortlisted& chosen,
                          const PlanScene& scene) {
  int frames = 0;
  for (uint8_t f : chosen.frame) frames += f;
  return absl::StrFormat(
      "coverage first over %d candidate directions (%d sampled, the part's axes and largest planar-face "
      "normals, the MHP directions); %d plans checked exactly on the faces; %d of %d chosen directions are "
      "frame directions: %s",
      shortlist.cands.directions.size(), scene.directions.size(), choice.ranked_input.size(), frames,
      chosen.directions.size(), DescribeDirections(chosen.directions));
}

}  // namespace

absl::StatusOr<SetupPlan> PlanSetups(const LoadedMesh& loaded, const PlanOptions& options, const StopToken& stop,
                                     Progress* progress) {
  SP_RETURN_IF_ERROR(ValidatePlanOptions(options, loaded));
  SP_RETURN_IF_ERROR(stop.Check());
  SetupPlan plan;
  StageClock clock(&plan.stats, progress);
  SP_ASSIGN_OR_RETURN(PlanScene scene, plan_internal::RunVisibilityStage(loaded, options, stop, clock));
  PlanCache cache;
  const PartCounts counts = CountPart(scene);
  plan.face_setup.assign(loaded.mesh.faces.size(), kUnassignedFace);
  plan.stats.faces = counts.faces;
  plan.stats.valid_faces = counts.valid_faces;
  plan.stats.samples = scene.samples.size();
  plan.stats.directions = static_cast<int64_t>(scene.directions.size());
  plan.total_area = counts.valid_area;

  Shortlist shortlist;
  std::vector<SphericalPolygon> duals;
  if (!scene.reachable.empty()) {
    SP_ASSIGN_OR_RETURN(plan_internal::MhpStageResult mhp, SolveMhp(scene, options, stop, clock));
    plan.mhp_feasible = mhp.feasible;
    plan.mhp_note = mhp.note;
    plan.clusters = std::move(mhp.clusters);
    plan.stats.clusters = static_cast<int64_t>(plan.clusters.size());
    duals = std::move(mhp.duals);
    SP_ASSIGN_OR_RETURN(shortlist, ShortlistPlans(scene, cache, mhp, options, stop, clock));
  } else {
    plan.mhp_feasible = false;
    plan.mhp_note = "no sample is accessible from any sampled direction with this tool";
  }

  clock.Begin("assign");
  FaceRowCache face_rows;
  SP_ASSIGN_OR_RETURN(Choice choice, ChooseOnFaces(scene, cache, std::move(shortlist.plans), plan, stop, face_rows));
  // The unrefined answer: the chosen plan's source when it is a refinement.
  const Shortlisted& unrefined =
      choice.chosen.refined_from >= 0 ? choice.plans[choice.chosen.refined_from] : choice.chosen;
  plan.unrefined_directions = unrefined.directions;
  plan.unrefined_served_quality = unrefined.faces.served_quality;
  plan.unrefined_coverage = plan.total_area > 0 ? unrefined.faces.assigned_area / plan.total_area : 0.0;
  clock.End();

  Shortlisted chosen = choice.chosen;
  if (options.auto_setups) {
    SP_ASSIGN_OR_RETURN(chosen, CoverLeftovers(scene, cache, shortlist.cands, std::move(chosen), plan.total_area, stop,
                                               clock, face_rows));
  }

  clock.Begin("report");
  plan.face_setup = chosen.faces.face_setup;
  plan.served_quality = chosen.faces.served_quality;
  plan.assigned_area = chosen.faces.assigned_area;
  plan.coverage = plan.total_area > 0 ? plan.assigned_area / plan.total_area : 0.0;
  SP_ASSIGN_OR_RETURN(Unreachable unreachable, FindUnreachable(scene, cache, shortlist.cands, chosen, stop));
  plan.unreachable_faces = std::move(unreachable.faces);
  plan.unreachable_area = unreachable.area;
  plan.reachable_area = plan.total_area - plan.unreachable_area;
  // The last ray is cast: the scenes go before FillSetups allocates its edge table and patches,
  // which would otherwise sit on top of them at the plan's peak memory.
  scene.oracle.reset();
  plan.part_frame = scene.part_frame;
  SP_RETURN_IF_ERROR(
      plan_internal::FillSetups(loaded, scene.faces, options, chosen.directions, chosen.frame, face_rows, stop, plan));
  plan.objective = plan_internal::ClusterObjective(duals, chosen.directions, &plan.clusters);
  if (options.alternatives > 0)
    plan.alternatives = ListAlternatives(choice, chosen, options, plan.part_frame, plan.total_area);
  if (!chosen.directions.empty()) plan.selection_note = SelectionNote(shortlist, choice, chosen, scene);
  plan.stats.rays = scene.visibility_rays + cache.rays;
  clock.End();
  return plan;
}

}  // namespace sp
