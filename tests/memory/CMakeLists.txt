sp_test(memory_test
  SOURCES huge_page_new_test.cc
  DEPS sp_huge_page_new)

# The re-execution with glibc's huge-page heap, through a program that starts as the CLI does.
add_executable(huge_page_heap_probe huge_page_heap_probe.cc)
target_link_libraries(huge_page_heap_probe PRIVATE sp_huge_page_new sp_huge_page_heap sp_options sp_sanitizers)
sp_test(huge_page_heap_test
  SOURCES huge_page_heap_test.cc
  DEPS sp_huge_page_new sp_huge_page_heap absl::strings)
target_compile_definitions(huge_page_heap_test PRIVATE SP_HEAP_PROBE="$<TARGET_FILE:huge_page_heap_probe>")
add_dependencies(huge_page_heap_test huge_page_heap_probe)
