# The gRPC service. server does no geometry: it admits and schedules calls (sp_server) and binds
# the core pipeline (sp_server_production); messages are converted by the API library (api/).

# Bearer tokens and their rights, without gRPC (the request fuzzer runs it too).
add_library(sp_token_auth STATIC token_auth.cc)
target_include_directories(sp_token_auth PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sp_token_auth PUBLIC absl::status absl::statusor absl::strings PRIVATE sp_api sp_options
  sp_sanitizers)

# Service mechanics: worker pool, admission, deadlines, cancellation, streaming, health, reflection.
add_library(sp_server STATIC worker_pool.cc plan_request.cc upload_assembly.cc call_reactors.cc
  planner_service.cc server_runner.cc flag_spelling.cc tls_credentials.cc client_limits.cc)
target_include_directories(sp_server PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sp_server PUBLIC sp_token_auth sp_app sp_api sp_proto gRPC::grpc++
  gRPC::grpc++_reflection Threads::Threads PRIVATE absl::strings absl::str_format sp_options
  sp_sanitizers)

add_library(sp_server_production STATIC production_backend.cc)
target_include_directories(sp_server_production PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sp_server_production PUBLIC sp_server PRIVATE sp_options sp_sanitizers)
target_link_libraries(sp_server_production PRIVATE sp_app core_plan core_mhp sp_api)

add_executable(setup-planner-server main.cc)
target_link_libraries(setup-planner-server PRIVATE sp_server_production sp_server absl::flags
  absl::flags_parse absl::flags_usage absl::strings sp_huge_page_new sp_options sp_sanitizers)
# It reads STEP files through the worker (core/cad/step_subprocess.h).
add_dependencies(setup-planner-server setup-planner-step-worker)
