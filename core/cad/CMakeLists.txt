# CAD input: the only module that includes OpenCASCADE (step_reader.cc) and lib3mf
# (threemf_io.cc), both linked PRIVATE; its public headers hold plain value types.
find_package(OpenCASCADE CONFIG REQUIRED)
# lib3MF.pc lists -lzip -lz for static linking, but Debian's lib3mf-dev does not pull in
# libzip-dev; the shared library carries its own dependencies, so link it alone.
find_library(LIB3MF_LIBRARY NAMES 3MF REQUIRED)
find_path(LIB3MF_INCLUDE_DIR Model/COM/NMR_DLLInterfaces.h PATH_SUFFIXES lib3mf REQUIRED)

sp_module(cad
  SOURCES cad_part.cc step_reader.cc threemf_io.cc load_part.cc cad_face_results.cc tessellation_wire.cc
    step_subprocess.cc
  PUBLIC_DEPS core_mesh core_common absl::status absl::statusor absl::strings
  PRIVATE_DEPS TKSTEP TKXSBase TKMesh TKTopAlgo TKBRep TKG3d TKGeomBase TKMath TKernel ${LIB3MF_LIBRARY})
# OpenCASCADE's headers use std::iterator (deprecated in C++17): system headers, not our warnings.
target_include_directories(core_cad SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR} ${LIB3MF_INCLUDE_DIR})
