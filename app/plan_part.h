// Planning a part as every front end does it (the CLI's `plan`, the service's plan calls): the plan
// of the part's mesh (core/plan, Tang & Liu 2005, §3-6), its results per B-rep face when the part
// came from STEP (core/cad), and its HTML page (core/render/page). The front ends load the part
// their own way (a file, an upload, packed arrays) and print or answer what this returns.
#ifndef SETUP_PLANNER_APP_PLAN_PART_H_
#define SETUP_PLANNER_APP_PLAN_PART_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/cad/cad_face_results.h"
#include "core/cad/load_part.h"
#include "core/common/progress.h"
#include "core/common/stop_token.h"
#include "core/plan/plan_options.h"
#include "core/plan/setup_plan.h"

namespace sp::app {

struct PartPlan {
  SetupPlan plan;
  // One per B-rep face (CadFaceResults) for a part with B-rep faces (STEP), else empty.
  std::vector<CadFaceResult> cad_faces;
};

// The results per B-rep face of `plan` for the part `mesh` was loaded as (`source`); empty when
// the part has no B-rep faces. Errors: CadFaceResults' (InvalidArgument for maps that do not
// match the mesh).
absl::StatusOr<std::vector<CadFaceResult>> CadFacesOf(const LoadedMesh& mesh, const PartSource& source,
                                                      const SetupPlan& plan);

// PlanSetups on the part's mesh, then CadFacesOf. `progress` may be null. Errors: PlanSetups'
// (InvalidArgument naming the option, Cancelled / DeadlineExceeded when `stop` trips) and
// CadFacesOf's.
absl::StatusOr<PartPlan> PlanPart(const LoadedPart& part, const PlanOptions& options, const StopToken& stop = {},
                                  Progress* progress = nullptr);

// The plan's HTML page, titled `title` (the part's file name), with the tool and stepover of
// `options` in its summary and, for a part with B-rep faces, each triangle's face as FreeCAD
// names it. Errors: PlanPageHtml's (FailedPrecondition in a build without the page).
absl::StatusOr<std::string> PlanPage(const LoadedMesh& mesh, const PartSource& source, const SetupPlan& plan,
                                     const PlanOptions& options, const std::string& title);

}  // namespace sp::app

#endif  // SETUP_PLANNER_APP_PLAN_PART_H_
