# CAD input. lib3mf (threemf_io.cc) is linked here. OpenCASCADE (step_reader.cc) is linked only into
# core_cad_step, which the STEP worker (app/step_worker_main.cc) and the tests that read STEP in
# their own process link: core_cad reads STEP through that worker (step_subprocess.h), so the CLI
# and the server never map OpenCASCADE. The public headers hold plain value types.
find_package(OpenCASCADE CONFIG REQUIRED)
# lib3MF.pc lists -lzip -lz for static linking, but Debian's lib3mf-dev does not pull in
# libzip-dev; the shared library carries its own dependencies, so link it alone.
find_library(LIB3MF_LIBRARY NAMES 3MF REQUIRED)
find_path(LIB3MF_INCLUDE_DIR Model/COM/NMR_DLLInterfaces.h PATH_SUFFIXES lib3mf REQUIRED)

sp_module(cad
  SOURCES cad_part.cc load_part.cc cad_face_results.cc tessellation_wire.cc step_subprocess.cc step_options.cc
    threemf_io.cc
  PUBLIC_DEPS core_mesh core_common absl::status absl::statusor absl::strings
  PRIVATE_DEPS absl::str_format ${LIB3MF_LIBRARY})
target_include_directories(core_cad SYSTEM PRIVATE ${LIB3MF_INCLUDE_DIR})
# Where a program of this build tree finds the worker when none sits beside it (step_subprocess.h):
# the build tree keeps the CLI, the server, the tests and the worker in different folders.
set_source_files_properties(step_subprocess.cc PROPERTIES
  COMPILE_DEFINITIONS SP_STEP_WORKER_BUILD_PATH="${PROJECT_BINARY_DIR}/app/setup-planner-step-worker")

sp_module(cad_step
  SOURCES step_reader.cc
  PUBLIC_DEPS core_cad
  PRIVATE_DEPS absl::str_format TBB::tbb TKSTEP TKXSBase TKMesh TKTopAlgo TKBRep TKG3d TKGeomBase TKMath TKernel)
# OpenCASCADE's headers use std::iterator (deprecated in C++17): system headers, not our warnings.
target_include_directories(core_cad_step SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
