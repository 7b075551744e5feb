// The planning of one request, apart from any transport: decode the messages (api/plan_convert.h),
// load the mesh, validate the options against it, plan with the backend, encode the result (and
// the HTML page when the request asks for it). Run
// on a worker by every plan RPC (Plan, StreamPlan, UploadPlan; server/call_reactors.h).
#ifndef SETUP_PLANNER_SERVER_PLAN_REQUEST_H_
#define SETUP_PLANNER_SERVER_PLAN_REQUEST_H_

#include <cstdint>

#include "absl/status/status.h"
#include "core/common/progress.h"
#include "core/common/stop_token.h"
#include "server/service_options.h"
#include "setupplanner/v1/setup_planner.pb.h"

namespace sp::server {

struct RequestLimits {
  // Largest mesh in faces; 0 = no limit.
  int64_t max_faces = 0;
  // The code a mesh over max_faces gets: INVALID_ARGUMENT for Plan and StreamPlan (as documented
  // since v1), RESOURCE_EXHAUSTED for UploadPlan.
  absl::StatusCode over_face_limit = absl::StatusCode::kInvalidArgument;
  // How STEP files are read (ServiceOptions::step_worker).
  StepWorkerLimits step_worker;
};

// The limits of one request under `options`, with `over_face_limit` for the face count.
RequestLimits LimitsOf(const ServiceOptions& options, absl::StatusCode over_face_limit);

// `progress` may be null; `faces` receives the mesh's face count once known (-1 before).
// Errors: InvalidArgument naming the field, the backend's status (Cancelled, DeadlineExceeded
// when `stop` trips), the face-limit code of `limits`.
absl::Status PlanRequest(const PlannerBackend& backend, const RequestLimits& limits,
                         const setupplanner::v1::PlanRequest& request, const StopToken& stop, Progress* progress,
                         setupplanner::v1::PlanResponse* response, int64_t* faces);

}  // namespace sp::server

#endif  // SETUP_PLANNER_SERVER_PLAN_REQUEST_H_
