// STEP read in a child process with a time and a memory limit, for input nobody vouches for (the
// server). OpenCASCADE's STEP parser and mesher are large C++ code that a hostile file can drive
// into a crash, a stack overflow or an endless loop; in a child such a file costs one process, not
// the server. The child is this program's own binary started with kStepWorkerFlag, so main() of
// every program that reads STEP this way must call MaybeRunStepWorker first.
#ifndef SETUP_PLANNER_CORE_CAD_STEP_SUBPROCESS_H_
#define SETUP_PLANNER_CORE_CAD_STEP_SUBPROCESS_H_

#include <cstdint>
#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/cad/cad_part.h"
#include "core/cad/step_reader.h"
#include "core/common/stop_token.h"

namespace sp {

inline constexpr char kStepWorkerFlag[] = "--sp-step-worker";

struct StepWorkerLimits {
  // Binary to start (its main() calls MaybeRunStepWorker); "" = this process's own executable.
  std::string executable;
  double seconds = 120.0;    // wall-clock limit of one read (the CPU limit is one second more); 0 = none
  int64_t memory_mb = 4096;  // address-space limit (RLIMIT_AS); 0 = none; not applied in sanitizer builds
};

// When argv[1] is kStepWorkerFlag: reads one request on stdin, writes the reply on stdout and
// returns the exit code for main(). Otherwise returns -1 and does nothing.
int MaybeRunStepWorker(int argc, char** argv);

// ReadStep in a child process. Errors: those of ReadStep; InvalidArgument naming `source_name`
// when the child crashes (the signal is named), exceeds `limits` or cannot be started;
// Cancelled / DeadlineExceeded from `stop` (the child is killed).
absl::StatusOr<CadTessellation> ReadStepInChild(absl::string_view bytes, const std::string& source_name,
                                                const StepOptions& options, const StepWorkerLimits& limits,
                                                const StopToken& stop = {});

}  // namespace sp

#endif  // SETUP_PLANNER_CORE_CAD_STEP_SUBPROCESS_H_
