#include "server/production_backend.h"

#include "core/common/status_macros.h"

#ifndef SP_PLANNER_UNAVAILABLE
#include "core/plan/plan_setups.h"
#endif
#ifndef SP_MHP_UNAVAILABLE
#include "core/mhp/mhp.h"
#include "server/mhp_convert.h"
#endif

namespace sp::server {
namespace {

namespace v1 = ::setupplanner::v1;

#ifndef SP_MHP_UNAVAILABLE
absl::Status SolveMhpRequest(const v1::MhpRequest& request, const StopToken& stop,
                             v1::MhpResponse* response) {
  SP_ASSIGN_OR_RETURN(MhpInstance instance, MhpInstanceFromProto(request));
  SP_RETURN_IF_ERROR(ValidateMhpInstance(instance));
  absl::StatusOr<MhpSolution> solution;
  switch (request.algorithm()) {
    case v1::MHP_ALGORITHM_UNSPECIFIED:
    case v1::MHP_ALGORITHM_SWEEP:
      solution = SolveMhpSweep(instance, stop, MhpOptionsFromProto(request));
      break;
    case v1::MHP_ALGORITHM_BRUTE_FORCE:
      solution = SolveMhpBruteForce(instance, stop);
      break;
    default:
      return absl::InvalidArgumentError("algorithm: unknown value");
  }
  if (!solution.ok()) return solution.status();
  MhpSolutionToProto(*solution, response);
  return absl::OkStatus();
}
#endif

}  // namespace

PlannerBackend ProductionBackend() {
  PlannerBackend backend;
  // The *_UNAVAILABLE branches are temporary, until core_plan / core_mhp are committed
  // (server/CMakeLists.txt): the service mechanics still run and answer UNIMPLEMENTED.
#ifdef SP_PLANNER_UNAVAILABLE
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
#ifndef SP_MHP_UNAVAILABLE
  backend.solve_mhp = SolveMhpRequest;
#endif
  return backend;
}

}  // namespace sp::server
