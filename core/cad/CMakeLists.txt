# CAD input. OpenCASCADE (step_reader.cc) and lib3mf (threemf_io.cc) are linked only into the
# plugin setup-planner-cad.so (cad_plugin.h), which core_cad opens on the first STEP or 3MF call;
# the public headers hold plain value types.
find_package(OpenCASCADE CONFIG REQUIRED)
# lib3MF.pc lists -lzip -lz for static linking, but Debian's lib3mf-dev does not pull in
# libzip-dev; the shared library carries its own dependencies, so link it alone.
find_library(LIB3MF_LIBRARY NAMES 3MF REQUIRED)
find_path(LIB3MF_INCLUDE_DIR Model/COM/NMR_DLLInterfaces.h PATH_SUFFIXES lib3mf REQUIRED)

sp_module(cad
  SOURCES cad_part.cc load_part.cc cad_face_results.cc tessellation_wire.cc step_subprocess.cc step_options.cc
    cad_plugin_calls.cc
  PUBLIC_DEPS core_mesh core_common absl::status absl::statusor absl::strings
  PRIVATE_DEPS core_plugin)

sp_plugin(setup-planner-cad
  SOURCES step_reader.cc step_options.cc threemf_io.cc cad_part.cc cad_plugin_entry.cc
  DEPS absl::status absl::statusor absl::strings absl::str_format TBB::tbb
    TKSTEP TKXSBase TKMesh TKTopAlgo TKBRep TKG3d TKGeomBase TKMath TKernel ${LIB3MF_LIBRARY})
# OpenCASCADE's headers use std::iterator (deprecated in C++17): system headers, not our warnings.
target_include_directories(setup-planner-cad SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR} ${LIB3MF_INCLUDE_DIR})
# A program that links core_cad needs the plugin built to read STEP or 3MF.
add_dependencies(core_cad setup-planner-cad)
