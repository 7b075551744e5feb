# One GoogleTest binary per module (tests/<module>/), plus the CLI and server tests.
foreach(dir common mesh cad sampling spherical gauss_image visibility mhp plan render client server faults fuzz)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
