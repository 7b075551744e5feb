sp_test(mesh_test
  SOURCES mesh_reader_test.cc mesh_report_test.cc part_generators_test.cc adjacency_test.cc load_parallel_test.cc
  DEPS core_mesh TBB::tbb)
sp_test(mesh_cli_test
  SOURCES mesh_cli_test.cc
  DEPS core_mesh nlohmann_json::nlohmann_json)
add_dependencies(mesh_cli_test setup-planner)
target_compile_definitions(mesh_cli_test PRIVATE SP_CLI_PATH="$<TARGET_FILE:setup-planner>")
