#include "app/memory/huge_page_heap.h"

#include <unistd.h>

#include <cstdlib>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "app/memory/huge_page_new.h"

namespace sp {

std::optional<std::string> TunablesWithHugePageHeap(const char* current) {
  const std::string given = current != nullptr ? current : "";
  bool sets_threshold = false;
  for (const absl::string_view tunable : absl::StrSplit(given, ':', absl::SkipEmpty())) {
    if (absl::StartsWith(tunable, "glibc.malloc.hugetlb=")) return std::nullopt;
    sets_threshold = sets_threshold || absl::StartsWith(tunable, "glibc.malloc.mmap_threshold=");
  }
  std::string out = given;
  auto add = [&out](absl::string_view tunable) { absl::StrAppend(&out, out.empty() ? "" : ":", tunable); };
  add("glibc.malloc.hugetlb=1");
  if (!sets_threshold) add(absl::StrCat("glibc.malloc.mmap_threshold=", kHugePageBytes));
  return out;
}

void ReexecWithHugePageHeap(char** argv) {
  if (!HugePageNewInstalled() || !HugePagesWanted()) return;
  // A preloaded library is another allocator or a tool (valgrind preloads its own): the process
  // stays as it was started, since a re-executed valgrind client would run without valgrind.
  const char* preload = std::getenv("LD_PRELOAD");
  if (preload != nullptr && *preload != '\0') return;
  const char* current = std::getenv("GLIBC_TUNABLES");
  const std::optional<std::string> tunables = TunablesWithHugePageHeap(current);
  if (!tunables.has_value()) return;
  const std::optional<std::string> before = current != nullptr ? std::optional<std::string>(current) : std::nullopt;
  if (setenv("GLIBC_TUNABLES", tunables->c_str(), 1) != 0) return;
  execv("/proc/self/exe", argv);
  // Still here: exec failed. The environment goes back to what it was, for the children.
  if (before.has_value()) {
    setenv("GLIBC_TUNABLES", before->c_str(), 1);
  } else {
    unsetenv("GLIBC_TUNABLES");
  }
}

}  // namespace sp
