// Test helpers: the kernel's VmFlags of the mapping that holds an address (/proc/self/smaps),
// and whether the kernel has transparent huge pages.
#ifndef SETUP_PLANNER_TESTS_MEMORY_VM_FLAGS_H_
#define SETUP_PLANNER_TESTS_MEMORY_VM_FLAGS_H_

#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>

namespace sp {

// The VmFlags of the mapping that holds `address`, each flag followed by a space, or "" if no
// mapping holds it.
inline std::string VmFlagsAt(const void* address) {
  const auto at = reinterpret_cast<std::uintptr_t>(address);
  std::ifstream smaps("/proc/self/smaps");
  std::string line;
  bool inside = false;
  while (std::getline(smaps, line)) {
    unsigned long long begin = 0, end = 0;
    char dash = 0;
    std::istringstream fields(line);
    if (fields >> std::hex >> begin >> dash >> end && dash == '-') {
      inside = begin <= at && at < end;
    } else if (inside && line.rfind("VmFlags:", 0) == 0) {
      return line.substr(8) + " ";
    }
  }
  return "";
}

// True when the mapping that holds `address` is advised for transparent huge pages.
inline bool AdvisedForHugePages(const void* address) { return VmFlagsAt(address).find(" hg ") != std::string::npos; }

// True when the kernel has transparent huge pages (in any mode, "never" included).
inline bool KernelHasTransparentHugePages() {
  return std::ifstream("/sys/kernel/mm/transparent_hugepage/enabled").good();
}

}  // namespace sp

#endif  // SETUP_PLANNER_TESTS_MEMORY_VM_FLAGS_H_
