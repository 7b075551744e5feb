#include "app/memory/huge_page_new.h"

#include <sys/mman.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <new>

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define SP_SANITIZER_BUILD 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define SP_SANITIZER_BUILD 1
#endif
#endif

namespace sp {

bool AdviseHugePages(void* block, std::size_t size) {
  const std::uintptr_t start = reinterpret_cast<std::uintptr_t>(block);
  const std::uintptr_t first = (start + kHugePageBytes - 1) & ~(kHugePageBytes - 1);
  const std::uintptr_t last = (start + size) & ~(kHugePageBytes - 1);
  if (last <= first) return false;
  return madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE) == 0;
}

bool HugePagesWanted() {
  static const bool wanted = [] {
    const char* value = std::getenv("SP_HUGE_PAGES");
    return value == nullptr || std::strcmp(value, "0") != 0;
  }();
  return wanted;
}

#ifdef SP_SANITIZER_BUILD
bool HugePageNewInstalled() { return false; }
#else
bool HugePageNewInstalled() { return true; }
#endif

}  // namespace sp

#ifndef SP_SANITIZER_BUILD
namespace {

// A block of `size` bytes starting on a huge page, or null.
void* HugePageAlignedBlock(std::size_t size) {
  void* block = nullptr;
  return posix_memalign(&block, sp::kHugePageBytes, size) == 0 ? block : nullptr;
}

}  // namespace

// The standard's operator new (malloc, the new-handler loop, bad_alloc) plus the advice. The
// array and nothrow forms of libstdc++ call this one, and its operator delete calls free (which
// takes posix_memalign's blocks too). A large block starts on a huge page: malloc's blocks start
// 16 bytes past a 4 KiB page, which leaves up to 2 MiB of each in 4 KiB pages. The alignment
// costs address space (up to 2 MiB per block), not resident memory: the gap is never written.
void* operator new(std::size_t size) {
  if (size == 0) size = 1;
  const bool large = size >= sp::kHugePageAdviceMinBytes && sp::HugePagesWanted();
  for (;;) {
    void* block = large ? HugePageAlignedBlock(size) : std::malloc(size);
    if (block != nullptr) {
      if (large) sp::AdviseHugePages(block, size);
      return block;
    }
    std::new_handler handler = std::get_new_handler();
    if (handler == nullptr) throw std::bad_alloc();
    handler();
  }
}
#endif
