// glibc's huge-page heap for the CLI. Two glibc tunables (glibc 2.35 and later):
// glibc.malloc.hugetlb=1 makes malloc advise its heap for transparent huge pages (MADV_HUGEPAGE),
// and glibc.malloc.mmap_threshold at 2 MiB keeps every block smaller than that in the heap instead
// of a mapping of its own (glibc's default starts at 128 KiB). huge_page_new.h puts the blocks of
// 2 MiB or more on huge pages; this covers the many smaller ones a plan writes once (the mesh
// reader's arrays, the samples, the per-range piece buffers), which otherwise take a page fault
// per 4 KiB (docs/PERFORMANCE.md, "Page faults"). glibc reads its tunables only when a process
// starts, so the program re-executes itself once with them added to GLIBC_TUNABLES. Nothing else
// changes: the same malloc and free, the same answers.
//
// The server does not do this: a long-lived process reuses what its earlier requests freed, and
// there the heap measured slower (docs/DEPLOY.md, "Huge pages").
#ifndef SETUP_PLANNER_APP_MEMORY_HUGE_PAGE_HEAP_H_
#define SETUP_PLANNER_APP_MEMORY_HUGE_PAGE_HEAP_H_

#include <optional>
#include <string>

namespace sp {

// GLIBC_TUNABLES with glibc.malloc.hugetlb=1 and (unless `current` sets one) the 2 MiB mmap
// threshold added to `current` (null when unset), or nullopt when `current` already sets
// glibc.malloc.hugetlb to any value: the user's choice, or this program's own re-execution, which
// therefore happens once.
std::optional<std::string> TunablesWithHugePageHeap(const char* current);

// Re-executes this program (/proc/self/exe with the same arguments) with the tunables when huge
// pages are wanted (HugePagesWanted(): SP_HUGE_PAGES is not "0"), the build replaces operator new
// (HugePageNewInstalled(): not under sanitizers, whose allocators ignore it), nothing is
// preloaded (LD_PRELOAD empty: no other allocator, no valgrind) and glibc.malloc.hugetlb is not
// set yet. Returns when it does not re-execute, or when exec fails (no /proc): the program then
// runs as it is, on small pages.
void ReexecWithHugePageHeap(char** argv);

}  // namespace sp

#endif  // SETUP_PLANNER_APP_MEMORY_HUGE_PAGE_HEAP_H_
