// MhpRequest / MhpResponse <-> the core MHP types (core/mhp/mhp.h; Tang & Liu 2005, §3.3 and §4.3):
// the SolveMhp RPC's edge. Part of the API library (api/) with the plan conversion.
#ifndef SETUP_PLANNER_API_MHP_CONVERT_H_
#define SETUP_PLANNER_API_MHP_CONVERT_H_

#include "absl/status/statusor.h"
#include "core/mhp/mhp.h"
#include "setupplanner/v1/setup_planner.pb.h"

namespace sp::api {

// Copies the arrays; value checks are ValidateMhpInstance's (its messages name "normals[i]",
// "weights[i]", "duals[i]", which are also the request's field names). InvalidArgument naming
// "duals[i].halfspaces[k]" for a non-finite constraint, which SphericalPolygon may not receive.
absl::StatusOr<MhpInstance> MhpInstanceFromProto(const setupplanner::v1::MhpRequest& request);
MhpOptions MhpOptionsFromProto(const setupplanner::v1::MhpRequest& request);
void MhpSolutionToProto(const MhpSolution& solution, setupplanner::v1::MhpResponse* out);

}  // namespace sp::api

#endif  // SETUP_PLANNER_API_MHP_CONVERT_H_
