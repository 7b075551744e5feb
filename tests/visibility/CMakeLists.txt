sp_test(visibility_test
  SOURCES accessibility_oracle_test.cc culled_scene_test.cc support_plane_test.cc
    inflated_scene_intersect_test.cc visibility_cone_test.cc ray_caster_test.cc scene_build_test.cc
    grazing_tolerance_test.cc
  DEPS core_visibility core_sampling core_mesh TBB::tbb embree)
sp_test(visibility_cli_test
  SOURCES visibility_cli_test.cc
  DEPS core_visibility core_mesh nlohmann_json::nlohmann_json)
add_dependencies(visibility_cli_test setup-planner)
target_compile_definitions(visibility_cli_test PRIVATE SP_CLI_PATH="$<TARGET_FILE:setup-planner>")
