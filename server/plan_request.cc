#include "server/plan_request.h"

#include "api/plan_convert.h"
#include "app/plan_part.h"
#include "core/common/status_macros.h"

namespace sp::server {

RequestLimits LimitsOf(const ServiceOptions& options, absl::StatusCode over_face_limit) {
  RequestLimits limits;
  limits.max_faces = options.max_faces;
  limits.over_face_limit = over_face_limit;
  limits.step_worker = options.step_worker;
  return limits;
}

absl::Status PlanRequest(const PlannerBackend& backend, const RequestLimits& limits,
                         const setupplanner::v1::PlanRequest& request, const StopToken& stop, Progress* progress,
                         setupplanner::v1::PlanResponse* response, int64_t* faces) {
  *faces = api::RequestFaceCount(request.mesh());
  PartLoadOptions load;
  SP_ASSIGN_OR_RETURN(load.mesh, api::LoadOptionsFromProto(request.load()));
  SP_ASSIGN_OR_RETURN(load.step, api::StepOptionsFromProto(request.load()));
  load.step_worker = limits.step_worker;
  SP_ASSIGN_OR_RETURN(PlanOptions options, api::PlanOptionsFromProto(request.tool(), request.options()));
  if (progress != nullptr) progress->Report("load", 0.0);
  SP_ASSIGN_OR_RETURN(LoadedPart part,
                      api::LoadRequestPart(request.mesh(), load, limits.max_faces, stop, limits.over_face_limit));
  const LoadedMesh& mesh = part.loaded;
  *faces = static_cast<int64_t>(mesh.mesh.faces.size());
  if (progress != nullptr) progress->Report("load", 1.0);
  SP_RETURN_IF_ERROR(stop.Check());
  SP_RETURN_IF_ERROR(backend.validate(options, mesh));
  if (request.html_page() && !backend.render_page) {
    return absl::UnimplementedError("html_page: this server was built without the page generator");
  }
  SP_ASSIGN_OR_RETURN(SetupPlan plan, backend.plan(mesh, options, stop, progress));
  if (request.html_page()) {
    const bool named = request.mesh().has_file() && !request.mesh().file().name().empty();
    SP_ASSIGN_OR_RETURN(
        *response->mutable_html_page(),
        backend.render_page(mesh, part.source, plan, options, named ? request.mesh().file().name() : "mesh"));
  }
  api::SetupPlanToProto(plan, response->mutable_plan());
  if (part.source.has_cad_faces()) {
    SP_ASSIGN_OR_RETURN(const std::vector<CadFaceResult> cad_faces, app::CadFacesOf(mesh, part.source, plan));
    api::CadFacesToProto(cad_faces, part.source.triangle_face, response->mutable_plan());
  }
  api::MeshSummaryToProto(mesh, response->mutable_mesh());
  api::PartSourceToProto(part.source, response->mutable_mesh());
  return absl::OkStatus();
}

}  // namespace sp::server
