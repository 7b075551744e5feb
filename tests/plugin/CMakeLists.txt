# core/plugin, and what the CLI maps at start.
sp_plugin(plugin-test-fixture SOURCES fixture_plugin.cc)
sp_test(plugin_test
  SOURCES plugin_test.cc
  DEPS core_plugin core_cad core_mesh)
add_dependencies(plugin_test plugin-test-fixture setup-planner)
target_compile_definitions(plugin_test PRIVATE SP_CLI_PATH="$<TARGET_FILE:setup-planner>")
