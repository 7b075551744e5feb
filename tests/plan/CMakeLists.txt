sp_test(plan_test
  SOURCES plan_setups_test.cc setup_geometry_test.cc face_assignment_test.cc coverage_first_test.cc
          direction_search_test.cc part_frame_test.cc placement_test.cc
  DEPS core_plan core_render core_mesh PNG::PNG)
sp_test(plan_cli_test
  SOURCES plan_cli_test.cc
  DEPS core_mesh nlohmann_json::nlohmann_json)
add_dependencies(plan_cli_test setup-planner)
target_compile_definitions(plan_cli_test PRIVATE SP_CLI_PATH="$<TARGET_FILE:setup-planner>")
sp_test(plan_cancel_test
  SOURCES plan_cancel_test.cc
  DEPS core_plan core_mesh)
