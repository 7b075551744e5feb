# The application layer: the use cases the front ends (client/, server/) call, and process policy.
# Above core/ (the algorithms), below the front ends; docs/ARCHITECTURE.md draws the layers.
add_subdirectory(memory)

# The use cases: planning a part (the plan, its B-rep face results, its page).
add_library(sp_app STATIC plan_part.cc users_file.cc)
target_include_directories(sp_app PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sp_app PUBLIC core_cad core_plan PRIVATE core_render_page sp_options sp_sanitizers)

# The STEP worker (step_worker_main.cc), started by core/cad/step_subprocess.h: the only program that
# links OpenCASCADE (core_cad_step). Installed beside setup-planner and setup-planner-server.
add_executable(setup-planner-step-worker step_worker_main.cc)
target_link_libraries(setup-planner-step-worker PRIVATE core_cad_step core_cad absl::strings sp_options sp_sanitizers)
