// Test helper for huge_page_heap_test.cc: a program that starts as the CLI does
// (ReexecWithHugePageHeap first), then grows malloc's heap with small blocks and prints what it
// runs with: "tunables=<GLIBC_TUNABLES>", "advised=<0|1>" (whether the mapping of its last small
// block is advised for transparent huge pages) and "mapped=<count>" (how many of four 1 MiB blocks
// malloc gave a mapping of their own instead of a place in the heap, from malloc_info).
#include <malloc.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "app/memory/huge_page_heap.h"
#include "tests/memory/vm_flags.h"

int main(int /*argc*/, char** argv) {
  sp::ReexecWithHugePageHeap(argv);
  // 8 MiB in 1 KiB blocks: below every mmap threshold, so they come from the heap.
  std::vector<char*> blocks;
  blocks.reserve(8192 + 4);  // 64 KiB: in the heap at any threshold
  for (int i = 0; i < 8192; ++i) {
    blocks.push_back(static_cast<char*>(std::malloc(1024)));
    blocks.back()[0] = 1;
  }
  const bool advised = sp::AdvisedForHugePages(blocks.back());
  for (int i = 0; i < 4; ++i) {
    blocks.push_back(static_cast<char*>(std::malloc(std::size_t{1} << 20)));
    blocks.back()[0] = 1;
  }
  char* report = nullptr;
  std::size_t report_size = 0;
  FILE* stream = open_memstream(&report, &report_size);
  malloc_info(0, stream);
  std::fclose(stream);
  const std::string xml(report, report_size);
  std::free(report);
  constexpr char kMapped[] = "<total type=\"mmap\" count=\"";
  const std::size_t at = xml.find(kMapped);
  const int mapped = at == std::string::npos ? -1 : std::atoi(xml.c_str() + at + sizeof kMapped - 1);
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  std::printf("tunables=%s\nadvised=%d\nmapped=%d\n", tunables != nullptr ? tunables : "", advised ? 1 : 0, mapped);
  for (char* block : blocks) std::free(block);
  return 0;
}
