# Bad input through the CLI and the service (docs/ERRORS.md), and faults against the real server:
# disconnects mid-stream, cancellation in every stage, SIGTERM under load.
sp_test(faults_test
  SOURCES error_catalogue_test.cc fault_injection_test.cc
  DEPS sp_server_production sp_server sp_cli core_plan core_mesh)
add_dependencies(faults_test setup-planner setup-planner-server)
