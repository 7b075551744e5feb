# The exhaustive reference of bench/plan (docs/QUALITY.md) checked against direct computation.
sp_test(plan_reference_test
  SOURCES plan_reference_test.cc
  DEPS plan_reference core_visibility core_mesh)
sp_test(best_pair_cli_test
  SOURCES best_pair_cli_test.cc
  DEPS core_cad core_mesh nlohmann_json::nlohmann_json)
add_dependencies(best_pair_cli_test best_pair)
target_compile_definitions(best_pair_cli_test PRIVATE SP_BEST_PAIR_PATH="$<TARGET_FILE:best_pair>")
