# Loopback load driver for setup-planner-server (a plain program, not a Google Benchmark: it
# measures a server process, not a function). `ctest --test-dir build -R load_smoke
# --no-tests=error` runs it for 10 s at 2x the concurrency limit and fails on any error;
# docs/PERFORMANCE.md ("Load") records a 5-minute run.
add_executable(sp_load load_driver.cc)
target_link_libraries(sp_load PRIVATE core_mesh sp_proto gRPC::grpc++ Threads::Threads
  sp_options sp_sanitizers)
add_dependencies(sp_load setup-planner-server)
if(SP_BUILD_TESTS)
  add_test(NAME load_smoke
    COMMAND sp_load --server $<TARGET_FILE:setup-planner-server> --clients 4 --max-concurrent 2
      --seconds 10 --workers 2)
  set_tests_properties(load_smoke PROPERTIES TIMEOUT 300)
endif()
