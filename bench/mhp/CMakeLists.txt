add_executable(mhp_bench mhp_bench.cc)
target_link_libraries(mhp_bench PRIVATE core_mhp benchmark::benchmark nlohmann_json::nlohmann_json
                      sp_options sp_sanitizers)
target_compile_definitions(mhp_bench PRIVATE SP_BENCH_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
