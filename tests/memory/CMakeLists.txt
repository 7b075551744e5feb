sp_test(memory_test
  SOURCES huge_page_new_test.cc
  DEPS sp_huge_page_new)
