#include "server/production_backend.h"

#ifndef SP_PLANNER_UNAVAILABLE
#include "core/plan/plan_setups.h"
#endif

namespace sp::server {

PlannerBackend ProductionBackend() {
  PlannerBackend backend;
#ifdef SP_PLANNER_UNAVAILABLE
  // Temporary, until core_plan lands (server/CMakeLists.txt): the mechanics still run.
  backend.validate = [](const PlanOptions&, const LoadedMesh&) { return absl::OkStatus(); };
  backend.plan = [](const LoadedMesh&, const PlanOptions&, const StopToken&,
                    Progress*) -> absl::StatusOr<SetupPlan> {
    return absl::UnimplementedError("Plan: this server was built without core_plan");
  };
#else
  backend.validate = [](const PlanOptions& options, const LoadedMesh& mesh) {
    return ValidatePlanOptions(options, mesh);
  };
  backend.plan = [](const LoadedMesh& mesh, const PlanOptions& options, const StopToken& stop,
                    Progress* progress) { return PlanSetups(mesh, options, stop, progress); };
#endif
  return backend;
}

}  // namespace sp::server
