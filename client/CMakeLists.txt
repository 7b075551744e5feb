# The command-line client. Commands live in a library so tests can call them in-process.
add_library(sp_cli STATIC args.cc report_error.cc mesh_info_command.cc generate_command.cc
  plan_command.cc plan_json.cc part_options.cc server_options.cc)
# The gRPC client side (remote plan, health) is the plugin setup-planner-remote.so, opened on the
# first remote call (remote_plugin.h), so a local run never maps gRPC, protobuf and OpenSSL.
target_sources(sp_cli PRIVATE remote_plan_calls.cc health_command.cc)
target_include_directories(sp_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sp_cli PUBLIC core_cad core_plan core_render core_render_page core_mesh nlohmann_json::nlohmann_json absl::strings
  absl::str_format PRIVATE core_plugin sp_options sp_sanitizers)
add_dependencies(sp_cli setup-planner-remote)

# The client itself: the API library (api/) converts, as in the server.
add_library(sp_grpc_remote STATIC grpc_remote.cc upload_file.cc)
target_include_directories(sp_grpc_remote PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sp_grpc_remote PUBLIC sp_api PRIVATE sp_options sp_sanitizers)
sp_plugin(setup-planner-remote SOURCES remote_plugin_entry.cc DEPS sp_grpc_remote)

# Tool accessibility and visibility maps (core/visibility).
target_sources(sp_cli PRIVATE access_command.cc visibility_command.cc)
target_link_libraries(sp_cli PUBLIC core_visibility)

# Maximum hemispherical partitioning (core/mhp).
target_sources(sp_cli PRIVATE mhp_command.cc mhp_instance_json.cc)
target_link_libraries(sp_cli PUBLIC core_mhp)

add_executable(setup-planner main.cc)
target_link_libraries(setup-planner PRIVATE sp_cli sp_huge_page_new sp_huge_page_heap sp_options sp_sanitizers)
