# The global operator new with transparent huge pages for large blocks (huge_page_new.h): an
# object library, so that every executable that links it gets the definition (an archive member
# would be pulled in only if nothing else defined operator new first).
add_library(sp_huge_page_new OBJECT huge_page_new.cc)
target_include_directories(sp_huge_page_new PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sp_huge_page_new PRIVATE sp_options sp_sanitizers)

# glibc's huge-page heap by re-executing with its tunables (huge_page_heap.h); the caller links
# sp_huge_page_new too, whose HugePagesWanted() and HugePageNewInstalled() it asks.
add_library(sp_huge_page_heap STATIC huge_page_heap.cc)
target_include_directories(sp_huge_page_heap PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sp_huge_page_heap PRIVATE absl::strings sp_options sp_sanitizers)
