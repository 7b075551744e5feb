# Plan-level benchmarks (docs/PERFORMANCE.md, "Plan" and "Cancellation"); the shell scripts beside
# this file drive the CLI.
add_executable(plan_cancel_bench plan_cancel_bench.cc)
target_link_libraries(plan_cancel_bench PRIVATE core_plan core_mesh sp_options sp_sanitizers)
