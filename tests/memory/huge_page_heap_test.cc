#include "app/memory/huge_page_heap.h"

#include <cstdio>
#include <fstream>
#include <string>

#include "absl/strings/match.h"
#include "app/memory/huge_page_new.h"
#include "gtest/gtest.h"
#include "tests/memory/vm_flags.h"

namespace sp {
namespace {

constexpr char kAdded[] = "glibc.malloc.hugetlb=1:glibc.malloc.mmap_threshold=2097152";

TEST(TunablesWithHugePageHeap, AddsTheTunablesOnceAndKeepsTheUsersOthers) {
  EXPECT_EQ(TunablesWithHugePageHeap(nullptr), kAdded);
  EXPECT_EQ(TunablesWithHugePageHeap(""), kAdded);
  EXPECT_EQ(TunablesWithHugePageHeap("glibc.malloc.arena_max=2"), std::string("glibc.malloc.arena_max=2:") + kAdded);
  // The user's own threshold stays, alone.
  EXPECT_EQ(TunablesWithHugePageHeap("glibc.malloc.mmap_threshold=65536"),
            "glibc.malloc.mmap_threshold=65536:glibc.malloc.hugetlb=1");
  // Set already, by the user (any value) or by the re-execution itself: left alone.
  EXPECT_EQ(TunablesWithHugePageHeap("glibc.malloc.hugetlb=0"), std::nullopt);
  EXPECT_EQ(TunablesWithHugePageHeap(kAdded), std::nullopt);
  EXPECT_EQ(TunablesWithHugePageHeap("glibc.malloc.arena_max=2:glibc.malloc.hugetlb=2:glibc.malloc.tcache_count=0"),
            std::nullopt);
  // A longer name that only starts the same is another tunable.
  EXPECT_EQ(TunablesWithHugePageHeap("glibc.malloc.hugetlbx=0"), std::string("glibc.malloc.hugetlbx=0:") + kAdded);
}

struct ProbeRun {
  std::string tunables;
  int advised = -1;
  int mapped = -1;  // of four 1 MiB blocks
};

// Runs the probe with GLIBC_TUNABLES, LD_PRELOAD and SP_HUGE_PAGES unset and `environment`
// ("NAME=value ..." or "") added.
ProbeRun RunProbe(const std::string& environment) {
  const std::string command =
      "env -u GLIBC_TUNABLES -u LD_PRELOAD -u SP_HUGE_PAGES " + environment + " " + SP_HEAP_PROBE;
  ProbeRun run;
  FILE* out = popen(command.c_str(), "r");
  if (out == nullptr) return run;
  char line[512];
  while (std::fgets(line, sizeof line, out) != nullptr) {
    std::string text(line);
    if (!text.empty() && text.back() == '\n') text.pop_back();
    if (text.rfind("tunables=", 0) == 0) run.tunables = text.substr(9);
    if (text.rfind("advised=", 0) == 0) run.advised = std::stoi(text.substr(8));
    if (text.rfind("mapped=", 0) == 0) run.mapped = std::stoi(text.substr(7));
  }
  EXPECT_EQ(pclose(out), 0) << command;
  return run;
}

// Where operator new is replaced, the program runs again with the tunables, and glibc advises its
// heap and keeps blocks under 2 MiB in it; SP_HUGE_PAGES=0, a preloaded library and a tunable the
// user set leave it as started.
TEST(ReexecWithHugePageHeap, RunsTheProgramWithGlibcsHugePageHeap) {
  if (!HugePageNewInstalled()) {
    // A sanitizer build: its allocator is not glibc's, and the program runs as it was started.
    EXPECT_EQ(RunProbe("").tunables, "");
    return;
  }
  const int advised = KernelHasTransparentHugePages() ? 1 : 0;
  const ProbeRun plain = RunProbe("");
  EXPECT_EQ(plain.tunables, kAdded);
  EXPECT_EQ(plain.advised, advised);
  EXPECT_EQ(plain.mapped, 0);  // below the 2 MiB threshold, in the heap

  const ProbeRun kept = RunProbe("GLIBC_TUNABLES=glibc.malloc.tcache_count=7");
  EXPECT_EQ(kept.tunables, std::string("glibc.malloc.tcache_count=7:") + kAdded);
  EXPECT_EQ(kept.advised, advised);
  EXPECT_EQ(kept.mapped, 0);

  // As started: glibc's default threshold maps each 1 MiB block on its own.
  for (const char* environment : {"SP_HUGE_PAGES=0", "LD_PRELOAD=libm.so.6", "GLIBC_TUNABLES=glibc.malloc.hugetlb=0"}) {
    const ProbeRun run = RunProbe(environment);
    const std::string given = absl::StartsWith(environment, "GLIBC_TUNABLES=") ? environment + 15 : "";
    EXPECT_EQ(run.tunables, given) << environment;
    EXPECT_EQ(run.advised, 0) << environment;
    EXPECT_EQ(run.mapped, 4) << environment;
  }
}

}  // namespace
}  // namespace sp
