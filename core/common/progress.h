// Progress reporting from the pipeline to its caller (CLI progress bar, gRPC StreamPlan events).
#ifndef SETUP_PLANNER_CORE_COMMON_PROGRESS_H_
#define SETUP_PLANNER_CORE_COMMON_PROGRESS_H_

#include <string>

namespace sp {

class Progress {
 public:
  virtual ~Progress() = default;
  // `stage` is a stable lower-case name ("load", "sample", "visibility", ...);
  // `fraction` in [0, 1] is how much of that stage is done. Called from one thread at a time.
  virtual void Report(const std::string& stage, double fraction) = 0;
};

}  // namespace sp

#endif  // SETUP_PLANNER_CORE_COMMON_PROGRESS_H_
