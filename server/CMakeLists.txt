add_executable(setup-planner-server main.cc)
target_link_libraries(setup-planner-server PRIVATE sp_proto gRPC::grpc++ gRPC::grpc++_reflection
  absl::flags absl::flags_parse absl::flags_usage sp_options sp_sanitizers)
