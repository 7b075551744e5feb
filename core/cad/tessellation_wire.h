// A byte format for CadTessellation and for the STEP request, so a child process can read STEP
// and hand the result back (step_subprocess.h). Little-endian, length-prefixed; the parser checks
// every length against the bytes left, so a truncated or corrupt reply is an error, never a crash.
#ifndef SETUP_PLANNER_CORE_CAD_TESSELLATION_WIRE_H_
#define SETUP_PLANNER_CORE_CAD_TESSELLATION_WIRE_H_

#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/cad/cad_part.h"
#include "core/cad/step_reader.h"

namespace sp {

struct StepRequest {
  std::string source_name;
  StepOptions options;
  std::string bytes;
};

std::string EncodeStepRequest(const StepRequest& request);
absl::StatusOr<StepRequest> DecodeStepRequest(absl::string_view bytes);

// A reply is either a status (code and message) or a tessellation.
std::string EncodeStepReply(const absl::StatusOr<CadTessellation>& reply);
// The decoded reply; InvalidArgument naming `source_name` when the bytes are malformed.
absl::StatusOr<CadTessellation> DecodeStepReply(absl::string_view bytes, const std::string& source_name);

}  // namespace sp

#endif  // SETUP_PLANNER_CORE_CAD_TESSELLATION_WIRE_H_
