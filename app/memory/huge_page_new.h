// The planner's executables (the CLI, the server and the drivers in bench/ that time its stages)
// link huge_page_new.cc, which replaces the global operator new: a block of
// kHugePageAdviceMinBytes or more starts on a huge page and is advised for transparent huge pages
// (madvise MADV_HUGEPAGE) as it is allocated. Why: a plan of a million faces writes about half a
// gigabyte of fresh memory (the mesh, the edge table, the inflated pieces, the scene buffers), and
// on 4 KiB pages the kernel takes a page fault for every 4 KiB of it; with 2 MiB pages it takes one
// per 2 MiB (docs/PERFORMANCE.md, "Page faults"). Nothing else changes: the memory comes from
// malloc (posix_memalign for the large blocks) and goes back with free, as with the standard
// operator new.
//
// Where the kernel has transparent huge pages set to "never", or has none, the advice does
// nothing. SP_HUGE_PAGES=0 in the environment turns it off (read once: HugePagesWanted()).
// Sanitizer builds keep their runtime's operator new (it must see every allocation), so there
// the replacement is compiled out and HugePageNewInstalled() is false.
#ifndef SETUP_PLANNER_APP_MEMORY_HUGE_PAGE_NEW_H_
#define SETUP_PLANNER_APP_MEMORY_HUGE_PAGE_NEW_H_

#include <cstddef>

namespace sp {

// A smaller block cannot hold a whole huge page; a larger one starts on one (huge_page_new.cc).
inline constexpr std::size_t kHugePageBytes = std::size_t{2} << 20;
inline constexpr std::size_t kHugePageAdviceMinBytes = kHugePageBytes;

// Advises the whole huge pages inside [block, block + size) for transparent huge pages. Returns
// false if there is none or the kernel refused (no transparent huge pages).
bool AdviseHugePages(void* block, std::size_t size);

// False when SP_HUGE_PAGES is "0" in the environment (read once, at the first call).
bool HugePagesWanted();

// True when this build replaces operator new (not a sanitizer build).
bool HugePageNewInstalled();

}  // namespace sp

#endif  // SETUP_PLANNER_APP_MEMORY_HUGE_PAGE_NEW_H_
