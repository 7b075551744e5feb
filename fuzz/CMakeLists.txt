# libFuzzer targets (scripts/fuzz.sh builds them in build-fuzz/ with clang and runs each one).
# Configure with CXX=clang++ -DSP_BUILD_FUZZ=ON -DSP_SANITIZE=ON: project code then carries
# libFuzzer's coverage instrumentation (cmake/SetupPlanner.cmake) and ASan + UBSan; the Debian
# libraries it links (Abseil, protobuf, gRPC, TBB, Embree) are g++-built and uninstrumented.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "SP_BUILD_FUZZ needs clang (libFuzzer): CXX=clang++ cmake ...")
endif()

# The bodies, shared with the g++ replay test (tests/fuzz/CMakeLists.txt).
add_library(sp_fuzz_mesh STATIC mesh_fuzz_entry.cc)
target_link_libraries(sp_fuzz_mesh PUBLIC core_mesh PRIVATE sp_options sp_sanitizers)
add_library(sp_fuzz_mhp_json STATIC mhp_json_fuzz_entry.cc
  ${PROJECT_SOURCE_DIR}/client/mhp_instance_json.cc)
target_link_libraries(sp_fuzz_mhp_json PUBLIC core_mhp nlohmann_json::nlohmann_json
  absl::strings PRIVATE sp_options sp_sanitizers)
add_library(sp_fuzz_cad STATIC cad_fuzz_entry.cc)
target_link_libraries(sp_fuzz_cad PUBLIC core_cad PRIVATE sp_options sp_sanitizers)
add_library(sp_fuzz_plan_request STATIC plan_request_fuzz_entry.cc)
target_link_libraries(sp_fuzz_plan_request PUBLIC sp_api core_plan sp_token_auth
  PRIVATE sp_options sp_sanitizers)

# sp_fuzzer(NAME LIB): executable fuzz_NAME from NAME_fuzzer.cc.
function(sp_fuzzer name lib)
  add_executable(fuzz_${name} ${name}_fuzzer.cc)
  target_link_libraries(fuzz_${name} PRIVATE ${lib} sp_options sp_sanitizers)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endfunction()

sp_fuzzer(stl_ascii sp_fuzz_mesh)
sp_fuzzer(stl_binary sp_fuzz_mesh)
sp_fuzzer(obj sp_fuzz_mesh)
sp_fuzzer(ply sp_fuzz_mesh)
sp_fuzzer(off sp_fuzz_mesh)
sp_fuzzer(mhp_json sp_fuzz_mhp_json)
sp_fuzzer(plan_request sp_fuzz_plan_request)
sp_fuzzer(step sp_fuzz_cad)
add_dependencies(fuzz_step setup-planner-step-worker)
sp_fuzzer(threemf sp_fuzz_cad)

add_custom_target(sp_fuzzers DEPENDS fuzz_stl_ascii fuzz_stl_binary fuzz_obj fuzz_ply fuzz_off
  fuzz_mhp_json fuzz_plan_request fuzz_step fuzz_threemf)

# The generated seed corpora (scripts/fuzz.sh runs it into build-fuzz/seeds/).
add_executable(fuzz_make_seeds make_seed_corpus.cc)
target_link_libraries(fuzz_make_seeds PRIVATE core_cad core_mesh sp_proto sp_options sp_sanitizers)
