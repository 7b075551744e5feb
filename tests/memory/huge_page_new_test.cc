#include "app/memory/huge_page_new.h"

#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "gtest/gtest.h"
#include "tests/memory/vm_flags.h"

namespace sp {
namespace {

// A fresh anonymous mapping of `size` bytes, unmapped on destruction.
struct Mapping {
  explicit Mapping(size_t bytes) : size(bytes) {
    void* p = mmap(nullptr, size, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    base = p == MAP_FAILED ? nullptr : static_cast<char*>(p);
  }
  ~Mapping() {
    if (base != nullptr) munmap(base, size);
  }
  char* base;
  size_t size;
};

TEST(AdviseHugePages, AdvisesTheWholeHugePagesInsideABlockAndNothingAround) {
  Mapping mapping(5 * kHugePageBytes);
  ASSERT_NE(mapping.base, nullptr);
  const auto base = reinterpret_cast<std::uintptr_t>(mapping.base);
  const std::uintptr_t first = (base + kHugePageBytes - 1) & ~(kHugePageBytes - 1);
  char* aligned = reinterpret_cast<char*>(first);
  // A block from 1 KiB past an aligned huge page to 1 KiB short of the third after it: only the
  // second huge page is whole inside it.
  char* block = aligned + 1024;
  const size_t size = 3 * kHugePageBytes - 2048;
  ASSERT_LE(reinterpret_cast<std::uintptr_t>(block + size), base + mapping.size);
  const bool advised = AdviseHugePages(block, size);
  EXPECT_EQ(advised, KernelHasTransparentHugePages());
  EXPECT_FALSE(AdvisedForHugePages(block));  // the partial page before
  EXPECT_EQ(AdvisedForHugePages(aligned + kHugePageBytes), advised);
  EXPECT_EQ(AdvisedForHugePages(aligned + 2 * kHugePageBytes - 4096), advised);
  EXPECT_FALSE(AdvisedForHugePages(aligned + 2 * kHugePageBytes));  // the partial page after
  // A block without a whole huge page is left alone.
  EXPECT_FALSE(AdviseHugePages(aligned + 4096, kHugePageBytes));
}

TEST(HugePageNew, LargeBlocksOfOperatorNewAreAdvisedWhereItIsInstalled) {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  EXPECT_FALSE(HugePageNewInstalled());  // the sanitizer's operator new stays
#else
  ASSERT_TRUE(HugePageNewInstalled());
  const size_t size = 8 * kHugePageBytes;
  std::unique_ptr<char[]> block(new char[size]);
  const auto start = reinterpret_cast<std::uintptr_t>(block.get());
  const std::uintptr_t inside = ((start + kHugePageBytes - 1) & ~(kHugePageBytes - 1)) + kHugePageBytes;
  // SP_HUGE_PAGES=0 turns the advice off.
  const char* setting = std::getenv("SP_HUGE_PAGES");
  const bool wanted = setting == nullptr || std::string(setting) != "0";
  EXPECT_EQ(AdvisedForHugePages(reinterpret_cast<const void*>(inside)), wanted && KernelHasTransparentHugePages());
  if (wanted) {
    // It starts on a huge page, so its first huge page is advised too, and so is a block of
    // exactly one huge page.
    EXPECT_EQ(start % kHugePageBytes, 0u);
    EXPECT_EQ(AdvisedForHugePages(block.get()), KernelHasTransparentHugePages());
    std::unique_ptr<char[]> one(new char[kHugePageBytes]);
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(one.get()) % kHugePageBytes, 0u);
    EXPECT_EQ(AdvisedForHugePages(one.get()), KernelHasTransparentHugePages());
  }
  // The block is ordinary memory: written, read back and freed by the standard operator delete.
  for (size_t i = 0; i < size; i += 4096) block[i] = static_cast<char>(i / 4096);
  int64_t mismatches = 0;
  for (size_t i = 0; i < size; i += 4096) mismatches += block[i] != static_cast<char>(i / 4096);
  EXPECT_EQ(mismatches, 0);
#endif
}

}  // namespace
}  // namespace sp
