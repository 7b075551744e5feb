# scripts/check-docs.py (run by scripts/test.sh on README.md and docs/) against snippets that must
# fail: a ctest regex that selects nothing, a missing --no-tests=error, a missing script, bench
# tool or file, a --gtest_filter that selects nothing; and snippets that must pass. It reads this
# build's registered tests (ctest -N) and the mhp tests' binary.
add_test(NAME docs_checker
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_docs_test.py
    --checker ${PROJECT_SOURCE_DIR}/scripts/check-docs.py --build ${PROJECT_BINARY_DIR}
    --scratch ${CMAKE_CURRENT_BINARY_DIR}/scratch)
set_tests_properties(docs_checker PROPERTIES TIMEOUT 300)
