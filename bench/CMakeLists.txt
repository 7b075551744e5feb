# Google Benchmark binaries (bench/<topic>/); see docs/PERFORMANCE.md for how to run them.
foreach(dir mhp visibility plan load)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
