# Modules in dependency order; each uses only those listed before it (docs/ARCHITECTURE.md).
foreach(module common mesh cad sampling spherical gauss_image visibility mhp plan render render/page)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
