// STEP read in a child process with a time and a memory limit, for input nobody vouches for (the
// server). OpenCASCADE's STEP parser and mesher are large C++ code that a hostile file can drive
// into a crash, a stack overflow or an endless loop; in a child such a file costs one process, not
// the server. The child is the executable setup-planner-step-worker (app/step_worker_main.cc), the
// only program that links OpenCASCADE, started as `setup-planner-step-worker SECONDS MEMORY_MB`
// (the limits below) with the request on stdin and the reply on stdout (tessellation_wire.h).
#ifndef SETUP_PLANNER_CORE_CAD_STEP_SUBPROCESS_H_
#define SETUP_PLANNER_CORE_CAD_STEP_SUBPROCESS_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/cad/cad_part.h"
#include "core/cad/step_reader.h"
#include "core/common/stop_token.h"

namespace sp {

inline constexpr char kStepWorkerName[] = "setup-planner-step-worker";

struct StepWorkerLimits {
  // The worker to start; "" = the first of StepWorkerCandidates() that exists.
  std::string executable;
  double seconds = 120.0;    // wall-clock limit of one read (the CPU limit is one second more); 0 = none
  int64_t memory_mb = 4096;  // address-space limit (RLIMIT_AS); 0 = none; not applied in sanitizer builds
};

// Where the worker is looked for, in this order: kStepWorkerName in the folder of this process's
// executable (an installed program and the container keep the worker beside setup-planner and
// setup-planner-server), then the build tree's app/ folder this library was compiled for (programs
// and tests run from the build tree, whose executables live in different folders).
std::vector<std::string> StepWorkerCandidates();

// ReadStep in a child process. Errors: those of ReadStep; InvalidArgument naming `source_name`
// when the child crashes (the signal is named) or exceeds `limits`; FailedPrecondition naming
// `source_name` and every path tried when there is no worker executable; Internal when it cannot
// be started; Cancelled / DeadlineExceeded from `stop` (the child is killed).
absl::StatusOr<CadTessellation> ReadStepInChild(absl::string_view bytes, const std::string& source_name,
                                                const StepOptions& options, const StepWorkerLimits& limits,
                                                const StopToken& stop = {});

}  // namespace sp

#endif  // SETUP_PLANNER_CORE_CAD_STEP_SUBPROCESS_H_
