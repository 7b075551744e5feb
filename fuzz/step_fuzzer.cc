// libFuzzer target: step (fuzz/fuzz_entry_points.h says what it checks). The STEP reader runs in
// a child process that is this binary started with --sp-step-worker, caught before libFuzzer
// parses its flags.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "core/cad/step_subprocess.h"
#include "fuzz/fuzz_entry_points.h"

extern "C" int LLVMFuzzerInitialize(int* argc, char*** argv) {
  if (const int worker = sp::MaybeRunStepWorker(*argc, *argv); worker >= 0) std::_Exit(worker);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  sp::fuzz::FuzzStepFile(data, size);
  return 0;
}
