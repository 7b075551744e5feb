# The command-line client. Commands live in a library so tests can call them in-process.
add_library(sp_cli STATIC args.cc report_error.cc mesh_info_command.cc generate_command.cc
  plan_command.cc plan_json.cc part_options.cc)
# The gRPC client side (remote plan, health): the API library (api/) converts, as in the server.
target_sources(sp_cli PRIVATE remote_plan.cc upload_file.cc health_command.cc)
target_link_libraries(sp_cli PUBLIC sp_api)
target_include_directories(sp_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sp_cli PUBLIC core_cad core_plan core_render core_render_page core_mesh nlohmann_json::nlohmann_json absl::strings
  absl::str_format PRIVATE sp_options sp_sanitizers)

# Tool accessibility and visibility maps (core/visibility).
target_sources(sp_cli PRIVATE access_command.cc visibility_command.cc)
target_link_libraries(sp_cli PUBLIC core_visibility)

# Maximum hemispherical partitioning (core/mhp).
target_sources(sp_cli PRIVATE mhp_command.cc mhp_instance_json.cc)
target_link_libraries(sp_cli PUBLIC core_mhp)

add_executable(setup-planner main.cc)
target_link_libraries(setup-planner PRIVATE sp_cli sp_options sp_sanitizers)
