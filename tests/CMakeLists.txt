# One GoogleTest binary per module (tests/<module>/), plus the CLI and server tests.
foreach(dir common memory mesh cad sampling spherical gauss_image visibility mhp plan render page api client server faults fuzz freecad docs)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
# bench/plan's exhaustive reference (its library is built with the benchmarks).
if(SP_BUILD_BENCH)
  add_subdirectory(plan_reference)
endif()
