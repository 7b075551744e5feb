# The API library: the one translation between the messages of proto/setupplanner/v1 and the core
# value types (plan_convert, mhp_convert), and absl::Status <-> grpc::Status (status_convert). Both
# the server (server/) and the client (client/remote_plan.cc) link it; neither depends on the other.
add_library(sp_api STATIC plan_convert.cc mhp_convert.cc status_convert.cc sha256.cc)
target_include_directories(sp_api PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sp_api PUBLIC sp_proto core_cad core_mesh core_plan core_mhp gRPC::grpc++ absl::status
  absl::statusor PRIVATE absl::strings OpenSSL::Crypto sp_options sp_sanitizers)
