# Project-wide helpers: warnings and sanitizers are applied per target, never globally.

add_library(sp_options INTERFACE)
target_compile_options(sp_options INTERFACE -Wall -Wextra)
# GCC 12.2 (Debian 12) SLP-vectorises `v = {float(v.x), float(v.y), float(v.z)}` over a vector of
# double triples into code that drops the double->float->double rounding of x and y (measured at
# -O2; -O1 or -fno-tree-slp-vectorize give the right answer). Float rounding is how we reproduce
# what Embree and binary STL see, so this pass stays off for project code.
# tests/common/compiler_regression_test.cc guards it.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(sp_options INTERFACE -fno-tree-slp-vectorize)
endif()
if(SP_WARNINGS_AS_ERRORS)
  target_compile_options(sp_options INTERFACE -Werror)
endif()

add_library(sp_sanitizers INTERFACE)
# GCC 12's -Wmaybe-uninitialized reports false positives inside libstdc++ (<regex>, std::function)
# once sanitizer instrumentation changes inlining; keep it a warning in sanitizer builds.
if((SP_SANITIZE OR SP_TSAN) AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(sp_sanitizers INTERFACE -Wno-error=maybe-uninitialized)
endif()
if(SP_SANITIZE)
  target_compile_options(sp_sanitizers INTERFACE -fsanitize=address,undefined
                         -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(sp_sanitizers INTERFACE -fsanitize=address,undefined)
endif()
if(SP_BUILD_FUZZ)
  # Coverage feedback for libFuzzer in every project target; only fuzz/ links the fuzzer main.
  target_compile_options(sp_sanitizers INTERFACE -fsanitize=fuzzer-no-link)
endif()
if(SP_TSAN)
  target_compile_options(sp_sanitizers INTERFACE -fsanitize=thread -fno-omit-frame-pointer)
  target_link_options(sp_sanitizers INTERFACE -fsanitize=thread)
endif()

# sp_module(NAME SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# A static library core_<NAME> for one module of core/.
function(sp_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(core_${name} STATIC ${ARG_SOURCES})
  target_include_directories(core_${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(core_${name} PUBLIC ${ARG_PUBLIC_DEPS} sp_sanitizers
                        PRIVATE ${ARG_PRIVATE_DEPS} sp_options)
endfunction()

# sp_test(NAME SOURCES ... DEPS ...): one GoogleTest binary, registered with CTest. Its tests are
# named after the tests/ folder that declares them (`plan.PlanSetups.X`, `server.StepRpc.Y`), so
# `ctest -R '^plan\.'` selects the tests of one folder.
function(sp_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gmock GTest::gtest_main
                        sp_options sp_sanitizers)
  target_compile_definitions(${name} PRIVATE
    SP_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SP_BINARY_DIR="${PROJECT_BINARY_DIR}")
  get_filename_component(folder ${CMAKE_CURRENT_SOURCE_DIR} NAME)
  gtest_discover_tests(${name} TEST_PREFIX "${folder}." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()
