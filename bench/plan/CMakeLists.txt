# The exhaustive reference for plan quality (docs/QUALITY.md): a library shared by the best_pair
# tool and its test (tests/plan_reference), which checks it against a direct computation. It uses
# core/visibility's exact oracle and nothing of core/plan.
add_library(plan_reference STATIC candidate_directions.cc face_reach_table.cc best_pair_search.cc)
target_include_directories(plan_reference PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(plan_reference PUBLIC core_visibility core_sampling core_mesh core_common TBB::tbb
  sp_sanitizers PRIVATE sp_options)

add_executable(best_pair best_pair.cc)
target_link_libraries(best_pair PRIVATE plan_reference core_cad sp_cli nlohmann_json::nlohmann_json absl::strings
  sp_options sp_sanitizers)
# It reads STEP files through the worker (core/cad/step_subprocess.h).
add_dependencies(best_pair setup-planner-step-worker)

# Cancel latency of a real plan, stage by stage (docs/PERFORMANCE.md, "Cancellation"); the shell
# scripts beside this file drive the CLI.
add_executable(plan_cancel_bench plan_cancel_bench.cc)
target_link_libraries(plan_cancel_bench PRIVATE core_plan core_mesh sp_huge_page_new sp_options sp_sanitizers)

# The plain-Embree baseline of the 1M-face plan (docs/PERFORMANCE.md, "A million faces").
add_executable(plain_cast plain_cast.cc)
target_link_libraries(plain_cast PRIVATE core_visibility core_sampling core_mesh core_common TBB::tbb sp_huge_page_new
  sp_options sp_sanitizers)
