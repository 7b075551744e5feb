// libFuzzer target: threemf (fuzz/fuzz_entry_points.h says what it checks).
#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_entry_points.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  sp::fuzz::Fuzz3mfFile(data, size);
  return 0;
}
