sp_test(mhp_test
  SOURCES mhp_sweep_test.cc mhp_circle_test.cc mhp_pieces_test.cc duplicate_normals_test.cc
  DEPS core_mhp core_spherical)

# The CLI test runs the real binary.
sp_test(mhp_cli_test
  SOURCES mhp_cli_test.cc
  DEPS core_mesh nlohmann_json::nlohmann_json)
add_dependencies(mhp_cli_test setup-planner)
