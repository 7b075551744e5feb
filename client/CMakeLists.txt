# The command-line client. Commands live in a library so tests can call them in-process.
add_library(sp_cli STATIC args.cc report_error.cc mesh_info_command.cc generate_command.cc
  plan_command.cc plan_json.cc part_options.cc tool_options.cc server_options.cc health_command.cc)
target_include_directories(sp_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sp_cli PUBLIC sp_app core_cad core_plan core_render core_render_page core_mesh sp_grpc_remote
  nlohmann_json::nlohmann_json absl::strings absl::str_format PRIVATE sp_options sp_sanitizers)

# The gRPC client (remote plan, health); the API library (api/) converts, as in the server.
add_library(sp_grpc_remote STATIC grpc_remote.cc upload_file.cc)
target_include_directories(sp_grpc_remote PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sp_grpc_remote PUBLIC sp_api PRIVATE sp_options sp_sanitizers)

# Tool accessibility and visibility maps (core/visibility).
target_sources(sp_cli PRIVATE access_command.cc visibility_command.cc)
target_link_libraries(sp_cli PUBLIC core_visibility)

# Maximum hemispherical partitioning (core/mhp).
target_sources(sp_cli PRIVATE mhp_command.cc mhp_instance_json.cc)
target_link_libraries(sp_cli PUBLIC core_mhp)

add_executable(setup-planner main.cc)
target_link_libraries(setup-planner PRIVATE sp_cli sp_huge_page_new sp_huge_page_heap sp_options sp_sanitizers)
# It reads STEP files through the worker (core/cad/step_subprocess.h).
add_dependencies(setup-planner setup-planner-step-worker)
