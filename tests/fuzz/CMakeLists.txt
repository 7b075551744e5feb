# Replays tests/data/fuzz/<target>/ through the fuzz targets' bodies with the normal compiler, so
# every crash the fuzzers found stays fixed in every build (also ASan + UBSan) without clang.
sp_test(fuzz_replay_test
  SOURCES fuzz_replay_test.cc
    ${PROJECT_SOURCE_DIR}/fuzz/mesh_fuzz_entry.cc
    ${PROJECT_SOURCE_DIR}/fuzz/mhp_json_fuzz_entry.cc
    ${PROJECT_SOURCE_DIR}/fuzz/plan_request_fuzz_entry.cc
    ${PROJECT_SOURCE_DIR}/fuzz/cad_fuzz_entry.cc
  DEPS core_cad sp_cli sp_api core_plan core_mhp core_mesh sp_token_auth)
# The STEP target reads in the worker of this build tree (core/cad/step_subprocess.h).
add_dependencies(fuzz_replay_test setup-planner-step-worker)
