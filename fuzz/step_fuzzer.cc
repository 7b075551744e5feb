// libFuzzer target: step (fuzz/fuzz_entry_points.h says what it checks). The STEP reader runs in
// the child process setup-planner-step-worker of the same build (core/cad/step_subprocess.h).
#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_entry_points.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  sp::fuzz::FuzzStepFile(data, size);
  return 0;
}
