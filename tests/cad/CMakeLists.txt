# OpenCASCADE is linked here only as the reference the reader is checked against; the reader
# itself (core_cad_step) runs in the test's process (cad_test_files.h, InProcessStep).
find_package(OpenCASCADE CONFIG REQUIRED)
sp_test(cad_test
  SOURCES step_reader_test.cc step_face_reference_test.cc threemf_test.cc cad_face_results_test.cc
  DEPS core_cad_step core_cad core_plan TKSTEP TKXSBase TKTopAlgo TKBRep TKGeomAlgo TKG3d TKGeomBase TKMath TKernel)
target_include_directories(cad_test SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})

# The CLI on CAD files, and the STEP worker against the reader in this process.
sp_test(cad_cli_test
  SOURCES cad_cli_test.cc
  DEPS core_cad_step core_cad core_render sp_cli nlohmann_json::nlohmann_json)
add_dependencies(cad_cli_test setup-planner setup-planner-step-worker)
target_compile_definitions(cad_cli_test PRIVATE SP_CLI_PATH="$<TARGET_FILE:setup-planner>"
  SP_STEP_WORKER_PATH="$<TARGET_FILE:setup-planner-step-worker>")
