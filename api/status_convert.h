// absl::Status <-> grpc::Status at the edges of the service: the server turns every core status
// into a gRPC status in ToGrpcStatus (one place, so codes and messages cannot drift between RPCs),
// and the client turns the call's status back with FromGrpcStatus. Both libraries use the
// canonical code numbering (google.rpc.Code), which is why a cast is enough; gRPC 1.51 ships no
// such conversion itself (see /usr/include/grpcpp/impl/codegen/status_code_enum.h).
#ifndef SETUP_PLANNER_API_STATUS_CONVERT_H_
#define SETUP_PLANNER_API_STATUS_CONVERT_H_

#include <string>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "grpcpp/support/status.h"

namespace sp::api {

// The name a client of the service knows for an option the core names (core/common/field_error.h):
// its field in the request ("step.solid" -> "load.step_solid"), or for a limit of the server its
// flag ("step_worker.seconds" -> "--step-timeout"). Names the request spells alike are kept.
std::string ServiceFieldName(absl::string_view core_name);

// Same code, and the message with every option it names spelled by ServiceFieldName; codes
// outside 0..16 become UNKNOWN.
grpc::Status ToGrpcStatus(const absl::Status& status);
absl::Status FromGrpcStatus(const grpc::Status& status);

}  // namespace sp::api

#endif  // SETUP_PLANNER_API_STATUS_CONVERT_H_
