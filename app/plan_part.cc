#include "app/plan_part.h"

#include "core/common/status_macros.h"
#include "core/plan/plan_setups.h"
#include "core/render/page/plan_page.h"

namespace sp::app {

absl::StatusOr<std::vector<CadFaceResult>> CadFacesOf(const LoadedMesh& mesh, const PartSource& source,
                                                      const SetupPlan& plan) {
  if (!source.has_cad_faces()) return std::vector<CadFaceResult>{};
  // From the plan's per-triangle setups; the plan itself is unchanged.
  return CadFaceResults(mesh.mesh, plan.face_setup, static_cast<int32_t>(plan.setups.size()), source.triangle_face,
                        source.face_count);
}

absl::StatusOr<PartPlan> PlanPart(const LoadedPart& part, const PlanOptions& options, const StopToken& stop,
                                  Progress* progress) {
  PartPlan out;
  SP_ASSIGN_OR_RETURN(out.plan, PlanSetups(part.loaded, options, stop, progress));
  SP_ASSIGN_OR_RETURN(out.cad_faces, CadFacesOf(part.loaded, part.source, out.plan));
  return out;
}

absl::StatusOr<std::string> PlanPage(const LoadedMesh& mesh, const PartSource& source, const SetupPlan& plan,
                                     const PlanOptions& options, const std::string& title) {
  PlanPageOptions page;
  page.title = title;
  page.tool_radius = options.tool.radius;
  page.stepover = options.stepover;
  // The page names a triangle's B-rep face 1-based (FreeCAD's FaceN), 0 = none.
  if (source.has_cad_faces()) {
    page.triangle_cad_face.reserve(source.triangle_face.size());
    for (int32_t f : source.triangle_face) page.triangle_cad_face.push_back(f + 1);
  }
  return PlanPageHtml(mesh.mesh, plan, page);
}

}  // namespace sp::app
