# The gRPC service. server does no geometry: it converts messages (sp_plan_convert), admits and
# schedules calls (sp_server) and binds the core pipeline (sp_server_production).

# proto <-> core conversion and status conversion, shared with the client (client/remote_plan.cc).
add_library(sp_plan_convert STATIC plan_convert.cc status_convert.cc)
target_include_directories(sp_plan_convert PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sp_plan_convert PUBLIC sp_proto core_cad core_mesh gRPC::grpc++ absl::status
  absl::statusor PRIVATE absl::strings sp_options sp_sanitizers)

# Service mechanics: worker pool, admission, deadlines, cancellation, streaming, health, reflection.
add_library(sp_server STATIC worker_pool.cc planner_service.cc server_runner.cc)
target_include_directories(sp_server PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sp_server PUBLIC sp_plan_convert sp_proto gRPC::grpc++
  gRPC::grpc++_reflection Threads::Threads PRIVATE absl::strings absl::str_format sp_options
  sp_sanitizers)

add_library(sp_server_production STATIC production_backend.cc)
target_include_directories(sp_server_production PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sp_server_production PUBLIC sp_server PRIVATE sp_options sp_sanitizers)
# MhpRequest <-> core/mhp types, the SolveMhp edge.
add_library(sp_mhp_convert STATIC mhp_convert.cc)
target_include_directories(sp_mhp_convert PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sp_mhp_convert PUBLIC sp_proto core_mhp PRIVATE absl::strings sp_options
  sp_sanitizers)
target_link_libraries(sp_server_production PRIVATE core_plan core_mhp sp_mhp_convert)

add_executable(setup-planner-server main.cc)
target_link_libraries(setup-planner-server PRIVATE sp_server_production sp_server absl::flags
  absl::flags_parse absl::flags_usage absl::strings sp_options sp_sanitizers)
