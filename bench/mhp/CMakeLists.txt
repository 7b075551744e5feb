add_executable(mhp_bench mhp_bench.cc)
target_link_libraries(mhp_bench PRIVATE core_mhp benchmark::benchmark sp_options sp_sanitizers)
