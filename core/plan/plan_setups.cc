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
using plan_internal::PlanContext;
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
std::vector<std::vector<int>> SamplePlans(const PlanContext& ctx, const CandidateDirections& cands,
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

}  // namespace

absl::StatusOr<SetupPlan> PlanSetups(const LoadedMesh& loaded, const PlanOptions& options, const StopToken& stop,
                                     Progress* progress) {
  SP_RETURN_IF_ERROR(ValidatePlanOptions(options, loaded));
  SP_RETURN_IF_ERROR(stop.Check());
  SetupPlan plan;
  StageClock clock(&plan.stats, progress);
  PlanContext ctx;
  SP_RETURN_IF_ERROR(plan_internal::RunVisibilityStage(loaded, options, stop, clock, &ctx));
  const std::vector<bool>& valid = ctx.faces.valid;
  plan.face_setup.assign(loaded.mesh.faces.size(), kUnassignedFace);
  plan.stats.faces = static_cast<int64_t>(loaded.mesh.faces.size());
  plan.stats.valid_faces = std::count(valid.begin(), valid.end(), true);
  plan.stats.samples = ctx.samples.size();
  plan.stats.directions = static_cast<int64_t>(ctx.directions.size());
  for (size_t f = 0; f < valid.size(); ++f) {
    if (valid[f]) plan.total_area += ctx.faces.areas[f];
  }

  std::vector<Shortlisted> shortlist;
  CandidateDirections cands;
  std::vector<SphericalPolygon> duals;
  if (!ctx.reachable.empty()) {
    clock.Begin("mhp");
    SP_ASSIGN_OR_RETURN(plan_internal::MhpStageResult mhp, SolveTwoSetups(ctx, ctx.reachable, options, stop));
    plan.mhp_feasible = mhp.feasible;
    plan.mhp_note = mhp.note;
    plan.clusters = std::move(mhp.clusters);
    duals = std::move(mhp.duals);
    plan.stats.clusters = static_cast<int64_t>(plan.clusters.size());
    clock.End();

    clock.Begin("search");
    std::vector<Vec3> engine = {mhp.directions[0], mhp.directions[1]};
    for (const Vec3& d : mhp.more_directions) engine.push_back(d);
    SP_ASSIGN_OR_RETURN(std::vector<Vec3> frame, plan_internal::FrameDirections(ctx.faces, ctx.part_frame, stop));
    SP_ASSIGN_OR_RETURN(cands, plan_internal::BuildCandidates(ctx, frame, engine, stop));
    std::vector<std::vector<int>> picks = SamplePlans(ctx, cands, options, stop);
    SP_RETURN_IF_ERROR(stop.Check());
    clock.End();

    if (options.setups > 2 || options.auto_setups) {
      clock.Begin("more_setups");
      for (size_t k = 0; k < picks.size(); ++k) {
        if (options.auto_setups && picks[k].size() < 2) continue;
        picks[k] = plan_internal::AddSetups(ctx, cands, picks[k], options.auto_setups ? kMaxSetups : options.setups,
                                            options.auto_setups, stop);
        SP_RETURN_IF_ERROR(stop.Check());
        clock.Report(static_cast<double>(k + 1) / static_cast<double>(picks.size()));
      }
      clock.End();
    }
    for (const auto& p : picks) shortlist.push_back(FromPicks(cands, p));

    if (options.refine && !picks.empty()) {
      clock.Begin("refine");
      const size_t sources = std::min<size_t>(kRefinedPlans, picks.size());
      for (size_t k = 0; k < sources; ++k) {
        Shortlisted refined = shortlist[k];
        plan_internal::SampleService service = plan_internal::ServiceOf(cands, picks[k], ctx.reachable.size());
        SP_RETURN_IF_ERROR(RefineDirections(ctx, refined.directions, service, stop, clock));
        if (refined.directions == shortlist[k].directions) continue;
        refined.frame = FrameFlags(cands, refined.directions);
        refined.refined_from = static_cast<int>(k);
        shortlist.push_back(std::move(refined));
      }
      clock.End();
    }
  } else {
    plan.mhp_feasible = false;
    plan.mhp_note = "no sample is accessible from any sampled direction with this tool";
  }

  // Every short-listed plan exactly on the faces; the face rows of all their directions are
  // traced in one pass (one start check per face).
  clock.Begin("assign");
  FaceRowCache face_rows;
  {
    std::vector<Vec3> all;
    for (const Shortlisted& s : shortlist) all.insert(all.end(), s.directions.begin(), s.directions.end());
    SP_RETURN_IF_ERROR(FillFaceRows(ctx.faces, *ctx.oracle, all, stop, &face_rows, &ctx.rays));
  }
  for (Shortlisted& s : shortlist) {
    SP_ASSIGN_OR_RETURN(s.faces, AssignFaces(ctx.faces, *ctx.oracle, s.directions, stop, &face_rows));
  }
  // A refinement replaces its source only when it covers no less and serves better, exactly.
  std::vector<size_t> ranked_input;  // indices into shortlist
  for (size_t k = 0; k < shortlist.size(); ++k) {
    const Shortlisted& s = shortlist[k];
    if (s.refined_from >= 0) {
      const Shortlisted& source = shortlist[s.refined_from];
      if (!(s.faces.served_quality > source.faces.served_quality &&
            s.faces.assigned_area >= source.faces.assigned_area)) {
        continue;
      }
    }
    ranked_input.push_back(k);
  }
  std::vector<PlanScore> scores;
  for (size_t k : ranked_input) scores.push_back(FaceScore(shortlist[k]));
  const std::vector<size_t> order = plan_internal::RankPlans(scores, plan.total_area);
  Shortlisted chosen;
  if (!order.empty()) chosen = shortlist[ranked_input[order[0]]];
  if (chosen.directions.empty()) {
    chosen.faces.face_setup = plan.face_setup;
    for (size_t f = 0; f < valid.size(); ++f) {
      if (!valid[f]) chosen.faces.face_setup[f] = kInvalidFace;
    }
  }
  // The unrefined answer: the chosen plan's source when it is a refinement.
  const Shortlisted* unrefined = &chosen;
  if (chosen.refined_from >= 0) unrefined = &shortlist[chosen.refined_from];
  plan.unrefined_directions = unrefined->directions;
  plan.unrefined_served_quality = unrefined->faces.served_quality;
  plan.unrefined_coverage = plan.total_area > 0 ? unrefined->faces.assigned_area / plan.total_area : 0.0;
  clock.End();

  // `--setups auto`: faces still unreached that some candidate reaches get more setups.
  std::vector<int32_t> unassigned;
  auto collect_unassigned = [&] {
    unassigned.clear();
    for (size_t f = 0; f < chosen.faces.face_setup.size(); ++f) {
      if (chosen.faces.face_setup[f] == kUnassignedFace) unassigned.push_back(static_cast<int32_t>(f));
    }
  };
  collect_unassigned();
  if (options.auto_setups && !chosen.directions.empty() && !unassigned.empty()) {
    clock.Begin("cover_leftover");
    double left = 0.0;
    SP_ASSIGN_OR_RETURN(std::vector<int> added,
                        plan_internal::CoverLeftoverFaces(ctx, cands, unassigned, chosen.directions.size(), kMaxSetups,
                                                          kCoverageTolerance * plan.total_area, stop, &left));
    if (!added.empty()) {
      for (int c : added) {
        chosen.directions.push_back(cands.directions[c]);
        chosen.frame.push_back(cands.frame[c]);
      }
      chosen.refined_from = -1;
      SP_ASSIGN_OR_RETURN(chosen.faces, AssignFaces(ctx.faces, *ctx.oracle, chosen.directions, stop, &face_rows));
      collect_unassigned();
    }
    clock.End();
  }

  clock.Begin("report");
  plan.face_setup = chosen.faces.face_setup;
  plan.served_quality = chosen.faces.served_quality;
  plan.assigned_area = chosen.faces.assigned_area;
  plan.coverage = plan.total_area > 0 ? plan.assigned_area / plan.total_area : 0.0;
  // Unassigned faces: reachable from some candidate direction (just not the chosen ones), or from
  // none: only these need their whole set of directions checked.
  const std::vector<Vec3>& any_directions = cands.directions.empty() ? ctx.directions : cands.directions;
  SP_ASSIGN_OR_RETURN(std::vector<uint8_t> reachable,
                      ReachableFromAny(ctx.faces, *ctx.oracle, unassigned, any_directions, stop, &ctx.rays));
  for (size_t i = 0; i < unassigned.size(); ++i) {
    if (reachable[i]) continue;
    plan.unreachable_faces.push_back(unassigned[i]);
    plan.unreachable_area += ctx.faces.areas[unassigned[i]];
  }
  plan.reachable_area = plan.total_area - plan.unreachable_area;
  // The last ray is cast: the scenes go before FillSetups allocates its edge table and patches,
  // which would otherwise sit on top of them at the plan's peak memory.
  ctx.oracle.reset();
  plan.part_frame = ctx.part_frame;
  SP_RETURN_IF_ERROR(
      plan_internal::FillSetups(loaded, ctx.faces, options, chosen.directions, chosen.frame, face_rows, stop, plan));
  plan.objective = plan_internal::ClusterObjective(duals, chosen.directions, &plan.clusters);
  if (options.alternatives > 0) {
    std::vector<std::vector<Vec3>> listed;
    for (size_t k : order) {
      if (static_cast<int>(plan.alternatives.size()) >= options.alternatives) break;
      const Shortlisted& s = k == order[0] ? chosen : shortlist[ranked_input[k]];
      bool distinct = true;
      for (const auto& other : listed) distinct = distinct && plan_internal::DistinctPlans(s.directions, other);
      if (!distinct) continue;
      listed.push_back(s.directions);
      plan.alternatives.push_back(
          plan_internal::MakeAlternative(plan.part_frame, s.directions, s.frame, s.faces, plan.total_area));
    }
  }
  if (!chosen.directions.empty()) {
    int frames = 0;
    for (uint8_t f : chosen.frame) frames += f;
    plan.selection_note = absl::StrFormat(
        "coverage first over %d candidate directions (%d sampled, the part's axes and largest planar-face "
        "normals, the MHP directions); %d plans checked exactly on the faces; %d of %d chosen directions are "
        "frame directions: %s",
        cands.directions.size(), ctx.directions.size(), ranked_input.size(), frames, chosen.directions.size(),
        DescribeDirections(chosen.directions));
  }
  plan.stats.rays = ctx.rays;
  clock.End();
  return plan;
}

}  // namespace sp
