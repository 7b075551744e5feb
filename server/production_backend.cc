#include "server/production_backend.h"

#include "api/mhp_convert.h"
#include "app/plan_part.h"
#include "core/common/status_macros.h"
#include "core/mhp/mhp.h"
#include "core/plan/plan_setups.h"

namespace sp::server {
namespace {

namespace v1 = ::setupplanner::v1;

absl::Status SolveMhpRequest(const v1::MhpRequest& request, const StopToken& stop, v1::MhpResponse* response) {
  SP_ASSIGN_OR_RETURN(MhpInstance instance, api::MhpInstanceFromProto(request));
  SP_RETURN_IF_ERROR(ValidateMhpInstance(instance));
  absl::StatusOr<MhpSolution> solution;
  switch (request.algorithm()) {
    case v1::MHP_ALGORITHM_UNSPECIFIED:
    case v1::MHP_ALGORITHM_SWEEP:
      solution = SolveMhpSweep(instance, stop, api::MhpOptionsFromProto(request));
      break;
    case v1::MHP_ALGORITHM_BRUTE_FORCE:
      solution = SolveMhpBruteForce(instance, stop);
      break;
    default:
      return absl::InvalidArgumentError("algorithm: unknown value");
  }
  if (!solution.ok()) return solution.status();
  api::MhpSolutionToProto(*solution, response);
  return absl::OkStatus();
}

}  // namespace

PlannerBackend ProductionBackend() {
  PlannerBackend backend;
  backend.validate = [](const PlanOptions& options, const LoadedMesh& mesh) {
    return ValidatePlanOptions(options, mesh);
  };
  backend.plan = [](const LoadedMesh& mesh, const PlanOptions& options, const StopToken& stop, Progress* progress) {
    return PlanSetups(mesh, options, stop, progress);
  };
  backend.render_page = app::PlanPage;
  backend.solve_mhp = SolveMhpRequest;
  return backend;
}

}  // namespace sp::server
